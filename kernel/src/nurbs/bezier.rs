//! Bezier curves: de Casteljau evaluation and subdivision (The NURBS Book, A1.5), over
//! homogeneous points so rational Bezier curves are the same type.

use super::curve::{check_degree, check_homogeneous, to_homogeneous, NurbsCurve};
use super::knots::KnotVector;
use crate::math::{DVec4, Homogeneous};
use crate::{Error, Result};

/// A (rational) Bezier curve on `[0, 1]` with homogeneous control points.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierCurve<H: Homogeneous> {
    points: Vec<H>,
}

/// A Bezier curve in model space.
pub type BezierCurve3 = BezierCurve<DVec4>;

impl<H: Homogeneous> BezierCurve<H> {
    /// From Cartesian control points and optional weights; degree = points - 1 >= 1.
    pub fn new(points: Vec<H::Point>, weights: Option<Vec<f64>>) -> Result<Self> {
        if points.len() < 2 {
            return Err(Error::TooFewControlPoints {
                degree: 1,
                count: points.len(),
            });
        }
        check_degree(points.len() - 1)?;
        Ok(BezierCurve {
            points: to_homogeneous(&points, weights.as_deref())?,
        })
    }

    /// From homogeneous control points.
    pub fn from_homogeneous(points: Vec<H>) -> Result<Self> {
        if points.len() < 2 {
            return Err(Error::TooFewControlPoints {
                degree: 1,
                count: points.len(),
            });
        }
        check_degree(points.len() - 1)?;
        check_homogeneous(&points, 0)?;
        Ok(BezierCurve { points })
    }

    /// The degree.
    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }

    /// The homogeneous control points.
    pub fn homogeneous_points(&self) -> &[H] {
        &self.points
    }

    /// de Casteljau's triangle at `t`: every intermediate row, the last holding the point.
    fn triangle(&self, t: f64) -> Vec<Vec<H>> {
        let mut rows = vec![self.points.clone()];
        while rows.last().map_or(0, |r| r.len()) > 1 {
            let prev = &rows[rows.len() - 1];
            let next: Vec<H> = prev
                .windows(2)
                .map(|w| w[0] * (1.0 - t) + w[1] * t)
                .collect();
            rows.push(next);
        }
        rows
    }

    /// The point at `t` in `[0, 1]` by de Casteljau's algorithm (A1.5).
    pub fn point(&self, t: f64) -> Result<H::Point> {
        if !t.is_finite() {
            return Err(Error::ParameterNotFinite { value: t });
        }
        if !(0.0..=1.0).contains(&t) {
            return Err(Error::ParameterOutOfDomain {
                value: t,
                start: 0.0,
                end: 1.0,
            });
        }
        let mut p = self.points.clone();
        let n = p.len();
        for r in 1..n {
            for i in 0..n - r {
                p[i] = p[i] * (1.0 - t) + p[i + 1] * t;
            }
        }
        Ok(p[0].project())
    }

    /// Splits at `t` in `(0, 1)` into two Bezier curves, each reparametrized to `[0, 1]`:
    /// the left and right edges of de Casteljau's triangle.
    pub fn subdivide(&self, t: f64) -> Result<(Self, Self)> {
        if !(t > 0.0 && t < 1.0) {
            return Err(Error::ParameterOutOfDomain {
                value: t,
                start: 0.0,
                end: 1.0,
            });
        }
        let rows = self.triangle(t);
        let left = rows.iter().map(|r| r[0]).collect();
        let mut right: Vec<H> = rows.iter().map(|r| r[r.len() - 1]).collect();
        right.reverse();
        Ok((BezierCurve { points: left }, BezierCurve { points: right }))
    }

    /// The same curve as a NURBS curve on `[0, 1]`.
    pub fn to_nurbs(&self) -> NurbsCurve<H> {
        let p = self.degree();
        let mut k = vec![0.0; p + 1];
        k.extend(std::iter::repeat_n(1.0, p + 1));
        // p + 1 zeros and p + 1 ones form a valid vector for any degree >= 1.
        NurbsCurve::from_parts(KnotVector::from_trusted(k, p), self.points.clone())
    }
}
