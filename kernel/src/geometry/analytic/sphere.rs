//! The sphere `S(u, v) = O + R cos v (cos u X + sin u Y) + R sin v Z` (OCCT's
//! Geom_SphericalSurface: u the longitude, v the latitude in [-pi/2, pi/2]).

use super::{check_range, revolve_generatrix, trig, AnalyticSurface, ParametricSurface};
use crate::geometry::{circular_arc, Frame};
use crate::math::{DVec2, DVec3};
use crate::nurbs::{NurbsCurve2, NurbsSurface3};
use crate::{Error, Result};
use std::f64::consts::FRAC_PI_2;
use std::f64::consts::TAU;

/// A sphere about the frame's origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    frame: Frame,
    radius: f64,
}

impl Sphere {
    /// A sphere about the frame's origin; `radius > 0`.
    pub fn new(frame: Frame, radius: f64) -> Result<Self> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::InvalidRadius { value: radius });
        }
        Ok(Sphere { frame, radius })
    }
    /// The frame: centre at its origin, poles along z.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }
    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl ParametricSurface for Sphere {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        ((0.0, TAU), (-FRAC_PI_2, FRAC_PI_2))
    }

    fn derivatives2(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        let (su, cu) = trig(u);
        let (sv, cv) = trig(v);
        let (x, y, z, r) = (self.frame.x(), self.frame.y(), self.frame.z(), self.radius);
        let dir = x * cu + y * su;
        let ddir = y * cu - x * su;
        [
            [
                self.frame.origin() + (dir * cv + z * sv) * r,
                (z * cv - dir * sv) * r,
                -(dir * cv + z * sv) * r,
            ],
            [ddir * (cv * r), -ddir * (sv * r), DVec3::ZERO],
            [-dir * (cv * r), DVec3::ZERO, DVec3::ZERO],
        ]
    }

    fn periods(&self) -> (Option<f64>, Option<f64>) {
        (Some(TAU), None)
    }
}

impl AnalyticSurface for Sphere {
    fn nearest_normal(&self, p: DVec3) -> Option<(f64, DVec3)> {
        let (n, d) = super::direction(p - self.frame.origin(), super::CENTRE_SLACK * self.radius)?;
        Some(((d - self.radius).abs(), n))
    }

    fn parameters(&self, p: DVec3) -> DVec2 {
        let l = self.frame.local(p);
        DVec2::new(l.y.atan2(l.x), l.z.atan2(l.x.hypot(l.y)))
    }

    fn to_nurbs(&self, u: (f64, f64), v: (f64, f64)) -> Result<NurbsSurface3> {
        check_range("sphere u range", u)?;
        check_range("sphere v range", v)?;
        if v.0 < -FRAC_PI_2 * (1.0 + 1e-15) || v.1 > FRAC_PI_2 * (1.0 + 1e-15) {
            return Err(Error::ParameterOutOfDomain {
                value: if v.0 < -FRAC_PI_2 { v.0 } else { v.1 },
                start: -FRAC_PI_2,
                end: FRAC_PI_2,
            });
        }
        // The meridian: an arc of radius R in the (radius, height) plane.
        let m = circular_arc(&Frame::WORLD, self.radius, v.0, v.1 - v.0)?;
        let pts: Vec<DVec2> = m
            .control_points()
            .iter()
            .map(|p| DVec2::new(p.x, p.y))
            .collect();
        let g = NurbsCurve2::new(2, m.knots().as_slice().to_vec(), pts, Some(m.weights()))?;
        revolve_generatrix(&self.frame, u, &g)
    }
}
