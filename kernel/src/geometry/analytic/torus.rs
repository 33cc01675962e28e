//! The torus `S(u, v) = O + (R + r cos v)(cos u X + sin u Y) + r sin v Z` (OCCT's
//! Geom_ToroidalSurface).

use super::{check_range, revolve_generatrix, trig, AnalyticSurface, ParametricSurface};
use crate::geometry::{circular_arc, Frame};
use crate::math::{DVec2, DVec3};
use crate::nurbs::{NurbsCurve2, NurbsSurface3};
use crate::{Error, Result};
use std::f64::consts::TAU;

/// A torus about the frame's z axis: major radius `R` (centre of the tube), minor `r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torus {
    frame: Frame,
    major: f64,
    minor: f64,
}

impl Torus {
    /// `major > 0`, `minor > 0` (a self-intersecting spindle torus, `minor >= major`, is
    /// allowed: it is still a valid parametric surface).
    pub fn new(frame: Frame, major: f64, minor: f64) -> Result<Self> {
        for r in [major, minor] {
            if !(r.is_finite() && r > 0.0) {
                return Err(Error::InvalidRadius { value: r });
            }
        }
        Ok(Torus {
            frame,
            major,
            minor,
        })
    }
    /// The frame: the axis is its z axis.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }
    /// The radius of the centre circle of the tube.
    pub fn major_radius(&self) -> f64 {
        self.major
    }
    /// The radius of the tube.
    pub fn minor_radius(&self) -> f64 {
        self.minor
    }
}

impl ParametricSurface for Torus {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        let t = std::f64::consts::TAU;
        ((0.0, t), (0.0, t))
    }

    fn derivatives2(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        let (su, cu) = trig(u);
        let (sv, cv) = trig(v);
        let (x, y, z) = (self.frame.x(), self.frame.y(), self.frame.z());
        let (big, r) = (self.major, self.minor);
        let dir = x * cu + y * su;
        let ddir = y * cu - x * su;
        let rho = big + r * cv;
        [
            [
                self.frame.origin() + dir * rho + z * (r * sv),
                -dir * (r * sv) + z * (r * cv),
                -dir * (r * cv) - z * (r * sv),
            ],
            [ddir * rho, -ddir * (r * sv), DVec3::ZERO],
            [-dir * rho, DVec3::ZERO, DVec3::ZERO],
        ]
    }

    fn periods(&self) -> (Option<f64>, Option<f64>) {
        (Some(TAU), Some(TAU))
    }
}

impl AnalyticSurface for Torus {
    fn nearest_normal(&self, p: DVec3) -> Option<(f64, DVec3)> {
        // out from the nearest point of the tube's centre circle, in the meridian plane
        // through p; a spindle torus's tubes overlap, and the nearest point may be on
        // the other one
        if self.minor >= self.major {
            return None;
        }
        let o = self.frame.origin();
        let z = self.frame.z();
        let l = p - o;
        let (radial, _) = super::direction(l - z * l.dot(z), super::CENTRE_SLACK * self.major)?;
        let (n, d) = super::direction(
            p - (o + radial * self.major),
            super::CENTRE_SLACK * self.minor,
        )?;
        Some(((d - self.minor).abs(), n))
    }

    fn parameters(&self, p: DVec3) -> DVec2 {
        let l = self.frame.local(p);
        let (big, small) = (self.major, self.minor);
        let rho = l.x.hypot(l.y) - big;
        // the tube round the centre circle's far point, where a spindle torus (minor
        // radius above the major) crosses its axis
        let far = -l.x.hypot(l.y) - big;
        if small > big && ((far.hypot(l.z) - small).abs() < (rho.hypot(l.z) - small).abs()) {
            DVec2::new((-l.y).atan2(-l.x), l.z.atan2(far))
        } else {
            DVec2::new(l.y.atan2(l.x), l.z.atan2(rho))
        }
    }

    fn to_nurbs(&self, u: (f64, f64), v: (f64, f64)) -> Result<NurbsSurface3> {
        check_range("torus u range", u)?;
        check_range("torus v range", v)?;
        // The tube's cross-section: a circle of radius r centred at (R, 0).
        let c = circular_arc(
            &Frame::new(DVec3::new(self.major, 0.0, 0.0), DVec3::Z, DVec3::X)?,
            self.minor,
            v.0,
            v.1 - v.0,
        )?;
        let pts: Vec<DVec2> = c
            .control_points()
            .iter()
            .map(|p| DVec2::new(p.x, p.y))
            .collect();
        let g = NurbsCurve2::new(2, c.knots().as_slice().to_vec(), pts, Some(c.weights()))?;
        revolve_generatrix(&self.frame, u, &g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_on_tori_map_back_to_themselves_spindle_tori_too() {
        // a ring torus and a spindle torus (minor radius above the major: the tube
        // crosses the axis, as EUCLID writes a screw's rounded tip)
        for (big, small) in [(10.0, 3.0), (8.25, 54.873718663856)] {
            let frame = Frame::new(DVec3::new(1.0, -2.0, 0.5), DVec3::Y, DVec3::Z).unwrap();
            let s = Torus::new(frame, big, small).unwrap();
            for i in 0..12 {
                for j in 0..12 {
                    let (u, v) = (i as f64 * 0.5 - 3.0, j as f64 * 0.5 - 3.0);
                    let p = s.point(u, v);
                    let uv = s.parameters(p);
                    let q = s.point(uv.x, uv.y);
                    assert!(
                        (p - q).length() < 1e-9 * small,
                        "({big}, {small}) at ({u}, {v})"
                    );
                }
            }
        }
    }
}
