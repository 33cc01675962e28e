//! Where two surfaces meet, in closed form: the pairs whose sections are lines, circles
//! and ellipses (plane with plane, sphere and cylinder, a cone's ellipses and
//! generators, and a torus through its axis; sphere with sphere; parallel cylinders; and any two surfaces of revolution
//! about one axis: planes across it, spheres centred on it, cylinders, cones, tori).
//! Every special configuration (parallel, coincident, tangent, coaxial, concentric) is
//! detected with the caller's tolerance and answered exactly; a pair or position the
//! closed forms do not cover is [`Error::Unsupported`], never an approximation.
//!
//! These are the face-face answers of the Boolean operations' intersection stage, before
//! the sections are bounded by the faces' trims.

mod coaxial;
mod coplanar;
mod curve_surface;
mod extrusion;
mod implicit;
mod march;
mod plane;
mod quadric;

pub use coplanar::{intersect_coplanar_curves, CurveCurve};
pub use curve_surface::{
    intersect_curve_piece, intersect_curve_surface, CurveHit, CurveIntersection,
};
pub(crate) use implicit::distance as surface_distance;
pub use implicit::signed_distance;
pub use march::{march_surfaces, MarchRegion};

use crate::geometry::{CurveGeom, Pcurve, SurfaceGeom};
use crate::math::{DVec3, Tolerance};
use crate::{Error, Result};

/// Below this sine of the angle between two directions they are parallel: the closed
/// forms divide by it.
const PARALLEL_SINE: f64 = 1e-12;

/// One curve along which two surfaces meet.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionCurve {
    /// The curve: a line, or a circle or ellipse, exact; a B-spline where traced.
    pub curve: CurveGeom,
    /// Whether the surfaces touch along it without crossing (a plane tangent to a
    /// cylinder, a sphere inscribed in a cylinder).
    pub tangent: bool,
    /// How far the curve lies from the true section at most: zero for the closed forms
    /// (exact to rounding), the achieved error measured for a traced one.
    pub error: f64,
    /// A traced curve's pcurves on the two surfaces (in the order asked), fitted with
    /// it on its parameter; `None` for the closed forms, whose pcurves are exact.
    pub pcurves: Option<[Pcurve; 2]>,
}

/// How two surfaces meet.
#[derive(Debug, Clone, PartialEq)]
pub enum SurfaceIntersection {
    /// They do not meet.
    Empty,
    /// They are one surface (coplanar planes, equal spheres, equal coaxial cylinders): the
    /// faces on them overlap wherever their trims do.
    Coincident,
    /// They touch at isolated points (tangent spheres, a plane tangent to a sphere).
    Points(Vec<DVec3>),
    /// They meet along these curves.
    Curves(Vec<SectionCurve>),
}

/// Intersects two surfaces in closed form, within `tolerance`.
pub fn intersect_surfaces(
    a: &SurfaceGeom,
    b: &SurfaceGeom,
    tolerance: Tolerance,
) -> Result<SurfaceIntersection> {
    use SurfaceGeom as S;
    let tol = tolerance.get();
    if let Some(axis) = coaxial::Axis::of(a).or_else(|| coaxial::Axis::of(b)) {
        if let Some(r) = coaxial::coaxial(a, b, &axis, tol)? {
            return Ok(r);
        }
    }
    if let (S::Plane(p), S::Nurbs(n)) | (S::Nurbs(n), S::Plane(p)) = (a, b) {
        if let Some(r) = extrusion::plane_across_extrusion(p, n)? {
            return Ok(r);
        }
    }
    match (a, b) {
        (S::Plane(p), S::Plane(q)) => plane::plane_plane(p, q, tol),
        (S::Plane(p), S::Sphere(s)) | (S::Sphere(s), S::Plane(p)) => plane::plane_sphere(p, s, tol),
        (S::Plane(p), S::Cylinder(c)) | (S::Cylinder(c), S::Plane(p)) => {
            plane::plane_cylinder(p, c, tol)
        }
        (S::Plane(p), S::Cone(c)) | (S::Cone(c), S::Plane(p)) => plane::plane_cone(p, c, tol),
        (S::Plane(p), S::Torus(t)) | (S::Torus(t), S::Plane(p)) => plane::plane_torus(p, t, tol),
        (S::Sphere(s), S::Sphere(r)) => quadric::sphere_sphere(s, r, tol),
        (S::Cylinder(c), S::Cylinder(d)) => quadric::cylinder_cylinder(c, d, tol),
        (S::Sphere(s), S::Cylinder(c)) | (S::Cylinder(c), S::Sphere(s)) => {
            quadric::sphere_cylinder(s, c, tol)
        }
        _ => Err(unsupported("this pair of surfaces")),
    }
}

fn unsupported(why: &'static str) -> Error {
    Error::Unsupported {
        what: "a closed-form surface intersection",
        why,
    }
}

/// A unit vector orthogonal to the unit `n`: the frame x axis of a section circle.
fn orthogonal(n: DVec3) -> DVec3 {
    n.any_orthonormal_vector()
}
