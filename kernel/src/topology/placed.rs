//! Copies of solids and shells from one model into another, moved by a placement (an
//! assembly's instances of a part). The copy keeps the parametrizations, so pcurves and
//! edge ranges carry over unchanged, and it is validated like any new entity.

use super::ids::*;
use super::model::{Coedge, Model};
use crate::geometry::Placement;
use crate::geometry::{CurveGeom, SurfaceGeom};
use crate::Result;
use std::collections::HashMap;

/// Ids of `src` already copied into the target.
#[derive(Default)]
struct CopyMap {
    vertices: HashMap<VertexId, VertexId>,
    edges: HashMap<EdgeId, EdgeId>,
}

impl Model {
    /// A copy of `src`'s solid `solid` moved by `m`, added to this model.
    pub fn add_placed_solid(
        &mut self,
        src: &Model,
        solid: SolidId,
        m: &Placement,
    ) -> Result<SolidId> {
        let mut map = CopyMap::default();
        let mut shells = Vec::new();
        for &sh in &src.solid(solid)?.shells {
            shells.push(self.copy_shell(src, sh, m, &mut map)?);
        }
        self.add_solid(shells)
    }

    /// A copy of `src`'s shell `shell` moved by `m`, added to this model.
    pub fn add_placed_shell(
        &mut self,
        src: &Model,
        shell: ShellId,
        m: &Placement,
    ) -> Result<ShellId> {
        self.copy_shell(src, shell, m, &mut CopyMap::default())
    }

    fn copy_shell(
        &mut self,
        src: &Model,
        shell: ShellId,
        m: &Placement,
        map: &mut CopyMap,
    ) -> Result<ShellId> {
        let mut faces = Vec::new();
        for &f in &src.shell(shell)?.faces {
            let face = src.face(f)?;
            let surface: SurfaceGeom = src.surface(face.surface)?.placed(m)?;
            let mut loops = Vec::new();
            for &l in std::iter::once(&face.outer).chain(&face.holes) {
                let mut coedges = Vec::new();
                for c in &src.loop_(l)?.coedges {
                    coedges.push(Coedge {
                        edge: self.copy_edge(src, c.edge, m, map)?,
                        reversed: c.reversed,
                        pcurve: c.pcurve.clone(),
                    });
                }
                loops.push(self.add_loop(coedges)?);
            }
            let sid = self.add_surface(surface);
            let outer = loops.remove(0);
            faces.push(self.add_face(sid, outer, loops, face.reversed)?);
        }
        self.add_shell(faces)
    }

    fn copy_edge(
        &mut self,
        src: &Model,
        e: EdgeId,
        m: &Placement,
        map: &mut CopyMap,
    ) -> Result<EdgeId> {
        if let Some(&id) = map.edges.get(&e) {
            return Ok(id);
        }
        let edge = src.edge(e)?;
        let curve: CurveGeom = src.curve(edge.curve)?.placed(m)?;
        let (a, b) = (
            self.copy_vertex(src, edge.start, m, map)?,
            self.copy_vertex(src, edge.end, m, map)?,
        );
        let cid = self.add_curve(curve);
        let id = self.add_edge(cid, edge.range, a, b)?;
        if edge.tolerance > self.tolerance().get() {
            self.widen_edge_tolerance(id, edge.tolerance)?;
        }
        map.edges.insert(e, id);
        Ok(id)
    }

    fn copy_vertex(
        &mut self,
        src: &Model,
        v: VertexId,
        m: &Placement,
        map: &mut CopyMap,
    ) -> Result<VertexId> {
        if let Some(&id) = map.vertices.get(&v) {
            return Ok(id);
        }
        let x = src.vertex(v)?;
        let id = self
            .add_vertex_with_tolerance(m.point(x.point), x.tolerance.max(self.tolerance().get()))?;
        map.vertices.insert(v, id);
        Ok(id)
    }
}
