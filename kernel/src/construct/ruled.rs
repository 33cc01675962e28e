//! Ruled surfaces: straight lines between corresponding points of two curves.

use super::compat::make_compatible;
use crate::nurbs::{NurbsCurve3, NurbsSurface3};
use crate::Result;

/// The ruled surface `S(u, v) = (1 - v) C0(u) + v C1(u)` (in homogeneous form, so
/// rational curves work): u along the curves (made compatible, on `[0, 1]`), degree 1 in
/// v. Both curves are iso-curves of the result, exactly.
pub fn ruled(c0: &NurbsCurve3, c1: &NurbsCurve3) -> Result<NurbsSurface3> {
    let c = make_compatible(&[c0.clone(), c1.clone()])?;
    let (a, b) = (c[0].homogeneous_points(), c[1].homogeneous_points());
    let mut net = Vec::with_capacity(2 * a.len());
    for (p, q) in a.iter().zip(b) {
        net.push(*p);
        net.push(*q);
    }
    NurbsSurface3::from_homogeneous(
        c[0].degree(),
        1,
        c[0].knots().as_slice().to_vec(),
        vec![0.0, 0.0, 1.0, 1.0],
        a.len(),
        2,
        net,
    )
}
