//! Sections no closed form covers (crossing cylinders of unequal radii, a quadric with
//! a torus off its axis, anything with a B-spline surface), traced numerically.
//!
//! Start points come from the caller's boundary crossings first, then from sign changes
//! of one surface's distance (exact, or to a B-spline surface's nearest point) over a
//! grid of the other's parameter window. From a
//! start point the trace steps along the cross product of the two normals; each step is
//! corrected by Newton's method onto both surfaces at once (four parameters, in the
//! plane across the step) and its length is bounded by how fast the tangent turns. A
//! trace ends where it closes on its start, leaves the region, or crosses the edge of a
//! B-spline surface's domain (found by halving the last step). A degree-5 B-spline
//! through the traced points is then measured against the true section at the middle of
//! every span (the spline's point corrected onto both surfaces) and refined where it
//! strays, until its achieved error is within the fit tolerance; that error is
//! returned with the curve. A point where the surfaces touch (their normals parallel)
//! needs a branch analysis the tracer does not do: it is [`Error::Unsupported`].

use super::implicit::bracketed_root;
use super::SectionCurve;
use crate::geometry::pcurve_fit::project;
use crate::geometry::{CurveGeom, Pcurve, SurfaceGeom};
use crate::math::{nearest_turn, DVec2, DVec3, Tolerance};
use crate::nurbs::{averaged_knots, interpolate_points, NurbsCurve2, NurbsCurve3};
use crate::{Error, Result};

/// Where traced sections are wanted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarchRegion {
    /// The box in space: a trace ends at its first point outside.
    pub space: (DVec3, DVec3),
    /// For each surface, the window of its parameters that start points are searched
    /// in (the face's uv box).
    pub windows: [(DVec2, DVec2); 2],
}

/// The tangent turns by about this many radians per traced step: about 60 points per
/// turn of a circle, few enough to trace fast, the fit's refinement adds the rest.
const STEP_TURN: f64 = 0.1;
/// A trace longer than this many points is refused (a trace that does not close or
/// leave: the region's box must be bad).
const MAX_STATIONS: usize = 50_000;
/// Grid lines per direction of a surface's window searched for start points: a closed
/// section smaller than one cell can be missed.
const SEED_GRID: usize = 32;
/// Below this sine of the angle between the normals the surfaces touch: the tangent of
/// the section is undefined there.
const TOUCH_SINE: f64 = 1e-6;
/// Degree of the fitted section: the interpolation error falls with the sixth power
/// of the spacing.
const FIT_DEGREE: usize = 5;
/// Most points a fit interpolates (one banded solve).
const MAX_FIT_POINTS: usize = 4096;
/// The fitted section lies within this share of the model tolerance of the true one.
const FIT_SHARE: f64 = 1e-3;

/// A point of a trace: on both surfaces, with its parameters on each
/// (`[ua, va, ub, vb]`, angles unwrapped along the trace).
#[derive(Debug, Clone, Copy)]
struct Station {
    p: DVec3,
    x: [f64; 4],
}

/// The two surfaces and the scale of the region (for convergence tests).
struct Pair<'a> {
    s: [&'a SurfaceGeom; 2],
    scale: f64,
}

/// The point and first partial derivatives of a surface, `None` outside a NURBS
/// surface's domain.
fn first_derivatives(s: &SurfaceGeom, u: f64, v: f64) -> Option<[DVec3; 3]> {
    if let SurfaceGeom::Nurbs(n) = s {
        let ((u0, u1), (v0, v1)) = n.domain();
        if u < u0 || u > u1 || v < v0 || v > v1 {
            return None;
        }
    }
    let d = s.derivatives1_clamped(u, v);
    Some([d[0][0], d[1][0], d[0][1]])
}

impl Pair<'_> {
    fn eval(&self, x: &[f64; 4]) -> Option<[[DVec3; 3]; 2]> {
        Some([
            first_derivatives(self.s[0], x[0], x[1])?,
            first_derivatives(self.s[1], x[2], x[3])?,
        ])
    }

    /// The unit tangent of the section at `x`: the cross product of the normals.
    fn tangent(&self, x: &[f64; 4]) -> Result<DVec3> {
        let d = self.eval(x).ok_or(outside())?;
        let na = d[0][1].cross(d[0][2]);
        let nb = d[1][1].cross(d[1][2]);
        let t = na.cross(nb);
        let len = t.length();
        if len.is_nan() || len <= TOUCH_SINE * na.length() * nb.length() {
            return Err(Error::Unsupported {
                what: "a traced surface intersection",
                why: "the surfaces touch on the section (parallel normals): the branches \
                      there need an analysis the tracer does not do",
            });
        }
        Ok(t / len)
    }

    /// The point on both surfaces in the plane through `o` across `n`, by Newton's
    /// method from the parameters `x`; `None` where it does not converge.
    fn correct(&self, mut x: [f64; 4], o: DVec3, n: DVec3) -> Option<Station> {
        let converged = 1e-14 * self.scale;
        for _ in 0..24 {
            let [a, b] = self.eval(&x)?;
            let r = a[0] - b[0];
            let plane = (a[0] - o).dot(n);
            if r.length() <= converged && plane.abs() <= converged {
                return Some(Station {
                    p: 0.5 * (a[0] + b[0]),
                    x,
                });
            }
            let j = nalgebra::Matrix4::new(
                a[1].x,
                a[2].x,
                -b[1].x,
                -b[2].x, //
                a[1].y,
                a[2].y,
                -b[1].y,
                -b[2].y, //
                a[1].z,
                a[2].z,
                -b[1].z,
                -b[2].z, //
                n.dot(a[1]),
                n.dot(a[2]),
                0.0,
                0.0,
            );
            let rhs = nalgebra::Vector4::new(-r.x, -r.y, -r.z, -plane);
            let dx = j.lu().solve(&rhs)?;
            if dx.iter().any(|v| !v.is_finite()) {
                return None;
            }
            for k in 0..4 {
                x[k] += dx[k];
            }
            let small = dx
                .iter()
                .all(|v| v.abs() <= 1e-15 * (1.0 + x[0].abs().max(x[2].abs())));
            if small {
                let [a, b] = self.eval(&x)?;
                if (a[0] - b[0]).length() <= 1e3 * converged {
                    return Some(Station {
                        p: 0.5 * (a[0] + b[0]),
                        x,
                    });
                }
                return None;
            }
        }
        None
    }

    /// The first parameter of `x` outside a B-spline surface's domain, and the
    /// domain's bound it passed.
    fn crossed_edge(&self, x: &[f64; 4]) -> Option<(usize, f64)> {
        for (k, s) in self.s.iter().enumerate() {
            if let SurfaceGeom::Nurbs(n) = s {
                let ((u0, u1), (v0, v1)) = n.domain();
                for (i, (lo, hi)) in [(2 * k, (u0, u1)), (2 * k + 1, (v0, v1))] {
                    if x[i] < lo {
                        return Some((i, lo));
                    }
                    if x[i] > hi {
                        return Some((i, hi));
                    }
                }
            }
        }
        None
    }

    /// The point on both surfaces with parameter `fixed` of `x` held at `value` (on a
    /// domain's edge), by Newton's method on the other three; `None` where it does not
    /// converge.
    fn onto_edge(&self, mut x: [f64; 4], fixed: usize, value: f64) -> Option<Station> {
        let converged = 1e-14 * self.scale;
        x[fixed] = value;
        let free: Vec<usize> = (0..4).filter(|&i| i != fixed).collect();
        for _ in 0..24 {
            let [a, b] = self.eval(&x)?;
            let r = a[0] - b[0];
            if r.length() <= converged {
                return Some(Station {
                    p: 0.5 * (a[0] + b[0]),
                    x,
                });
            }
            let column = [a[1], a[2], -b[1], -b[2]];
            let j = nalgebra::Matrix3::from_columns(&[
                nalgebra::Vector3::new(column[free[0]].x, column[free[0]].y, column[free[0]].z),
                nalgebra::Vector3::new(column[free[1]].x, column[free[1]].y, column[free[1]].z),
                nalgebra::Vector3::new(column[free[2]].x, column[free[2]].y, column[free[2]].z),
            ]);
            let dx = j.lu().solve(&nalgebra::Vector3::new(-r.x, -r.y, -r.z))?;
            if dx.iter().any(|v| !v.is_finite()) {
                return None;
            }
            for (k, &i) in free.iter().enumerate() {
                x[i] += dx[k];
            }
        }
        None
    }

    /// The parameters that move each surface by `d` from `x`, to first order (least
    /// squares on the tangent planes): the predictor of a step.
    fn predict(&self, x: &[f64; 4], d: DVec3) -> Option<[f64; 4]> {
        let [a, b] = self.eval(x)?;
        let mut out = *x;
        for (k, s) in [a, b].iter().enumerate() {
            let (su, sv) = (s[1], s[2]);
            let (g11, g12, g22) = (su.dot(su), su.dot(sv), sv.dot(sv));
            let det = g11 * g22 - g12 * g12;
            if det.abs() == 0.0 || det.is_nan() {
                return None;
            }
            let (bu, bv) = (su.dot(d), sv.dot(d));
            out[2 * k] += (g22 * bu - g12 * bv) / det;
            out[2 * k + 1] += (g11 * bv - g12 * bu) / det;
        }
        Some(out)
    }

    /// The parameters of a point on both surfaces: closed form, or the projection on
    /// a NURBS surface.
    fn parameters(&self, p: DVec3) -> Option<[f64; 4]> {
        let a = project(self.s[0], p, None)?;
        let b = project(self.s[1], p, None)?;
        Some([a.x, a.y, b.x, b.y])
    }

    /// A station at a point that lies on both surfaces to within a hair.
    fn station_at(&self, p: DVec3) -> Result<Option<Station>> {
        let Some(x) = self.parameters(p) else {
            return Ok(None);
        };
        let t = self.tangent(&x)?;
        Ok(self.correct(x, p, t))
    }
}

fn outside() -> Error {
    Error::Unsupported {
        what: "a traced surface intersection",
        why: "the section leaves a B-spline surface's domain",
    }
}

fn inside(space: (DVec3, DVec3), p: DVec3) -> bool {
    p.cmpge(space.0).all() && p.cmple(space.1).all()
}

/// How a trace in one direction ended.
enum End {
    /// Back at its start.
    Closed,
    /// Past the region, or at the edge of a B-spline surface's domain.
    Left,
}

/// Traces from `start` along `sign` times the section's tangent, pushing the stations
/// after it onto `out`.
fn trace(
    pair: &Pair,
    start: Station,
    sign: f64,
    space: (DVec3, DVec3),
    tol: f64,
    out: &mut Vec<Station>,
) -> Result<End> {
    let diag = (space.1 - space.0).length();
    let (h_max, h_min) = (diag / 8.0, 10.0 * tol);
    let mut at = start;
    let mut t = sign * pair.tangent(&start.x)?;
    let mut h = h_max.min(diag / 64.0);
    let mut travelled = 0.0;
    loop {
        if out.len() > MAX_STATIONS {
            return Err(Error::Unsupported {
                what: "a traced surface intersection",
                why: "the trace neither closes nor leaves the region",
            });
        }
        // back at the start: the step that lands on it closes the trace
        let to_start = start.p - at.p;
        let ahead = to_start.dot(t);
        if travelled > 2.0 * h && ahead > 0.0 && to_start.length() <= 1.5 * h {
            if let Some(x) = pair.predict(&at.x, to_start) {
                if let Some(s) = pair.correct(x, at.p + ahead * t, t) {
                    if (s.p - start.p).length() <= 10.0 * tol {
                        let mut end = start;
                        // the start's parameters, unwrapped to where the trace arrived
                        for k in 0..2 {
                            let (pu, pv) = pair.s[k].periods();
                            end.x[2 * k] = nearest_turn(start.x[2 * k], s.x[2 * k], pu);
                            end.x[2 * k + 1] = nearest_turn(start.x[2 * k + 1], s.x[2 * k + 1], pv);
                        }
                        out.push(end);
                        return Ok(End::Closed);
                    }
                }
            }
        }
        let next = loop {
            if h < h_min {
                return Err(Error::Unsupported {
                    what: "a traced surface intersection",
                    why: "the trace's step fell below the tolerance (a cusp or a touch)",
                });
            }
            let step = pair
                .predict(&at.x, h * t)
                .and_then(|x| pair.correct(x, at.p + h * t, t));
            match step {
                Some(s) => {
                    let tn = pair.tangent(&s.x)?;
                    let tn = if tn.dot(t) < 0.0 { -tn } else { tn };
                    let turn = tn.dot(t).clamp(-1.0, 1.0).acos();
                    let chord = (s.p - at.p).length();
                    if turn <= 2.0 * STEP_TURN && chord <= 2.0 * h {
                        break (s, tn, turn, chord);
                    }
                    h *= 0.5;
                }
                None => {
                    // off a B-spline domain: the trace ends on the domain's edge
                    if pair
                        .predict(&at.x, h * t)
                        .and_then(|x| pair.eval(&x))
                        .is_none()
                    {
                        // (not a second station where the trace already is on it)
                        if let Some(s) = last_inside(pair, &at, t, h) {
                            if (s.p - at.p).length() > FIT_SHARE * tol {
                                out.push(s);
                            }
                        }
                        return Ok(End::Left);
                    }
                    h *= 0.5;
                }
            }
        };
        let (s, tn, turn, chord) = next;
        out.push(s);
        travelled += chord;
        if !inside(space, s.p) {
            return Ok(End::Left);
        }
        at = s;
        t = tn;
        // the next step turns the tangent by about STEP_TURN
        let curvature = turn / chord.max(h_min);
        let want = if curvature > 0.0 {
            STEP_TURN / curvature
        } else {
            h_max
        };
        h = want.clamp(h_min, h_max).min(2.0 * h);
    }
}

/// Halvings of the last step that close in on the edge of a B-spline surface's domain
/// before the end is solved onto it.
const EDGE_HALVINGS: usize = 40;

/// Where the section leaves a B-spline surface across its domain's edge, short of the
/// step `h` along `t` from `at`: the last step halved until it stays inside, then the
/// station solved onto the edge the full step crosses (the linear predictor overshoots
/// it by the section's curvature, so the halving alone stops short).
fn last_inside(pair: &Pair, at: &Station, t: DVec3, h: f64) -> Option<Station> {
    let (mut good, mut bad) = (0.0, h);
    let mut best = None;
    for _ in 0..EDGE_HALVINGS {
        let mid = 0.5 * (good + bad);
        let step = pair
            .predict(&at.x, mid * t)
            .and_then(|x| pair.correct(x, at.p + mid * t, t));
        match step {
            Some(s) => {
                good = mid;
                best = Some(s);
            }
            None => bad = mid,
        }
    }
    let crossed = pair
        .predict(&at.x, h * t)
        .and_then(|x| pair.crossed_edge(&x));
    let from = best.unwrap_or(*at);
    match crossed {
        Some((k, value)) => pair.onto_edge(from.x, k, value).or(best),
        None => best,
    }
}

/// The distance from `p` to the polyline of `stations`.
fn distance_to_trace(stations: &[Station], p: DVec3) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0);
    for w in stations.windows(2) {
        let (a, b) = (w[0].p, w[1].p);
        let ab = b - a;
        let s = ((p - a).dot(ab) / ab.length_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
        let d = (a + s * ab - p).length();
        if d < best.0 {
            best = (d, ab.length());
        }
    }
    best
}

/// Start points from a grid over surface `k`'s window: where the other surface's
/// distance changes sign between neighbouring grid points, the root along the grid
/// line (if the other surface is within `tol` there: off a B-spline surface's edge the
/// sign flips without a root), corrected onto both surfaces.
fn grid_seeds(pair: &Pair, k: usize, window: (DVec2, DVec2), tol: f64) -> Result<Vec<Station>> {
    let (surface, other) = (pair.s[k], pair.s[1 - k]);
    // `None` off a B-spline surface's domain
    let dist = |uv: DVec2| -> Result<Option<f64>> {
        match first_derivatives(surface, uv.x, uv.y) {
            Some(d) => super::implicit::distance(other, d[0]).map(|d| Some(d.0)),
            None => Ok(None),
        }
    };
    let (lo, hi) = window;
    let at = |i: usize, j: usize| {
        DVec2::new(
            crate::math::sample_param(lo.x, hi.x, i, SEED_GRID),
            crate::math::sample_param(lo.y, hi.y, j, SEED_GRID),
        )
    };
    let mut values = vec![None; (SEED_GRID + 1) * (SEED_GRID + 1)];
    for i in 0..=SEED_GRID {
        for j in 0..=SEED_GRID {
            values[i * (SEED_GRID + 1) + j] = dist(at(i, j))?;
        }
    }
    let value = |i: usize, j: usize| values[i * (SEED_GRID + 1) + j];
    let mut out = Vec::new();
    // the root along the grid line, where the distance changes sign
    let mut root = |a: DVec2, fa: f64, b: DVec2, fb: f64| -> Result<()> {
        let along = |s: f64| dist(a.lerp(b, s))?.ok_or(outside());
        let s = match bracketed_root(&along, 0.0, fa, 1.0, fb) {
            Ok(s) => s,
            // off a B-spline surface's domain: no start point there
            Err(Error::Unsupported { .. }) => return Ok(()),
            Err(e) => return Err(e),
        };
        let uv = a.lerp(b, s);
        // a sign that flips off a B-spline surface's boundary is no root
        let Some(p) = first_derivatives(surface, uv.x, uv.y).map(|d| d[0]) else {
            return Ok(());
        };
        if super::implicit::distance(other, p)?.1 > tol {
            return Ok(());
        }
        if let Some(st) = pair.station_at(p)? {
            out.push(st);
        }
        Ok(())
    };

    let mut hollows = Vec::new();
    for i in 0..=SEED_GRID {
        for j in 0..=SEED_GRID {
            let Some(f) = value(i, j) else { continue };
            let mut crossed = false;
            for (di, dj) in [(1, 0), (0, 1)] {
                let (ni, nj) = (i + di, j + dj);
                if ni > SEED_GRID || nj > SEED_GRID {
                    continue;
                }
                let Some(g) = value(ni, nj) else { continue };
                if (f < 0.0) != (g < 0.0) {
                    crossed = true;
                    root(at(i, j), f, at(ni, nj), g)?;
                }
            }
            if !crossed && hollow(&value, i, j, f) {
                hollows.push((i, j, f));
            }
        }
    }
    // a closed section inside one cell leaves no sign change on the grid, only a dip of
    // the distance toward zero: descend from each such node until the sign flips
    let step = (hi - lo) / SEED_GRID as f64;
    for (i, j, f) in hollows {
        let start = at(i, j);
        if let Some((uv, g)) = descend(&dist, start, f, step)? {
            root(start, f, uv, g)?;
        }
    }
    Ok(out)
}

/// Whether grid node `(i, j)` (distance `f`, no sign change beside it) is a strict
/// local minimum of the distance's size among its neighbours on the grid.
fn hollow(value: &impl Fn(usize, usize) -> Option<f64>, i: usize, j: usize, f: f64) -> bool {
    let mut neighbours = 0;
    for di in -1i64..=1 {
        for dj in -1i64..=1 {
            let (ni, nj) = (i as i64 + di, j as i64 + dj);
            if (di, dj) == (0, 0) || ni < 0 || nj < 0 {
                continue;
            }
            let (ni, nj) = (ni as usize, nj as usize);
            if ni > SEED_GRID || nj > SEED_GRID {
                continue;
            }
            match value(ni, nj) {
                Some(g) if g.abs() > f.abs() && (g < 0.0) == (f < 0.0) => neighbours += 1,
                _ => return false,
            }
        }
    }
    neighbours >= 3
}

/// Steps of the descent toward a hidden section from a grid node.
const DESCENT_STEPS: usize = 24;

/// Newton steps on the signed distance `dist` in the parameter plane from `start` (where
/// it is `f`), toward its zero where the linear model reaches one before the quadratic
/// model's minimum, else toward that minimum; each at most a grid cell `step`, halved
/// until the distance's size falls: the first point where the distance has the other
/// sign, and its distance, or `None` when it levels off first (the surfaces come near
/// without crossing).
fn descend(
    dist: &impl Fn(DVec2) -> Result<Option<f64>>,
    start: DVec2,
    f: f64,
    step: DVec2,
) -> Result<Option<(DVec2, f64)>> {
    // the size of the distance, on the side it starts
    let sign = f.signum();
    let g = |x: DVec2| -> Result<Option<f64>> { Ok(dist(x)?.map(|d| d * sign)) };
    let (mut x, mut d) = (start, f * sign);
    let h = step * 1e-3;
    for _ in 0..DESCENT_STEPS {
        let at = |du: f64, dv: f64| g(x + DVec2::new(du * h.x, dv * h.y));
        let (Some(u0), Some(u1), Some(v0), Some(v1), Some(a), Some(b), Some(c), Some(e)) = (
            at(-1.0, 0.0)?,
            at(1.0, 0.0)?,
            at(0.0, -1.0)?,
            at(0.0, 1.0)?,
            at(1.0, 1.0)?,
            at(-1.0, -1.0)?,
            at(1.0, -1.0)?,
            at(-1.0, 1.0)?,
        ) else {
            return Ok(None);
        };
        let grad = DVec2::new((u1 - u0) / (2.0 * h.x), (v1 - v0) / (2.0 * h.y));
        let (huu, hvv) = (
            (u1 - 2.0 * d + u0) / (h.x * h.x),
            (v1 - 2.0 * d + v0) / (h.y * h.y),
        );
        let huv = (a + b - c - e) / (4.0 * h.x * h.y);
        if !grad.is_finite() || grad.length_squared() == 0.0 {
            return Ok(None);
        }
        let to_zero = -grad * (d / grad.length_squared());
        let det = huu * hvv - huv * huv;
        let delta = if huu > 0.0 && det > 0.0 {
            let to_min =
                -DVec2::new(hvv * grad.x - huv * grad.y, huu * grad.y - huv * grad.x) / det;
            if to_zero.length_squared() < to_min.length_squared() {
                to_zero
            } else {
                to_min
            }
        } else {
            -grad.normalize() * step.min_element()
        };
        let limit = (delta.x.abs() / step.x).max(delta.y.abs() / step.y);
        let mut delta = if limit > 1.0 { delta / limit } else { delta };
        let mut moved = false;
        for _ in 0..4 {
            let next = x + delta;
            let Some(e) = g(next)? else {
                return Ok(None);
            };
            if e < 0.0 {
                return Ok(Some((next, e * sign)));
            }
            if e < d {
                (x, d, moved) = (next, e, true);
                break;
            }
            delta *= 0.5;
        }
        if !moved {
            return Ok(None);
        }
    }
    Ok(None)
}

/// Traces the sections of `a` and `b` in `region` to within `tolerance`: every branch
/// through one of `seeds` (points on both surfaces, tried first and in order, so a
/// closed section starts at the first of them it holds) or found by the grid search.
pub fn march_surfaces(
    a: &SurfaceGeom,
    b: &SurfaceGeom,
    region: &MarchRegion,
    seeds: &[DVec3],
    tolerance: Tolerance,
) -> Result<Vec<SectionCurve>> {
    let tol = tolerance.get();
    let (lo, hi) = region.space;
    let scale = 1.0 + lo.abs().max(hi.abs()).max_element();
    let pair = Pair { s: [a, b], scale };
    let mut starts = Vec::new();
    for &p in seeds {
        if let Some(s) = pair.station_at(p)? {
            starts.push(s);
        }
    }
    // the grid on each surface whose partner has a closed-form distance (cheaper to
    // evaluate than a B-spline surface's nearest point), else on the first: on both
    // where both have one, so a small closed section the coarser grid steps over is
    // found on the finer, whichever surface comes first
    let closed = |k: usize| super::signed_distance(pair.s[1 - k], DVec3::ZERO).is_some();
    let grids: &[usize] = match (closed(0), closed(1)) {
        (true, true) => &[0, 1],
        (false, true) => &[1],
        _ => &[0],
    };
    for &k in grids {
        starts.extend(grid_seeds(&pair, k, region.windows[k], tol)?);
    }
    let mut traces: Vec<Vec<Station>> = Vec::new();
    for s in starts {
        if !inside(region.space, s.p) {
            continue;
        }
        let known = traces.iter().any(|t| {
            let (d, seg) = distance_to_trace(t, s.p);
            d <= 0.5 * STEP_TURN * seg + 10.0 * tol
        });
        if known {
            continue;
        }
        let mut forward = vec![s];
        // an open trace runs both ways from its start
        if let End::Left = trace(&pair, s, 1.0, region.space, tol, &mut forward)? {
            let mut backward = Vec::new();
            trace(&pair, s, -1.0, region.space, tol, &mut backward)?;
            backward.reverse();
            backward.extend(forward);
            forward = backward;
        }
        if forward.len() >= 2 {
            traces.push(forward);
        }
    }
    let mut out = Vec::new();
    for stations in traces {
        if let Some((line, error)) = straight_trace(&pair, &stations, tol) {
            // exact as a line: its pcurves are fitted where it is used
            out.push(SectionCurve {
                curve: CurveGeom::Line(line),
                tangent: false,
                error,
                pcurves: None,
            });
            continue;
        }
        let f = fit(&pair, stations, tol)?;
        let [pa, pb] = f.pcurves;
        out.push(SectionCurve {
            curve: CurveGeom::Nurbs(f.curve),
            tangent: false,
            error: f.error,
            pcurves: Some([Pcurve::Nurbs(pa), Pcurve::Nurbs(pb)]),
        });
    }
    Ok(out)
}

/// The line through an open trace's ends, if its stations and the true section halfway
/// between each two lie on it within [`FIT_SHARE`] of the tolerance (an extruded or
/// ruled surface meets a plane along its rulings): the line, from the first station,
/// and the largest distance measured.
fn straight_trace(
    pair: &Pair,
    stations: &[Station],
    tol: f64,
) -> Option<(crate::geometry::Line, f64)> {
    let (first, last) = (stations.first()?, stations.last()?);
    let line = crate::geometry::Line::new(first.p, last.p - first.p).ok()?;
    let off = |p: DVec3| (line.point(line.parameter(p)) - p).length();
    let target = FIT_SHARE * tol;
    let mut worst: f64 = 0.0;
    for (k, st) in stations.iter().enumerate() {
        worst = worst.max(off(st.p));
        if let Some(next) = stations.get(k + 1) {
            let guess: [f64; 4] = std::array::from_fn(|i| 0.5 * (st.x[i] + next.x[i]));
            let mid = 0.5 * (st.p + next.p);
            let truth = pair.correct(guess, mid, line.direction())?;
            worst = worst.max(off(truth.p));
        }
        if worst > target {
            return None;
        }
    }
    Some((line, worst))
}

/// A fitted section: the curve in space, its pcurves on the two surfaces, and the
/// largest distance measured from any of them to the true section.
struct Fitted {
    curve: NurbsCurve3,
    pcurves: [NurbsCurve2; 2],
    error: f64,
}

/// The degree-5 splines through the stations (in space, and in each surface's
/// parameters) on one parametrization by chord length, with more stations put in
/// where they stray from the true section, until within [`FIT_SHARE`] of the
/// tolerance at the middle of every span.
fn fit(pair: &Pair, mut stations: Vec<Station>, tol: f64) -> Result<Fitted> {
    let target = FIT_SHARE * tol;
    let unsupported = |why| Error::Unsupported {
        what: "a traced surface intersection",
        why,
    };
    loop {
        let mut params = Vec::with_capacity(stations.len());
        let mut s = 0.0;
        for (k, st) in stations.iter().enumerate() {
            if k > 0 {
                s += (st.p - stations[k - 1].p).length();
            }
            params.push(s);
        }
        let degree = FIT_DEGREE.min(stations.len() - 1);
        let knots = averaged_knots(&params, degree)?;
        let spline = |data: Vec<DVec3>| -> Result<NurbsCurve3> {
            let mut cps = interpolate_points(&data, &params, &knots)?;
            // a closed trace closes exactly (the solve may leave its end an ulp off)
            if data.first() == data.last() {
                let n = cps.len();
                cps[n - 1] = cps[0];
            }
            NurbsCurve3::new(degree, knots.as_slice().to_vec(), cps, None)
        };
        let uv_spline = |k: usize| -> Result<NurbsCurve2> {
            let data: Vec<DVec2> = stations
                .iter()
                .map(|s| DVec2::new(s.x[2 * k], s.x[2 * k + 1]))
                .collect();
            let cps = interpolate_points(&data, &params, &knots)?;
            NurbsCurve2::new(degree, knots.as_slice().to_vec(), cps, None)
        };
        let curve = spline(stations.iter().map(|s| s.p).collect())?;
        let pcurves = [uv_spline(0)?, uv_spline(1)?];
        // the true section at the middle of each span, and the splines' distances to it
        let mut worst: f64 = 0.0;
        let mut refined = Vec::with_capacity(2 * stations.len());
        for k in 0..stations.len() {
            refined.push(stations[k]);
            let Some(next) = stations.get(k + 1) else {
                break;
            };
            let m = 0.5 * (params[k] + params[k + 1]);
            let d = curve.derivatives(m, 1)?;
            let (q, dq) = (d[0], d[1]);
            let guess: [f64; 4] = std::array::from_fn(|i| 0.5 * (stations[k].x[i] + next.x[i]));
            let truth = pair
                .correct(guess, q, dq.normalize_or_zero())
                .ok_or(unsupported(
                    "a point of the fitted section does not correct onto both surfaces",
                ))?;
            let mut e = (truth.p - q).length();
            for (j, pc) in pcurves.iter().enumerate() {
                let uv = pc.point(m)?;
                let on = first_derivatives(pair.s[j], uv.x, uv.y)
                    .ok_or(unsupported("a fitted pcurve leaves its B-spline surface"))?[0];
                e = e.max((on - truth.p).length());
            }
            worst = worst.max(e);
            if e > target {
                refined.push(truth);
            }
        }
        if worst <= target {
            return Ok(Fitted {
                curve,
                pcurves,
                error: worst,
            });
        }
        if refined.len() > MAX_FIT_POINTS {
            return Err(unsupported(
                "no B-spline of a few thousand points fits the section within the tolerance",
            ));
        }
        stations = refined;
    }
}
