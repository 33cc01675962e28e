//! Where two curves of one plane meet, in closed form: line with line, line with circle
//! or ellipse, circle with circle. These are the edge-edge answers of the Booleans on
//! coplanar faces; a pair whose answer is not closed (an ellipse with a circle or
//! another ellipse) is [`crate::Error::Unsupported`].

use super::{unsupported, CurveIntersection, PARALLEL_SINE};
use crate::geometry::{CurveGeom, Ellipse, Frame, Line, Plane, SurfaceGeom};
use crate::math::{DVec3, Tolerance};
use crate::Result;

/// How two curves in one plane meet.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveCurve {
    /// They are one curve (collinear lines, equal circles): they overlap wherever their
    /// ranges do.
    Coincident,
    /// At these points (none: apart, or parallel).
    Points(Vec<DVec3>),
}

/// Intersects two lines or conics lying in one plane, within `tolerance`.
pub fn intersect_coplanar_curves(
    a: &CurveGeom,
    b: &CurveGeom,
    tolerance: Tolerance,
) -> Result<CurveCurve> {
    let tol = tolerance.get();
    match (a, b) {
        (CurveGeom::Line(p), CurveGeom::Line(q)) => Ok(line_line(p, q, tol)),
        (CurveGeom::Line(l), CurveGeom::Ellipse(e))
        | (CurveGeom::Ellipse(e), CurveGeom::Line(l)) => line_ellipse(l, e, tolerance),
        (CurveGeom::Ellipse(p), CurveGeom::Ellipse(q)) if is_circle(p) && is_circle(q) => {
            Ok(circle_circle(p, q, tol))
        }
        _ => Err(unsupported("this pair of coplanar curves")),
    }
}

fn is_circle(e: &Ellipse) -> bool {
    let (a, b) = e.radii();
    a == b
}

fn line_line(p: &Line, q: &Line, tol: f64) -> CurveCurve {
    let (dp, dq) = (p.direction(), q.direction());
    let w = q.origin() - p.origin();
    let cross = dp.cross(dq);
    if cross.length() <= PARALLEL_SINE {
        let off = w - dp * w.dot(dp);
        return if off.length() <= tol {
            CurveCurve::Coincident
        } else {
            CurveCurve::Points(Vec::new())
        };
    }
    // p(s) = q(t): s dp - t dq = w, solved in the plane of dp and dq
    let n2 = cross.length_squared();
    let s = w.cross(dq).dot(cross) / n2;
    let t = w.cross(dp).dot(cross) / n2;
    let (x, y) = (p.point(s), q.point(t));
    if (x - y).length() > tol {
        // skew: the lines are not in one plane
        return CurveCurve::Points(Vec::new());
    }
    CurveCurve::Points(vec![0.5 * (x + y)])
}

fn line_ellipse(l: &Line, e: &Ellipse, tolerance: Tolerance) -> Result<CurveCurve> {
    let tol = tolerance.get();
    let n = e.frame().z();
    let d = l.direction();
    if d.dot(n).abs() > PARALLEL_SINE {
        return Err(unsupported("a line crossing the plane of an ellipse"));
    }
    if !is_circle(e) {
        // the plane through the line across the ellipse's plane meets it where the line does
        let side = d.cross(n);
        let plane = SurfaceGeom::Plane(Plane {
            frame: Frame::new(l.origin(), side, d)?,
        });
        return Ok(
            match super::intersect_curve_surface(&CurveGeom::Ellipse(*e), &plane, tolerance)? {
                CurveIntersection::Points(h) => {
                    CurveCurve::Points(h.into_iter().map(|h| h.point).collect())
                }
                _ => CurveCurve::Points(Vec::new()),
            },
        );
    }
    let r = e.radii().0;
    let c = e.frame().origin();
    let foot = l.point(l.parameter(c));
    let miss = (foot - c).length();
    if miss > r + tol {
        return Ok(CurveCurve::Points(Vec::new()));
    }
    let h = (r * r - miss * miss).max(0.0).sqrt();
    Ok(CurveCurve::Points(if h <= tol {
        vec![foot]
    } else {
        vec![foot - d * h, foot + d * h]
    }))
}

fn circle_circle(p: &Ellipse, q: &Ellipse, tol: f64) -> CurveCurve {
    let (r1, r2) = (p.radii().0, q.radii().0);
    let (c1, c2) = (p.frame().origin(), q.frame().origin());
    let w = c2 - c1;
    let d = w.length();
    if d <= tol {
        return if (r1 - r2).abs() <= tol {
            CurveCurve::Coincident
        } else {
            CurveCurve::Points(Vec::new())
        };
    }
    if d > r1 + r2 + tol || d < (r1 - r2).abs() - tol {
        return CurveCurve::Points(Vec::new());
    }
    let u = w / d;
    let a = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
    let h = (r1 * r1 - a * a).max(0.0).sqrt();
    let foot = c1 + u * a;
    if h <= tol {
        return CurveCurve::Points(vec![foot]);
    }
    let across = p.frame().z().cross(u).normalize();
    CurveCurve::Points(vec![foot - across * h, foot + across * h])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tol() -> Tolerance {
        Tolerance::new(1e-9).unwrap()
    }

    fn circle(c: DVec3, r: f64) -> CurveGeom {
        CurveGeom::Ellipse(Ellipse::circle(Frame::from_normal(c, DVec3::Z).unwrap(), r).unwrap())
    }

    fn line(o: DVec3, d: DVec3) -> CurveGeom {
        CurveGeom::Line(Line::new(o, d).unwrap())
    }

    fn points(c: CurveCurve) -> Vec<DVec3> {
        match c {
            CurveCurve::Points(p) => p,
            CurveCurve::Coincident => panic!("not coincident"),
        }
    }

    #[test]
    fn crossing_lines_meet_at_one_point_and_collinear_ones_coincide() {
        let a = line(DVec3::ZERO, DVec3::X);
        let b = line(DVec3::new(0.3, -1.0, 0.0), DVec3::new(1.0, 2.0, 0.0));
        let p = points(intersect_coplanar_curves(&a, &b, tol()).unwrap());
        assert_eq!(p.len(), 1);
        assert!((p[0] - DVec3::new(0.8, 0.0, 0.0)).length() < 1e-15);
        let c = line(DVec3::new(5.0, 0.0, 0.0), -DVec3::X);
        assert_eq!(
            intersect_coplanar_curves(&a, &c, tol()).unwrap(),
            CurveCurve::Coincident
        );
        let d = line(DVec3::new(0.0, 1.0, 0.0), DVec3::X);
        assert!(points(intersect_coplanar_curves(&a, &d, tol()).unwrap()).is_empty());
    }

    #[test]
    fn a_line_cuts_a_circle_twice_or_touches_it_once() {
        let c = circle(DVec3::new(1.0, 1.0, 0.0), 2.0);
        let l = line(DVec3::new(0.0, 1.0, 0.0), DVec3::X);
        let p = points(intersect_coplanar_curves(&l, &c, tol()).unwrap());
        assert_eq!(p.len(), 2);
        assert!((p[0] - DVec3::new(-1.0, 1.0, 0.0)).length() < 1e-15);
        assert!((p[1] - DVec3::new(3.0, 1.0, 0.0)).length() < 1e-15);
        let t = line(DVec3::new(0.0, 3.0, 0.0), DVec3::X);
        let p = points(intersect_coplanar_curves(&c, &t, tol()).unwrap());
        assert_eq!(p, vec![DVec3::new(1.0, 3.0, 0.0)]);
    }

    #[test]
    fn two_circles_meet_on_their_radical_line() {
        let a = circle(DVec3::ZERO, 5.0);
        let b = circle(DVec3::new(8.0, 0.0, 0.0), 5.0);
        let p = points(intersect_coplanar_curves(&a, &b, tol()).unwrap());
        assert_eq!(p.len(), 2);
        for q in p {
            assert!((q.x - 4.0).abs() < 1e-14 && (q.y.abs() - 3.0).abs() < 1e-14);
        }
        let same = circle(DVec3::ZERO, 5.0);
        assert_eq!(
            intersect_coplanar_curves(&a, &same, tol()).unwrap(),
            CurveCurve::Coincident
        );
        let inner = circle(DVec3::new(1.0, 0.0, 0.0), 1.0);
        assert!(points(intersect_coplanar_curves(&a, &inner, tol()).unwrap()).is_empty());
    }
}
