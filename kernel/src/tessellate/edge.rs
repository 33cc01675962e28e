//! Edge discretization: each edge is cut once into chords within the chordal and angular
//! tolerances, and every face that uses the edge takes exactly these points, so meshes of
//! neighbouring faces share their boundary vertices bit for bit.

use super::{MeshOptions, REFINE_SHARE};
use crate::math::{DVec2, DVec3};
use crate::topology::{CurveGeom, EdgeId, Model, SurfaceGeom};
use crate::Result;

/// A face's view of an edge: its surface and the edge's pcurve on it.
pub(super) type EdgeUse<'a> = (&'a SurfaceGeom, &'a crate::topology::Pcurve);

/// The unit surface normal along the pcurve at `t` (unoriented; `None` at a pole).
fn use_normal((s, c): EdgeUse, t: f64) -> Option<DVec3> {
    let (a, b) = c.domain();
    let uv: DVec2 = c.point(t.clamp(a, b)).ok()?;
    let d = s.derivatives1_clamped(uv.x, uv.y);
    d[1][0].cross(d[0][1]).try_normalize()
}

/// What a chord end knows: parameter, point, tangent and the normal of each face.
#[derive(Debug, Clone)]
struct End {
    t: f64,
    p: DVec3,
    tangent: DVec3,
    normals: Vec<Option<DVec3>>,
}

/// The largest angle the surface normals of the edge's faces turn through between two
/// chord ends: chords must keep it within the angular tolerance too, or the triangles on
/// them could never meet it.
fn normal_turn(a: &End, b: &End) -> f64 {
    a.normals
        .iter()
        .zip(&b.normals)
        .map(|(x, y)| match (x, y) {
            (Some(x), Some(y)) => x.dot(*y).clamp(-1.0, 1.0).acos(),
            _ => 0.0,
        })
        .fold(0.0, f64::max)
}

fn end_at(curve: &CurveGeom, uses: &[EdgeUse], t: f64, p: Option<DVec3>) -> Result<End> {
    let d = curve.derivatives2(t)?;
    Ok(End {
        t,
        p: p.unwrap_or(d[0]),
        tangent: d[1],
        normals: uses.iter().map(|&u| use_normal(u, t)).collect(),
    })
}

/// Density samples per piece of the curve (between knots, or the whole range).
const DENSITY_SAMPLES: usize = 16;
/// How often a chord may still be halved when its measured deviation is too large.
const MAX_SPLIT_DEPTH: usize = 24;

/// The discretization of one edge: increasing parameters over the edge's range and the
/// points there (the ends are the edge's vertices, exactly).
#[derive(Debug, Clone)]
pub(super) struct EdgeSamples {
    pub params: Vec<f64>,
    pub points: Vec<DVec3>,
    /// A pole: the edge is one point; faces spread its samples along their pcurves.
    pub degenerate: bool,
}

impl EdgeSamples {
    /// The indices of the samples a loop takes from this edge, in the loop's direction:
    /// all but the last it reaches, where the next edge use starts.
    pub fn use_order(&self, reversed: bool) -> impl Iterator<Item = usize> {
        let n = self.params.len();
        (0..n - 1).map(move |k| if reversed { n - 1 - k } else { k })
    }
}

fn breakpoints(curve: &CurveGeom, (a, b): (f64, f64)) -> Vec<f64> {
    let mut cuts = vec![a];
    if let CurveGeom::Nurbs(c) = curve {
        cuts.extend(
            c.knots()
                .interior_breakpoints()
                .into_iter()
                .filter(|&k| k > a && k < b),
        );
    }
    cuts.push(b);
    cuts
}

/// Samples needed per unit parameter at `t`: chords of length `sqrt(8 tol / kappa)` keep
/// the sagitta within `tol`, and turning by at most `angle` per chord.
fn density(curve: &CurveGeom, t: f64, o: &MeshOptions) -> Result<f64> {
    let d = curve.derivatives2(t)?;
    let speed = d[1].length();
    if speed <= f64::MIN_POSITIVE {
        return Ok(0.0);
    }
    let kappa = d[1].cross(d[2]).length() / (speed * speed * speed);
    let tol = o.tolerance.get() * REFINE_SHARE;
    Ok(speed * (kappa / (8.0 * tol)).sqrt().max(kappa / o.angle))
}

fn chord_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let l2 = ab.length_squared();
    let s = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * s)).length()
}

fn angle_between(a: DVec3, b: DVec3) -> f64 {
    let (la, lb) = (a.length(), b.length());
    if la <= f64::MIN_POSITIVE || lb <= f64::MIN_POSITIVE {
        return 0.0;
    }
    (a.dot(b) / (la * lb)).clamp(-1.0, 1.0).acos()
}

impl Model {
    pub(super) fn discretize_edge(
        &self,
        id: EdgeId,
        uses: &[EdgeUse],
        o: &MeshOptions,
    ) -> Result<EdgeSamples> {
        let e = self.edge(id)?;
        let curve = self.curve(e.curve)?;
        // a plane's normal does not turn
        let curved: Vec<EdgeUse> = uses
            .iter()
            .copied()
            .filter(|(s, _)| !matches!(s, SurfaceGeom::Plane(_)))
            .collect();
        let uses = &curved[..];
        let (a, b) = e.range;
        let (pa, pb) = (self.vertex(e.start)?.point, self.vertex(e.end)?.point);
        if self.is_degenerate(id)? {
            return Ok(EdgeSamples {
                params: vec![a, b],
                points: vec![pa, pb],
                degenerate: true,
            });
        }
        // cumulative sample count along the edge, then equal shares of it
        let cuts = breakpoints(curve, (a, b));
        let mut ts = vec![a];
        let mut cum = vec![0.0];
        let mut prev = density(curve, a, o)?;
        let mut prev_normals: Vec<Option<DVec3>> = uses.iter().map(|&u| use_normal(u, a)).collect();
        for w in cuts.windows(2) {
            for k in 1..=DENSITY_SAMPLES {
                let t = w[0] + (w[1] - w[0]) * k as f64 / DENSITY_SAMPLES as f64;
                let d = density(curve, t, o)?;
                let last = *cum.last().unwrap_or(&0.0);
                let t_prev = ts[ts.len() - 1];
                let along = 0.5 * (prev + d) * (t - t_prev);
                let normals: Vec<Option<DVec3>> = uses.iter().map(|&u| use_normal(u, t)).collect();
                let turn = prev_normals
                    .iter()
                    .zip(&normals)
                    .map(|(x, y)| match (x, y) {
                        (Some(x), Some(y)) => x.dot(*y).clamp(-1.0, 1.0).acos(),
                        _ => 0.0,
                    })
                    .fold(0.0, f64::max)
                    / o.angle;
                cum.push(last + along.max(turn));
                ts.push(t);
                prev = d;
                prev_normals = normals;
            }
        }
        let total = *cum.last().unwrap_or(&0.0);
        let min_segments = if e.start == e.end { 3 } else { 1 };
        if total.is_nan() || total > super::face::MAX_FACE_POINTS as f64 {
            return Err(crate::Error::TooLarge {
                what: "chords of one edge's mesh",
                count: if total.is_finite() {
                    total as usize
                } else {
                    usize::MAX
                },
                max: super::face::MAX_FACE_POINTS,
            });
        }
        let n = (total.ceil() as usize).max(min_segments);
        let mut params = Vec::with_capacity(n + 1);
        params.push(a);
        let mut k = 0;
        for j in 1..n {
            let target = total * j as f64 / n as f64;
            if total > 0.0 {
                while k + 1 < cum.len() - 1 && cum[k + 1] < target {
                    k += 1;
                }
                let span = cum[k + 1] - cum[k];
                let f = if span > 0.0 {
                    (target - cum[k]) / span
                } else {
                    0.0
                };
                params.push(ts[k] + (ts[k + 1] - ts[k]) * f);
            } else {
                params.push(crate::math::sample_param(a, b, j, n));
            }
        }
        params.push(b);
        // measure every chord; halve the ones that are still too far from the curve
        let mut out_t = vec![params[0]];
        let mut out_p = vec![pa];
        let last = params.len() - 1;
        let mut start = end_at(curve, uses, params[0], Some(pa))?;
        for i in 1..=last {
            let fixed = if i == last { Some(pb) } else { None };
            let end = end_at(curve, uses, params[i], fixed)?;
            self.refine_chord(id, curve, uses, &start, &end, o, 0, &mut out_t, &mut out_p)?;
            start = end;
        }
        Ok(EdgeSamples {
            params: out_t,
            points: out_p,
            degenerate: false,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn refine_chord(
        &self,
        id: EdgeId,
        curve: &CurveGeom,
        uses: &[EdgeUse],
        a: &End,
        b: &End,
        o: &MeshOptions,
        depth: usize,
        out_t: &mut Vec<f64>,
        out_p: &mut Vec<DVec3>,
    ) -> Result<()> {
        let tol = o.tolerance.get() * REFINE_SHARE;
        let mut far = false;
        for f in [0.25, 0.5, 0.75] {
            if chord_distance(curve.point(a.t + (b.t - a.t) * f)?, a.p, b.p) > tol {
                far = true;
                break;
            }
        }
        let turns = angle_between(a.tangent, b.tangent) > o.angle || normal_turn(a, b) > o.angle;
        if (far || turns) && depth < MAX_SPLIT_DEPTH {
            let mid = end_at(curve, uses, 0.5 * (a.t + b.t), None)?;
            self.refine_chord(id, curve, uses, a, &mid, o, depth + 1, out_t, out_p)?;
            self.refine_chord(id, curve, uses, &mid, b, o, depth + 1, out_t, out_p)?;
            return Ok(());
        }
        // the angle may stay unmet at the last halving (the normals of a face turn
        // without bound toward its pole, where a chord this short is within the
        // tolerance); the distance may not
        if far && !o.best_effort {
            return Err(crate::Error::MeshEdge {
                edge: id.index(),
                why: format!(
                    "a chord over [{}, {}] still leaves the curve by more than the tolerance \
                     after {MAX_SPLIT_DEPTH} halvings",
                    a.t, b.t
                ),
            });
        }
        out_t.push(b.t);
        out_p.push(b.p);
        Ok(())
    }
}
