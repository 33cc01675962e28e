//! Making curves compatible: common parameter interval, common degree (elevation),
//! common knot vector (refinement), so their control points can be combined index by
//! index (ruled surfaces, Coons patches, lofts).

use crate::math::Homogeneous;
use crate::nurbs::NurbsCurve;
use crate::Result;

/// The same curves, each clamped, reparametrized onto `[0, 1]`, raised to the highest
/// degree among them and refined to the union of their knots. The geometry is unchanged.
///
/// ```
/// use knotwork::construct::make_compatible;
/// use knotwork::geometry::{circle, line_segment, Frame};
/// use knotwork::math::DVec3;
/// let a = circle(&Frame::WORLD, 1.0).unwrap();
/// let b = line_segment(DVec3::ZERO, DVec3::X).unwrap();
/// let c = make_compatible(&[a, b]).unwrap();
/// assert_eq!(c[0].knots(), c[1].knots());
/// ```
pub fn make_compatible<H: Homogeneous>(curves: &[NurbsCurve<H>]) -> Result<Vec<NurbsCurve<H>>> {
    let degree = curves.iter().map(|c| c.degree()).max().unwrap_or(1);
    let mut out = Vec::with_capacity(curves.len());
    for c in curves {
        let c = c.clamped()?.reparametrized(0.0, 1.0)?;
        out.push(c.elevate_degree(degree - c.degree())?);
    }
    // Union of interior knots with the highest multiplicity any curve has.
    let mut union: Vec<(f64, usize)> = Vec::new();
    for c in &out {
        for (v, m) in c.knots().distinct() {
            if v <= 0.0 || v >= 1.0 {
                continue;
            }
            match union.iter_mut().find(|(u, _)| *u == v) {
                Some((_, um)) => *um = (*um).max(m),
                None => union.push((v, m)),
            }
        }
    }
    union.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.into_iter()
        .map(|c| {
            let mut x = Vec::new();
            for &(v, m) in &union {
                let have = c.knots().multiplicity(v);
                x.extend(std::iter::repeat_n(v, m.saturating_sub(have)));
            }
            c.refine_knots(&x)
        })
        .collect()
}
