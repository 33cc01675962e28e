//! Subdivision: curves defined as the limit of refining a control polygon again and
//! again, by stationary schemes whose limits the NURBS core gives in closed form (so
//! each checks the other): Chaikin's corner cutting (its limit is the uniform quadratic
//! B-spline) and the four-point interpolating scheme (which reproduces cubics).

mod chaikin;
mod four_point;

pub use chaikin::{chaikin, chaikin_limit};
pub use four_point::{four_point_scheme, CUBIC_TENSION};

use crate::math::DVec3;
use crate::{Error, Result};

/// Whether a control polygon has two ends or closes on itself (its last point joined
/// to its first).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Polygon {
    /// Two ends.
    Open,
    /// The last point joined to the first.
    Closed,
}

/// The most points a subdivision makes: each level about doubles the polygon.
pub const MAX_SUBDIVISION_POINTS: usize = 1 << 24;

/// Refuses a polygon with fewer than `min` points or a non-finite coordinate.
fn check_polygon(points: &[DVec3], min: usize, what: &'static str) -> Result<()> {
    if points.len() < min {
        return Err(Error::TooFewPoints {
            what,
            min,
            count: points.len(),
        });
    }
    match points.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(Error::PointNotFinite { index }),
        None => Ok(()),
    }
}

/// The points after `levels` levels, each taking `n` points to `next(n)`, refused past
/// [`MAX_SUBDIVISION_POINTS`].
fn count_after(n: usize, levels: usize, next: impl Fn(usize) -> usize) -> Result<usize> {
    let mut count = n;
    for _ in 0..levels {
        count = next(count);
        if count > MAX_SUBDIVISION_POINTS {
            return Err(Error::TooLarge {
                what: "points of a subdivided polygon",
                count,
                max: MAX_SUBDIVISION_POINTS,
            });
        }
    }
    Ok(count)
}
