//! Boundary chords that cross in a face's parameter plane. Two boundary curves tangent
//! at a vertex (a zero-angle corner), or running close to each other, can be apart on the
//! face while their chords cross: the sagitta of one chord is more than the gap. The
//! chords involved are halved, on the edge itself so every face that uses the edge gets
//! the same points, until no two cross or the chords are within the tolerance (then the
//! boundaries themselves cross at the tolerance: an error naming the face and edges).

use super::edge::EdgeSamples;
use super::MeshOptions;
use crate::math::DVec2;
use crate::topology::{FaceId, Model};
use crate::{Error, Result};
use rayon::prelude::*;

/// Rounds of halving: each halves every chord still crossing another, so the chords
/// shrink by 2^ROUNDS at most.
const ROUNDS: usize = 40;

/// One boundary chord in a face's uv, as the face's polygon has it: its ends, the edge
/// and chord index it halves (none on a pole), the model vertices at its ends, and
/// where it is in its loop's polygon (`pos` of `count`).
#[derive(Debug, Clone, Copy)]
struct Chord {
    a: DVec2,
    b: DVec2,
    split: Option<(usize, usize)>,
    ends: [Option<usize>; 2],
    loop_: usize,
    pos: usize,
    count: usize,
}

/// A point of a face's boundary polygon: its uv, the edge chord it starts (none on a
/// pole) and the model vertex it is, if any.
type PolygonPoint = (DVec2, Option<(usize, usize)>, Option<usize>);

/// Whether the chords cross or touch (an end of one on the other), apart from chords
/// that share an end: neighbours in a polygon, and chords ending at one vertex.
fn chords_meet(p: &Chord, q: &Chord) -> bool {
    let next = |a: &Chord, b: &Chord| b.pos == if a.pos + 1 == a.count { 0 } else { a.pos + 1 };
    let neighbours = p.loop_ == q.loop_ && (next(p, q) || next(q, p));
    let at_vertex = p
        .ends
        .iter()
        .flatten()
        .any(|v| q.ends.iter().flatten().any(|w| v == w));
    if neighbours || at_vertex {
        return false;
    }
    let (d1, d2) = (
        (p.b - p.a).perp_dot(q.a - p.a),
        (p.b - p.a).perp_dot(q.b - p.a),
    );
    let (d3, d4) = (
        (q.b - q.a).perp_dot(p.a - q.a),
        (q.b - q.a).perp_dot(p.b - q.a),
    );
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0 && !(d1 == 0.0 && d2 == 0.0)
}

/// The face's boundary polygons in uv, from the current edge samples, as the face
/// mesher builds them (each edge use's points but its last: the next use starts there).
fn face_chords(model: &Model, face: FaceId, edges: &[Option<EdgeSamples>]) -> Result<Vec<Chord>> {
    let f = model.face(face)?;
    let mut out = Vec::new();
    for (li, &l) in std::iter::once(&f.outer).chain(&f.holes).enumerate() {
        // per polygon point: uv, the chord it starts (edge, index), its vertex
        let mut pts: Vec<PolygonPoint> = Vec::new();
        for c in &model.loop_(l)?.coedges {
            let i = c.edge.index();
            let Some(Some(s)) = edges.get(i) else {
                continue;
            };
            let e = model.edge(c.edge)?;
            let n = s.params.len();
            let (d0, d1) = c.pcurve.domain();
            for k in s.use_order(c.reversed) {
                let uv = c.pcurve.point(s.params[k].clamp(d0, d1))?;
                let chord = match (s.degenerate, c.reversed) {
                    (true, _) => None,
                    (false, false) => Some((i, k)),
                    (false, true) => Some((i, k - 1)),
                };
                let vertex = match (c.reversed, k) {
                    (false, 0) => Some(e.start.index()),
                    (true, k) if k == n - 1 => Some(e.end.index()),
                    _ => None,
                };
                pts.push((uv, chord, vertex));
            }
        }
        let count = pts.len();
        for k in 0..count {
            let (a, split, v0) = pts[k];
            let (b, _, v1) = pts[(k + 1) % count];
            out.push(Chord {
                a,
                b,
                split,
                ends: [v0, v1],
                loop_: li,
                pos: k,
                count,
            });
        }
    }
    Ok(out)
}

/// The chords of the face that meet another.
fn meeting(chords: &[Chord]) -> Vec<(usize, usize)> {
    let boxes: Vec<(DVec2, DVec2)> = chords
        .iter()
        .map(|c| (c.a.min(c.b), c.a.max(c.b)))
        .collect();
    let mut out = Vec::new();
    crate::math::overlapping_boxes(&boxes, |i, j| {
        if chords_meet(&chords[i], &chords[j]) {
            out.push((i, j));
        }
    });
    out
}

/// A chord to halve: its edge and index there, and a face it crosses on.
type Halving = (usize, usize, usize);

/// Halves the edge chords that cross in the parameter plane of a face that uses them,
/// until none do.
pub(super) fn separate_crossing_chords(
    model: &Model,
    faces: &[FaceId],
    edges: &mut [Option<EdgeSamples>],
    o: &MeshOptions,
) -> Result<()> {
    let tol = o.tolerance.get();
    let mut pending: Vec<FaceId> = faces.to_vec();
    for _ in 0..ROUNDS {
        let samples: &[Option<EdgeSamples>] = edges;
        let check = |&f: &FaceId| -> Result<Option<Vec<Halving>>> {
            let chords = face_chords(model, f, samples)?;
            let pairs = meeting(&chords);
            if pairs.is_empty() {
                return Ok(None);
            }
            // the longer of the two (in uv): halving both would keep the picture
            // the same at every scale near a zero-angle corner, where the curves
            // part like two parabolas; halving the longer grades the chords toward
            // the corner
            let mut split = Vec::with_capacity(pairs.len());
            for (i, j) in pairs {
                let (p, q) = (&chords[i], &chords[j]);
                let longer = (p.b - p.a).length() >= (q.b - q.a).length();
                let c = match (p.split, q.split) {
                    (Some(_), Some(_)) if longer => p,
                    (Some(_), None) => p,
                    _ => q,
                };
                let Some((e, k)) = c.split else {
                    return Err(Error::Tessellation {
                        face: f.index(),
                        why: "two pole segments of its boundary cross in the parameter plane"
                            .into(),
                    });
                };
                split.push((e, k, f.index()));
            }
            Ok(Some(split))
        };
        // faces are checked independently; one thread skips the pool's hand-over
        let checked: Vec<Result<Option<Vec<Halving>>>> = if rayon::current_num_threads() <= 1 {
            pending.iter().map(check).collect()
        } else {
            pending.par_iter().map(check).collect()
        };
        let mut split: Vec<Halving> = Vec::new();
        let mut still = Vec::new();
        for (&f, c) in pending.iter().zip(checked) {
            if let Some(s) = c? {
                still.push(f);
                split.extend(s);
            }
        }
        if split.is_empty() {
            return Ok(());
        }
        split.sort_unstable();
        split.dedup_by_key(|x| (x.0, x.1));
        // from the last chord of each edge back, so indices stay valid
        for &(e, k, face) in split.iter().rev() {
            let Some(s) = edges[e].as_mut() else { continue };
            let (t0, t1) = (s.params[k], s.params[k + 1]);
            let (p0, p1) = (s.points[k], s.points[k + 1]);
            if (p1 - p0).length() <= tol {
                return Err(Error::Tessellation {
                    face,
                    why: format!(
                        "its boundary crosses itself at the tolerance: chords of edge {e} \
                         shorter than {tol:e} still cross another in the parameter plane"
                    ),
                });
            }
            let t = 0.5 * (t0 + t1);
            let curve = model.curve(model.edge(crate::topology::EdgeId(e as u32))?.curve)?;
            s.params.insert(k + 1, t);
            s.points.insert(k + 1, curve.point(t)?);
        }
        pending = still;
    }
    Err(Error::Tessellation {
        face: pending.first().map_or(0, |f| f.index()),
        why: format!("boundary chords still cross after {ROUNDS} rounds of halving"),
    })
}
