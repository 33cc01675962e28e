//! Closed intervals of f64 and the arithmetic on them that the field evaluator needs.
//!
//! Every operation returns an interval holding the exact result for all points of its
//! operands (up to the rounding of the end points, which the mesher's sign margin
//! absorbs). It is what lets the mesher skip cells the surface cannot reach and drop the
//! branch of a min or max that cannot win over a region.

/// A closed interval `[lo, hi]`; `lo <= hi` unless one end is NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The lower end.
    pub lo: f64,
    /// The upper end.
    pub hi: f64,
}

impl Interval {
    /// The interval `[lo, hi]`.
    pub const fn new(lo: f64, hi: f64) -> Self {
        Interval { lo, hi }
    }

    /// The one-point interval.
    pub const fn point(v: f64) -> Self {
        Interval { lo: v, hi: v }
    }

    /// Whether `v` lies in the interval.
    pub fn contains(self, v: f64) -> bool {
        self.lo <= v && v <= self.hi
    }

    /// The pointwise minimum.
    pub fn min(self, o: Self) -> Self {
        Interval::new(self.lo.min(o.lo), self.hi.min(o.hi))
    }

    /// The pointwise maximum.
    pub fn max(self, o: Self) -> Self {
        Interval::new(self.lo.max(o.lo), self.hi.max(o.hi))
    }

    /// The absolute value.
    pub fn abs(self) -> Self {
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            -self
        } else {
            Interval::new(0.0, self.hi.max(-self.lo))
        }
    }

    /// The square.
    pub fn square(self) -> Self {
        let a = self.abs();
        Interval::new(a.lo * a.lo, a.hi * a.hi)
    }

    /// The integer power `n >= 0`.
    pub fn powi(self, n: i32) -> Self {
        if n % 2 == 0 {
            let a = self.abs();
            Interval::new(a.lo.powi(n), a.hi.powi(n))
        } else {
            Interval::new(self.lo.powi(n), self.hi.powi(n))
        }
    }

    /// The square root of the part at or above zero (the evaluator's square root clamps
    /// negative arguments to zero).
    pub fn sqrt(self) -> Self {
        Interval::new(self.lo.max(0.0).sqrt(), self.hi.max(0.0).sqrt())
    }

    /// The exponential.
    pub fn exp(self) -> Self {
        Interval::new(self.lo.exp(), self.hi.exp())
    }

    /// The natural logarithm (of arguments above zero).
    pub fn ln(self) -> Self {
        Interval::new(self.lo.ln(), self.hi.ln())
    }

    /// The image under a function that does not increase.
    pub fn decreasing(self, f: impl Fn(f64) -> f64) -> Self {
        Interval::new(f(self.hi), f(self.lo))
    }
}

impl std::ops::Add for Interval {
    type Output = Interval;
    fn add(self, o: Self) -> Self {
        Interval::new(self.lo + o.lo, self.hi + o.hi)
    }
}

impl std::ops::Sub for Interval {
    type Output = Interval;
    fn sub(self, o: Self) -> Self {
        Interval::new(self.lo - o.hi, self.hi - o.lo)
    }
}

impl std::ops::Mul for Interval {
    type Output = Interval;
    fn mul(self, o: Self) -> Self {
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        Interval::new(
            p.iter().copied().fold(f64::INFINITY, f64::min),
            p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }
}

impl std::ops::Neg for Interval {
    type Output = Interval;
    fn neg(self) -> Self {
        Interval::new(-self.hi, -self.lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each operation's interval holds the operation's value at sampled points of its
    /// operands.
    #[test]
    fn intervals_hold_every_pointwise_result() {
        let a = Interval::new(-1.5, 2.0);
        let b = Interval::new(-3.0, -0.5);
        let pts = |i: Interval| (0..=20).map(move |k| i.lo + (i.hi - i.lo) * k as f64 / 20.0);
        for x in pts(a) {
            assert!(a.abs().contains(x.abs()));
            assert!(a.square().contains(x * x));
            assert!(a.powi(3).contains(x.powi(3)));
            assert!(a.powi(4).contains(x.powi(4)));
            assert!(a.sqrt().contains(x.max(0.0).sqrt()));
            assert!(a.exp().contains(x.exp()));
            assert!((-a).contains(-x));
            for y in pts(b) {
                assert!((a + b).contains(x + y));
                assert!((a - b).contains(x - y));
                assert!((a * b).contains(x * y));
                assert!(a.min(b).contains(x.min(y)));
                assert!(a.max(b).contains(x.max(y)));
            }
        }
        assert_eq!(a.square(), Interval::new(0.0, 4.0));
        assert_eq!(b.abs(), Interval::new(0.5, 3.0));
    }
}
