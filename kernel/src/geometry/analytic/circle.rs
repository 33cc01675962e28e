//! Circles `C(t) = O + r (cos t X + sin t Y)` and ellipses `O + a cos t X + b sin t Y`
//! (OCCT's Geom_Circle and Geom_Ellipse), angle-parametrized.

use crate::geometry::{ellipse_arc, Frame};
use crate::math::DVec3;
use crate::nurbs::NurbsCurve3;
use crate::{Error, Result};

/// An ellipse in the frame's xy plane; a circle when both radii are equal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    frame: Frame,
    major: f64,
    minor: f64,
}

/// A circle: the ellipse with equal radii.
pub type Circle = Ellipse;

impl Ellipse {
    /// Semi-axes along the frame's x (`major`) and y (`minor`), both finite and positive
    /// (OCCT requires major >= minor; knotwork does not).
    pub fn new(frame: Frame, major: f64, minor: f64) -> Result<Self> {
        for r in [major, minor] {
            if !(r.is_finite() && r > 0.0) {
                return Err(Error::InvalidRadius { value: r });
            }
        }
        Ok(Ellipse {
            frame,
            major,
            minor,
        })
    }
    /// The circle of `radius` in the frame's xy plane.
    pub fn circle(frame: Frame, radius: f64) -> Result<Self> {
        Ellipse::new(frame, radius, radius)
    }
    /// The frame: centre at its origin, major axis along x, normal z.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }
    /// The radii along x and y (equal for a circle).
    pub fn radii(&self) -> (f64, f64) {
        (self.major, self.minor)
    }
    /// The angle in `[0, 2 pi)` of a point on (or near) the ellipse, in closed form.
    pub fn parameter(&self, p: DVec3) -> f64 {
        let l = self.frame.local(p);
        let t = (l.y / self.minor).atan2(l.x / self.major);
        if t < 0.0 {
            t + std::f64::consts::TAU
        } else {
            t
        }
    }
    /// Point, first and second derivative at angle `t`.
    pub fn derivatives2(&self, t: f64) -> [DVec3; 3] {
        let (s, c) = t.sin_cos();
        let (x, y) = (self.frame.x() * self.major, self.frame.y() * self.minor);
        let radial = x * c + y * s;
        [self.frame.origin() + radial, y * c - x * s, -radial]
    }
    /// The point at angle `t`.
    pub fn point(&self, t: f64) -> DVec3 {
        self.derivatives2(t)[0]
    }
    /// The arc over the angles `[t0, t1]` (`0 < t1 - t0 <= 2 pi`) as an exact rational
    /// quadratic on `[0, 1]`.
    pub fn to_nurbs(&self, t0: f64, t1: f64) -> Result<NurbsCurve3> {
        ellipse_arc(&self.frame, self.major, self.minor, t0, t1 - t0)
    }
}
