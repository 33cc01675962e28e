//! Integrals over trimmed faces without meshing, by Green's theorem in the parameter
//! plane: `∫∫_D f du dv = ∮_∂D F dv` with `F(u, v) = ∫_{u0}^{u} f(s, v) ds`. The
//! boundary integral runs along each pcurve, cut at its knots and wherever it crosses a
//! knot line of the surface, so on every piece the integrand is smooth; the inner
//! integral is cut at the surface's u knots. Nothing depends on the shape of the loops
//! (how often they turn back in u, how close to a line of constant u they run), only on
//! their being closed, which trim validation guarantees up to a small gap that is closed
//! here by a straight segment.

use super::ids::{FaceId, ShellId};
use super::model::Model;
use super::trim::PcurveUse;
use crate::geometry::Pcurve;
use crate::geometry::SurfaceGeom;
use crate::math::{gauss_legendre, DVec2, DVec3};
use crate::{Error, Result};

/// Gauss points per interval, in both integrals.
const ORDER: usize = 16;
/// Samples per knot span of a pcurve when looking for its crossings of surface knots.
const SCAN: usize = 16;

/// Agreement, relative to the integral of the absolute value, at which an interval's
/// Gauss sum is taken as converged (the whole interval against its two halves).
const CONVERGED: f64 = 1e-13;
/// How many times an interval may be halved.
const MAX_HALVINGS: usize = 8;
/// Surface evaluations one face's integral may take (a few seconds' work): a face the
/// adaptive rule cannot settle is an error, never a computation without end.
const MAX_EVALUATIONS: usize = 20_000_000;

/// A Gauss-Legendre rule on [-1, 1], applied adaptively.
struct Rule<'a> {
    x: &'a [f64],
    w: &'a [f64],
    /// An absolute error below which any interval is converged.
    floor: f64,
}

impl Rule<'_> {
    /// The sum and the sum of absolute values (the scale convergence is judged on).
    fn on(&self, a: f64, b: f64, f: &mut impl FnMut(f64) -> Result<f64>) -> Result<(f64, f64)> {
        let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
        let (mut s, mut abs) = (0.0, 0.0);
        for (xi, wi) in self.x.iter().zip(self.w) {
            let y = wi * f(m + h * xi)?;
            s += y;
            abs += y.abs();
        }
        Ok((s * h, abs * h.abs()))
    }

    /// `∫ f` over `[a, b]`, halving the interval until the whole and the halves agree.
    fn adaptive(&self, a: f64, b: f64, f: &mut impl FnMut(f64) -> Result<f64>) -> Result<f64> {
        let (whole, _) = self.on(a, b, f)?;
        self.refine(a, b, whole, 0, f)
    }

    /// [`Rule::adaptive`] given the interval's sum already (each half's sum is its
    /// child's whole, computed once).
    fn refine(
        &self,
        a: f64,
        b: f64,
        whole: f64,
        depth: usize,
        f: &mut impl FnMut(f64) -> Result<f64>,
    ) -> Result<f64> {
        let m = 0.5 * (a + b);
        let ((l, la), (r, ra)) = (self.on(a, m, f)?, self.on(m, b, f)?);
        let halves = l + r;
        if depth >= MAX_HALVINGS
            || (whole - halves).abs() <= (CONVERGED * (la + ra)).max(self.floor)
        {
            return Ok(halves);
        }
        Ok(self.refine(a, m, l, depth + 1, f)? + self.refine(m, b, r, depth + 1, f)?)
    }
}

/// Where `g` changes sign in `(a, b)`, by bisection.
fn bisect_root(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ga = g(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m == a || m == b {
            break;
        }
        if (g(m) < 0.0) == (ga < 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// The parameters of `[a, b]` (one knot span of a pcurve) where it crosses a knot line
/// of the surface, `u = k` for `k` in `uknots` or `v = k` in `vknots`, found as sign
/// changes on a scan: across those the boundary integrand is only piecewise smooth.
fn knot_crossings(
    point: &impl Fn(f64) -> DVec2,
    (a, b): (f64, f64),
    uknots: &[f64],
    vknots: &[f64],
    out: &mut Vec<f64>,
) {
    if uknots.is_empty() && vknots.is_empty() {
        return;
    }
    let mut prev = (a, point(a));
    for k in 1..=SCAN {
        let t = crate::math::sample_param(a, b, k, SCAN);
        let p = point(t);
        for (knots, coord) in [(uknots, 0), (vknots, 1)] {
            for &knot in knots {
                let (g0, g1) = (prev.1[coord] - knot, p[coord] - knot);
                if g0 != 0.0 && g1 != 0.0 && (g0 < 0.0) != (g1 < 0.0) {
                    out.push(bisect_root(|s| point(s)[coord] - knot, prev.0, t));
                }
            }
        }
        prev = (t, p);
    }
}

/// A piece of a face's boundary in its parameter plane.
enum BoundaryPiece<'a> {
    /// A pcurve over `t`, run forwards (`sign` 1) or backwards (-1).
    Pcurve {
        curve: &'a Pcurve,
        t: (f64, f64),
        sign: f64,
    },
    /// A straight segment, over [0, 1].
    Segment(DVec2, DVec2),
}

impl BoundaryPiece<'_> {
    fn range(&self) -> (f64, f64) {
        match self {
            BoundaryPiece::Pcurve { t, .. } => *t,
            BoundaryPiece::Segment(..) => (0.0, 1.0),
        }
    }
}

/// Where the inner integral is cut, whatever its ends: the surface's knots and the
/// middles of its knot spans, multiples of an eighth of a turn where u is an angle, or
/// nowhere (a plane, whose integrands are polynomials in u of low degree).
enum InnerCuts {
    Knots(Vec<f64>),
    Angle,
    None,
}

/// `∫∫ f(S, S_u, S_v) du dv` over the face's trimmed domain.
fn face_integral(
    model: &Model,
    face: FaceId,
    f: impl Fn(DVec3, DVec3, DVec3) -> f64,
) -> Result<f64> {
    let fc = model.face(face)?;
    let surface: &SurfaceGeom = model.surface(fc.surface)?;
    let mut loops: Vec<Vec<PcurveUse>> = Vec::new();
    for &l in std::iter::once(&fc.outer).chain(&fc.holes) {
        loops.push(model.traversals_of(l)?);
    }
    let (uknots, vknots) = match surface {
        SurfaceGeom::Nurbs(n) => (
            n.knots_u().interior_breakpoints(),
            n.knots_v().interior_breakpoints(),
        ),
        _ => (Vec::new(), Vec::new()),
    };
    // the inner integrals start from the middle of the loops' u range, so that F stays
    // as small as the face allows and the boundary integral cancels little
    let (umin, umax) = loops
        .iter()
        .flatten()
        .flat_map(|t| [t.start().x, t.end().x])
        .filter(|u| u.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), u| {
            (a.min(u), b.max(u))
        });
    if umin > umax {
        return Ok(0.0);
    }
    let u0 = 0.5 * (umin + umax);
    // analytic surfaces evaluate anywhere (loops on periodic ones may run past the
    // first period); a NURBS surface only on its domain, up to rounding
    let bounded = matches!(surface, SurfaceGeom::Nurbs(_));
    let ((du0, du1), (dv0, dv1)) = surface.domain();
    let slack = model.uv_gap(surface);
    let inner_cuts = match surface {
        SurfaceGeom::Nurbs(n) => {
            let mut k = n.knots_u().interior_breakpoints();
            let mut ends = vec![du0];
            ends.extend(k.iter().copied());
            ends.push(du1);
            k.extend(ends.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            k.sort_by(f64::total_cmp);
            InnerCuts::Knots(k)
        }
        SurfaceGeom::Plane(_) => InnerCuts::None,
        _ => InnerCuts::Angle,
    };
    let (x, w) = gauss_legendre(ORDER);
    let rule = Rule {
        x: &x,
        w: &w,
        floor: 0.0,
    };
    let evaluations = std::cell::Cell::new(0usize);
    let integrand = |u: f64, v: f64| -> Result<f64> {
        evaluations.set(evaluations.get() + 1);
        if evaluations.get() > MAX_EVALUATIONS {
            return Err(Error::BudgetExceeded {
                what: "a face's integral",
                budget: MAX_EVALUATIONS,
            });
        }
        let d = surface.derivatives1_clamped(u, v);
        Ok(f(d[0][0], d[1][0], d[0][1]))
    };
    // F(u, v): the integral from u0 along the line of constant v, by a fixed rule on
    // fixed pieces (halves of the surface's knot spans, eighths of a turn of an
    // angle), so that F is a smooth function of u and v and the boundary integral
    // converges like the integral of a smooth function
    let inner = |u: f64, v: f64| -> Result<f64> {
        for (value, start, end) in [(u, du0, du1), (v, dv0, dv1)] {
            if bounded && !(value >= start - slack && value <= end + slack) {
                return Err(Error::ParameterOutOfDomain { value, start, end });
            }
        }
        let (lo, hi, sign) = if u >= u0 { (u0, u, 1.0) } else { (u, u0, -1.0) };
        let mut cuts = vec![lo];
        match &inner_cuts {
            InnerCuts::Knots(k) => cuts.extend(k.iter().copied().filter(|&k| k > lo && k < hi)),
            InnerCuts::Angle => {
                let step = std::f64::consts::FRAC_PI_4;
                let first = (lo / step).floor() as i64 + 1;
                let last = (hi / step).ceil() as i64 - 1;
                cuts.extend(
                    (first..=last)
                        .map(|k| k as f64 * step)
                        .filter(|&k| k > lo && k < hi),
                );
            }
            InnerCuts::None => {}
        }
        cuts.push(hi);
        let mut sum = 0.0;
        for c in cuts.windows(2) {
            sum += rule.on(c[0], c[1], &mut |s| integrand(s, v))?.0;
        }
        Ok(sign * sum)
    };
    // the boundary, as pieces on which the integrand is smooth: spans of pcurves
    // between their knots and crossings of the surface's knot lines, and the straight
    // segments that close the gaps between consecutive uses (within the loop's
    // closing tolerance)
    let mut pieces: Vec<BoundaryPiece> = Vec::new();
    for traversals in &loops {
        for (i, t) in traversals.iter().enumerate() {
            let c = t.curve;
            let (a, b) = t.range;
            let point = |s: f64| c.point(s).unwrap_or(DVec2::NAN);
            let mut cuts = vec![a];
            cuts.extend(c.breakpoints().into_iter().filter(|&k| k > a && k < b));
            cuts.push(b);
            let mut ts = vec![a];
            for span in cuts.windows(2) {
                knot_crossings(&point, (span[0], span[1]), &uknots, &vknots, &mut ts);
                ts.push(span[1]);
            }
            ts.sort_by(f64::total_cmp);
            ts.dedup();
            let sign = if t.reversed { -1.0 } else { 1.0 };
            pieces.extend(ts.windows(2).map(|w| BoundaryPiece::Pcurve {
                curve: c,
                t: (w[0], w[1]),
                sign,
            }));
            let (end, next) = (t.end(), traversals[(i + 1) % traversals.len()].start());
            if end != next && end.is_finite() && next.is_finite() {
                pieces.push(BoundaryPiece::Segment(end, next));
            }
        }
    }
    let integrand_along = |piece: &BoundaryPiece, s: f64| -> Result<f64> {
        match *piece {
            BoundaryPiece::Pcurve { curve, sign, .. } => {
                let d = curve.derivatives(s, 1)?;
                Ok(sign * inner(d[0].x, d[0].y)? * d[1].y)
            }
            BoundaryPiece::Segment(from, to) => {
                let q = from.lerp(to, s);
                Ok(inner(q.x, q.y)? * (to.y - from.y))
            }
        }
    };
    // one pass of the plain rule gives the scale below which a piece's error is
    // rounding: a piece along which v hardly changes (a pcurve at constant v, fitted
    // to rounding) contributes noise the adaptive rule must not chase
    let mut scale = 0.0;
    for piece in &pieces {
        let (a, b) = piece.range();
        scale += rule.on(a, b, &mut |s| integrand_along(piece, s))?.1;
    }
    let rule = Rule {
        floor: CONVERGED * scale,
        ..rule
    };
    let mut total = 0.0;
    for piece in &pieces {
        let (a, b) = piece.range();
        total += rule.adaptive(a, b, &mut |s| integrand_along(piece, s))?;
    }
    Ok(total)
}

/// The area of a face, by quadrature over its trimmed parameter domain.
pub fn face_area(model: &Model, face: FaceId) -> Result<f64> {
    face_integral(model, face, |_, su, sv| su.cross(sv).length())
}

/// The face's divergence-theorem volume term `(1/3) ∫∫ (S - about) . n dA` with the
/// face's orientation (its normal `S_u x S_v`, negated for a reversed face): summed
/// over a closed shell, its volume, for any point `about`.
pub fn face_volume_term(model: &Model, face: FaceId, about: DVec3) -> Result<f64> {
    let sign = if model.face(face)?.reversed {
        -1.0
    } else {
        1.0
    };
    Ok(sign * face_integral(model, face, |p, su, sv| (p - about).dot(su.cross(sv)) / 3.0)?)
}

/// The face's divergence-theorem first-moment terms `∫∫ (x² n_x, y² n_y, z² n_z) / 2
/// dA` in coordinates relative to `about` (oriented like
/// [`face_volume_term`]): summed over a closed shell they are
/// `∫ (x, y, z) - about dV`.
pub fn face_moment_term(model: &Model, face: FaceId, about: DVec3) -> Result<DVec3> {
    let sign = if model.face(face)?.reversed {
        -1.0
    } else {
        1.0
    };
    let term = |k: usize| {
        face_integral(model, face, move |p, su, sv| {
            let x = p[k] - about[k];
            0.5 * x * x * su.cross(sv)[k]
        })
    };
    Ok(DVec3::new(term(0)?, term(1)?, term(2)?) * sign)
}

/// The volume enclosed by a closed shell (divergence theorem over its faces, about
/// [`shell_reference_point`]).
pub fn shell_volume(model: &Model, shell: ShellId) -> Result<f64> {
    let about = shell_reference_point(model, shell)?;
    let mut v = 0.0;
    for &f in &model.shell(shell)?.faces {
        v += face_volume_term(model, f, about)?;
    }
    Ok(v)
}

/// The centroid of the volume a closed shell encloses (divergence theorem).
pub fn shell_centroid(model: &Model, shell: ShellId) -> Result<DVec3> {
    let about = shell_reference_point(model, shell)?;
    let (mut m, mut v) = (DVec3::ZERO, 0.0);
    for &f in &model.shell(shell)?.faces {
        m += face_moment_term(model, f, about)?;
        v += face_volume_term(model, f, about)?;
    }
    if v == 0.0 || !v.is_finite() {
        return Err(crate::Error::Degenerate {
            what: "shell",
            why: "it encloses no volume",
        });
    }
    Ok(about + m / v)
}

/// The point the volume integrals of a shell are taken about: the mean of its edge
/// uses' end vertices (each vertex as often as a loop's edge use ends at it, as OCCT
/// weighs them). On a shell whose faces meet exactly any point gives the same volume;
/// where they meet only within the tolerance, the gaps make the divergence integral
/// depend on the point, and a point inside the body keeps that term small, the same
/// wherever the body is placed, and equal to OCCT's convention.
pub fn shell_reference_point(model: &Model, shell: ShellId) -> Result<DVec3> {
    let (mut sum, mut n) = (DVec3::ZERO, 0usize);
    for &f in &model.shell(shell)?.faces {
        let face = model.face(f)?;
        for &l in std::iter::once(&face.outer).chain(&face.holes) {
            for c in &model.loop_(l)?.coedges {
                let e = model.edge(c.edge)?;
                sum += model.vertex(e.start)?.point + model.vertex(e.end)?.point;
                n += 2;
            }
        }
    }
    Ok(if n == 0 { sum } else { sum / n as f64 })
}

/// The total area of a shell's faces.
pub fn shell_area(model: &Model, shell: ShellId) -> Result<f64> {
    let mut a = 0.0;
    for &f in &model.shell(shell)?.faces {
        a += face_area(model, f)?;
    }
    Ok(a)
}
