//! NURBS approximation of curves given by a formula, to a tolerance, error measured.

use crate::math::{DVec3, DVec4, Tolerance};
use crate::nurbs::{hermite_spline, NurbsCurve3};
use crate::{Error, Result};

/// How well an approximation fits what it approximates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approximation {
    /// Largest distance found between the approximation and the exact geometry, over
    /// the sample points (16 per segment, at the segment's interior points).
    pub max_error: f64,
    /// Number of polynomial pieces.
    pub segments: usize,
}

/// Samples per segment at which the error is measured.
const ERROR_SAMPLES: usize = 16;
/// The approximation stops refining at this many segments.
const MAX_SEGMENTS: usize = 1 << 16;

/// A C1 piecewise cubic (Hermite, double interior knots) through `f(t)` with tangents
/// `df(t)` at evenly spaced `t` in `[t0, t1]`, doubling the segments until the measured
/// error is within `tolerance` (at most 65536 segments; the report says what was
/// reached). The NURBS parameter is `t` itself.
pub fn approximate_curve(
    f: impl Fn(f64) -> DVec3,
    df: impl Fn(f64) -> DVec3,
    (t0, t1): (f64, f64),
    tolerance: Tolerance,
) -> Result<(NurbsCurve3, Approximation)> {
    if !(t0.is_finite() && t1.is_finite()) || t1 <= t0 {
        return Err(Error::EmptyDomain { start: t0, end: t1 });
    }
    let mut segments = 4;
    loop {
        let ts: Vec<f64> = (0..=segments)
            .map(|i| {
                let s = i as f64 / segments as f64;
                t0 * (1.0 - s) + t1 * s
            })
            .collect();
        let pts: Vec<DVec3> = ts.iter().map(|&t| f(t)).collect();
        let tan: Vec<DVec3> = ts.iter().map(|&t| df(t)).collect();
        if let Some(i) = pts.iter().chain(&tan).position(|p| !p.is_finite()) {
            return Err(Error::PointNotFinite {
                index: i % (segments + 1),
            });
        }
        let c = hermite_spline::<DVec4>(&pts, &tan, Some(&ts))?;
        let mut err: f64 = 0.0;
        for w in ts.windows(2) {
            for k in 1..ERROR_SAMPLES {
                let s = k as f64 / ERROR_SAMPLES as f64;
                let t = w[0] * (1.0 - s) + w[1] * s;
                err = err.max((c.point(t)? - f(t)).length());
            }
        }
        if err <= tolerance.get() || segments >= MAX_SEGMENTS {
            return Ok((
                c,
                Approximation {
                    max_error: err,
                    segments,
                },
            ));
        }
        segments *= 2;
    }
}
