//! The pcurve of a 3D curve on a surface, in the surface's parameters: exact where the
//! curve runs along an affine line of the parameter plane (lines and circles on planes,
//! cylinders, cones, spheres, tori) or is a circle in a plane's uv, and by projection
//! and a fitted C1 cubic otherwise, with the seam copies and pole ends that closed
//! surfaces need ([`SurfaceGeom::seam_periods`], [`SurfaceGeom::is_pole`]). Edges read
//! from a file and the section edges of a Boolean operation get their pcurves here.

use crate::geometry::{CurveGeom, Pcurve, SurfaceGeom};
use crate::math::{nearest_turn, DVec2, DVec3};
use crate::nurbs::hermite_spline;

/// The box of a pcurve over `range`, from 9 samples.
pub fn pcurve_box(p: &Pcurve, (a, b): (f64, f64)) -> crate::Result<(DVec2, DVec2)> {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for k in 0..=8 {
        let q = p.point(crate::math::sample_param(a, b, k, 8))?;
        lo = lo.min(q);
        hi = hi.max(q);
    }
    Ok((lo, hi))
}

/// Rounds a rate to exactly 0 or +-1 when it is that within rounding (iso-lines keep
/// exact directions, so seams and poles compare exactly).
fn snap(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        0.0
    } else if (x.abs() - 1.0).abs() < 1e-11 {
        x.signum()
    } else {
        x
    }
}

/// The exact pcurve when the edge's parameters on the surface are affine in its
/// parameter (iso-lines: lines and circles on cylinders, cones, spheres and tori, lines
/// on planes), checked at interior samples.
pub fn affine_pcurve(
    s: &SurfaceGeom,
    c: &CurveGeom,
    (t0, t1): (f64, f64),
    tol: f64,
) -> Option<Pcurve> {
    if matches!(c, CurveGeom::Nurbs(_) | CurveGeom::OnSurface(_)) {
        return None;
    }
    let (pu, pv) = s.periods();
    let n = 8;
    let mut ts = Vec::with_capacity(n);
    let mut uvs: Vec<DVec2> = Vec::with_capacity(n);
    for k in 1..n {
        let t = crate::math::sample_param(t0, t1, k, n);
        let mut uv = s.analytic_parameters(c.point(t).ok()?)?;
        if s.is_pole(uv, tol) {
            continue;
        }
        if let Some(prev) = uvs.last() {
            uv = DVec2::new(
                nearest_turn(uv.x, prev.x, pu),
                nearest_turn(uv.y, prev.y, pv),
            );
        }
        ts.push(t);
        uvs.push(uv);
    }
    if ts.len() < 3 {
        return None;
    }
    let (a, b) = (0, ts.len() - 1);
    let d = (uvs[b] - uvs[a]) / (ts[b] - ts[a]);
    let d = DVec2::new(snap(d.x), snap(d.y));
    let mid = ts.len() / 2;
    let origin = uvs[mid] - d * ts[mid];
    for (t, uv) in ts.iter().zip(&uvs) {
        let e = origin + d * *t - *uv;
        if e.length() > 1e-9 * (1.0 + uv.length()) {
            return None;
        }
    }
    Pcurve::line(origin, d, (t0, t1)).ok()
}

/// A circle edge on a plane as the plane's angle-parametrized uv circle.
pub fn plane_circle(s: &SurfaceGeom, c: &CurveGeom, range: (f64, f64)) -> Option<Pcurve> {
    let (centre, radius, phase, rate) = circle_in_plane(s, c)?;
    Pcurve::circle(centre, radius, phase, rate, range).ok()
}

/// A circle on a plane in the plane's uv: centre, radius, the angle at the circle's
/// parameter 0 and its rate (1, or -1 seen from below).
fn circle_in_plane(s: &SurfaceGeom, c: &CurveGeom) -> Option<(DVec2, f64, f64, f64)> {
    let (SurfaceGeom::Plane(pl), CurveGeom::Ellipse(e)) = (s, c) else {
        return None;
    };
    let f = pl.frame;
    let (a, b) = e.radii();
    let cf = e.frame();
    if a != b || cf.z().cross(f.z()).length() > 1e-9 {
        return None;
    }
    let centre = f.local(cf.origin()).truncate();
    let phase = cf.x().dot(f.y()).atan2(cf.x().dot(f.x()));
    let rate = if cf.z().dot(f.z()) > 0.0 { 1.0 } else { -1.0 };
    Some((centre, a, phase, rate))
}

/// An edge that is a circular iso-line of its own face's surface (a sphere's seam, a
/// cylinder's rim as a curve on it), on a plane: the plane circle of its closed form,
/// in the edge's parameter (the circle's angle is `offset + scale t`).
fn plane_iso_circle(s: &SurfaceGeom, c: &CurveGeom, range: (f64, f64)) -> Option<Pcurve> {
    let CurveGeom::OnSurface(on) = c else {
        return None;
    };
    let (o, d) = on.pcurve.as_line()?;
    let iso = on.surface.iso_curve(o, d)?;
    let (centre, radius, phase, rate) = circle_in_plane(s, &iso.curve)?;
    Pcurve::circle(
        centre,
        radius,
        phase + rate * iso.offset,
        rate * iso.scale,
        range,
    )
    .ok()
}

/// A B-spline edge on a plane: its control points mapped into the plane's uv (exact).
pub fn plane_nurbs(s: &SurfaceGeom, c: &CurveGeom) -> Option<Pcurve> {
    let (SurfaceGeom::Plane(pl), CurveGeom::Nurbs(n)) = (s, c) else {
        return None;
    };
    let f = pl.frame;
    let pts: Vec<DVec2> = n
        .control_points()
        .iter()
        .map(|p| f.local(*p).truncate())
        .collect();
    crate::nurbs::NurbsCurve2::new(
        n.degree(),
        n.knots().as_slice().to_vec(),
        pts,
        n.is_rational().then(|| n.weights()),
    )
    .ok()
    .map(Pcurve::Nurbs)
}

/// Whether `uv` is in a NURBS surface's domain (within rounding); always for the
/// analytic surfaces, whose parameters extend.
fn inside(s: &SurfaceGeom, uv: DVec2) -> bool {
    let SurfaceGeom::Nurbs(n) = s else {
        return true;
    };
    let ((u0, u1), (v0, v1)) = n.domain();
    let su = 1e-9 * (u1 - u0).abs().max(1.0);
    let sv = 1e-9 * (v1 - v0).abs().max(1.0);
    uv.x >= u0 - su && uv.x <= u1 + su && uv.y >= v0 - sv && uv.y <= v1 + sv
}

/// The largest distance between the surface along `p` and the curve, at 17 parameters
/// (infinite where `p` leaves a NURBS surface's domain).
pub fn deviation(s: &SurfaceGeom, c: &CurveGeom, p: &Pcurve, (t0, t1): (f64, f64)) -> f64 {
    let (d0, d1) = p.domain();
    let mut worst: f64 = 0.0;
    for k in 0..=16 {
        let t = crate::math::sample_param(t0, t1, k, 16);
        let d = match (p.point(t.clamp(d0, d1)), c.point(t)) {
            (Ok(uv), Ok(q)) if inside(s, uv) => {
                (s.derivatives1_clamped(uv.x, uv.y)[0][0] - q).length()
            }
            _ => f64::INFINITY,
        };
        worst = worst.max(if d.is_nan() { f64::INFINITY } else { d });
    }
    worst
}

/// The uv of `p` on the surface near `seed` (closed form, or Newton on a NURBS).
pub(crate) fn project(s: &SurfaceGeom, p: DVec3, seed: Option<DVec2>) -> Option<DVec2> {
    if let Some(uv) = s.analytic_parameters(p) {
        return Some(uv);
    }
    let SurfaceGeom::Nurbs(n) = s else {
        return None;
    };
    let r = match seed {
        Some(q) => n.closest_point_near(p, (q.x, q.y)),
        None => n.closest_point(p),
    }
    .ok()?;
    Some(DVec2::new(r.u, r.v))
}

/// A fitted pcurve with its control points moved into a NURBS surface's domain: a
/// cubic through points on the boundary can overshoot it by a hair, and the surface has
/// no points there (the curve stays in its control points' hull, and the fit is checked
/// against the edge again after).
fn inside_domain(
    c: crate::nurbs::NurbsCurve2,
    ((u0, u1), (v0, v1)): ((f64, f64), (f64, f64)),
) -> crate::Result<crate::nurbs::NurbsCurve2> {
    let pts = c.control_points();
    let inside = |q: &DVec2| q.x >= u0 && q.x <= u1 && q.y >= v0 && q.y <= v1;
    if pts.iter().all(inside) {
        return Ok(c);
    }
    c.map_points(|q| DVec2::new(q.x.clamp(u0, u1), q.y.clamp(v0, v1)))
}

/// Moves the points so far, and `uv`, by a period along `axis` where `uv` left the
/// domain by unwrapping and the points so far all fit a period over (they sat on the
/// seam's other copy).
fn seam_copy(
    pts: &mut [DVec2],
    uv: &mut DVec2,
    axis: usize,
    (lo, hi): (f64, f64),
    period: Option<f64>,
) {
    let Some(p) = period else { return };
    let slack = 1e-9 * (hi - lo);
    let at = |q: &DVec2| if axis == 0 { q.x } else { q.y };
    let shift = if at(uv) > hi + slack {
        -p
    } else if at(uv) < lo - slack {
        p
    } else {
        return;
    };
    let fits = |x: f64| x + shift >= lo - slack && x + shift <= hi + slack;
    if fits(at(uv)) && pts.iter().all(|q| fits(at(q))) {
        let d = if axis == 0 {
            DVec2::new(shift, 0.0)
        } else {
            DVec2::new(0.0, shift)
        };
        for q in pts.iter_mut() {
            *q += d;
        }
        *uv += d;
    }
}

/// A projected point further than this many tolerances from the surface means the
/// curve is not on it.
const OFF_SURFACE: f64 = 100.0;
/// The projection's fit stops refining at this many cubic pieces.
const MAX_SEGMENTS: usize = 4096;

/// The uv and uv velocity where a curve ends at a pole, where the angle round the axis
/// has no value of its own: the limit of the curve's angle as it comes in (the pcurve
/// meets the pole at the angle the curve arrives from), taken from two points just
/// inside, and the velocity along the meridian from the surface's regular direction.
/// `step` is the parameter step towards the curve's inside.
fn pole_end(
    s: &SurfaceGeom,
    c: &CurveGeom,
    t: f64,
    step: f64,
    at: DVec2,
    pu: Option<f64>,
    tol: f64,
) -> Result<(DVec2, DVec2), String> {
    // close enough that the limit is near, far enough from the pole that the angle is
    // well defined
    let mut h = 1e-3 * step;
    let uv_at = |dt: f64| -> Result<DVec2, String> {
        let q = c.point(t + dt).map_err(|e| e.to_string())?;
        project(s, q, Some(at)).ok_or_else(|| "the curve does not project onto the surface".into())
    };
    let (a, b) = loop {
        let (a, b) = (uv_at(h)?, uv_at(2.0 * h)?);
        if !s.is_pole(a, 10.0 * tol) || h.abs() >= 0.25 * step.abs() {
            break (a, b);
        }
        h *= 4.0;
    };
    let b = DVec2::new(nearest_turn(b.x, a.x, pu), b.y);
    let u = nearest_turn(2.0 * a.x - b.x, at.x, pu);
    let du = (a.x - b.x) / -h;
    let sd = s.derivatives1_clamped(u, at.y);
    let sv = sd[0][1];
    let d = c.derivatives2(t).map_err(|e| e.to_string())?;
    let dv = sv.dot(d[1]) / sv.length_squared();
    if !dv.is_finite() {
        return Err("the surface is singular along the curve".into());
    }
    Ok((DVec2::new(u, at.y), DVec2::new(du, dv)))
}

/// A pcurve by projecting the curve onto the surface: uv and its derivative at evenly
/// spaced parameters (periodic parameters kept continuous), a C1 cubic through them,
/// the spacing halved until the surface along it is within `fit` of the curve's foot
/// points on the surface. The fit's accuracy is its own: a curve the file puts off its
/// surface (within `accept`, which may be wider) still gets a pcurve as close as `fit`
/// to where the curve projects.
pub fn projected_pcurve(
    s: &SurfaceGeom,
    c: &CurveGeom,
    range: (f64, f64),
    fit: f64,
    accept: f64,
) -> crate::Result<Pcurve> {
    projected(s, c, range, fit, accept).map_err(|why| crate::Error::NoPcurve { why })
}

/// The pcurve of `c` over `range` on `s`, a curve that lies on the surface within
/// `tol`: the exact forms where they apply, else the projection fitted to half of
/// `tol`; the surface along it is within `tol` of the curve at 17 samples.
pub fn pcurve_on(
    s: &SurfaceGeom,
    c: &CurveGeom,
    range: (f64, f64),
    tol: f64,
) -> crate::Result<Pcurve> {
    let exact = affine_pcurve(s, c, range, tol)
        .or_else(|| plane_circle(s, c, range))
        .or_else(|| plane_iso_circle(s, c, range))
        .or_else(|| plane_nurbs(s, c))
        .filter(|p| deviation(s, c, p, range) <= tol);
    if let Some(p) = exact {
        return Ok(p);
    }
    if let Some(p) = on_analytic_surface(s, c, range, 0.5 * tol)? {
        return Ok(p);
    }
    let p = projected_pcurve(s, c, range, 0.5 * tol, tol)?;
    let off = deviation(s, c, &p, range);
    if off <= tol {
        Ok(p)
    } else {
        Err(crate::Error::NoPcurve {
            why: format!("the curve is {off:.3e} away from the surface"),
        })
    }
}

/// Degree of the splines [`on_analytic_surface`] fits: the error falls as the sixth
/// power of the spacing, so a smooth pcurve takes few spans.
const ON_SURFACE_DEGREE: usize = 5;
/// Most samples [`on_analytic_surface`] interpolates (one dense solve).
const ON_SURFACE_MAX_SAMPLES: usize = 257;

/// For a curve on an analytic surface away from its poles: the degree-5 spline
/// through the curve's closed-form parameters at evenly spaced samples (periodic ones
/// kept continuous), the samples doubled until the surface along it is within `fit` of
/// the curve between them. `None` where a sample is at a pole or no sampling reaches
/// `fit`.
fn on_analytic_surface(
    s: &SurfaceGeom,
    c: &CurveGeom,
    (t0, t1): (f64, f64),
    fit: f64,
) -> crate::Result<Option<Pcurve>> {
    if matches!(s, SurfaceGeom::Nurbs(_)) {
        return Ok(None);
    }
    // evenly spaced samples first; then samples evenly spaced along the pcurve's own
    // length, dense where its parameters run fast (a curve passing near a sphere's
    // pole, where the angle turns by nearly half a turn over a short stretch)
    let mut n = 16;
    while n < ON_SURFACE_MAX_SAMPLES {
        let params: Vec<f64> = (0..=n)
            .map(|k| crate::math::sample_param(t0, t1, k, n))
            .collect();
        match through_parameters(s, c, &params, fit)? {
            Fit::Reached(p) => return Ok(Some(p)),
            Fit::Pole => return Ok(None),
            Fit::Missed => n *= 2,
        }
    }
    let Some(warp) = pcurve_length_warp(s, c, (t0, t1), fit)? else {
        return Ok(None);
    };
    let mut n = 16;
    while n <= ON_SURFACE_MAX_WARPED {
        let params: Vec<f64> = (0..=n).map(|k| warp(k as f64 / n as f64)).collect();
        match through_parameters(s, c, &params, fit)? {
            Fit::Reached(p) => return Ok(Some(p)),
            Fit::Pole => return Ok(None),
            Fit::Missed => n *= 2,
        }
    }
    Ok(None)
}

/// Most samples the second, warped sampling of [`on_analytic_surface`] interpolates
/// (a banded solve).
const ON_SURFACE_MAX_WARPED: usize = 1024;
/// Dense samples [`pcurve_length_warp`] measures the pcurve's length with.
const WARP_SAMPLES: usize = 2048;

/// How a spline through samples came out.
enum Fit {
    Reached(Pcurve),
    Missed,
    Pole,
}

/// The degree-5 spline through the curve's closed-form parameters at `params`
/// (periodic ones kept continuous), if the surface along it is within `fit` of the
/// curve between them.
fn through_parameters(
    s: &SurfaceGeom,
    c: &CurveGeom,
    params: &[f64],
    fit: f64,
) -> crate::Result<Fit> {
    let Some(uvs) = closed_form_uvs(s, c, params, fit)? else {
        return Ok(Fit::Pole);
    };
    let knots = crate::nurbs::averaged_knots(params, ON_SURFACE_DEGREE)?;
    let pts = crate::nurbs::interpolate_points(&uvs, params, &knots)?;
    let spline =
        crate::nurbs::NurbsCurve2::new(ON_SURFACE_DEGREE, knots.as_slice().to_vec(), pts, None)?;
    for w in params.windows(2) {
        for f in [0.25, 0.5, 0.75] {
            let t = w[0] + (w[1] - w[0]) * f;
            let uv = spline.point(t)?;
            if (s.point(uv.x, uv.y)? - c.point(t)?).length() > fit {
                return Ok(Fit::Missed);
            }
        }
    }
    Ok(Fit::Reached(Pcurve::Nurbs(spline)))
}

/// The curve's closed-form surface parameters at `params`, periodic ones kept
/// continuous; `None` where one is at a pole (within `fit`) or has none.
fn closed_form_uvs(
    s: &SurfaceGeom,
    c: &CurveGeom,
    params: &[f64],
    fit: f64,
) -> crate::Result<Option<Vec<DVec2>>> {
    let (pu, pv) = s.periods();
    let mut uvs: Vec<DVec2> = Vec::with_capacity(params.len());
    for &t in params {
        let Some(mut uv) = s.analytic_parameters(c.point(t)?) else {
            return Ok(None);
        };
        if s.is_pole(uv, fit) {
            return Ok(None);
        }
        if let Some(prev) = uvs.last() {
            uv = DVec2::new(
                nearest_turn(uv.x, prev.x, pu),
                nearest_turn(uv.y, prev.y, pv),
            );
        }
        uvs.push(uv);
    }
    Ok(Some(uvs))
}

/// The curve's parameter as a function of the share `x` in [0, 1] of the pcurve's
/// length in uv (plus a twentieth of it spread evenly over the parameter, so a
/// stretch where the pcurve stands still still gets samples), measured on a dense
/// polyline; `None` where a sample is at a pole.
fn pcurve_length_warp(
    s: &SurfaceGeom,
    c: &CurveGeom,
    (t0, t1): (f64, f64),
    fit: f64,
) -> crate::Result<Option<impl Fn(f64) -> f64>> {
    let ts: Vec<f64> = (0..=WARP_SAMPLES)
        .map(|k| crate::math::sample_param(t0, t1, k, WARP_SAMPLES))
        .collect();
    let Some(uvs) = closed_form_uvs(s, c, &ts, fit)? else {
        return Ok(None);
    };
    let mut lengths = Vec::with_capacity(WARP_SAMPLES + 1);
    let mut total = 0.0;
    for (k, uv) in uvs.iter().enumerate() {
        if k > 0 {
            total += (*uv - uvs[k - 1]).length();
        }
        lengths.push(total);
    }
    let even = 0.05 * total.max(f64::MIN_POSITIVE);
    let cumulative: Vec<f64> = lengths
        .iter()
        .enumerate()
        .map(|(k, l)| l + even * k as f64 / WARP_SAMPLES as f64)
        .collect();
    let whole = cumulative[WARP_SAMPLES];
    Ok(Some(move |x: f64| {
        let target = x.clamp(0.0, 1.0) * whole;
        let i = cumulative
            .partition_point(|&w| w < target)
            .clamp(1, WARP_SAMPLES);
        let (a, b) = (cumulative[i - 1], cumulative[i]);
        let f = if b > a { (target - a) / (b - a) } else { 0.0 };
        if x <= 0.0 {
            t0
        } else if x >= 1.0 {
            t1
        } else {
            ts[i - 1] + f * (ts[i] - ts[i - 1])
        }
    }))
}

fn projected(
    s: &SurfaceGeom,
    c: &CurveGeom,
    (t0, t1): (f64, f64),
    fit: f64,
    accept: f64,
) -> Result<Pcurve, String> {
    let tol = accept;
    let (pu, pv) = s.seam_periods(tol);
    let mut segments = 8;
    // each round seeds its projections from the last round's fit; only the very first
    // point needs a global search
    let mut previous: Option<Pcurve> = None;
    // how far the curve runs from the surface, the most seen so far (in this round and
    // the ones before)
    let mut runs_off: f64 = 0.0;
    loop {
        let mut pts: Vec<DVec2> = Vec::with_capacity(segments + 1);
        let mut tans: Vec<DVec2> = Vec::with_capacity(segments + 1);
        let mut ts: Vec<f64> = Vec::with_capacity(segments + 1);
        for k in 0..=segments {
            let t = crate::math::sample_param(t0, t1, k, segments);
            let d = c.derivatives2(t).map_err(|e| e.to_string())?;
            let seed = match &previous {
                Some(p) => p.point(t).ok(),
                None => pts.last().copied(),
            };
            let mut uv =
                project(s, d[0], seed).ok_or("the curve does not project onto the surface")?;
            // a seed far from the point can lead Newton to another valley of a wavy
            // surface: where it lands further off the curve than the curve runs from the
            // surface (twice the fit, the tolerance, or twice as far as anywhere before,
            // for a curve the file puts off it), search the whole surface
            let off_here = (s.derivatives1_clamped(uv.x, uv.y)[0][0] - d[0]).length();
            if seed.is_some() && off_here > (2.0 * runs_off).max(2.0 * fit) {
                if let Some(q) = project(s, d[0], None) {
                    if (s.derivatives1_clamped(q.x, q.y)[0][0] - d[0]).length()
                        < (s.derivatives1_clamped(uv.x, uv.y)[0][0] - d[0]).length()
                    {
                        uv = q;
                    }
                }
            }
            if let Some(prev) = pts.last() {
                uv = DVec2::new(
                    nearest_turn(uv.x, prev.x, pu),
                    nearest_turn(uv.y, prev.y, pv),
                );
            }
            if let SurfaceGeom::Nurbs(n) = s {
                // a closed surface's seam is at both ends of its domain: where the
                // curve started on the copy it then leaves, it started on the other
                let ((u0, u1), (v0, v1)) = n.domain();
                seam_copy(&mut pts, &mut uv, 0, (u0, u1), pu);
                seam_copy(&mut pts, &mut uv, 1, (v0, v1), pv);
            }
            if s.is_pole(uv, tol) {
                let inward = match k {
                    0 => 1.0,
                    _ if k == segments => -1.0,
                    _ => return Err("the curve passes through a pole of the surface".into()),
                };
                let (uv, tan) =
                    pole_end(s, c, t, inward * (t1 - t0) / segments as f64, uv, pu, tol)?;
                pts.push(uv);
                tans.push(tan);
                ts.push(t);
                continue;
            }
            let sd = s.derivatives2_clamped(uv.x, uv.y);
            // a curve that is not on the surface has no pcurve: say so at once
            let off = (sd[0][0] - d[0]).length();
            runs_off = runs_off.max(off);
            if off > OFF_SURFACE * tol {
                return Err(format!("the curve is {off:.3e} away from the surface"));
            }
            // the foot point's velocity: differentiating (S - C) . S_u = (S - C) . S_v = 0
            // gives J (u', v') = (C' . S_u, C' . S_v) with J the distance's Hessian; on
            // the surface (S = C) that is the least-squares velocity of C' = S_u u' + S_v v',
            // off it the offset's curvature terms keep the tangent the foot curve's
            let (su, sv) = (sd[1][0], sd[0][1]);
            let (a, b, cc) = (su.dot(su), su.dot(sv), sv.dot(sv));
            let det = a * cc - b * b;
            if det.abs() <= f64::EPSILON * a * cc {
                return Err("the surface is singular along the curve".into());
            }
            let r = sd[0][0] - d[0];
            let (ja, jb, jc) = (
                a + r.dot(sd[2][0]),
                b + r.dot(sd[1][1]),
                cc + r.dot(sd[0][2]),
            );
            let jdet = ja * jc - jb * jb;
            let (ja, jb, jc, jdet) = if jdet > 0.0 && ja > 0.0 && jdet.is_finite() {
                (ja, jb, jc, jdet)
            } else {
                (a, b, cc, det)
            };
            let (r1, r2) = (su.dot(d[1]), sv.dot(d[1]));
            tans.push(DVec2::new(
                (jc * r1 - jb * r2) / jdet,
                (ja * r2 - jb * r1) / jdet,
            ));
            pts.push(uv);
            ts.push(t);
        }
        let fitted = hermite_spline::<DVec3>(&pts, &tans, Some(&ts)).map_err(|e| e.to_string())?;
        let fitted = match s {
            SurfaceGeom::Nurbs(n) => {
                inside_domain(fitted, n.domain()).map_err(|e| e.to_string())?
            }
            _ => fitted,
        };
        let p = Pcurve::Nurbs(fitted);
        // off the foot points at evenly spaced parameters and between the samples,
        // where the fit is least constrained
        let (d0, d1) = p.domain();
        let mut err: f64 = 0.0;
        let checks = (0..=16)
            .map(|k| crate::math::sample_param(t0, t1, k, 16))
            .chain(ts.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        for t in checks {
            let uv = p.point(t.clamp(d0, d1)).map_err(|e| e.to_string())?;
            let q = c.point(t).map_err(|e| e.to_string())?;
            let on = s.derivatives1_clamped(uv.x, uv.y)[0][0];
            let d = match project(s, q, Some(uv)) {
                Some(f) if inside(s, uv) => {
                    let foot = s.derivatives1_clamped(f.x, f.y)[0][0];
                    // the foot point is where the curve is, within `accept`
                    if (foot - q).length() > OFF_SURFACE * accept {
                        (on - q).length()
                    } else {
                        (on - foot).length()
                    }
                }
                _ => f64::INFINITY,
            };
            err = err.max(if d.is_nan() { f64::INFINITY } else { d });
        }
        if err <= fit {
            return Ok(p);
        }
        if segments >= MAX_SEGMENTS {
            return Err(format!(
                "projecting it onto the surface came within {err:.3e} only (tolerance {fit:.1e})"
            ));
        }
        segments *= 2;
        previous = Some(p);
    }
}
