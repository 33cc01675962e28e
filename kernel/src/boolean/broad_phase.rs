//! Which faces of two sets can meet: boxes that surely hold each face, and the pairs
//! whose boxes overlap (a sweep over x), the only pairs the face-face stage intersects.

use crate::geometry::SurfaceGeom;
use crate::math::{overlapping_boxes, DVec3};
use crate::topology::{bbox, FaceId, Model};
use crate::Result;

/// Share of a face box's diagonal added to it on every side: the box of an analytic
/// face comes from polished extremes, exact to Newton's convergence, so a margin far
/// above that keeps it an enclosure.
const BOX_MARGIN: f64 = 1e-9;

/// A box that holds the face: for a NURBS surface the box of its control points (the
/// surface lies in their convex hull), for an analytic one the face's extremes; widened
/// by the face's widest edge or vertex tolerance (at least the model's) and
/// a margin of a billionth of its diagonal.
pub fn face_box(model: &Model, face: FaceId) -> Result<(DVec3, DVec3)> {
    let f = model.face(face)?;
    let (lo, hi) = match model.surface(f.surface)? {
        SurfaceGeom::Nurbs(n) => {
            let mut lo = DVec3::splat(f64::INFINITY);
            let mut hi = DVec3::splat(f64::NEG_INFINITY);
            for &p in n.cartesian_net() {
                lo = lo.min(p);
                hi = hi.max(p);
            }
            (lo, hi)
        }
        _ => {
            let b = bbox::bounding_box(model, &[face])?;
            (b.min, b.max)
        }
    };
    let mut widen = model.tolerance().get();
    for &l in std::iter::once(&f.outer).chain(&f.holes) {
        for c in &model.loop_(l)?.coedges {
            let e = model.edge(c.edge)?;
            widen = widen
                .max(e.tolerance)
                .max(model.vertex(e.start)?.tolerance)
                .max(model.vertex(e.end)?.tolerance);
        }
    }
    let widen = widen + BOX_MARGIN * (hi - lo).length();
    Ok((lo - DVec3::splat(widen), hi + DVec3::splat(widen)))
}

/// The pairs `(a, b)`, `a` from `first` and `b` from `second`, whose face boxes overlap
/// or touch, in the order of `first` then `second`.
pub fn candidate_pairs(
    model: &Model,
    first: &[FaceId],
    second: &[FaceId],
) -> Result<Vec<(FaceId, FaceId)>> {
    let mut boxes = Vec::with_capacity(first.len() + second.len());
    for &f in first.iter().chain(second) {
        boxes.push(face_box(model, f)?);
    }
    let n = first.len();
    let mut pairs = Vec::new();
    overlapping_boxes(&boxes, |i, j| {
        // i > j: a pair across the two sets has j in the first and i in the second
        if j < n && i >= n {
            pairs.push((j, i - n));
        }
    });
    pairs.sort_unstable();
    Ok(pairs
        .into_iter()
        .map(|(a, b)| (first[a], second[b]))
        .collect())
}
