//! Analytic surfaces and curves as first-class types, with OCCT's parametrizations (so
//! STEP entities map onto them directly): each evaluates exactly with derivatives and
//! converts to an exact rational NURBS over a parameter range.

mod circle;
mod cone;
mod cylinder;
mod line;
mod plane;
mod sphere;
mod torus;

pub use circle::{Circle, Ellipse};
pub use cone::Cone;
pub use cylinder::Cylinder;
pub use line::Line;
pub use plane::Plane;
pub use sphere::Sphere;
pub use torus::Torus;

use crate::geometry::ParametricSurface;
use crate::math::{DVec2, DVec3};
use crate::nurbs::NurbsSurface3;
use crate::Result;

/// What an analytic surface adds to the parametric vocabulary: its parameters in closed
/// form, and its exact rational NURBS form.
pub trait AnalyticSurface: ParametricSurface {
    /// The parameters of a point on (or near) the surface, in closed form; angles in
    /// (-pi, pi].
    fn parameters(&self, p: DVec3) -> DVec2;
    /// The exact rational NURBS form of the part over `[u0, u1] x [v0, v1]` (in this
    /// surface's parameters); the NURBS has its own parametrization, on `[0, 1]^2`.
    fn to_nurbs(&self, u: (f64, f64), v: (f64, f64)) -> Result<NurbsSurface3>;
    /// The distance from `p` to the surface and the unit normal (the direction of
    /// `S_u x S_v`) at the surface point nearest `p`, in closed form; `None` where that
    /// point is not unique (`p` on an axis or at a centre) or has no closed form here.
    fn nearest_normal(&self, _p: DVec3) -> Option<(f64, DVec3)> {
        None
    }
}

/// How far from an axis or centre, relative to the radius, a point must be for the
/// direction to it to be its own rather than rounding's.
pub(crate) const CENTRE_SLACK: f64 = 1e-9;

/// `v / |v|` and `|v|`, or `None` for a vector too short (no longer than `min`) to
/// have a direction of its own.
pub(crate) fn direction(v: DVec3, min: f64) -> Option<(DVec3, f64)> {
    let l = v.length();
    (l > min && l.is_finite()).then(|| (v / l, l))
}

/// `(cos t, sin t)` and its derivatives, the building block of every analytic surface here.
#[inline]
pub(crate) fn trig(t: f64) -> (f64, f64) {
    t.sin_cos()
}

/// Checks a parameter range: finite, increasing.
pub(crate) fn check_range(what: &'static str, (a, b): (f64, f64)) -> Result<()> {
    if !(a.is_finite() && b.is_finite()) {
        return Err(crate::Error::NotFinite { what });
    }
    if b <= a {
        return Err(crate::Error::EmptyDomain { start: a, end: b });
    }
    Ok(())
}

/// Revolves a planar "generatrix" given in the frame's (radius, height) coordinates
/// about the frame's z axis through the angles `[a0, a1]`: the tensor product of a
/// rational arc (u) with the generatrix's control points (v).
pub(crate) fn revolve_generatrix(
    frame: &super::Frame,
    angles: (f64, f64),
    radius_height: &crate::nurbs::NurbsCurve2,
) -> Result<NurbsSurface3> {
    let arc = super::circular_arc(&super::Frame::WORLD, 1.0, angles.0, angles.1 - angles.0)?;
    let ah = arc.homogeneous_points();
    let gh = radius_height.homogeneous_points();
    let mut pts = Vec::with_capacity(ah.len() * gh.len());
    let mut ws = Vec::with_capacity(ah.len() * gh.len());
    for a in ah {
        let (c, s, wa) = (a.x / a.w, a.y / a.w, a.w);
        for g in gh {
            let (r, h, wg) = (g.x / g.z, g.y / g.z, g.z);
            pts.push(frame.point(r * c, r * s, h));
            ws.push(wa * wg);
        }
    }
    NurbsSurface3::new(
        2,
        radius_height.degree(),
        arc.knots().as_slice().to_vec(),
        radius_height.knots().as_slice().to_vec(),
        ah.len(),
        gh.len(),
        pts,
        Some(ws),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Frame;

    /// Points moved off each surface along its normal by `d`: the closed form finds the
    /// distance `|d|` and the normal of `S_u x S_v` at the point it moved from.
    #[test]
    fn the_nearest_normal_is_the_parametric_normal() {
        let frame = Frame::new(
            DVec3::new(1.0, -2.0, 0.5),
            DVec3::new(0.3, -0.4, 1.0),
            DVec3::new(1.0, 0.2, 0.0),
        )
        .unwrap();
        let surfaces: Vec<(&str, Box<dyn AnalyticSurface>)> = vec![
            ("plane", Box::new(Plane { frame })),
            ("cylinder", Box::new(Cylinder::new(frame, 2.0).unwrap())),
            ("sphere", Box::new(Sphere::new(frame, 3.0).unwrap())),
            ("torus", Box::new(Torus::new(frame, 4.0, 1.5).unwrap())),
        ];
        for (name, s) in &surfaces {
            for i in 0..7 {
                for j in 0..5 {
                    let (u, v) = (0.3 + 0.9 * i as f64, -1.2 + 0.55 * j as f64);
                    let d = s.derivatives2(u, v);
                    let n = d[1][0].cross(d[0][1]).normalize();
                    for off in [-0.4, 0.0, 0.7] {
                        let (dist, normal) = s.nearest_normal(d[0][0] + n * off).unwrap();
                        assert!((dist - off.abs()).abs() < 1e-12, "{name}: {dist} {off}");
                        assert!(normal.dot(n) > 1.0 - 1e-12, "{name} at {u}, {v}");
                    }
                }
            }
        }
        // on the axis, or at the centre: no unique nearest point
        let on_axis = frame.origin() + frame.z();
        assert!(surfaces[1].1.nearest_normal(on_axis).is_none());
        assert!(surfaces[2].1.nearest_normal(frame.origin()).is_none());
        assert!(surfaces[3].1.nearest_normal(on_axis).is_none());
        let cone = Cone::new(frame, 1.0, 0.3).unwrap();
        assert!(cone.nearest_normal(on_axis).is_none());
    }
}
