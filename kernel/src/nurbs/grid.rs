//! Surface evaluation over a u x v grid: the v basis is computed once per v, each u row of
//! the control net is contracted once per u, then every grid point costs one short
//! contraction in v. Runs of v parameters in one knot span go through a kernel that is
//! straight-line per point (degree known at compile time), which the compiler vectorizes
//! across points.

use super::basis::{basis_derivatives, derivative_table, MAX_DEGREE};
use super::surface::{NurbsSurface, NurbsSurface3};
use crate::math::{ControlPoint, DVec3, DVec4, Homogeneous};
use crate::{Direction, Result};

/// Basis functions (and first derivatives) at many parameters, stored by function:
/// `rows[k * (p + 1) + l][i]` is the k-th derivative of the l-th non-zero basis function
/// at parameter i, so a run of parameters reads each function contiguously.
struct BasisTable {
    span_start: Vec<usize>,
    rows: Vec<Vec<f64>>,
}

fn basis_table(
    knots: &super::KnotVector,
    params: &[f64],
    order: usize,
    dir: Direction,
) -> Result<BasisTable> {
    let p = knots.degree();
    let mut span_start = Vec::with_capacity(params.len());
    let mut rows = vec![Vec::with_capacity(params.len()); (order + 1) * (p + 1)];
    let mut d = derivative_table(order.min(p));
    for &t in params {
        knots.check_parameter(t).map_err(|e| e.in_direction(dir))?;
        let s = knots.find_span(t);
        basis_derivatives(knots.as_slice(), s, t, p, order.min(p), &mut d);
        span_start.push(s - p);
        for k in 0..=order {
            for j in 0..=p {
                rows[k * (p + 1) + j].push(if k <= p { d[k][j] } else { 0.0 });
            }
        }
    }
    Ok(BasisTable { span_start, rows })
}

/// Index ranges of consecutive parameters that share a span.
fn runs(span_start: &[usize]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut b = 0;
    while b < span_start.len() {
        let mut e = b + 1;
        while e < span_start.len() && span_start[e] == span_start[b] {
            e += 1;
        }
        out.push((b, e));
        b = e;
    }
    out
}

/// Contracts one row of the net (`row[start..start + q + 1]`) with the v basis over the
/// run `b..e` into `out[b..e]`; `N` = q + 1 known at compile time.
#[inline(always)]
fn points_run<H: Homogeneous, const N: usize>(
    row: &[H],
    basis: &[Vec<f64>],
    (b, e): (usize, usize),
    out: &mut [H::Point],
) {
    let mut c = [[0.0; N]; 4];
    for l in 0..N {
        for (d, cd) in c.iter_mut().enumerate().take(H::DIM) {
            cd[l] = row[l].coord(d);
        }
    }
    let n: [&[f64]; N] = std::array::from_fn(|l| &basis[l][b..e]);
    let wd = H::DIM - 1;
    for (i, o) in out[b..e].iter_mut().enumerate() {
        let mut acc = [0.0; 4];
        for l in 0..N {
            let nl = n[l][i];
            for d in 0..H::DIM {
                acc[d] += nl * c[d][l];
            }
        }
        let inv = 1.0 / acc[wd];
        let mut p = [0.0; 4];
        for d in 0..wd {
            p[d] = acc[d] * inv;
        }
        *o = <H::Point as ControlPoint>::from_coords(&p[..wd]);
    }
}

fn points_run_any<H: Homogeneous>(
    q: usize,
    row: &[H],
    basis: &[Vec<f64>],
    run: (usize, usize),
    out: &mut [H::Point],
) {
    match q {
        1 => points_run::<H, 2>(row, basis, run, out),
        2 => points_run::<H, 3>(row, basis, run, out),
        3 => points_run::<H, 4>(row, basis, run, out),
        4 => points_run::<H, 5>(row, basis, run, out),
        5 => points_run::<H, 6>(row, basis, run, out),
        _ => {
            for i in run.0..run.1 {
                let mut acc = H::ZERO;
                for (l, r) in row.iter().enumerate().take(q + 1) {
                    acc = acc + *r * basis[l][i];
                }
                out[i] = acc.project();
            }
        }
    }
}

/// Point and unit normal over a run, as [`points_run`]: `row` and `row_u` are the row
/// contracted with the u basis and with its derivative.
#[inline(always)]
fn normals_run<const N: usize>(
    row: &[DVec4],
    row_u: &[DVec4],
    basis: &[Vec<f64>],
    (b, e): (usize, usize),
    out: &mut [(DVec3, DVec3)],
) {
    let split = |r: &[DVec4]| -> [[f64; N]; 4] {
        let mut c = [[0.0; N]; 4];
        for l in 0..N {
            c[0][l] = r[l].x;
            c[1][l] = r[l].y;
            c[2][l] = r[l].z;
            c[3][l] = r[l].w;
        }
        c
    };
    let (c, cu) = (split(row), split(row_u));
    let n0: [&[f64]; N] = std::array::from_fn(|l| &basis[l][b..e]);
    let n1: [&[f64]; N] = std::array::from_fn(|l| &basis[N + l][b..e]);
    for (i, o) in out[b..e].iter_mut().enumerate() {
        let (mut s, mut sv, mut su) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        for l in 0..N {
            let (a0, a1) = (n0[l][i], n1[l][i]);
            for d in 0..4 {
                s[d] += a0 * c[d][l];
                sv[d] += a1 * c[d][l];
                su[d] += a0 * cu[d][l];
            }
        }
        // w^2 S_u = w A_u - w_u A (and likewise in v); the positive factor w^2 does not
        // change the normal's direction.
        let w = s[3];
        let tu = [
            su[0] * w - s[0] * su[3],
            su[1] * w - s[1] * su[3],
            su[2] * w - s[2] * su[3],
        ];
        let tv = [
            sv[0] * w - s[0] * sv[3],
            sv[1] * w - s[1] * sv[3],
            sv[2] * w - s[2] * sv[3],
        ];
        let n = [
            tu[1] * tv[2] - tu[2] * tv[1],
            tu[2] * tv[0] - tu[0] * tv[2],
            tu[0] * tv[1] - tu[1] * tv[0],
        ];
        let len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        let inv_len = if len2 > 0.0 { 1.0 / len2.sqrt() } else { 0.0 };
        let inv_w = 1.0 / w;
        *o = (
            DVec3::new(s[0] * inv_w, s[1] * inv_w, s[2] * inv_w),
            DVec3::new(n[0] * inv_len, n[1] * inv_len, n[2] * inv_len),
        );
    }
}

impl<H: Homogeneous> NurbsSurface<H> {
    /// Calls `f(a, b, S(us[a], vs[b]))` for every grid point, rows in u order.
    /// Parameters need not be sorted but must lie in the domain.
    pub fn for_each_grid_point(
        &self,
        us: &[f64],
        vs: &[f64],
        mut f: impl FnMut(usize, usize, H::Point),
    ) -> Result<()> {
        let (p, q) = (self.degree_u(), self.degree_v());
        let nv = self.count_v();
        let bu = basis_table(&self.knots_u, us, 0, Direction::U)?;
        let bv = basis_table(&self.knots_v, vs, 0, Direction::V)?;
        let vruns = runs(&bv.span_start);
        let mut row = vec![H::ZERO; nv];
        let mut out = vec![<H::Point as ControlPoint>::ZERO; vs.len()];
        for a in 0..us.len() {
            let s = bu.span_start[a];
            for (j, r) in row.iter_mut().enumerate() {
                let mut acc = H::ZERO;
                for k in 0..=p {
                    acc = acc + self.points[(s + k) * nv + j] * bu.rows[k][a];
                }
                *r = acc;
            }
            for &run in &vruns {
                let start = bv.span_start[run.0];
                points_run_any(q, &row[start..start + q + 1], &bv.rows, run, &mut out);
            }
            for (b, pt) in out.iter().enumerate() {
                f(a, b, *pt);
            }
        }
        Ok(())
    }

    /// Grid points, row-major (`us.len()` rows of `vs.len()`).
    pub fn grid_points(&self, us: &[f64], vs: &[f64]) -> Result<Vec<H::Point>> {
        let mut out = Vec::with_capacity(us.len() * vs.len());
        self.for_each_grid_point(us, vs, |_, _, p| out.push(p))?;
        Ok(out)
    }
}

impl NurbsSurface3 {
    /// Calls `f(a, b, point, unit normal)` for every grid point. Where the normal is
    /// undefined (parallel partials) the normal passed is the zero vector.
    pub fn for_each_grid_normal(
        &self,
        us: &[f64],
        vs: &[f64],
        mut f: impl FnMut(usize, usize, DVec3, DVec3),
    ) -> Result<()> {
        let (p, q) = (self.degree_u(), self.degree_v());
        let nv = self.count_v();
        let bu = basis_table(&self.knots_u, us, 1, Direction::U)?;
        let bv = basis_table(&self.knots_v, vs, 1, Direction::V)?;
        let vruns = runs(&bv.span_start);
        let mut row = vec![DVec4::ZERO; nv];
        let mut row_u = vec![DVec4::ZERO; nv];
        let mut out = vec![(DVec3::ZERO, DVec3::ZERO); vs.len()];
        let mut nb = [0.0; MAX_DEGREE + 1];
        let mut nbd = [0.0; MAX_DEGREE + 1];
        for a in 0..us.len() {
            let s = bu.span_start[a];
            for k in 0..=p {
                nb[k] = bu.rows[k][a];
                nbd[k] = bu.rows[p + 1 + k][a];
            }
            for j in 0..nv {
                let mut acc = DVec4::ZERO;
                let mut accd = DVec4::ZERO;
                for k in 0..=p {
                    let c = self.points[(s + k) * nv + j];
                    acc += c * nb[k];
                    accd += c * nbd[k];
                }
                row[j] = acc;
                row_u[j] = accd;
            }
            for &run in &vruns {
                let st = bv.span_start[run.0];
                let (r, ru) = (&row[st..st + q + 1], &row_u[st..st + q + 1]);
                match q {
                    1 => normals_run::<2>(r, ru, &bv.rows, run, &mut out),
                    2 => normals_run::<3>(r, ru, &bv.rows, run, &mut out),
                    3 => normals_run::<4>(r, ru, &bv.rows, run, &mut out),
                    4 => normals_run::<5>(r, ru, &bv.rows, run, &mut out),
                    5 => normals_run::<6>(r, ru, &bv.rows, run, &mut out),
                    _ => normals_run_any(q, r, ru, &bv.rows, run, &mut out),
                }
            }
            for (b, (pt, n)) in out.iter().enumerate() {
                f(a, b, *pt, *n);
            }
        }
        Ok(())
    }
}

/// [`normals_run`] for any degree (no compile-time unrolling).
fn normals_run_any(
    q: usize,
    row: &[DVec4],
    row_u: &[DVec4],
    basis: &[Vec<f64>],
    (b, e): (usize, usize),
    out: &mut [(DVec3, DVec3)],
) {
    for i in b..e {
        let (mut s, mut sv, mut su) = (DVec4::ZERO, DVec4::ZERO, DVec4::ZERO);
        for l in 0..=q {
            s += row[l] * basis[l][i];
            sv += row[l] * basis[q + 1 + l][i];
            su += row_u[l] * basis[l][i];
        }
        let w = s.w;
        let pa = s.truncate();
        let n = (su.truncate() * w - pa * su.w).cross(sv.truncate() * w - pa * sv.w);
        let len2 = n.length_squared();
        let n = if len2 > 0.0 {
            n / len2.sqrt()
        } else {
            DVec3::ZERO
        };
        out[i] = (pa / w, n);
    }
}
