//! Where a curve meets a surface, in closed form: lines with planes, spheres and
//! cylinders, circles and ellipses with planes. These are the edge-face answers of the
//! Booleans' intersection stage.

use super::{unsupported, PARALLEL_SINE};
use crate::geometry::{CurveGeom, Cylinder, Ellipse, Line, Plane, Sphere, SurfaceGeom};
use crate::math::{DVec3, Tolerance};
use crate::Result;
use std::f64::consts::TAU;

/// One point where a curve meets a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveHit {
    /// The curve's parameter there (an angle in `[0, 2 pi)` on a circle or ellipse).
    pub t: f64,
    /// The point.
    pub point: DVec3,
    /// Whether the curve touches the surface there without crossing it.
    pub tangent: bool,
}

/// How a curve meets a surface.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveIntersection {
    /// Nowhere.
    Empty,
    /// The curve lies in the surface.
    OnSurface,
    /// At these points, in increasing parameter.
    Points(Vec<CurveHit>),
}

/// Intersects a line or conic with a surface in closed form, within `tolerance`.
pub fn intersect_curve_surface(
    curve: &CurveGeom,
    surface: &SurfaceGeom,
    tolerance: Tolerance,
) -> Result<CurveIntersection> {
    let tol = tolerance.get();
    match (curve, surface) {
        (CurveGeom::Line(l), SurfaceGeom::Plane(p)) => Ok(line_plane(l, p, tol)),
        (CurveGeom::Line(l), SurfaceGeom::Sphere(s)) => Ok(line_sphere(l, s, tol)),
        (CurveGeom::Line(l), SurfaceGeom::Cylinder(c)) => Ok(line_cylinder(l, c, tol)),
        (CurveGeom::Ellipse(e), SurfaceGeom::Plane(p)) => Ok(ellipse_plane(e, p, tol)),
        _ => Err(unsupported("this pair of curve and surface")),
    }
}

/// Where the piece `range` of a line or conic meets a surface: the closed form where
/// there is one, else the roots of the surface's exact distance along the piece
/// along the piece. Hits are within the piece, in its parameter.
pub fn intersect_curve_piece(
    curve: &CurveGeom,
    range: (f64, f64),
    surface: &SurfaceGeom,
    tolerance: Tolerance,
) -> Result<CurveIntersection> {
    match intersect_curve_surface(curve, surface, tolerance) {
        Err(crate::Error::Unsupported { .. }) => {
            super::implicit::curve_surface_roots(curve, range, surface, tolerance.get())
        }
        other => other,
    }
}

fn hits(mut h: Vec<CurveHit>) -> CurveIntersection {
    if h.is_empty() {
        return CurveIntersection::Empty;
    }
    h.sort_by(|a, b| a.t.total_cmp(&b.t));
    CurveIntersection::Points(h)
}

fn line_plane(l: &Line, p: &Plane, tol: f64) -> CurveIntersection {
    let n = p.frame.z();
    let gap = (l.origin() - p.frame.origin()).dot(n);
    let along = l.direction().dot(n);
    if along.abs() <= PARALLEL_SINE {
        return if gap.abs() <= tol {
            CurveIntersection::OnSurface
        } else {
            CurveIntersection::Empty
        };
    }
    line_hits(l, vec![(-gap / along, false)])
}

/// The roots of `t^2 + 2 b t + c = 0` for a line passing `miss` from a centre, against a
/// radius `r`: none, one tangent root, or two, in increasing order.
fn round_roots(b: f64, c: f64, miss: f64, r: f64, tol: f64) -> Vec<(f64, bool)> {
    if miss > r + tol {
        return Vec::new();
    }
    if r - miss <= tol {
        return vec![(-b, true)];
    }
    let h = (b * b - c).max(0.0).sqrt();
    vec![(-b - h, false), (-b + h, false)]
}

fn line_hits(l: &Line, roots: Vec<(f64, bool)>) -> CurveIntersection {
    hits(
        roots
            .into_iter()
            .map(|(t, tangent)| CurveHit {
                t,
                point: l.point(t),
                tangent,
            })
            .collect(),
    )
}

fn line_sphere(l: &Line, s: &Sphere, tol: f64) -> CurveIntersection {
    let m = l.origin() - s.frame().origin();
    let b = m.dot(l.direction());
    let c = m.length_squared() - s.radius() * s.radius();
    let miss = (m - l.direction() * b).length();
    line_hits(l, round_roots(b, c, miss, s.radius(), tol))
}

fn line_cylinder(l: &Line, cy: &Cylinder, tol: f64) -> CurveIntersection {
    let z = cy.frame().z();
    let r = cy.radius();
    // the line seen along the axis: `m + t d`, `d` no longer unit
    let across = |v: DVec3| v - z * v.dot(z);
    let m = across(l.origin() - cy.frame().origin());
    let d = across(l.direction());
    let k = d.length();
    if k <= PARALLEL_SINE {
        return if (m.length() - r).abs() <= tol {
            CurveIntersection::OnSurface
        } else {
            CurveIntersection::Empty
        };
    }
    // in the parameter s = k t the projected line is unit speed
    let b = m.dot(d) / k;
    let c = m.length_squared() - r * r;
    let miss = (m - d * (b / k)).length();
    let roots = round_roots(b, c, miss, r, tol)
        .into_iter()
        .map(|(s, tangent)| (s / k, tangent))
        .collect();
    line_hits(l, roots)
}

fn ellipse_plane(e: &Ellipse, p: &Plane, tol: f64) -> CurveIntersection {
    let n = p.frame.z();
    let f = e.frame();
    let (a, b) = e.radii();
    // n . (C(t) - P) = A cos t + B sin t + D
    let (ca, cb) = (a * n.dot(f.x()), b * n.dot(f.y()));
    let d = (f.origin() - p.frame.origin()).dot(n);
    let amp = ca.hypot(cb);
    if amp <= PARALLEL_SINE * a.max(b) {
        return if d.abs() <= tol {
            CurveIntersection::OnSurface
        } else {
            CurveIntersection::Empty
        };
    }
    if d.abs() > amp + tol {
        return CurveIntersection::Empty;
    }
    let phase = cb.atan2(ca);
    let wrap = |t: f64| t.rem_euclid(TAU);
    if amp - d.abs() <= tol {
        let t = wrap(if d > 0.0 {
            phase + std::f64::consts::PI
        } else {
            phase
        });
        return hits(vec![CurveHit {
            t,
            point: e.point(t),
            tangent: true,
        }]);
    }
    let delta = (-d / amp).acos();
    hits(
        [wrap(phase - delta), wrap(phase + delta)]
            .into_iter()
            .map(|t| CurveHit {
                t,
                point: e.point(t),
                tangent: false,
            })
            .collect(),
    )
}
