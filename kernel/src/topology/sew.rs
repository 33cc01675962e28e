//! Sewing: faces built apart (one per patch, each with its own boundary edges) become one
//! shell whose coincident edges are shared. Vertices within the tolerance merge; then two
//! edges between the same vertices whose curves coincide within the tolerance (same or
//! opposite direction, parametrized alike up to an affine change) become one edge, the
//! second face's pcurve carried over to the kept edge's parameter.

use super::ids::{EdgeId, FaceId, ShellId, VertexId};
use super::model::Model;
use crate::topology::check;
use crate::{Error, Result};
use std::collections::BTreeMap;

/// Interior samples compared when deciding that two edges coincide.
const MATCH_SAMPLES: usize = 7;

/// What sewing did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SewReport {
    /// The shell holding all the sewn faces.
    pub shell: ShellId,
    /// Faces whose orientation was flipped to agree with their neighbours.
    pub flipped_faces: usize,
    /// Vertices merged into another.
    pub merged_vertices: usize,
    /// Edges replaced by a coincident one.
    pub merged_edges: usize,
    /// Edges still used by a single face (the shell's open boundary).
    pub free_edges: Vec<EdgeId>,
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Sews `faces` into one shell: see the module documentation. `tolerance` is the
/// largest distance between vertices or edge curves that are to be one.
pub fn sew(model: &mut Model, faces: &[FaceId], tolerance: f64) -> Result<SewReport> {
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(Error::Degenerate {
            what: "sewing tolerance",
            why: "it must be finite and not negative",
        });
    }
    // the edges and vertices the faces use
    let mut edge_ids: Vec<EdgeId> = Vec::new();
    for &f in faces {
        let face = model.face(f)?.clone();
        for l in std::iter::once(face.outer).chain(face.holes) {
            for c in &model.loop_(l)?.coedges {
                edge_ids.push(c.edge);
            }
        }
    }
    edge_ids.sort();
    edge_ids.dedup();
    let mut verts: Vec<VertexId> = Vec::new();
    for &e in &edge_ids {
        let edge = model.edge(e)?;
        verts.push(edge.start);
        verts.push(edge.end);
    }
    verts.sort();
    verts.dedup();

    // merge vertices: sweep along x, union those within the tolerance
    let pos: Vec<_> = verts
        .iter()
        .map(|&v| model.vertex(v).map(|x| x.point))
        .collect::<Result<_>>()?;
    let mut order: Vec<usize> = (0..verts.len()).collect();
    order.sort_by(|&a, &b| pos[a].x.total_cmp(&pos[b].x));
    let mut parent: Vec<usize> = (0..verts.len()).collect();
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if pos[j].x - pos[i].x > tolerance {
                break;
            }
            if (pos[j] - pos[i]).length() <= tolerance {
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                if ri != rj {
                    parent[ri.max(rj)] = ri.min(rj);
                }
            }
        }
    }
    let mut rep: BTreeMap<VertexId, VertexId> = BTreeMap::new();
    let mut merged_vertices = 0;
    for i in 0..verts.len() {
        let r = find(&mut parent, i);
        if r != i {
            merged_vertices += 1;
        }
        rep.insert(verts[i], verts[r]);
    }
    for &e in &edge_ids {
        let edge = model.edge_mut(e)?;
        edge.start = rep[&edge.start];
        edge.end = rep[&edge.end];
    }

    // candidate pairs: edges between the same two vertices
    let mut by_ends: BTreeMap<(VertexId, VertexId), Vec<EdgeId>> = BTreeMap::new();
    for &e in &edge_ids {
        if check::is_degenerate(model, e)? {
            continue;
        }
        let edge = model.edge(e)?;
        let key = (edge.start.min(edge.end), edge.start.max(edge.end));
        by_ends.entry(key).or_default().push(e);
    }
    let mut replace: BTreeMap<EdgeId, (EdgeId, bool)> = BTreeMap::new();
    for group in by_ends.values() {
        let mut taken = vec![false; group.len()];
        for i in 0..group.len() {
            if taken[i] {
                continue;
            }
            for j in i + 1..group.len() {
                if taken[j] {
                    continue;
                }
                if let Some(opposite) = coincide(model, group[i], group[j], tolerance)? {
                    replace.insert(group[j], (group[i], opposite));
                    taken[j] = true;
                    break;
                }
            }
        }
    }

    // carry the uses of replaced edges over to the kept ones
    for &f in faces {
        let face = model.face(f)?.clone();
        for l in std::iter::once(face.outer).chain(face.holes) {
            let n = model.loop_(l)?.coedges.len();
            for k in 0..n {
                let c = model.loop_(l)?.coedges[k].clone();
                let Some(&(keep, opposite)) = replace.get(&c.edge) else {
                    continue;
                };
                let (r_old, r_new) = (model.edge(c.edge)?.range, model.edge(keep)?.range);
                let pcurve = if opposite {
                    c.pcurve.reversed()
                } else {
                    c.pcurve.clone()
                };
                let (d0, d1) = pcurve.domain();
                let old = if opposite {
                    (d0 + d1 - r_old.1, d0 + d1 - r_old.0)
                } else {
                    r_old
                };
                if (old.0 - d0).abs() > 1e-12 * (d1 - d0).abs().max(1.0)
                    || (old.1 - d1).abs() > 1e-12 * (d1 - d0).abs().max(1.0)
                {
                    return Err(Error::Unsupported {
                        what: "sewing an edge whose pcurve extends beyond the edge",
                        why: "the pcurve's domain must be the edge's range",
                    });
                }
                let pcurve = pcurve.reparametrized(r_new.0, r_new.1)?;
                let cu = &mut model.loop_mut(l)?.coedges[k];
                cu.edge = keep;
                cu.reversed = c.reversed != opposite;
                cu.pcurve = pcurve;
            }
        }
    }

    let flipped_faces = orient(model, faces)?;

    // edges still used once
    let mut uses: BTreeMap<EdgeId, usize> = BTreeMap::new();
    for &f in faces {
        let face = model.face(f)?.clone();
        for l in std::iter::once(face.outer).chain(face.holes) {
            for c in &model.loop_(l)?.coedges {
                if !check::is_degenerate(model, c.edge)? {
                    *uses.entry(c.edge).or_default() += 1;
                }
            }
        }
    }
    let free_edges = uses
        .iter()
        .filter(|(_, &n)| n == 1)
        .map(|(&e, _)| e)
        .collect();
    let shell = model.add_shell(faces.to_vec())?;
    Ok(SewReport {
        shell,
        flipped_faces,
        merged_vertices,
        merged_edges: replace.len(),
        free_edges,
    })
}

/// Makes the faces' orientations agree across shared edges (each shared edge run in
/// opposite directions by its two faces), flipping faces breadth-first from the first
/// face of each connected group; returns how many were flipped.
fn orient(model: &mut Model, faces: &[FaceId]) -> Result<usize> {
    // per edge: (face index, runs forwards in the surface's sense)
    let mut uses: BTreeMap<EdgeId, Vec<(usize, bool)>> = BTreeMap::new();
    for (i, &f) in faces.iter().enumerate() {
        let face = model.face(f)?.clone();
        for l in std::iter::once(face.outer).chain(face.holes) {
            for c in &model.loop_(l)?.coedges {
                if !check::is_degenerate(model, c.edge)? {
                    uses.entry(c.edge).or_default().push((i, c.reversed));
                }
            }
        }
    }
    let mut neighbours: Vec<Vec<(usize, bool)>> = vec![Vec::new(); faces.len()];
    for list in uses.values() {
        if let [(a, ra), (b, rb)] = list[..] {
            if a != b {
                // same sense in both surfaces: exactly one of the two must flip
                let same = ra == rb;
                neighbours[a].push((b, same));
                neighbours[b].push((a, same));
            }
        }
    }
    let mut flip: Vec<Option<bool>> = vec![None; faces.len()];
    for start in 0..faces.len() {
        if flip[start].is_some() {
            continue;
        }
        flip[start] = Some(model.face(faces[start])?.reversed);
        let mut queue = std::collections::VecDeque::from([start]);
        while let Some(a) = queue.pop_front() {
            let fa = flip[a].unwrap_or(false);
            for &(b, same) in &neighbours[a] {
                if flip[b].is_none() {
                    flip[b] = Some(if same { !fa } else { fa });
                    queue.push_back(b);
                }
            }
        }
    }
    let mut flipped = 0;
    for (i, &f) in faces.iter().enumerate() {
        let want = flip[i].unwrap_or(false);
        let face = model.face_mut(f)?;
        if face.reversed != want {
            face.reversed = want;
            flipped += 1;
        }
    }
    Ok(flipped)
}

/// Whether edges `a` and `b` (between the same vertices) are one curve within
/// `tolerance`, parametrized alike up to an affine change: `Some(opposite)` says
/// whether `b` runs against `a`.
fn coincide(model: &Model, a: EdgeId, b: EdgeId, tolerance: f64) -> Result<Option<bool>> {
    let (ea, eb) = (model.edge(a)?, model.edge(b)?);
    let (ca, cb) = (model.curve(ea.curve)?, model.curve(eb.curve)?);
    let candidates: &[bool] = if ea.start == ea.end {
        &[false, true]
    } else if ea.start == eb.start {
        &[false]
    } else {
        &[true]
    };
    'dir: for &opposite in candidates {
        for k in 1..=MATCH_SAMPLES {
            let f = k as f64 / (MATCH_SAMPLES + 1) as f64;
            let ta = ea.range.0 + (ea.range.1 - ea.range.0) * f;
            let g = if opposite { 1.0 - f } else { f };
            let tb = eb.range.0 + (eb.range.1 - eb.range.0) * g;
            if (ca.point(ta)? - cb.point(tb)?).length() > tolerance {
                continue 'dir;
            }
        }
        return Ok(Some(opposite));
    }
    Ok(None)
}
