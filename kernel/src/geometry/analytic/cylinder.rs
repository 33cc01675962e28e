//! The cylinder `S(u, v) = O + r (cos u X + sin u Y) + v Z` (OCCT's Geom_CylindricalSurface).

use super::{check_range, revolve_generatrix, trig, AnalyticSurface, ParametricSurface};
use crate::geometry::Frame;
use crate::math::{DVec2, DVec3};
use crate::nurbs::{NurbsCurve2, NurbsSurface3};
use crate::{Error, Result};
use std::f64::consts::TAU;

/// A circular cylinder about the frame's z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    frame: Frame,
    radius: f64,
}

impl Cylinder {
    /// Validates the radius (finite, positive).
    pub fn new(frame: Frame, radius: f64) -> Result<Self> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::InvalidRadius { value: radius });
        }
        Ok(Cylinder { frame, radius })
    }
    /// The frame: the axis is its z axis.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }
    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl ParametricSurface for Cylinder {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        ((0.0, TAU), (f64::NEG_INFINITY, f64::INFINITY))
    }

    fn derivatives2(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        let (s, c) = trig(u);
        let (x, y, z, r) = (self.frame.x(), self.frame.y(), self.frame.z(), self.radius);
        let radial = (x * c + y * s) * r;
        let tangent = (y * c - x * s) * r;
        let zero = DVec3::ZERO;
        [
            [self.frame.origin() + radial + z * v, z, zero],
            [tangent, zero, zero],
            [-radial, zero, zero],
        ]
    }

    fn periods(&self) -> (Option<f64>, Option<f64>) {
        (Some(TAU), None)
    }
}

impl AnalyticSurface for Cylinder {
    fn nearest_normal(&self, p: DVec3) -> Option<(f64, DVec3)> {
        // straight out from the axis
        let l = p - self.frame.origin();
        let z = self.frame.z();
        let (n, rho) = super::direction(l - z * l.dot(z), super::CENTRE_SLACK * self.radius)?;
        Some(((rho - self.radius).abs(), n))
    }

    fn parameters(&self, p: DVec3) -> DVec2 {
        let l = self.frame.local(p);
        DVec2::new(l.y.atan2(l.x), l.z)
    }

    fn to_nurbs(&self, u: (f64, f64), v: (f64, f64)) -> Result<NurbsSurface3> {
        check_range("cylinder u range", u)?;
        check_range("cylinder v range", v)?;
        let g = NurbsCurve2::new(
            1,
            vec![0.0, 0.0, 1.0, 1.0],
            vec![DVec2::new(self.radius, v.0), DVec2::new(self.radius, v.1)],
            None,
        )?;
        revolve_generatrix(&self.frame, u, &g)
    }
}
