//! The line `C(t) = O + t D` (OCCT's Geom_Line), unbounded, unit direction.

use crate::math::DVec3;
use crate::nurbs::NurbsCurve3;
use crate::{Error, Result};

/// An infinite line through `origin` along the unit `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    origin: DVec3,
    direction: DVec3,
}

impl Line {
    /// Normalizes `direction`; a zero or non-finite one is an error.
    pub fn new(origin: DVec3, direction: DVec3) -> Result<Self> {
        if !(origin.is_finite() && direction.is_finite()) {
            return Err(Error::NotFinite { what: "line" });
        }
        let direction = direction.try_normalize().ok_or(Error::Degenerate {
            what: "line",
            why: "the direction has zero length",
        })?;
        Ok(Line { origin, direction })
    }
    /// A line whose direction is already unit (within 1e-12), kept bit for bit.
    pub fn from_unit(origin: DVec3, direction: DVec3) -> Result<Self> {
        if !(origin.is_finite() && direction.is_finite()) {
            return Err(Error::NotFinite { what: "line" });
        }
        if (direction.length() - 1.0).abs() > 1e-12 {
            return Err(Error::Degenerate {
                what: "line",
                why: "the direction must be a unit vector",
            });
        }
        Ok(Line { origin, direction })
    }

    /// The point at t = 0.
    pub fn origin(&self) -> DVec3 {
        self.origin
    }
    /// The unit direction.
    pub fn direction(&self) -> DVec3 {
        self.direction
    }
    /// The parameter of the point of the line nearest `p`.
    pub fn parameter(&self, p: DVec3) -> f64 {
        (p - self.origin).dot(self.direction)
    }
    /// The point at parameter `t` (arc length from the origin).
    pub fn point(&self, t: f64) -> DVec3 {
        self.origin + self.direction * t
    }
    /// The segment over `[t0, t1]` as a degree 1 NURBS with the same parametrization.
    pub fn to_nurbs(&self, t0: f64, t1: f64) -> Result<NurbsCurve3> {
        super::check_range("line range", (t0, t1))?;
        NurbsCurve3::new(
            1,
            vec![t0, t0, t1, t1],
            vec![self.point(t0), self.point(t1)],
            None,
        )
    }
}
