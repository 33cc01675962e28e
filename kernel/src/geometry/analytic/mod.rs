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
