//! Where each piece of a split face lies with respect to the other operand: a point
//! well inside the piece (the sample of a grid over its parameter box farthest from its
//! loops, so far from the section edges the other operand's surfaces cross it along)
//! is classified against the other operand's solids.

use super::split::SplitFace;
use crate::math::{DVec2, DVec3};
use crate::tessellate::{PointClass, SolidClassifier};
use crate::topology::{
    classify_in_polylines, point_segment_distance, Classification, FaceId, Model, SolidId,
};
use crate::{Error, Result};

/// The grids over a piece's box, coarse to fine, searched for a point inside it.
const GRIDS: [usize; 3] = [16, 64, 256];

/// Samples along each arc of a piece's loops for the distance to its boundary.
const ARC_SAMPLES: usize = 16;

/// A uv point inside the piece, as far from its loops as a grid over its box finds
/// (finer grids for thin pieces), on polylines of the loops (a point well inside them
/// is inside the curves too).
pub fn interior_point(piece: &SplitFace) -> Result<DVec2> {
    let mut polys: Vec<Vec<DVec2>> = Vec::with_capacity(piece.loops.len());
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for l in &piece.loops {
        let mut poly = Vec::with_capacity(l.len() * ARC_SAMPLES);
        for a in l {
            // a straight arc is its chord
            let samples = if a.pcurve.as_line().is_some() {
                1
            } else {
                ARC_SAMPLES
            };
            for k in 0..samples {
                let q = a.at(k as f64 / samples as f64)?;
                lo = lo.min(q);
                hi = hi.max(q);
                poly.push(q);
            }
        }
        polys.push(poly);
    }
    // the distance to the loops, or any value at most `floor` once it is below it
    let distance = |p: DVec2, floor: f64| {
        let mut d = f64::INFINITY;
        for poly in &polys {
            for i in 0..poly.len() {
                d = d.min(point_segment_distance(
                    p,
                    poly[i],
                    poly[(i + 1) % poly.len()],
                ));
                if d <= floor {
                    return d;
                }
            }
        }
        d
    };
    for n in GRIDS {
        let mut best: Option<(f64, DVec2)> = None;
        for i in 0..n {
            for j in 0..n {
                // off the grid's symmetry, so a point does not fall on a boundary line
                let s = (i as f64 + 0.5 + 0.0137) / n as f64;
                let t = (j as f64 + 0.5 - 0.0211) / n as f64;
                let p = DVec2::new(lo.x + (hi.x - lo.x) * s, lo.y + (hi.y - lo.y) * t);
                // nearer than the best so far (found cheaply), or outside: passed over
                let d = distance(p, best.map_or(f64::NEG_INFINITY, |b| b.0));
                if best.is_some_and(|(bd, _)| d <= bd)
                    || classify_in_polylines(&polys, p) != Classification::Inside
                {
                    continue;
                }
                if best.is_none_or(|(bd, _)| d > bd) {
                    best = Some((d, p));
                }
            }
        }
        if let Some((_, p)) = best {
            return Ok(p);
        }
    }
    Err(Error::UnsupportedFace {
        face: piece.source.index(),
        what: "classifying a piece of a split face",
        why: "no point inside the piece was found (a sliver)",
    })
}

/// The solids of one operand, prepared for classifying points: each with its box (a
/// point outside a solid's box is outside it) and its faces. A point is classified by
/// the parity of a ray's crossings with the exact faces (closed-form line-surface
/// hits, or the roots of a surface's distance along it, each tested in its face), so
/// nothing is meshed; where that cannot decide (a ray through an edge or along a
/// face, three directions over), by
/// the winding number of a mesh of the solid, made the first time it is needed.
pub struct OperandClassifier<'a> {
    model: &'a Model,
    solids: Vec<(SolidId, Vec<FaceId>, DVec3, DVec3)>,
    meshed: Vec<std::cell::OnceCell<SolidClassifier<'a>>>,
}

/// Ray directions for the crossing parity: off every axis and plane of symmetry.
const RAYS: [[f64; 3]; 3] = [
    [0.2718281828, 0.5772156649, 0.7692389013],
    [-0.6180339887, 0.3141592653, 0.7208636212],
    [0.4142135623, -0.7320508075, 0.5403023058],
];

impl<'a> OperandClassifier<'a> {
    /// Prepares the solids `solids` of `model`.
    pub fn new(model: &'a Model, solids: &[SolidId]) -> Result<Self> {
        let mut out = Vec::with_capacity(solids.len());
        for &s in solids {
            let (lo, hi) = super::solid_box(model, s)?;
            out.push((s, super::faces_of(model, &[s])?, lo, hi));
        }
        let meshed = (0..out.len()).map(|_| std::cell::OnceCell::new()).collect();
        Ok(OperandClassifier {
            model,
            solids: out,
            meshed,
        })
    }

    /// Inside if inside any of the solids, on if on the boundary of one and inside
    /// none, else outside.
    pub fn classify(&self, p: DVec3) -> Result<PointClass> {
        let mut on = false;
        for (k, (s, faces, lo, hi)) in self.solids.iter().enumerate() {
            if p.cmplt(*lo).any() || p.cmpgt(*hi).any() {
                continue;
            }
            let class = match ray_parity(self.model, faces, p, (*lo, *hi))? {
                Some(c) => c,
                None => {
                    let c = match self.meshed[k].get() {
                        Some(c) => c,
                        None => {
                            let c = SolidClassifier::new(self.model, *s)?;
                            self.meshed[k].get_or_init(|| c)
                        }
                    };
                    c.classify(p)?
                }
            };
            match class {
                PointClass::Inside => return Ok(PointClass::Inside),
                PointClass::OnBoundary => on = true,
                PointClass::Outside => {}
            }
        }
        Ok(if on {
            PointClass::OnBoundary
        } else {
            PointClass::Outside
        })
    }
}

/// Inside or outside the closed shells of `faces` by the parity of a ray's crossings
/// with them, or on (a face within the tolerance of `p`); `None` when no ray of
/// [`RAYS`] decides cleanly.
fn ray_parity(
    model: &Model,
    faces: &[FaceId],
    p: DVec3,
    bounds: (DVec3, DVec3),
) -> Result<Option<PointClass>> {
    match crossing_parity(model, faces, p, bounds) {
        // a face or edge the closed forms do not cover: the mesh decides
        Err(Error::Unsupported { .. }) => Ok(None),
        other => other,
    }
}

fn crossing_parity(
    model: &Model,
    faces: &[FaceId],
    p: DVec3,
    (lo, hi): (DVec3, DVec3),
) -> Result<Option<PointClass>> {
    use crate::geometry::{intersect_curve_piece, CurveGeom, CurveIntersection, Line};
    let tol = model.tolerance();
    let reach = (hi - lo).length() + (p - lo).length() + (p - hi).length();
    'ray: for d in RAYS {
        let ray = CurveGeom::Line(Line::new(p, DVec3::from(d))?);
        let mut crossings = 0usize;
        for &f in faces {
            let s = model.surface(model.face(f)?.surface)?;
            let hits = match intersect_curve_piece(&ray, (0.0, reach), s, tol) {
                Ok(CurveIntersection::Points(h)) => h,
                Ok(CurveIntersection::Empty) => continue,
                Ok(CurveIntersection::OnSurface) => continue 'ray,
                Err(e) => return Err(e),
            };
            for h in hits {
                if h.t < -tol.get() || h.t > reach {
                    continue;
                }
                // a ray through an edge is unclear
                if super::section::near_boundary(model, f, h.point)? {
                    continue 'ray;
                }
                if !super::section::inside_trim(model, f, h.point)? {
                    continue;
                }
                if h.t.abs() <= tol.get() {
                    return Ok(Some(PointClass::OnBoundary));
                }
                if h.tangent {
                    continue 'ray;
                }
                crossings += 1;
            }
        }
        return Ok(Some(if crossings % 2 == 1 {
            PointClass::Inside
        } else {
            PointClass::Outside
        }));
    }
    Ok(None)
}

/// Where the piece lies against the other operand.
pub fn classify_piece(
    model: &Model,
    other: &OperandClassifier,
    piece: &SplitFace,
) -> Result<PointClass> {
    let uv = interior_point(piece)?;
    let s = model.surface(model.face(piece.source)?.surface)?;
    other.classify(s.point(uv.x, uv.y)?)
}
