//! Knot refinement: inserting many knots at once (The NURBS Book, A5.4).

use super::blocks::{Blocks, One, Width};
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
    if x.is_empty() {
        return Ok((KnotVector::new(knots.to_vec(), p)?, pts.clone()));
    }
    check_new_knots(knots, p, n, x)?;
    let r = x.len() - 1;
    let (a, b, mut ub) = unmoved_ends(p, knots, n, x);
    let mut q = Blocks::zeros(n + r + 2, pts.width);
    for j in 0..=a - p {
        q.set(j, pts.block(j));
    }
    for j in b - 1..=n {
        q.set(j + r + 1, pts.block(j));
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
    Ok((checked_knots(ub, p)?, q))
}

/// A5.4's start: the spans `a` and `b - 1` of the first and last new knot, and the
/// refined knot vector with the knots below and above them copied in (the rest is
/// filled by the loop).
fn unmoved_ends(p: usize, knots: &[f64], n: usize, x: &[f64]) -> (usize, usize, Vec<f64>) {
    let (m, r) = (n + p + 1, x.len() - 1);
    let a = find_span(knots, p, x[0]);
    let b = find_span(knots, p, x[r]) + 1;
    let mut ub = vec![0.0; m + r + 2];
    ub[..=a].copy_from_slice(&knots[..=a]);
    ub[b + p + r + 1..=m + r + 1].copy_from_slice(&knots[b + p..=m]);
    (a, b, ub)
}

/// Refuses new knots that are not finite, leave the domain or are out of order. One
/// pass without branches finds whether any is; only then is the first one looked for.
fn check_new_knots(knots: &[f64], p: usize, n: usize, x: &[f64]) -> Result<()> {
    let (start, end) = (knots[p], knots[n + 1]);
    let mut previous = start;
    let mut bad = false;
    for &v in x {
        // NaN fails every comparison, so `!(..)` catches it with the infinities
        bad |= !(v >= start && v <= end && v >= previous);
        previous = v;
    }
    if !bad {
        return Ok(());
    }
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
    Ok(())
}

/// The refined knot vector, once its multiplicities are checked: the merge keeps it
/// sorted and finite, and only a multiplicity can overflow, which in a sorted vector is
/// a knot equal to the one `p + 1` places before it.
fn checked_knots(ub: Vec<f64>, p: usize) -> Result<KnotVector> {
    if let Some(i) = (p + 1..ub.len()).find(|&i| ub[i] == ub[i - p - 1]) {
        return Err(Error::KnotMultiplicityTooHigh {
            index: i,
            value: ub[i],
            multiplicity: p + 2,
            max: p + 1,
        });
    }
    Ok(KnotVector::from_trusted(ub, p))
}

/// Knot refinement of a curve: [`refine_knots`] with the same arithmetic in the same
/// order, so the same bits. For cubics, the most common curves, the five control points
/// A5.4 works on stay in registers as a window sliding down the new control points,
/// instead of passing through memory from one inserted knot to the next (its latency
/// bounded the loop); other degrees take the general loop.
pub(crate) fn refine_curve_knots<H: ControlPoint>(
    p: usize,
    knots: &[f64],
    pts: &[H],
    x: &[f64],
) -> Result<(KnotVector, Vec<H>)> {
    if p != 3 || x.is_empty() {
        let (k, q) = refine_knots(p, knots, &Blocks::from_vec(pts.to_vec(), One), x)?;
        return Ok((k, q.data));
    }
    check_new_knots(knots, p, pts.len() - 1, x)?;
    let (ub, q) = refine_cubic(knots, pts, x);
    Ok((checked_knots(ub, p)?, q))
}

/// A5.4 for a cubic (checked knots `x`, not empty), with its window of new control
/// points `q[k - 3 ..= k]` held in `w1 ..= w4`: the point leaving the window's top is
/// final and is stored; the one entering at its bottom is an old control point (A5.4's
/// copies) or the bottom one before the blends.
fn refine_cubic<H: ControlPoint>(knots: &[f64], pts: &[H], x: &[f64]) -> (Vec<f64>, Vec<H>) {
    let p = 3;
    let n = pts.len() - 1;
    let r = x.len() - 1;
    let (a, b, mut ub) = unmoved_ends(p, knots, n, x);
    let mut q = vec![H::ZERO; n + r + 2];
    q[..=a - p].copy_from_slice(&pts[..=a - p]);
    q[b + r..=n + r + 1].copy_from_slice(&pts[b - 1..=n]);
    let mut i = b + p - 1;
    let mut k = b + p + r;
    // the window's points above the new ones may lie past the end: never read there
    let at = |q: &[H], t: usize| q.get(t).copied().unwrap_or(H::ZERO);
    let (mut w1, mut w2, mut w3, mut w4) = (at(&q, k - 3), at(&q, k - 2), at(&q, k - 1), at(&q, k));
    for j in (0..=r).rev() {
        let xj = x[j];
        while xj <= knots[i] && i > a {
            ub[k] = knots[i];
            if let Some(top) = q.get_mut(k) {
                *top = w4;
            }
            (w4, w3, w2, w1) = (w3, w2, w1, pts[i - p - 1]);
            k -= 1;
            i -= 1;
        }
        let bottom = w1;
        // A5.4's three blends; a zero numerator (the new knot on ub[k + l]) copies,
        // chosen between values so that the window stays in registers
        let n1 = ub[k + 1] - xj;
        let a1 = n1 / (ub[k + 1] - knots[i - 2]);
        let n2 = ub[k + 2] - xj;
        let a2 = n2 / (ub[k + 2] - knots[i - 1]);
        let n3 = ub[k + 3] - xj;
        let a3 = n3 / (ub[k + 3] - knots[i]);
        let b1 = w1 * a1 + w2 * (1.0 - a1);
        w1 = if n1 == 0.0 { w2 } else { b1 };
        let b2 = w2 * a2 + w3 * (1.0 - a2);
        w2 = if n2 == 0.0 { w3 } else { b2 };
        let b3 = w3 * a3 + w4 * (1.0 - a3);
        w3 = if n3 == 0.0 { w4 } else { b3 };
        ub[k] = xj;
        if let Some(top) = q.get_mut(k) {
            *top = w4;
        }
        (w4, w3, w2, w1) = (w3, w2, w1, bottom);
        k -= 1;
    }
    // what is left in the window, q[k - 3 ..= k], was written by the last knot's step
    for (t, v) in [w1, w2, w3, w4].into_iter().enumerate() {
        q[k + t - 3] = v;
    }
    (ub, q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec4;

    /// A pseudo-random stream in [0, 1) (a fixed LCG: the cases are the same every run).
    struct Stream(u64);
    impl Stream {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn the_window_gives_the_bits_of_a5_4() {
        let mut s = Stream(7);
        let mut compared = 0;
        for case in 0..1800 {
            let p = 1 + case % 6;
            let count = p + 1 + (case / 6) % 9;
            // clamped knots, some interior ones repeated
            let mut knots = vec![0.0; p + 1];
            let interior = count - p - 1;
            let mut t = 0.0;
            for _ in 0..interior {
                if s.next() > 0.25 || t == 0.0 {
                    t += 0.1 + s.next();
                }
                knots.push(t);
            }
            let end = t + 0.1 + s.next();
            knots.extend(std::iter::repeat_n(end, p + 1));
            let kv = KnotVector::new(knots.clone(), p);
            if kv.is_err() {
                continue;
            }
            let pts: Vec<DVec4> = (0..count)
                .map(|_| DVec4::new(s.next(), s.next(), s.next(), 0.5 + s.next()))
                .collect();
            // new knots: random, some on existing knots and on the domain's ends
            let mut x: Vec<f64> = (0..(case % 23))
                .map(|_| match (s.next() * 40.0) as u32 {
                    0 => 0.0,
                    1 => end,
                    2..=5 => knots[p + 1 + (s.next() * interior as f64) as usize % interior.max(1)],
                    _ => s.next() * end,
                })
                .collect();
            x.sort_by(f64::total_cmp);
            let blocks = Blocks::from_vec(pts.clone(), One);
            let generic = refine_knots(p, &knots, &blocks, &x);
            let window = refine_curve_knots(p, &knots, &pts, &x);
            match (generic, window) {
                (Ok((k1, q1)), Ok((k2, q2))) => {
                    compared += usize::from(p == 3 && !x.is_empty());
                    assert_eq!(k1.as_slice(), k2.as_slice(), "case {case}");
                    assert_eq!(q1.data.len(), q2.len(), "case {case}");
                    for (a, b) in q1.data.iter().zip(&q2) {
                        assert_eq!(
                            a.to_array().map(f64::to_bits),
                            b.to_array().map(f64::to_bits),
                            "case {case}"
                        );
                    }
                }
                (Err(e1), Err(e2)) => assert_eq!(e1.to_string(), e2.to_string(), "case {case}"),
                (g, w) => panic!("case {case}: {:?} vs {:?}", g.is_ok(), w.is_ok()),
            }
        }
        // enough cubics go through the window (the other degrees take the loop itself)
        assert!(compared > 100, "{compared}");
    }
}
