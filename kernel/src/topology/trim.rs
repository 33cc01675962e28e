//! Trim loops in a face's parameter plane: closedness, orientation (outer loops
//! counter-clockwise, holes clockwise), self-intersection, holes inside the outer loop and
//! apart from each other; and point-in-face classification by winding number.
//!
//! Loops are checked on polylines of their pcurves (a fixed number of samples per knot
//! span); orientation uses the exact signed area (Green's theorem by Gauss quadrature).

use crate::error::TrimError;
use crate::geometry::Pcurve;
use crate::math::{gauss_legendre_rule, DVec2};

/// Samples per knot span of a pcurve when it is turned into a polyline.
pub(crate) const POLYLINE_SAMPLES: usize = 16;

/// One use of a pcurve by a loop: the pcurve, the parameter range it is used over, and
/// whether the loop runs it backwards (from `range.1` to `range.0`).
#[derive(Debug, Clone, Copy)]
pub struct PcurveUse<'a> {
    /// The pcurve.
    pub curve: &'a Pcurve,
    /// The range of its parameter the loop uses.
    pub range: (f64, f64),
    /// Whether the loop runs it backwards.
    pub reversed: bool,
}

impl PcurveUse<'_> {
    /// Where the use starts.
    pub fn start(&self) -> DVec2 {
        let t = if self.reversed {
            self.range.1
        } else {
            self.range.0
        };
        self.curve.point(t).unwrap_or(DVec2::NAN)
    }
    /// Where the use ends.
    pub fn end(&self) -> DVec2 {
        let t = if self.reversed {
            self.range.0
        } else {
            self.range.1
        };
        self.curve.point(t).unwrap_or(DVec2::NAN)
    }
    /// Parameters of the knot-span pieces within the range, in traversal order.
    fn pieces(&self) -> Vec<(f64, f64)> {
        let (a, b) = self.range;
        let mut cuts = vec![a];
        cuts.extend(
            self.curve
                .breakpoints()
                .into_iter()
                .filter(|&k| k > a && k < b),
        );
        cuts.push(b);
        let mut p: Vec<(f64, f64)> = cuts.windows(2).map(|w| (w[0], w[1])).collect();
        if self.reversed {
            p.reverse();
            for x in p.iter_mut() {
                *x = (x.1, x.0);
            }
        }
        p
    }
    /// The parameters of its polyline's points, start included, end excluded.
    fn polyline_params(&self, out: &mut Vec<f64>) {
        for (s, e) in self.pieces() {
            for k in 0..POLYLINE_SAMPLES {
                out.push(crate::math::sample_param(s, e, k, POLYLINE_SAMPLES));
            }
        }
    }
    /// `∫ x dy` along the traversal (Gauss, per knot span): exact for a line and a
    /// polynomial spline (`x y'` has degree `2p - 1` on a span, `p` points integrate it).
    fn x_dy(&self) -> f64 {
        let points = match self.curve {
            Pcurve::Line(_) => 1,
            Pcurve::Nurbs(c) if !c.is_rational() => c.degree().max(1),
            _ => 12,
        };
        let (x, w) = gauss_legendre_rule(points);
        let mut s = 0.0;
        for (a, b) in self.pieces() {
            let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
            for (xi, wi) in x.iter().zip(w) {
                if let Ok(d) = self.curve.derivatives(m + h * xi, 1) {
                    s += wi * h * d[0].x * d[1].y;
                }
            }
        }
        s
    }
}

/// The signed area enclosed by a loop (positive when counter-clockwise).
pub fn loop_signed_area(coedges: &[PcurveUse]) -> f64 {
    coedges.iter().map(PcurveUse::x_dy).sum()
}

/// Whether segments ab and cd cross: an end on the other segment's line counts on its
/// non-positive side, so a polyline crossing through a vertex of another is counted
/// once, at one of the two segments that meet there.
fn segments_cross(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (d1, d2) = ((b - a).perp_dot(c - a), (b - a).perp_dot(d - a));
    let (d3, d4) = ((d - c).perp_dot(a - c), (d - c).perp_dot(b - c));
    (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0)
}

/// The distance from `p` to the segment `ab`.
pub(crate) fn point_segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let len2 = d.length_squared();
    let s = if len2 > 0.0 {
        ((p - a).dot(d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * s)).length()
}

/// A loop's polyline: its points, and for each segment (from point `i` to the next) the
/// traversal it samples and the parameters of its ends along it, so a crossing of two
/// segments can be checked on the curves themselves.
struct Polyline {
    points: Vec<DVec2>,
    pieces: Vec<(usize, f64, f64)>,
}

fn loop_polyline(loop_: &[PcurveUse]) -> Polyline {
    let mut points = Vec::new();
    let mut pieces = Vec::new();
    let mut params = Vec::new();
    for (k, t) in loop_.iter().enumerate() {
        params.clear();
        t.polyline_params(&mut params);
        for &u in &params {
            points.push(t.curve.point(u).unwrap_or(DVec2::NAN));
        }
        let end = if t.reversed { t.range.0 } else { t.range.1 };
        for (i, &u) in params.iter().enumerate() {
            let next = params.get(i + 1).copied().unwrap_or(end);
            pieces.push((k, u, next));
        }
    }
    Polyline { points, pieces }
}

/// How many chord pairs one check of a polyline crossing may examine on the curves
/// (past it, the crossing stands).
const CROSSING_BUDGET: usize = 4096;
/// How often the pieces of a crossing may be halved.
const CROSSING_DEPTH: usize = 48;

/// Whether `p` (a piece `a..b` of one traversal) and `q` (`c..d` of another, or the same)
/// cross on the curves: their chords are halved until the chords no longer cross (the
/// polyline's crossing was its sagitta: tangent curves apart from their junction), or
/// both are within `gap` (a crossing at the tolerance), the budget or depth running out
/// counting as a crossing.
#[allow(clippy::too_many_arguments)]
fn curves_cross(
    p: &PcurveUse,
    (a, b): (f64, f64),
    q: &PcurveUse,
    (c, d): (f64, f64),
    gap: f64,
    junctions: &[DVec2],
    depth: usize,
    budget: &mut usize,
) -> bool {
    let at = |t: &PcurveUse, u: f64| t.curve.point(u).unwrap_or(DVec2::NAN);
    let (pa, pb, qc, qd) = (at(p, a), at(p, b), at(q, c), at(q, d));
    if !segments_cross(pa, pb, qc, qd) {
        return false;
    }
    let touch = junctions.iter().any(|&j| {
        point_segment_distance(j, pa, pb) <= gap && point_segment_distance(j, qc, qd) <= gap
    });
    if touch {
        return false;
    }
    if *budget == 0 || depth == CROSSING_DEPTH || (pa - pb).length().max((qc - qd).length()) <= gap
    {
        return true;
    }
    *budget = budget.saturating_sub(4);
    let (m, n) = (0.5 * (a + b), 0.5 * (c + d));
    [
        ((a, m), (c, n)),
        ((a, m), (n, d)),
        ((m, b), (c, n)),
        ((m, b), (n, d)),
    ]
    .into_iter()
    .any(|(x, y)| curves_cross(p, x, q, y, gap, junctions, depth + 1, budget))
}

/// First crossing between two closed polylines of loops `lp` and `lq` (or of one with
/// itself when `same`), confirmed on the curves. Segments that both pass within `gap`
/// of a junction of the loops (the end of a coedge: where a loop comes back to a vertex
/// it passed, or edges meet at a corner within the tolerance the loop's ends are joined
/// with) touch there; they do not cross.
fn first_crossing(
    (lp, p): (&[PcurveUse], &Polyline),
    (lq, q): (&[PcurveUse], &Polyline),
    same: bool,
    gap: f64,
    junctions: &[DVec2],
) -> Option<DVec2> {
    let (p_pts, q_pts) = (&p.points, &q.points);
    let (n, m) = (p_pts.len(), q_pts.len());
    let segment_box = |pts: &[DVec2], i: usize| {
        let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
        (a.min(b), a.max(b))
    };
    // p's segments, then q's unless it is p; pairs (i of p, j of q) in the order of the
    // segments, so the crossing reported is the first along p
    let mut boxes: Vec<(DVec2, DVec2)> = (0..n).map(|i| segment_box(p_pts, i)).collect();
    if !same {
        boxes.extend((0..m).map(|j| segment_box(q_pts, j)));
    }
    let mut pairs = Vec::new();
    crate::math::overlapping_boxes(&boxes, |x, y| {
        if same {
            pairs.push((x, y));
            pairs.push((y, x));
        } else if y < n && x >= n {
            pairs.push((y, x - n));
        }
    });
    pairs.sort_unstable();
    for (i, j) in pairs {
        if same && ((j + 1) % m == i || (i + 1) % n == j) {
            continue;
        }
        let (a, b) = (p_pts[i], p_pts[(i + 1) % n]);
        let (c, d) = (q_pts[j], q_pts[(j + 1) % m]);
        if segments_cross(a, b, c, d) {
            let touch = junctions.iter().any(|&j| {
                point_segment_distance(j, a, b) <= gap && point_segment_distance(j, c, d) <= gap
            });
            if touch {
                continue;
            }
            let (pk, s0, s1) = p.pieces[i];
            let (qk, t0, t1) = q.pieces[j];
            let mut budget = CROSSING_BUDGET;
            if curves_cross(
                &lp[pk],
                (s0, s1),
                &lq[qk],
                (t0, t1),
                gap,
                junctions,
                0,
                &mut budget,
            ) {
                return Some(0.5 * (a + b));
            }
        }
    }
    None
}

/// Winding number of a closed polyline about `p`.
fn winding(poly: &[DVec2], p: DVec2) -> i32 {
    let mut w = 0;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if a.y <= p.y {
            if b.y > p.y && (b - a).perp_dot(p - a) > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && (b - a).perp_dot(p - a) < 0.0 {
            w -= 1;
        }
    }
    w
}

/// Validates loops given as traversals: loop 0 outer (counter-clockwise), the rest holes
/// (clockwise). `gap` is the largest allowed distance between consecutive ends in uv.
pub(crate) fn validate_loops(loops: &[Vec<PcurveUse>], gap: f64) -> Result<(), TrimError> {
    for (li, l) in loops.iter().enumerate() {
        if l.is_empty() {
            return Err(TrimError::EmptyLoop { loop_index: li });
        }
        for (ci, c) in l.iter().enumerate() {
            let next = &l[(ci + 1) % l.len()];
            let g = (c.end() - next.start()).length();
            if g > gap || g.is_nan() {
                return Err(TrimError::LoopNotClosed {
                    loop_index: li,
                    coedge: ci,
                    gap: g,
                });
            }
        }
        let area: f64 = l.iter().map(|t| t.x_dy()).sum();
        let (expected, ok) = if li == 0 {
            ("counter-clockwise", area > 0.0)
        } else {
            ("clockwise", area < 0.0)
        };
        if !ok {
            return Err(TrimError::WrongOrientation {
                loop_index: li,
                expected,
                found: if area > 0.0 {
                    "counter-clockwise"
                } else {
                    "clockwise"
                },
                signed_area: area,
            });
        }
    }
    let lines: Vec<Polyline> = loops.iter().map(|l| loop_polyline(l)).collect();
    let polys: Vec<&Vec<DVec2>> = lines.iter().map(|l| &l.points).collect();
    let at = |k: usize| (&loops[k][..], &lines[k]);
    let junctions: Vec<DVec2> = loops.iter().flatten().map(|t| t.start()).collect();
    for li in 0..lines.len() {
        if let Some(x) = first_crossing(at(li), at(li), true, gap, &junctions) {
            return Err(TrimError::SelfIntersecting {
                loop_index: li,
                u: x.x,
                v: x.y,
            });
        }
    }
    // holes whose boxes (widened by the gap) are apart neither cross nor nest
    let boxes: Vec<(DVec2, DVec2)> = polys
        .iter()
        .map(|p| {
            let lo = p.iter().fold(DVec2::splat(f64::INFINITY), |a, &b| a.min(b));
            let hi = p
                .iter()
                .fold(DVec2::splat(f64::NEG_INFINITY), |a, &b| a.max(b));
            (lo - DVec2::splat(gap), hi + DVec2::splat(gap))
        })
        .collect();
    let apart = |i: usize, j: usize| {
        let (a, b) = (boxes[i], boxes[j]);
        a.1.cmplt(b.0).any() || b.1.cmplt(a.0).any()
    };
    for hi in 1..polys.len() {
        let inside = winding(polys[0], polys[hi][0]) != 0;
        if !inside || first_crossing(at(0), at(hi), false, gap, &junctions).is_some() {
            return Err(TrimError::HoleOutside { loop_index: hi });
        }
        for hj in hi + 1..polys.len() {
            if apart(hi, hj) {
                continue;
            }
            if first_crossing(at(hi), at(hj), false, gap, &junctions).is_some()
                || winding(polys[hi], polys[hj][0]) != 0
                || winding(polys[hj], polys[hi][0]) != 0
            {
                return Err(TrimError::HolesOverlap {
                    first: hi,
                    second: hj,
                });
            }
        }
    }
    Ok(())
}

/// Where a uv point lies with respect to a face's loops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Classification {
    /// Inside the outer loop and outside every hole.
    Inside,
    /// Outside the face's region.
    Outside,
}

/// The points of a loop's polyline, as [`classify_in_loops`] classifies against.
pub(crate) fn loop_points(loop_: &[PcurveUse]) -> Vec<DVec2> {
    loop_polyline(loop_).points
}

/// Classifies `p` against loops (outer first, then holes) by winding numbers of their
/// polylines: inside the outer loop and outside every hole is inside the face.
pub fn classify_in_loops(loops: &[Vec<PcurveUse>], p: DVec2) -> Classification {
    classify_in_polylines(loops.iter().map(|l| loop_polyline(l).points), p)
}

/// [`classify_in_loops`] on closed polylines of the loops (outer first, then holes),
/// made only as far as the answer needs them.
pub(crate) fn classify_in_polylines<P: AsRef<[DVec2]>>(
    polys: impl IntoIterator<Item = P>,
    p: DVec2,
) -> Classification {
    let mut polys = polys.into_iter();
    let Some(outer) = polys.next() else {
        return Classification::Outside;
    };
    if winding(outer.as_ref(), p) == 0 {
        return Classification::Outside;
    }
    for h in polys {
        if winding(h.as_ref(), p) != 0 {
            return Classification::Outside;
        }
    }
    Classification::Inside
}
