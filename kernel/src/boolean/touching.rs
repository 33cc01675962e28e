//! Edges where the result touches itself: a hole tangent to an outer wall leaves a line
//! along which four faces meet (the wall on either side, the hole on either side) and
//! the material on each side thins to nothing; two blocks fused along an edge leave
//! four faces there too, each block's two bounding a wedge of its material. The faces
//! pair up, each pair bounding one wedge of material, and the second pair gets an edge
//! of its own on the same curve and vertices: the shell is then a manifold one, every
//! edge used twice, with the geometry unchanged.

use crate::math::DVec3;
use crate::topology::{EdgeId, FaceId, LoopId, Model};
use crate::Result;
use std::collections::BTreeMap;

/// Sine above which two faces' directions away from an edge agree: the faces of one
/// pair share the tangent plane and leave the edge on one side, the other pair on the
/// opposite side.
const SAME_SIDE: f64 = 0.5;

/// One face's use of an edge: the loop, the index of the coedge in it, and the face.
#[derive(Clone, Copy)]
struct Use {
    face: FaceId,
    at: (LoopId, usize),
}

/// Gives each pair of faces touching along an edge of `faces` its own edge there.
pub(super) fn separate_touching_pairs(out: &mut Model, faces: &[FaceId]) -> Result<()> {
    let mut uses: BTreeMap<EdgeId, Vec<Use>> = BTreeMap::new();
    for &f in faces {
        let face = out.face(f)?;
        for &l in std::iter::once(&face.outer).chain(&face.holes) {
            for (i, c) in out.loop_(l)?.coedges.iter().enumerate() {
                uses.entry(c.edge).or_default().push(Use {
                    face: f,
                    at: (l, i),
                });
            }
        }
    }
    for (edge, us) in uses {
        if us.len() != 4 {
            continue;
        }
        let mut away = Vec::with_capacity(4);
        for u in &us {
            away.push(direction_into(out, edge, *u)?);
        }
        let Some(d) = away.iter().map(|d| d.length()).reduce(f64::min) else {
            continue;
        };
        if d.is_nan() || d == 0.0 {
            continue;
        }
        let Some(rest) = tangent_pairs(&away).or(wedge_pairs(out, edge, &us, &away)?) else {
            continue;
        };
        let e = out.edge(edge)?.clone();
        let copy = out.add_edge(e.curve, e.range, e.start, e.end)?;
        if e.tolerance > out.tolerance().get() {
            out.widen_edge_tolerance(copy, e.tolerance)?;
        }
        for j in rest {
            let (l, i) = us[j].at;
            out.loop_mut(l)?.coedges[i].edge = copy;
        }
    }
    Ok(())
}

/// The pairs of a tangent contact: the faces leaving the edge on one side share its
/// tangent plane; the two uses that are not the first's pair.
fn tangent_pairs(away: &[DVec3]) -> Option<Vec<usize>> {
    let partner: Vec<usize> = (1..4)
        .filter(|&k| away[0].dot(away[k]) > SAME_SIDE)
        .collect();
    let [k] = partner[..] else { return None };
    let rest: Vec<usize> = (1..4).filter(|&j| j != k).collect();
    (away[rest[0]].dot(away[rest[1]]) > SAME_SIDE).then_some(rest)
}

/// The pairs of faces meeting at an angle: in their order round the edge, wedges of
/// material and of empty space alternate, and each face's outward normal points out of
/// its wedge of material; the two uses that do not bound the first's wedge.
fn wedge_pairs(
    out: &Model,
    edge: EdgeId,
    us: &[Use],
    away: &[DVec3],
) -> Result<Option<Vec<usize>>> {
    let e = out.edge(edge)?;
    let t = 0.5 * (e.range.0 + e.range.1);
    let along = out.curve(e.curve)?.derivatives2(t)?[1].normalize_or_zero();
    let x = away[0];
    let y = along.cross(x);
    let angle = |d: DVec3| d.dot(y).atan2(d.dot(x)).rem_euclid(std::f64::consts::TAU);
    let mut order: Vec<usize> = (0..4).collect();
    order.sort_by(|&i, &j| angle(away[i]).total_cmp(&angle(away[j])));
    // distinct directions, else the order is not defined
    for w in 0..4 {
        let (i, j) = (order[w], order[(w + 1) % 4]);
        if away[i].cross(away[j]).length() <= SAME_SIDE * 1e-3 && away[i].dot(away[j]) > 0.0 {
            return Ok(None);
        }
    }
    // per face: whether its material lies toward the next face round the edge. A face
    // leaves the edge to the left of its coedge about the surface's own normal n
    // (`direction_into`), so the edge's direction crossed with that way out is n, or
    // -n where the coedge runs against the edge; the outward normal is -n on a
    // reversed face: the material lies ahead where exactly one of the two is reversed
    let mut ahead = [false; 4];
    for (w, &i) in order.iter().enumerate() {
        let (l, k) = us[i].at;
        ahead[w] = out.face(us[i].face)?.reversed != out.loop_(l)?.coedges[k].reversed;
    }
    // faces 0 and 1 of the order bound one wedge, 2 and 3 the other, or 1 and 2 and
    // 3 and 0: the material side of each must agree
    let wedge = if ahead[0] && !ahead[1] && ahead[2] && !ahead[3] {
        [order[0], order[1]]
    } else if !ahead[0] && ahead[1] && !ahead[2] && ahead[3] {
        [order[1], order[2]]
    } else {
        return Ok(None);
    };
    // the two uses outside the first use's wedge
    Ok(Some(if wedge.contains(&0) {
        (0..4).filter(|j| !wedge.contains(j)).collect()
    } else {
        wedge.to_vec()
    }))
}

/// The unit direction, at the middle of the edge, in which the face leaves it: across
/// the edge in the face's tangent plane.
fn direction_into(out: &Model, edge: EdgeId, u: Use) -> Result<DVec3> {
    let e = out.edge(edge)?;
    let t = 0.5 * (e.range.0 + e.range.1);
    let along = out.curve(e.curve)?.derivatives2(t)?[1];
    let face = out.face(u.face)?;
    let (l, i) = u.at;
    let c = &out.loop_(l)?.coedges[i];
    let uv = c.pcurve.point(t)?;
    // the loops run counter-clockwise about the surface's own normal whichever way
    // the face faces, so the face lies to the left of the coedge about that normal
    let n = out.surface(face.surface)?.parametric().normal(uv.x, uv.y)?;
    let forward = if c.reversed { -along } else { along };
    Ok(n.cross(forward).normalize_or_zero())
}
