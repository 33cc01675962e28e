//! Edges where the result touches itself: a hole tangent to an outer wall leaves a line
//! along which four faces meet (the wall on either side, the hole on either side) and
//! the material on each side thins to nothing. The faces pair up by the side of the
//! line they lie on, each pair bounding one thin wedge of material, and the second
//! pair gets an edge of its own on the same curve and vertices: the shell is then a
//! manifold one, every edge used twice, with the geometry unchanged.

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
        let partner: Vec<usize> = (1..4)
            .filter(|&k| away[0].dot(away[k]) > SAME_SIDE)
            .collect();
        let [k] = partner[..] else { continue };
        let rest: Vec<usize> = (1..4).filter(|&j| j != k).collect();
        if away[rest[0]].dot(away[rest[1]]) <= SAME_SIDE {
            continue;
        }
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
