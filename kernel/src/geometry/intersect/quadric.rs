//! Two spheres, and two cylinders with parallel axes: circles, lines, tangent points,
//! coincidence.

use super::{orthogonal, unsupported, SectionCurve, SurfaceIntersection, PARALLEL_SINE};
use crate::geometry::{CurveGeom, Cylinder, Ellipse, Frame, Line, Sphere};
use crate::math::DVec3;
use crate::Result;

/// How two circles in one plane meet.
enum CirclesMeet {
    /// Not at all.
    Apart,
    /// They touch `a` from the first centre along the line of centres.
    Touch(f64),
    /// They cross `a` from the first centre along that line, `h` to either side of it.
    Cross(f64, f64),
}

/// Where two circles of radii `r1`, `r2` with centres `d > 0` apart meet.
fn circle_circle(r1: f64, r2: f64, d: f64, tol: f64) -> CirclesMeet {
    if d > r1 + r2 + tol || d < (r1 - r2).abs() - tol {
        return CirclesMeet::Apart;
    }
    let a = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
    if (d - (r1 + r2)).abs() <= tol || (d - (r1 - r2).abs()).abs() <= tol {
        return CirclesMeet::Touch(a);
    }
    CirclesMeet::Cross(a, (r1 * r1 - a * a).max(0.0).sqrt())
}

/// Two spheres: a circle, a tangent point, one sphere, or nothing.
pub(super) fn sphere_sphere(s: &Sphere, t: &Sphere, tol: f64) -> Result<SurfaceIntersection> {
    let (c1, c2) = (s.frame().origin(), t.frame().origin());
    let (r1, r2) = (s.radius(), t.radius());
    let d = (c2 - c1).length();
    if d <= tol {
        return Ok(if (r1 - r2).abs() <= tol {
            SurfaceIntersection::Coincident
        } else {
            SurfaceIntersection::Empty
        });
    }
    let u = (c2 - c1) / d;
    Ok(match circle_circle(r1, r2, d, tol) {
        CirclesMeet::Apart => SurfaceIntersection::Empty,
        CirclesMeet::Touch(a) => SurfaceIntersection::Points(vec![c1 + u * a]),
        CirclesMeet::Cross(a, h) => SurfaceIntersection::Curves(vec![SectionCurve {
            curve: CurveGeom::Ellipse(Ellipse::circle(
                Frame::new(c1 + u * a, u, orthogonal(u))?,
                h,
            )?),
            tangent: false,
        }]),
    })
}

/// Two cylinders with parallel axes: two lines, a tangent line, one cylinder, or
/// nothing. Crossing axes are left to the marcher.
pub(super) fn cylinder_cylinder(
    c: &Cylinder,
    e: &Cylinder,
    tol: f64,
) -> Result<SurfaceIntersection> {
    let z = c.frame().z();
    if z.cross(e.frame().z()).length() > PARALLEL_SINE {
        return Err(unsupported(
            "cylinders whose axes are not parallel (their section is a quartic)",
        ));
    }
    let (o1, o2) = (c.frame().origin(), e.frame().origin());
    let (r1, r2) = (c.radius(), e.radius());
    let off = o2 - o1;
    let off = off - z * off.dot(z);
    let d = off.length();
    if d <= tol {
        return Ok(if (r1 - r2).abs() <= tol {
            SurfaceIntersection::Coincident
        } else {
            SurfaceIntersection::Empty
        });
    }
    let u = off / d;
    let v = z.cross(u);
    let line = |p: DVec3, tangent: bool| -> Result<SectionCurve> {
        Ok(SectionCurve {
            curve: CurveGeom::Line(Line::new(p, z)?),
            tangent,
        })
    };
    Ok(match circle_circle(r1, r2, d, tol) {
        CirclesMeet::Apart => SurfaceIntersection::Empty,
        CirclesMeet::Touch(a) => SurfaceIntersection::Curves(vec![line(o1 + u * a, true)?]),
        CirclesMeet::Cross(a, h) => SurfaceIntersection::Curves(vec![
            line(o1 + u * a + v * h, false)?,
            line(o1 + u * a - v * h, false)?,
        ]),
    })
}

/// A sphere off a cylinder's axis (centred on it, the coaxial case answers).
pub(super) fn sphere_cylinder(_: &Sphere, _: &Cylinder, _: f64) -> Result<SurfaceIntersection> {
    Err(unsupported(
        "a sphere whose centre is off the cylinder's axis (the section is a quartic)",
    ))
}
