//! Crowded diagonals: faces thinner than the tolerance (a sliver between near-tangent
//! surfaces) mesh as their boundaries alone, and two of them over one boundary can pick
//! the same diagonal between two boundary points, a mesh edge of four triangles. Such
//! diagonals are found here, and a point in the middle of each parts them.

use super::FaceMesh;
use crate::math::DVec2;
use crate::topology::{FaceId, Model};
use crate::Result;
use rayon::prelude::*;
use smallvec::SmallVec;

/// What a shared position (a boundary point, which faces share) is a point of.
#[derive(Debug, Clone, Copy)]
pub(super) enum Owner {
    /// A model vertex (by index).
    Vertex(u32),
    /// The interior of a model edge (by index).
    Edge(u32),
}

/// A face's mesh edge between two shared positions: the positions' pair as one key, the
/// ends' local indices, and how many of the face's triangles use it.
struct SharedEdge {
    key: u64,
    ends: [u32; 2],
    uses: u32,
}

/// A face's mesh edges between two shared positions that another face can use too,
/// each once, by key: the face is `k`, and `faces_at` lists the faces that have a shared
/// position on their boundary. Only a face with both ends on its boundary can use an
/// edge, so an edge whose ends have no other face in common is left out (most of a
/// face's edges between boundary points join points of different model edges).
fn shared_edges<'a>(
    fm: &FaceMesh,
    k: u32,
    shared: u32,
    faces_at: &impl Fn(u32) -> &'a [u32],
) -> Vec<SharedEdge> {
    let mut all: Vec<(u64, [u32; 2])> = Vec::new();
    for t in &fm.triangles {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            let (ga, gb) = (fm.vertices[a as usize], fm.vertices[b as usize]);
            if ga < shared && gb < shared {
                let (fa, fb) = (faces_at(ga), faces_at(gb));
                if fa.iter().any(|&g| g != k && fb.contains(&g)) {
                    all.push((((ga.min(gb) as u64) << 32) | ga.max(gb) as u64, [a, b]));
                }
            }
        }
    }
    all.sort_unstable_by_key(|e| e.0);
    let mut edges: Vec<SharedEdge> = Vec::with_capacity(all.len());
    for (key, ends) in all {
        match edges.last_mut() {
            Some(e) if e.key == key => e.uses += 1,
            _ => edges.push(SharedEdge { key, ends, uses: 1 }),
        }
    }
    edges
}

/// The faces (indices in the meshed list) on each model edge and round each vertex.
pub(super) struct Adjacency {
    edge_faces: Vec<SmallVec<[u32; 2]>>,
    vertex_faces: Vec<SmallVec<[u32; 4]>>,
}

impl Adjacency {
    pub(super) fn new(model: &Model, faces: &[FaceId]) -> Result<Self> {
        let counts = model.counts();
        let mut edge_faces: Vec<SmallVec<[u32; 2]>> = vec![SmallVec::new(); counts.edges];
        let mut vertex_faces: Vec<SmallVec<[u32; 4]>> = vec![SmallVec::new(); counts.vertices];
        for (k, &f) in faces.iter().enumerate() {
            let face = model.face(f)?;
            let k = k as u32;
            for &l in std::iter::once(&face.outer).chain(&face.holes) {
                for c in &model.loop_(l)?.coedges {
                    let e = model.edge(c.edge)?;
                    let on = &mut edge_faces[c.edge.index()];
                    if !on.contains(&k) {
                        on.push(k);
                    }
                    for v in [e.start, e.end] {
                        let round = &mut vertex_faces[v.index()];
                        if !round.contains(&k) {
                            round.push(k);
                        }
                    }
                }
            }
        }
        Ok(Adjacency {
            edge_faces,
            vertex_faces,
        })
    }
}

/// Per face (its index in the meshed list), the middles in uv of its crowded diagonals,
/// each parted in the first face only. A face uses a mesh edge at most twice, so a
/// diagonal (an edge a face uses twice) is crowded when another face uses it too; only a
/// face with a boundary point at the diagonal's end can, and those are the faces of that
/// point's edge or vertex. `owners` says, per shared position, what it is a point of.
pub(super) fn crowded_diagonals(
    out: &[FaceMesh],
    owners: &[Owner],
    around: &Adjacency,
) -> Vec<(usize, Vec<DVec2>)> {
    let shared = owners.len() as u32;
    let serial = rayon::current_num_threads() <= 1;
    let faces_at = |g: u32| -> &[u32] {
        match owners[g as usize] {
            Owner::Vertex(v) => &around.vertex_faces[v as usize],
            Owner::Edge(e) => &around.edge_faces[e as usize],
        }
    };
    let edges_of = |(k, fm): (usize, &FaceMesh)| shared_edges(fm, k as u32, shared, &faces_at);
    let per_face: Vec<Vec<SharedEdge>> = if serial {
        out.iter().enumerate().map(edges_of).collect()
    } else {
        out.par_iter().enumerate().map(edges_of).collect()
    };
    // per face, its diagonals another face uses: (key, middle in uv)
    let find = |k: usize| -> Vec<(u64, DVec2)> {
        let mut found = Vec::new();
        for e in per_face[k].iter().filter(|e| e.uses == 2) {
            let (ga, gb) = ((e.key >> 32) as u32, e.key as u32);
            // the end on fewer faces has fewer to look through
            let (fa, fb) = (faces_at(ga), faces_at(gb));
            let others = if fa.len() <= fb.len() { fa } else { fb };
            let used = others.iter().any(|&g| {
                g as usize != k
                    && per_face[g as usize]
                        .binary_search_by_key(&e.key, |x| x.key)
                        .is_ok()
            });
            if used {
                let fm = &out[k];
                let [a, b] = e.ends;
                found.push((e.key, 0.5 * (fm.uv[a as usize] + fm.uv[b as usize])));
            }
        }
        found
    };
    let found: Vec<Vec<(u64, DVec2)>> = if serial {
        (0..out.len()).map(find).collect()
    } else {
        (0..out.len()).into_par_iter().map(find).collect()
    };
    let mut parted: std::collections::HashSet<u64> = Default::default();
    let mut crowded = Vec::new();
    for (k, diagonals) in found.into_iter().enumerate() {
        let mut middles: Vec<DVec2> = diagonals
            .into_iter()
            .filter(|(key, _)| parted.insert(*key))
            .map(|(_, m)| m)
            .collect();
        if !middles.is_empty() {
            // in a fixed order (the mesh does not depend on the edges' order)
            middles.sort_by(|p, q| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)));
            crowded.push((k, middles));
        }
    }
    crowded
}
