//! Edge discretization: each edge is cut once into chords within the chordal and angular
//! tolerances, and every face that uses the edge takes exactly these points, so meshes of
//! neighbouring faces share their boundary vertices bit for bit.

use super::{MeshOptions, MAX_FACE_POINTS, REFINE_SHARE};
use crate::geometry::{CurveGeom, SurfaceGeom};
use crate::math::{DVec2, DVec3};
use crate::topology::check;
use crate::topology::{EdgeId, Model};
use crate::Result;
use smallvec::SmallVec;

/// Per face using an edge: two on a manifold edge, kept inline.
type PerUse<T> = SmallVec<[T; 2]>;

/// A face's view of an edge: its surface and the edge's pcurve on it.
pub(super) type EdgeUse<'a> = (&'a SurfaceGeom, &'a crate::geometry::Pcurve);

/// The pcurve's point at `t` (clamped to its domain).
fn use_uv((_, c): EdgeUse, t: f64) -> Option<DVec2> {
    let (a, b) = c.domain();
    c.point(t.clamp(a, b)).ok()
}

/// The unit surface normal at `uv` (unoriented; `None` at a pole).
fn surface_normal(s: &SurfaceGeom, uv: DVec2) -> Option<DVec3> {
    let d = s.derivatives1_clamped(uv.x, uv.y);
    d[1][0].cross(d[0][1]).try_normalize()
}

/// The unit surface normal along the pcurve at `t` (unoriented; `None` at a pole).
fn use_normal(u: EdgeUse, t: f64) -> Option<DVec3> {
    surface_normal(u.0, use_uv(u, t)?)
}

/// What a chord end knows: parameter, point, tangent, and per face the normal and the
/// pcurve's point.
#[derive(Debug, Clone)]
struct End {
    t: f64,
    p: DVec3,
    tangent: DVec3,
    normals: PerUse<Option<DVec3>>,
    uvs: PerUse<Option<DVec2>>,
}

/// Whether a face's straight chord in uv between the ends maps, at its middle, farther
/// than `tol` from the chord in space. Each face triangulates its boundary's uv chords,
/// and where they bend away from the space chords (a pcurve far from a pole, running
/// across the meridians near it), a point the face places just inside its uv chord can
/// lie outside the space chord, folding the triangle on it.
fn uv_chord_bends(uses: &[EdgeUse], a: &End, b: &End, tol: f64) -> bool {
    uses.iter()
        .zip(a.uvs.iter().zip(&b.uvs))
        // a straight pcurve's uv chord lies on it: its image is the edge, which the
        // chord's distance bounds already
        .filter(|((_, c), _)| c.as_line().is_none())
        .any(|(&(s, _), (x, y))| match (x, y) {
            (Some(x), Some(y)) => {
                let mid = 0.5 * (*x + *y);
                let p = s.derivatives1_clamped(mid.x, mid.y)[0][0];
                chord_distance(p, a.p, b.p) > tol
            }
            _ => false,
        })
}

/// Whether the surface normal of one of the edge's faces turns by more than the angle
/// whose cosine is `cos_max` between two chord ends: chords must keep within the angular
/// tolerance too, or the triangles on them could never meet it.
fn normals_turn(a: &End, b: &End, cos_max: f64) -> bool {
    a.normals
        .iter()
        .zip(&b.normals)
        .any(|(x, y)| matches!((x, y), (Some(x), Some(y)) if x.dot(*y) < cos_max))
}

fn end_at(curve: &CurveGeom, uses: &[EdgeUse], t: f64, p: Option<DVec3>) -> Result<End> {
    let d = curve.derivatives2(t)?;
    let uvs: PerUse<Option<DVec2>> = uses.iter().map(|&u| use_uv(u, t)).collect();
    Ok(End {
        t,
        p: p.unwrap_or(d[0]),
        tangent: d[1],
        normals: uses
            .iter()
            .zip(&uvs)
            .map(|(&(s, _), uv)| surface_normal(s, (*uv)?))
            .collect(),
        uvs,
    })
}

/// Density samples per piece of the curve (between knots, or the whole range).
const DENSITY_SAMPLES: usize = 16;
/// Density samples on an edge of uniform density: a quarter turn at most per sample, so
/// the angle between sampled normals is the angle turned.
const UNIFORM_SAMPLES: usize = 4;

/// Whether the sample density and the turning of the faces' normals are the same all
/// along the edge: a line or a circle (or an isoparametric line of an analytic surface),
/// every face that turns along it analytic with the edge's pcurve an isoparametric line
/// on which the normal is defined throughout (a sphere's meridian reaches a pole and a
/// cone's ruling its apex, where it is not: the samples there count no turn, and the
/// normal flips across it).
fn uniform(curve: &CurveGeom, uses: &[EdgeUse]) -> bool {
    let even_on = |s: &SurfaceGeom, c: &crate::geometry::Pcurve| {
        c.as_line().is_some_and(|(o, d)| {
            let meridian = matches!(s, SurfaceGeom::Sphere(_) | SurfaceGeom::Cone(_)) && d.y != 0.0;
            !meridian && s.iso_curve(o, d).is_some()
        })
    };
    let even = match curve {
        CurveGeom::Line(_) => true,
        CurveGeom::Ellipse(e) => e.radii().0 == e.radii().1,
        CurveGeom::OnSurface(c) => even_on(&c.surface, &c.pcurve),
        CurveGeom::Nurbs(_) => false,
    };
    even && uses.iter().all(|&(s, c)| even_on(s, c))
}

/// How often a chord may still be halved when its measured deviation is too large.
const MAX_SPLIT_DEPTH: usize = 24;
/// The points an edge's chord halving may add: this many per chord it starts from, and
/// this many per tolerance of the chords' length (a curve wandering between its samples
/// is longer than its chords, by as much as the budget lets it be found).
const EDGE_POINTS_PER_CHORD: f64 = 16.0;
const EDGE_POINTS_PER_TOLERANCE: f64 = 4.0;

/// Where chord halving puts the points it keeps, and how many more it may add.
struct Refine<'a> {
    budget: usize,
    t: &'a mut Vec<f64>,
    p: &'a mut Vec<DVec3>,
}

/// The discretization of one edge: increasing parameters over the edge's range and the
/// points there (the ends are the edge's vertices, exactly).
#[derive(Debug, Clone)]
pub(super) struct EdgeSamples {
    pub params: Vec<f64>,
    pub points: Vec<DVec3>,
    /// A pole: the edge is one point; faces spread its samples along their pcurves.
    pub degenerate: bool,
}

impl EdgeSamples {
    /// The indices of the samples a loop takes from this edge, in the loop's direction:
    /// all but the last it reaches, where the next edge use starts.
    pub fn use_order(&self, reversed: bool) -> impl Iterator<Item = usize> {
        let n = self.params.len();
        (0..n - 1).map(move |k| if reversed { n - 1 - k } else { k })
    }
}

fn breakpoints(curve: &CurveGeom, (a, b): (f64, f64)) -> Vec<f64> {
    let mut cuts = vec![a];
    if let CurveGeom::Nurbs(c) = curve {
        cuts.extend(
            c.knots()
                .interior_breakpoints()
                .into_iter()
                .filter(|&k| k > a && k < b),
        );
    }
    cuts.push(b);
    cuts
}

/// Samples needed per unit parameter at `t`: chords of length `sqrt(8 tol / kappa)` keep
/// the sagitta within `tol`, and turning by at most `angle` per chord.
fn density(curve: &CurveGeom, t: f64, o: &MeshOptions) -> Result<f64> {
    let d = curve.derivatives2(t)?;
    let speed = d[1].length();
    if speed <= f64::MIN_POSITIVE {
        return Ok(0.0);
    }
    let kappa = d[1].cross(d[2]).length() / (speed * speed * speed);
    let tol = o.tolerance.get() * REFINE_SHARE;
    Ok(speed * (kappa / (8.0 * tol)).sqrt().max(kappa / o.angle))
}

fn chord_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let l2 = ab.length_squared();
    let s = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * s)).length()
}

/// Whether directions `a` and `b` are further apart than the angle whose cosine is
/// `cos_max` (a zero vector has no direction, and turns by nothing).
fn turns_beyond(a: DVec3, b: DVec3, cos_max: f64) -> bool {
    let (la, lb) = (a.length(), b.length());
    if la <= f64::MIN_POSITIVE || lb <= f64::MIN_POSITIVE {
        return false;
    }
    a.dot(b) / (la * lb) < cos_max
}

pub(super) fn discretize_edge(
    model: &Model,
    id: EdgeId,
    uses: &[EdgeUse],
    o: &MeshOptions,
) -> Result<EdgeSamples> {
    let e = model.edge(id)?;
    let curve = model.curve(e.curve)?;
    // a plane's normal does not turn
    let curved: PerUse<EdgeUse> = uses
        .iter()
        .copied()
        .filter(|(s, _)| !matches!(s, SurfaceGeom::Plane(_)))
        .collect();
    let uses = &curved[..];
    let (a, b) = e.range;
    let (pa, pb) = (model.vertex(e.start)?.point, model.vertex(e.end)?.point);
    if check::is_degenerate(model, id)? {
        return Ok(EdgeSamples {
            params: vec![a, b],
            points: vec![pa, pb],
            degenerate: true,
        });
    }
    // a straight edge between planes is its one chord
    if matches!(curve, CurveGeom::Line(_)) && uses.is_empty() && e.start != e.end {
        return Ok(EdgeSamples {
            params: vec![a, b],
            points: vec![pa, pb],
            degenerate: false,
        });
    }
    // cumulative sample count along the edge, then equal shares of it
    let cuts = breakpoints(curve, (a, b));
    let even = uniform(curve, uses);
    let per_piece = if even {
        UNIFORM_SAMPLES
    } else {
        DENSITY_SAMPLES
    };
    let samples = (cuts.len() - 1) * per_piece + 1;
    let mut ts = Vec::with_capacity(samples);
    ts.push(a);
    let mut cum = Vec::with_capacity(samples);
    cum.push(0.0);
    let mut prev = density(curve, a, o)?;
    let mut prev_normals: PerUse<Option<DVec3>> = uses.iter().map(|&u| use_normal(u, a)).collect();
    for w in cuts.windows(2) {
        for k in 1..=per_piece {
            let t = w[0] + (w[1] - w[0]) * k as f64 / per_piece as f64;
            let d = density(curve, t, o)?;
            let last = *cum.last().unwrap_or(&0.0);
            let t_prev = ts[ts.len() - 1];
            let along = 0.5 * (prev + d) * (t - t_prev);
            let normals: PerUse<Option<DVec3>> = uses.iter().map(|&u| use_normal(u, t)).collect();
            let turn = prev_normals
                .iter()
                .zip(&normals)
                .map(|(x, y)| match (x, y) {
                    (Some(x), Some(y)) => x.dot(*y).clamp(-1.0, 1.0).acos(),
                    _ => 0.0,
                })
                .fold(0.0, f64::max)
                / o.angle;
            cum.push(last + along.max(turn));
            ts.push(t);
            prev = d;
            prev_normals = normals;
        }
    }
    let total = *cum.last().unwrap_or(&0.0);
    let min_segments = if e.start == e.end { 3 } else { 1 };
    if total.is_nan() || total > MAX_FACE_POINTS as f64 {
        return Err(crate::Error::TooLarge {
            what: "chords of one edge's mesh",
            count: if total.is_finite() {
                total as usize
            } else {
                usize::MAX
            },
            max: MAX_FACE_POINTS,
        });
    }
    let n = (total.ceil() as usize).max(min_segments);
    let mut params = Vec::with_capacity(n + 1);
    params.push(a);
    let mut k = 0;
    for j in 1..n {
        let target = total * j as f64 / n as f64;
        if total > 0.0 {
            while k + 1 < cum.len() - 1 && cum[k + 1] < target {
                k += 1;
            }
            let span = cum[k + 1] - cum[k];
            let f = if span > 0.0 {
                (target - cum[k]) / span
            } else {
                0.0
            };
            params.push(ts[k] + (ts[k + 1] - ts[k]) * f);
        } else {
            params.push(crate::math::sample_param(a, b, j, n));
        }
    }
    params.push(b);
    if even {
        if let Some(points) = even_chords(curve, uses, &params, (pa, pb), o)? {
            return Ok(EdgeSamples {
                params,
                points,
                degenerate: false,
            });
        }
    }
    // measure every chord; halve the ones that are still too far from the curve,
    // within a budget of points from the chords' count and their length in
    // tolerances
    let mut out_t = Vec::with_capacity(2 * params.len());
    out_t.push(params[0]);
    let mut out_p = Vec::with_capacity(2 * params.len());
    out_p.push(pa);
    let last = params.len() - 1;
    let mut ends = Vec::with_capacity(last + 1);
    ends.push(end_at(curve, uses, params[0], Some(pa))?);
    for i in 1..=last {
        let fixed = if i == last { Some(pb) } else { None };
        ends.push(end_at(curve, uses, params[i], fixed)?);
    }
    let length: f64 = ends.windows(2).map(|w| (w[1].p - w[0].p).length()).sum();
    let mut budget = 0;
    if length.is_finite() {
        budget = (EDGE_POINTS_PER_CHORD * last as f64
            + EDGE_POINTS_PER_TOLERANCE * length / o.tolerance.get())
        .min(MAX_FACE_POINTS as f64) as usize;
    }
    let mut refine = Refine {
        budget,
        t: &mut out_t,
        p: &mut out_p,
    };
    for w in ends.windows(2) {
        refine_chord(id, curve, uses, &w[0], &w[1], o, 0, &mut refine)?;
    }
    Ok(EdgeSamples {
        params: out_t,
        points: out_p,
        degenerate: false,
    })
}

/// The points of a uniform edge's chords at `params` if they all meet the tolerances,
/// measuring only the longest: on a uniform edge ([`uniform`]) the sagitta (a closed
/// form), the tangent's turn and the faces' normals' turn are the same functions of a
/// chord's parameter span, each growing with it, so no shorter chord can fail where the
/// longest passes. `None` when it does not pass (the chords are then measured one by
/// one, and halved).
fn even_chords(
    curve: &CurveGeom,
    uses: &[EdgeUse],
    params: &[f64],
    (pa, pb): (DVec3, DVec3),
    o: &MeshOptions,
) -> Result<Option<Vec<DVec3>>> {
    let last = params.len() - 1;
    let Some(k) = (0..last)
        .max_by(|&i, &j| (params[i + 1] - params[i]).total_cmp(&(params[j + 1] - params[j])))
    else {
        return Ok(None);
    };
    let Some(sagitta) = curve.chord_sagitta(params[k], params[k + 1]) else {
        return Ok(None);
    };
    let tol = o.tolerance.get() * REFINE_SHARE;
    let cos_max = o.angle.cos();
    let (a, b) = (
        end_at(curve, uses, params[k], None)?,
        end_at(curve, uses, params[k + 1], None)?,
    );
    if sagitta > tol || turns_beyond(a.tangent, b.tangent, cos_max) || normals_turn(&a, &b, cos_max)
    {
        return Ok(None);
    }
    let mut points = Vec::with_capacity(params.len());
    points.push(pa);
    for &t in &params[1..last] {
        points.push(curve.point(t)?);
    }
    points.push(pb);
    Ok(Some(points))
}

#[allow(clippy::too_many_arguments)]
fn refine_chord(
    id: EdgeId,
    curve: &CurveGeom,
    uses: &[EdgeUse],
    a: &End,
    b: &End,
    o: &MeshOptions,
    depth: usize,
    out: &mut Refine,
) -> Result<()> {
    let tol = o.tolerance.get() * REFINE_SHARE;
    let far = match curve.chord_sagitta(a.t, b.t) {
        Some(s) => s > tol,
        None => {
            let mut far = false;
            for f in [0.25, 0.5, 0.75] {
                if chord_distance(curve.point(a.t + (b.t - a.t) * f)?, a.p, b.p) > tol {
                    far = true;
                    break;
                }
            }
            far
        }
    };
    let cos_max = o.angle.cos();
    let turns = turns_beyond(a.tangent, b.tangent, cos_max)
        || normals_turn(a, b, cos_max)
        || uv_chord_bends(uses, a, b, tol);
    if (far || turns) && depth < MAX_SPLIT_DEPTH && out.budget > 0 {
        out.budget -= 1;
        let mid = end_at(curve, uses, 0.5 * (a.t + b.t), None)?;
        refine_chord(id, curve, uses, a, &mid, o, depth + 1, out)?;
        refine_chord(id, curve, uses, &mid, b, o, depth + 1, out)?;
        return Ok(());
    }
    // the angle and the uv chords' bend may stay unmet at the last halving (the normals
    // of a face turn without bound toward its pole, where a chord this short is within
    // the tolerance); the distance may not
    if far && !o.best_effort {
        let why = if out.budget == 0 {
            "the edge's budget of points ran out".to_string()
        } else {
            format!("{MAX_SPLIT_DEPTH} halvings")
        };
        return Err(crate::Error::MeshEdge {
            edge: id.index(),
            why: format!(
                "a chord over [{}, {}] still leaves the curve by more than the tolerance \
                 after {why}",
                a.t, b.t
            ),
        });
    }
    out.t.push(b.t);
    out.p.push(b.p);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{circle, Frame};
    use crate::math::Tolerance;

    /// A quarter of a unit circle as one chord: the distance fails at every halving until
    /// the chords are short enough, and the budget counts the halvings.
    fn quarter_chord(budget: usize, best_effort: bool) -> (Result<()>, usize, usize) {
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let n = circle(&Frame::WORLD, 1.0).unwrap();
        let (t0, t1) = n.domain();
        let quarter = t0 + 0.25 * (t1 - t0);
        let (pa, pb) = (n.point(t0).unwrap(), n.point(quarter).unwrap());
        let c = CurveGeom::Nurbs(n);
        let id = {
            let cid = m.add_curve(c.clone());
            let a = m.add_vertex(pa).unwrap();
            let b = m.add_vertex(pb).unwrap();
            m.add_edge(cid, (t0, quarter), a, b).unwrap()
        };
        let range = m.edge(id).unwrap().range;
        let mut o = MeshOptions::new(1e-4, 0.5).unwrap();
        o.best_effort = best_effort;
        let (a, b) = (
            end_at(&c, &[], range.0, None).unwrap(),
            end_at(&c, &[], range.1, None).unwrap(),
        );
        let (mut t, mut p) = (vec![range.0], vec![a.p]);
        let mut out = Refine {
            budget,
            t: &mut t,
            p: &mut p,
        };
        let r = refine_chord(id, &c, &[], &a, &b, &o, 0, &mut out);
        let left = out.budget;
        (r, left, t.len())
    }

    #[test]
    fn chord_halving_stops_at_its_budget_with_an_error_or_the_best_chords() {
        // enough budget: chords of 2 sin(a / 2) with sagitta 1 - cos(a / 2) <= 0.9e-4
        let (r, left, points) = quarter_chord(1000, false);
        assert!(r.is_ok());
        assert!(
            points > 8 && left == 1000 - (points - 2),
            "{points} points, {left} left"
        );
        // too little: a typed error naming the edge and the budget
        let (r, left, _) = quarter_chord(4, false);
        assert_eq!(left, 0);
        match r {
            Err(crate::Error::MeshEdge { edge, why }) => {
                assert_eq!(edge, 0);
                assert!(why.contains("budget"), "{why}");
            }
            other => panic!("{other:?}"),
        }
        // best effort: the chords as far as the budget went
        let (r, left, points) = quarter_chord(4, true);
        assert!(r.is_ok() && left == 0 && points == 6, "{points}");
    }
}
