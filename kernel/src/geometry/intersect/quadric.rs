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
            error: 0.0,
            pcurves: None,
        }]),
    })
}

/// Two cylinders with parallel axes: two lines, a tangent line, one cylinder, or
/// nothing; with crossing axes, see [`crossing_cylinders`].
pub(super) fn cylinder_cylinder(
    c: &Cylinder,
    e: &Cylinder,
    tol: f64,
) -> Result<SurfaceIntersection> {
    let z = c.frame().z();
    if z.cross(e.frame().z()).length() > PARALLEL_SINE {
        return crossing_cylinders(c, e, tol);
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
            error: 0.0,
            pcurves: None,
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

/// Two cylinders of one radius whose axes cross at a point: with the point as origin
/// and unit axes `a`, `b`, a point on both has `(p.a)^2 = |p|^2 - r^2 = (p.b)^2`, so it
/// lies in one of the two planes through the point across `a - b` and `a + b`: the
/// section is two ellipses, one in each, crossing where the cylinders touch (the
/// Steinmetz solid's edges). Other crossing cylinders (unequal radii, or skew axes)
/// meet in a quartic, left to the marcher.
fn crossing_cylinders(c: &Cylinder, e: &Cylinder, tol: f64) -> Result<SurfaceIntersection> {
    let quartic = || {
        Err(unsupported(
            "cylinders whose axes are not parallel (their section is a quartic)",
        ))
    };
    let (a, b) = (c.frame().z(), e.frame().z());
    let (o1, o2) = (c.frame().origin(), e.frame().origin());
    let across = a.cross(b).normalize();
    if (c.radius() - e.radius()).abs() > tol || (o2 - o1).dot(across).abs() > tol {
        return quartic();
    }
    // where the axes cross: o1 + s a = o2 + t b, solved across the plane of a and b
    let w = o2 - o1;
    let s = w.cross(b).dot(a.cross(b)) / a.cross(b).length_squared();
    let centre = o1 + a * s;
    let mut curves = Vec::with_capacity(2);
    for n in [a - b, a + b] {
        let plane = crate::geometry::Plane {
            frame: Frame::from_normal(centre, n.normalize())?,
        };
        match super::plane::plane_cylinder(&plane, c, tol)? {
            SurfaceIntersection::Curves(found) => curves.extend(found),
            _ => return quartic(),
        }
    }
    Ok(SurfaceIntersection::Curves(curves))
}

/// A sphere off a cylinder's axis (centred on it, the coaxial case answers).
pub(super) fn sphere_cylinder(_: &Sphere, _: &Cylinder, _: f64) -> Result<SurfaceIntersection> {
    Err(unsupported(
        "a sphere whose centre is off the cylinder's axis (the section is a quartic)",
    ))
}
