//! Where a piece of a line, conic or B-spline meets a surface that no closed form
//! covers (a line and a torus or cone, a circle and a sphere, cylinder, cone or torus,
//! a traced section and anything, anything and a B-spline surface): the roots of the
//! surface's signed distance along the curve. The distances are exact (planes, spheres,
//! cylinders, tori, one nappe of a cone, and the distance to the nearest point of a
//! B-spline surface), so they change no faster than the arc length: a stretch whose end
//! values are farther from zero, together, than its length bound holds no root, and
//! every other stretch is halved until a sign change brackets a root (refined to
//! rounding) or it is shorter than the tolerance (a touch where the distance is within
//! it).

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

/// How far `p` lies from the surface, as a value whose sign tells the side and whose
/// size is at most the distance, and the distance itself: both [`signed_distance`] on
/// the analytic surfaces. On a NURBS surface the value is the offset from its nearest
/// point along the normal there (rounding in the nearest point's parameters moves it
/// only to second order) and the distance is to that point. Off a NURBS surface's
/// boundary the nearest point is on the boundary, and the value can change sign where
/// the distance does not vanish: a root bracketed there is no root, and callers check
/// the distance at what they find.
pub(crate) fn distance(s: &SurfaceGeom, p: DVec3) -> Result<(f64, f64)> {
    let SurfaceGeom::Nurbs(n) = s else {
        let d = signed_distance(s, p).ok_or(Error::Unsupported {
            what: "a surface distance",
            why: "this surface has no distance",
        })?;
        return Ok((d, d.abs()));
    };
    let foot = n.closest_point(p)?;
    let d = n.derivatives1_clamped(foot.u, foot.v);
    let off = match d[1][0].cross(d[0][1]).try_normalize() {
        Some(normal) => normal.dot(p - foot.point),
        None => foot.distance,
    };
    Ok((off, foot.distance))
}

/// How fast a line, conic or B-spline moves with its parameter, at most. A B-spline's
/// derivative is the spline of the differences of its control points,
/// `p (Q[i+1] - Q[i]) / (u[i+p+1] - u[i+1])`, and lies in their hull. A rational one,
/// `C = Q / w` about an origin `o` (`Q` the weighted control points less `o w`), has
/// `C' = (Q' - (C - o) w') / w`: with `C` in the hull of the control points and `w` at
/// least the least weight, the bound is `(|Q'| + R |w'|) / w_min`.
fn speed_bound(c: &CurveGeom) -> Option<f64> {
    match c {
        CurveGeom::Line(l) => Some(l.direction().length()),
        CurveGeom::Ellipse(e) => {
            let (a, b) = e.radii();
            Some(a.max(b))
        }
        CurveGeom::Nurbs(n) => {
            let (p, u, pts) = (n.degree(), n.knots().as_slice(), n.control_points());
            let w = n.weights();
            let w_min = w.iter().copied().fold(f64::INFINITY, f64::min);
            if w_min.is_nan() || w_min <= 0.0 {
                return None;
            }
            let o = pts[0];
            let reach = pts.iter().map(|q| (*q - o).length()).fold(0.0, f64::max);
            let (mut dq, mut dw): (f64, f64) = (0.0, 0.0);
            for i in 0..pts.len().saturating_sub(1) {
                let span = u[i + p + 1] - u[i + 1];
                if span > 0.0 {
                    let q = (pts[i + 1] - o) * w[i + 1] - (pts[i] - o) * w[i];
                    dq = dq.max(p as f64 * q.length() / span);
                    dw = dw.max(p as f64 * (w[i + 1] - w[i]).abs() / span);
                }
            }
            Some((dq + reach * dw) / w_min)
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
        "only lines, conics and B-splines of positive weights are traced",
    ))?;
    let f = |t: f64| -> Result<f64> { Ok(distance(surface, curve.point(t)?)?.0) };
    // off a B-spline surface's boundary the distance's sign can flip without a root:
    // `t` and how far off the surface it is, where that is within the tolerance
    let root_at = |t: f64| -> Result<Option<(f64, f64)>> {
        let d = distance(surface, curve.point(t)?)?.1;
        Ok((d <= tol).then_some((t, d)))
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
    // the rest of a stretch beside a root at `t`, towards `end`: from where the curve is
    // off the surface by more than the tolerance (within it, the root's own place), so a
    // stretch with several roots (an odd number changes the sign once) gives them all
    let step = 0.5 * tol / speed.max(f64::MIN_POSITIVE);
    let beside = |t: f64, end: f64, f_end: f64| -> Result<Option<(f64, f64, f64, f64)>> {
        let side = if end > t { 1.0 } else { -1.0 };
        let mut gap = step;
        loop {
            let x = t + side * gap;
            if (x - end) * side >= 0.0 {
                return Ok(None);
            }
            let fx = f(x)?;
            if fx.abs() > tol {
                return Ok(Some(if side > 0.0 {
                    (x, fx, end, f_end)
                } else {
                    (end, f_end, x, fx)
                }));
            }
            gap *= 2.0;
        }
    };
    // (parameter, a touch, how far off the surface)
    let mut roots: Vec<(f64, bool, f64)> = Vec::new();
    let mut examined = 0;
    while let Some((a, fa, b, fb)) = stack.pop() {
        examined += 1;
        if examined > MAX_STRETCHES {
            return Err(unsupported(
                "the curve runs along the surface within a hair of it",
            ));
        }
        // a root where a sample lands on it, or bracketed by a change of sign
        let root = if fa == 0.0 {
            Some(a)
        } else if fb == 0.0 {
            Some(b)
        } else if (fa < 0.0) != (fb < 0.0) {
            Some(bracketed_root(&f, a, fa, b, fb)?)
        } else {
            None
        };
        if let Some(t) = root {
            if let Some((t, d)) = root_at(t)? {
                roots.push((t, false, d));
                for (end, f_end) in [(a, fa), (b, fb)] {
                    if end != t {
                        stack.extend(beside(t, end, f_end)?);
                    }
                }
                continue;
            }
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
                roots.extend(root_at(t)?.map(|(t, d)| (t, true, d)));
            }
            continue;
        }
        let m = 0.5 * (a + b);
        let fm = f(m)?;
        stack.push((a, fa, m, fm));
        stack.push((m, fm, b, fb));
    }
    roots.sort_by(|x, y| x.0.total_cmp(&y.0));
    // one hit per place: roots within the tolerance of each other (a touch seen from
    // several stretches, a root at a stretch's end) are one, at the crossing if one
    // crosses, else at the nearest touch
    let mut hits: Vec<CurveHit> = Vec::new();
    let mut off: Vec<f64> = Vec::new();
    let mut last: Option<DVec3> = None;
    for (t, tangent, d) in roots {
        let point = curve.point(t)?;
        let same = last.is_some_and(|q| (q - point).length() <= tol);
        last = Some(point);
        match (same, hits.last_mut(), off.last_mut()) {
            (true, Some(h), Some(o)) => {
                let better = if h.tangent != tangent {
                    !tangent
                } else {
                    d < *o
                };
                if better {
                    (h.t, h.point, *o) = (t, point, d);
                }
                h.tangent &= tangent;
            }
            _ => {
                hits.push(CurveHit { t, point, tangent });
                off.push(d);
            }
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
