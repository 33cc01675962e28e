//! Clamping: rewriting a spline so its end knots have multiplicity `p + 1`, the domain
//! and the geometry unchanged (insert the domain ends up to multiplicity `p`, drop the
//! control points outside).

use super::blocks::{Blocks, Width};
use super::refine::refine_knots;
use crate::math::ControlPoint;
use crate::Result;

/// Clamps both ends of a spline of degree `p`; returns the new knots and blocks.
pub(crate) fn clamp<P: ControlPoint, W: Width>(
    p: usize,
    knots: &[f64],
    pts: &Blocks<P, W>,
) -> Result<(Vec<f64>, Blocks<P, W>)> {
    let n = pts.count();
    let (a, b) = (knots[p], knots[n]);
    let mult = |k: &[f64], v: f64| k.iter().filter(|&&x| x == v).count();
    let mut x = vec![a; p.saturating_sub(mult(knots, a))];
    x.extend(std::iter::repeat_n(b, p.saturating_sub(mult(knots, b))));
    let (kv, q) = refine_knots(p, knots, pts, &x)?;
    let k = kv.as_slice();
    // Now a and b have multiplicity >= p; keep the knots in [a, b] with p + 1 copies of
    // each end, and the control points they carry.
    let first_a = k.partition_point(|&t| t < a);
    let mut out = vec![a; p + 1];
    out.extend(k.iter().copied().filter(|&t| t > a && t < b));
    out.extend(std::iter::repeat_n(b, p + 1));
    // The first span of [a, b] has index first_a + ma - 1; its first control point is p
    // before that, and the curve passes through it at a.
    let ma = mult(k, a);
    let start = first_a + ma - 1 - p;
    let count = out.len() - p - 1;
    let w = q.width.get();
    let data = q.data[start * w..(start + count) * w].to_vec();
    Ok((out, Blocks::from_vec(data, q.width)))
}
