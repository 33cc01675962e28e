//! What a NURBS curve is, exactly within a tolerance: a straight segment or a circular
//! arc. Constructors use it to give swept sides their analytic surfaces (a line sweeps
//! a plane, an arc a cylinder, sphere or torus), as OCCT's sweeps do for lines and
//! circles.

use super::{Ellipse, Frame};
use crate::math::{sample_param, DVec3};
use crate::nurbs::NurbsCurve3;
use crate::Result;
use std::f64::consts::{PI, TAU};

/// Samples per span when a rational quadratic is tested for lying on a circle: more
/// than the five points that fix a conic, so a span that passes is that circle.
const ARC_SAMPLES_PER_SPAN: usize = 8;

/// The unit direction of the chord of `c`, if all its control points lie on that line
/// within `tol` (so the curve does, in their hull).
pub fn straight_direction(c: &NurbsCurve3, tol: f64) -> Option<DVec3> {
    let pts = c.control_points();
    let (a, b) = (pts[0], pts[pts.len() - 1]);
    let along = (b - a).try_normalize()?;
    pts.iter()
        .all(|&p| ((p - a) - along * (p - a).dot(along)).length() <= tol)
        .then_some(along)
}

/// `c` as a circular arc, if it is a rational quadratic whose samples lie on one circle
/// within `tol`, turning one way: the circle, its frame's x axis toward the curve's
/// start and its normal such that the angle grows along the curve, and the arc's sweep
/// (in `(0, 2 pi]`).
pub fn circular_arc_of(c: &NurbsCurve3, tol: f64) -> Result<Option<(Ellipse, f64)>> {
    if c.degree() != 2 || !c.is_rational() {
        return Ok(None);
    }
    let (t0, t1) = c.domain();
    let n = ARC_SAMPLES_PER_SPAN * (c.control_points().len() - 1);
    let pts: Vec<DVec3> = (0..=n)
        .map(|k| c.point(sample_param(t0, t1, k, n)))
        .collect::<Result<_>>()?;
    let Some((centre, normal)) = circumcircle(pts[0], pts[n / 3], pts[2 * n / 3]) else {
        return Ok(None);
    };
    let radius = (pts[0] - centre).length();
    let on = |p: &DVec3| {
        let d = *p - centre;
        let off_plane = d.dot(normal);
        let in_plane = (d - normal * off_plane).length();
        off_plane.abs() <= tol && (in_plane - radius).abs() <= tol
    };
    if !pts.iter().all(on) {
        return Ok(None);
    }
    let Ok(frame) = Frame::new(centre, normal, pts[0] - centre) else {
        return Ok(None);
    };
    // the signed sweep about `normal`, unwrapped sample to sample; it must turn one way
    let angle = |p: DVec3| {
        let l = frame.local(p);
        l.y.atan2(l.x)
    };
    let (mut sweep, mut sign) = (0.0, 0.0);
    for w in pts.windows(2) {
        let mut d = angle(w[1]) - angle(w[0]);
        if d > PI {
            d -= TAU;
        } else if d < -PI {
            d += TAU;
        }
        if d == 0.0 || (sign != 0.0 && d.signum() != sign) {
            return Ok(None);
        }
        sign = d.signum();
        sweep += d;
    }
    if sweep.abs() > TAU + 1e-9 {
        return Ok(None);
    }
    let frame = if sign > 0.0 {
        frame
    } else {
        Frame::new(centre, -normal, pts[0] - centre)?
    };
    Ok(Some((
        Ellipse::circle(frame, radius)?,
        sweep.abs().min(TAU),
    )))
}

/// The centre and unit normal of the circle through three points (`None` when they are
/// collinear).
fn circumcircle(a: DVec3, b: DVec3, c: DVec3) -> Option<(DVec3, DVec3)> {
    let (ab, ac) = (b - a, c - a);
    let n = ab.cross(ac);
    let n2 = n.length_squared();
    if n2 <= f64::EPSILON * ab.length_squared() * ac.length_squared() {
        return None;
    }
    let to_centre =
        (n.cross(ab) * ac.length_squared() + ac.cross(n) * ab.length_squared()) / (2.0 * n2);
    Some((a + to_centre, n / n2.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{circular_arc, line_segment};

    #[test]
    fn arcs_are_found_with_their_sense_and_sweep() {
        let frame = Frame::new(
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(0.0, 0.6, 0.8),
            DVec3::X,
        )
        .unwrap();
        for (start, sweep) in [(0.3, 1.0), (-2.0, 4.5), (0.0, TAU)] {
            let c = circular_arc(&frame, 2.5, start, sweep).unwrap();
            for (curve, sense) in [(c.clone(), 1.0), (c.reversed(), -1.0)] {
                let (e, s) = circular_arc_of(&curve, 1e-9).unwrap().unwrap();
                assert!((s - sweep).abs() < 1e-9, "{s} vs {sweep}");
                assert!((e.radii().0 - 2.5).abs() < 1e-12);
                assert!((e.frame().z().dot(frame.z()) - sense).abs() < 1e-12);
                // it starts and ends where the curve does, and holds its points
                let (t0, t1) = curve.domain();
                assert!((e.point(0.0) - curve.point(t0).unwrap()).length() < 1e-9);
                assert!((e.point(s) - curve.point(t1).unwrap()).length() < 1e-9);
                for k in 0..=8 {
                    let p = curve.point(sample_param(t0, t1, k, 8)).unwrap();
                    assert!((e.point(e.parameter(p)) - p).length() < 1e-9, "{k}");
                }
            }
        }
    }

    #[test]
    fn other_curves_are_not_arcs() {
        let line = line_segment(DVec3::ZERO, DVec3::X).unwrap();
        assert!(circular_arc_of(&line, 1e-9).unwrap().is_none());
        assert_eq!(straight_direction(&line, 1e-9), Some(DVec3::X));
        // a parabola is a rational quadratic (all weights one) but no circle
        let parabola = NurbsCurve3::new(
            2,
            vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            vec![
                DVec3::ZERO,
                DVec3::new(1.0, 1.0, 0.0),
                DVec3::new(2.0, 0.0, 0.0),
            ],
            Some(vec![1.0, 1.0, 1.0]),
        )
        .unwrap();
        assert!(circular_arc_of(&parabola, 1e-9).unwrap().is_none());
        assert!(straight_direction(&parabola, 1e-9).is_none());
    }
}
