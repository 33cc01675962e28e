//! Bilinear patches.

use crate::math::DVec3;
use crate::nurbs::NurbsSurface3;
use crate::Result;

/// The patch `S(u, v) = (1-u)(1-v) P00 + u(1-v) P10 + (1-u)v P01 + uv P11` on `[0, 1]^2`.
pub fn bilinear(p00: DVec3, p10: DVec3, p01: DVec3, p11: DVec3) -> Result<NurbsSurface3> {
    let k = vec![0.0, 0.0, 1.0, 1.0];
    NurbsSurface3::new(1, 1, k.clone(), k, 2, 2, vec![p00, p01, p10, p11], None)
}
