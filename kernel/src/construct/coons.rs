//! Bilinearly blended Coons patches from four boundary curves.

use super::{bilinear, compat::make_compatible, ruled};
use crate::math::Tolerance;
use crate::nurbs::{NurbsCurve3, NurbsSurface3};
use crate::{Direction, Error, Result};

/// The Coons patch with boundaries `c0` (v = 0), `c1` (v = 1), both along u, and `d0`
/// (u = 0), `d1` (u = 1), both along v: `S = R_c + R_d - B`, the two ruled surfaces
/// minus the bilinear patch of the corners, all brought to one degree and knot layout so
/// their control nets add. The corners must meet within `corner_tolerance`. Polynomial
/// (non-rational) boundaries only: a sum of rational surfaces with different weights is
/// not one NURBS surface.
pub fn coons(
    c0: &NurbsCurve3,
    c1: &NurbsCurve3,
    d0: &NurbsCurve3,
    d1: &NurbsCurve3,
    corner_tolerance: Tolerance,
) -> Result<NurbsSurface3> {
    if [c0, c1, d0, d1].iter().any(|c| c.is_rational()) {
        return Err(Error::Unsupported {
            what: "a Coons patch of rational boundary curves",
            why: "the blend of rational surfaces is not a NURBS surface",
        });
    }
    let ends = |c: &NurbsCurve3| -> Result<_> {
        let (a, b) = c.domain();
        Ok((c.point(a)?, c.point(b)?))
    };
    let ((c00, c01), (c10, c11)) = (ends(c0)?, ends(c1)?);
    let ((d00, d01), (d10, d11)) = (ends(d0)?, ends(d1)?);
    for (corner, p, q) in [
        ("(0, 0)", c00, d00),
        ("(1, 0)", c01, d10),
        ("(0, 1)", c10, d01),
        ("(1, 1)", c11, d11),
    ] {
        let gap = (p - q).length();
        if gap > corner_tolerance.get() || gap.is_nan() {
            return Err(Error::CornerMismatch { corner, gap });
        }
    }
    let cs = make_compatible(&[c0.clone(), c1.clone()])?;
    let ds = make_compatible(&[d0.clone(), d1.clone()])?;
    let rc = ruled(&cs[0], &cs[1])?; // u along c, v linear
    let rd = ruled(&ds[0], &ds[1])?.transposed(); // u linear, v along d
    let b = bilinear(c00, c01, c10, c11)?;
    // Common degrees and knots in both directions.
    let (pu, pv) = (cs[0].degree(), ds[0].degree());
    let ku = cs[0].knots().clone();
    let kv = ds[0].knots().clone();
    let lift = |s: NurbsSurface3| -> Result<NurbsSurface3> {
        let s = s.elevate_degree(Direction::U, pu - s.degree_u())?;
        let s = s.elevate_degree(Direction::V, pv - s.degree_v())?;
        let s = s.refine_knots(Direction::U, &missing(s.knots_u(), &ku))?;
        s.refine_knots(Direction::V, &missing(s.knots_v(), &kv))
    };
    let (rc, rd, b) = (lift(rc)?, lift(rd)?, lift(b)?);
    let net: Vec<_> = rc
        .cartesian_net()
        .iter()
        .zip(rd.cartesian_net())
        .zip(b.cartesian_net())
        .map(|((x, y), z)| *x + *y - *z)
        .collect();
    NurbsSurface3::new(
        pu,
        pv,
        ku.as_slice().to_vec(),
        kv.as_slice().to_vec(),
        rc.count_u(),
        rc.count_v(),
        net,
        None,
    )
}

/// The knots of `target` that `have` lacks (with multiplicity), sorted.
fn missing(have: &crate::nurbs::KnotVector, target: &crate::nurbs::KnotVector) -> Vec<f64> {
    let mut out = Vec::new();
    for (v, m) in target.distinct() {
        let h = have.multiplicity(v);
        out.extend(std::iter::repeat_n(v, m.saturating_sub(h)));
    }
    out
}
