//! How smoothly one curve continues another: C0, G1, C1, G2, C2 within a tolerance.

use crate::math::{DVec3, Tolerance};
use crate::nurbs::NurbsCurve3;
use crate::Result;

/// The continuity conditions that hold where curve `a` ends and curve `b` starts.
///
/// Positions are compared with the tolerance as a length; derivatives, tangent
/// directions and curvature vectors with it as a relative (or angular) tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Continuity {
    /// The end point of `a` is the start point of `b`.
    pub c0: bool,
    /// ... and the unit tangents agree.
    pub g1: bool,
    /// ... and the first derivatives agree.
    pub c1: bool,
    /// G1 and the curvature vectors agree.
    pub g2: bool,
    /// C1 and the second derivatives agree.
    pub c2: bool,
}

impl Continuity {
    /// The highest level that holds, in the order C0 < G1 < C1 < G2 < C2; `None` for a gap.
    pub fn level(&self) -> Option<&'static str> {
        if self.c2 {
            Some("C2")
        } else if self.g2 {
            Some("G2")
        } else if self.c1 {
            Some("C1")
        } else if self.g1 {
            Some("G1")
        } else if self.c0 {
            Some("C0")
        } else {
            None
        }
    }
}

/// Curvature differences below this (1/length) are rounding noise.
const CURVATURE_NOISE: f64 = 1e-12;

fn close(x: DVec3, y: DVec3, tol: f64) -> bool {
    (x - y).length() <= tol * x.length().max(y.length()).max(f64::MIN_POSITIVE)
}

/// Classifies the joint between the end of `a` and the start of `b`.
pub fn classify_joint(
    a: &NurbsCurve3,
    b: &NurbsCurve3,
    tolerance: Tolerance,
) -> Result<Continuity> {
    let tol = tolerance.get();
    let da = a.derivatives(a.domain().1, 2)?;
    let db = b.derivatives(b.domain().0, 2)?;
    let c0 = (da[0] - db[0]).length() <= tol;
    let (ta, tb) = (da[1].normalize_or_zero(), db[1].normalize_or_zero());
    let g1 = c0 && ta != DVec3::ZERO && tb != DVec3::ZERO && (ta - tb).length() <= tol;
    let c1 = c0 && close(da[1], db[1], tol);
    // curvature vector k N = (C' x C'') x C' / |C'|^4
    let kv = |d: &[DVec3]| {
        let l2 = d[1].length_squared();
        d[1].cross(d[2]).cross(d[1]) / (l2 * l2)
    };
    let (ka, kb) = (kv(&da), kv(&db));
    // an absolute floor keeps straight joints (both curvatures ~0) from failing on noise
    let g2 = g1 && (close(ka, kb, tol) || (ka - kb).length() <= CURVATURE_NOISE);
    let c2 = c1 && close(da[2], db[2], tol);
    Ok(Continuity { c0, g1, c1, g2, c2 })
}
