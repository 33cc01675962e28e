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
    // one pass without branches finds whether any is; only then is the first looked for
    let pairs = || ub[p + 1..].iter().zip(&ub);
    if !pairs().fold(false, |any, (u, v)| any | (u == v)) {
        return Ok(KnotVector::from_trusted(ub, p));
    }
    if let Some(i) = pairs().position(|(u, v)| u == v).map(|t| t + p + 1) {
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
/// order, so the same bits. Cubics, the most common curves, are scheduled differently
/// ([`refine_cubic`]); other degrees take the general loop.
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

/// New knots that A5.4 inserts one after another without copying an old control point
/// between them: they lie in one span of the old knots.
struct Run {
    /// Old control points (and knots) A5.4 copies before the run's first new knot.
    copies: usize,
    /// The run's new knots, `x[new]`, inserted from the last.
    new: std::ops::Range<usize>,
    /// A5.4's `i` during the run: the old knots `knots[i - 2 ..= i]` are its blends'.
    i: usize,
    /// A5.4's `k` at the run's last new knot, where the run's knots go in `ub`.
    k: usize,
}

/// A5.4's knot merge on its own: fills the refined vector `ub` and returns its runs, in
/// the order A5.4 meets them (from the last new knot down). It reads only knots, so it
/// can run ahead of the blends.
fn merge_runs(knots: &[f64], a: usize, b: usize, x: &[f64], ub: &mut [f64]) -> Vec<Run> {
    let p = 3;
    let mut runs = Vec::new();
    let (mut i, mut k) = (b + p - 1, b + p + x.len() - 1);
    let mut end = x.len();
    while end > 0 {
        let mut copies = 0;
        while x[end - 1] <= knots[i] && i > a {
            ub[k] = knots[i];
            k -= 1;
            i -= 1;
            copies += 1;
        }
        // the inner loop stays idle for every new knot above knots[i], and for all
        // that remain once it has reached `a`
        let first = if i == a {
            0
        } else {
            // a scan, not a bisection: it costs no more than the run's blends, and
            // short runs are common
            x[..end]
                .iter()
                .rposition(|&v| v <= knots[i])
                .map_or(0, |t| t + 1)
        };
        let len = end - first;
        ub[k + 1 - len..=k].copy_from_slice(&x[first..end]);
        runs.push(Run {
            copies,
            new: first..end,
            i,
            k,
        });
        k -= len;
        end = first;
    }
    runs
}

/// A5.4 for a cubic (checked knots `x`, not empty), scheduled in two passes so that
/// neither waits on the other: first the knot merge ([`merge_runs`]); then per run, its
/// blend ratios for all of its knots at once (independent divisions, which vectorize;
/// one knot at a time, the divider's throughput bounded the loop), then its blends.
/// The blends work on a window of new control points `q[k - 3 ..= k]` held in
/// `w1 ..= w4`, so that they stay in registers from one new knot to the next: the point
/// leaving the window's top is final and is stored; the one entering at its bottom is
/// an old control point (A5.4's copies) or the bottom one before the blends.
fn refine_cubic<H: ControlPoint>(knots: &[f64], pts: &[H], x: &[f64]) -> (Vec<f64>, Vec<H>) {
    let p = 3;
    let n = pts.len() - 1;
    let r = x.len() - 1;
    let (a, b, mut ub) = unmoved_ends(p, knots, n, x);
    let runs = merge_runs(knots, a, b, x, &mut ub);
    let mut q = vec![H::ZERO; n + r + 2];
    q[..=a - p].copy_from_slice(&pts[..=a - p]);
    q[b + r..=n + r + 1].copy_from_slice(&pts[b - 1..=n]);
    let mut i = b + p - 1;
    let mut k = b + p + r;
    // the window's points above the new ones may lie past the end: never read there
    let at = |q: &[H], t: usize| q.get(t).copied().unwrap_or(H::ZERO);
    let (mut w1, mut w2, mut w3, mut w4) = (at(&q, k - 3), at(&q, k - 2), at(&q, k - 1), at(&q, k));
    let longest = runs.iter().map(|run| run.new.len()).max().unwrap_or(0);
    // per blend l: the numerators ub[k + l] - x[j] (zero means a copy) and the ratios
    let mut numerators = vec![0.0; 3 * longest];
    let mut ratios = vec![0.0; 3 * longest];
    for run in &runs {
        for _ in 0..run.copies {
            if let Some(top) = q.get_mut(k) {
                *top = w4;
            }
            (w4, w3, w2, w1) = (w3, w2, w1, pts[i - p - 1]);
            k -= 1;
            i -= 1;
        }
        let new = &x[run.new.clone()];
        // the run's knot new[s] is at k = base + s, so its ub[k + l] are contiguous in s
        let base = run.k + 1 - new.len();
        for (l, (num, ratio)) in numerators
            .chunks_exact_mut(longest)
            .zip(ratios.chunks_exact_mut(longest))
            .enumerate()
        {
            let above = &ub[base + l + 1..base + l + 1 + new.len()];
            let below = knots[run.i - 2 + l];
            for ((nm, ra), (&u, &xj)) in num
                .iter_mut()
                .zip(ratio.iter_mut())
                .zip(above.iter().zip(new))
            {
                *nm = u - xj;
                *ra = (u - xj) / (u - below);
            }
        }
        let [n1, n2, n3] = [0, 1, 2].map(|l| &numerators[l * longest..(l + 1) * longest]);
        let [r1, r2, r3] = [0, 1, 2].map(|l| &ratios[l * longest..(l + 1) * longest]);
        for s in (0..new.len()).rev() {
            let bottom = w1;
            // A5.4's three blends; a zero numerator (the new knot on ub[k + l]) copies,
            // chosen between values so that the window stays in registers
            let (a1, a2, a3) = (r1[s], r2[s], r3[s]);
            let b1 = w1 * a1 + w2 * (1.0 - a1);
            w1 = if n1[s] == 0.0 { w2 } else { b1 };
            let b2 = w2 * a2 + w3 * (1.0 - a2);
            w2 = if n2[s] == 0.0 { w3 } else { b2 };
            let b3 = w3 * a3 + w4 * (1.0 - a3);
            w3 = if n3[s] == 0.0 { w4 } else { b3 };
            if let Some(top) = q.get_mut(k) {
                *top = w4;
            }
            (w4, w3, w2, w1) = (w3, w2, w1, bottom);
            k -= 1;
        }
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

    use crate::math::stream::Stream;

    #[test]
    fn the_cubic_schedule_gives_the_bits_of_a5_4() {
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
            // new knots: random, some on existing knots and on the domain's ends; one
            // case in five has many, so that runs in one span grow long
            let many = if case % 5 == 0 { 9 } else { 1 };
            let mut x: Vec<f64> = (0..(case % 23) * many)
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
            let scheduled = refine_curve_knots(p, &knots, &pts, &x);
            match (generic, scheduled) {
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
        // enough cubics go through the schedule (the other degrees take the loop itself)
        assert!(compared > 100, "{compared}");
    }
}
