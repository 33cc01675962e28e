//! Faces built on a surface: trimmed by loops of uv curves given in the parameter plane
//! (each uv curve becoming an edge whose 3D curve is the surface along it, exact, no
//! fitting), or on a parameter box or a NURBS surface's whole domain (seams one edge used
//! twice, poles degenerate edges).

use super::ids::{EdgeId, FaceId, VertexId};
use super::model::{Coedge, Model};
use super::trim::{validate_loops, PcurveUse};
use crate::geometry::Pcurve;
use crate::geometry::{CurveGeom, CurveOnSurface, SurfaceGeom};
use crate::math::DVec2;
use crate::nurbs::NurbsCurve2;
use crate::{Error, Result};

/// A face on `surface` inside `loops[0]` (counter-clockwise) and outside the other
/// loops (clockwise holes). Each loop is a chain of pcurves, each running from the end
/// of the one before it; the loops are validated before anything is added, so a bad
/// loop leaves the model unchanged and the error names the loop and edge use.
///
/// ```
/// use knotwork::topology::{faces, mass};
/// use knotwork::geometry::{circle_uv, Frame, Plane};
/// use knotwork::math::{DVec2, Tolerance};
/// use knotwork::nurbs::NurbsCurve2;
/// use knotwork::topology::Model;
/// use knotwork::geometry::SurfaceGeom;
/// let side = |a: DVec2, b: DVec2| NurbsCurve2::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![a, b], None);
/// let c = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(2.0, 2.0), DVec2::new(0.0, 2.0)];
/// let outer = (0..4).map(|k| side(c[k], c[(k + 1) % 4])).collect::<Result<Vec<_>, _>>()?;
/// let hole = circle_uv(DVec2::new(1.0, 1.0), 0.5, true)?;
/// let mut m = Model::new(Tolerance::new(1e-9)?);
/// let plane = SurfaceGeom::Plane(Plane { frame: Frame::WORLD });
/// let f = faces::add_trimmed_face(&mut m, plane, &[outer, vec![hole]])?;
/// assert!((mass::face_area(&m, f)? - (4.0 - std::f64::consts::PI * 0.25)).abs() < 1e-9);
/// # Ok::<(), knotwork::Error>(())
/// ```
pub fn add_trimmed_face(
    model: &mut Model,
    surface: SurfaceGeom,
    loops: &[Vec<NurbsCurve2>],
) -> Result<FaceId> {
    let loops: Vec<Vec<Pcurve>> = loops
        .iter()
        .map(|l| l.iter().cloned().map(Pcurve::from).collect())
        .collect();
    add_trimmed_face_on(model, surface, &loops)
}

/// [`add_trimmed_face`] with pcurves of any kind (analytic lines and circles
/// too).
pub fn add_trimmed_face_on(
    model: &mut Model,
    surface: SurfaceGeom,
    loops: &[Vec<Pcurve>],
) -> Result<FaceId> {
    if loops.is_empty() {
        return Err(crate::error::TrimError::EmptyLoop { loop_index: 0 }.into());
    }
    let traversals: Vec<Vec<PcurveUse>> = loops
        .iter()
        .map(|l| {
            l.iter()
                .map(|c| PcurveUse {
                    curve: c,
                    range: c.domain(),
                    reversed: false,
                })
                .collect()
        })
        .collect();
    validate_loops(&traversals, model.uv_gap(&surface))?;
    let mut loop_ids = Vec::with_capacity(loops.len());
    for l in loops {
        // a vertex where each pcurve starts; the last one ends at the first's start
        let mut vs = Vec::with_capacity(l.len());
        for c in l {
            let uv = c.point(c.domain().0)?;
            vs.push(model.add_vertex(surface.point(uv.x, uv.y)?)?);
        }
        let mut coedges = Vec::with_capacity(l.len());
        for (k, c) in l.iter().enumerate() {
            let curve = model.add_curve(CurveGeom::OnSurface(Box::new(CurveOnSurface {
                surface: surface.clone(),
                pcurve: c.clone(),
            })));
            let edge = model.add_edge(curve, c.domain(), vs[k], vs[(k + 1) % vs.len()])?;
            coedges.push(Coedge {
                edge,
                reversed: false,
                pcurve: c.clone(),
            });
        }
        loop_ids.push(model.add_loop(coedges)?);
    }
    let sid = model.add_surface(surface);
    let outer = loop_ids[0];
    model.add_face(sid, outer, loop_ids[1..].to_vec(), false)
}

/// How far two boundary curves may be apart and still be one seam, relative to size.
const SEAM_TOLERANCE: f64 = 1e-12;

fn same_curve(a: &CurveGeom, b: &CurveGeom, range: (f64, f64), size: f64) -> bool {
    let (s, e) = range;
    (0..=16).all(|k| {
        let t = crate::math::sample_param(s, e, k, 16);
        match (a.point(t), b.point(t)) {
            (Ok(p), Ok(q)) => (p - q).length() <= SEAM_TOLERANCE * size.max(1.0),
            _ => false,
        }
    })
}

/// A face on the whole domain of a NURBS surface whose opposite boundaries may
/// coincide (seams: one edge used twice by the face, with two pcurves) and whose
/// boundaries may collapse to points (poles: degenerate edges). Returns the face and
/// the edges of its four sides (bottom, right, top, left; a seam's two sides share).
pub fn add_closed_patch(
    model: &mut Model,
    s: crate::nurbs::NurbsSurface3,
) -> Result<(super::ids::FaceId, [EdgeId; 4])> {
    use crate::Direction::{U, V};
    let ((u0, u1), (v0, v1)) = s.domain();
    let size = s.size();
    let sides = [
        CurveGeom::Nurbs(s.iso_curve(V, v0)?), // bottom, along u
        CurveGeom::Nurbs(s.iso_curve(U, u1)?), // right, along v
        CurveGeom::Nurbs(s.iso_curve(V, v1)?), // top, along u
        CurveGeom::Nurbs(s.iso_curve(U, u0)?), // left, along v
    ];
    let surface = SurfaceGeom::Nurbs(s);
    let (coedges, eids) = add_closed_loop(model, &surface, ((u0, u1), (v0, v1)), sides, size)?;
    let l = model.add_loop(coedges)?;
    let sid = model.add_surface(surface);
    Ok((model.add_face(sid, l, vec![], false)?, eids))
}

/// [`add_closed_patch`] for any surface over the parameter box `domain`: the
/// sides' 3D curves are the surface along them ([`CurveGeom::OnSurface`]), exact for
/// analytic surfaces too.
pub fn add_closed_box_face(
    model: &mut Model,
    surface: SurfaceGeom,
    domain: ((f64, f64), (f64, f64)),
) -> Result<(super::ids::FaceId, [EdgeId; 4])> {
    let (coedges, eids) = add_box_boundary(model, &surface, domain)?;
    let l = model.add_loop(coedges)?;
    let sid = model.add_surface(surface);
    Ok((model.add_face(sid, l, vec![], false)?, eids))
}

/// The vertices and edges round the parameter box `domain` of `surface` (its natural
/// boundary where the box is a period or reaches the poles), and the coedges of the
/// counter-clockwise loop they make: the sides' 3D curves are the surface along them,
/// a seam one edge used twice, a pole a degenerate edge. Returns the coedges and the
/// sides' edges (bottom, right, top, left).
pub fn add_box_boundary(
    model: &mut Model,
    surface: &SurfaceGeom,
    domain: ((f64, f64), (f64, f64)),
) -> Result<(Vec<Coedge>, [EdgeId; 4])> {
    let ((u0, u1), (v0, v1)) = domain;
    if !(u0 < u1 && v0 < v1 && u1.is_finite() && v1.is_finite() && u0.is_finite() && v0.is_finite())
    {
        return Err(Error::Degenerate {
            what: "face parameter box",
            why: "its ranges must be finite and increasing",
        });
    }
    let on = |a: (f64, f64), b: (f64, f64), r: (f64, f64)| -> Result<CurveGeom> {
        Ok(CurveGeom::OnSurface(Box::new(
            crate::geometry::CurveOnSurface {
                surface: surface.clone(),
                pcurve: Pcurve::segment(DVec2::new(a.0, a.1), DVec2::new(b.0, b.1), r)?,
            },
        )))
    };
    let sides = [
        on((u0, v0), (u1, v0), (u0, u1))?,
        on((u1, v0), (u1, v1), (v0, v1))?,
        on((u0, v1), (u1, v1), (u0, u1))?,
        on((u0, v0), (u0, v1), (v0, v1))?,
    ];
    let mut size: f64 = 0.0;
    for k in 0..=4 {
        for l in 0..=4 {
            let (u, v) = (
                u0 + (u1 - u0) * k as f64 / 4.0,
                v0 + (v1 - v0) * l as f64 / 4.0,
            );
            size = size.max(surface.point(u, v)?.length());
        }
    }
    add_closed_loop(model, surface, domain, sides, size)
}

fn add_closed_loop(
    model: &mut Model,
    surface: &SurfaceGeom,
    ((u0, u1), (v0, v1)): ((f64, f64), (f64, f64)),
    sides: [CurveGeom; 4],
    size: f64,
) -> Result<(Vec<Coedge>, [EdgeId; 4])> {
    let ranges = [(u0, u1), (v0, v1), (u0, u1), (v0, v1)];
    let seam_u = same_curve(&sides[1], &sides[3], ranges[1], size);
    let seam_v = same_curve(&sides[0], &sides[2], ranges[0], size);
    // corner vertices, merged where seams or poles make corners coincide
    let corners = [(u0, v0), (u1, v0), (u1, v1), (u0, v1)];
    let mut vids: Vec<VertexId> = Vec::with_capacity(4);
    for (k, &(u, v)) in corners.iter().enumerate() {
        let p = surface.point(u, v)?;
        let found = vids
            .iter()
            .take(k)
            .find(|&&id| {
                model
                    .vertex(id)
                    .map(|x| (x.point - p).length() <= model.tolerance().get())
                    .unwrap_or(false)
            })
            .copied();
        vids.push(match found {
            Some(id) => id,
            None => model.add_vertex(p)?,
        });
    }
    // each side's edge runs with its curve's parameter: bottom and top left to right,
    // right and left bottom to top
    let ends = [(0, 1), (1, 2), (3, 2), (0, 3)];
    let mut eids = [EdgeId(0); 4];
    let [c0, c1, c2, c3] = sides;
    for (k, c) in [c0, c1, c2, c3].into_iter().enumerate() {
        if (k == 3 && seam_u) || (k == 2 && seam_v) {
            eids[k] = eids[k - 2];
            continue;
        }
        let c = model.add_curve(c);
        eids[k] = model.add_edge(c, ranges[k], vids[ends[k].0], vids[ends[k].1])?;
    }
    let line = |a: (f64, f64), b: (f64, f64), r: (f64, f64)| {
        Pcurve::segment(DVec2::new(a.0, a.1), DVec2::new(b.0, b.1), r)
    };
    let coedges = vec![
        Coedge {
            edge: eids[0],
            reversed: false,
            pcurve: line((u0, v0), (u1, v0), ranges[0])?,
        },
        Coedge {
            edge: eids[1],
            reversed: false,
            pcurve: line((u1, v0), (u1, v1), ranges[1])?,
        },
        Coedge {
            edge: eids[2],
            reversed: true,
            pcurve: line((u0, v1), (u1, v1), ranges[2])?,
        },
        Coedge {
            edge: eids[3],
            reversed: true,
            pcurve: line((u0, v0), (u0, v1), ranges[3])?,
        },
    ];
    Ok((coedges, eids))
}

/// A face on the whole parameter domain of a bounded (NURBS) surface: corner vertices,
/// iso-curve boundary edges (a seam one edge used twice, a pole a degenerate edge) and a
/// counter-clockwise outer loop of straight pcurves ([`add_closed_patch`]).
pub fn add_face_on_natural_boundary(model: &mut Model, surface: SurfaceGeom) -> Result<FaceId> {
    let SurfaceGeom::Nurbs(ns) = surface else {
        return Err(Error::Unsupported {
            what: "a natural-boundary face on an analytic surface",
            why: "convert it to NURBS over a bounded range first (to_nurbs)",
        });
    };
    Ok(add_closed_patch(model, ns)?.0)
}
