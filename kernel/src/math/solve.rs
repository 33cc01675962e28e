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
