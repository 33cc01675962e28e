//! Where each piece of a split face lies with respect to the other operand: a point
//! well inside the piece (the sample of a grid over its parameter box farthest from its
//! loops, so far from the section edges the other operand's surfaces cross it along)
//! is classified against the other operand's solids.

use super::split::SplitFace;
use crate::math::{DVec2, DVec3};
use crate::tessellate::{PointClass, SolidClassifier};
use crate::topology::{
    classify_in_polylines, point_segment_distance, Classification, Model, SolidId,
};
use crate::{Error, Result};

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
            for k in 0..ARC_SAMPLES {
                let q = a.at(k as f64 / ARC_SAMPLES as f64)?;
                lo = lo.min(q);
                hi = hi.max(q);
                poly.push(q);
            }
        }
        polys.push(poly);
    }
    let distance = |p: DVec2| {
        polys
            .iter()
            .flat_map(|poly| (0..poly.len()).map(move |i| (poly[i], poly[(i + 1) % poly.len()])))
            .map(|(a, b)| point_segment_distance(p, a, b))
            .fold(f64::INFINITY, f64::min)
    };
    for n in [16usize, 64, 256] {
        let mut best: Option<(f64, DVec2)> = None;
        for i in 0..n {
            for j in 0..n {
                // off the grid's symmetry, so a point does not fall on a boundary line
                let s = (i as f64 + 0.5 + 0.0137) / n as f64;
                let t = (j as f64 + 0.5 - 0.0211) / n as f64;
                let p = DVec2::new(lo.x + (hi.x - lo.x) * s, lo.y + (hi.y - lo.y) * t);
                if classify_in_polylines(&polys, p) != Classification::Inside {
                    continue;
                }
                let d = distance(p);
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
        let mut out = Vec::with_capacity(solids.len());
        for &s in solids {
            let (lo, hi) = super::solid_box(model, s)?;
            out.push((SolidClassifier::new(model, s)?, lo, hi));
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
