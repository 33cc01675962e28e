//! Sweeping a profile along a trajectory, with rotation-minimizing frames (double
//! reflection, Wang, Juttler, Zheng, Liu 2008) or Frenet frames, approximated by lofting
//! exact copies of the profile and measuring the error against the exact sweep.

use super::approximate::Approximation;
use super::loft::loft_with_parameters;
use crate::math::{DVec3, Tolerance};
use crate::nurbs::{NurbsCurve3, NurbsSurface3};
use crate::{Error, Result};

/// Which moving frame carries the profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameRule {
    /// Rotation-minimizing (no twist about the tangent).
    RotationMinimizing,
    /// Frenet (tangent, principal normal, binormal): flips at inflections.
    Frenet,
}

/// What a sweep produced and how well.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    /// How the swept surface was fitted and the error it measured.
    pub approximation: Approximation,
    /// Trajectory parameters where the Frenet normal flips (inflections); always empty
    /// for rotation-minimizing frames.
    pub frenet_flips: Vec<f64>,
}

/// Trajectory samples at which frames are computed (the exact sweep's reference).
const FRAME_SAMPLES: usize = 4096;

/// One frame: origin, tangent, and a normal vector; the third axis is tangent x normal.
#[derive(Debug, Clone, Copy)]
struct MovingFrame {
    origin: DVec3,
    t: DVec3,
    r: DVec3,
}

impl MovingFrame {
    /// Maps `p` from the frame `from` into this frame (rigid motion).
    fn carry(&self, from: &MovingFrame, p: DVec3) -> DVec3 {
        let d = p - from.origin;
        let (a, b, c) = (d.dot(from.t), d.dot(from.r), d.dot(from.t.cross(from.r)));
        self.origin + self.t * a + self.r * b + self.t.cross(self.r) * c
    }
}

fn frames(path: &NurbsCurve3, rule: FrameRule, ts: &[f64]) -> Result<(Vec<MovingFrame>, Vec<f64>)> {
    let mut out = Vec::with_capacity(ts.len());
    let mut flips = Vec::new();
    let d0 = path.derivatives(ts[0], 2)?;
    let t0 = d0[1]
        .try_normalize()
        .ok_or(Error::SingularTangent { t: ts[0] })?;
    // initial normal: the principal normal where defined, else any vector orthogonal to t
    let n0 = (d0[2] - t0 * d0[2].dot(t0))
        .try_normalize()
        .unwrap_or_else(|| t0.any_orthonormal_vector());
    out.push(MovingFrame {
        origin: d0[0],
        t: t0,
        r: n0,
    });
    for w in ts.windows(2) {
        let d = path.derivatives(w[1], 2)?;
        let t1 = d[1]
            .try_normalize()
            .ok_or(Error::SingularTangent { t: w[1] })?;
        let prev = out[out.len() - 1];
        let r = match rule {
            FrameRule::RotationMinimizing => {
                // double reflection
                let v1 = d[0] - prev.origin;
                let c1 = v1.dot(v1);
                if c1 == 0.0 {
                    prev.r
                } else {
                    let rl = prev.r - v1 * (2.0 / c1 * v1.dot(prev.r));
                    let tl = prev.t - v1 * (2.0 / c1 * v1.dot(prev.t));
                    let v2 = t1 - tl;
                    let c2 = v2.dot(v2);
                    if c2 == 0.0 {
                        rl
                    } else {
                        rl - v2 * (2.0 / c2 * v2.dot(rl))
                    }
                }
            }
            FrameRule::Frenet => {
                let n = d[2] - t1 * d[2].dot(t1);
                match n.try_normalize() {
                    Some(n) => {
                        if n.dot(prev.r) < 0.0 {
                            flips.push(w[1]);
                        }
                        n
                    }
                    // straight piece: keep the previous normal, made orthogonal to t
                    None => (prev.r - t1 * prev.r.dot(t1)).normalize_or(prev.r),
                }
            }
        };
        out.push(MovingFrame {
            origin: d[0],
            t: t1,
            r: (r - t1 * r.dot(t1)).normalize_or(r),
        });
    }
    Ok((out, flips))
}

/// Sweeps `profile` (placed as it should be at the trajectory's start) along `path`: the
/// exact sweep moves the profile with the moving frame. Returns a NURBS surface (u along
/// the profile, v along the path on `[0, 1]`) lofted through exact copies of the profile,
/// with sections doubled until the measured deviation from the exact sweep (at the
/// midpoints between sections, along every profile sample) is within `tolerance`.
pub fn sweep(
    profile: &NurbsCurve3,
    path: &NurbsCurve3,
    rule: FrameRule,
    tolerance: Tolerance,
) -> Result<(NurbsSurface3, SweepReport)> {
    let (a, b) = path.domain();
    let ts: Vec<f64> = (0..=FRAME_SAMPLES)
        .map(|i| {
            let s = i as f64 / FRAME_SAMPLES as f64;
            a * (1.0 - s) + b * s
        })
        .collect();
    let (fr, flips) = frames(path, rule, &ts)?;
    let (pa, pb) = profile.domain();
    let prof_samples: Vec<DVec3> = (0..=24)
        .map(|i| {
            let s = i as f64 / 24.0;
            profile.point(pa * (1.0 - s) + pb * s)
        })
        .collect::<Result<_>>()?;
    let mut sections = 4usize;
    loop {
        let step = FRAME_SAMPLES / sections;
        let copies: Vec<NurbsCurve3> = (0..=sections)
            .map(|k| {
                let f = fr[k * step];
                profile.map_points(|p| f.carry(&fr[0], p))
            })
            .collect::<Result<_>>()?;
        // rigid copies keep a closed profile closed up to rounding
        let closure = 1e-10 * profile.size().max(1.0);
        let (s, vk) = loft_with_parameters(&copies, 3, closure)?;
        // Between sections the error is the distance from the exact sweep (the profile in
        // the frame halfway) to the surface, found from the seed halfway in v.
        let mut err: f64 = 0.0;
        for k in 0..sections {
            let mid = k * step + step / 2;
            let v = 0.5 * (vk[k] + vk[k + 1]);
            for (i, p) in prof_samples.iter().enumerate() {
                let exact = fr[mid].carry(&fr[0], *p);
                let u = i as f64 / 24.0; // sections share the profile's parametrization
                let near = s.closest_point_near(exact, (u, v))?;
                err = err.max(near.distance);
            }
        }
        if err <= tolerance.get() || sections >= FRAME_SAMPLES / 2 {
            return Ok((
                s,
                SweepReport {
                    approximation: Approximation {
                        max_error: err,
                        segments: sections,
                    },
                    frenet_flips: flips,
                },
            ));
        }
        sections *= 2;
    }
}
