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

/// Rounds of halving: each halves every chord still crossing another, so the chords
/// shrink by 2^ROUNDS at most.
const ROUNDS: usize = 40;

/// One boundary chord in a face's uv: its ends, the edge and chord index it is, and the
/// model vertices at its ends (where it is the edge's first or last).
#[derive(Debug, Clone, Copy)]
struct Chord {
    a: DVec2,
    b: DVec2,
    edge: usize,
    k: usize,
    ends: [Option<usize>; 2],
}

fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Whether the chords cross or touch (an end of one on the other), apart from chords
/// that share an end: consecutive chords of an edge, and chords ending at one vertex.
fn chords_meet(p: &Chord, q: &Chord) -> bool {
    let consecutive = p.edge == q.edge && p.k.abs_diff(q.k) == 1;
    let at_vertex = p
        .ends
        .iter()
        .flatten()
        .any(|v| q.ends.iter().flatten().any(|w| v == w));
    if consecutive || at_vertex {
        return false;
    }
    let (d1, d2) = (cross(p.b - p.a, q.a - p.a), cross(p.b - p.a, q.b - p.a));
    let (d3, d4) = (cross(q.b - q.a, p.a - q.a), cross(q.b - q.a, p.b - q.a));
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0 && !(d1 == 0.0 && d2 == 0.0)
}

/// The face's boundary chords in uv, from the current edge samples.
fn face_chords(model: &Model, face: FaceId, edges: &[Option<EdgeSamples>]) -> Result<Vec<Chord>> {
    let f = model.face(face)?;
    let mut out = Vec::new();
    for &l in std::iter::once(&f.outer).chain(&f.holes) {
        for c in &model.loop_(l)?.coedges {
            let i = c.edge.index();
            let Some(Some(s)) = edges.get(i) else {
                continue;
            };
            let e = model.edge(c.edge)?;
            if s.degenerate {
                continue;
            }
            let (d0, d1) = c.pcurve.domain();
            let uv: Vec<DVec2> = s
                .params
                .iter()
                .map(|&t| c.pcurve.point(t.clamp(d0, d1)))
                .collect::<Result<_>>()?;
            let last = uv.len() - 2;
            for k in 0..=last {
                out.push(Chord {
                    a: uv[k],
                    b: uv[k + 1],
                    edge: i,
                    k,
                    ends: [
                        (k == 0).then_some(e.start.index()),
                        (k == last).then_some(e.end.index()),
                    ],
                });
            }
        }
    }
    Ok(out)
}

/// The chords of the face that meet another (sweep over u).
fn meeting(chords: &[Chord]) -> Vec<(usize, usize)> {
    let mut order: Vec<usize> = (0..chords.len()).collect();
    let lo = |c: &Chord| c.a.x.min(c.b.x);
    let hi = |c: &Chord| c.a.x.max(c.b.x);
    order.sort_by(|&x, &y| lo(&chords[x]).total_cmp(&lo(&chords[y])));
    let mut active: Vec<usize> = Vec::new();
    let mut out = Vec::new();
    for &i in &order {
        let c = &chords[i];
        let x = lo(c);
        active.retain(|&j| hi(&chords[j]) >= x);
        for &j in &active {
            let d = &chords[j];
            if c.a.y.max(c.b.y) < d.a.y.min(d.b.y) || d.a.y.max(d.b.y) < c.a.y.min(c.b.y) {
                continue;
            }
            if chords_meet(c, d) {
                out.push((i, j));
            }
        }
        active.push(i);
    }
    out
}

impl Model {
    /// Halves the edge chords that cross in the parameter plane of a face that uses them,
    /// until none do.
    pub(super) fn separate_crossing_chords(
        &self,
        faces: &[FaceId],
        edges: &mut [Option<EdgeSamples>],
        o: &MeshOptions,
    ) -> Result<()> {
        let tol = o.tolerance.get();
        let mut pending: Vec<FaceId> = faces.to_vec();
        for _ in 0..ROUNDS {
            // (edge, chord, a face it crosses on)
            let mut split: Vec<(usize, usize, usize)> = Vec::new();
            let mut still = Vec::new();
            for &f in &pending {
                let chords = face_chords(self, f, edges)?;
                let pairs = meeting(&chords);
                if pairs.is_empty() {
                    continue;
                }
                still.push(f);
                // the longer of the two (in uv): halving both would keep the picture
                // the same at every scale near a zero-angle corner, where the curves
                // part like two parabolas; halving the longer grades the chords toward
                // the corner
                for (i, j) in pairs {
                    let (p, q) = (&chords[i], &chords[j]);
                    let c = if (p.b - p.a).length() >= (q.b - q.a).length() {
                        p
                    } else {
                        q
                    };
                    split.push((c.edge, c.k, f.index()));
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
                let curve = self.curve(self.edge(crate::topology::EdgeId(e as u32))?.curve)?;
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
}
