//! Surface evaluation over a u x v grid: the v basis is computed once per v, each u row of
//! the control net is contracted once per u, then every grid point costs one short
//! contraction in v.

use super::basis::{basis_derivatives, derivative_table, MAX_DEGREE};
use super::surface::{NurbsSurface, NurbsSurface3};
use crate::math::{DVec3, DVec4, Homogeneous};
use crate::{Direction, Result};

struct Basis1 {
    span_start: Vec<usize>,
    // (order + 1) rows of (degree + 1) values per parameter
    values: Vec<f64>,
    stride: usize,
}

fn basis_table(
    knots: &super::KnotVector,
    params: &[f64],
    order: usize,
    dir: Direction,
) -> Result<Basis1> {
    let p = knots.degree();
    let stride = (order + 1) * (p + 1);
    let mut span_start = Vec::with_capacity(params.len());
    let mut values = Vec::with_capacity(params.len() * stride);
    let mut d = derivative_table(order.min(p));
    for &t in params {
        knots.check_parameter(t).map_err(|e| e.in_direction(dir))?;
        let s = knots.find_span(t);
        basis_derivatives(knots.as_slice(), s, t, p, order.min(p), &mut d);
        span_start.push(s - p);
        for k in 0..=order {
            for j in 0..=p {
                values.push(if k <= p { d[k][j] } else { 0.0 });
            }
        }
    }
    Ok(Basis1 {
        span_start,
        values,
        stride,
    })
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
        let mut row = vec![H::ZERO; nv];
        for (a, _) in us.iter().enumerate() {
            let s = bu.span_start[a];
            let nb = &bu.values[a * bu.stride..a * bu.stride + p + 1];
            for (j, r) in row.iter_mut().enumerate() {
                let mut acc = H::ZERO;
                for (k, &w) in nb.iter().enumerate() {
                    acc = acc + self.points[(s + k) * nv + j] * w;
                }
                *r = acc;
            }
            for b in 0..vs.len() {
                let sv = bv.span_start[b];
                let nbv = &bv.values[b * bv.stride..b * bv.stride + q + 1];
                let mut acc = H::ZERO;
                for (l, &w) in nbv.iter().enumerate() {
                    acc = acc + row[sv + l] * w;
                }
                f(a, b, acc.project());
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
        let mut row = vec![DVec4::ZERO; nv];
        let mut row_u = vec![DVec4::ZERO; nv];
        let mut nb = [0.0; MAX_DEGREE + 1];
        let mut nbd = [0.0; MAX_DEGREE + 1];
        for (a, _) in us.iter().enumerate() {
            let s = bu.span_start[a];
            let base = a * bu.stride;
            nb[..=p].copy_from_slice(&bu.values[base..base + p + 1]);
            nbd[..=p].copy_from_slice(&bu.values[base + p + 1..base + 2 * (p + 1)]);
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
            for b in 0..vs.len() {
                let sv = bv.span_start[b];
                let base = b * bv.stride;
                let nv0 = &bv.values[base..base + q + 1];
                let nv1 = &bv.values[base + q + 1..base + 2 * (q + 1)];
                let mut s0 = DVec4::ZERO;
                let mut sv_ = DVec4::ZERO;
                let mut su = DVec4::ZERO;
                for l in 0..=q {
                    let r = row[sv + l];
                    s0 += r * nv0[l];
                    sv_ += r * nv1[l];
                    su += row_u[sv + l] * nv0[l];
                }
                // w^2 S_u = w A_u - w_u A (and likewise in v); the positive factor w^2
                // does not change the normal's direction.
                let w = s0.w;
                let pa = s0.truncate();
                let tu = su.truncate() * w - pa * su.w;
                let tv = sv_.truncate() * w - pa * sv_.w;
                let n = tu.cross(tv);
                let len2 = n.length_squared();
                let n = if len2 > 0.0 {
                    n * (1.0 / len2.sqrt())
                } else {
                    DVec3::ZERO
                };
                f(a, b, pa * (1.0 / w), n);
            }
        }
        Ok(())
    }
}
