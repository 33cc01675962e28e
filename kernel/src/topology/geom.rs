//! The geometry topology sits on: analytic or NURBS, behind one evaluation interface.

use crate::geometry::{Cone, Cylinder, Ellipse, Line, ParametricSurface, Plane, Sphere, Torus};
use crate::math::{DVec3, Homogeneous};
use crate::nurbs::{NurbsCurve3, NurbsSurface3};
use crate::Result;

/// A surface a face can lie on.
#[derive(Debug, Clone, PartialEq)]
pub enum SurfaceGeom {
    Nurbs(NurbsSurface3),
    Plane(Plane),
    Cylinder(Cylinder),
    Cone(Cone),
    Sphere(Sphere),
    Torus(Torus),
}

impl SurfaceGeom {
    fn analytic(&self) -> Option<&dyn ParametricSurface> {
        match self {
            SurfaceGeom::Nurbs(_) => None,
            SurfaceGeom::Plane(s) => Some(s),
            SurfaceGeom::Cylinder(s) => Some(s),
            SurfaceGeom::Cone(s) => Some(s),
            SurfaceGeom::Sphere(s) => Some(s),
            SurfaceGeom::Torus(s) => Some(s),
        }
    }

    /// The parameter domain (infinite in the unbounded directions of analytic surfaces).
    pub fn domain(&self) -> ((f64, f64), (f64, f64)) {
        match self {
            SurfaceGeom::Nurbs(s) => s.domain(),
            other => other
                .analytic()
                .map_or(((0.0, 0.0), (0.0, 0.0)), |a| a.domain()),
        }
    }

    /// Point and partial derivatives up to order 2 (`d[k][l]`, `k + l <= 2`).
    pub fn derivatives2(&self, u: f64, v: f64) -> Result<[[DVec3; 3]; 3]> {
        match self {
            SurfaceGeom::Nurbs(s) => {
                let d = s.derivatives(u, v, 2)?;
                let z = DVec3::ZERO;
                Ok([
                    [d[0][0], d[0][1], d[0][2]],
                    [d[1][0], d[1][1], z],
                    [d[2][0], z, z],
                ])
            }
            other => Ok(other
                .analytic()
                .map(|a| a.derivatives2(u, v))
                .unwrap_or([[DVec3::ZERO; 3]; 3])),
        }
    }

    /// Point and partial derivatives up to order 2 without allocation, parameters clamped
    /// into a bounded domain (the per-sample evaluation of tessellation and projection).
    pub fn derivatives2_clamped(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        match self {
            SurfaceGeom::Nurbs(s) => s.derivatives2_clamped(u, v),
            other => other
                .analytic()
                .map(|a| a.derivatives2(u, v))
                .unwrap_or([[DVec3::ZERO; 3]; 3]),
        }
    }

    /// [`SurfaceGeom::derivatives2_clamped`] without the second derivatives (zeros).
    pub fn derivatives1_clamped(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        match self {
            SurfaceGeom::Nurbs(s) => s.derivatives1_clamped(u, v),
            _ => self.derivatives2_clamped(u, v),
        }
    }

    /// The point at `(u, v)`.
    pub fn point(&self, u: f64, v: f64) -> Result<DVec3> {
        match self {
            SurfaceGeom::Nurbs(s) => s.point(u, v),
            other => Ok(other.analytic().map_or(DVec3::ZERO, |a| a.point(u, v))),
        }
    }
}

/// A curve an edge can lie on.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveGeom {
    Nurbs(NurbsCurve3),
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
    pub surface: SurfaceGeom,
    pub pcurve: super::pcurve::Pcurve,
}

impl CurveOnSurface {
    /// `S(c(t))` and its first two derivatives by the chain rule.
    pub fn derivatives2(&self, t: f64) -> Result<[DVec3; 3]> {
        let c = match &self.pcurve {
            super::pcurve::Pcurve::Nurbs(n) => {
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

impl SurfaceGeom {
    /// The surface moved by `m`, parametrized as before (a NURBS net's points moved, an
    /// analytic surface's frame).
    pub fn placed(&self, m: &crate::geometry::Placement) -> Result<SurfaceGeom> {
        Ok(match self {
            SurfaceGeom::Nurbs(n) => {
                let pts = n.cartesian_net().iter().map(|&p| m.point(p)).collect();
                let w = n
                    .is_rational()
                    .then(|| n.homogeneous_points().iter().map(|h| h.weight()).collect());
                SurfaceGeom::Nurbs(NurbsSurface3::new(
                    n.degree_u(),
                    n.degree_v(),
                    n.knots_u().as_slice().to_vec(),
                    n.knots_v().as_slice().to_vec(),
                    n.count_u(),
                    n.count_v(),
                    pts,
                    w,
                )?)
            }
            SurfaceGeom::Plane(p) => SurfaceGeom::Plane(Plane {
                frame: m.frame(&p.frame)?,
            }),
            SurfaceGeom::Cylinder(c) => {
                SurfaceGeom::Cylinder(Cylinder::new(m.frame(c.frame())?, c.radius())?)
            }
            SurfaceGeom::Cone(c) => {
                SurfaceGeom::Cone(Cone::new(m.frame(c.frame())?, c.radius(), c.semi_angle())?)
            }
            SurfaceGeom::Sphere(s) => {
                SurfaceGeom::Sphere(Sphere::new(m.frame(s.frame())?, s.radius())?)
            }
            SurfaceGeom::Torus(t) => SurfaceGeom::Torus(Torus::new(
                m.frame(t.frame())?,
                t.major_radius(),
                t.minor_radius(),
            )?),
        })
    }
}

impl CurveGeom {
    /// The curve moved by `m`, parametrized as before.
    pub fn placed(&self, m: &crate::geometry::Placement) -> Result<CurveGeom> {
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
