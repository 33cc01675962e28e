//! Evaluating a tape: values and gradients over batches of points, and intervals over
//! boxes (which also resolve the min and max a box cannot change).
//!
//! A batch is evaluated operation by operation over columns of up to [`BATCH`] values,
//! so the inner loops are plain slices the compiler vectorizes; the columns are kept
//! between calls, so a call allocates nothing once they exist.

use super::expr::Op;
use super::interval::Interval;
use super::tape::{Choice, Tape};
use crate::math::DVec3;

/// The number of points one pass over the tape evaluates.
pub const BATCH: usize = 256;

/// A value and its gradient.
pub type Dual = [f64; 4];

/// Reusable working memory for evaluating tapes.
#[derive(Debug, Default)]
pub struct Evaluator {
    columns: Vec<Vec<f64>>,
    duals: Vec<Vec<Dual>>,
    intervals: Vec<Interval>,
    choices: Vec<Choice>,
}

impl Evaluator {
    /// A new evaluator (its columns grow on first use).
    pub fn new() -> Self {
        Self::default()
    }

    /// The field's values at `points` into `out` (the same length).
    pub fn values(&mut self, tape: &Tape, points: &[DVec3], out: &mut [f64]) {
        debug_assert_eq!(points.len(), out.len());
        if self.columns.len() < tape.slots {
            self.columns.resize_with(tape.slots, || vec![0.0; BATCH]);
        }
        let root = tape.slot[tape.len() - 1] as usize;
        for (p, o) in points.chunks(BATCH).zip(out.chunks_mut(BATCH)) {
            let n = p.len();
            for i in 0..tape.len() {
                let s = tape.slot[i] as usize;
                let [a, b] = tape.args[i].map(|k| tape.slot[k as usize] as usize);
                let mut col = std::mem::take(&mut self.columns[s]);
                let c = &mut col[..n];
                match tape.ops[i] {
                    Op::X => c.iter_mut().zip(p).for_each(|(c, p)| *c = p.x),
                    Op::Y => c.iter_mut().zip(p).for_each(|(c, p)| *c = p.y),
                    Op::Z => c.iter_mut().zip(p).for_each(|(c, p)| *c = p.z),
                    Op::Const(k) => c.fill(k),
                    op if op.arity() == 1 => {
                        let a = &self.columns[a][..n];
                        unary(op, c, a);
                    }
                    op => {
                        let (a, b) = (&self.columns[a][..n], &self.columns[b][..n]);
                        binary(op, c, a, b);
                    }
                }
                self.columns[s] = col;
            }
            o.copy_from_slice(&self.columns[root][..n]);
        }
    }

    /// The field's values and gradients at `points` into `out`.
    pub fn gradients(&mut self, tape: &Tape, points: &[DVec3], out: &mut [Dual]) {
        debug_assert_eq!(points.len(), out.len());
        if self.duals.len() < tape.slots {
            self.duals.resize_with(tape.slots, || vec![[0.0; 4]; BATCH]);
        }
        let root = tape.slot[tape.len() - 1] as usize;
        for (p, o) in points.chunks(BATCH).zip(out.chunks_mut(BATCH)) {
            let n = p.len();
            for i in 0..tape.len() {
                let s = tape.slot[i] as usize;
                let [a, b] = tape.args[i].map(|k| tape.slot[k as usize] as usize);
                let mut col = std::mem::take(&mut self.duals[s]);
                let c = &mut col[..n];
                match tape.ops[i] {
                    Op::X => c
                        .iter_mut()
                        .zip(p)
                        .for_each(|(c, p)| *c = [p.x, 1.0, 0.0, 0.0]),
                    Op::Y => c
                        .iter_mut()
                        .zip(p)
                        .for_each(|(c, p)| *c = [p.y, 0.0, 1.0, 0.0]),
                    Op::Z => c
                        .iter_mut()
                        .zip(p)
                        .for_each(|(c, p)| *c = [p.z, 0.0, 0.0, 1.0]),
                    Op::Const(k) => c.fill([k, 0.0, 0.0, 0.0]),
                    op if op.arity() == 1 => {
                        let a = &self.duals[a][..n];
                        c.iter_mut()
                            .zip(a)
                            .for_each(|(c, a)| *c = dual_unary(op, *a));
                    }
                    op => {
                        let (a, b) = (&self.duals[a][..n], &self.duals[b][..n]);
                        for j in 0..n {
                            c[j] = dual_binary(op, a[j], b[j]);
                        }
                    }
                }
                self.duals[s] = col;
            }
            o.copy_from_slice(&self.duals[root][..n]);
        }
    }

    /// The field's interval over the box `[lo, hi]`, and the tape simplified for the
    /// box (each min and max one operand wins throughout replaced by that operand), or
    /// `None` when nothing simplifies.
    pub fn interval(&mut self, tape: &Tape, lo: DVec3, hi: DVec3) -> (Interval, Option<Tape>) {
        let n = tape.len();
        self.intervals.clear();
        self.choices.clear();
        for i in 0..n {
            let [a, b] = tape.args[i].map(|k| k as usize);
            let mut choice = Choice::Both;
            let v = match tape.ops[i] {
                Op::X => Interval::new(lo.x, hi.x),
                Op::Y => Interval::new(lo.y, hi.y),
                Op::Z => Interval::new(lo.z, hi.z),
                Op::Const(c) => Interval::point(c),
                op if op.arity() == 1 => interval_unary(op, self.intervals[a]),
                op => {
                    let (x, y) = (self.intervals[a], self.intervals[b]);
                    match op {
                        Op::Min if x.hi < y.lo => choice = Choice::First,
                        Op::Min if y.hi < x.lo => choice = Choice::Second,
                        Op::Max if x.lo > y.hi => choice = Choice::First,
                        Op::Max if y.lo > x.hi => choice = Choice::Second,
                        _ => {}
                    }
                    match choice {
                        Choice::First => x,
                        Choice::Second => y,
                        Choice::Both => interval_binary(op, x, y),
                    }
                }
            };
            self.intervals.push(v);
            self.choices.push(choice);
        }
        (self.intervals[n - 1], tape.simplify(&self.choices))
    }
}

fn unary(op: Op, c: &mut [f64], a: &[f64]) {
    match op {
        Op::Neg => c.iter_mut().zip(a).for_each(|(c, a)| *c = -a),
        Op::Abs => c.iter_mut().zip(a).for_each(|(c, a)| *c = a.abs()),
        Op::Square => c.iter_mut().zip(a).for_each(|(c, a)| *c = a * a),
        Op::Sqrt => c
            .iter_mut()
            .zip(a)
            .for_each(|(c, a)| *c = a.max(0.0).sqrt()),
        op => c.iter_mut().zip(a).for_each(|(c, a)| *c = op.unary(*a)),
    }
}

fn binary(op: Op, c: &mut [f64], a: &[f64], b: &[f64]) {
    let it = c.iter_mut().zip(a.iter().zip(b));
    match op {
        Op::Add => it.for_each(|(c, (a, b))| *c = a + b),
        Op::Sub => it.for_each(|(c, (a, b))| *c = a - b),
        Op::Mul => it.for_each(|(c, (a, b))| *c = a * b),
        Op::Min => it.for_each(|(c, (a, b))| *c = a.min(*b)),
        Op::Max => it.for_each(|(c, (a, b))| *c = a.max(*b)),
        _ => it.for_each(|(c, _)| *c = f64::NAN),
    }
}

fn scale(d: Dual, v: f64, k: f64) -> Dual {
    [v, d[1] * k, d[2] * k, d[3] * k]
}

fn dual_unary(op: Op, a: Dual) -> Dual {
    let x = a[0];
    match op {
        Op::Neg => [-x, -a[1], -a[2], -a[3]],
        Op::Abs => scale(a, x.abs(), if x < 0.0 { -1.0 } else { 1.0 }),
        Op::Square => scale(a, x * x, 2.0 * x),
        Op::Sqrt => {
            let r = x.max(0.0).sqrt();
            // the gradient of a square root at zero is taken as zero (the mesher falls
            // back to the geometry there)
            scale(a, r, if r > 0.0 { 0.5 / r } else { 0.0 })
        }
        Op::Exp => {
            let e = x.exp();
            scale(a, e, e)
        }
        Op::Ln => scale(a, x.ln(), 1.0 / x),
        Op::Powi(n) => scale(a, x.powi(n), n as f64 * x.powi(n - 1)),
        Op::Falloff(f) => scale(a, f.value(x), if x > 0.0 { f.derivative(x) } else { 0.0 }),
        _ => [f64::NAN; 4],
    }
}

fn dual_binary(op: Op, a: Dual, b: Dual) -> Dual {
    match op {
        Op::Add => [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]],
        Op::Sub => [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]],
        Op::Mul => [
            a[0] * b[0],
            a[1] * b[0] + a[0] * b[1],
            a[2] * b[0] + a[0] * b[2],
            a[3] * b[0] + a[0] * b[3],
        ],
        // the winner's gradient (the first operand on a tie, as the value's min/max)
        Op::Min => {
            if b[0] < a[0] {
                b
            } else {
                a
            }
        }
        Op::Max => {
            if b[0] > a[0] {
                b
            } else {
                a
            }
        }
        _ => [f64::NAN; 4],
    }
}

fn interval_unary(op: Op, a: Interval) -> Interval {
    match op {
        Op::Neg => -a,
        Op::Abs => a.abs(),
        Op::Square => a.square(),
        Op::Sqrt => a.sqrt(),
        Op::Exp => a.exp(),
        Op::Ln => a.ln(),
        Op::Powi(n) => a.powi(n),
        Op::Falloff(f) => Interval::new(a.lo.max(0.0), a.hi.max(0.0)).decreasing(|s| f.value(s)),
        _ => Interval::new(f64::NAN, f64::NAN),
    }
}

fn interval_binary(op: Op, a: Interval, b: Interval) -> Interval {
    match op {
        Op::Add => a + b,
        Op::Sub => a - b,
        Op::Mul => a * b,
        Op::Min => a.min(b),
        Op::Max => a.max(b),
        _ => Interval::new(f64::NAN, f64::NAN),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::implicit::{Expr, Falloff};

    fn sample_points(n: usize) -> Vec<DVec3> {
        // a deterministic scatter over [-2, 2]^3
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut r = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        (0..n).map(|_| DVec3::new(r(), r(), r())).collect()
    }

    fn test_expr() -> Expr {
        let [x, y, z] = Expr::axes();
        let r2 = x.square() + y.square() + z.square();
        let blob = (&r2 + 0.5).falloff(Falloff::Wyvill { radius: 2.0 })
            + r2.falloff(Falloff::Nishimura { a: 1.0, b: 1.5 })
            + r2.falloff(Falloff::Blinn { a: 2.0, b: 0.3 });
        let d = (r2.sqrt() - 1.0)
            .max(&(z.abs() - 0.5))
            .min(&(x.powi(3) - &y));
        d * blob.exp() + (&x * &y).abs().ln()
    }

    #[test]
    fn batch_values_equal_pointwise_values_across_batches() {
        let t = Tape::new(&test_expr());
        let pts = sample_points(3 * BATCH + 17);
        let mut out = vec![0.0; pts.len()];
        let mut e = Evaluator::new();
        e.values(&t, &pts, &mut out);
        for (p, v) in pts.iter().zip(&out) {
            assert_eq!(v.to_bits(), t.value(*p).to_bits());
        }
    }

    #[test]
    fn gradients_match_central_differences() {
        let t = Tape::new(&test_expr());
        let pts = sample_points(300);
        let mut g = vec![[0.0; 4]; pts.len()];
        Evaluator::new().gradients(&t, &pts, &mut g);
        let h = 1e-6;
        let mut checked = 0;
        for (p, d) in pts.iter().zip(&g) {
            assert_eq!(d[0].to_bits(), t.value(*p).to_bits());
            let fd = [DVec3::X, DVec3::Y, DVec3::Z]
                .map(|a| (t.value(*p + a * h) - t.value(*p - a * h)) / (2.0 * h));
            // skip points within a step of a crease of min, max, abs or a falloff knot
            let kink = (0..3).any(|k| {
                let a = [DVec3::X, DVec3::Y, DVec3::Z][k];
                let one = (t.value(*p + a * h) - t.value(*p)) / h;
                let two = (t.value(*p) - t.value(*p - a * h)) / h;
                (one - two).abs() > 1e-3 * (1.0 + one.abs())
            });
            if kink {
                continue;
            }
            for k in 0..3 {
                assert!(
                    (fd[k] - d[k + 1]).abs() < 1e-5 * (1.0 + fd[k].abs()),
                    "{p} axis {k}"
                );
            }
            checked += 1;
        }
        assert!(checked > 250);
    }

    #[test]
    fn intervals_hold_the_values_and_simplified_tapes_agree_inside_their_box() {
        let t = Tape::new(&test_expr());
        let mut e = Evaluator::new();
        let mut simplified = 0;
        for (k, c) in sample_points(40).into_iter().enumerate() {
            let h = 0.05 * (1 + k % 7) as f64;
            let (lo, hi) = (c - DVec3::splat(h), c + DVec3::splat(h));
            let (iv, s) = e.interval(&t, lo, hi);
            let pts: Vec<DVec3> = (0..27)
                .map(|i| {
                    lo + (hi - lo) * DVec3::new((i % 3) as f64, (i / 3 % 3) as f64, (i / 9) as f64)
                        / 2.0
                })
                .collect();
            for p in &pts {
                let v = t.value(*p);
                if v.is_finite() {
                    assert!(
                        iv.lo <= v + 1e-12 && v <= iv.hi + 1e-12,
                        "{v} outside {iv:?}"
                    );
                }
                if let Some(s) = &s {
                    assert_eq!(s.value(*p).to_bits(), v.to_bits());
                }
            }
            if let Some(s) = s {
                assert!(s.len() < t.len());
                simplified += 1;
            }
        }
        assert!(simplified > 5);
    }
}
