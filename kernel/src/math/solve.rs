//! Dense linear solves with partial pivoting (nalgebra LU), for interpolation and fitting.

use crate::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// Solves `a x = b` for every column of `b` (row-major `n x n` matrix `a`, `n x m` right
/// hand sides). Fails with [`Error::SingularSystem`] naming `what` when `a` is singular.
pub fn solve_dense(
    what: &'static str,
    n: usize,
    a: &[f64],
    rhs: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>> {
    let m = DMatrix::from_row_slice(n, n, a);
    let lu = m.lu();
    let mut out = Vec::with_capacity(rhs.len());
    for b in rhs {
        let x = lu
            .solve(&DVector::from_column_slice(b))
            .ok_or(Error::SingularSystem { what })?;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Error::SingularSystem { what });
        }
        out.push(x.iter().copied().collect());
    }
    Ok(out)
}

/// Solves `a x = b` for every column of `b`, where row `i` of the `n x n` matrix `a`
/// is zero outside the `width` columns from `first[i]` (`rows[i]` holds those values):
/// a B-spline collocation matrix. Elimination without pivoting, which is stable for
/// the totally positive collocation matrices (de Boor, 1976), in time linear in `n`.
pub fn solve_banded(
    what: &'static str,
    first: &[usize],
    rows: &[Vec<f64>],
    rhs: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>> {
    let n = first.len();
    // the band: columns i - lower ..= i + upper of row i
    let (mut lower, mut upper) = (0usize, 0usize);
    for (i, (&c, r)) in first.iter().zip(rows).enumerate() {
        lower = lower.max(i.saturating_sub(c));
        upper = upper.max((c + r.len()).saturating_sub(i + 1));
    }
    let w = lower + upper + 1;
    let mut band = vec![0.0; n * w];
    for (i, (&c, r)) in first.iter().zip(rows).enumerate() {
        for (k, &v) in r.iter().enumerate() {
            let j = c + k;
            if j >= n {
                if v != 0.0 {
                    return Err(Error::SingularSystem { what });
                }
                continue;
            }
            band[i * w + (j + lower - i)] = v;
        }
    }
    let at = |i: usize, j: usize| i * w + (j + lower - i);
    let mut x: Vec<Vec<f64>> = rhs.to_vec();
    for k in 0..n {
        let pivot = band[at(k, k)];
        if pivot == 0.0 || pivot.is_nan() {
            return Err(Error::SingularSystem { what });
        }
        for i in k + 1..n.min(k + lower + 1) {
            let f = band[at(i, k)] / pivot;
            if f == 0.0 {
                continue;
            }
            for j in k..n.min(k + upper + 1) {
                band[at(i, j)] -= f * band[at(k, j)];
            }
            for b in x.iter_mut() {
                b[i] -= f * b[k];
            }
        }
    }
    for b in x.iter_mut() {
        for k in (0..n).rev() {
            let mut s = b[k];
            for j in k + 1..n.min(k + upper + 1) {
                s -= band[at(k, j)] * b[j];
            }
            b[k] = s / band[at(k, k)];
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(Error::SingularSystem { what });
        }
    }
    Ok(x)
}
