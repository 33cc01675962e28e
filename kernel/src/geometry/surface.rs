//! The parametric-surface vocabulary every surface speaks, and the surface a face lies
//! on: a NURBS or an analytic surface behind that one vocabulary.

use crate::geometry::{Cone, Cylinder, Placement, Plane, Sphere, Torus};
use crate::math::{DVec2, DVec3, Homogeneous};
use crate::nurbs::NurbsSurface3;
use crate::{Error, Result};

/// The vocabulary every parametric surface speaks.
pub trait ParametricSurface {
    /// The natural parameter domain `((u0, u1), (v0, v1))` (infinite where unbounded).
    fn domain(&self) -> ((f64, f64), (f64, f64));
    /// Partial derivatives up to order 2: `d[k][l] = d^(k+l) S / du^k dv^l`, `k + l <= 2`,
    /// with the parameters clamped into a bounded domain.
    fn derivatives2(&self, u: f64, v: f64) -> [[DVec3; 3]; 3];
    /// The point at `(u, v)`.
    fn point(&self, u: f64, v: f64) -> DVec3 {
        self.derivatives2(u, v)[0][0]
    }
    /// The unit normal `S_u x S_v / |S_u x S_v|`.
    fn normal(&self, u: f64, v: f64) -> Result<DVec3> {
        let d = self.derivatives2(u, v);
        d[1][0]
            .cross(d[0][1])
            .try_normalize()
            .ok_or(Error::SingularNormal { u, v })
    }
    /// The periods of the parameters (`None`: that parameter is not periodic).
    fn periods(&self) -> (Option<f64>, Option<f64>) {
        (None, None)
    }
}

impl ParametricSurface for NurbsSurface3 {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        NurbsSurface3::domain(self)
    }
    fn derivatives2(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        self.derivatives2_clamped(u, v)
    }
    fn point(&self, u: f64, v: f64) -> DVec3 {
        let ((u0, u1), (v0, v1)) = NurbsSurface3::domain(self);
        self.cartesian_point(u.clamp(u0, u1), v.clamp(v0, v1))
    }
}

/// A surface a face can lie on.
#[derive(Debug, Clone, PartialEq)]
pub enum SurfaceGeom {
    /// A NURBS surface.
    Nurbs(NurbsSurface3),
    /// A plane.
    Plane(Plane),
    /// A circular cylinder.
    Cylinder(Cylinder),
    /// A circular cone.
    Cone(Cone),
    /// A sphere.
    Sphere(Sphere),
    /// A torus.
    Torus(Torus),
}

impl SurfaceGeom {
    /// The surface behind the parametric vocabulary.
    pub fn parametric(&self) -> &dyn ParametricSurface {
        match self {
            SurfaceGeom::Nurbs(s) => s,
            SurfaceGeom::Plane(s) => s,
            SurfaceGeom::Cylinder(s) => s,
            SurfaceGeom::Cone(s) => s,
            SurfaceGeom::Sphere(s) => s,
            SurfaceGeom::Torus(s) => s,
        }
    }

    /// The parameter domain (infinite in the unbounded directions of analytic surfaces).
    pub fn domain(&self) -> ((f64, f64), (f64, f64)) {
        self.parametric().domain()
    }

    /// The periods of the parameters (`None`: not periodic).
    pub fn periods(&self) -> (Option<f64>, Option<f64>) {
        self.parametric().periods()
    }

    /// How far apart the two pcurves of a seam lie in each parameter: the periods of an
    /// analytic surface, and for a NURBS surface the span of each direction whose two
    /// boundaries coincide within `tol` (a closed surface, though its parameters are
    /// not periodic).
    pub fn seam_periods(&self, tol: f64) -> (Option<f64>, Option<f64>) {
        let SurfaceGeom::Nurbs(n) = self else {
            return self.periods();
        };
        let ((u0, u1), (v0, v1)) = n.domain();
        let p = |u: f64, v: f64| self.derivatives1_clamped(u, v)[0][0];
        let closed = |a: &dyn Fn(f64) -> DVec3, b: &dyn Fn(f64) -> DVec3| {
            (0..=8).all(|k| {
                let t = k as f64 / 8.0;
                (a(t) - b(t)).length() <= tol
            })
        };
        let in_v = |t: f64| v0 + (v1 - v0) * t;
        let in_u = |t: f64| u0 + (u1 - u0) * t;
        (
            closed(&|t| p(u0, in_v(t)), &|t| p(u1, in_v(t))).then_some(u1 - u0),
            closed(&|t| p(in_u(t), v0), &|t| p(in_u(t), v1)).then_some(v1 - v0),
        )
    }

    /// A NURBS surface's parameters must lie in its knot domain; analytic surfaces take
    /// any parameters.
    fn check_parameters(&self, u: f64, v: f64) -> Result<()> {
        match self {
            SurfaceGeom::Nurbs(s) => s.check_parameters(u, v),
            _ => Ok(()),
        }
    }

    /// Point and partial derivatives up to order 2 (`d[k][l]`, `k + l <= 2`).
    pub fn derivatives2(&self, u: f64, v: f64) -> Result<[[DVec3; 3]; 3]> {
        self.check_parameters(u, v)?;
        Ok(self.parametric().derivatives2(u, v))
    }

    /// Point and partial derivatives up to order 2 without allocation, parameters clamped
    /// into a bounded domain (the per-sample evaluation of tessellation and projection).
    pub fn derivatives2_clamped(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        self.parametric().derivatives2(u, v)
    }

    /// Whether the surface is one of revolution about its frame's axis with `u` the
    /// angle round it (cylinder, cone, sphere, torus): its shape at `(u, v)` depends on
    /// `v` alone.
    pub fn is_revolved_in_u(&self) -> bool {
        matches!(
            self,
            SurfaceGeom::Cylinder(_)
                | SurfaceGeom::Cone(_)
                | SurfaceGeom::Sphere(_)
                | SurfaceGeom::Torus(_)
        )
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
        self.check_parameters(u, v)?;
        Ok(self.parametric().point(u, v))
    }

    /// The distance from `p` to an analytic surface and its unit normal (along
    /// `S_u x S_v`) at the nearest point, in closed form
    /// ([`crate::geometry::AnalyticSurface::nearest_normal`]); `None` for NURBS surfaces
    /// and where the analytic one has no closed form.
    pub fn nearest_normal(&self, p: DVec3) -> Option<(f64, DVec3)> {
        use crate::geometry::AnalyticSurface;
        match self {
            SurfaceGeom::Nurbs(_) => None,
            SurfaceGeom::Plane(s) => s.nearest_normal(p),
            SurfaceGeom::Cylinder(s) => s.nearest_normal(p),
            SurfaceGeom::Cone(s) => s.nearest_normal(p),
            SurfaceGeom::Sphere(s) => s.nearest_normal(p),
            SurfaceGeom::Torus(s) => s.nearest_normal(p),
        }
    }

    /// The parameters of a point on (or near) an analytic surface, in closed form;
    /// angles in (-pi, pi]. `None` for NURBS surfaces, whose parameters take a search.
    pub fn analytic_parameters(&self, p: DVec3) -> Option<DVec2> {
        use crate::geometry::AnalyticSurface;
        Some(match self {
            SurfaceGeom::Nurbs(_) => return None,
            SurfaceGeom::Plane(s) => s.parameters(p),
            SurfaceGeom::Cylinder(s) => s.parameters(p),
            SurfaceGeom::Cone(s) => s.parameters(p),
            SurfaceGeom::Sphere(s) => s.parameters(p),
            SurfaceGeom::Torus(s) => s.parameters(p),
        })
    }

    /// True where the surface's u direction collapses to a point at `uv` (a sphere's
    /// poles, a cone's apex): there the angle of a point is meaningless.
    pub fn is_pole(&self, uv: DVec2, tol: f64) -> bool {
        match self {
            SurfaceGeom::Sphere(sp) => sp.radius() * uv.y.cos().abs() <= tol,
            SurfaceGeom::Cone(c) => (c.radius() + uv.y * c.semi_angle().sin()).abs() <= tol,
            _ => false,
        }
    }

    /// The surface moved by `m`, parametrized as before (a NURBS net's points moved, an
    /// analytic surface's frame).
    pub fn placed(&self, m: &Placement) -> Result<SurfaceGeom> {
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
