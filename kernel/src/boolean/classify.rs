//! Where each piece of a split face lies with respect to the other operand: a point
//! well inside the piece (the sample of a grid over its parameter box farthest from its
//! loops, so far from the section edges the other operand's surfaces cross it along)
//! is classified against the other operand's solids.

use super::split::SplitFace;
use crate::math::{DVec2, DVec3};
use crate::tessellate::{PointClass, SolidClassifier};
use crate::topology::{bbox, Model, SolidId};
use crate::{Error, Result};

/// Samples along each arc of a piece's loops for the distance to its boundary.
const ARC_SAMPLES: usize = 16;

fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let len2 = d.length_squared();
    let s = if len2 > 0.0 {
        ((p - a).dot(d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * s)).length()
}

/// A uv point inside the piece, as far from its loops as a grid over its box finds
/// (finer grids for thin pieces), on polylines of the loops (a point well inside them
/// is inside the curves too).
pub fn interior_point(piece: &SplitFace) -> Result<DVec2> {
    let mut poly: Vec<(DVec2, DVec2)> = Vec::new();
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for l in &piece.loops {
        for a in l {
            let mut prev = None;
            for k in 0..=ARC_SAMPLES {
                let q = a.at(k as f64 / ARC_SAMPLES as f64)?;
                lo = lo.min(q);
                hi = hi.max(q);
                if let Some(p) = prev {
                    poly.push((p, q));
                }
                prev = Some(q);
            }
        }
    }
    // inside: an odd number of the loops' polyline segments cross the ray to +u (the
    // outer loop holds the holes, so parity is the trim classification)
    let inside = |p: DVec2| {
        let mut odd = false;
        for &(a, b) in &poly {
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if x > p.x {
                    odd = !odd;
                }
            }
        }
        odd
    };
    for n in [16usize, 64, 256] {
        let mut best: Option<(f64, DVec2)> = None;
        for i in 0..n {
            for j in 0..n {
                // off the grid's symmetry, so a point does not fall on a boundary line
                let s = (i as f64 + 0.5 + 0.0137) / n as f64;
                let t = (j as f64 + 0.5 - 0.0211) / n as f64;
                let p = DVec2::new(lo.x + (hi.x - lo.x) * s, lo.y + (hi.y - lo.y) * t);
                if !inside(p) {
                    continue;
                }
                let d = poly
                    .iter()
                    .map(|&(a, b)| segment_distance(p, a, b))
                    .fold(f64::INFINITY, f64::min);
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

/// The solids of one operand, prepared for classifying points: each meshed once, with
/// its box, so a point outside a solid's box is outside it without a look at its mesh.
pub struct OperandClassifier<'a> {
    solids: Vec<(SolidClassifier<'a>, DVec3, DVec3)>,
}

impl<'a> OperandClassifier<'a> {
    /// Prepares the solids `solids` of `model`.
    pub fn new(model: &'a Model, solids: &[SolidId]) -> Result<Self> {
        let tol = model.tolerance().get();
        let mut out = Vec::with_capacity(solids.len());
        for &s in solids {
            let mut faces = Vec::new();
            for &sh in &model.solid(s)?.shells {
                faces.extend(model.shell(sh)?.faces.iter().copied());
            }
            let b = bbox::bounding_box(model, &faces)?;
            let margin = DVec3::splat(2.0 * tol);
            out.push((
                SolidClassifier::new(model, s)?,
                b.min - margin,
                b.max + margin,
            ));
        }
        Ok(OperandClassifier { solids: out })
    }

    /// Inside if inside any of the solids, on if on the boundary of one and inside
    /// none, else outside.
    pub fn classify(&self, p: DVec3) -> Result<PointClass> {
        let mut on = false;
        for (c, lo, hi) in &self.solids {
            if p.cmplt(*lo).any() || p.cmpgt(*hi).any() {
                continue;
            }
            match c.classify(p)? {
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
