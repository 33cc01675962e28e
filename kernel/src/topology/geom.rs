//! The geometry topology sits on: analytic or NURBS, behind one evaluation interface.

use crate::geometry::{Cone, Cylinder, Ellipse, Line, ParametricSurface, Plane, Sphere, Torus};
use crate::math::DVec3;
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
}

impl CurveGeom {
    /// The point at `t`.
    pub fn point(&self, t: f64) -> Result<DVec3> {
        match self {
            CurveGeom::Nurbs(c) => c.point(t),
            CurveGeom::Line(l) => Ok(l.point(t)),
            CurveGeom::Ellipse(e) => Ok(e.point(t)),
        }
    }
}
