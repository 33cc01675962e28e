//! One trimmed face: its boundary points (taken from the shared edge discretizations),
//! interior points laid out in rows whose spacing follows the surface's curvature, a
//! constrained Delaunay triangulation of both (spade), then refinement until every
//! triangle's centroid and edge midpoints are within the tolerances of the surface.

mod boundary;
mod density;
mod parity;
mod plane_map;
mod refine;
mod rows;

use super::edge::EdgeSamples;
use super::id_hash::IdMap;
use super::sampler::{Sample, Sampler};
use super::EdgeIds;
use super::{MeshOptions, RefineWork, MAX_FACE_POINTS, REFINE_SHARE};
use crate::geometry::SurfaceGeom;
use crate::math::{DVec2, DVec3};
use crate::topology::{FaceId, Model};
use crate::{Error, Result};
use spade::handles::FixedFaceHandle;
use spade::{ConstrainedDelaunayTriangulation, HasPosition, Point2, Triangulation};
use std::collections::VecDeque;

use boundary::*;
use density::*;
use parity::*;
use plane_map::*;
use refine::*;
use rows::*;

#[derive(Debug, Clone, Copy)]
struct Node {
    uv: Point2<f64>,
    id: u32,
}

impl HasPosition for Node {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.uv
    }
}

/// Per triangle: whether it lies outside the trim loops. Refinement only inserts points
/// inside, and the cavity an insertion retriangulates is bounded by constraint edges, so
/// every triangle it creates or reuses is inside: the default is right for new ones.
#[derive(Debug, Clone, Copy, Default)]
struct Outside(bool);

type Cdt = ConstrainedDelaunayTriangulation<Node, (), (), Outside>;

/// A face's mesh before global numbering: per local vertex its shared id (boundary) or
/// none (interior), uv, position and normal; triangles counter-clockwise seen from the
/// side the face's normal points to.
pub(super) struct LocalMesh {
    pub global: Vec<Option<u32>>,
    pub uv: Vec<DVec2>,
    pub points: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub work: RefineWork,
    pub tolerance: f64,
}

fn err(face: FaceId, why: impl Into<String>) -> Error {
    Error::Tessellation {
        face: face.index(),
        why: why.into(),
    }
}

struct Vertices {
    global: Vec<Option<u32>>,
    uv: Vec<DVec2>,
    points: Vec<DVec3>,
    normals: Vec<DVec3>,
    /// How far off the surface the model places the point beyond its own tolerance: a
    /// boundary point on an edge or vertex with a tolerance of its own; zero elsewhere.
    offset: Vec<f64>,
}

impl Vertices {
    /// Room for `n` vertices, and as many again for refinement's.
    fn with_capacity(n: usize) -> Self {
        let n = 2 * n;
        Vertices {
            global: Vec::with_capacity(n),
            uv: Vec::with_capacity(n),
            points: Vec::with_capacity(n),
            normals: Vec::with_capacity(n),
            offset: Vec::with_capacity(n),
        }
    }

    fn push(&mut self, global: Option<u32>, uv: DVec2, point: DVec3, normal: DVec3) -> u32 {
        self.push_off(global, uv, point, normal, 0.0)
    }

    fn push_off(
        &mut self,
        global: Option<u32>,
        uv: DVec2,
        point: DVec3,
        normal: DVec3,
        offset: f64,
    ) -> u32 {
        self.global.push(global);
        self.uv.push(uv);
        self.points.push(point);
        self.normals.push(normal);
        self.offset.push(offset);
        (self.uv.len() - 1) as u32
    }
}

/// Meshes one face, with `extra` points of its interior (in uv) among the nodes.
pub(super) fn mesh_face(
    model: &Model,
    face: FaceId,
    edges: &[Option<EdgeSamples>],
    ids: &[EdgeIds],
    o: &MeshOptions,
    extra: &[DVec2],
) -> Result<LocalMesh> {
    let f = model.face(face)?;
    let surface = model.surface(f.surface)?;
    let mut loops = boundary(model, face, edges, ids)?;
    let all = loops.iter().flatten();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in all {
        lo = lo.min(p.uv);
        hi = hi.max(p.uv);
    }
    if !(lo.is_finite() && hi.is_finite()) || loops.iter().any(|l| l.len() < 2) {
        return Err(err(face, "a trim loop has fewer than two points"));
    }
    let sampler = Sampler::new(surface, f.reversed, 0.5 * (lo + hi))
        .with_closed_form(lo, hi)
        .with_span_polynomials(lo, hi);
    merge_vertex_stutter(&mut loops, &sampler, o.tolerance.get());

    let segments = |loops: &[Vec<BoundaryPoint>]| -> Vec<(DVec2, DVec2)> {
        loops
            .iter()
            .flat_map(|l| (0..l.len()).map(move |i| (l[i].uv, l[(i + 1) % l.len()].uv)))
            .collect()
    };
    let (rows, plane, kappa) = if matches!(surface, SurfaceGeom::Plane(_)) {
        // flat: the boundary alone triangulates it exactly
        (Vec::new(), PlaneMap::identity(), 0.0)
    } else {
        rows(&sampler, surface, lo, hi, o)?
    };
    let segs = segments(&loops);
    let mut row_points: Vec<(f64, Vec<DVec2>)> = Vec::with_capacity(rows.len());
    for r in &rows {
        let mut pts = Vec::new();
        inside_points(r, &segs, &mut pts);
        row_points.push((r.v, pts));
    }
    expand_poles(&mut loops, &row_points);
    // a sliver thinner than the tolerance: one loop of two points, each edge one chord
    // between them, which the neighbouring faces' triangles share; the chord is the
    // face's mesh, within the tolerance of it (its edges are), and no triangle has area
    if loops.len() == 1 && loops[0].len() == 2 {
        return Ok(LocalMesh {
            global: Vec::new(),
            uv: Vec::new(),
            points: Vec::new(),
            normals: Vec::new(),
            triangles: Vec::new(),
            work: RefineWork::default(),
            tolerance: o.tolerance.get(),
        });
    }
    if loops.iter().any(|l| l.len() < 3) {
        return Err(err(face, "a trim loop has fewer than three points"));
    }

    let boundary_points: usize = loops.iter().map(Vec::len).sum();
    let points =
        boundary_points + row_points.iter().map(|(_, p)| p.len()).sum::<usize>() + extra.len();
    let mut vx = Vertices::with_capacity(points);
    let model_tolerance = model.tolerance().get();
    let mut nodes = Vec::with_capacity(points);
    let mut constraints = Vec::with_capacity(boundary_points);
    // a loop through one vertex twice (two boundary curves tangent there) has the same
    // boundary point twice, to rounding of its pcurves' ends: one node
    let mut placed: IdMap<u32, smallvec::SmallVec<[(BoundaryPoint, usize); 1]>> =
        IdMap::with_capacity_and_hasher(boundary_points, Default::default());
    let tolerance = o.tolerance.get();
    // a plane's one normal
    let flat = matches!(surface, SurfaceGeom::Plane(_)).then(|| sampler.sample(lo).normal);
    for l in &loops {
        let mut ring = Vec::with_capacity(l.len());
        for p in l {
            let at = placed.entry(p.global).or_default();
            let found = at
                .iter()
                .find(|(q, _)| one_point(&sampler, q, p, tolerance))
                .map(|&(_, node)| node);
            let node = match found {
                Some(node) => node,
                None => {
                    let n = flat.unwrap_or_else(|| sampler.sample(p.uv).normal);
                    let offset = if p.slack > model_tolerance {
                        p.slack
                    } else {
                        0.0
                    };
                    let id = vx.push_off(Some(p.global), p.uv, p.point, n, offset);
                    nodes.push(Node {
                        uv: plane.map(p.uv),
                        id,
                    });
                    at.push((*p, nodes.len() - 1));
                    nodes.len() - 1
                }
            };
            ring.push(node);
        }
        for k in 0..ring.len() {
            constraints.push([ring[k], ring[(k + 1) % ring.len()]]);
        }
    }
    for &uv in row_points.iter().flat_map(|(_, pts)| pts).chain(extra) {
        let s = sampler.sample(uv);
        let id = vx.push(None, uv, s.point, s.normal);
        nodes.push(Node {
            uv: plane.map(uv),
            id,
        });
    }
    let count = nodes.len();
    debug_assert!(nodes.iter().enumerate().all(|(k, n)| n.id as usize == k));
    let triangulate = |placed: Vec<Node>, constraints: Vec<[usize; 2]>| -> Result<(Cdt, usize)> {
        // the points first, then the boundary as constraints: with constraints given to
        // the bulk load, spade keeps its hull convex until the last is in (the boundary
        // is outermost, so nearly to the end), which costs more than adding them after
        let n = placed.len();
        let mut cdt = Cdt::try_bulk_load_cdt(placed, Vec::new(), |_| {})
            .map_err(|e| err(face, format!("triangulation failed: {e:?}")))?;
        if cdt.num_vertices() != n {
            // coincident points: the vertex handles are no longer the nodes' indices
            return Ok((cdt, 0));
        }
        let mut conflicts = 0usize;
        for [a, b] in constraints {
            if a == b {
                continue;
            }
            let [a, b] = [a, b].map(spade::handles::FixedVertexHandle::from_index);
            // empty: the segment crosses a constraint already in
            if cdt.try_add_constraint(a, b).is_empty() {
                conflicts += 1;
            }
        }
        Ok((cdt, conflicts))
    };
    // the stretched plane bends chords that cross an axis map's breakpoints, so boundary
    // curves a hair apart (tangent at a vertex) can cross in it though their chords do
    // not in uv: then the plane of the map's overall stretch, where chords stay straight
    let retry = (!plane.is_linear()).then(|| constraints.clone());
    // the nodes are placed in `plane` already
    let (mut cdt, mut conflicts) = triangulate(nodes, constraints)?;
    let plane = if let (true, Some(constraints)) = (conflicts > 0, retry) {
        let linear = plane.linear();
        // node k is vertex k
        let placed = (0..count)
            .map(|k| Node {
                uv: linear.map(vx.uv[k]),
                id: k as u32,
            })
            .collect();
        (cdt, conflicts) = triangulate(placed, constraints)?;
        linear
    } else {
        plane
    };
    if conflicts > 0 {
        return Err(err(
            face,
            format!("{conflicts} boundary segments cross at the tolerance's discretization"),
        ));
    }
    if cdt.num_vertices() != count {
        return Err(err(face, "boundary points coincide in the parameter plane"));
    }

    mark_outside(&mut cdt);
    let work = if matches!(surface, SurfaceGeom::Plane(_)) {
        // a plane's triangles lie on it, with its one normal
        RefineWork::default()
    } else {
        refine(
            &mut cdt, &mut vx, &sampler, &plane, kappa, f.reversed, o, face,
        )?
    };

    let mut triangles = Vec::new();
    for t in cdt.inner_faces() {
        if t.data().0 {
            continue;
        }
        let [a, b, c] = t.vertices().map(|v| v.data().id);
        triangles.push(if f.reversed { [a, c, b] } else { [a, b, c] });
    }
    Ok(LocalMesh {
        global: vx.global,
        uv: vx.uv,
        points: vx.points,
        normals: vx.normals,
        triangles,
        work,
        tolerance: o.tolerance.get() + vx.offset.iter().fold(0.0, |a: f64, &b| a.max(b)),
    })
}
