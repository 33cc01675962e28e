//! Bounding boxes without meshing: a trimmed face's extremes along each axis lie on its
//! boundary edges or at interior points where the surface's tangent plane is orthogonal
//! to the axis; both are sampled, then polished by Newton's method. Lines and conics
//! (and the iso-lines that are lines and circles) have their extremes in closed form,
//! and a face on a ruled surface (plane, cylinder, cone) has none inside: each
//! coordinate is linear along the rulings, so its extremes lie on the boundary. On a
//! periodic surface the sampling wraps across the seam, where an extreme a hair off it
//! would otherwise be no sample's interior maximum.

use super::ids::{EdgeId, FaceId};
use super::model::Model;
use super::trim::Classification;
use crate::geometry::{CurveGeom, SurfaceGeom};
use crate::math::{DVec2, DVec3};
use crate::Result;

/// Samples per curve piece and per surface direction before polishing.
const BOX_SAMPLES: usize = 32;
/// Newton steps when polishing an extreme.
const POLISH_STEPS: usize = 30;

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundingBox {
    /// The smallest coordinates.
    pub min: DVec3,
    /// The largest coordinates.
    pub max: DVec3,
}

impl BoundingBox {
    fn empty() -> Self {
        BoundingBox {
            min: DVec3::splat(f64::INFINITY),
            max: DVec3::splat(f64::NEG_INFINITY),
        }
    }
    fn add(&mut self, p: DVec3) {
        if p.is_finite() {
            self.min = self.min.min(p);
            self.max = self.max.max(p);
        }
    }
    /// False until a point was added.
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.x.is_nan()
    }
}

/// The bounding box of the given faces (exact to Newton's convergence, far below the
/// model tolerance).
pub fn bounding_box(model: &Model, faces: &[FaceId]) -> Result<BoundingBox> {
    let mut b = BoundingBox::empty();
    let mut edges: Vec<EdgeId> = Vec::new();
    for &f in faces {
        let face = model.face(f)?;
        for &l in std::iter::once(&face.outer).chain(&face.holes) {
            edges.extend(model.loop_(l)?.coedges.iter().map(|c| c.edge));
        }
    }
    edges.sort();
    edges.dedup();
    for e in edges {
        edge_extremes(model, e, &mut b)?;
    }
    for &f in faces {
        face_interior_extremes(model, f, &mut b)?;
    }
    Ok(b)
}

/// The bounding box of one edge (exact to Newton's convergence).
pub fn edge_box(model: &Model, edge: EdgeId) -> Result<BoundingBox> {
    let mut b = BoundingBox::empty();
    edge_extremes(model, edge, &mut b)?;
    Ok(b)
}

/// The points that span the box of a line's or conic's piece `t0..t1` (`t0 <= t1`): its
/// ends and the angles in it where a coordinate is extreme. `None` for other curves.
fn closed_form_extremes(c: &CurveGeom, t0: f64, t1: f64) -> Option<Vec<DVec3>> {
    match c {
        CurveGeom::Line(l) => Some(vec![l.point(t0), l.point(t1)]),
        CurveGeom::Ellipse(e) => {
            let mut out = vec![e.point(t0), e.point(t1)];
            let (a, bb) = e.radii();
            let (x, y) = (e.frame().x() * a, e.frame().y() * bb);
            for k in 0..3 {
                // x_k(t) = x_k cos t + y_k sin t is extreme at atan2(y_k, x_k) and a turn on
                let top = y[k].atan2(x[k]);
                for base in [top, top + std::f64::consts::PI] {
                    let tau = std::f64::consts::TAU;
                    let mut t = base + tau * ((t0 - base) / tau).ceil();
                    while t <= t1 {
                        out.push(e.point(t));
                        t += tau;
                    }
                }
            }
            Some(out)
        }
        CurveGeom::OnSurface(s) => {
            let (o, d) = s.pcurve.as_line()?;
            let iso = s.surface.iso_curve(o, d)?;
            let (s0, s1) = (iso.offset + iso.scale * t0, iso.offset + iso.scale * t1);
            closed_form_extremes(&iso.curve, s0.min(s1), s0.max(s1))
        }
        CurveGeom::Nurbs(_) => None,
    }
}

fn edge_extremes(model: &Model, id: EdgeId, b: &mut BoundingBox) -> Result<()> {
    let e = model.edge(id)?;
    let c = model.curve(e.curve)?;
    let (t0, t1) = e.range;
    if let Some(points) = closed_form_extremes(c, t0.min(t1), t0.max(t1)) {
        for p in points {
            b.add(p);
        }
        return Ok(());
    }
    let n = BOX_SAMPLES * 4;
    let ts: Vec<f64> = (0..=n)
        .map(|k| crate::math::sample_param(t0, t1, k, n))
        .collect();
    let ps: Vec<DVec3> = ts.iter().map(|&t| c.point(t)).collect::<Result<_>>()?;
    for p in &ps {
        b.add(*p);
    }
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let f = |p: DVec3| sign * p[axis];
            for k in 1..n {
                if f(ps[k]) >= f(ps[k - 1]) && f(ps[k]) >= f(ps[k + 1]) {
                    // Newton on (C' . e) = 0 within the bracket
                    let mut t = ts[k];
                    for _ in 0..POLISH_STEPS {
                        let d = c.derivatives2(t)?;
                        let (g, h) = (d[1][axis], d[2][axis]);
                        if h == 0.0 {
                            break;
                        }
                        let next = (t - g / h).clamp(ts[k - 1], ts[k + 1]);
                        if next == t {
                            break;
                        }
                        t = next;
                    }
                    b.add(c.point(t)?);
                }
            }
        }
    }
    Ok(())
}

fn face_interior_extremes(model: &Model, id: FaceId, b: &mut BoundingBox) -> Result<()> {
    let f = model.face(id)?;
    let s = model.surface(f.surface)?;
    if matches!(
        s,
        SurfaceGeom::Plane(_) | SurfaceGeom::Cylinder(_) | SurfaceGeom::Cone(_)
    ) {
        return Ok(());
    }
    // the parameter box of the loops
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for &l in std::iter::once(&f.outer).chain(&f.holes) {
        for c in &model.loop_(l)?.coedges {
            let (a, z) = c.pcurve.domain();
            for k in 0..=BOX_SAMPLES {
                let p = c
                    .pcurve
                    .point(crate::math::sample_param(a, z, k, BOX_SAMPLES))?;
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
    }
    let n = BOX_SAMPLES;
    let uv = |i: usize, j: usize| {
        DVec2::new(
            lo.x + (hi.x - lo.x) * i as f64 / n as f64,
            lo.y + (hi.y - lo.y) * j as f64 / n as f64,
        )
    };
    let grid: Vec<Vec<DVec3>> = (0..=n)
        .map(|i| {
            (0..=n)
                .map(|j| s.derivatives2_clamped(uv(i, j).x, uv(i, j).y)[0][0])
                .collect()
        })
        .collect();
    // an extreme a hair off a seam is no grid point's interior maximum: on a periodic
    // surface whose loops span a whole period the grid's first and last columns are
    // neighbours, and an extreme found past the box is moved back by the period
    let (pu, pv) = s.periods();
    let wraps = |period: Option<f64>, span: f64| period.filter(|t| span >= t - 1e-12 * t);
    let (wu, wv) = (wraps(pu, hi.x - lo.x), wraps(pv, hi.y - lo.y));
    let neighbour = |k: isize, wrap: bool| -> Option<usize> {
        match k {
            k if k < 0 => wrap.then_some(n - 1),
            k if k > n as isize => wrap.then_some(1),
            k => Some(k as usize),
        }
    };
    let inner = |wrap: bool| if wrap { 0..=n } else { 1..=n - 1 };
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let f = |p: DVec3| sign * p[axis];
            for i in inner(wu.is_some()) {
                for j in inner(wv.is_some()) {
                    let here = f(grid[i][j]);
                    let local = [(-1, 0), (1, 0), (0, -1), (0, 1)].iter().all(|&(a, c)| {
                        match (
                            neighbour(i as isize + a, wu.is_some()),
                            neighbour(j as isize + c, wv.is_some()),
                        ) {
                            (Some(p), Some(q)) => here >= f(grid[p][q]),
                            _ => false,
                        }
                    });
                    if !local {
                        continue;
                    }
                    // Newton on the gradient of the coordinate
                    let mut x = uv(i, j);
                    let mut converged = false;
                    for _ in 0..POLISH_STEPS {
                        let d = s.derivatives2_clamped(x.x, x.y);
                        let g = DVec2::new(d[1][0][axis], d[0][1][axis]);
                        let (a, bb, c) = (d[2][0][axis], d[1][1][axis], d[0][2][axis]);
                        let det = a * c - bb * bb;
                        if det == 0.0 || det.is_nan() {
                            break;
                        }
                        let step = DVec2::new(c * g.x - bb * g.y, a * g.y - bb * g.x) / det;
                        x -= step;
                        if step.length() <= 1e-15 * (hi - lo).length().max(1.0) {
                            converged = true;
                            break;
                        }
                    }
                    for (k, period) in [(0, wu), (1, wv)] {
                        if let Some(t) = period {
                            let (a, z) = (lo[k], hi[k]);
                            if x[k] < a {
                                x[k] += t * ((a - x[k]) / t).ceil();
                            } else if x[k] > z {
                                x[k] -= t * ((x[k] - z) / t).ceil();
                            }
                        }
                    }
                    if converged
                        && x.x >= lo.x
                        && x.x <= hi.x
                        && x.y >= lo.y
                        && x.y <= hi.y
                        && model.classify_uv(id, x)? == Classification::Inside
                    {
                        b.add(s.derivatives2_clamped(x.x, x.y)[0][0]);
                    }
                }
            }
        }
    }
    Ok(())
}
