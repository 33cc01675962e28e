//! The cone `S(u, v) = O + (R + v sin a)(cos u X + sin u Y) + v cos a Z` (OCCT's
//! Geom_ConicalSurface: `R` the radius at v = 0, `a` the semi-angle).

use super::{check_range, revolve_generatrix, trig, AnalyticSurface, ParametricSurface};
use crate::geometry::Frame;
use crate::math::{DVec2, DVec3};
use crate::nurbs::{NurbsCurve2, NurbsSurface3};
use crate::{Error, Result};
use std::f64::consts::FRAC_PI_2;
use std::f64::consts::TAU;

/// A circular cone about the frame's z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone {
    frame: Frame,
    radius: f64,
    semi_angle: f64,
}

impl Cone {
    /// `radius >= 0` at v = 0, `0 < |semi_angle| < pi/2`.
    pub fn new(frame: Frame, radius: f64, semi_angle: f64) -> Result<Self> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(Error::InvalidRadius { value: radius });
        }
        if !(semi_angle.is_finite() && semi_angle != 0.0 && semi_angle.abs() < FRAC_PI_2) {
            return Err(Error::Degenerate {
                what: "cone",
                why: "the semi-angle must be in (-pi/2, pi/2) and non-zero",
            });
        }
        Ok(Cone {
            frame,
            radius,
            semi_angle,
        })
    }
    /// The frame: the axis is its z axis.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }
    /// The radius at v = 0.
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// The semi-angle between the generatrix and the axis.
    pub fn semi_angle(&self) -> f64 {
        self.semi_angle
    }
    /// The apex: where the radius reaches zero.
    pub fn apex(&self) -> DVec3 {
        let v = -self.radius / self.semi_angle.sin();
        self.frame.origin() + self.frame.z() * (v * self.semi_angle.cos())
    }
}

impl ParametricSurface for Cone {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        ((0.0, TAU), (f64::NEG_INFINITY, f64::INFINITY))
    }

    fn derivatives2(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        let (s, c) = trig(u);
        let (sa, ca) = self.semi_angle.sin_cos();
        let (x, y, z) = (self.frame.x(), self.frame.y(), self.frame.z());
        let dir = x * c + y * s;
        let ddir = y * c - x * s;
        let rho = self.radius + v * sa;
        let zero = DVec3::ZERO;
        [
            [
                self.frame.origin() + dir * rho + z * (v * ca),
                dir * sa + z * ca,
                zero,
            ],
            [ddir * rho, ddir * sa, zero],
            [-dir * rho, zero, zero],
        ]
    }

    fn periods(&self) -> (Option<f64>, Option<f64>) {
        (Some(TAU), None)
    }
}

impl AnalyticSurface for Cone {
    fn parameters(&self, p: DVec3) -> DVec2 {
        let l = self.frame.local(p);
        let a = self.semi_angle;
        let v = l.z / a.cos();
        // on the far side of the apex the radius is negative: the angle turns by pi
        let u = if self.radius + v * a.sin() >= 0.0 {
            l.y.atan2(l.x)
        } else {
            (-l.y).atan2(-l.x)
        };
        DVec2::new(u, v)
    }

    fn to_nurbs(&self, u: (f64, f64), v: (f64, f64)) -> Result<NurbsSurface3> {
        check_range("cone u range", u)?;
        check_range("cone v range", v)?;
        let (sa, ca) = self.semi_angle.sin_cos();
        let at = |t: f64| DVec2::new(self.radius + t * sa, t * ca);
        let (g0, g1) = (at(v.0), at(v.1));
        if g0.x < 0.0 || g1.x < 0.0 {
            return Err(Error::Degenerate {
                what: "cone",
                why: "the v range crosses the apex",
            });
        }
        let g = NurbsCurve2::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![g0, g1], None)?;
        revolve_generatrix(&self.frame, u, &g)
    }
}
