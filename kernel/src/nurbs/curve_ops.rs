//! Knot and degree operations on curves: insertion, refinement, removal, elevation,
//! clamping, splitting, Bezier decomposition, reversal, reparametrization.

use super::blocks::{Blocks, One};
use super::clamp::clamp;
use super::curve::NurbsCurve;
use super::elevate::elevate_degree;
use super::insert::{insert_knot, span_and_multiplicity};
use super::knots::KnotVector;
use super::refine::refine_curve_knots;
use super::remove::{homogeneous_tolerance, remove_knot};
use super::split::split;
use crate::math::{Homogeneous, Tolerance};
use crate::{Error, Result};

impl<H: Homogeneous> NurbsCurve<H> {
    fn blocks(&self) -> Blocks<H, One> {
        Blocks::from_vec(self.points.clone(), One)
    }

    fn with(knots: Vec<f64>, degree: usize, pts: Blocks<H, One>) -> Result<Self> {
        Ok(NurbsCurve::from_parts(
            KnotVector::new(knots, degree)?,
            pts.data,
        ))
    }

    /// Inserts `u` `times` times (The NURBS Book, A5.1). The geometry is unchanged.
    pub fn insert_knot(&self, u: f64, times: usize) -> Result<Self> {
        let p = self.degree();
        let (k, q) = insert_knot(p, self.knots.as_slice(), &self.blocks(), u, times)?;
        Self::with(k, p, q)
    }

    /// Inserts all of the sorted knots `x` at once (A5.4). The geometry is unchanged.
    pub fn refine_knots(&self, x: &[f64]) -> Result<Self> {
        let (k, q) = refine_curve_knots(self.degree(), self.knots.as_slice(), &self.points, x)?;
        Ok(NurbsCurve::from_parts(k, q))
    }

    /// Removes the interior knot `u` up to `times` times while the curve moves by no more
    /// than `tolerance` (A5.8, with the homogeneous bound of eq. 5.30). Returns the curve
    /// and the number of removals made; [`Error::KnotRemovalFailed`] when none was possible.
    pub fn remove_knot(&self, u: f64, times: usize, tolerance: Tolerance) -> Result<(Self, usize)> {
        let p = self.degree();
        let k = self.knots.as_slice();
        let (a, b) = self.domain();
        if !(u > a && u < b) {
            return Err(Error::NotAnInteriorKnot { value: u });
        }
        let (r, s) = span_and_multiplicity(k, u);
        if s == 0 {
            return Err(Error::NotAnInteriorKnot { value: u });
        }
        let tol = homogeneous_tolerance(&self.points, tolerance.get());
        let (t, knots, pts) = remove_knot(p, k, &self.blocks(), u, r, s, times.min(s), tol);
        if t == 0 {
            return Err(Error::KnotRemovalFailed {
                value: u,
                requested: times,
                removed: 0,
                tolerance: tolerance.get(),
            });
        }
        Ok((Self::with(knots, p, pts)?, t))
    }

    /// The same curve with both ends clamped (end knots of multiplicity `p + 1`), the
    /// domain and geometry unchanged.
    pub fn clamped(&self) -> Result<Self> {
        if self.knots.is_clamped() {
            return Ok(self.clone());
        }
        let (k, q) = clamp(self.degree(), self.knots.as_slice(), &self.blocks())?;
        Self::with(k, self.degree(), q)
    }

    /// Raises the degree by `by` (A5.9). Unclamped curves are clamped first.
    pub fn elevate_degree(&self, by: usize) -> Result<Self> {
        let p = self.degree();
        super::curve::check_degree(p + by)?;
        let c = self.clamped()?;
        let (k, q) = elevate_degree(p, c.knots.as_slice(), &c.blocks(), by);
        Self::with(k, p + by, q)
    }

    /// Splits the curve at an interior parameter `u` into two curves that join there.
    pub fn split(&self, u: f64) -> Result<(Self, Self)> {
        let ((lk, l), (rk, r)) = split(self.degree(), &self.knots, &self.blocks(), u)?;
        Ok((
            NurbsCurve::from_parts(lk, l.data),
            NurbsCurve::from_parts(rk, r.data),
        ))
    }

    /// The Bezier segments of the curve, one per non-empty knot span, in order
    /// (The NURBS Book, A5.6 by refinement): each has `p + 1` control points.
    pub fn bezier_segments(&self) -> Result<Vec<Self>> {
        let p = self.degree();
        let c = self.clamped()?;
        let mut x = Vec::new();
        for (v, m) in c.knots.distinct() {
            let (a, b) = c.domain();
            if v > a && v < b && m < p {
                x.extend(std::iter::repeat_n(v, p - m));
            }
        }
        let c = c.refine_knots(&x)?;
        let k = c.knots.as_slice();
        let mut out = Vec::new();
        // Every interior knot now has multiplicity p or p + 1; the segment on the span
        // [k_s, k_{s+1}) has the control points s - p ..= s.
        for s in p..k.len() - p - 1 {
            if k[s + 1] > k[s] {
                let mut kk = vec![k[s]; p + 1];
                kk.extend(std::iter::repeat_n(k[s + 1], p + 1));
                out.push(NurbsCurve::from_parts(
                    KnotVector::new(kk, p)?,
                    c.points[s - p..=s].to_vec(),
                ));
            }
        }
        Ok(out)
    }

    /// The same point set traversed the other way: `C'(u) = C(a + b - u)`.
    pub fn reversed(&self) -> Self {
        let (a, b) = self.domain();
        let k: Vec<f64> = self
            .knots
            .as_slice()
            .iter()
            .rev()
            .map(|&u| a + b - u)
            .collect();
        let mut pts = self.points.clone();
        pts.reverse();
        // Reversal of a valid vector is valid (same gaps, same multiplicities).
        NurbsCurve::from_parts(KnotVector::from_trusted(k, self.degree()), pts)
    }

    /// The same curve over the domain `[start, end]` (a linear map of the knots).
    pub fn reparametrized(&self, start: f64, end: f64) -> Result<Self> {
        if !(start.is_finite() && end.is_finite()) || end <= start {
            return Err(Error::EmptyDomain { start, end });
        }
        let (a, b) = self.domain();
        // t = (u - a) / (b - a) is exactly 0 and 1 at the domain ends, and the lerp form
        // keeps start and end exact there; a running max keeps rounding monotone.
        let mut prev = f64::NEG_INFINITY;
        let k: Vec<f64> = self
            .knots
            .as_slice()
            .iter()
            .map(|&u| {
                let t = (u - a) / (b - a);
                prev = prev.max(start * (1.0 - t) + end * t);
                prev
            })
            .collect();
        Ok(NurbsCurve::from_parts(
            KnotVector::new(k, self.degree())?,
            self.points.clone(),
        ))
    }
}
