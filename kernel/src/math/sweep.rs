//! Pairs of overlapping boxes, in the plane or in space, by a sweep over x: what the
//! segment crossing checks of trim loops and boundary polygons examine, and the faces a
//! Boolean intersects, in about `n log n` plus the pairs found rather than every pair.

use super::{DVec2, DVec3};

/// A box corner the sweep can order by x and compare in the other coordinates.
pub trait BoxCorner: Copy {
    /// The coordinate swept over.
    fn x(self) -> f64;
    /// Whether the boxes `(lo, hi)` and `(l, h)`, already overlapping in x, overlap or
    /// touch in the other coordinates.
    fn others_overlap(lo: Self, hi: Self, l: Self, h: Self) -> bool;
    /// Whether a coordinate is NaN.
    fn is_nan(self) -> bool;
}

impl BoxCorner for DVec2 {
    fn x(self) -> f64 {
        self.x
    }
    fn others_overlap(lo: Self, hi: Self, l: Self, h: Self) -> bool {
        hi.y >= l.y && h.y >= lo.y
    }
    fn is_nan(self) -> bool {
        DVec2::is_nan(self)
    }
}

impl BoxCorner for DVec3 {
    fn x(self) -> f64 {
        self.x
    }
    fn others_overlap(lo: Self, hi: Self, l: Self, h: Self) -> bool {
        hi.y >= l.y && h.y >= lo.y && hi.z >= l.z && h.z >= lo.z
    }
    fn is_nan(self) -> bool {
        DVec3::is_nan(self)
    }
}

/// Calls `visit(i, j)` (with `i > j`) once for each pair of the boxes `(lo, hi)` that
/// overlap or touch. Boxes with NaN corners overlap nothing.
pub fn overlapping_boxes<P: BoxCorner>(boxes: &[(P, P)], mut visit: impl FnMut(usize, usize)) {
    let mut order: Vec<usize> = (0..boxes.len())
        .filter(|&i| !(boxes[i].0.is_nan() || boxes[i].1.is_nan()))
        .collect();
    order.sort_by(|&x, &y| boxes[x].0.x().total_cmp(&boxes[y].0.x()));
    let mut active: Vec<usize> = Vec::new();
    for &i in &order {
        let (lo, hi) = boxes[i];
        active.retain(|&j| boxes[j].1.x() >= lo.x());
        for &j in &active {
            let (l, h) = boxes[j];
            if P::others_overlap(lo, hi, l, h) {
                visit(i.max(j), i.min(j));
            }
        }
        active.push(i);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sweep_finds_exactly_the_overlapping_pairs() {
        // a pseudo-random set of small boxes, the pairs against the all-pairs test
        let mut stream = crate::math::stream::Stream(7);
        let mut next = || stream.next();
        let boxes: Vec<(DVec2, DVec2)> = (0..300)
            .map(|_| {
                let lo = DVec2::new(next(), next());
                (lo, lo + DVec2::new(0.1 * next(), 0.1 * next()))
            })
            .collect();
        let mut found = Vec::new();
        overlapping_boxes(&boxes, |i, j| found.push((i, j)));
        found.sort_unstable();
        let mut all = Vec::new();
        for i in 0..boxes.len() {
            for j in 0..i {
                let (a, b) = (boxes[i], boxes[j]);
                if a.0.cmple(b.1).all() && b.0.cmple(a.1).all() {
                    all.push((i, j));
                }
            }
        }
        assert!(!all.is_empty());
        assert_eq!(found, all);
    }
}
