//! Linear extrusion: a generalised cylinder.

use crate::math::{DVec3, DVec4};
use crate::nurbs::{NurbsCurve3, NurbsSurface3};
use crate::{Error, Result};

/// The surface `S(u, v) = C(u) + v d`, `v` in `[0, 1]`: u is the curve's parameter.
/// Fails when `d` is zero, and when the curve is planar and `d` lies in its plane
/// (the surface would fold onto that plane).
pub fn extrude(curve: &NurbsCurve3, d: DVec3) -> Result<NurbsSurface3> {
    if !d.is_finite() {
        return Err(Error::NotFinite {
            what: "extrusion vector",
        });
    }
    if d.length() == 0.0 {
        return Err(Error::ZeroLengthVector {
            what: "extrusion vector",
        });
    }
    if let Some(n) = plane_normal(curve.control_points()) {
        if n.dot(d).abs() <= 1e-12 * d.length() {
            return Err(Error::ExtrusionInProfilePlane);
        }
    }
    let h = curve.homogeneous_points();
    let mut net = Vec::with_capacity(2 * h.len());
    for p in h {
        net.push(*p);
        net.push(*p + DVec4::new(d.x * p.w, d.y * p.w, d.z * p.w, 0.0));
    }
    NurbsSurface3::from_homogeneous(
        curve.degree(),
        1,
        curve.knots().as_slice().to_vec(),
        vec![0.0, 0.0, 1.0, 1.0],
        h.len(),
        2,
        net,
    )
}

/// The unit normal of the plane holding every point (within 1e-12 of their extent), or
/// `None` when the points are not planar or are collinear.
pub(crate) fn plane_normal(pts: &[DVec3]) -> Option<DVec3> {
    let p0 = *pts.first()?;
    let size = pts.iter().map(|p| (*p - p0).length()).fold(0.0, f64::max);
    if size == 0.0 {
        return None;
    }
    // the widest triangle from p0 gives the best-conditioned normal
    let far = pts
        .iter()
        .copied()
        .max_by(|a, b| (*a - p0).length().total_cmp(&(*b - p0).length()))?;
    let e = far - p0;
    let n = pts
        .iter()
        .map(|p| e.cross(*p - p0))
        .max_by(|a, b| a.length().total_cmp(&b.length()))?;
    if n.length() <= 1e-12 * size * size {
        return None;
    }
    let n = n.normalize();
    pts.iter()
        .all(|p| (*p - p0).dot(n).abs() <= 1e-12 * size)
        .then_some(n)
}
