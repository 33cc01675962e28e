//! Section edges of two faces: where their surfaces meet (closed forms), cut where the
//! boundary edges of either face cross the other's surface, and kept where the piece
//! lies inside both faces. The cut points come from the edge-face intersections, so a
//! section edge ends exactly where the faces' boundaries say.

use crate::geometry::{
    intersect_curve_surface, intersect_surfaces, CurveGeom, CurveIntersection, SurfaceGeom,
    SurfaceIntersection,
};
use crate::math::{nearest_turn, DVec2, DVec3};
use crate::topology::{Classification, FaceId, Model};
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
    let curves = match intersect_surfaces(sa, sb, tol).map_err(|e| named(e, a, b))? {
        SurfaceIntersection::Empty | SurfaceIntersection::Points(_) => {
            return Ok(FaceSection::Edges(Vec::new()))
        }
        SurfaceIntersection::Coincident => return Ok(FaceSection::SameDomain),
        SurfaceIntersection::Curves(c) => c,
    };
    let mut out = Vec::new();
    for c in curves {
        // where either face's boundary crosses the other's surface
        let mut cuts = Vec::new();
        for (face, other) in [(a, sb), (b, sa)] {
            for p in boundary_hits(model, face, other).map_err(|e| named(e, a, b))? {
                cuts.push(parameter(&c.curve, p)?);
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|x, y| (*x - *y).abs() <= tol.get());
        let pieces: Vec<(f64, f64)> = match &c.curve {
            CurveGeom::Ellipse(_) => match cuts.len() {
                0 => vec![(0.0, TAU)],
                _ => (0..cuts.len())
                    .map(|k| {
                        let next = cuts.get(k + 1).copied().unwrap_or(cuts[0] + TAU);
                        (cuts[k], next)
                    })
                    .collect(),
            },
            _ => cuts.windows(2).map(|w| (w[0], w[1])).collect(),
        };
        for (t0, t1) in pieces {
            if t1 - t0 <= tol.get() {
                continue;
            }
            let mid = c.curve.point(0.5 * (t0 + t1))?;
            if inside_face(model, a, mid)? && inside_face(model, b, mid)? {
                out.push(SectionEdge {
                    faces: (a, b),
                    curve: c.curve.clone(),
                    range: (t0, t1),
                    tangent: c.tangent,
                });
            }
        }
    }
    Ok(FaceSection::Edges(out))
}

fn named(e: Error, a: FaceId, b: FaceId) -> Error {
    match e {
        Error::Unsupported { what, why } => Error::UnsupportedFacePair {
            faces: (a.index(), b.index()),
            what,
            why,
        },
        other => other,
    }
}

/// An edge's curve in closed form (a line or conic) and its parameter as an affine
/// function `s = offset + scale t` of the edge's: the curve itself, or the iso-line a
/// curve on a surface runs along.
fn closed_form(curve: &CurveGeom) -> Result<(CurveGeom, f64, f64)> {
    match curve {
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
        CurveGeom::Nurbs(_) => Err(Error::Unsupported {
            what: "an edge's curve",
            why: "B-spline edges need the marching stage",
        }),
    }
}

/// The points where the boundary edges of `face` cross `surface`, within their ranges.
fn boundary_hits(model: &Model, face: FaceId, surface: &SurfaceGeom) -> Result<Vec<DVec3>> {
    let tol = model.tolerance();
    let f = model.face(face)?;
    let mut out = Vec::new();
    for &l in std::iter::once(&f.outer).chain(&f.holes) {
        for c in &model.loop_(l)?.coedges {
            let e = model.edge(c.edge)?;
            let (curve, offset, scale) = closed_form(model.curve(e.curve)?)?;
            let CurveIntersection::Points(hits) = intersect_curve_surface(&curve, surface, tol)?
            else {
                continue;
            };
            let (r0, r1) = e.range;
            for h in hits {
                let mut t = (h.t - offset) / scale;
                if matches!(curve, CurveGeom::Ellipse(_)) {
                    t = nearest_turn(t, 0.5 * (r0 + r1), Some(TAU / scale.abs()));
                }
                if t >= r0 - tol.get() && t <= r1 + tol.get() {
                    out.push(h.point);
                }
            }
        }
    }
    Ok(out)
}

/// The parameter of a point on a section curve.
fn parameter(curve: &CurveGeom, p: DVec3) -> Result<f64> {
    Ok(match curve {
        CurveGeom::Line(l) => (p - l.origin()).dot(l.direction()),
        CurveGeom::Ellipse(e) => {
            let (a, b) = e.radii();
            let q = e.frame().local(p);
            (q.y / b).atan2(q.x / a).rem_euclid(TAU)
        }
        _ => {
            return Err(Error::Unsupported {
                what: "a section curve",
                why: "only lines, circles and ellipses are sections in closed form",
            })
        }
    })
}

/// Whether the point (on the face's surface) lies inside the face: its closed-form
/// parameters, moved by whole periods, inside the face's trim loops.
fn inside_face(model: &Model, face: FaceId, p: DVec3) -> Result<bool> {
    let s = model.surface(model.face(face)?.surface)?;
    let Some(uv) = s.analytic_parameters(p) else {
        return Err(Error::Unsupported {
            what: "a point-in-face test",
            why: "faces on NURBS surfaces need a projection, not yet part of the Booleans",
        });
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
