//! Refinement: triangles and edges measured against the surface and split where they
//! leave the tolerances, within the face's budget.

use super::*;

/// Refinement passes before giving up on a face (each pass inserts every bad point).
pub(super) const MAX_PASSES: usize = 48;
/// A face's refinement budget: the points it starts with, plus this many per square
/// tolerance of its area. Triangles smaller than the tolerance are never split, so
/// refinement needs fewer (a mesh of equilateral triangles of side `tol / 2` has about
/// 4.6 points per `tol^2`).
pub(super) const POINTS_PER_SQUARE_TOLERANCE: f64 = 16.0;

/// The distance of mesh point `p` from the surface, from the sample `s` at `uv`: its
/// offset along the normal, plus the second-order effect of the offset along the
/// tangent plane on a surface bending by at most `kappa`; where that effect is not
/// negligible, the distance found by projecting onto the surface instead.
pub(super) fn deviation(
    sampler: &Sampler,
    uv: DVec2,
    s: &Sample,
    p: DVec3,
    kappa: f64,
    tol: f64,
) -> f64 {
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
pub(super) fn refine(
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
