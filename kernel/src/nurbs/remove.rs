//! Knot removal within a tolerance (after The NURBS Book, A5.8).
//!
//! A5.8 solves the insertion equations from both ends and meets in the middle; each
//! step divides by a knot ratio, so rounding grows where the removed knot is near
//! another one. Here each single removal solves the same equations, `P_i = a_i Q_i +
//! (1 - a_i) Q_{i-1}` over the affected points, as one small least-squares problem (normal equations),
//! and accepts the removal when every residual is within the tolerance. The curve then
//! moves by at most the largest residual (the residuals are the control points of the
//! difference, and the basis is a partition of unity).

use super::blocks::{Blocks, Width};
use crate::math::{ControlPoint, Homogeneous};
use nalgebra::DMatrix;

/// Removes the knot `u` (last index `r`, multiplicity `s`) up to `num` times from a
/// spline of degree `p`, each removal only when no control point of the difference
/// exceeds `tol` (in the space the points live in). Returns how many removals were made,
/// with the new knots and blocks.
pub(crate) fn remove_knot<P: ControlPoint, W: Width>(
    p: usize,
    knots: &[f64],
    pts: &Blocks<P, W>,
    u: f64,
    r: usize,
    s: usize,
    num: usize,
    tol: f64,
) -> (usize, Vec<f64>, Blocks<P, W>) {
    let mut k = knots.to_vec();
    let mut q = pts.clone();
    let mut r = r;
    let mut removed = 0;
    for mult in (1..=s).rev().take(num) {
        match remove_once(p, &k, &q, u, r, mult, tol) {
            Some((nk, nq)) => {
                k = nk;
                q = nq;
                r -= 1;
                removed += 1;
            }
            None => break,
        }
    }
    (removed, k, q)
}

/// One removal of `u` (last index `r` in `knots`, multiplicity `s`), or `None` when a
/// residual exceeds `tol` or the knot is not removable (too close to the ends).
fn remove_once<P: ControlPoint, W: Width>(
    p: usize,
    knots: &[f64],
    pts: &Blocks<P, W>,
    u: f64,
    r: usize,
    s: usize,
    tol: f64,
) -> Option<(Vec<f64>, Blocks<P, W>)> {
    let n = pts.count(); // number of points before removal
                         // Knots without one copy of u; in them u has multiplicity s - 1 and last index r - 1.
    let mut ub = knots.to_vec();
    ub.remove(r);
    let k = r.checked_sub(1)?;
    let sm = s - 1;
    // Affected equations i = k-p+1 ..= k-sm; unknowns Q_i for i = k-p+1 ..= k-sm-1.
    let lo = (k + 1).checked_sub(p)?; // first equation index
    let hi = k.checked_sub(sm)?; // last equation index
    if lo == 0 || hi + 1 >= n || hi < lo {
        return None; // removal would touch the end points
    }
    let rows = hi - lo + 1;
    let cols = rows - 1;
    let w = pts.width.get();
    let dim = P::DIM;
    let alpha = |i: usize| (u - ub[i]) / (ub[i + p] - ub[i]);
    // Known: Q_{lo-1} = P_{lo-1}, Q_{hi} = P_{hi+1}.
    let mut a = DMatrix::<f64>::zeros(rows, cols.max(1));
    let mut b = DMatrix::<f64>::zeros(rows, w * dim);
    for e in 0..rows {
        let i = lo + e;
        let al = alpha(i);
        let pi = pts.block(i);
        for c in 0..w {
            for d in 0..dim {
                let mut rhs = pi[c].coord(d);
                if i == lo {
                    rhs -= (1.0 - al) * pts.block(lo - 1)[c].coord(d);
                }
                if i == hi {
                    rhs -= al * pts.block(hi + 1)[c].coord(d);
                }
                b[(e, c * dim + d)] = rhs;
            }
        }
        if i < hi {
            a[(e, e)] = al; // Q_i
        }
        if i > lo {
            a[(e, e - 1)] = 1.0 - al; // Q_{i-1}
        }
    }
    let x = if cols == 0 {
        DMatrix::<f64>::zeros(0, w * dim)
    } else {
        // Normal equations: A is lower bidiagonal with one column fewer than rows, its
        // columns far from dependent, so A^T A is well conditioned.
        let ata = a.transpose() * &a;
        let atb = a.transpose() * &b;
        ata.lu().solve(&atb)?
    };
    // Residuals of every equation, as points.
    let fitted = if cols == 0 {
        DMatrix::<f64>::zeros(rows, w * dim)
    } else {
        &a * &x
    };
    let mut coords = [0.0; 4];
    for e in 0..rows {
        for c in 0..w {
            for d in 0..dim {
                coords[d] = fitted[(e, c * dim + d)] - b[(e, c * dim + d)];
            }
            // NaN residuals fail too
            let res = P::from_coords(&coords[..dim]).norm();
            if res > tol || res.is_nan() {
                return None;
            }
        }
    }
    // Assemble: Q_0..Q_{lo-1} = P, Q_lo..Q_{hi-1} = x, Q_hi.. = P_{hi+1}..
    let mut out = Blocks::zeros(n - 1, pts.width);
    for i in 0..lo {
        out.set(i, pts.block(i));
    }
    let mut blk = vec![P::ZERO; w];
    for j in 0..cols {
        for (c, bp) in blk.iter_mut().enumerate() {
            for d in 0..dim {
                coords[d] = x[(j, c * dim + d)];
            }
            *bp = P::from_coords(&coords[..dim]);
        }
        out.set(lo + j, &blk);
    }
    for i in hi + 1..n {
        out.set(i - 1, pts.block(i));
    }
    Some((ub, out))
}

/// The homogeneous-space tolerance that bounds the Cartesian deviation by `d`
/// (The NURBS Book, eq. 5.30): `d w_min / (1 + max |P|)`.
pub(crate) fn homogeneous_tolerance<H: Homogeneous>(pts: &[H], d: f64) -> f64 {
    let wmin = pts.iter().map(|h| h.weight()).fold(f64::INFINITY, f64::min);
    let pmax = pts.iter().map(|h| h.project().norm()).fold(0.0, f64::max);
    d * wmin / (1.0 + pmax)
}
