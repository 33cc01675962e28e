//! Knot vectors: validated, non-decreasing sequences with bounded multiplicities.

use crate::{Error, Result};

/// The most knots a constructor generates from a count (100 million, 800 MB): a larger
/// count is taken as bad input rather than an allocation to attempt.
pub const MAX_GENERATED_KNOTS: usize = 100_000_000;

/// A validated knot vector for a B-spline of a given degree.
///
/// Invariants (checked by [`KnotVector::new`]): every knot finite, the sequence
/// non-decreasing, no knot of multiplicity above `degree + 1`, at least `2 (degree + 1)`
/// knots, and a non-empty parameter domain `[u_p, u_{m-p}]`.
///
/// ```
/// use knotwork::nurbs::KnotVector;
/// let k = KnotVector::new(vec![0., 0., 0., 0.5, 1., 1., 1.], 2).unwrap();
/// assert_eq!(k.control_point_count(), 4);
/// assert_eq!(k.find_span(0.7), 3);
/// assert!(k.is_clamped());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KnotVector {
    knots: Vec<f64>,
    degree: usize,
}

impl KnotVector {
    /// Validates `knots` for a spline of `degree`.
    pub fn new(knots: Vec<f64>, degree: usize) -> Result<Self> {
        check_degree(degree)?;
        for (index, &value) in knots.iter().enumerate() {
            if !value.is_finite() {
                return Err(Error::KnotNotFinite { index, value });
            }
        }
        let mut run = 1;
        for index in 1..knots.len() {
            let (previous, value) = (knots[index - 1], knots[index]);
            if value < previous {
                return Err(Error::KnotsDecreasing {
                    index,
                    previous,
                    value,
                });
            }
            run = if value == previous { run + 1 } else { 1 };
            if run > degree + 1 {
                return Err(Error::KnotMultiplicityTooHigh {
                    index,
                    value,
                    multiplicity: run,
                    max: degree + 1,
                });
            }
        }
        if knots.len() < 2 * (degree + 1) {
            return Err(Error::TooFewControlPoints {
                degree,
                count: knots.len().saturating_sub(degree + 1),
            });
        }
        let k = KnotVector { knots, degree };
        let (start, end) = k.domain();
        if end <= start {
            return Err(Error::EmptyDomain { start, end });
        }
        Ok(k)
    }

    /// Validates `knots` for `count` control points of `degree`; a vector two knots short
    /// (the openNURBS convention) gets [`Error::KnotVectorTwoShort`].
    pub fn for_control_points(knots: Vec<f64>, degree: usize, count: usize) -> Result<Self> {
        check_degree(degree)?;
        if count < degree + 1 {
            return Err(Error::TooFewControlPoints { degree, count });
        }
        // A count near usize::MAX cannot match any knot slice: report the mismatch.
        let expected = count.saturating_add(degree + 1);
        if knots.len() + 2 == expected {
            return Err(Error::KnotVectorTwoShort {
                expected,
                found: knots.len(),
            });
        }
        if knots.len() != expected {
            return Err(Error::KnotCountMismatch {
                expected,
                found: knots.len(),
                count,
                degree,
            });
        }
        Self::new(knots, degree)
    }

    /// Clamped knots on `[0, 1]` with `spans` equal spans: `degree + 1` zeros, `k / spans`
    /// for `k = 1..spans`, `degree + 1` ones.
    pub fn clamped_uniform(degree: usize, spans: usize) -> Result<Self> {
        if degree == 0 || degree > super::basis::MAX_DEGREE {
            return Self::new(vec![], degree);
        }
        if spans > MAX_GENERATED_KNOTS {
            return Err(Error::TooLarge {
                what: "knot spans",
                count: spans,
                max: MAX_GENERATED_KNOTS,
            });
        }
        let spans = spans.max(1);
        let mut k = vec![0.0; degree + 1];
        k.extend((1..spans).map(|s| s as f64 / spans as f64));
        k.extend(std::iter::repeat_n(1.0, degree + 1));
        Self::new(k, degree)
    }

    /// Uniform (unclamped) knots `0, 1, 2, ...` for `count` control points.
    pub fn uniform(degree: usize, count: usize) -> Result<Self> {
        if degree == 0 || degree > super::basis::MAX_DEGREE || count < degree + 1 {
            return Self::for_control_points(vec![], degree, count);
        }
        if count > MAX_GENERATED_KNOTS {
            return Err(Error::TooLarge {
                what: "control points",
                count,
                max: MAX_GENERATED_KNOTS,
            });
        }
        Self::for_control_points(
            (0..count + degree + 1).map(|i| i as f64).collect(),
            degree,
            count,
        )
    }

    /// Builds the vector without validation. Only for algorithms whose output keeps the
    /// invariants by construction (insertion, refinement, elevation of a valid vector).
    pub(crate) fn from_trusted(knots: Vec<f64>, degree: usize) -> Self {
        debug_assert!(KnotVector::new(knots.clone(), degree).is_ok());
        KnotVector { knots, degree }
    }

    /// The knots, all of them (flat form, repeated values repeated).
    #[inline]
    pub fn as_slice(&self) -> &[f64] {
        &self.knots
    }

    /// The degree this vector was validated for.
    #[inline]
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Number of knots.
    #[inline]
    pub fn len(&self) -> usize {
        self.knots.len()
    }

    /// Always false: a valid vector has at least `2 (degree + 1)` knots.
    pub fn is_empty(&self) -> bool {
        self.knots.is_empty()
    }

    /// The number of control points this vector carries: `len - degree - 1`.
    #[inline]
    pub fn control_point_count(&self) -> usize {
        self.knots.len() - self.degree - 1
    }

    /// The parameter domain `[u_p, u_{n+1}]` where the basis sums to one.
    #[inline]
    pub fn domain(&self) -> (f64, f64) {
        (
            self.knots[self.degree],
            self.knots[self.knots.len() - self.degree - 1],
        )
    }

    /// True when both ends have multiplicity `degree + 1`.
    pub fn is_clamped(&self) -> bool {
        self.is_clamped_start() && self.is_clamped_end()
    }

    /// True when the first `degree + 1` knots are equal.
    pub fn is_clamped_start(&self) -> bool {
        self.knots[..=self.degree]
            .iter()
            .all(|&k| k == self.knots[0])
    }

    /// True when the last `degree + 1` knots are equal.
    pub fn is_clamped_end(&self) -> bool {
        let m = self.knots.len();
        self.knots[m - self.degree - 1..]
            .iter()
            .all(|&k| k == self.knots[m - 1])
    }

    /// The knot span index `i` with `u_i <= u < u_{i+1}`, restricted to the domain: the
    /// last span for `u` at the end (The NURBS Book, A2.1, by binary search). Parameters
    /// outside the domain map to the first or last span.
    #[inline]
    pub fn find_span(&self, u: f64) -> usize {
        find_span(&self.knots, self.degree, u)
    }

    /// How many times `u` occurs in the vector.
    pub fn multiplicity(&self, u: f64) -> usize {
        self.knots.iter().filter(|&&k| k == u).count()
    }

    /// The distinct knot values with their multiplicities (OCCT's Knots/Mults form).
    pub fn distinct(&self) -> Vec<(f64, usize)> {
        let mut out: Vec<(f64, usize)> = Vec::new();
        for &k in &self.knots {
            match out.last_mut() {
                Some((v, m)) if *v == k => *m += 1,
                _ => out.push((k, 1)),
            }
        }
        out
    }

    /// Knot values strictly inside the domain, each once.
    pub fn interior_breakpoints(&self) -> Vec<f64> {
        let (a, b) = self.domain();
        self.distinct()
            .into_iter()
            .map(|(v, _)| v)
            .filter(|&v| v > a && v < b)
            .collect()
    }

    /// Checks that `u` is finite and within the domain (`PARAMETER_SLACK` outside it
    /// counts as its end).
    pub fn check_parameter(&self, u: f64) -> Result<()> {
        if !u.is_finite() {
            return Err(Error::ParameterNotFinite { value: u });
        }
        let (start, end) = self.domain();
        // parameters computed from the domain's ends (a file's 10.000000000000002 for
        // 10) are the ends within rounding: evaluation clamps them to the end span
        let slack = PARAMETER_SLACK * start.abs().max(end.abs()).max(1.0);
        if u < start - slack || u > end + slack {
            return Err(Error::ParameterOutOfDomain {
                value: u,
                start,
                end,
            });
        }
        Ok(())
    }
}

/// How far outside its domain (relative to the domain's magnitude, at least 1) a
/// parameter is still taken for the domain's end: a few units of rounding.
pub const PARAMETER_SLACK: f64 = 1e-12;

/// A degree the kernel supports: `1..=MAX_DEGREE`.
pub(crate) fn check_degree(degree: usize) -> Result<()> {
    if degree == 0 {
        return Err(Error::DegreeZero);
    }
    if degree > super::basis::MAX_DEGREE {
        return Err(Error::DegreeTooHigh {
            degree,
            max: super::basis::MAX_DEGREE,
        });
    }
    Ok(())
}

/// Span search on a raw knot slice (The NURBS Book, A2.1), binary search.
#[inline]
pub(crate) fn find_span(knots: &[f64], degree: usize, u: f64) -> usize {
    let n = knots.len() - degree - 2; // last control point index
    if u >= knots[n + 1] {
        // The end of the domain belongs to the last non-empty span.
        let mut s = n;
        while s > degree && knots[s] == knots[s + 1] {
            s -= 1;
        }
        return s;
    }
    if u <= knots[degree] {
        let mut s = degree;
        while s < n && knots[s + 1] <= u {
            s += 1;
        }
        return s;
    }
    // the last of knots[degree ..= n] at or below u (knots[degree] < u < knots[n + 1]),
    // halving without branches: evaluation at scattered parameters (projection,
    // meshing) would mispredict about every other step of a branching bisection
    let (mut lo, mut len) = (degree, n + 1 - degree);
    while len > 1 {
        let half = len / 2;
        // arithmetic rather than a select, which the compiler makes a branch again
        lo += half * usize::from(knots[lo + half] <= u);
        len -= half;
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_span_is_the_last_knot_at_or_below_the_parameter() {
        // clamped vectors with repeated interior knots; parameters on and between knots
        let mut stream = crate::math::stream::Stream(3);
        let mut next = || stream.next();
        for case in 0..400 {
            let p = 1 + case % 5;
            let mut k = vec![0.0; p + 1];
            let mut t = 0.0;
            for _ in 0..case % 17 {
                if t == 0.0 || next() > 0.3 {
                    t += 0.1 + next();
                }
                if k.iter().rev().take_while(|&&x| x == t).count() < p {
                    k.push(t);
                }
            }
            let end = t + 0.1 + next();
            k.extend(std::iter::repeat_n(end, p + 1));
            let n = k.len() - p - 2;
            for j in 0..60 {
                let u = if j % 4 == 0 {
                    k[(j / 4) % k.len()]
                } else {
                    end * next()
                };
                let s = find_span(&k, p, u);
                let expected = if u >= k[n + 1] {
                    (p..=n).rev().find(|&s| k[s] < k[s + 1]).unwrap_or(p)
                } else {
                    (p..=n).rev().find(|&s| k[s] <= u).unwrap_or(p)
                };
                assert_eq!(s, expected, "case {case}: {k:?} at {u}");
                assert!(k[s] < k[s + 1], "case {case}: an empty span {s}");
            }
        }
    }

    #[test]
    fn rejects_bad_vectors() {
        assert!(matches!(
            KnotVector::new(vec![0., 0., 1., 0.5], 1),
            Err(Error::KnotsDecreasing { index: 3, .. })
        ));
        assert!(matches!(
            KnotVector::new(vec![0., 0., 0., 1., 1.], 1),
            Err(Error::KnotMultiplicityTooHigh { index: 2, .. })
        ));
        assert!(matches!(
            KnotVector::new(vec![0., f64::NAN, 1., 1.], 1),
            Err(Error::KnotNotFinite { index: 1, .. })
        ));
        assert!(matches!(
            KnotVector::new(vec![0., 0., 0., 0.], 1),
            Err(Error::KnotMultiplicityTooHigh { .. })
        ));
        assert!(matches!(
            KnotVector::new(vec![1., 1., 1., 1.], 3),
            Err(Error::TooFewControlPoints { .. })
        ));
        assert!(matches!(
            // openNURBS stores 0,0,0.5,1,1 for this quadratic: the end knots are implied
            KnotVector::for_control_points(vec![0., 0., 0.5, 1., 1.], 2, 4),
            Err(Error::KnotVectorTwoShort {
                expected: 7,
                found: 5
            })
        ));
        assert!(matches!(
            KnotVector::for_control_points(vec![0., 0., 1., 1.], 1, 3),
            Err(Error::KnotCountMismatch { .. })
        ));
    }

    #[test]
    fn spans() {
        let k = KnotVector::new(vec![0., 0., 0., 1., 2., 2., 3., 4., 4., 4.], 2).unwrap();
        assert_eq!(k.find_span(0.0), 2);
        assert_eq!(k.find_span(0.5), 2);
        assert_eq!(k.find_span(1.0), 3);
        assert_eq!(k.find_span(2.0), 5);
        assert_eq!(k.find_span(3.99), 6);
        assert_eq!(k.find_span(4.0), 6);
        assert_eq!(
            k.distinct(),
            vec![(0., 3), (1., 1), (2., 2), (3., 1), (4., 3)]
        );
        assert!(k.is_clamped());
        let u = KnotVector::uniform(3, 6).unwrap();
        assert!(!u.is_clamped());
        assert_eq!(u.domain(), (3.0, 6.0));
        assert_eq!(u.find_span(6.0), 5);
    }
}
