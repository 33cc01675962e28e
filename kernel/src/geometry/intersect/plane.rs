//! A plane with a plane, a sphere, a cylinder, a cone or a torus.

use super::{orthogonal, unsupported, SectionCurve, SurfaceIntersection, PARALLEL_SINE};
use crate::geometry::{Cone, CurveGeom, Cylinder, Ellipse, Frame, Line, Plane, Sphere, Torus};
use crate::math::DVec3;
use crate::Result;

fn line(origin: DVec3, direction: DVec3, tangent: bool) -> Result<SectionCurve> {
    Ok(SectionCurve {
        curve: CurveGeom::Line(Line::new(origin, direction)?),
        tangent,
        error: 0.0,
        pcurves: None,
    })
}

fn circle(
    center: DVec3,
    normal: DVec3,
    x: DVec3,
    radius: f64,
    tangent: bool,
) -> Result<SectionCurve> {
    Ok(SectionCurve {
        curve: CurveGeom::Ellipse(Ellipse::circle(Frame::new(center, normal, x)?, radius)?),
        tangent,
        error: 0.0,
        pcurves: None,
    })
}

/// Two planes: a line, or nothing (parallel), or one plane.
pub(super) fn plane_plane(p: &Plane, q: &Plane, tol: f64) -> Result<SurfaceIntersection> {
    let (n1, n2) = (p.frame.z(), q.frame.z());
    let u = n1.cross(n2);
    let s = u.length();
    if s <= PARALLEL_SINE {
        let gap = (q.frame.origin() - p.frame.origin()).dot(n1);
        return Ok(if gap.abs() <= tol {
            SurfaceIntersection::Coincident
        } else {
            SurfaceIntersection::Empty
        });
    }
    // the point of both planes nearest the origin, then moved along the line to the
    // foot of the first plane's origin (coordinates of the model's size)
    let (h1, h2) = (n1.dot(p.frame.origin()), n2.dot(q.frame.origin()));
    let c = n1.dot(n2);
    let x0 = (n1 * (h1 - h2 * c) + n2 * (h2 - h1 * c)) / (s * s);
    let dir = u / s;
    let x0 = x0 + dir * (p.frame.origin() - x0).dot(dir);
    Ok(SurfaceIntersection::Curves(vec![line(x0, dir, false)?]))
}

/// A plane and a sphere: a circle, a tangent point, or nothing.
pub(super) fn plane_sphere(p: &Plane, s: &Sphere, tol: f64) -> Result<SurfaceIntersection> {
    let n = p.frame.z();
    let c = s.frame().origin();
    let d = (c - p.frame.origin()).dot(n);
    let r = s.radius();
    let foot = c - n * d;
    if d.abs() > r + tol {
        return Ok(SurfaceIntersection::Empty);
    }
    if r - d.abs() <= tol {
        return Ok(SurfaceIntersection::Points(vec![foot]));
    }
    let rho = (r * r - d * d).sqrt();
    Ok(SurfaceIntersection::Curves(vec![circle(
        foot,
        n,
        orthogonal(n),
        rho,
        false,
    )?]))
}

/// A plane and a cylinder: an ellipse (a circle across the axis), or along the axis two
/// lines, one tangent line, or nothing.
pub(super) fn plane_cylinder(p: &Plane, c: &Cylinder, tol: f64) -> Result<SurfaceIntersection> {
    let n = p.frame.z();
    let (o, z) = (c.frame().origin(), c.frame().z());
    let r = c.radius();
    let cos = n.dot(z);
    if cos.abs() <= PARALLEL_SINE {
        // the plane runs along the axis, `e` away from it
        let e = (o - p.frame.origin()).dot(n);
        if e.abs() > r + tol {
            return Ok(SurfaceIntersection::Empty);
        }
        let foot = o - n * e;
        if r - e.abs() <= tol {
            return Ok(SurfaceIntersection::Curves(vec![line(foot, z, true)?]));
        }
        let w = z.cross(n).normalize();
        let h = (r * r - e * e).sqrt();
        return Ok(SurfaceIntersection::Curves(vec![
            line(foot + w * h, z, false)?,
            line(foot - w * h, z, false)?,
        ]));
    }
    // the axis meets the plane at the section's centre
    let t = (p.frame.origin() - o).dot(n) / cos;
    let center = o + z * t;
    let across = z.cross(n);
    if across.length() <= PARALLEL_SINE {
        return Ok(SurfaceIntersection::Curves(vec![circle(
            center,
            z,
            c.frame().x(),
            r,
            false,
        )?]));
    }
    // minor axis r across the axis' tilt, major r / |cos| along it, in the plane
    let minor_dir = across.normalize();
    let major_dir = n.cross(minor_dir).normalize();
    let frame = Frame::new(center, n, major_dir)?;
    Ok(SurfaceIntersection::Curves(vec![SectionCurve {
        curve: CurveGeom::Ellipse(Ellipse::new(frame, r / cos.abs(), r)?),
        tangent: false,
        error: 0.0,
        pcurves: None,
    }]))
}

/// Below this difference of cosines a plane through a cone's apex touches it along a
/// generator rather than crossing it.
const GENERATOR_COSINE: f64 = 1e-12;

/// A plane and a cone not about one axis (the coaxial case is a circle): through the
/// apex, the generators in the plane (two, one tangent, or the apex alone); elsewhere,
/// the ellipse where the plane is steeper than the generators. The parabolas and
/// hyperbolas of shallower planes are not bounded curves of a kind the kernel has.
pub(super) fn plane_cone(p: &Plane, c: &Cone, tol: f64) -> Result<SurfaceIntersection> {
    let n = p.frame.z();
    let z = c.frame().z();
    let apex = c.apex();
    let (sa, ca) = (c.semi_angle().abs().sin(), c.semi_angle().abs().cos());
    let nz = n.dot(z);
    if (apex - p.frame.origin()).dot(n).abs() <= tol {
        // directions u of the plane with (u . z)^2 = cos^2 a
        let (e1, e2) = (p.frame.x(), p.frame.y());
        let (z1, z2) = (e1.dot(z), e2.dot(z));
        let rho = z1.hypot(z2);
        if rho < ca - GENERATOR_COSINE {
            return Ok(SurfaceIntersection::Points(vec![apex]));
        }
        let phi = z2.atan2(z1);
        let dir = |t: f64| e1 * t.cos() + e2 * t.sin();
        if rho - ca <= GENERATOR_COSINE {
            return Ok(SurfaceIntersection::Curves(vec![line(
                apex,
                dir(phi),
                true,
            )?]));
        }
        let delta = (ca / rho).acos();
        return Ok(SurfaceIntersection::Curves(vec![
            line(apex, dir(phi - delta), false)?,
            line(apex, dir(phi + delta), false)?,
        ]));
    }
    if nz.abs() <= sa + GENERATOR_COSINE {
        return Err(unsupported(
            "a plane no steeper than the cone's generators (its section is a parabola or a hyperbola)",
        ));
    }
    // the major axis runs along the axis' shadow m in the plane, between the two
    // generators of the axial plane; the minor axis across it
    let m = (z - n * nz).normalize();
    let t0 = (p.frame.origin() - apex).dot(n) / nz;
    let c0 = apex + z * t0;
    let (mz, k) = (m.dot(z), (sa / ca).powi(2));
    let (qa, qb, qc) = (1.0 - mz * mz * (1.0 + k), -2.0 * t0 * mz * k, -t0 * t0 * k);
    let root = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
    let (s1, s2) = ((-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa));
    let center = c0 + m * (0.5 * (s1 + s2));
    let major = 0.5 * (s2 - s1).abs();
    let q = center - apex;
    let height = q.dot(z);
    let off_axis = (q - z * height).length();
    let radius = height.abs() * sa / ca;
    let minor = (radius * radius - off_axis * off_axis).max(0.0).sqrt();
    let frame = Frame::new(center, n, m)?;
    Ok(SurfaceIntersection::Curves(vec![SectionCurve {
        curve: CurveGeom::Ellipse(Ellipse::new(frame, major, minor)?),
        tangent: false,
        error: 0.0,
        pcurves: None,
    }]))
}

/// A plane through a torus' axis: the two meridian circles (across the axis the
/// coaxial case answers).
pub(super) fn plane_torus(p: &Plane, t: &Torus, tol: f64) -> Result<SurfaceIntersection> {
    let n = p.frame.z();
    let f = t.frame();
    let (big, small) = (t.major_radius(), t.minor_radius());
    let through_axis =
        n.dot(f.z()).abs() <= PARALLEL_SINE && (f.origin() - p.frame.origin()).dot(n).abs() <= tol;
    if !through_axis {
        return Err(unsupported(
            "a plane neither across nor through a torus' axis (Villarceau and spiric sections)",
        ));
    }
    let w = f.z().cross(n).normalize();
    Ok(SurfaceIntersection::Curves(vec![
        circle(f.origin() + w * big, n, w, small, false)?,
        circle(f.origin() - w * big, n, w, small, false)?,
    ]))
}
