//! Exact conics as rational quadratic NURBS: lines, circles, circular and elliptical arcs
//! (The NURBS Book, A7.1).

use super::frame::Frame;
use crate::math::{DVec2, DVec3, DVec4};
use crate::nurbs::{NurbsCurve2, NurbsCurve3};
use crate::{Error, Result};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The straight segment from `a` to `b`, degree 1 on `[0, 1]`.
pub fn line_segment(a: DVec3, b: DVec3) -> Result<NurbsCurve3> {
    if a == b {
        return Err(Error::Degenerate {
            what: "line segment",
            why: "its ends coincide",
        });
    }
    NurbsCurve3::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![a, b], None)
}

/// An elliptical arc `O + a cos(t) X + b sin(t) Y` for `t` from `start` through `sweep`
/// (radians, `0 < |sweep| <= 2 pi`; negative sweeps run clockwise about the frame
/// normal), as a rational quadratic on `[0, 1]` with one segment per quarter turn or less.
///
/// ```
/// use knotwork::geometry::{ellipse_arc, Frame};
/// let e = ellipse_arc(&Frame::WORLD, 2.0, 1.0, 0.0, std::f64::consts::PI).unwrap();
/// let p = e.point(0.5).unwrap();
/// assert!((p.y - 1.0).abs() < 1e-15 && p.x.abs() < 1e-15);
/// ```
pub fn ellipse_arc(
    frame: &Frame,
    radius_x: f64,
    radius_y: f64,
    start: f64,
    sweep: f64,
) -> Result<NurbsCurve3> {
    for r in [radius_x, radius_y] {
        if !(r.is_finite() && r > 0.0) {
            return Err(Error::InvalidRadius { value: r });
        }
    }
    if !start.is_finite() {
        return Err(Error::NotFinite {
            what: "arc start angle",
        });
    }
    if !(sweep.is_finite() && sweep != 0.0 && sweep.abs() <= TAU * (1.0 + 1e-15)) {
        return Err(Error::InvalidSweep { sweep });
    }
    let sweep = sweep.clamp(-TAU, TAU);
    let arcs = (sweep.abs() / FRAC_PI_2 - 1e-12).ceil().max(1.0) as usize;
    let dt = sweep / arcs as f64;
    let w1 = (0.5 * dt).cos();
    // On the unit circle the middle control point of an arc is at radius 1 / cos(dt/2)
    // on the bisector; the frame's affine map turns it into the ellipse's.
    let at = |t: f64, scale: f64| {
        frame.point(radius_x * scale * t.cos(), radius_y * scale * t.sin(), 0.0)
    };
    let mut pts = Vec::with_capacity(2 * arcs + 1);
    let mut knots = vec![0.0; 3];
    pts.push(DVec4::from((at(start, 1.0), 1.0)));
    for i in 1..=arcs {
        let t0 = start + dt * (i - 1) as f64;
        let t2 = if i == arcs {
            start + sweep
        } else {
            start + dt * i as f64
        };
        let mid = at(0.5 * (t0 + t2), 1.0 / w1);
        pts.push(DVec4::new(mid.x * w1, mid.y * w1, mid.z * w1, w1));
        pts.push(DVec4::from((at(t2, 1.0), 1.0)));
        if i < arcs {
            let k = i as f64 / arcs as f64;
            knots.push(k);
            knots.push(k);
        }
    }
    knots.extend([1.0; 3]);
    NurbsCurve3::from_homogeneous(2, knots, pts)
}

/// A circular arc of `radius` in `frame`'s xy plane, from angle `start` through `sweep`.
///
/// ```
/// use knotwork::geometry::{circular_arc, Frame};
/// let a = circular_arc(&Frame::WORLD, 3.0, 0.0, 1.0).unwrap();
/// for i in 0..=10 {
///     let p = a.point(i as f64 / 10.0).unwrap();
///     assert!((p.length() - 3.0).abs() <= 1e-14 * 3.0);
/// }
/// ```
pub fn circular_arc(frame: &Frame, radius: f64, start: f64, sweep: f64) -> Result<NurbsCurve3> {
    ellipse_arc(frame, radius, radius, start, sweep)
}

/// The full circle of `radius` about `frame`'s normal, starting on its x axis.
pub fn circle(frame: &Frame, radius: f64) -> Result<NurbsCurve3> {
    circular_arc(frame, radius, 0.0, TAU)
}

/// The full ellipse with semi-axes `radius_x` (along x) and `radius_y` (along y).
pub fn ellipse(frame: &Frame, radius_x: f64, radius_y: f64) -> Result<NurbsCurve3> {
    ellipse_arc(frame, radius_x, radius_y, 0.0, 2.0 * PI)
}

/// The full circle of `radius` about `center` in a parameter plane (a trim curve),
/// starting at angle 0 and running counter-clockwise, or clockwise for a hole.
pub fn circle_uv(center: DVec2, radius: f64, clockwise: bool) -> Result<NurbsCurve2> {
    let normal = if clockwise { -DVec3::Z } else { DVec3::Z };
    let frame = Frame::new(DVec3::new(center.x, center.y, 0.0), normal, DVec3::X)?;
    let c = circle(&frame, radius)?;
    let pts: Vec<DVec2> = c
        .control_points()
        .iter()
        .map(|p| DVec2::new(p.x, p.y))
        .collect();
    NurbsCurve2::new(
        c.degree(),
        c.knots().as_slice().to_vec(),
        pts,
        Some(c.weights()),
    )
}
