//! Closest points on curves and surfaces (point inversion, The NURBS Book, sec. 6.1).
//!
//! Robust search by branch and bound: the curve (surface) is cut into Bezier pieces, and
//! pieces are subdivided (de Casteljau) nearest first, the distance to the bounding box
//! of a piece's control points being a lower bound (a piece lies in their convex hull).
//! Pieces whose bound exceeds the best distance found are dropped; pieces flat enough
//! that the distance has a single minimum on them get a damped Newton iteration on the
//! exact geometry, clamped to the piece.

use crate::math::{ControlPoint, DVec3, DVec4, Homogeneous};
use crate::nurbs::{KnotVector, NurbsCurve, NurbsSurface3};
use crate::{Error, Result};
use std::collections::BinaryHeap;

/// A piece is flat when its control points are within this fraction of its chord of
/// the straight (bilinear) interpolation of its ends (corners).
const FLATNESS: f64 = 0.02;
/// A flat patch's net edges lie within 15 degrees of their direction's mean edge, so
/// its parametrization is close to affine and the distance has one minimum on it.
const EDGE_COSINE: f64 = 0.966;
/// The net quads of a flat patch are at least this far (sine of the corner angle) from
/// degenerate.
const QUAD_SINE: f64 = 0.1;
/// Pieces are subdivided at most this many times.
const MAX_DEPTH: usize = 24;
/// A search examines at most this many pieces (a smooth curve or surface needs a few
/// hundred; a net with a wild control point could otherwise split every piece down to
/// MAX_DEPTH), then answers with the best point found.
const MAX_PIECES: usize = 1 << 16;
/// Newton stops when the cosine between the derivative and the offset falls below this.
const ZERO_COSINE: f64 = 1e-14;
/// Newton stops when a step moves the parameter less than this fraction of the piece.
const PARAMETER_STEP: f64 = 1e-15;
const MAX_NEWTON: usize = 64;
const MAX_HALVINGS: usize = 30;

/// The result of projecting a point onto a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveProjection<P> {
    /// Parameter of the closest point.
    pub parameter: f64,
    /// The closest point on the curve.
    pub point: P,
    /// Its distance from the query point.
    pub distance: f64,
}

/// The result of projecting a point onto a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceProjection {
    /// The u parameter of the closest point.
    pub u: f64,
    /// The v parameter of the closest point.
    pub v: f64,
    /// The closest point on the surface.
    pub point: DVec3,
    /// Its distance from the query point.
    pub distance: f64,
}

/// Distance from `p` to the axis-aligned box of the Cartesian control points (0 inside).
fn bound<H: Homogeneous>(p: &H::Point, pts: &[H]) -> f64 {
    let dim = <H::Point as ControlPoint>::DIM;
    let mut lo = [f64::INFINITY; 4];
    let mut hi = [f64::NEG_INFINITY; 4];
    for h in pts {
        let q = h.project();
        for d in 0..dim {
            lo[d] = lo[d].min(q.coord(d));
            hi[d] = hi[d].max(q.coord(d));
        }
    }
    let mut s = 0.0;
    for d in 0..dim {
        let x = p.coord(d);
        let e = (lo[d] - x).max(0.0).max(x - hi[d]);
        s += e * e;
    }
    s.sqrt()
}

/// A piece in the search queue, ordered so that `BinaryHeap` pops the smallest bound.
struct Queued<T>(f64, T);

impl<T> PartialEq for Queued<T> {
    fn eq(&self, o: &Self) -> bool {
        self.0.total_cmp(&o.0).is_eq()
    }
}
impl<T> Eq for Queued<T> {}
impl<T> PartialOrd for Queued<T> {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl<T> Ord for Queued<T> {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        o.0.total_cmp(&self.0)
    }
}

/// A best answer so far, whose distance prunes the search.
trait Best {
    fn distance(&self) -> f64;
}

impl<P> Best for CurveProjection<P> {
    fn distance(&self) -> f64 {
        self.distance
    }
}

impl Best for SurfaceProjection {
    fn distance(&self) -> f64 {
        self.distance
    }
}

/// Branch and bound, nearest first: pops the piece of smallest bound and lets `visit`
/// improve `best` and queue its sub-pieces, until every piece left is bounded away by
/// the best distance, or [`MAX_PIECES`] have been examined.
fn nearest_first<B: Best, T>(
    best: &mut B,
    mut open: BinaryHeap<Queued<T>>,
    mut visit: impl FnMut(&mut B, T, &mut BinaryHeap<Queued<T>>) -> Result<()>,
) -> Result<()> {
    let mut examined = 0;
    while let Some(Queued(lb, piece)) = open.pop() {
        if lb >= best.distance() || examined >= MAX_PIECES {
            break; // every other piece is farther still (or the budget is spent)
        }
        examined += 1;
        visit(best, piece, &mut open)?;
    }
    Ok(())
}

/// Whether `t` lies on an end of the piece's range `(lo, hi)` that is inside the
/// domain `(a, b)`: a best answer there may hide a better one beyond the piece's edge.
fn on_inner_end(t: f64, (lo, hi): (f64, f64), (a, b): (f64, f64)) -> bool {
    (t == lo && lo > a) || (t == hi && hi < b)
}

/// The two halves of a Bezier curve at t = 1/2 (de Casteljau).
fn de_casteljau_halves<P: ControlPoint>(pts: &[P]) -> (Vec<P>, Vec<P>) {
    let n = pts.len();
    let mut work = pts.to_vec();
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    left.push(work[0]);
    right.push(work[n - 1]);
    for r in 1..n {
        for i in 0..n - r {
            work[i] = (work[i] + work[i + 1]) * 0.5;
        }
        left.push(work[0]);
        right.push(work[n - 1 - r]);
    }
    right.reverse();
    (left, right)
}

/// Control points within FLATNESS x chord of the evenly spaced chord points.
fn curve_is_flat<H: Homogeneous>(pts: &[H]) -> bool {
    let n = pts.len() - 1;
    let (a, b) = (pts[0].project(), pts[n].project());
    let chord = (b - a).norm();
    let w0 = pts[0].weight();
    pts.iter().enumerate().all(|(i, h)| {
        let on = a + (b - a) * (i as f64 / n as f64);
        // Weights far from uniform distort the parametrization: not flat yet.
        (h.project() - on).norm() <= FLATNESS * chord && (h.weight() / w0 - 1.0).abs() <= 0.5
    })
}

/// The best of a flat piece's ends and middle as a Newton seed.
fn flat_seed<H: Homogeneous>(pts: &[H], p: &H::Point, t0: f64, t1: f64) -> f64 {
    let (a, b) = (pts[0].project(), pts[pts.len() - 1].project());
    let ab = b - a;
    let l2 = ab.dot(&ab);
    if l2 == 0.0 {
        return 0.5 * (t0 + t1);
    }
    let s = ((*p - a).dot(&ab) / l2).clamp(0.0, 1.0);
    t0 + (t1 - t0) * s
}

struct Patch {
    depth: usize,
    u: (f64, f64),
    v: (f64, f64),
    spans: (usize, usize),
    /// False while `net` is still the knot span's B-spline sub-net.
    bezier: bool,
    net: Vec<DVec4>,
}

struct CurvePiece<H> {
    depth: usize,
    t: (f64, f64),
    span: usize,
    /// False while `pts` are still the knot span's B-spline control points.
    bezier: bool,
    pts: Vec<H>,
}

/// Sizes of a Bezier net along u and v (longest row / column chord).
fn net_extent(net: &[DVec4], pu: usize, pv: usize) -> (f64, f64) {
    let at = |i: usize, j: usize| net[i * (pv + 1) + j].project();
    let mut lu: f64 = 0.0;
    let mut lv: f64 = 0.0;
    for j in 0..=pv {
        lu = lu.max((at(pu, j) - at(0, j)).length());
    }
    for i in 0..=pu {
        lv = lv.max((at(i, pv) - at(i, 0)).length());
    }
    (lu, lv)
}

/// Net within FLATNESS x its size of a plane and of the bilinear interpolation of its
/// corners, and not folded: every net edge runs with the mean edge of its direction, and the two mean
/// directions are far from parallel (a folded bilinear patch is "flat" but has several
/// local minima of the distance).
fn patch_is_flat(net: &[DVec4], pu: usize, pv: usize) -> bool {
    let at = |i: usize, j: usize| net[i * (pv + 1) + j].project();
    let eu = (at(pu, 0) - at(0, 0)) + (at(pu, pv) - at(0, pv));
    let ev = (at(0, pv) - at(0, 0)) + (at(pu, pv) - at(pu, 0));
    let n = eu.cross(ev);
    if n.length() < 0.05 * eu.length() * ev.length() {
        return false;
    }
    // Near-planar too: a twisted bilinear patch can hold several distance minima.
    let n = n.normalize();
    let size = eu.length().max(ev.length());
    let base = at(0, 0);
    for i in 0..=pu {
        for j in 0..=pv {
            if (at(i, j) - base).dot(n).abs() > FLATNESS * size {
                return false;
            }
        }
    }
    // Every quad of the net turns the same way as the piece, well away from degenerate:
    // the Jacobian cannot vanish inside, so the piece does not fold over itself.
    for i in 0..pu {
        for j in 0..pv {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
            for (e1, e2) in [
                (b - a, c - a),
                (d - c, d - b),
                (d - b, a - b),
                (a - c, d - c),
            ] {
                let (l1, l2) = (e1.length(), e2.length());
                if l1 > 0.0 && l2 > 0.0 && e1.cross(e2).dot(n) < QUAD_SINE * l1 * l2 {
                    return false;
                }
            }
        }
    }
    let along = |e: DVec3, m: DVec3| e.dot(m) >= EDGE_COSINE * e.length() * m.length();
    for i in 0..=pu {
        for j in 0..=pv {
            if i < pu && !along(at(i + 1, j) - at(i, j), eu) {
                return false;
            }
            if j < pv && !along(at(i, j + 1) - at(i, j), ev) {
                return false;
            }
        }
    }
    bilinear_close(net, pu, pv)
}

fn bilinear_close(net: &[DVec4], pu: usize, pv: usize) -> bool {
    let at = |i: usize, j: usize| net[i * (pv + 1) + j];
    let (c00, c10, c01, c11) = (
        at(0, 0).project(),
        at(pu, 0).project(),
        at(0, pv).project(),
        at(pu, pv).project(),
    );
    let (lu, lv) = net_extent(net, pu, pv);
    let size = lu.max(lv);
    let w0 = at(0, 0).w;
    (0..=pu).all(|i| {
        (0..=pv).all(|j| {
            let (s, t) = (i as f64 / pu as f64, j as f64 / pv as f64);
            let bl = c00 * ((1.0 - s) * (1.0 - t))
                + c10 * (s * (1.0 - t))
                + c01 * ((1.0 - s) * t)
                + c11 * (s * t);
            let h = at(i, j);
            (h.project() - bl).length() <= FLATNESS * size && (h.w / w0 - 1.0).abs() <= 0.5
        })
    })
}

/// A Bezier net with its u and v intervals.
type HalfPatch = (Vec<DVec4>, (f64, f64), (f64, f64));

/// The two halves of a patch, split at the middle of u (`along_u`) or of v.
fn split_patch(pa: &Patch, pu: usize, pv: usize, along_u: bool) -> [HalfPatch; 2] {
    let (nu, nv) = (pu + 1, pv + 1);
    let mut a = vec![DVec4::ZERO; nu * nv];
    let mut b = vec![DVec4::ZERO; nu * nv];
    if along_u {
        for j in 0..nv {
            let col: Vec<DVec4> = (0..nu).map(|i| pa.net[i * nv + j]).collect();
            let (l, r) = de_casteljau_halves(&col);
            for i in 0..nu {
                a[i * nv + j] = l[i];
                b[i * nv + j] = r[i];
            }
        }
        let um = 0.5 * (pa.u.0 + pa.u.1);
        [(a, (pa.u.0, um), pa.v), (b, (um, pa.u.1), pa.v)]
    } else {
        for i in 0..nu {
            let (l, r) = de_casteljau_halves(&pa.net[i * nv..(i + 1) * nv]);
            a[i * nv..(i + 1) * nv].copy_from_slice(&l);
            b[i * nv..(i + 1) * nv].copy_from_slice(&r);
        }
        let vm = 0.5 * (pa.v.0 + pa.v.1);
        [(a, pa.u, (pa.v.0, vm)), (b, pa.u, (vm, pa.v.1))]
    }
}

impl<H: Homogeneous> NurbsCurve<H> {
    /// The point of the curve closest to `p`, its parameter and distance.
    ///
    /// ```
    /// use knotwork::geometry::{circle, Frame};
    /// use knotwork::math::DVec3;
    /// let c = circle(&Frame::WORLD, 2.0).unwrap();
    /// let pr = c.closest_point(DVec3::new(3.0, 3.0, 1.0)).unwrap();
    /// assert!((pr.point - DVec3::new(2f64.sqrt(), 2f64.sqrt(), 0.0)).length() < 1e-12);
    /// ```
    pub fn closest_point(&self, p: H::Point) -> Result<CurveProjection<H::Point>> {
        if !p.is_finite() {
            return Err(Error::NotFinite {
                what: "query point",
            });
        }
        let (a, b) = self.domain();
        let mut best = CurveProjection {
            parameter: a,
            point: self.homogeneous_point(a).project(),
            distance: f64::INFINITY,
        };
        best.distance = (best.point - p).norm();
        let end = self.homogeneous_point(b).project();
        if (end - p).norm() < best.distance {
            best = CurveProjection {
                parameter: b,
                point: end,
                distance: (end - p).norm(),
            };
        }
        // Pieces start as knot spans with their p + 1 control points (a valid hull
        // bound); a span's Bezier form is extracted only when it is popped.
        let deg = self.degree();
        let k = self.knots().as_slice();
        let mut open: BinaryHeap<Queued<CurvePiece<H>>> = BinaryHeap::new();
        for s in deg..k.len() - deg - 1 {
            if k[s + 1] > k[s] {
                let pts = self.homogeneous_points()[s - deg..=s].to_vec();
                let piece = CurvePiece {
                    depth: 0,
                    t: (k[s], k[s + 1]),
                    span: s,
                    bezier: false,
                    pts,
                };
                open.push(Queued(bound(&p, &piece.pts), piece));
            }
        }
        nearest_first(&mut best, open, |best, piece, open| {
            let CurvePiece {
                depth,
                t: (t0, t1),
                span,
                bezier,
                pts,
            } = piece;
            if !bezier {
                let local = NurbsCurve::<H>::from_parts(
                    KnotVector::from_trusted(k[span - deg..=span + deg + 1].to_vec(), deg),
                    pts,
                );
                // one span, so exactly one Bezier segment
                let pts = local
                    .bezier_segments()?
                    .swap_remove(0)
                    .homogeneous_points()
                    .to_vec();
                let piece = CurvePiece {
                    depth,
                    t: (t0, t1),
                    span,
                    bezier: true,
                    pts,
                };
                open.push(Queued(bound(&p, &piece.pts), piece));
                return Ok(());
            }
            if depth >= MAX_DEPTH || curve_is_flat(&pts) {
                let seed = flat_seed(&pts, &p, t0, t1);
                let u = self.newton(p, seed, (t0, t1), span);
                let q = self.derivatives_in_span(u, 0, span)[0];
                let d = (q - p).norm();
                let improved = d < best.distance;
                if improved {
                    *best = CurveProjection {
                        parameter: u,
                        point: q,
                        distance: d,
                    };
                }
                // A new best at an inner end of the piece may hide a better point inside
                // it: look closer unless at full depth.
                let inner = on_inner_end(u, (t0, t1), (a, b));
                if !(improved && inner) || d == 0.0 || depth >= MAX_DEPTH {
                    return Ok(());
                }
            }
            let (l, r) = de_casteljau_halves(&pts);
            let tm = 0.5 * (t0 + t1);
            for (t, pts) in [((t0, tm), l), ((tm, t1), r)] {
                let piece = CurvePiece {
                    depth: depth + 1,
                    t,
                    span,
                    bezier: true,
                    pts,
                };
                open.push(Queued(bound(&p, &piece.pts), piece));
            }
            Ok(())
        })?;
        Ok(best)
    }

    /// The local minimum of the distance to `p` reached from the parameter `seed` by
    /// damped Newton iteration: cheap, for marching along a curve where the previous
    /// answer is a good seed. [`Self::closest_point`] is the global answer.
    pub fn closest_point_near(&self, p: H::Point, seed: f64) -> Result<CurveProjection<H::Point>> {
        if !p.is_finite() {
            return Err(Error::NotFinite {
                what: "query point",
            });
        }
        self.knots().check_parameter(seed)?;
        let dom = self.domain();
        let k = self.knots().as_slice();
        let deg = self.degree();
        let last = k.len() - deg - 2; // last span index
        let mut u = seed;
        let mut span = self.knots().find_span(u);
        let mut visited = Vec::new();
        // Newton within one knot span at a time (one-sided at its ends); a minimum on an
        // inner span end moves the search across it, each span visited once.
        loop {
            visited.push(span);
            let piece = (k[span], k[span + 1]);
            u = self.newton(p, u, piece, span);
            let step = if u == piece.1 && piece.1 < dom.1 {
                (span + 1..=last).find(|&s| k[s + 1] > k[s])
            } else if u == piece.0 && piece.0 > dom.0 {
                (deg..span).rev().find(|&s| k[s + 1] > k[s])
            } else {
                None
            };
            match step {
                Some(s) if !visited.contains(&s) => span = s,
                _ => break,
            }
        }
        let q = self.homogeneous_point(u).project();
        Ok(CurveProjection {
            parameter: u,
            point: q,
            distance: (q - p).norm(),
        })
    }

    /// Damped Newton on `f(u) = C'(u) . (C(u) - p)` from `u`, kept in the piece
    /// `[lo, hi]`; every accepted step brings the curve closer to `p`.
    fn newton(&self, p: H::Point, mut u: f64, (lo, hi): (f64, f64), span: usize) -> f64 {
        for _ in 0..MAX_NEWTON {
            let d = self.derivatives_in_span(u, 2, span);
            let r = d[0] - p;
            let f = d[1].dot(&r);
            let (dl, rl) = (d[1].norm(), r.norm());
            if rl == 0.0 || dl == 0.0 || f.abs() <= ZERO_COSINE * dl * rl {
                return u;
            }
            let mut df = d[2].dot(&r) + d[1].dot(&d[1]);
            if df <= 0.0 || !df.is_finite() {
                // Not convex here (strong curvature): a Gauss-Newton step instead.
                df = d[1].dot(&d[1]);
            }
            let mut step = -f / df;
            let mut next = u;
            for _ in 0..MAX_HALVINGS {
                next = (u + step).clamp(lo, hi);
                if (self.derivatives_in_span(next, 0, span)[0] - p).norm() <= rl {
                    break;
                }
                step *= 0.5;
            }
            if (next - u).abs() <= PARAMETER_STEP * (hi - lo) {
                return next;
            }
            u = next;
        }
        u
    }
}

impl NurbsSurface3 {
    /// The point of the surface closest to `p`, its parameters and distance.
    pub fn closest_point(&self, p: DVec3) -> Result<SurfaceProjection> {
        if !p.is_finite() {
            return Err(Error::NotFinite {
                what: "query point",
            });
        }
        let ((u0, u1), (v0, v1)) = self.domain();
        let mut best = SurfaceProjection {
            u: u0,
            v: v0,
            point: DVec3::ZERO,
            distance: f64::INFINITY,
        };
        for (u, v) in [(u0, v0), (u1, v0), (u0, v1), (u1, v1)] {
            let q = self.homogeneous_point(u, v).project();
            if (q - p).length() < best.distance {
                best = SurfaceProjection {
                    u,
                    v,
                    point: q,
                    distance: (q - p).length(),
                };
            }
        }
        let (pu, pv) = (self.degree_u(), self.degree_v());
        let (ku, kv) = (self.knots_u().as_slice(), self.knots_v().as_slice());
        let spans = |k: &[f64], d: usize| -> Vec<usize> {
            (d..k.len() - d - 1).filter(|&i| k[i + 1] > k[i]).collect()
        };
        let (su, sv) = (spans(ku, pu), spans(kv, pv));
        // A good first answer makes the bound prune well: Newton from the best of the
        // patch centres.
        let mid = |k: &[f64], s: &[usize]| -> Vec<f64> {
            s.iter().map(|&i| 0.5 * (k[i] + k[i + 1])).collect()
        };
        let (us, vs) = (mid(ku, &su), mid(kv, &sv));
        let mut first = (f64::INFINITY, u0, v0);
        self.for_each_grid_point(&us, &vs, |a, b, q| {
            let d = (q - p).length();
            if d < first.0 {
                first = (d, us[a], vs[b]);
            }
        })?;
        let (u, v) = self.newton(p, (first.1, first.2), (u0, u1), (v0, v1), None);
        let q = self.homogeneous_point(u, v).project();
        if (q - p).length() < best.distance {
            best = SurfaceProjection {
                u,
                v,
                point: q,
                distance: (q - p).length(),
            };
        }
        // Pieces start as knot-span patches with their (p + 1)(q + 1) control points; the
        // Bezier net of a patch is extracted only when it is popped.
        let nv = self.count_v();
        let hp = self.homogeneous_points();
        let mut open: BinaryHeap<Queued<Patch>> = BinaryHeap::new();
        for &a in &su {
            for &b in &sv {
                let mut net = Vec::with_capacity((pu + 1) * (pv + 1));
                for i in a - pu..=a {
                    net.extend_from_slice(&hp[i * nv + b - pv..=i * nv + b]);
                }
                let pa = Patch {
                    depth: 0,
                    u: (ku[a], ku[a + 1]),
                    v: (kv[b], kv[b + 1]),
                    spans: (a, b),
                    bezier: false,
                    net,
                };
                open.push(Queued(bound(&p, &pa.net), pa));
            }
        }
        nearest_first(&mut best, open, |best, pa, open| {
            if !pa.bezier {
                let (a, b) = pa.spans;
                let local = NurbsSurface3::from_parts(
                    KnotVector::from_trusted(ku[a - pu..=a + pu + 1].to_vec(), pu),
                    KnotVector::from_trusted(kv[b - pv..=b + pv + 1].to_vec(), pv),
                    pa.net,
                );
                // one span in each direction, so exactly one patch
                let net = local
                    .bezier_patches()?
                    .swap_remove(0)
                    .homogeneous_points()
                    .to_vec();
                let pa = Patch {
                    bezier: true,
                    net,
                    ..pa
                };
                open.push(Queued(bound(&p, &pa.net), pa));
                return Ok(());
            }
            if pa.depth >= MAX_DEPTH || patch_is_flat(&pa.net, pu, pv) {
                // Seed at the best of a 3 x 3 sample of the piece: on a long thin piece the
                // centre can lie in another basin than a point close to an edge.
                let mut seed = (pa.u.0, pa.v.0);
                let mut sd = f64::INFINITY;
                for a in 0..3 {
                    for b in 0..3 {
                        let u = pa.u.0 + (pa.u.1 - pa.u.0) * a as f64 * 0.5;
                        let v = pa.v.0 + (pa.v.1 - pa.v.0) * b as f64 * 0.5;
                        let d = (self.derivatives_in_spans(u, v, 0, pa.spans)[0][0] - p).length();
                        if d < sd {
                            (seed, sd) = ((u, v), d);
                        }
                    }
                }
                let (u, v) = self.newton(p, seed, pa.u, pa.v, Some(pa.spans));
                let q = self.derivatives_in_spans(u, v, 0, pa.spans)[0][0];
                let d = (q - p).length();
                let improved = d < best.distance;
                if improved {
                    *best = SurfaceProjection {
                        u,
                        v,
                        point: q,
                        distance: d,
                    };
                }
                // A new best on the piece's inner boundary may be a corner artefact of the
                // piece's twist, not of the surface: look closer unless at full depth.
                let on_inner = on_inner_end(u, pa.u, (u0, u1)) || on_inner_end(v, pa.v, (v0, v1));
                if !(improved && on_inner) || d == 0.0 || pa.depth >= MAX_DEPTH {
                    return Ok(());
                }
            }
            // Split across the longer direction of the net.
            let (lu, lv) = net_extent(&pa.net, pu, pv);
            for (net, u, v) in split_patch(&pa, pu, pv, lu >= lv) {
                let child = Patch {
                    depth: pa.depth + 1,
                    u,
                    v,
                    spans: pa.spans,
                    bezier: true,
                    net,
                };
                open.push(Queued(bound(&p, &child.net), child));
            }
            Ok(())
        })?;
        Ok(best)
    }

    /// The local minimum of the distance to `p` reached from `(u, v)` by damped,
    /// projected Newton iteration over the whole domain: cheap, for marching where the
    /// previous answer is a good seed. [`Self::closest_point`] is the global answer.
    pub fn closest_point_near(&self, p: DVec3, seed: (f64, f64)) -> Result<SurfaceProjection> {
        if !p.is_finite() {
            return Err(Error::NotFinite {
                what: "query point",
            });
        }
        self.point(seed.0, seed.1)?;
        let (du, dv) = self.domain();
        let (u, v) = self.newton(p, seed, du, dv, None);
        let q = self.homogeneous_point(u, v).project();
        Ok(SurfaceProjection {
            u,
            v,
            point: q,
            distance: (q - p).length(),
        })
    }

    /// Damped, projected Newton on `(S_u . r, S_v . r) = 0` (eq. 6.6) from a seed, kept
    /// in the piece `[ulo, uhi] x [vlo, vhi]`; every accepted step brings the surface
    /// closer to `p`. A minimum on the piece's boundary is the neighbour piece's to refine.
    fn newton(
        &self,
        p: DVec3,
        (mut u, mut v): (f64, f64),
        (ulo, uhi): (f64, f64),
        (vlo, vhi): (f64, f64),
        sp: Option<(usize, usize)>,
    ) -> (f64, f64) {
        // The piece's own patch, so derivatives on its edges are one-sided from inside
        // (at a crease the other side's derivatives would point elsewhere).
        let at = |u: f64, v: f64| {
            sp.unwrap_or_else(|| (self.knots_u().find_span(u), self.knots_v().find_span(v)))
        };
        for _ in 0..MAX_NEWTON {
            let d = self.derivatives_in_spans(u, v, 2, at(u, v));
            let r = d[0][0] - p;
            let (su, sv) = (d[1][0], d[0][1]);
            let (f, g) = (su.dot(r), sv.dot(r));
            let rl = r.length();
            if rl == 0.0
                || (f.abs() <= ZERO_COSINE * su.length() * rl
                    && g.abs() <= ZERO_COSINE * sv.length() * rl)
            {
                break;
            }
            let j00 = su.dot(su) + r.dot(d[2][0]);
            let j01 = su.dot(sv) + r.dot(d[1][1]);
            let j11 = sv.dot(sv) + r.dot(d[0][2]);
            let det = j00 * j11 - j01 * j01;
            // Newton where the Hessian is positive definite, Gauss-Newton elsewhere.
            let (mut du, mut dv) = if det > 0.0 && j00 > 0.0 && det.is_finite() {
                ((-f * j11 + g * j01) / det, (-g * j00 + f * j01) / det)
            } else {
                let (a, b, c) = (su.dot(su), su.dot(sv), sv.dot(sv));
                let det = a * c - b * b;
                if det > 0.0 {
                    ((-f * c + g * b) / det, (-g * a + f * b) / det)
                } else {
                    let s = 1.0 / (a + c).max(f64::MIN_POSITIVE);
                    (-f * s, -g * s)
                }
            };
            // At a piece boundary with the step pointing out, hold that parameter and
            // take the one-dimensional step in the other (projected Newton).
            let (a, c) = (su.dot(su), sv.dot(sv));
            // A bound is active where the descent direction (-f, -g) points out of the piece.
            let out_u = (u <= ulo && f > 0.0) || (u >= uhi && f < 0.0);
            let out_v = (v <= vlo && g > 0.0) || (v >= vhi && g < 0.0);
            if out_u && !out_v {
                du = 0.0;
                dv = -g
                    / if j11 > 0.0 {
                        j11
                    } else {
                        c.max(f64::MIN_POSITIVE)
                    };
            } else if out_v && !out_u {
                dv = 0.0;
                du = -f
                    / if j00 > 0.0 {
                        j00
                    } else {
                        a.max(f64::MIN_POSITIVE)
                    };
            } else if out_u && out_v {
                break; // both bounds active: a constrained minimum (KKT point)
            }
            let (mut nu, mut nv) = (u, v);
            for _ in 0..MAX_HALVINGS {
                nu = (u + du).clamp(ulo, uhi);
                nv = (v + dv).clamp(vlo, vhi);
                if (self.derivatives_in_spans(nu, nv, 0, at(nu, nv))[0][0] - p).length() <= rl {
                    break;
                }
                du *= 0.5;
                dv *= 0.5;
            }
            let done = (nu - u).abs() <= PARAMETER_STEP * (uhi - ulo)
                && (nv - v).abs() <= PARAMETER_STEP * (vhi - vlo);
            u = nu;
            v = nv;
            if done {
                break;
            }
        }
        (u, v)
    }
}
