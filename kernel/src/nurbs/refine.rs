//! Knot refinement: inserting many knots at once (The NURBS Book, A5.4).

use super::blocks::{Blocks, Width};
use super::knots::{find_span, KnotVector};
use crate::math::ControlPoint;
use crate::{Error, Result};

/// Inserts the sorted knots `x` into a spline of degree `p`. Every new knot must lie in
/// the domain; the resulting vector is validated (multiplicities at most `p + 1`).
pub(crate) fn refine_knots<P: ControlPoint, W: Width>(
    p: usize,
    knots: &[f64],
    pts: &Blocks<P, W>,
    x: &[f64],
) -> Result<(KnotVector, Blocks<P, W>)> {
    let n = pts.count() - 1;
    let m = n + p + 1;
    if x.is_empty() {
        return Ok((KnotVector::new(knots.to_vec(), p)?, pts.clone()));
    }
    let (start, end) = (knots[p], knots[n + 1]);
    for (i, &v) in x.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::ParameterNotFinite { value: v });
        }
        if v < start || v > end {
            return Err(Error::ParameterOutOfDomain {
                value: v,
                start,
                end,
            });
        }
        if i > 0 && v < x[i - 1] {
            return Err(Error::ParametersNotSorted {
                index: i,
                previous: x[i - 1],
                value: v,
            });
        }
    }
    let r = x.len() - 1;
    let a = find_span(knots, p, x[0]);
    let b = find_span(knots, p, x[r]) + 1;
    let w = pts.width;
    let mut q = Blocks::zeros(n + r + 2, w);
    let mut ub = vec![0.0; m + r + 2];
    for j in 0..=a - p {
        q.set(j, pts.block(j));
    }
    for j in b - 1..=n {
        q.set(j + r + 1, pts.block(j));
    }
    ub[..=a].copy_from_slice(&knots[..=a]);
    for j in b + p..=m {
        ub[j + r + 1] = knots[j];
    }
    let mut i = b + p - 1;
    let mut k = b + p + r;
    for j in (0..=r).rev() {
        while x[j] <= knots[i] && i > a {
            q.set(k - p - 1, pts.block(i - p - 1));
            ub[k] = knots[i];
            k -= 1;
            i -= 1;
        }
        q.copy(k - p - 1, k - p);
        for l in 1..=p {
            let ind = k - p + l;
            let alfa = ub[k + l] - x[j];
            if alfa == 0.0 {
                q.copy(ind - 1, ind);
            } else {
                let alfa = alfa / (ub[k + l] - knots[i - p + l]);
                q.combine(ind - 1, alfa, ind - 1, 1.0 - alfa, ind);
            }
        }
        ub[k] = x[j];
        k = k.wrapping_sub(1);
    }
    // The merge keeps the vector sorted and finite; only a multiplicity can overflow.
    let mut run = 1;
    for i in 1..ub.len() {
        run = if ub[i] == ub[i - 1] { run + 1 } else { 1 };
        if run > p + 1 {
            return Err(Error::KnotMultiplicityTooHigh {
                index: i,
                value: ub[i],
                multiplicity: run,
                max: p + 1,
            });
        }
    }
    Ok((KnotVector::from_trusted(ub, p), q))
}
