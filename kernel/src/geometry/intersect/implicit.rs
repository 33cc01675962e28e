//! Where a piece of a line, conic or polynomial B-spline meets an analytic surface that
//! no closed form covers (a line and a torus or cone, a circle and a sphere, cylinder,
//! cone or torus, a traced section and anything):
//! the roots of the surface's signed distance along the curve. The distances are exact
//! (planes, spheres, cylinders, tori, and one nappe of a cone), so they change no faster
//! than the arc length: a stretch whose end values are farther from zero, together,
//! than its length bound holds no root, and every other stretch is halved until a sign
//! change brackets a root (refined to rounding) or it is shorter than the tolerance (a
//! touch where the distance is within it).

use super::curve_surface::{CurveHit, CurveIntersection};
use crate::geometry::{CurveGeom, SurfaceGeom};
use crate::math::DVec3;
use crate::{Error, Result};

/// The signed distance from `p` to the surface (positive on the side its normal
/// points to, up to the surface's own sign convention): exact for the analytic
/// surfaces; `None` for NURBS.
pub fn signed_distance(s: &SurfaceGeom, p: DVec3) -> Option<f64> {
    Some(match s {
        SurfaceGeom::Plane(pl) => (p - pl.frame.origin()).dot(pl.frame.z()),
        SurfaceGeom::Sphere(sp) => (p - sp.frame().origin()).length() - sp.radius(),
        SurfaceGeom::Cylinder(c) => {
            let q = c.frame().local(p);
            q.truncate().length() - c.radius()
        }
        SurfaceGeom::Cone(c) => {
            // in the meridian half-plane the cone is the line through (R, 0) along
            // (sin a, cos a): the distance to it, on the nappe where the radius is positive
            let q = c.frame().local(p);
            let (sa, ca) = c.semi_angle().sin_cos();
            (q.truncate().length() - c.radius()) * ca - q.z * sa
        }
        SurfaceGeom::Torus(t) => {
            let q = t.frame().local(p);
            (q.truncate().length() - t.major_radius()).hypot(q.z) - t.minor_radius()
        }
        SurfaceGeom::Nurbs(_) => return None,
    })
}

/// How fast a line, conic or polynomial B-spline moves with its parameter, at most: a
/// B-spline's derivative is the spline of the differences of its control points,
/// `p (P[i+1] - P[i]) / (u[i+p+1] - u[i+1])`, and lies in their hull.
fn speed_bound(c: &CurveGeom) -> Option<f64> {
    match c {
        CurveGeom::Line(l) => Some(l.direction().length()),
        CurveGeom::Ellipse(e) => {
            let (a, b) = e.radii();
            Some(a.max(b))
        }
        CurveGeom::Nurbs(n) if !n.is_rational() => {
            let (p, u, pts) = (n.degree(), n.knots().as_slice(), n.control_points());
            let mut bound: f64 = 0.0;
            for i in 0..pts.len().saturating_sub(1) {
                let span = u[i + p + 1] - u[i + 1];
                if span > 0.0 {
                    bound = bound.max(p as f64 * (pts[i + 1] - pts[i]).length() / span);
                }
            }
            Some(bound)
        }
        _ => None,
    }
}

/// Starting stretches of a piece of curve.
const START_STRETCHES: usize = 32;
/// Stretches examined at most, so a curve that runs along the surface within a hair of
/// it, but not on it, is refused rather than halved without end.
const MAX_STRETCHES: usize = 1 << 16;

/// Where the piece `range` of a curve meets an analytic surface, by the roots
/// of the surface's distance along it, within `tol`.
pub fn curve_surface_roots(
    curve: &CurveGeom,
    range: (f64, f64),
    surface: &SurfaceGeom,
    tol: f64,
) -> Result<CurveIntersection> {
    let unsupported = |why| Error::Unsupported {
        what: "a curve-surface intersection",
        why,
    };
    let speed = speed_bound(curve).ok_or(unsupported(
        "only lines, conics and polynomial B-splines are traced",
    ))?;
    if matches!(surface, SurfaceGeom::Nurbs(_)) {
        return Err(unsupported("B-spline surfaces have no exact distance"));
    }
    let f = |t: f64| -> Result<f64> {
        let p = curve.point(t)?;
        signed_distance(surface, p).ok_or(unsupported("B-spline surfaces have no exact distance"))
    };
    let (t0, t1) = range;
    if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
        return Err(Error::EmptyDomain { start: t0, end: t1 });
    }
    // lying in the surface: every one of many samples within the tolerance
    let mut on = true;
    for k in 0..=256 {
        if f(crate::math::sample_param(t0, t1, k, 256))?.abs() > tol {
            on = false;
            break;
        }
    }
    if on {
        return Ok(CurveIntersection::OnSurface);
    }
    let mut stack: Vec<(f64, f64, f64, f64)> = Vec::new();
    let mut prev = (t0, f(t0)?);
    for k in 1..=START_STRETCHES {
        let t = crate::math::sample_param(t0, t1, k, START_STRETCHES);
        let ft = f(t)?;
        stack.push((prev.0, prev.1, t, ft));
        prev = (t, ft);
    }
    let mut roots: Vec<(f64, bool)> = Vec::new();
    let mut examined = 0;
    while let Some((a, fa, b, fb)) = stack.pop() {
        examined += 1;
        if examined > MAX_STRETCHES {
            return Err(unsupported(
                "the curve runs along the surface within a hair of it",
            ));
        }
        if fa == 0.0 {
            roots.push((a, false));
            continue;
        }
        if (fa < 0.0) != (fb < 0.0) && fb != 0.0 {
            roots.push((bracketed_root(&f, a, fa, b, fb)?, false));
            continue;
        }
        let length = speed * (b - a);
        if fa.abs() + fb.abs() > length {
            continue;
        }
        if length <= tol {
            let (t, ft) = if fa.abs() <= fb.abs() {
                (a, fa)
            } else {
                (b, fb)
            };
            if ft.abs() <= tol {
                roots.push((t, true));
            }
            continue;
        }
        let m = 0.5 * (a + b);
        let fm = f(m)?;
        stack.push((a, fa, m, fm));
        stack.push((m, fm, b, fb));
    }
    if f(t1)? == 0.0 {
        roots.push((t1, false));
    }
    roots.sort_by(|x, y| x.0.total_cmp(&y.0));
    // one hit per place: roots within the tolerance of each other (a touch seen from
    // several stretches, a root at a stretch's end) are one, a crossing over a touch
    let mut hits: Vec<CurveHit> = Vec::new();
    for (t, tangent) in roots {
        let point = curve.point(t)?;
        match hits.last_mut() {
            Some(h) if (h.point - point).length() <= tol => h.tangent &= tangent,
            _ => hits.push(CurveHit { t, point, tangent }),
        }
    }
    // a closed piece's two ends are one point
    if hits.len() > 1 && (curve.point(t0)? - curve.point(t1)?).length() <= tol {
        let (first, last) = (hits[0], hits[hits.len() - 1]);
        if (first.point - last.point).length() <= tol {
            hits.pop();
        }
    }
    Ok(if hits.is_empty() {
        CurveIntersection::Empty
    } else {
        CurveIntersection::Points(hits)
    })
}

/// The root of `f` in `[a, b]`, where it changes sign, to rounding: false position
/// with the Illinois correction, halving when it stalls.
pub(super) fn bracketed_root(
    f: &impl Fn(f64) -> Result<f64>,
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
) -> Result<f64> {
    let mut side = 0;
    for _ in 0..200 {
        let mut t = (a * fb - b * fa) / (fb - fa);
        if !(t > a && t < b) {
            t = 0.5 * (a + b);
        }
        if t <= a || t >= b {
            break;
        }
        let ft = f(t)?;
        if ft == 0.0 {
            return Ok(t);
        }
        if (ft < 0.0) == (fa < 0.0) {
            a = t;
            fa = ft;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = t;
            fb = ft;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    Ok(if fa.abs() <= fb.abs() { a } else { b })
}
