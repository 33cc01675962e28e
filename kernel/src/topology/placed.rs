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

/// A copy of `src`'s solid `solid` moved by `m`, added to this model.
pub fn add_placed_solid(
    model: &mut Model,
    src: &Model,
    solid: SolidId,
    m: &Placement,
) -> Result<SolidId> {
    let mut map = CopyMap::default();
    let mut shells = Vec::new();
    for &sh in &src.solid(solid)?.shells {
        shells.push(copy_shell(model, src, sh, m, &mut map)?);
    }
    model.add_solid(shells)
}

/// A copy of `src`'s shell `shell` moved by `m`, added to this model.
pub fn add_placed_shell(
    model: &mut Model,
    src: &Model,
    shell: ShellId,
    m: &Placement,
) -> Result<ShellId> {
    copy_shell(model, src, shell, m, &mut CopyMap::default())
}

fn copy_shell(
    model: &mut Model,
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
                    edge: copy_edge(model, src, c.edge, m, map)?,
                    reversed: c.reversed,
                    pcurve: c.pcurve.clone(),
                });
            }
            loops.push(model.add_loop(coedges)?);
        }
        let sid = model.add_surface(surface);
        let outer = loops.remove(0);
        faces.push(model.add_face(sid, outer, loops, face.reversed)?);
    }
    model.add_shell(faces)
}

fn copy_edge(
    model: &mut Model,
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
        copy_vertex(model, src, edge.start, m, map)?,
        copy_vertex(model, src, edge.end, m, map)?,
    );
    let cid = model.add_curve(curve);
    let id = model.add_edge(cid, edge.range, a, b)?;
    if edge.tolerance > model.tolerance().get() {
        model.widen_edge_tolerance(id, edge.tolerance)?;
    }
    map.edges.insert(e, id);
    Ok(id)
}

fn copy_vertex(
    model: &mut Model,
    src: &Model,
    v: VertexId,
    m: &Placement,
    map: &mut CopyMap,
) -> Result<VertexId> {
    if let Some(&id) = map.vertices.get(&v) {
        return Ok(id);
    }
    let x = src.vertex(v)?;
    let id = model
        .add_vertex_with_tolerance(m.point(x.point), x.tolerance.max(model.tolerance().get()))?;
    map.vertices.insert(v, id);
    Ok(id)
}
