//! Sample densities: how far apart points may lie along u and v for a chord's sagitta,
//! the bending of iso-curves and the turning of normals to stay within the tolerances.

use super::*;

/// Parameters from `a` to `b` in `n` equal pieces, with the surface's knots added.
pub(super) fn fine_samples(a: f64, b: f64, knots: &[f64]) -> Vec<f64> {
    let mut s: Vec<f64> = (0..=DENSITY_SAMPLES)
        .map(|k| crate::math::sample_param(a, b, k, DENSITY_SAMPLES))
        .collect();
    s.extend(knots.iter().copied().filter(|&k| k > a && k < b));
    s.sort_by(f64::total_cmp);
    s.dedup();
    s
}

/// Cumulative integral (trapezoids) of samples `d` at parameters `t`.
pub(super) fn cumulative(t: &[f64], d: &[f64]) -> Vec<f64> {
    let mut c = Vec::with_capacity(t.len());
    c.push(0.0);
    for i in 1..t.len() {
        let last = c[i - 1];
        c.push(last + 0.5 * (d[i] + d[i - 1]) * (t[i] - t[i - 1]));
    }
    c
}

/// The parameter where the cumulative `c` over `t` reaches `target`.
pub(super) fn invert(t: &[f64], c: &[f64], target: f64) -> f64 {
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
pub(super) fn density(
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
pub(super) fn densities(sampler: &Sampler, uv: DVec2, o: &MeshOptions) -> (f64, f64, f64) {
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
pub(super) fn scaled_distance(p: DVec2, a: DVec2, b: DVec2, hu: f64, hv: f64) -> f64 {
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

pub(super) fn surface_knots(s: &SurfaceGeom) -> (Vec<f64>, Vec<f64>) {
    match s {
        SurfaceGeom::Nurbs(n) => (
            n.knots_u().interior_breakpoints(),
            n.knots_v().interior_breakpoints(),
        ),
        _ => (Vec::new(), Vec::new()),
    }
}
