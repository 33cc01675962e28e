//! Interior points in rows across v whose spacing follows the surface, kept inside the
//! loops and clear of the boundary.

use super::*;

/// Share of the tolerance the sagitta of a chord along a row may use, and across rows.
/// Rows are staggered, so triangles are nearly equilateral and their centroids deviate
/// about 4/3 of their edges' sagitta.
pub(super) const ROW_SHARE: f64 = 0.45;
pub(super) const ACROSS_SHARE: f64 = 0.4;
/// Density samples over the face's parameter box, per direction (plus surface knots).
pub(super) const DENSITY_SAMPLES: usize = 16;
/// Interior points closer to the boundary than this share of the local spacing are
/// dropped (they would make slivers).
pub(super) const MARGIN: f64 = 0.5;
pub(super) struct Row {
    pub(super) v: f64,
    /// Spacing to the neighbouring rows.
    pub(super) spacing: f64,
    pub(super) us: Vec<f64>,
}

/// Interior rows over the parameter box `lo..hi`, their spacing following the surface's
/// normal curvature across and along them, alternate rows shifted by half a step; and
/// the plane map for the triangulation.
pub(super) fn rows(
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
    // on a surface of revolution (u the angle) the densities are the same along u
    let revolved = surface.is_revolved_in_u();
    let across: Vec<f64> = vs
        .iter()
        .enumerate()
        .map(|(j, &v)| {
            if revolved {
                let (along, across, k) = densities(sampler, DVec2::new(us[0], v), o);
                speeds[j].fill((along + floor.x, across + floor.y));
                kappa = kappa.max(k);
                return across;
            }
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
        let along: Vec<f64> = if revolved {
            vec![densities(sampler, DVec2::new(us[0], v), o).0; us.len()]
        } else {
            us.iter()
                .map(|&u| densities(sampler, DVec2::new(u, v), o).0)
                .collect()
        };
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
pub(super) fn inside_points(row: &Row, segments: &[(DVec2, DVec2)], out: &mut Vec<DVec2>) {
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
