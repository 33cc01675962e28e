//! Pairs of overlapping boxes in the plane by a sweep over x: what the segment crossing
//! checks of trim loops and boundary polygons examine, in about `n log n` plus the pairs
//! found rather than every pair.

use super::DVec2;

/// Calls `visit(i, j)` (with `i > j`) once for each pair of the boxes `(lo, hi)` that
/// overlap or touch. Boxes with NaN corners overlap nothing.
pub fn overlapping_boxes(boxes: &[(DVec2, DVec2)], mut visit: impl FnMut(usize, usize)) {
    let mut order: Vec<usize> = (0..boxes.len())
        .filter(|&i| !(boxes[i].0.is_nan() || boxes[i].1.is_nan()))
        .collect();
    order.sort_by(|&x, &y| boxes[x].0.x.total_cmp(&boxes[y].0.x));
    let mut active: Vec<usize> = Vec::new();
    for &i in &order {
        let (lo, hi) = boxes[i];
        active.retain(|&j| boxes[j].1.x >= lo.x);
        for &j in &active {
            let (l, h) = boxes[j];
            if hi.y >= l.y && h.y >= lo.y {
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
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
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
