//! Knot insertion with multiplicity (The NURBS Book, A5.1).

use super::blocks::{Blocks, Width};
use crate::math::ControlPoint;
use crate::{Error, Result};

/// Index of the last knot `<= u`, and the multiplicity of `u`.
pub(crate) fn span_and_multiplicity(knots: &[f64], u: f64) -> (usize, usize) {
    let k = knots.partition_point(|&x| x <= u).saturating_sub(1);
    let s = knots.iter().filter(|&&x| x == u).count();
    (k, s)
}

/// Inserts `u` `r` times into a spline of degree `p` whose control blocks are `pts`.
/// `u` must lie in the domain `[u_p, u_{n+1}]` and end with multiplicity at most `p`.
pub(crate) fn insert_knot<P: ControlPoint, W: Width>(
    p: usize,
    knots: &[f64],
    pts: &Blocks<P, W>,
    u: f64,
    r: usize,
) -> Result<(Vec<f64>, Blocks<P, W>)> {
    let n = pts.count() - 1;
    let (start, end) = (knots[p], knots[n + 1]);
    if !u.is_finite() {
        return Err(Error::ParameterNotFinite { value: u });
    }
    if u < start || u > end {
        return Err(Error::ParameterOutOfDomain {
            value: u,
            start,
            end,
        });
    }
    let (k, s) = span_and_multiplicity(knots, u);
    if s + r > p {
        return Err(Error::InsertionExceedsDegree {
            value: u,
            multiplicity: s + r,
            degree: p,
        });
    }
    if r == 0 {
        return Ok((knots.to_vec(), pts.clone()));
    }
    let mut uq = Vec::with_capacity(knots.len() + r);
    uq.extend_from_slice(&knots[..=k]);
    uq.extend(std::iter::repeat_n(u, r));
    uq.extend_from_slice(&knots[k + 1..]);

    let mut q = Blocks::zeros(n + 1 + r, pts.width);
    for i in 0..=k - p {
        q.set(i, pts.block(i));
    }
    for i in k - s..=n {
        q.set(i + r, pts.block(i));
    }
    let mut rw = Blocks::zeros(p - s + 1, pts.width);
    for i in 0..=p - s {
        rw.set(i, pts.block(k - p + i));
    }
    let mut l = k - p;
    for j in 1..=r {
        l = k - p + j;
        for i in 0..=p - j - s {
            let alpha = (u - knots[l + i]) / (knots[i + k + 1] - knots[l + i]);
            rw.combine(i, alpha, i + 1, 1.0 - alpha, i);
        }
        q.set(l, rw.block(0));
        q.set(k + r - j - s, rw.block(p - j - s));
    }
    for i in l + 1..k - s {
        q.set(i, rw.block(i - l));
    }
    Ok((uq, q))
}
