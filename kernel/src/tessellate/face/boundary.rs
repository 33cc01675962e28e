//! The face's boundary points, from the shared edge discretizations through the
//! pcurves: a vertex's stutter of near-equal points merged, poles spread over a row.

use super::*;

#[derive(Debug, Clone, Copy)]
pub(super) struct BoundaryPoint {
    pub(super) uv: DVec2,
    pub(super) global: u32,
    pub(super) point: DVec3,
    /// The segment to the next point is a pole (a degenerate edge).
    pub(super) pole: bool,
    /// How far off the surface the model lets the point be: its edge's tolerance, at a
    /// vertex the wider of that and the vertex's.
    pub(super) slack: f64,
}

/// The loops as closed polygons of boundary points, outer first.
pub(super) fn boundary(
    model: &Model,
    face: FaceId,
    edges: &[Option<EdgeSamples>],
    ids: &[EdgeIds],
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
                    global: g.at(k, n),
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

/// Share of the tolerance within which a vertex's repeated uv points are one point.
pub(super) const VERTEX_STUTTER: f64 = 0.01;

/// Whether two boundary points are one: the same vertex, the surface moving between
/// their uv (bounded by the speeds at one) by less than the vertex's slack or a
/// hundredth of the tolerance.
pub(super) fn one_point(
    sampler: &Sampler,
    a: &BoundaryPoint,
    b: &BoundaryPoint,
    tolerance: f64,
) -> bool {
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
pub(super) fn merge_vertex_stutter(
    loops: &mut [Vec<BoundaryPoint>],
    sampler: &Sampler,
    tolerance: f64,
) {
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
pub(super) fn expand_poles(loops: &mut [Vec<BoundaryPoint>], rows: &[(f64, Vec<DVec2>)]) {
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
