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
    let estimate = |s: &Sample| {
        let d = p - s.point;
        let dn = d.dot(s.normal);
        let second = 0.5 * kappa * (d - s.normal * dn).length_squared();
        (dn.abs() + second, second <= 0.05 * tol)
    };
    let (first, close) = estimate(s);
    if close {
        return first;
    }
    // a large offset along the surface (a thin triangle, or an uneven parametrization):
    // a step towards the nearest point first, and only then a proper projection
    let (near, s) = sampler.foot_step(p, uv);
    let (second, close) = estimate(&s);
    if close {
        return first.min(second);
    }
    sampler.distance_from(p, near).min(first).min(second)
}

/// What a triangle or edge was found to be, stamped with the corners it had then:
/// spade keeps a face's or edge's handle through flips, so a handle whose corners
/// changed is a new triangle (or edge) and is measured again.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    Unmeasured,
    /// Within the tolerances.
    Good,
    /// Kept beyond the angle: smaller than the tolerance, or beside an edge that is.
    Waived,
    /// Outside the tolerances: its point is inserted this pass.
    Bad,
}

#[derive(Debug, Clone, Copy)]
struct Stamp<K> {
    corners: K,
    verdict: Verdict,
    /// The pass that last queued or measured it (edges: queued its midpoint; faces:
    /// listed it), so it is not done twice in one pass.
    pass: usize,
}

impl<K: Copy + PartialEq> Stamp<K> {
    fn unmeasured(corners: K) -> Self {
        Stamp {
            corners,
            verdict: Verdict::Unmeasured,
            pass: usize::MAX,
        }
    }

    /// The verdict, if it was given to these corners.
    fn of(&self, corners: K) -> Verdict {
        if self.corners == corners {
            self.verdict
        } else {
            Verdict::Unmeasured
        }
    }
}

type FaceHandle = FixedFaceHandle<spade::handles::InnerTag>;

/// A triangle's worst edge so far: its score, its handle's index, its corners, and its
/// midpoint (in uv, with the surface sample there).
type WorstEdge = (f64, usize, (u32, u32), (DVec2, Sample));

/// Sorted corner ids: the same triangle whichever corner spade lists first.
fn face_key(ids: [u32; 3]) -> [u32; 3] {
    let [a, b, c] = ids;
    let (a, b) = (a.min(b), a.max(b));
    let (b, c) = (b.min(c), b.max(c));
    let (a, b) = (a.min(b), a.max(b));
    [a, b, c]
}

fn grow<K: Copy + PartialEq>(stamps: &mut Vec<Stamp<K>>, n: usize, none: K) {
    if stamps.len() < n {
        stamps.resize(n, Stamp::unmeasured(none));
    }
}

/// Refines the triangulation until every triangle's centroid and edge midpoints are
/// within the tolerances, in passes: each pass measures the triangles that are new
/// since the last (all of them at first) and inserts every bad point. Every triangle an
/// insertion makes has the new point as a corner, so after a pass the triangles to
/// measure are those around the inserted points, and any bad one that survived.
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
    let mut area = 0.0;
    let mut listed: Vec<FaceHandle> = Vec::new();
    for t in cdt.inner_faces() {
        if t.data().0 {
            continue;
        }
        let [a, b, c] = t.vertices().map(|v| vx.points[v.data().id as usize]);
        area += 0.5 * (b - a).cross(c - a).length();
        listed.push(t.fix());
    }
    let start = vx.uv.len();
    let budget = (start as f64
        + POINTS_PER_SQUARE_TOLERANCE * area / (o.tolerance.get() * o.tolerance.get()))
    .min(MAX_FACE_POINTS as f64) as usize;
    let mut work = RefineWork {
        budget: budget.saturating_sub(start),
        ..RefineWork::default()
    };
    const NO_FACE: [u32; 3] = [u32::MAX; 3];
    const NO_EDGE: (u32, u32) = (u32::MAX, u32::MAX);
    let mut faces: Vec<Stamp<[u32; 3]>> = Vec::new();
    let mut edges: Vec<Stamp<(u32, u32)>> = Vec::new();
    let mut inserts: Vec<(DVec2, Sample)> = Vec::new();
    let mut bad: Vec<(FaceHandle, [u32; 3])> = Vec::new();
    let mut inserted: Vec<spade::handles::FixedVertexHandle> = Vec::new();
    let mut pass = 0usize;
    loop {
        grow(&mut faces, cdt.num_all_faces(), NO_FACE);
        grow(&mut edges, cdt.num_undirected_edges(), NO_EDGE);
        inserts.clear();
        bad.clear();
        let mut worst_dev: f64 = 0.0;
        for &h in &listed {
            let t = cdt.face(h);
            let ids = t.vertices().map(|v| v.data().id);
            let key = face_key(ids);
            let stamp = &mut faces[h.index()];
            if stamp.of(key) != Verdict::Unmeasured && stamp.pass == pass {
                continue;
            }
            *stamp = Stamp {
                corners: key,
                verdict: Verdict::Good,
                pass,
            };
            // two corners on one pole: no area, dropped from the output
            let g = ids.map(|i| vx.global[i as usize]);
            if g[0].is_some() && (g[0] == g[1] || g[0] == g[2]) || g[1].is_some() && g[1] == g[2] {
                continue;
            }
            // the worst interior edge first: splitting it fixes both triangles beside it
            let mut worst: Option<WorstEdge> = None;
            let mut edge_waived = false;
            for e in t.adjacent_edges() {
                if e.is_constraint_edge() {
                    continue;
                }
                let (a, b) = (e.from().data().id, e.to().data().id);
                let ek = (a.min(b), a.max(b));
                let ei = e.as_undirected().fix().index();
                match edges[ei].of(ek) {
                    Verdict::Good => continue,
                    Verdict::Waived => {
                        edge_waived = true;
                        continue;
                    }
                    _ => {}
                }
                let (ia, ib) = (a as usize, b as usize);
                let cos = vx.normals[ia].dot(vx.normals[ib]);
                if (vx.points[ia] - vx.points[ib]).length() <= tol {
                    let verdict = if cos < cos_max {
                        edge_waived = true;
                        Verdict::Waived
                    } else {
                        Verdict::Good
                    };
                    edges[ei] = Stamp {
                        corners: ek,
                        verdict,
                        pass,
                    };
                    continue;
                }
                // the midpoint in the triangulation plane, so inserting it splits the edge
                let at = || {
                    let (pa, pb) = (e.from().position(), e.to().position());
                    let uv = plane.unmap(Point2::new(0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y)));
                    (uv, sampler.sample(uv))
                };
                let mid = 0.5 * (vx.points[ia] + vx.points[ib]);
                let (dev, sampled) = match sampler.nearest(mid) {
                    Some((dev, _)) => (dev, None),
                    None => {
                        let (uv, s) = at();
                        (deviation(sampler, uv, &s, mid, kappa, tol), Some((uv, s)))
                    }
                };
                // beside a loose edge, the distance its points are placed off the surface
                let allowed = tol + vx.offset[ia].max(vx.offset[ib]);
                if dev > allowed || cos < cos_max {
                    worst_dev = worst_dev.max(dev);
                    let score = dev / allowed + (1.0 - cos) / (1.0 - cos_max);
                    if worst.as_ref().is_none_or(|w| score > w.0) {
                        worst = Some((score, ei, ek, sampled.unwrap_or_else(at)));
                    }
                } else {
                    edges[ei] = Stamp {
                        corners: ek,
                        verdict: Verdict::Good,
                        pass,
                    };
                }
            }
            if let Some((_, ei, ek, midpoint)) = worst {
                faces[h.index()].verdict = Verdict::Bad;
                bad.push((h, key));
                // unless the triangle across it queued it: splitting it splits this one
                let queued = edges[ei].of(ek) == Verdict::Bad && edges[ei].pass == pass;
                if !queued {
                    edges[ei] = Stamp {
                        corners: ek,
                        verdict: Verdict::Bad,
                        pass,
                    };
                    inserts.push(midpoint);
                }
                continue;
            }
            let [a, b, c] = ids.map(|i| i as usize);
            let (pa, pb, pc) = (vx.points[a], vx.points[b], vx.points[c]);
            let size = (pb - pa)
                .length()
                .max((pc - pb).length())
                .max((pa - pc).length());
            // the centroid in the triangulation plane, so inserting it splits the triangle
            let at = || {
                let [qa, qb, qc] = t.positions();
                let uv = plane.unmap(Point2::new(
                    (qa.x + qb.x + qc.x) / 3.0,
                    (qa.y + qb.y + qc.y) / 3.0,
                ));
                (uv, sampler.sample(uv))
            };
            let centroid = (pa + pb + pc) / 3.0;
            let (dev, normal, sampled) = match sampler.nearest(centroid) {
                Some((dev, normal)) => (dev, normal, None),
                None => {
                    let (uv, s) = at();
                    let dev = deviation(sampler, uv, &s, centroid, kappa, tol);
                    (dev, s.normal, Some((uv, s)))
                }
            };
            let cos = [a, b, c]
                .iter()
                .map(|&i| vx.normals[i].dot(normal))
                .fold(1.0, f64::min);
            // a triangle facing against the surface is folded over: split it too
            let facing = (pb - pa).cross(pc - pa).dot(normal) * if flip { -1.0 } else { 1.0 };
            let folded = facing <= 0.0;
            let allowed = tol + vx.offset[a].max(vx.offset[b]).max(vx.offset[c]);
            let is_bad = dev > allowed || cos < cos_max || folded;
            let verdict = if is_bad && !folded && size <= tol {
                // below the tolerance in size: splitting further cannot help the normals
                // meet, and the distance is met already (a folded triangle is split
                // whatever its size: it would overlap its neighbours)
                Verdict::Waived
            } else if is_bad {
                worst_dev = worst_dev.max(dev);
                inserts.push(sampled.unwrap_or_else(at));
                bad.push((h, key));
                Verdict::Bad
            } else if edge_waived {
                Verdict::Waived
            } else {
                Verdict::Good
            };
            faces[h.index()].verdict = verdict;
        }
        if inserts.is_empty() {
            work.angle_waived = cdt
                .inner_faces()
                .filter(|t| {
                    !t.data().0
                        && faces[t.fix().index()].of(face_key(t.vertices().map(|v| v.data().id)))
                            == Verdict::Waived
                })
                .count();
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
        inserted.clear();
        for &(uv, s) in &inserts {
            let id = vx.push(None, uv, s.point, s.normal);
            let v = cdt
                .insert(Node {
                    uv: plane.map(uv),
                    id,
                })
                .map_err(|e| err(face, format!("inserting a refinement point failed: {e:?}")))?;
            inserted.push(v);
        }
        pass += 1;
        // the triangles made by this pass's insertions, and any bad one still standing
        listed.clear();
        for &v in &inserted {
            for e in cdt.vertex(v).out_edges() {
                if let Some(t) = e.face().as_inner() {
                    if !t.data().0 {
                        listed.push(t.fix());
                    }
                }
            }
        }
        for &(h, key) in &bad {
            if face_key(cdt.face(h).vertices().map(|v| v.data().id)) == key {
                listed.push(h);
            }
        }
    }
}
