//! Section edges of two faces: where their surfaces meet (closed forms), cut where the
//! boundary edges of either face cross the other's surface, and kept where the piece
//! lies inside both faces. The cut points come from the edge-face intersections, so a
//! section edge ends exactly where the faces' boundaries say.

use crate::geometry::pcurve_fit::pcurve_box;
use crate::geometry::{
    intersect_curve_piece, intersect_curve_surface, intersect_surfaces, march_surfaces, CurveGeom,
    CurveIntersection, MarchRegion, Pcurve, SurfaceGeom, SurfaceIntersection,
};
use crate::math::{nearest_turn, DVec2, DVec3, Tolerance};
use crate::topology::{Classification, EdgeId, FaceId, Model};
use crate::{Error, Result};
use std::f64::consts::TAU;

/// A piece of the curve where two faces' surfaces meet that lies inside both faces.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionEdge {
    /// The two faces, in the order asked.
    pub faces: (FaceId, FaceId),
    /// The curve: a line, circle or ellipse.
    pub curve: CurveGeom,
    /// The piece of the curve's parameter range.
    pub range: (f64, f64),
    /// Whether the faces touch along it without crossing.
    pub tangent: bool,
    /// The edge of one of the faces it runs along, if it does (a seam, or a boundary
    /// edge lying inside the other face): then the edge's piece is the section, and the
    /// other face is cut by it.
    pub along: Option<EdgeId>,
    /// Whether it is a whole closed curve no boundary or other section crosses.
    pub closed: bool,
    /// A traced section's pcurves on the two faces (in their order), on the curve's
    /// parameter; `None` where the curve is in closed form.
    pub pcurves: Option<[Pcurve; 2]>,
    /// Where it starts and ends on the faces' boundaries: the boundary edges crossing
    /// the other surface there (one or more: at a corner several edges meet). Empty
    /// for a closed section, and where it ends at another section crossing it.
    pub ends: [Vec<EdgeHit>; 2],
}

/// Where a boundary edge crosses the other face's surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeHit {
    /// The edge.
    pub edge: EdgeId,
    /// The edge's parameter there.
    pub t: f64,
    /// The point.
    pub point: DVec3,
}

/// How two faces meet.
#[derive(Debug, Clone, PartialEq)]
pub enum FaceSection {
    /// Along these section edges (none: they do not meet, or touch at points only).
    Edges(Vec<SectionEdge>),
    /// On one surface: the faces overlap where their trims do (coplanar faces).
    SameDomain,
}

/// The section edges of faces `a` and `b` of `model`.
pub fn section_edges(model: &Model, a: FaceId, b: FaceId) -> Result<FaceSection> {
    let tol = model.tolerance();
    let sa = model.surface(model.face(a)?.surface)?;
    let sb = model.surface(model.face(b)?.surface)?;
    let closed_forms = match intersect_surfaces(sa, sb, tol) {
        Ok(SurfaceIntersection::Empty | SurfaceIntersection::Points(_)) => {
            return Ok(FaceSection::Edges(Vec::new()))
        }
        Ok(SurfaceIntersection::Coincident) => return Ok(FaceSection::SameDomain),
        Ok(SurfaceIntersection::Curves(c)) => Some(c),
        Err(Error::Unsupported { .. }) => None,
        Err(e) => return Err(named(e, a, b)),
    };
    // where either face's boundary crosses the other's surface: on one of the curves
    let mut crossings = boundary_hits(model, a, sb).map_err(|e| named(e, a, b))?;
    crossings.extend(boundary_hits(model, b, sa).map_err(|e| named(e, a, b))?);
    let curves = match closed_forms {
        Some(c) => c,
        // no closed form: traced, from the boundary crossings first
        None => {
            let Some(region) = march_region(model, a, b)? else {
                return Ok(FaceSection::Edges(Vec::new()));
            };
            let spline = |s: &SurfaceGeom| matches!(s, SurfaceGeom::Nurbs(_));
            if (spline(sa) || spline(sb)) && share_a_region(sa, sb, &region, tol.get())? {
                return Err(named(on_one_bspline_surface(), a, b));
            }
            let seeds: Vec<DVec3> = crossings.iter().map(|h| h.point).collect();
            march_surfaces(sa, sb, &region, &seeds, tol).map_err(|e| named(e, a, b))?
        }
    };
    let mut out = Vec::new();
    for (i, c) in curves.iter().enumerate() {
        let mut hits: Vec<(f64, Option<EdgeHit>)> = Vec::new();
        for &h in &crossings {
            let t = parameter(&c.curve, h.point)?;
            if (c.curve.point(t)? - h.point).length() <= ON_CURVE * tol.get() {
                hits.push((t, Some(h)));
            }
        }
        // where the pair's other curves cross this one (the two ellipses of crossing
        // cylinders of one radius, at the points where the cylinders touch)
        for (j, d) in curves.iter().enumerate() {
            if j != i {
                for p in curve_crossings(&c.curve, &d.curve, tol)? {
                    hits.push((parameter(&c.curve, p)?, None));
                }
            }
        }
        hits.sort_by(|x, y| x.0.total_cmp(&y.0));
        // hits within the tolerance of each other along the section are one cut
        let mut cuts: Vec<(f64, Vec<EdgeHit>)> = Vec::new();
        for (t, h) in hits {
            match cuts.last_mut() {
                Some((at, group)) if t - *at <= tol.get() => group.extend(h),
                _ => cuts.push((t, h.into_iter().collect())),
            }
        }
        let period = period(&c.curve)?;
        if let (Some(period), true) = (period, cuts.len() > 1) {
            let (first, last) = (cuts[0].0, cuts[cuts.len() - 1].0);
            if first + period - last <= tol.get() {
                let (_, tail) = cuts.pop().unwrap_or_default();
                cuts[0].1.extend(tail);
            }
        }
        let closed = cuts.is_empty() && period.is_some();
        let pieces: Vec<Piece> = match period {
            Some(period) => match cuts.len() {
                0 => vec![((0.0, period), [Vec::new(), Vec::new()])],
                n => (0..n)
                    .map(|k| {
                        let (t0, h0) = &cuts[k];
                        let (t1, h1) = match cuts.get(k + 1) {
                            Some((t, h)) => (*t, h),
                            None => (cuts[0].0 + period, &cuts[0].1),
                        };
                        ((*t0, t1), [h0.clone(), h1.clone()])
                    })
                    .collect(),
            },
            None => cuts
                .windows(2)
                .map(|w| ((w[0].0, w[1].0), [w[0].1.clone(), w[1].1.clone()]))
                .collect(),
        };
        // a traced closed curve is one turn of its parameter: a piece across its start
        // has no parameter range on it
        if let (CurveGeom::Nurbs(n), Some(_)) = (&c.curve, period) {
            let end = n.domain().1;
            if pieces.iter().any(|((_, t1), _)| *t1 > end + tol.get()) {
                return Err(named(
                    Error::Unsupported {
                        what: "a traced closed section",
                        why: "it is cut, but not at the point its trace started from",
                    },
                    a,
                    b,
                ));
            }
        }
        for ((t0, t1), ends) in pieces {
            if t1 - t0 <= tol.get() {
                continue;
            }
            let mid = c.curve.point(0.5 * (t0 + t1))?;
            let (in_a, in_b) = (inside_face(model, a, mid)?, inside_face(model, b, mid)?);
            let along = match (in_a, in_b) {
                (true, true) => match seam_under(model, a, mid)? {
                    Some(e) => Some(e),
                    None => seam_under(model, b, mid)?,
                },
                // on a boundary edge of one face, inside the other: that edge cuts it
                (true, false) => match boundary_along(model, b, &c.curve, (t0, t1))? {
                    Some(e) => Some(e),
                    None => continue,
                },
                (false, true) => match boundary_along(model, a, &c.curve, (t0, t1))? {
                    Some(e) => Some(e),
                    None => continue,
                },
                (false, false) => continue,
            };
            out.push(SectionEdge {
                faces: (a, b),
                curve: c.curve.clone(),
                range: (t0, t1),
                tangent: c.tangent,
                along,
                closed,
                pcurves: c.pcurves.clone(),
                ends,
            });
        }
    }
    Ok(FaceSection::Edges(out))
}

/// The points where two section curves of one pair of surfaces cross: one curve with
/// the other's plane (an ellipse's), kept where on the other. Traced sections of one
/// pair are separate branches: the tracer stops where branches meet (the surfaces
/// touch there).
fn curve_crossings(c: &CurveGeom, d: &CurveGeom, tol: Tolerance) -> Result<Vec<DVec3>> {
    let (CurveGeom::Ellipse(e), CurveGeom::Line(_) | CurveGeom::Ellipse(_)) = (d, c) else {
        return Ok(Vec::new());
    };
    let plane = SurfaceGeom::Plane(crate::geometry::Plane { frame: *e.frame() });
    let CurveIntersection::Points(hits) = intersect_curve_surface(c, &plane, tol)? else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for h in hits {
        if (d.point(parameter(d, h.point)?)? - h.point).length() <= ON_CURVE * tol.get() {
            out.push(h.point);
        }
    }
    Ok(out)
}

/// How far, in model tolerances, a boundary crossing may lie from a section curve and
/// still cut it: the crossing is computed on the edge, the curve from the surfaces.
const ON_CURVE: f64 = 10.0;

/// A piece of a section curve between two cuts: its range and the hits at its ends.
type Piece = ((f64, f64), [Vec<EdgeHit>; 2]);

/// Where the section of two faces is traced: the overlap of their boxes, and each
/// face's uv box; `None` where the boxes are apart.
fn march_region(model: &Model, a: FaceId, b: FaceId) -> Result<Option<MarchRegion>> {
    let (la, ha) = super::broad_phase::face_box(model, a)?;
    let (lb, hb) = super::broad_phase::face_box(model, b)?;
    let (lo, hi) = (la.max(lb), ha.min(hb));
    if !lo.cmple(hi).all() {
        return Ok(None);
    }
    // a margin so that a trace runs past the faces' boundaries before it stops
    let margin = 1e-3 * (hi - lo).length() + 10.0 * model.tolerance().get();
    let uv_box = |face: FaceId| -> Result<(DVec2, DVec2)> {
        let f = model.face(face)?;
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for &l in std::iter::once(&f.outer).chain(&f.holes) {
            for c in &model.loop_(l)?.coedges {
                let (l, h) = pcurve_box(&c.pcurve, model.edge(c.edge)?.range)?;
                lo = lo.min(l);
                hi = hi.max(h);
            }
        }
        Ok((lo, hi))
    };
    Ok(Some(MarchRegion {
        space: (lo - DVec3::splat(margin), hi + DVec3::splat(margin)),
        windows: [uv_box(a)?, uv_box(b)?],
    }))
}

/// The refusal of two faces on one B-spline surface.
pub(super) fn on_one_bspline_surface() -> Error {
    Error::Unsupported {
        what: "faces on one B-spline surface",
        why: "coincident faces are merged on planes and analytic surfaces only",
    }
}

/// Samples per direction over the first face's uv box in the test for surfaces that
/// share a region.
const SHARED_SAMPLES: usize = 5;

/// Whether the two surfaces (one at least a B-spline) coincide over part of the first
/// face's uv box: the four corners of a cell of its grid lie on the second surface,
/// within `tol` (a curve where the surfaces cross can run through a row of the grid's
/// points, not round a cell). Traced, such a pair would wander along the region, never
/// crossing.
fn share_a_region(
    sa: &SurfaceGeom,
    sb: &SurfaceGeom,
    region: &MarchRegion,
    tol: f64,
) -> Result<bool> {
    let (lo, hi) = region.windows[0];
    let n = SHARED_SAMPLES;
    let mut on = vec![false; n * n];
    for i in 0..n {
        for j in 0..n {
            let f = |k: usize| (k as f64 + 0.5) / n as f64;
            let uv = lo + (hi - lo) * DVec2::new(f(i), f(j));
            let p = sa.derivatives1_clamped(uv.x, uv.y)[0][0];
            on[i * n + j] = crate::geometry::surface_distance(sb, p)?.1 <= tol;
        }
    }
    let cell = |i: usize, j: usize| {
        on[i * n + j] && on[(i + 1) * n + j] && on[i * n + j + 1] && on[(i + 1) * n + j + 1]
    };
    Ok((0..n - 1).any(|i| (0..n - 1).any(|j| cell(i, j))))
}

/// An unsupported case named by the two faces it arose on.
pub(super) fn named(e: Error, a: FaceId, b: FaceId) -> Error {
    match e {
        Error::Unsupported { what, why } => Error::UnsupportedFacePair {
            faces: (a.index(), b.index()),
            what,
            why,
        },
        other => other,
    }
}

/// An edge's curve as the intersections take it (a line, conic or B-spline) and its
/// parameter as an affine function `s = offset + scale t` of the edge's: the curve
/// itself, or the iso-line a curve on a surface runs along.
pub(super) fn closed_form(curve: &CurveGeom) -> Result<(CurveGeom, f64, f64)> {
    match curve {
        CurveGeom::Nurbs(n) => Ok(match straight_segment(n) {
            Some(line) => line,
            None => (curve.clone(), 0.0, 1.0),
        }),
        CurveGeom::Line(_) | CurveGeom::Ellipse(_) => Ok((curve.clone(), 0.0, 1.0)),
        CurveGeom::OnSurface(c) => c
            .pcurve
            .as_line()
            .and_then(|(o, d)| c.surface.iso_curve(o, d))
            .map(|i| (i.curve, i.offset, i.scale))
            .ok_or(Error::Unsupported {
                what: "an edge's curve",
                why: "a curve on a surface off its iso-lines has no closed form",
            }),
    }
}

/// A straight segment as a NURBS (degree 1, two control points, equal weights: the
/// form STEP files and extruded profiles give lines) as the line it runs along, with
/// the affine change of parameter to it.
fn straight_segment(n: &crate::nurbs::NurbsCurve3) -> Option<(CurveGeom, f64, f64)> {
    let pts = n.control_points();
    if n.degree() != 1 || pts.len() != 2 {
        return None;
    }
    if n.is_rational() {
        let w = n.weights();
        if w[0] != w[1] {
            return None;
        }
    }
    let (t0, t1) = n.domain();
    let length = (pts[1] - pts[0]).length();
    let line = crate::geometry::Line::new(pts[0], pts[1] - pts[0]).ok()?;
    // s = |P1 - P0| (t - t0) / (t1 - t0)
    let scale = length / (t1 - t0);
    (scale.is_finite() && scale > 0.0).then_some((CurveGeom::Line(line), -t0 * scale, scale))
}

/// Where the boundary edges of `face` cross `surface`, within their ranges.
fn boundary_hits(model: &Model, face: FaceId, surface: &SurfaceGeom) -> Result<Vec<EdgeHit>> {
    let tol = model.tolerance();
    let f = model.face(face)?;
    let mut out = Vec::new();
    for &l in std::iter::once(&f.outer).chain(&f.holes) {
        for c in &model.loop_(l)?.coedges {
            // a pole's edge is a point: the edges meeting there cross for it
            if crate::topology::check::is_degenerate(model, c.edge)? {
                continue;
            }
            let e = model.edge(c.edge)?;
            let (curve, offset, scale) = closed_form(model.curve(e.curve)?)?;
            let (r0, r1) = e.range;
            let (s0, s1) = (offset + scale * r0, offset + scale * r1);
            let hits = match intersect_curve_piece(&curve, (s0.min(s1), s0.max(s1)), surface, tol)?
            {
                CurveIntersection::Points(hits) => hits,
                CurveIntersection::Empty => continue,
                // along the surface (a sphere's seam in the plane of its meridian): its
                // ends are on it, and a section there runs along the edge between them
                CurveIntersection::OnSurface => {
                    if is_seam(model, face, c.edge)? {
                        for (t, v) in [(r0, e.start), (r1, e.end)] {
                            out.push(EdgeHit {
                                edge: c.edge,
                                t,
                                point: model.vertex(v)?.point,
                            });
                        }
                    }
                    continue;
                }
            };
            for h in hits {
                let mut t = (h.t - offset) / scale;
                if matches!(curve, CurveGeom::Ellipse(_)) {
                    t = nearest_turn(t, 0.5 * (r0 + r1), Some(TAU / scale.abs()));
                }
                if t >= r0 - tol.get() && t <= r1 + tol.get() {
                    out.push(EdgeHit {
                        edge: c.edge,
                        t: t.clamp(r0, r1),
                        point: h.point,
                    });
                }
            }
        }
    }
    Ok(out)
}

/// The period of a closed section curve's parameter: a turn of an ellipse, the whole
/// domain of a traced curve that closes (on its start, or round a closed B-spline
/// face from its seam to the seam again: its ends within rounding of each other).
fn period(curve: &CurveGeom) -> Result<Option<f64>> {
    Ok(match curve {
        CurveGeom::Ellipse(_) => Some(TAU),
        // a clamped spline starts and ends at its end control points
        CurveGeom::Nurbs(n) => {
            let (t0, t1) = n.domain();
            let pts = n.control_points();
            let (first, last) = (pts[0], pts[pts.len() - 1]);
            let meet = (first - last).length() <= CLOSED_GAP * (1.0 + first.abs().max_element());
            (n.knots().is_clamped() && meet).then_some(t1 - t0)
        }
        _ => None,
    })
}

/// Relative gap within which a traced curve's ends are one point: a trace round a
/// closed B-spline face ends on the seam where it started, solved there again.
const CLOSED_GAP: f64 = 1e-12;

/// The parameter of a point on a section curve (on a closed traced curve, in
/// `[start, end)`).
pub(super) fn parameter(curve: &CurveGeom, p: DVec3) -> Result<f64> {
    Ok(match curve {
        CurveGeom::Line(l) => l.parameter(p),
        CurveGeom::Ellipse(e) => e.parameter(p),
        CurveGeom::Nurbs(n) => {
            let t = n.closest_point(p)?.parameter;
            let (t0, t1) = n.domain();
            match period(curve)? {
                Some(_) if t1 - t <= (t1 - t0) * 1e-12 => t0,
                _ => t,
            }
        }
        _ => {
            return Err(Error::Unsupported {
                what: "a section curve",
                why: "only lines, circles and ellipses are sections in closed form",
            })
        }
    })
}

/// A face's edges in space: its boundary edges, and its seams (edges its loops use
/// twice, no boundary in space); a pole's point edge is neither.
pub(super) struct FaceEdges {
    pub(super) boundary: Vec<EdgeId>,
    pub(super) seams: Vec<EdgeId>,
}

/// The boundary edges and seams of a face.
pub(super) fn face_edges(model: &Model, face: FaceId) -> Result<FaceEdges> {
    let f = model.face(face)?;
    let mut edges = Vec::new();
    for &l in std::iter::once(&f.outer).chain(&f.holes) {
        edges.extend(model.loop_(l)?.coedges.iter().map(|c| c.edge));
    }
    edges.sort_unstable();
    let mut out = FaceEdges {
        boundary: Vec::new(),
        seams: Vec::new(),
    };
    for run in edges.chunk_by(|a, b| a == b) {
        if crate::topology::check::is_degenerate(model, run[0])? {
            continue;
        }
        if run.len() > 1 {
            out.seams.push(run[0]);
        } else {
            out.boundary.push(run[0]);
        }
    }
    Ok(out)
}

/// Whether the edge is one of the face's seams.
fn is_seam(model: &Model, face: FaceId, edge: EdgeId) -> Result<bool> {
    Ok(face_edges(model, face)?.seams.contains(&edge))
}

/// The face's seam that the point lies on, if any.
pub(super) fn seam_under(model: &Model, face: FaceId, p: DVec3) -> Result<Option<EdgeId>> {
    for e in face_edges(model, face)?.seams {
        if on_edge(model, e, p)?.is_some() {
            return Ok(Some(e));
        }
    }
    Ok(None)
}

/// The boundary edge of the face (not a seam or a pole) that the piece `range` of
/// `curve` runs along, if one does: its middle and its quarter points lie on it.
fn boundary_along(
    model: &Model,
    face: FaceId,
    curve: &CurveGeom,
    (t0, t1): (f64, f64),
) -> Result<Option<EdgeId>> {
    let samples = [0.25, 0.5, 0.75].map(|s| t0 + (t1 - t0) * s);
    for e in face_edges(model, face)?.boundary {
        let mut on = true;
        for &t in &samples {
            on = on && on_edge(model, e, curve.point(t)?)?.is_some();
        }
        if on {
            return Ok(Some(e));
        }
    }
    Ok(None)
}

/// Whether the point lies on one of the face's boundary edges (not a seam or a pole),
/// within their tolerance.
pub(super) fn near_boundary(model: &Model, face: FaceId, p: DVec3) -> Result<bool> {
    for e in face_edges(model, face)?.boundary {
        if on_edge(model, e, p)?.is_some() {
            return Ok(true);
        }
    }
    Ok(false)
}

/// Whether the point (on the face's surface) lies inside the face: off its boundary
/// edges by more than their tolerance, and inside its trim loops.
pub(super) fn inside_face(model: &Model, face: FaceId, p: DVec3) -> Result<bool> {
    Ok(!near_boundary(model, face, p)? && inside_trim(model, face, p)?)
}

/// Whether the point's parameters (closed form, moved by whole periods; on a NURBS
/// surface those of its nearest point) lie inside the face's trim loops.
pub(super) fn inside_trim(model: &Model, face: FaceId, p: DVec3) -> Result<bool> {
    let s = model.surface(model.face(face)?.surface)?;
    let uv = match s {
        SurfaceGeom::Nurbs(n) => {
            let foot = n.closest_point(p)?;
            DVec2::new(foot.u, foot.v)
        }
        _ => s.analytic_parameters(p).ok_or(Error::Unsupported {
            what: "a point-in-face test",
            why: "this surface has no parameters of a point",
        })?,
    };
    let (pu, pv) = s.periods();
    let shifts = |period: Option<f64>| match period {
        Some(t) => vec![0.0, t, -t],
        None => vec![0.0],
    };
    for du in shifts(pu) {
        for dv in shifts(pv) {
            let q = uv + DVec2::new(du, dv);
            if model.classify_uv(face, q)? == Classification::Inside {
                return Ok(true);
            }
        }
    }
    Ok(false)
}

/// The edge's parameter at `p`, if `p` lies on the edge within its tolerance.
pub(super) fn on_edge(model: &Model, edge: EdgeId, p: DVec3) -> Result<Option<f64>> {
    let e = model.edge(edge)?;
    let (curve, offset, scale) = closed_form(model.curve(e.curve)?)?;
    let (r0, r1) = e.range;
    let mut t = (parameter(&curve, p)? - offset) / scale;
    if matches!(curve, CurveGeom::Ellipse(_)) {
        t = nearest_turn(t, 0.5 * (r0 + r1), Some(TAU / scale.abs()));
    }
    let t = t.clamp(r0, r1);
    let reach = e.tolerance.max(model.tolerance().get());
    Ok(((model.curve(e.curve)?.point(t)? - p).length() <= reach).then_some(t))
}
