//! Faces of the two operands on one surface (a plane, or one cylinder, cone, sphere or
//! torus): their boundary edges cut where they cross on it, the pieces that coincide
//! matched (the result has one edge for both), and each face given the other's edges,
//! whose pieces inside it cut it as section edges do. Which of two coinciding pieces a
//! Boolean keeps is settled by their normals.

use super::paves::Paves;
use super::section::{closed_form, face_edges, named, on_edge, on_one_bspline_surface, FaceEdges};
use crate::geometry::{
    intersect_coplanar_curves, intersect_curve_piece, CurveCurve, CurveGeom, CurveIntersection,
    Frame, Plane, SurfaceGeom,
};
use crate::math::DVec3;
use crate::topology::{bbox, EdgeId, Model};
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
            if matches!(
                model.surface(model.face(f)?.surface)?,
                SurfaceGeom::Nurbs(_)
            ) {
                return Err(named(on_one_bspline_surface()));
            }
        }
        let surface = model.surface(model.face(a)?.surface)?;
        let (fa, fb) = (face_edges(model, a)?, face_edges(model, b)?);
        // a seam bounds nothing in space: it is cut where the other's edges cross it,
        // but does not cut the other face
        paves.foreign.entry(a).or_default().extend(&fb.boundary);
        paves.foreign.entry(b).or_default().extend(&fa.boundary);
        let all = |f: FaceEdges| -> Vec<EdgeId> { f.boundary.into_iter().chain(f.seams).collect() };
        let (ea, eb) = (all(fa), all(fb));
        for &x in &ea {
            for &y in &eb {
                if done.insert((x, y)) && cross(model, paves, surface, x, y).map_err(named)? {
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

/// The plane a line or conic lies in, if it has one: a conic's own; for a line, the one
/// through it and the given normal of the surface it lies on (across the surface).
fn plane_of(curve: &CurveGeom, normal: DVec3) -> Option<Plane> {
    match curve {
        CurveGeom::Ellipse(e) => Some(Plane { frame: *e.frame() }),
        CurveGeom::Line(l) => {
            let n = l.direction().cross(normal).try_normalize()?;
            Frame::from_normal(l.origin(), n)
                .ok()
                .map(|frame| Plane { frame })
        }
        _ => None,
    }
}

/// The plane of an edge's line or conic, across `surface` at the edge's middle.
fn across(
    model: &Model,
    surface: &SurfaceGeom,
    curve: &CurveGeom,
    edge: &crate::topology::Edge,
) -> Result<Option<Plane>> {
    let mid = model
        .curve(edge.curve)?
        .point(0.5 * (edge.range.0 + edge.range.1))?;
    let Some(uv) = surface.analytic_parameters(mid) else {
        return Ok(None);
    };
    // at a pole the normal is not defined: no plane across there
    Ok(match surface.parametric().normal(uv.x, uv.y) {
        Ok(n) => plane_of(curve, n),
        Err(_) => None,
    })
}

/// Whether `curve` (a line or conic) lies in `plane`, within `tol`.
fn in_plane(curve: &CurveGeom, plane: &Plane, tol: f64) -> bool {
    let off = |p: DVec3| (p - plane.frame.origin()).dot(plane.frame.z()).abs() <= tol;
    match curve {
        CurveGeom::Line(l) => off(l.origin()) && off(l.point(1.0)),
        CurveGeom::Ellipse(e) => {
            (0..4).all(|k| off(e.point(k as f64 * 0.5 * std::f64::consts::PI)))
        }
        _ => false,
    }
}

/// Two edges of one surface: paves where they cross, or where one ends on the other if
/// they lie on one curve (then true). Curves in one plane meet in closed form; else one
/// crosses the plane of the other (a conic's, or a line's across the surface), and the
/// points where it does on both edges are where they meet.
fn cross(
    model: &Model,
    paves: &mut Paves,
    surface: &SurfaceGeom,
    x: EdgeId,
    y: EdgeId,
) -> Result<bool> {
    let (ex, ey) = (model.edge(x)?.clone(), model.edge(y)?.clone());
    // edges whose boxes are apart cannot meet
    let (bx, by) = (bbox::edge_box(model, x)?, bbox::edge_box(model, y)?);
    let reach = model.tolerance().get().max(ex.tolerance).max(ey.tolerance);
    let gap = (bx.min - by.max).max(by.min - bx.max);
    if gap.max_element() > 2.0 * reach {
        return Ok(false);
    }
    let (cx, cy) = (
        closed_form(model.curve(ex.curve)?)?,
        closed_form(model.curve(ey.curve)?)?,
    );
    let tol = model.tolerance();
    let answer = if matches!(surface, SurfaceGeom::Plane(_)) {
        intersect_coplanar_curves(&cx.0, &cy.0, tol)?
    } else {
        let (px, py) = (
            across(model, surface, &cx.0, &ex)?,
            across(model, surface, &cy.0, &ey)?,
        );
        let cutting = match (px, py) {
            (Some(p), _) if in_plane(&cy.0, &p, tol.get()) => None,
            (_, Some(p)) => Some((&cx, &ex, p)),
            (Some(p), None) => Some((&cy, &ey, p)),
            (None, None) => {
                return Err(Error::Unsupported {
                    what: "two edges on one curved surface",
                    why: "neither lies in a plane (two traced sections)",
                })
            }
        };
        match cutting {
            None => intersect_coplanar_curves(&cx.0, &cy.0, tol)?,
            Some(((curve, offset, scale), e, plane)) => {
                let (a, b) = (offset + scale * e.range.0, offset + scale * e.range.1);
                let plane = SurfaceGeom::Plane(plane);
                match intersect_curve_piece(curve, (a.min(b), a.max(b)), &plane, tol)? {
                    CurveIntersection::Points(h) => {
                        CurveCurve::Points(h.into_iter().map(|h| h.point).collect())
                    }
                    CurveIntersection::Empty => CurveCurve::Points(Vec::new()),
                    // the curve lies in the other's plane after all
                    CurveIntersection::OnSurface => intersect_coplanar_curves(&cx.0, &cy.0, tol)?,
                }
            }
        }
    };
    match answer {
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
