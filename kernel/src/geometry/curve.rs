//! The curve an edge lies on: a NURBS, a line, an ellipse, or a uv curve carried by a
//! surface.

use crate::geometry::{Ellipse, Line, Pcurve, Placement, SurfaceGeom};
use crate::math::DVec3;
use crate::nurbs::NurbsCurve3;
use crate::Result;

/// A curve an edge can lie on.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveGeom {
    /// A NURBS curve.
    Nurbs(NurbsCurve3),
    /// A line, parametrized by length.
    Line(Line),
    /// A circle or an ellipse, angle-parametrized.
    Ellipse(Ellipse),
    /// The image of a uv curve on a surface, `S(c(t))`: the exact 3D curve of a trim
    /// edge given only in the parameter plane.
    OnSurface(Box<CurveOnSurface>),
}

/// A uv curve on a surface, evaluated through it.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveOnSurface {
    /// The surface.
    pub surface: SurfaceGeom,
    /// The curve in its parameter plane.
    pub pcurve: Pcurve,
}

impl CurveOnSurface {
    /// `S(c(t))` and its first two derivatives by the chain rule.
    pub fn derivatives2(&self, t: f64) -> Result<[DVec3; 3]> {
        let c = match &self.pcurve {
            Pcurve::Nurbs(n) => {
                n.knots().check_parameter(t)?;
                n.derivatives2_clamped(t)
            }
            other => {
                let d = other.derivatives(t, 2)?;
                [d[0], d[1], d[2]]
            }
        };
        let s = self.surface.derivatives2_clamped(c[0].x, c[0].y);
        let (du, dv) = (c[1].x, c[1].y);
        let d1 = s[1][0] * du + s[0][1] * dv;
        let d2 = s[2][0] * (du * du)
            + s[1][1] * (2.0 * du * dv)
            + s[0][2] * (dv * dv)
            + s[1][0] * c[2].x
            + s[0][1] * c[2].y;
        Ok([s[0][0], d1, d2])
    }
}

impl CurveGeom {
    /// Point, first and second derivative at `t`.
    pub fn derivatives2(&self, t: f64) -> Result<[DVec3; 3]> {
        match self {
            CurveGeom::Nurbs(c) => {
                c.knots().check_parameter(t)?;
                Ok(c.derivatives2_clamped(t))
            }
            CurveGeom::Line(l) => Ok([l.point(t), l.direction(), DVec3::ZERO]),
            CurveGeom::Ellipse(e) => Ok(e.derivatives2(t)),
            CurveGeom::OnSurface(c) => c.derivatives2(t),
        }
    }

    /// The greatest distance between the curve over `[t0, t1]` and the chord between its
    /// ends, where a closed form gives it: zero on a line, the sagitta `r (1 - cos(Δ/2))`
    /// on a circular arc of at most half a turn (a circle, or an isoparametric line of
    /// an analytic surface that is one, [`SurfaceGeom::iso_curve`]). `None` for every
    /// other curve.
    pub fn chord_sagitta(&self, t0: f64, t1: f64) -> Option<f64> {
        match self {
            CurveGeom::Line(_) => Some(0.0),
            CurveGeom::Ellipse(e) => {
                let (a, b) = e.radii();
                (a == b).then_some(())?;
                arc_sagitta(a, (t1 - t0).abs())
            }
            CurveGeom::OnSurface(c) => {
                let (o, d) = c.pcurve.as_line()?;
                let iso = c.surface.iso_curve(o, d)?;
                let at = |t: f64| iso.offset + iso.scale * t;
                iso.curve.chord_sagitta(at(t0), at(t1))
            }
            CurveGeom::Nurbs(_) => None,
        }
    }

    /// The point at `t`.
    pub fn point(&self, t: f64) -> Result<DVec3> {
        match self {
            CurveGeom::Nurbs(c) => c.point(t),
            CurveGeom::Line(l) => Ok(l.point(t)),
            CurveGeom::Ellipse(e) => Ok(e.point(t)),
            CurveGeom::OnSurface(c) => {
                let uv = c.pcurve.point(t)?;
                c.surface.point(uv.x, uv.y)
            }
        }
    }
}

impl CurveGeom {
    /// The curve moved by `m`, parametrized as before.
    pub fn placed(&self, m: &Placement) -> Result<CurveGeom> {
        Ok(match self {
            CurveGeom::Nurbs(c) => {
                let pts = c.control_points().iter().map(|&p| m.point(p)).collect();
                let w = c.is_rational().then(|| c.weights());
                CurveGeom::Nurbs(NurbsCurve3::new(
                    c.degree(),
                    c.knots().as_slice().to_vec(),
                    pts,
                    w,
                )?)
            }
            CurveGeom::Line(l) => {
                CurveGeom::Line(Line::new(m.point(l.origin()), m.vector(l.direction()))?)
            }
            CurveGeom::Ellipse(e) => {
                let (a, b) = e.radii();
                CurveGeom::Ellipse(Ellipse::new(m.frame(e.frame())?, a, b)?)
            }
            CurveGeom::OnSurface(c) => CurveGeom::OnSurface(Box::new(CurveOnSurface {
                surface: c.surface.placed(m)?,
                pcurve: c.pcurve.clone(),
            })),
        })
    }
}

/// The sagitta of an arc of radius `r` turning by `sweep` radians, up to half a turn.
fn arc_sagitta(r: f64, sweep: f64) -> Option<f64> {
    (sweep <= std::f64::consts::PI).then(|| r * (1.0 - (0.5 * sweep).cos()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Cone, Cylinder, Frame, Sphere, Torus};
    use crate::math::{DVec2, DVec3};

    /// The farthest of many samples of the curve over `[t0, t1]` from its chord.
    fn sampled_sagitta(c: &CurveGeom, t0: f64, t1: f64) -> f64 {
        let (a, b) = (c.point(t0).unwrap(), c.point(t1).unwrap());
        let ab = b - a;
        (0..=2000)
            .map(|k| {
                let p = c.point(t0 + (t1 - t0) * k as f64 / 2000.0).unwrap();
                let s = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
                (p - (a + ab * s)).length()
            })
            .fold(0.0, f64::max)
    }

    fn on(surface: SurfaceGeom, a: DVec2, b: DVec2) -> CurveGeom {
        CurveGeom::OnSurface(Box::new(CurveOnSurface {
            surface,
            pcurve: Pcurve::segment(a, b, (0.0, 1.0)).unwrap(),
        }))
    }

    #[test]
    fn the_closed_form_sagitta_is_the_farthest_point_from_the_chord() {
        let frame = Frame::new(DVec3::new(1.0, -2.0, 0.5), DVec3::Y, DVec3::Z).unwrap();
        let cylinder = SurfaceGeom::Cylinder(Cylinder::new(frame, 3.0).unwrap());
        let cone = SurfaceGeom::Cone(Cone::new(frame, 2.0, 0.3).unwrap());
        let sphere = SurfaceGeom::Sphere(Sphere::new(frame, 4.0).unwrap());
        let torus = SurfaceGeom::Torus(Torus::new(frame, 10.0, 3.0).unwrap());
        // a circle and ruling of each; the cone's circle away from its apex
        let lines = [
            (&cylinder, (0.2, 1.0), (1.4, 1.0)),
            (&cylinder, (0.2, 1.0), (0.2, 4.0)),
            (&cone, (-1.0, 1.5), (0.5, 1.5)),
            (&sphere, (0.3, 0.9), (2.0, 0.9)),
            (&sphere, (0.3, -0.9), (0.3, 1.2)),
            (&torus, (0.0, 2.5), (0.7, 2.5)),
            (&torus, (0.7, 0.5), (0.7, 2.5)),
        ];
        let mut curves = vec![
            CurveGeom::Ellipse(Ellipse::circle(frame, 2.5).unwrap()),
            CurveGeom::Line(Line::new(DVec3::ONE, DVec3::X).unwrap()),
        ];
        for (s, a, b) in lines {
            curves.push(on(s.clone(), DVec2::from(a), DVec2::from(b)));
        }
        for c in &curves {
            let (t0, t1) = match c {
                CurveGeom::OnSurface(_) => (0.0, 1.0),
                _ => (0.4, 1.9),
            };
            let s = c.chord_sagitta(t0, t1).expect("a closed form");
            let measured = sampled_sagitta(c, t0, t1);
            assert!(
                (s - measured).abs() <= 1e-6 * (1.0 + s),
                "{c:?}: {s} vs {measured}"
            );
        }
        // past half a turn, and on a general line in uv, no closed form is claimed
        let circle = CurveGeom::Ellipse(Ellipse::circle(frame, 2.5).unwrap());
        assert_eq!(circle.chord_sagitta(0.0, 4.0), None);
        let slanted = on(cylinder, DVec2::new(0.2, 1.0), DVec2::new(1.4, 2.0));
        assert_eq!(slanted.chord_sagitta(0.0, 1.0), None);
    }
}
