//! Kept pieces on one plane, with one outward normal, that share a piece of an edge are
//! one face of the result (two boxes fused along a face give 6 faces, not 10): their
//! arcs but the shared ones, on the first piece's plane, traced into loops again.
//! Pieces that meet along a section edge stay apart: the other operand touches there.

use super::assemble::Kept;
use super::paves::Paves;
use super::split::{trace, PieceOf, SplitFace, SECTION_PCURVE_SHARE};
use crate::geometry::pcurve_fit::pcurve_on;
use crate::geometry::{intersect_surfaces, CurveGeom, SurfaceGeom, SurfaceIntersection};
use crate::math::DVec3;
use crate::topology::Model;
use crate::Result;
use std::collections::BTreeMap;

/// The kept pieces with those on one plane that meet along an edge merged, in the
/// order of the first piece of each.
pub fn merge_coplanar(work: &Model, paves: &Paves, kept: Vec<Kept>) -> Result<Vec<Kept>> {
    let n = kept.len();
    // the planar pieces: their plane's normal and their outward one
    let mut planar: Vec<Option<(DVec3, DVec3)>> = vec![None; n];
    for (i, k) in kept.iter().enumerate() {
        let f = work.face(k.piece.source)?;
        if let SurfaceGeom::Plane(p) = work.surface(f.surface)? {
            let z = p.frame.z();
            planar[i] = Some((z, if f.reversed != k.flip { -z } else { z }));
        }
    }
    let mut users: BTreeMap<PieceOf, Vec<usize>> = BTreeMap::new();
    for (i, k) in kept.iter().enumerate() {
        if planar[i].is_some() {
            for a in k.piece.loops.iter().flatten() {
                users.entry(a.of).or_default().push(i);
            }
        }
    }
    let mut root: Vec<usize> = (0..n).collect();
    fn find(r: &mut [usize], mut k: usize) -> usize {
        while r[k] != k {
            r[k] = r[r[k]];
            k = r[k];
        }
        k
    }
    // along operand edges only: two kept pieces of a plane on either side of a section
    // edge are where the other operand touches it
    for (of, u) in &users {
        let (PieceOf::Edge(..), &[i, j]) = (of, u.as_slice()) else {
            continue;
        };
        let (Some((_, ni)), Some((_, nj))) = (planar[i], planar[j]) else {
            continue;
        };
        if i == j || ni.dot(nj) <= 0.0 || find(&mut root, i) == find(&mut root, j) {
            continue;
        }
        let surface = |k: usize| -> Result<&SurfaceGeom> {
            work.surface(work.face(kept[k].piece.source)?.surface)
        };
        if intersect_surfaces(surface(i)?, surface(j)?, work.tolerance())?
            == SurfaceIntersection::Coincident
        {
            let (a, b) = (find(&mut root, i), find(&mut root, j));
            root[a.max(b)] = a.min(b);
        }
    }
    let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for i in 0..n {
        let r = find(&mut root, i);
        groups.entry(r).or_default().push(i);
    }
    let mut out = Vec::with_capacity(n);
    let mut kept: Vec<Option<Kept>> = kept.into_iter().map(Some).collect();
    for (_, group) in groups {
        if group.len() == 1 {
            out.extend(kept[group[0]].take());
            continue;
        }
        let members: Vec<Kept> = group.iter().filter_map(|&i| kept[i].take()).collect();
        let (target_z, flip) = (planar[group[0]].map_or(DVec3::Z, |p| p.0), members[0].flip);
        for piece in merge(work, paves, &members, target_z)? {
            out.push(Kept { piece, flip });
        }
    }
    Ok(out)
}

/// The pieces of a group traced as one on the first member's plane.
fn merge(work: &Model, paves: &Paves, members: &[Kept], target_z: DVec3) -> Result<Vec<SplitFace>> {
    let target = members[0].piece.source;
    let target_surface = work.face(target)?.surface;
    let mut count: BTreeMap<PieceOf, usize> = BTreeMap::new();
    for a in members.iter().flat_map(|m| m.piece.loops.iter().flatten()) {
        *count.entry(a.of).or_default() += 1;
    }
    let mut arcs = Vec::new();
    for m in members {
        let sid = work.face(m.piece.source)?.surface;
        let SurfaceGeom::Plane(p) = work.surface(sid)? else {
            continue;
        };
        // a plane facing the other way runs the loops the other way round
        let turned = p.frame.z().dot(target_z) < 0.0;
        for a in m.piece.loops.iter().flatten() {
            if count[&a.of] > 1 {
                continue;
            }
            let mut a = a.clone();
            if sid != target_surface {
                let curve: &CurveGeom = match a.of {
                    PieceOf::Edge(e, _) | PieceOf::PoleSpan(e, ..) => {
                        work.curve(work.edge(e)?.curve)?
                    }
                    PieceOf::Section(k) => &paves.sections[k].0.curve,
                };
                a.pcurve = pcurve_on(
                    work.surface(target_surface)?,
                    curve,
                    a.range,
                    SECTION_PCURVE_SHARE * work.tolerance().get(),
                )?;
            }
            if turned {
                a.reversed = !a.reversed;
                a.ends = [a.ends[1], a.ends[0]];
            }
            arcs.push(a);
        }
    }
    let n = arcs.len();
    trace(work, target, arcs, n)
}
