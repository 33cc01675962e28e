//! One trimmed face: its boundary points (taken from the shared edge discretizations),
//! interior points laid out in rows whose spacing follows the surface's curvature, a
//! constrained Delaunay triangulation of both (spade), then refinement until every
//! triangle's centroid and edge midpoints are within the tolerances of the surface.

use super::edge::EdgeSamples;
use super::sampler::{Sample, Sampler};
use super::{MeshOptions, RefineWork, MAX_FACE_POINTS, REFINE_SHARE};
use crate::geometry::SurfaceGeom;
use crate::math::{DVec2, DVec3};
use crate::topology::{FaceId, Model};
use crate::{Error, Result};
use spade::handles::FixedFaceHandle;
use spade::{ConstrainedDelaunayTriangulation, HasPosition, Point2, Triangulation};
use std::collections::{HashSet, VecDeque};

/// Share of the tolerance the sagitta of a chord along a row may use, and across rows.
/// Rows are staggered, so triangles are nearly equilateral and their centroids deviate
/// about 4/3 of their edges' sagitta.
const ROW_SHARE: f64 = 0.45;
const ACROSS_SHARE: f64 = 0.4;
/// Density samples over the face's parameter box, per direction (plus surface knots).
const DENSITY_SAMPLES: usize = 16;
/// Interior points closer to the boundary than this share of the local spacing are
/// dropped (they would make slivers).
const MARGIN: f64 = 0.5;
/// Refinement passes before giving up on a face (each pass inserts every bad point).
const MAX_PASSES: usize = 48;
/// A face's refinement budget: the points it starts with, plus this many per square
/// tolerance of its area. Triangles smaller than the tolerance are never split, so
/// refinement needs fewer (a mesh of equilateral triangles of side `tol / 2` has about
/// 4.6 points per `tol^2`).
const POINTS_PER_SQUARE_TOLERANCE: f64 = 16.0;

#[derive(Debug, Clone, Copy)]
struct Node {
    uv: Point2<f64>,
    id: u32,
}

impl HasPosition for Node {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.uv
    }
}

/// Per triangle: whether it lies outside the trim loops. Refinement only inserts points
/// inside, and the cavity an insertion retriangulates is bounded by constraint edges, so
/// every triangle it creates or reuses is inside: the default is right for new ones.
#[derive(Debug, Clone, Copy, Default)]
struct Outside(bool);

type Cdt = ConstrainedDelaunayTriangulation<Node, (), (), Outside>;

/// A multiplicative hasher for the small integer keys of refinement (the default
/// SipHash costs more than the geometry it guards).
#[derive(Default, Clone, Copy)]
struct IdHasher(u64);

impl std::hash::Hasher for IdHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64);
    }
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(26) ^ i).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

type IdSet<T> = HashSet<T, std::hash::BuildHasherDefault<IdHasher>>;

/// A face's mesh before global numbering: per local vertex its shared id (boundary) or
/// none (interior), uv, position and normal; triangles counter-clockwise seen from the
/// side the face's normal points to.
pub(super) struct LocalMesh {
    pub global: Vec<Option<u32>>,
    pub uv: Vec<DVec2>,
    pub points: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub work: RefineWork,
    pub tolerance: f64,
}

#[derive(Debug, Clone, Copy)]
struct BoundaryPoint {
    uv: DVec2,
    global: u32,
    point: DVec3,
    /// The segment to the next point is a pole (a degenerate edge).
    pole: bool,
    /// How far off the surface the model lets the point be: its edge's tolerance, at a
    /// vertex the wider of that and the vertex's.
    slack: f64,
}

struct Row {
    v: f64,
    /// Spacing to the neighbouring rows.
    spacing: f64,
    us: Vec<f64>,
}

fn err(face: FaceId, why: impl Into<String>) -> Error {
    Error::Tessellation {
        face: face.index(),
        why: why.into(),
    }
}

/// Parameters from `a` to `b` in `n` equal pieces, with the surface's knots added.
fn fine_samples(a: f64, b: f64, knots: &[f64]) -> Vec<f64> {
    let mut s: Vec<f64> = (0..=DENSITY_SAMPLES)
        .map(|k| crate::math::sample_param(a, b, k, DENSITY_SAMPLES))
        .collect();
    s.extend(knots.iter().copied().filter(|&k| k > a && k < b));
    s.sort_by(f64::total_cmp);
    s.dedup();
    s
}

/// Cumulative integral (trapezoids) of samples `d` at parameters `t`.
fn cumulative(t: &[f64], d: &[f64]) -> Vec<f64> {
    let mut c = Vec::with_capacity(t.len());
    c.push(0.0);
    for i in 1..t.len() {
        let last = c[i - 1];
        c.push(last + 0.5 * (d[i] + d[i - 1]) * (t[i] - t[i - 1]));
    }
    c
}

/// The parameter where the cumulative `c` over `t` reaches `target`.
fn invert(t: &[f64], c: &[f64], target: f64) -> f64 {
    let k = c.partition_point(|&x| x < target).clamp(1, t.len() - 1);
    let span = c[k] - c[k - 1];
    let f = if span > 0.0 {
        ((target - c[k - 1]) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    t[k - 1] + (t[k] - t[k - 1]) * f
}

/// Samples per unit parameter along an iso-curve whose second derivative has normal part
/// `normal` and tangential part `tangential` (across the curve), where the surface
/// bends across the curve by `across` (second derivative along the normal, per `cross`
/// speed squared) and the curve's speed is `speed`:
/// - the chord's sagitta along the normal, `h^2 |normal| / 8`, within the tolerance share;
/// - the chord's sagitta within the tangent plane, `d = h^2 |tangential| / 8`, takes it
///   off the surface by `d^2 k / 2` where the surface bends across by `k`;
/// - the normal turns by at most the angle per sample.
fn density(
    normal: f64,
    tangential: f64,
    speed: f64,
    across: f64,
    cross_speed: f64,
    share: f64,
    o: &MeshOptions,
) -> f64 {
    let tol = share * o.tolerance.get();
    let k = normal.abs();
    let chord = (k / (8.0 * tol)).sqrt();
    let bend = if cross_speed > f64::MIN_POSITIVE {
        across.abs() / (cross_speed * cross_speed)
    } else {
        0.0
    };
    let off = (bend * tangential * tangential / (128.0 * tol))
        .sqrt()
        .sqrt();
    let turn = if speed > f64::MIN_POSITIVE {
        k / (speed * o.angle)
    } else {
        0.0
    };
    chord.max(off).max(turn)
}

/// Densities along u and along v at `uv` (per unit parameter), and the largest normal
/// curvature (per length).
fn densities(sampler: &Sampler, uv: DVec2, o: &MeshOptions) -> (f64, f64, f64) {
    let c = sampler.local(uv);
    let along = density(c.l, c.gu, c.su, c.n, c.sv, ROW_SHARE, o);
    let across = density(c.n, c.gv, c.sv, c.l, c.su, ACROSS_SHARE, o);
    let ku = if c.su > 0.0 {
        c.l.abs() / (c.su * c.su)
    } else {
        0.0
    };
    let kv = if c.sv > 0.0 {
        c.n.abs() / (c.sv * c.sv)
    } else {
        0.0
    };
    let kuv = if c.su > 0.0 && c.sv > 0.0 {
        c.m.abs() / (c.su * c.sv)
    } else {
        0.0
    };
    (along, across, ku.max(kv).max(kuv))
}

/// Distance from `p` to the segment `ab` after scaling u by `1/hu` and v by `1/hv`.
fn scaled_distance(p: DVec2, a: DVec2, b: DVec2, hu: f64, hv: f64) -> f64 {
    let s = DVec2::new(1.0 / hu, 1.0 / hv);
    let (p, a, b) = (p * s, a * s, b * s);
    let ab = b - a;
    let l2 = ab.length_squared();
    let f = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * f)).length()
}

fn surface_knots(s: &SurfaceGeom) -> (Vec<f64>, Vec<f64>) {
    match s {
        SurfaceGeom::Nurbs(n) => (
            n.knots_u().interior_breakpoints(),
            n.knots_v().interior_breakpoints(),
        ),
        _ => (Vec::new(), Vec::new()),
    }
}

/// The loops as closed polygons of boundary points, outer first.
fn boundary(
    model: &Model,
    face: FaceId,
    edges: &[Option<EdgeSamples>],
    ids: &[Vec<u32>],
) -> Result<Vec<Vec<BoundaryPoint>>> {
    let f = model.face(face)?;
    let mut loops = Vec::with_capacity(1 + f.holes.len());
    for &l in std::iter::once(&f.outer).chain(&f.holes) {
        let mut poly = Vec::new();
        for c in &model.loop_(l)?.coedges {
            let i = c.edge.index();
            let (Some(Some(s)), Some(g)) = (edges.get(i), ids.get(i)) else {
                return Err(err(face, format!("edge {i} was not discretized")));
            };
            let (d0, d1) = c.pcurve.domain();
            let e = model.edge(c.edge)?;
            let n = s.params.len();
            for k in s.use_order(c.reversed) {
                let vertex = match k {
                    0 => Some(e.start),
                    k if k + 1 == n => Some(e.end),
                    _ => None,
                };
                let slack = match vertex {
                    Some(v) => model.vertex(v)?.tolerance.max(e.tolerance),
                    None => e.tolerance,
                };
                poly.push(BoundaryPoint {
                    uv: c.pcurve.point(s.params[k].clamp(d0, d1))?,
                    global: g[k],
                    point: s.points[k],
                    pole: s.degenerate,
                    slack,
                });
            }
        }
        loops.push(poly);
    }
    Ok(loops)
}

/// A monotone piecewise-linear map of one parameter axis.
#[derive(Debug, Clone)]
struct AxisMap {
    t: Vec<f64>,
    c: Vec<f64>,
}

impl AxisMap {
    fn identity() -> Self {
        AxisMap {
            t: vec![0.0, 1.0],
            c: vec![0.0, 1.0],
        }
    }

    /// The inverse of [`AxisMap::map`] (the map is increasing).
    fn unmap(&self, y: f64) -> f64 {
        let n = self.c.len();
        let k = self.c.partition_point(|&c| c < y).clamp(1, n - 1);
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let (c0, c1) = (self.c[k - 1], self.c[k]);
        if c1 > c0 {
            t0 + (t1 - t0) * (y - c0) / (c1 - c0)
        } else {
            t0
        }
    }

    fn map(&self, x: f64) -> f64 {
        let n = self.t.len();
        let k = self.t.partition_point(|&t| t < x).clamp(1, n - 1);
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let (c0, c1) = (self.c[k - 1], self.c[k]);
        if t1 > t0 {
            c0 + (c1 - c0) * (x - t0) / (t1 - t0)
        } else {
            c0
        }
    }
}

/// The plane the triangulation runs in: each parameter axis stretched so that the
/// sample spacing the surface needs (along and across rows) is as close to the same in
/// both directions as a separable map allows (their ratio fitted as a product of a
/// function of u and one of v). Delaunay triangles of the rows are then well shaped; in
/// raw uv, a sphere's rows near the poles are so stretched that Delaunay would connect
/// every other row. Axis-aligned boundaries (seams, poles, iso-curves) stay straight.
#[derive(Debug, Clone)]
pub(super) struct PlaneMap {
    u: AxisMap,
    v: AxisMap,
}

/// A slight shear of the triangulation plane: rows of points straight above each other
/// (a cylinder's two rims) make every four of them cocircular, which sends Delaunay's
/// in-circle test to exact arithmetic; sheared, the rectangles are parallelograms with a
/// clear shorter diagonal. Straight lines stay straight.
const SHEAR: f64 = 0.0625;

/// How far (natural log) the fitted anisotropy may stray from its mean: the map stays
/// finite at poles, where the ratio goes to zero.
const ANISOTROPY_LOG_CAP: f64 = 3.0;

impl PlaneMap {
    fn identity() -> Self {
        PlaneMap {
            u: AxisMap::identity(),
            v: AxisMap::identity(),
        }
    }

    /// Whether each axis is stretched by one factor (straight lines stay straight).
    fn is_linear(&self) -> bool {
        self.u.t.len() <= 2 && self.v.t.len() <= 2
    }

    /// The map with each axis stretched uniformly over its range as this one stretches
    /// it overall.
    fn linear(&self) -> Self {
        let ends = |a: &AxisMap| {
            let (n, m) = (a.t.len() - 1, a.c.len() - 1);
            AxisMap {
                t: vec![a.t[0], a.t[n]],
                c: vec![a.c[0], a.c[m]],
            }
        };
        PlaneMap {
            u: ends(&self.u),
            v: ends(&self.v),
        }
    }

    fn map(&self, uv: DVec2) -> Point2<f64> {
        let (x, y) = (self.u.map(uv.x), self.v.map(uv.y));
        // spade refuses coordinates nearer zero than 2^-142 (a boundary point off an axis
        // by rounding): they are zero
        let flush = |c: f64| {
            if c.abs() < spade::MIN_ALLOWED_VALUE {
                0.0
            } else {
                c
            }
        };
        Point2::new(flush(x + SHEAR * y), flush(y))
    }

    fn unmap(&self, p: Point2<f64>) -> DVec2 {
        DVec2::new(self.u.unmap(p.x - SHEAR * p.y), self.v.unmap(p.y))
    }

    /// From sample densities (per unit parameter, along u and along v) at `us x vs`
    /// (`speeds[j][i]` at `(us[i], vs[j])`).
    fn fit(us: &[f64], vs: &[f64], speeds: &[Vec<(f64, f64)>]) -> Self {
        let (nu, nv) = (us.len(), vs.len());
        let mut logr = vec![vec![0.0; nu]; nv];
        let mut sum = 0.0;
        let mut count = 0usize;
        for j in 0..nv {
            for i in 0..nu {
                let (su, sv) = speeds[j][i];
                let r = (su.max(1e-300) / sv.max(1e-300)).ln();
                if r.is_finite() {
                    logr[j][i] = r;
                    sum += r;
                    count += 1;
                }
            }
        }
        if count == 0 {
            return PlaneMap::identity();
        }
        let mean = sum / count as f64;
        for row in logr.iter_mut() {
            for x in row.iter_mut() {
                *x = (*x - mean).clamp(-ANISOTROPY_LOG_CAP, ANISOTROPY_LOG_CAP);
            }
        }
        // log(|S_u|/|S_v|) - mean ~ a(u) - b(v): stretch u by e^{mean/2 + ...}
        let a: Vec<f64> = (0..nu)
            .map(|i| (0..nv).map(|j| logr[j][i]).sum::<f64>() / nv as f64)
            .collect();
        let b: Vec<f64> = (0..nv)
            .map(|j| -(logr[j].iter().sum::<f64>() / nu as f64))
            .collect();
        let half = 0.5 * mean;
        let du: Vec<f64> = a.iter().map(|&x| (x + half).exp()).collect();
        let dv: Vec<f64> = b.iter().map(|&x| (x - half).exp()).collect();
        PlaneMap {
            u: AxisMap {
                t: us.to_vec(),
                c: cumulative(us, &du),
            },
            v: AxisMap {
                t: vs.to_vec(),
                c: cumulative(vs, &dv),
            },
        }
    }
}

/// Interior rows over the parameter box `lo..hi`, their spacing following the surface's
/// normal curvature across and along them, alternate rows shifted by half a step; and
/// the plane map for the triangulation.
fn rows(
    sampler: &Sampler,
    surface: &SurfaceGeom,
    lo: DVec2,
    hi: DVec2,
    o: &MeshOptions,
) -> Result<(Vec<Row>, PlaneMap, f64)> {
    let (ku, kv) = surface_knots(surface);
    let us = fine_samples(lo.x, hi.x, &ku);
    let vs = fine_samples(lo.y, hi.y, &kv);
    // sample densities along and across rows; the floor (one sample over the box) keeps
    // their ratio finite where a direction is flat
    let mut speeds = vec![vec![(0.0, 0.0); us.len()]; vs.len()];
    let mut kappa: f64 = 0.0;
    let floor = DVec2::new(1.0 / (hi.x - lo.x), 1.0 / (hi.y - lo.y));
    let across: Vec<f64> = vs
        .iter()
        .enumerate()
        .map(|(j, &v)| {
            us.iter()
                .enumerate()
                .map(|(i, &u)| {
                    let (along, across, k) = densities(sampler, DVec2::new(u, v), o);
                    speeds[j][i] = (along + floor.x, across + floor.y);
                    kappa = kappa.max(k);
                    across
                })
                .fold(0.0, f64::max)
        })
        .collect();
    let plane = PlaneMap::fit(&us, &vs, &speeds);
    let cv = cumulative(&vs, &across);
    let total = cv[cv.len() - 1];
    if !(total.is_finite() && total > 1e-9) {
        return Ok((Vec::new(), plane, kappa));
    }
    let too_many = |count: f64| Error::TooLarge {
        what: "points of one face's mesh",
        count: if count.is_finite() {
            count as usize
        } else {
            usize::MAX
        },
        max: MAX_FACE_POINTS,
    };
    if total > MAX_FACE_POINTS as f64 {
        return Err(too_many(total));
    }
    let n = total.ceil() as usize;
    let mut points = 0.0;
    let levels: Vec<f64> = (0..=n)
        .map(|k| {
            if k == 0 {
                lo.y
            } else if k == n {
                hi.y
            } else {
                invert(&vs, &cv, total * k as f64 / n as f64)
            }
        })
        .collect();
    let mut out = Vec::with_capacity(n.saturating_sub(1));
    for k in 1..n {
        let v = levels[k];
        let along: Vec<f64> = us
            .iter()
            .map(|&u| densities(sampler, DVec2::new(u, v), o).0)
            .collect();
        let cu = cumulative(&us, &along);
        let tu = cu[cu.len() - 1];
        points += tu.ceil();
        if points.is_nan() || points > MAX_FACE_POINTS as f64 {
            return Err(too_many(points));
        }
        let m = (tu.ceil() as usize).max(1);
        let shift = if k % 2 == 1 { 0.5 } else { 0.0 };
        let mut row_us = Vec::with_capacity(m + 2);
        for j in 0..=m + 1 {
            let c = (j as f64 - shift) / m as f64;
            if (0.0..=1.0).contains(&c) {
                row_us.push(if tu > 0.0 {
                    invert(&us, &cu, tu * c)
                } else {
                    lo.x + (hi.x - lo.x) * c
                });
            }
        }
        out.push(Row {
            v,
            spacing: (levels[k] - levels[k - 1]).min(levels[k + 1] - levels[k]),
            us: row_us,
        });
    }
    Ok((out, plane, kappa))
}

/// The row's points inside the loops (even-odd rule) and clear of the boundary.
fn inside_points(row: &Row, segments: &[(DVec2, DVec2)], out: &mut Vec<DVec2>) {
    let v = row.v;
    let mut crossings: Vec<f64> = Vec::new();
    let mut band: Vec<(DVec2, DVec2)> = Vec::new();
    let reach = row.spacing * MARGIN;
    for &(a, b) in segments {
        if (a.y <= v) != (b.y <= v) {
            crossings.push(a.x + (v - a.y) / (b.y - a.y) * (b.x - a.x));
        }
        if a.y.min(b.y) <= v + reach && a.y.max(b.y) >= v - reach {
            band.push((a, b));
        }
    }
    crossings.sort_by(f64::total_cmp);
    let us = &row.us;
    for (j, &u) in us.iter().enumerate() {
        let inside = crossings.partition_point(|&c| c < u) % 2 == 1;
        if !inside {
            continue;
        }
        let left = if j > 0 { u - us[j - 1] } else { f64::INFINITY };
        let right = if j + 1 < us.len() {
            us[j + 1] - u
        } else {
            f64::INFINITY
        };
        let hu = left.min(right);
        if !hu.is_finite() || hu <= 0.0 {
            continue;
        }
        let p = DVec2::new(u, v);
        let clear = band
            .iter()
            .all(|&(a, b)| scaled_distance(p, a, b, hu, row.spacing) >= MARGIN);
        if clear {
            out.push(p);
        }
    }
}

/// Share of the tolerance within which a vertex's repeated uv points are one point.
const VERTEX_STUTTER: f64 = 0.01;

/// Whether two boundary points are one: the same vertex, the surface moving between
/// their uv (bounded by the speeds at one) by less than the vertex's slack or a
/// hundredth of the tolerance.
fn one_point(sampler: &Sampler, a: &BoundaryPoint, b: &BoundaryPoint, tolerance: f64) -> bool {
    if a.global != b.global {
        return false;
    }
    if a.uv == b.uv {
        return true;
    }
    let d = sampler.d2(a.uv);
    let speed = d[1][0].length() + d[0][1].length();
    let within = (VERTEX_STUTTER * tolerance).max(a.slack.min(b.slack));
    speed * (a.uv - b.uv).length() <= within
}

/// Merges consecutive boundary points of one vertex that lie apart in uv by less than
/// the model lets them: the ends of the pcurves meeting there, and edges from the vertex
/// to itself shorter than that, disagree by rounding or by the file's gaps, and their
/// zigzag can cross the next chord. A point goes when the surface moves, between it and
/// the kept one (bounded by the speeds there), less than the vertex's slack or a
/// hundredth of the tolerance; a pole's points, spread along a line the surface
/// collapses, move it by the whole line.
fn merge_vertex_stutter(loops: &mut [Vec<BoundaryPoint>], sampler: &Sampler, tolerance: f64) {
    let close = |a: &BoundaryPoint, b: &BoundaryPoint| one_point(sampler, a, b, tolerance);
    for lp in loops.iter_mut() {
        let mut out: Vec<BoundaryPoint> = Vec::with_capacity(lp.len());
        for &p in lp.iter() {
            match out.last_mut() {
                Some(last) if close(last, &p) => last.pole = p.pole,
                _ => out.push(p),
            }
        }
        while out.len() > 1 && close(&out[out.len() - 1], &out[0]) {
            out.pop();
        }
        *lp = out;
    }
}

/// Spreads each pole segment's point over the parameters of the nearest row (or, without
/// rows, of the other boundary points), so the fan around the pole is well shaped in uv.
fn expand_poles(loops: &mut [Vec<BoundaryPoint>], rows: &[(f64, Vec<DVec2>)]) {
    let others: Vec<DVec2> = loops
        .iter()
        .flatten()
        .filter(|p| !p.pole)
        .map(|p| p.uv)
        .collect();
    for lp in loops.iter_mut() {
        let mut out = Vec::with_capacity(lp.len());
        for i in 0..lp.len() {
            let p = lp[i];
            out.push(p);
            if !p.pole {
                continue;
            }
            let q = lp[(i + 1) % lp.len()].uv;
            let along_u = (q.x - p.uv.x).abs() >= (q.y - p.uv.y).abs();
            let coord = |x: DVec2| if along_u { x.x } else { x.y };
            let (a, b) = (coord(p.uv), coord(q));
            let (lo, hi) = (a.min(b), a.max(b));
            let margin = (hi - lo) * 1e-9;
            let level = if along_u { p.uv.y } else { p.uv.x };
            let nearest = if along_u {
                rows.iter()
                    .filter(|r| !r.1.is_empty())
                    .min_by(|x, y| (x.0 - level).abs().total_cmp(&(y.0 - level).abs()))
            } else {
                None
            };
            let source: &[DVec2] = match nearest {
                Some(r) => &r.1,
                None => &others,
            };
            let mut cs: Vec<f64> = source
                .iter()
                .map(|&x| coord(x))
                .filter(|&c| c > lo + margin && c < hi - margin)
                .collect();
            cs.sort_by(f64::total_cmp);
            cs.dedup_by(|x, y| (*x - *y).abs() <= margin);
            if a > b {
                cs.reverse();
            }
            for c in cs {
                let uv = if along_u {
                    DVec2::new(c, p.uv.y)
                } else {
                    DVec2::new(p.uv.x, c)
                };
                out.push(BoundaryPoint { uv, ..p });
            }
        }
        *lp = out;
    }
}

/// Marks the triangles outside the loops: odd parity of the constraint edges crossed
/// from the outside is inside.
fn mark_outside(cdt: &mut Cdt) {
    let inside = inside_faces(cdt);
    let handles: Vec<_> = cdt.fixed_inner_faces().collect();
    for h in handles {
        cdt.face_data_mut(h).0 = !inside[h.index()];
    }
}

fn inside_faces(cdt: &Cdt) -> Vec<bool> {
    let n = cdt.num_all_faces();
    let mut depth = vec![u32::MAX; n];
    let mut queue: VecDeque<FixedFaceHandle<spade::handles::InnerTag>> = VecDeque::new();
    for f in cdt.inner_faces() {
        for e in f.adjacent_edges() {
            if e.rev().face().is_outer() {
                let d = e.is_constraint_edge() as u32;
                let i = f.fix().index();
                if d < depth[i] {
                    depth[i] = d;
                    if d == 0 {
                        queue.push_front(f.fix());
                    } else {
                        queue.push_back(f.fix());
                    }
                }
            }
        }
    }
    while let Some(fh) = queue.pop_front() {
        let f = cdt.face(fh);
        let d0 = depth[fh.index()];
        for e in f.adjacent_edges() {
            let Some(nb) = e.rev().face().as_inner() else {
                continue;
            };
            let step = e.is_constraint_edge() as u32;
            let d = d0 + step;
            let i = nb.fix().index();
            if d < depth[i] {
                depth[i] = d;
                if step == 0 {
                    queue.push_front(nb.fix());
                } else {
                    queue.push_back(nb.fix());
                }
            }
        }
    }
    depth.iter().map(|&d| d != u32::MAX && d % 2 == 1).collect()
}

struct Vertices {
    global: Vec<Option<u32>>,
    uv: Vec<DVec2>,
    points: Vec<DVec3>,
    normals: Vec<DVec3>,
    /// How far off the surface the model places the point beyond its own tolerance: a
    /// boundary point on an edge or vertex with a tolerance of its own; zero elsewhere.
    offset: Vec<f64>,
}

impl Vertices {
    fn push(&mut self, global: Option<u32>, uv: DVec2, point: DVec3, normal: DVec3) -> u32 {
        self.push_off(global, uv, point, normal, 0.0)
    }

    fn push_off(
        &mut self,
        global: Option<u32>,
        uv: DVec2,
        point: DVec3,
        normal: DVec3,
        offset: f64,
    ) -> u32 {
        self.global.push(global);
        self.uv.push(uv);
        self.points.push(point);
        self.normals.push(normal);
        self.offset.push(offset);
        (self.uv.len() - 1) as u32
    }
}

/// Meshes one face.
pub(super) fn mesh_face(
    model: &Model,
    face: FaceId,
    edges: &[Option<EdgeSamples>],
    ids: &[Vec<u32>],
    o: &MeshOptions,
) -> Result<LocalMesh> {
    let f = model.face(face)?;
    let surface = model.surface(f.surface)?;
    let mut loops = boundary(model, face, edges, ids)?;
    let all = loops.iter().flatten();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in all {
        lo = lo.min(p.uv);
        hi = hi.max(p.uv);
    }
    if !(lo.is_finite() && hi.is_finite()) || loops.iter().any(|l| l.len() < 2) {
        return Err(err(face, "a trim loop has fewer than two points"));
    }
    let sampler = Sampler::new(surface, f.reversed, 0.5 * (lo + hi));
    merge_vertex_stutter(&mut loops, &sampler, o.tolerance.get());

    let segments = |loops: &[Vec<BoundaryPoint>]| -> Vec<(DVec2, DVec2)> {
        loops
            .iter()
            .flat_map(|l| (0..l.len()).map(move |i| (l[i].uv, l[(i + 1) % l.len()].uv)))
            .collect()
    };
    let (rows, plane, kappa) = if matches!(surface, SurfaceGeom::Plane(_)) {
        // flat: the boundary alone triangulates it exactly
        (Vec::new(), PlaneMap::identity(), 0.0)
    } else {
        rows(&sampler, surface, lo, hi, o)?
    };
    let segs = segments(&loops);
    let mut row_points: Vec<(f64, Vec<DVec2>)> = Vec::with_capacity(rows.len());
    for r in &rows {
        let mut pts = Vec::new();
        inside_points(r, &segs, &mut pts);
        row_points.push((r.v, pts));
    }
    expand_poles(&mut loops, &row_points);
    if loops.iter().any(|l| l.len() < 3) {
        return Err(err(face, "a trim loop has fewer than three points"));
    }

    let mut vx = Vertices {
        global: Vec::new(),
        uv: Vec::new(),
        points: Vec::new(),
        normals: Vec::new(),
        offset: Vec::new(),
    };
    let model_tolerance = model.tolerance().get();
    let mut nodes = Vec::new();
    let mut constraints = Vec::new();
    // a loop through one vertex twice (two boundary curves tangent there) has the same
    // boundary point twice, to rounding of its pcurves' ends: one node
    let mut placed: std::collections::HashMap<u32, Vec<(BoundaryPoint, usize)>> =
        Default::default();
    let tolerance = o.tolerance.get();
    for l in &loops {
        let mut ring = Vec::with_capacity(l.len());
        for p in l {
            let at = placed.entry(p.global).or_default();
            let found = at
                .iter()
                .find(|(q, _)| one_point(&sampler, q, p, tolerance))
                .map(|&(_, node)| node);
            let node = match found {
                Some(node) => node,
                None => {
                    let n = sampler.sample(p.uv).normal;
                    let offset = if p.slack > model_tolerance {
                        p.slack
                    } else {
                        0.0
                    };
                    let id = vx.push_off(Some(p.global), p.uv, p.point, n, offset);
                    nodes.push(Node {
                        uv: plane.map(p.uv),
                        id,
                    });
                    at.push((*p, nodes.len() - 1));
                    nodes.len() - 1
                }
            };
            ring.push(node);
        }
        for k in 0..ring.len() {
            constraints.push([ring[k], ring[(k + 1) % ring.len()]]);
        }
    }
    for (_, pts) in &row_points {
        for &uv in pts {
            let s = sampler.sample(uv);
            let id = vx.push(None, uv, s.point, s.normal);
            nodes.push(Node {
                uv: plane.map(uv),
                id,
            });
        }
    }
    let count = nodes.len();
    let triangulate = |plane: &PlaneMap| -> Result<(Cdt, usize)> {
        let placed: Vec<Node> = nodes
            .iter()
            .map(|n| Node {
                uv: plane.map(vx.uv[n.id as usize]),
                id: n.id,
            })
            .collect();
        let mut conflicts = 0usize;
        let cdt = Cdt::try_bulk_load_cdt(placed, constraints.clone(), |_| conflicts += 1)
            .map_err(|e| err(face, format!("triangulation failed: {e:?}")))?;
        Ok((cdt, conflicts))
    };
    let (mut cdt, mut conflicts) = triangulate(&plane)?;
    // the stretched plane bends chords that cross an axis map's breakpoints, so boundary
    // curves a hair apart (tangent at a vertex) can cross in it though their chords do
    // not in uv: then the plane of the map's overall stretch, where chords stay straight
    let plane = if conflicts > 0 && !plane.is_linear() {
        let linear = plane.linear();
        (cdt, conflicts) = triangulate(&linear)?;
        linear
    } else {
        plane
    };
    if conflicts > 0 {
        return Err(err(
            face,
            format!("{conflicts} boundary segments cross at the tolerance's discretization"),
        ));
    }
    if cdt.num_vertices() != count {
        return Err(err(face, "boundary points coincide in the parameter plane"));
    }

    mark_outside(&mut cdt);
    let work = if matches!(surface, SurfaceGeom::Plane(_)) {
        // a plane's triangles lie on it, with its one normal
        RefineWork::default()
    } else {
        refine(
            &mut cdt, &mut vx, &sampler, &plane, kappa, f.reversed, o, face,
        )?
    };

    let mut triangles = Vec::new();
    for t in cdt.inner_faces() {
        if t.data().0 {
            continue;
        }
        let [a, b, c] = t.vertices().map(|v| v.data().id);
        triangles.push(if f.reversed { [a, c, b] } else { [a, b, c] });
    }
    Ok(LocalMesh {
        global: vx.global,
        uv: vx.uv,
        points: vx.points,
        normals: vx.normals,
        triangles,
        work,
        tolerance: o.tolerance.get() + vx.offset.iter().fold(0.0, |a: f64, &b| a.max(b)),
    })
}

/// The distance of mesh point `p` from the surface, from the sample `s` at `uv`: its
/// offset along the normal, plus the second-order effect of the offset along the
/// tangent plane on a surface bending by at most `kappa`; where that effect is not
/// negligible, the distance found by projecting onto the surface instead.
fn deviation(sampler: &Sampler, uv: DVec2, s: &Sample, p: DVec3, kappa: f64, tol: f64) -> f64 {
    let d = p - s.point;
    let dn = d.dot(s.normal);
    let dt = d - s.normal * dn;
    let second = 0.5 * kappa * dt.length_squared();
    let estimate = dn.abs() + second;
    if second <= 0.05 * tol {
        return estimate;
    }
    // a large offset along the surface (a thin triangle, or an uneven parametrization):
    // project properly
    sampler.distance_from(p, uv).min(estimate)
}

#[allow(clippy::too_many_arguments)]
fn refine(
    cdt: &mut Cdt,
    vx: &mut Vertices,
    sampler: &Sampler,
    plane: &PlaneMap,
    kappa: f64,
    flip: bool,
    o: &MeshOptions,
    face: FaceId,
) -> Result<RefineWork> {
    // a triangle (or edge) no longer than this is within it too, whatever the surface
    // does: each of its points is within its size of a corner on the surface
    let tol = o.tolerance.get() * REFINE_SHARE;
    // normals are unit: compare cosines instead of angles
    let cos_max = o.angle.cos();
    let area: f64 = cdt
        .inner_faces()
        .filter(|t| !t.data().0)
        .map(|t| {
            let [a, b, c] = t.vertices().map(|v| vx.points[v.data().id as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum();
    let start = vx.uv.len();
    let budget = (start as f64
        + POINTS_PER_SQUARE_TOLERANCE * area / (o.tolerance.get() * o.tolerance.get()))
    .min(MAX_FACE_POINTS as f64) as usize;
    let mut work = RefineWork {
        budget: budget.saturating_sub(start),
        ..RefineWork::default()
    };
    let mut good_tri: IdSet<[u32; 3]> = IdSet::default();
    let mut good_edge: IdSet<(u32, u32)> = IdSet::default();
    let mut waived: IdSet<[u32; 3]> = IdSet::default();
    loop {
        let mut inserts: Vec<(DVec2, Sample)> = Vec::new();
        let mut queued: IdSet<(u32, u32)> = IdSet::default();
        let mut worst_dev: f64 = 0.0;
        for t in cdt.inner_faces() {
            if t.data().0 {
                continue;
            }
            let ids = t.vertices().map(|v| v.data().id);
            let mut key = ids;
            key.sort_unstable();
            if good_tri.contains(&key) {
                continue;
            }
            // two corners on one pole: no area, dropped from the output
            let g = ids.map(|i| vx.global[i as usize]);
            if g[0].is_some() && (g[0] == g[1] || g[0] == g[2]) || g[1].is_some() && g[1] == g[2] {
                good_tri.insert(key);
                continue;
            }
            // the worst interior edge first: splitting it fixes both triangles beside it
            let mut worst: Option<(f64, (u32, u32), DVec2, Sample)> = None;
            let mut edge_waived = false;
            for e in t.adjacent_edges() {
                if e.is_constraint_edge() {
                    continue;
                }
                let (a, b) = (e.from().data().id, e.to().data().id);
                let ek = (a.min(b), a.max(b));
                if good_edge.contains(&ek) {
                    continue;
                }
                let (ia, ib) = (a as usize, b as usize);
                let cos = vx.normals[ia].dot(vx.normals[ib]);
                if (vx.points[ia] - vx.points[ib]).length() <= tol {
                    edge_waived |= cos < cos_max;
                    good_edge.insert(ek);
                    continue;
                }
                // the midpoint in the triangulation plane, so inserting it splits the edge
                let (pa, pb) = (e.from().position(), e.to().position());
                let uv = plane.unmap(Point2::new(0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y)));
                let s = sampler.sample(uv);
                let dev = deviation(
                    sampler,
                    uv,
                    &s,
                    0.5 * (vx.points[ia] + vx.points[ib]),
                    kappa,
                    tol,
                );
                // beside a loose edge, the distance its points are placed off the surface
                let allowed = tol + vx.offset[ia].max(vx.offset[ib]);
                if dev > allowed || cos < cos_max {
                    worst_dev = worst_dev.max(dev);
                    let score = dev / allowed + (1.0 - cos) / (1.0 - cos_max);
                    if worst.as_ref().is_none_or(|w| score > w.0) {
                        worst = Some((score, ek, uv, s));
                    }
                } else {
                    good_edge.insert(ek);
                }
            }
            if let Some((_, ek, uv, s)) = worst {
                if queued.insert(ek) {
                    inserts.push((uv, s));
                }
                continue;
            }
            let [a, b, c] = ids.map(|i| i as usize);
            let (pa, pb, pc) = (vx.points[a], vx.points[b], vx.points[c]);
            let size = (pb - pa)
                .length()
                .max((pc - pb).length())
                .max((pa - pc).length());
            let [qa, qb, qc] = t.positions();
            let uv = plane.unmap(Point2::new(
                (qa.x + qb.x + qc.x) / 3.0,
                (qa.y + qb.y + qc.y) / 3.0,
            ));
            let s = sampler.sample(uv);
            let dev = deviation(sampler, uv, &s, (pa + pb + pc) / 3.0, kappa, tol);
            let cos = [a, b, c]
                .iter()
                .map(|&i| vx.normals[i].dot(s.normal))
                .fold(1.0, f64::min);
            // a triangle facing against the surface is folded over: split it too
            let facing = (pb - pa).cross(pc - pa).dot(s.normal) * if flip { -1.0 } else { 1.0 };
            let folded = facing <= 0.0;
            let allowed = tol + vx.offset[a].max(vx.offset[b]).max(vx.offset[c]);
            let bad = dev > allowed || cos < cos_max || folded;
            if bad && !folded && size <= tol {
                // below the tolerance in size: splitting further cannot help the normals
                // meet, and the distance is met already (a folded triangle is split
                // whatever its size: it would overlap its neighbours)
                waived.insert(key);
                good_tri.insert(key);
            } else if bad {
                worst_dev = worst_dev.max(dev);
                inserts.push((uv, s));
            } else {
                if edge_waived {
                    waived.insert(key);
                }
                good_tri.insert(key);
            }
        }
        work.angle_waived = waived.len();
        if inserts.is_empty() {
            return Ok(work);
        }
        let out_of_budget =
            work.passes == MAX_PASSES || work.inserted + inserts.len() > work.budget;
        if out_of_budget {
            if o.best_effort {
                work.unmet = inserts.len();
                return Ok(work);
            }
            let why = if work.passes == MAX_PASSES {
                format!("{MAX_PASSES} refinement passes")
            } else {
                format!("its budget of {} refinement points", work.budget)
            };
            return Err(err(
                face,
                format!(
                    "after {why}, {} triangles are still outside the tolerances (off the \
                     surface by up to {worst_dev:.3e}, tolerance {:e}; or their normals turn \
                     by more than {} rad)",
                    inserts.len(),
                    o.tolerance.get(),
                    o.angle
                ),
            ));
        }
        work.passes += 1;
        work.inserted += inserts.len();
        for (uv, s) in inserts {
            let id = vx.push(None, uv, s.point, s.normal);
            cdt.insert(Node {
                uv: plane.map(uv),
                id,
            })
            .map_err(|e| err(face, format!("inserting a refinement point failed: {e:?}")))?;
        }
    }
}
