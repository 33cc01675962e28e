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
