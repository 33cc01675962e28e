//! Faces of the two operands on one plane: their boundary edges cut where they cross
//! in it, the pieces that coincide matched (the result has one edge for both), and
//! each face given the other's edges, whose pieces inside it cut it as section edges
//! do. Which of two coinciding pieces a Boolean keeps is settled by their normals.

use super::paves::Paves;
use super::section::{closed_form, face_edges, named, on_edge, FaceEdges};
use crate::geometry::{intersect_coplanar_curves, CurveCurve, CurveGeom, SurfaceGeom};
use crate::topology::{EdgeId, FaceId, Model};
use crate::{Error, Result};
use std::collections::BTreeSet;

/// Cuts the boundary edges of every pair of faces on one surface where they cross
/// (and where one ends on the other), and records each face's foreign edges; the
/// pairs of edges that lie on one curve, first operand's first.
pub(super) fn cross_edges(model: &Model, paves: &mut Paves) -> Result<Vec<(EdgeId, EdgeId)>> {
    let mut done = BTreeSet::new();
    let mut overlaps = Vec::new();
    for (a, b) in paves.same_domain.clone() {
        let named = |e: Error| named(e, a, b);
        for f in [a, b] {
            if !matches!(
                model.surface(model.face(f)?.surface)?,
                SurfaceGeom::Plane(_)
            ) {
                return Err(named(Error::Unsupported {
                    what: "faces on one curved surface",
                    why: "coincident faces are merged on planes only",
                }));
            }
        }
        let (ea, eb) = (boundary_edges(model, a)?, boundary_edges(model, b)?);
        paves.foreign.entry(a).or_default().extend(&eb);
        paves.foreign.entry(b).or_default().extend(&ea);
        for &x in &ea {
            for &y in &eb {
                if done.insert((x, y)) && cross(model, paves, x, y).map_err(named)? {
                    overlaps.push((x, y));
                }
            }
        }
    }
    for edges in paves.foreign.values_mut() {
        edges.sort_unstable();
        edges.dedup();
    }
    Ok(overlaps)
}

/// Matches the pieces of overlapping edges (after every pave is in): a piece of the
/// second edge with the ends and middle of a piece of the first is that piece.
pub(super) fn match_coincident(
    model: &Model,
    paves: &mut Paves,
    overlaps: &[(EdgeId, EdgeId)],
) -> Result<()> {
    let tol = model.tolerance().get();
    for &(x, y) in overlaps {
        let (ex, ey) = (model.edge(x)?, model.edge(y)?);
        let (cx, cy) = (model.curve(ex.curve)?, model.curve(ey.curve)?);
        let reach = 2.0 * tol.max(ex.tolerance).max(ey.tolerance);
        let at = |c: &CurveGeom, r: (f64, f64), s: f64| c.point(r.0 + (r.1 - r.0) * s);
        let (px, py) = (paves.edge_pieces(model, x)?, paves.edge_pieces(model, y)?);
        for (ky, &(ry, vy)) in py.iter().enumerate() {
            let mid = at(cy, ry, 0.5)?;
            for (kx, &(rx, vx)) in px.iter().enumerate() {
                let ends = vx == vy || vx == [vy[1], vy[0]];
                if !ends || (at(cx, rx, 0.5)? - mid).length() > reach {
                    continue;
                }
                let q = at(cy, ry, 0.25)?;
                let same = (at(cx, rx, 0.25)? - q).length() < (at(cx, rx, 0.75)? - q).length();
                paves.coincident.insert((y, ky), ((x, kx), same));
                break;
            }
        }
    }
    Ok(())
}

/// The edges bounding a face, seams included, but for a pole's point edges.
fn boundary_edges(model: &Model, face: FaceId) -> Result<Vec<EdgeId>> {
    let FaceEdges {
        mut boundary,
        seams,
    } = face_edges(model, face)?;
    boundary.extend(seams);
    Ok(boundary)
}

/// Two edges of one plane: paves where they cross, or where one ends on the other if
/// they lie on one curve (then true).
fn cross(model: &Model, paves: &mut Paves, x: EdgeId, y: EdgeId) -> Result<bool> {
    let (ex, ey) = (model.edge(x)?.clone(), model.edge(y)?.clone());
    let (cx, _, _) = closed_form(model.curve(ex.curve)?)?;
    let (cy, _, _) = closed_form(model.curve(ey.curve)?)?;
    match intersect_coplanar_curves(&cx, &cy, model.tolerance())? {
        CurveCurve::Coincident => {
            for (e, other) in [(x, &ey), (y, &ex)] {
                for v in [other.start, other.end] {
                    if let Some(t) = on_edge(model, e, model.vertex(v)?.point)? {
                        paves.split_at(model, e, t, paves.vertex(v))?;
                    }
                }
            }
            Ok(true)
        }
        CurveCurve::Points(points) => {
            for p in points {
                let (Some(tx), Some(ty)) = (on_edge(model, x, p)?, on_edge(model, y, p)?) else {
                    continue;
                };
                let v = paves.vertex_at(model, p, &[ex.start, ex.end, ey.start, ey.end])?;
                paves.split_at(model, x, tx, v)?;
                paves.split_at(model, y, ty, v)?;
            }
            Ok(false)
        }
    }
}
