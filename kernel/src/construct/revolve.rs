//! Surfaces of revolution (The NURBS Book, A8.1): exact, rational.

use crate::geometry::{circular_arc, Frame};
use crate::math::{DVec3, DVec4};
use crate::nurbs::{NurbsCurve3, NurbsSurface3};
use crate::{Error, Result};
use std::f64::consts::TAU;

/// An axis of revolution: a point and a direction (normalized on construction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    origin: DVec3,
    direction: DVec3,
}

impl Axis {
    /// The axis through `origin` along `direction` (normalized; not zero).
    pub fn new(origin: DVec3, direction: DVec3) -> Result<Self> {
        if !(origin.is_finite() && direction.is_finite()) {
            return Err(Error::NotFinite { what: "axis" });
        }
        let direction = direction.try_normalize().ok_or(Error::ZeroLengthVector {
            what: "axis direction",
        })?;
        Ok(Axis { origin, direction })
    }
    /// A point on the axis.
    pub fn origin(&self) -> DVec3 {
        self.origin
    }
    /// The unit direction.
    pub fn direction(&self) -> DVec3 {
        self.direction
    }
}

/// Revolves `profile` about `axis` through `angle` (radians, in `(0, 2 pi]`, right-handed
/// about the axis direction): u runs around the axis (a rational arc on `[0, 1]`), v
/// along the profile. Profile points on the axis give poles. A planar profile in a
/// plane through the axis must stay on one side of it.
pub fn revolve(profile: &NurbsCurve3, axis: &Axis, angle: f64) -> Result<NurbsSurface3> {
    if !(angle.is_finite() && angle > 0.0 && angle <= TAU) {
        return Err(Error::AngleOutOfRange { angle });
    }
    let (o, z) = (axis.origin, axis.direction);
    let cps = profile.control_points();
    let size = cps.iter().map(|p| (*p - o).length()).fold(0.0, f64::max);
    let on_axis = |r: f64| r <= 1e-14 * size.max(f64::MIN_POSITIVE);
    // Radial vectors of the control points.
    let radial: Vec<DVec3> = cps
        .iter()
        .map(|p| {
            let d = *p - o;
            d - z * d.dot(z)
        })
        .collect();
    let Some(ref_dir) = radial
        .iter()
        .find(|r| !on_axis(r.length()))
        .map(|r| r.normalize())
    else {
        return Err(Error::ProfileOnAxis);
    };
    // A profile in one plane with the axis must not cross it.
    let side = z.cross(ref_dir);
    let planar = radial
        .iter()
        .all(|r| r.dot(side).abs() <= 1e-12 * size.max(f64::MIN_POSITIVE));
    if planar {
        if let Some(index) = radial.iter().position(|r| r.dot(ref_dir) < -1e-12 * size) {
            return Err(Error::ProfileCrossesAxis { index });
        }
    }
    let arc = circular_arc(&Frame::WORLD, 1.0, 0.0, angle)?;
    let ah = arc.homogeneous_points();
    let ph = profile.homogeneous_points();
    let mut net = Vec::with_capacity(ah.len() * ph.len());
    for a in ah {
        let (c, s, wa) = (a.x / a.w, a.y / a.w, a.w);
        for (j, h) in ph.iter().enumerate() {
            let r = radial[j];
            let axial = cps[j] - r;
            // rotate the radial vector by the arc's (c, s) about z (Rodrigues, r ⟂ z)
            let q = axial + r * c + z.cross(r) * s;
            let w = wa * h.w;
            net.push(DVec4::new(q.x * w, q.y * w, q.z * w, w));
        }
    }
    NurbsSurface3::from_homogeneous(
        2,
        profile.degree(),
        arc.knots().as_slice().to_vec(),
        profile.knots().as_slice().to_vec(),
        ah.len(),
        ph.len(),
        net,
    )
}
