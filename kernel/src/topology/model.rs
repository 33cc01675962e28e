//! The B-rep arena: storage of vertices, edges, loops, faces, shells and solids and the
//! geometry they sit on, their typed ids, and validation of each entity on the way in.
//! The operations on it (primitives, sweeps, faces, mass properties, bounding boxes,
//! sewing, checks) are modules beside it taking `&Model` or `&mut Model`.

use super::ids::*;
use super::trim::{classify_in_loops, validate_loops, Classification, PcurveUse};
use crate::error::TrimError;
use crate::geometry::{CurveGeom, SurfaceGeom};
use crate::math::{DVec2, DVec3, Tolerance};
use crate::{Error, Result};

/// A vertex: a point and the tolerance within which edges meet it.
#[derive(Debug, Clone, PartialEq)]
pub struct Vertex {
    /// Where it is.
    pub point: DVec3,
    /// How far the edges meeting it may end from `point`.
    pub tolerance: f64,
}

/// An edge: a piece `[range.0, range.1]` of a 3D curve between two vertices, and the
/// tolerance within which its pcurves follow it (at least the model's).
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    /// The 3D curve.
    pub curve: CurveId,
    /// The piece of the curve's parameter range the edge covers.
    pub range: (f64, f64),
    /// The vertex at `range.0`.
    pub start: VertexId,
    /// The vertex at `range.1`.
    pub end: VertexId,
    /// How far its pcurves may lie from its curve.
    pub tolerance: f64,
}

/// The sizes of a model's topology arenas: ids run from 0 below each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    /// Vertices.
    pub vertices: usize,
    /// Edges.
    pub edges: usize,
    /// Faces.
    pub faces: usize,
    /// Shells.
    pub shells: usize,
    /// Solids.
    pub solids: usize,
}

/// The sizes of a model's loop, curve and surface arenas.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GeometryCounts {
    /// Trim loops.
    pub loops: usize,
    /// Curves.
    pub curves: usize,
    /// Surfaces.
    pub surfaces: usize,
}

/// A use of an edge by a loop. The pcurve is the edge in the face's parameter plane,
/// parametrized like the edge's 3D curve over its range (OCCT's and STEP's convention);
/// `reversed` says the loop runs the edge from its end to its start.
#[derive(Debug, Clone, PartialEq)]
pub struct Coedge {
    /// The edge used.
    pub edge: EdgeId,
    /// Whether the loop runs the edge from its end to its start.
    pub reversed: bool,
    /// The edge in the face's parameter plane.
    pub pcurve: crate::geometry::Pcurve,
}

/// A closed chain of edge uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    /// The edge uses, in order round the loop.
    pub coedges: Vec<Coedge>,
}

/// A face: the part of a surface inside its outer loop and outside its holes. `reversed`
/// flips the face's normal against the surface's.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    /// The surface it lies on.
    pub surface: SurfaceId,
    /// The outer loop (counter-clockwise in uv).
    pub outer: LoopId,
    /// The holes (clockwise in uv).
    pub holes: Vec<LoopId>,
    /// Whether the face's outward normal is the surface normal reversed.
    pub reversed: bool,
}

/// A connected set of faces.
#[derive(Debug, Clone, PartialEq)]
pub struct Shell {
    /// The faces.
    pub faces: Vec<FaceId>,
}

/// A solid bounded by shells (the first the outer one).
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    /// The outer shell first, then the shells of voids.
    pub shells: Vec<ShellId>,
}

/// The arena of a B-rep model. Every reference is a typed id into it; entities are added,
/// validated on the way in, and never removed (ids stay valid).
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    tolerance: Tolerance,
    vertices: Vec<Vertex>,
    edges: Vec<Edge>,
    loops: Vec<Loop>,
    faces: Vec<Face>,
    shells: Vec<Shell>,
    solids: Vec<Solid>,
    curves: Vec<CurveGeom>,
    surfaces: Vec<SurfaceGeom>,
}

macro_rules! getter {
    ($fn:ident, $field:ident, $id:ty, $t:ty, $what:literal) => {
        #[doc = concat!("The ", $what, " with this id.")]
        pub fn $fn(&self, id: $id) -> Result<&$t> {
            self.$field.get(id.index()).ok_or(Error::UnknownId {
                what: $what,
                index: id.index(),
            })
        }
    };
}

impl Model {
    /// An empty model whose entities meet within `tolerance` (a length).
    pub fn new(tolerance: Tolerance) -> Self {
        Model {
            tolerance,
            vertices: Vec::new(),
            edges: Vec::new(),
            loops: Vec::new(),
            faces: Vec::new(),
            shells: Vec::new(),
            solids: Vec::new(),
            curves: Vec::new(),
            surfaces: Vec::new(),
        }
    }

    /// The model's length tolerance.
    pub fn tolerance(&self) -> Tolerance {
        self.tolerance
    }

    getter!(vertex, vertices, VertexId, Vertex, "vertex");
    getter!(edge, edges, EdgeId, Edge, "edge");
    getter!(loop_, loops, LoopId, Loop, "loop");
    getter!(face, faces, FaceId, Face, "face");
    getter!(shell, shells, ShellId, Shell, "shell");
    getter!(solid, solids, SolidId, Solid, "solid");
    getter!(curve, curves, CurveId, CurveGeom, "curve");
    getter!(surface, surfaces, SurfaceId, SurfaceGeom, "surface");

    pub(crate) fn edge_mut(&mut self, id: EdgeId) -> Result<&mut Edge> {
        self.edges.get_mut(id.index()).ok_or(Error::UnknownId {
            what: "edge",
            index: id.index(),
        })
    }

    pub(crate) fn face_mut(&mut self, id: FaceId) -> Result<&mut Face> {
        self.faces.get_mut(id.index()).ok_or(Error::UnknownId {
            what: "face",
            index: id.index(),
        })
    }

    pub(crate) fn loop_mut(&mut self, id: LoopId) -> Result<&mut Loop> {
        self.loops.get_mut(id.index()).ok_or(Error::UnknownId {
            what: "loop",
            index: id.index(),
        })
    }

    /// How many vertices, edges, faces, shells and solids the model holds.
    pub fn counts(&self) -> Counts {
        Counts {
            vertices: self.vertices.len(),
            edges: self.edges.len(),
            faces: self.faces.len(),
            shells: self.shells.len(),
            solids: self.solids.len(),
        }
    }

    /// The ids of every solid, in the order they were added.
    pub fn solids(&self) -> Vec<SolidId> {
        (0..self.solids.len()).map(SolidId::from_index).collect()
    }

    /// How many loops, curves and surfaces (the arenas [`Model::counts`] leaves out).
    pub fn geometry_counts(&self) -> GeometryCounts {
        GeometryCounts {
            loops: self.loops.len(),
            curves: self.curves.len(),
            surfaces: self.surfaces.len(),
        }
    }

    /// Adds a vertex with its own tolerance (at least the model's): how a vertex read
    /// from a file keeps the tolerance it was written with.
    pub fn add_vertex_with_tolerance(&mut self, point: DVec3, tolerance: f64) -> Result<VertexId> {
        if !point.is_finite() {
            return Err(Error::NotFinite { what: "vertex" });
        }
        if !(tolerance.is_finite() && tolerance >= self.tolerance.get()) {
            return Err(Error::Degenerate {
                what: "vertex tolerance",
                why: "it must be finite and at least the model's",
            });
        }
        self.vertices.push(Vertex { point, tolerance });
        Ok(VertexId(self.vertices.len() as u32 - 1))
    }

    /// Adds a vertex at `point` with the model's tolerance.
    pub fn add_vertex(&mut self, point: DVec3) -> Result<VertexId> {
        if !point.is_finite() {
            return Err(Error::NotFinite { what: "vertex" });
        }
        self.vertices.push(Vertex {
            point,
            tolerance: self.tolerance.get(),
        });
        Ok(VertexId(self.vertices.len() as u32 - 1))
    }

    /// Adds a curve edges can lie on.
    pub fn add_curve(&mut self, c: CurveGeom) -> CurveId {
        self.curves.push(c);
        CurveId(self.curves.len() as u32 - 1)
    }

    /// Adds a surface faces can lie on.
    pub fn add_surface(&mut self, s: SurfaceGeom) -> SurfaceId {
        self.surfaces.push(s);
        SurfaceId(self.surfaces.len() as u32 - 1)
    }

    /// Adds an edge; its curve's ends over `range` must be at its vertices (within their
    /// tolerances).
    pub fn add_edge(
        &mut self,
        curve: CurveId,
        range: (f64, f64),
        start: VertexId,
        end: VertexId,
    ) -> Result<EdgeId> {
        let c = self.curve(curve)?;
        let (a, b) = (c.point(range.0)?, c.point(range.1)?);
        for (p, v, which) in [(a, start, "start"), (b, end, "end")] {
            let vx = self.vertex(v)?;
            let gap = (p - vx.point).length();
            if gap.is_nan() || gap > vx.tolerance {
                return Err(Error::EdgeMissesVertex {
                    end: which,
                    gap,
                    tolerance: vx.tolerance,
                });
            }
        }
        self.edges.push(Edge {
            curve,
            range,
            start,
            end,
            tolerance: self.tolerance.get(),
        });
        Ok(EdgeId(self.edges.len() as u32 - 1))
    }

    /// Widens an edge's tolerance to `tolerance` (never narrows it): how an edge read from
    /// a file that lies off its faces by more than the model's tolerance keeps its own,
    /// as the writer's kernel did, without loosening every other edge.
    pub fn widen_edge_tolerance(&mut self, edge: EdgeId, tolerance: f64) -> Result<()> {
        if !(tolerance.is_finite() && tolerance >= self.tolerance.get()) {
            return Err(Error::Degenerate {
                what: "edge tolerance",
                why: "it must be finite and at least the model's",
            });
        }
        let e = self.edge_mut(edge)?;
        e.tolerance = e.tolerance.max(tolerance);
        Ok(())
    }

    /// Adds a loop of edge uses (its pcurves are checked when a face takes it).
    pub fn add_loop(&mut self, coedges: Vec<Coedge>) -> Result<LoopId> {
        for c in &coedges {
            self.edge(c.edge)?;
        }
        self.loops.push(Loop { coedges });
        Ok(LoopId(self.loops.len() as u32 - 1))
    }

    pub(crate) fn traversals_of(&self, l: LoopId) -> Result<Vec<PcurveUse<'_>>> {
        self.traversals(l)
    }

    fn traversals(&self, l: LoopId) -> Result<Vec<PcurveUse<'_>>> {
        self.loop_(l)?
            .coedges
            .iter()
            .map(|c| {
                Ok(PcurveUse {
                    curve: &c.pcurve,
                    range: self.edge(c.edge)?.range,
                    reversed: c.reversed,
                })
            })
            .collect()
    }

    /// The parameter-plane gap allowed between consecutive pcurve ends: the model
    /// tolerance over the surface's smallest speed would be exact; a fixed small fraction
    /// of the domain is used instead where the surface is unbounded.
    pub(crate) fn uv_gap(&self, s: &SurfaceGeom) -> f64 {
        let ((u0, u1), (v0, v1)) = s.domain();
        let size = (u1 - u0).abs().max((v1 - v0).abs());
        if size.is_finite() && size > 0.0 {
            1e-9 * size
        } else {
            self.tolerance.get()
        }
    }

    /// Adds a face after validating its loops: closed, outer counter-clockwise, holes
    /// clockwise, no self-intersections, holes inside the outer loop and apart, and every
    /// pcurve on the surface within its edge's tolerance of the 3D edge.
    pub fn add_face(
        &mut self,
        surface: SurfaceId,
        outer: LoopId,
        holes: Vec<LoopId>,
        reversed: bool,
    ) -> Result<FaceId> {
        let s = self.surface(surface)?;
        let mut loops = vec![self.traversals(outer)?];
        for &h in &holes {
            loops.push(self.traversals(h)?);
        }
        validate_loops(&loops, self.uv_gap(s))?;
        for (li, &l) in std::iter::once(&outer).chain(&holes).enumerate() {
            self.check_pcurves(s, l, li)?;
        }
        self.faces.push(Face {
            surface,
            outer,
            holes,
            reversed,
        });
        Ok(FaceId(self.faces.len() as u32 - 1))
    }

    fn check_pcurves(&self, s: &SurfaceGeom, l: LoopId, li: usize) -> Result<()> {
        for (ci, c) in self.loop_(l)?.coedges.iter().enumerate() {
            let e = self.edge(c.edge)?;
            let tol = e.tolerance;
            let curve = self.curve(e.curve)?;
            let mut worst: f64 = 0.0;
            for k in 0..=16 {
                let t = e.range.0 + (e.range.1 - e.range.0) * k as f64 / 16.0;
                let uv = c
                    .pcurve
                    .point(t.min(c.pcurve.domain().1).max(c.pcurve.domain().0))?;
                worst = worst.max((s.point(uv.x, uv.y)? - curve.point(t)?).length());
            }
            if worst > tol || worst.is_nan() {
                return Err(TrimError::PcurveMismatch {
                    loop_index: li,
                    coedge: ci,
                    distance: worst,
                    tolerance: tol,
                }
                .into());
            }
        }
        Ok(())
    }

    /// Sets which way the face's normal points against its surface's (its loops stay in
    /// the surface's parameter plane, so they stay valid).
    pub fn set_face_reversed(&mut self, face: FaceId, reversed: bool) -> Result<()> {
        self.face_mut(face)?.reversed = reversed;
        Ok(())
    }

    /// Whether the uv point lies inside the face's trimmed domain.
    pub fn classify_uv(&self, face: FaceId, uv: DVec2) -> Result<Classification> {
        let f = self.face(face)?;
        let mut loops = vec![self.traversals(f.outer)?];
        for &h in &f.holes {
            loops.push(self.traversals(h)?);
        }
        Ok(classify_in_loops(&loops, uv))
    }

    /// Adds a shell of faces that exist.
    pub fn add_shell(&mut self, faces: Vec<FaceId>) -> Result<ShellId> {
        for &f in &faces {
            self.face(f)?;
        }
        self.shells.push(Shell { faces });
        Ok(ShellId(self.shells.len() as u32 - 1))
    }

    /// Adds a solid of shells that exist, the outer one first.
    pub fn add_solid(&mut self, shells: Vec<ShellId>) -> Result<SolidId> {
        for &s in &shells {
            self.shell(s)?;
        }
        self.solids.push(Solid { shells });
        Ok(SolidId(self.solids.len() as u32 - 1))
    }
}
