//! Layer 6: tessellation of B-rep faces into one indexed triangle mesh.
//!
//! Each edge is discretized once (`edge`); each face takes those points as the
//! constraints of a constrained Delaunay triangulation in its parameter plane, adds
//! interior points and refines until its triangles are within the chordal and angular
//! tolerances (`face`). Faces sharing an edge share its mesh vertices (the same
//! indices), so a closed shell gives a closed mesh without welding. Faces are meshed in
//! parallel and assembled in face order: the output is the same for any thread count.

mod classify;
mod crossings;
mod crowded;
mod edge;
mod face;
mod fidelity;
mod id_hash;
mod report;
mod sampler;

pub use classify::{PointClass, SolidClassifier};
pub use fidelity::{ExactBoundary, Fidelity};
pub use report::MeshReport;

use crate::math::{DVec2, DVec3, Tolerance};
use crate::topology::{FaceId, Model, ShellId, SolidId};
use crate::{Error, Result};
use edge::EdgeSamples;
use rayon::prelude::*;

/// Share of the tolerance that edge chords and refinement aim at. They measure the
/// deviation along the surface normal at a sample's parameters, which near the edge of a
/// parameter domain can be a little below the distance to the bounded surface that the
/// report measures; and edges use the same share, or every triangle spanning two of their
/// chords would fail refinement.
pub(crate) const REFINE_SHARE: f64 = 0.9;
/// Points one face (or one edge's chords) may have, whatever its size (memory).
pub(crate) const MAX_FACE_POINTS: usize = 20_000_000;

/// How closely a mesh must follow the surfaces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOptions {
    /// Chordal tolerance: the largest distance allowed between the mesh and the surface.
    pub tolerance: Tolerance,
    /// Angular tolerance in radians: the largest angle between the surface normals at
    /// the corners of a triangle, and between consecutive chords of an edge.
    pub angle: f64,
    /// Where a face cannot be brought within the tolerances in its budget, return the
    /// best mesh found (its report measures how far off it is) instead of an error.
    pub best_effort: bool,
}

impl MeshOptions {
    /// Validated options: `tolerance` positive and finite, `angle` in `(0, pi]` radians.
    pub fn new(tolerance: f64, angle: f64) -> Result<Self> {
        let tolerance = Tolerance::new(tolerance)?;
        if tolerance.get() <= 0.0 {
            return Err(Error::Degenerate {
                what: "mesh tolerance",
                why: "it must be positive",
            });
        }
        if !(angle > 0.0 && angle <= std::f64::consts::PI) {
            return Err(Error::Degenerate {
                what: "mesh angle",
                why: "it must be in (0, pi] radians",
            });
        }
        Ok(MeshOptions {
            tolerance,
            angle,
            best_effort: false,
        })
    }

    /// The same options, returning the best mesh where a face cannot meet them.
    pub fn with_best_effort(self) -> Self {
        MeshOptions {
            best_effort: true,
            ..self
        }
    }
}

/// The mesh of one B-rep face: its local vertices (each with the index of the shared
/// mesh position, its uv and its unit normal, oriented like the face) and triangles over
/// the local vertices, counter-clockwise seen from the side the face's normal points to.
/// A seam or pole vertex appears once per uv it has, all with the same position index.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceMesh {
    /// The face.
    pub face: FaceId,
    /// Per local vertex, its index into [`Mesh::positions`].
    pub vertices: Vec<u32>,
    /// Per local vertex, its parameters on the face's surface.
    pub uv: Vec<DVec2>,
    /// Per local vertex, the unit normal, oriented like the face.
    pub normals: Vec<DVec3>,
    /// Triangles over the local vertices.
    pub triangles: Vec<[u32; 3]>,
    /// The work its refinement took, within the face's budget.
    pub work: RefineWork,
    /// The chordal tolerance the face was meshed to: the one asked for, plus the widest
    /// tolerance of its edges and vertices where one is wider than the model's (the
    /// model places those points that far off the surface, and only triangles touching
    /// them are allowed the sum).
    pub tolerance: f64,
}

/// What refining one face took and left: passes run and points inserted (each bounded by
/// the face's budget), triangles kept although the normals at their corners turn by
/// more than the angle because they are already smaller than the tolerance (at corners
/// of zero angle, where boundary curves are tangent), and triangles still outside the
/// tolerances (only with [`MeshOptions::best_effort`]; otherwise that is an error).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RefineWork {
    /// Refinement passes run.
    pub passes: usize,
    /// Points inserted.
    pub inserted: usize,
    /// The face's budget of points.
    pub budget: usize,
    /// Triangles kept beyond the angle because they are within the tolerance.
    pub angle_waived: usize,
    /// Triangles still outside the tolerances.
    pub unmet: usize,
}

/// An indexed triangle mesh of faces: positions shared between faces along their common
/// edges, and one group per face with its triangles and normals.
pub type Mesh = crate::mesh::Mesh<FaceMesh>;

impl crate::mesh::Group for FaceMesh {
    fn vertices(&self) -> &[u32] {
        &self.vertices
    }
    fn normals(&self) -> &[DVec3] {
        &self.normals
    }
    fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
    fn name(&self) -> String {
        format!("face{}", self.face.index())
    }
}

/// Meshes the given faces to the options' tolerances.
///
/// ```
/// use knotwork::tessellate;
/// use knotwork::topology::primitives;
/// use knotwork::math::DVec3;
/// use knotwork::tessellate::MeshOptions;
/// use knotwork::topology::Model;
/// let mut m = Model::new(knotwork::math::Tolerance::new(1e-7)?);
/// let solid = primitives::add_box(&mut m, DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0))?;
/// let mesh = tessellate::mesh_solid(&m, solid, &MeshOptions::new(0.01, 0.5)?)?;
/// assert_eq!(mesh.triangle_count(), 12);
/// assert_eq!(mesh.positions.len(), 8);
/// # Ok::<(), knotwork::Error>(())
/// ```
pub fn mesh_faces(model: &Model, faces: &[FaceId], options: &MeshOptions) -> Result<Mesh> {
    mesh_faces_with_progress(model, faces, options, &|_, _| {})
}

/// [`mesh_faces`], calling `progress(done, total)` as each face's mesh is finished
/// (from whichever thread meshed it), for a caller that shows progress on large models.
///
/// ```
/// use knotwork::tessellate::{mesh_faces_with_progress, MeshOptions};
/// use knotwork::topology::{primitives, FaceId, Model};
/// use knotwork::math::{DVec3, Tolerance};
/// use std::sync::atomic::{AtomicUsize, Ordering};
/// let mut m = Model::new(Tolerance::new(1e-7)?);
/// primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE)?;
/// let faces: Vec<FaceId> = (0..m.counts().faces).map(FaceId::from_index).collect();
/// let calls = AtomicUsize::new(0);
/// let options = MeshOptions::new(0.01, 0.5)?;
/// mesh_faces_with_progress(&m, &faces, &options, &|done, total| {
///     assert!(done <= total && total == 6);
///     calls.fetch_add(1, Ordering::Relaxed);
/// })?;
/// assert_eq!(calls.load(Ordering::Relaxed), 6);
/// # Ok::<(), knotwork::Error>(())
/// ```
pub fn mesh_faces_with_progress(
    model: &Model,
    faces: &[FaceId],
    options: &MeshOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Mesh> {
    // the edges the faces use, each discretized once
    let edge_count = model.counts().edges;
    let mut uses: Vec<smallvec::SmallVec<[edge::EdgeUse; 2]>> =
        vec![smallvec::SmallVec::new(); edge_count];
    for &f in faces {
        let face = model.face(f)?;
        let surface = model.surface(face.surface)?;
        for &l in std::iter::once(&face.outer).chain(&face.holes) {
            for c in &model.loop_(l)?.coedges {
                uses[c.edge.index()].push((surface, &c.pcurve));
            }
        }
    }
    let used_ids: Vec<usize> = (0..edge_count).filter(|&i| !uses[i].is_empty()).collect();
    // one thread: no hand-over to the pool (it costs more than small models' work)
    let serial = rayon::current_num_threads() <= 1;
    let discretize = |&i: &usize| {
        edge::discretize_edge(model, crate::topology::EdgeId(i as u32), &uses[i], options)
    };
    let discretized: Vec<Result<EdgeSamples>> = if serial {
        used_ids.iter().map(discretize).collect()
    } else {
        used_ids.par_iter().map(discretize).collect()
    };
    let mut edges: Vec<Option<EdgeSamples>> = vec![None; edge_count];
    for (&i, s) in used_ids.iter().zip(discretized) {
        edges[i] = Some(s?);
    }
    crossings::separate_crossing_chords(model, faces, &mut edges, options)?;
    // shared positions: model vertices first, then edge interiors, in id order
    let mut positions: Vec<DVec3> = Vec::new();
    let mut vertex_index: Vec<Option<u32>> = vec![None; model.counts().vertices];
    let mut ids: Vec<EdgeIds> = vec![EdgeIds::default(); edge_count];
    // per shared position, the model vertex or edge it is a point of
    let mut owners: Vec<crowded::Owner> = Vec::new();
    for &i in &used_ids {
        let e = model.edge(crate::topology::EdgeId(i as u32))?;
        for v in [e.start, e.end] {
            if vertex_index[v.index()].is_none() {
                vertex_index[v.index()] = Some(positions.len() as u32);
                positions.push(model.vertex(v)?.point);
                owners.push(crowded::Owner::Vertex(v.index() as u32));
            }
        }
    }
    for &i in &used_ids {
        let e = model.edge(crate::topology::EdgeId(i as u32))?;
        let Some(s) = &edges[i] else { continue };
        let n = s.points.len();
        // the ends are the edge's vertices, indexed above
        ids[i] = EdgeIds {
            start: vertex_index[e.start.index()].unwrap_or(0),
            end: vertex_index[e.end.index()].unwrap_or(0),
            first: positions.len() as u32,
        };
        for p in &s.points[1..n - 1] {
            positions.push(*p);
            owners.push(crowded::Owner::Edge(i as u32));
        }
    }
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mesh_face = |&f: &FaceId| {
        let local = face::mesh_face(model, f, &edges, &ids, options, &[]);
        let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        progress(n, faces.len());
        local
    };
    // which faces are round each edge and vertex (for crowded diagonals) is found
    // beside the faces' meshing
    let (locals, around): (Vec<Result<face::LocalMesh>>, _) = if serial {
        (
            faces.iter().map(mesh_face).collect(),
            crowded::Adjacency::new(model, faces),
        )
    } else {
        rayon::join(
            || faces.par_iter().map(mesh_face).collect(),
            || crowded::Adjacency::new(model, faces),
        )
    };
    let around = around?;
    // the positions so far are boundary points, which faces share
    debug_assert_eq!(owners.len(), positions.len());
    let locals: Vec<face::LocalMesh> = locals.into_iter().collect::<Result<_>>()?;
    let mut out = place_faces(faces, locals, &mut positions)?;
    // faces thinner than the tolerance (a sliver between near-tangent surfaces) mesh
    // as their boundaries alone, and two of them over one boundary can pick the same
    // diagonal: a mesh edge of four triangles; a point in the middle of that diagonal
    // parts them
    for _ in 0..CROWDED_PASSES {
        let crowded = crowded::crowded_diagonals(&out, &owners, &around);
        if crowded.is_empty() {
            break;
        }
        for (k, extra) in crowded {
            let local = face::mesh_face(model, faces[k], &edges, &ids, options, &extra)?;
            if let Some(fm) = place_faces(&faces[k..=k], vec![local], &mut positions)?.pop() {
                out[k] = fm;
            }
        }
    }
    // positions not used by any triangle (replaced refinement points) stay: indices
    // must not move, and they cost nothing but space
    Ok(Mesh {
        positions,
        groups: out,
    })
}

/// Where an edge's samples are among the shared positions: its ends are its vertices',
/// its interior samples a run from `first` on.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct EdgeIds {
    start: u32,
    end: u32,
    first: u32,
}

impl EdgeIds {
    /// The shared position of sample `k` of the edge's `n`.
    pub(super) fn at(&self, k: usize, n: usize) -> u32 {
        if k == 0 {
            self.start
        } else if k + 1 == n {
            self.end
        } else {
            self.first + k as u32 - 1
        }
    }
}

/// Rounds of parting crowded diagonals: each parts every one it finds.
const CROWDED_PASSES: usize = 4;

/// A face's local mesh placed among the shared positions: its own points go to `own`,
/// which the positions hold from index `first` on.
fn face_mesh(f: FaceId, local: face::LocalMesh, first: usize, own: &mut [DVec3]) -> FaceMesh {
    let mut vertices = Vec::with_capacity(local.global.len());
    let mut next = 0;
    for (k, g) in local.global.iter().enumerate() {
        vertices.push(match g {
            Some(g) => *g,
            None => {
                own[next] = local.points[k];
                next += 1;
                (first + next - 1) as u32
            }
        });
    }
    // triangles with two corners on one position (at a pole) have no area
    let triangles = local
        .triangles
        .into_iter()
        .filter(|t| {
            let g = t.map(|i| vertices[i as usize]);
            g[0] != g[1] && g[1] != g[2] && g[0] != g[2]
        })
        .collect();
    FaceMesh {
        face: f,
        vertices,
        uv: local.uv,
        normals: local.normals,
        triangles,
        work: local.work,
        tolerance: local.tolerance,
    }
}

/// The faces' local meshes placed among the shared positions: each face's own points
/// appended, in face order, then every face indexed into them (in parallel).
fn place_faces(
    faces: &[FaceId],
    locals: Vec<face::LocalMesh>,
    positions: &mut Vec<DVec3>,
) -> Result<Vec<FaceMesh>> {
    let own: Vec<usize> = locals
        .iter()
        .map(|l| l.global.iter().filter(|g| g.is_none()).count())
        .collect();
    let start = positions.len();
    let total = start + own.iter().sum::<usize>();
    if total > u32::MAX as usize {
        return Err(Error::TooLarge {
            what: "mesh vertices",
            count: total,
            max: u32::MAX as usize,
        });
    }
    positions.resize(total, DVec3::ZERO);
    let mut chunks = Vec::with_capacity(own.len());
    let mut rest = &mut positions[start..];
    let mut first = start;
    for &n in &own {
        let (chunk, tail) = std::mem::take(&mut rest).split_at_mut(n);
        chunks.push((first, chunk));
        rest = tail;
        first += n;
    }
    let place =
        |((&f, local), (first, chunk)): ((&FaceId, face::LocalMesh), (usize, &mut [DVec3]))| {
            face_mesh(f, local, first, chunk)
        };
    Ok(if rayon::current_num_threads() <= 1 {
        faces.iter().zip(locals).zip(chunks).map(place).collect()
    } else {
        faces
            .par_iter()
            .zip(locals.into_par_iter())
            .zip(chunks.into_par_iter())
            .map(place)
            .collect()
    })
}

/// Meshes every face of a shell.
pub fn mesh_shell(model: &Model, shell: ShellId, options: &MeshOptions) -> Result<Mesh> {
    let faces = model.shell(shell)?.faces.clone();
    mesh_faces(model, &faces, options)
}

/// Meshes every face of every shell of a solid.
pub fn mesh_solid(model: &Model, solid: SolidId, options: &MeshOptions) -> Result<Mesh> {
    let mut faces = Vec::new();
    for &s in &model.solid(solid)?.shells {
        faces.extend(model.shell(s)?.faces.iter().copied());
    }
    mesh_faces(model, &faces, options)
}
