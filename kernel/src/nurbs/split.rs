//! Splitting a spline at an interior parameter (raise its multiplicity to the degree,
//! then cut the knots once and the control blocks by index), for curves and surfaces.

use super::blocks::{Blocks, Width};
use super::knots::KnotVector;
use super::refine::refine_knots;
use crate::math::ControlPoint;
use crate::{Error, Result};

/// One piece: its knot vector and control blocks.
pub(crate) type Piece<P, W> = (KnotVector, Blocks<P, W>);

/// The pieces on `[a, u]` and `[u, b]` of a spline of degree `p`; `u` must be strictly
/// inside the domain.
pub(crate) fn split<P: ControlPoint, W: Width>(
    p: usize,
    knots: &KnotVector,
    pts: &Blocks<P, W>,
    u: f64,
) -> Result<(Piece<P, W>, Piece<P, W>)> {
    let (a, b) = knots.domain();
    if !u.is_finite() {
        return Err(Error::ParameterNotFinite { value: u });
    }
    if !(u > a && u < b) {
        return Err(Error::ParameterOutOfDomain {
            value: u,
            start: a,
            end: b,
        });
    }
    let s = knots.multiplicity(u);
    let (kv, bl) = refine_knots(p, knots.as_slice(), pts, &vec![u; p.saturating_sub(s)])?;
    let k = kv.as_slice();
    // u now has multiplicity >= p: the left piece keeps the knots below u and ends with
    // p + 1 copies of u, the right piece starts with them
    let first_u = k.partition_point(|&x| x < u);
    let after_u = k.partition_point(|&x| x <= u);
    let mut lk = k[..first_u].to_vec();
    lk.extend(std::iter::repeat_n(u, p + 1));
    let mut rk = vec![u; p + 1];
    rk.extend_from_slice(&k[after_u..]);
    let (ln, rn) = (lk.len() - p - 1, rk.len() - p - 1);
    let w = bl.width.get();
    let total = bl.count();
    let left = Blocks::from_vec(bl.data[..ln * w].to_vec(), bl.width);
    let right = Blocks::from_vec(bl.data[(total - rn) * w..].to_vec(), bl.width);
    Ok((
        (KnotVector::new(lk, p)?, left),
        (KnotVector::new(rk, p)?, right),
    ))
}
