//! Kept pieces of one surface that share a piece of an operand edge are one face of
//! the result, as OCCT's UnifySameDomain makes them: pieces of one plane with one
//! outward normal (two boxes fused along a face give 6 faces, not 10), and pieces of
//! one periodic face on either side of its seam (a Steinmetz solid's lens cut by its
//! cylinder's seam). Their arcs but the shared ones, on the first piece's surface
//! (moved by whole periods across a seam), are traced into loops again. Pieces that
//! meet along a section edge stay apart: the other operand touches there.

use super::assemble::Kept;
use super::paves::Paves;
use super::split::{trace, Arc, PieceOf, SECTION_PCURVE_SHARE};
use crate::geometry::pcurve_fit::pcurve_on;
use crate::geometry::{
    intersect_surfaces, uv_map, CurveGeom, SurfaceGeom, SurfaceIntersection, UvMap,
};
use crate::math::{nearest_turn, DVec2, DVec3};
use crate::topology::Model;
use crate::Result;
use std::collections::BTreeMap;

/// The kept pieces with those of one surface that meet along an operand edge merged,
/// in the order of the first piece of each.
pub fn merge_same_surface(work: &Model, paves: &Paves, kept: Vec<Kept>) -> Result<Vec<Kept>> {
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
        for a in k.piece.loops.iter().flatten() {
            users.entry(a.of).or_default().push(i);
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
    let mut links: Vec<(usize, usize, PieceOf)> = Vec::new();
    for (&of, u) in &users {
        let (PieceOf::Edge(..), &[i, j]) = (of, u.as_slice()) else {
            continue;
        };
        if i == j || find(&mut root, i) == find(&mut root, j) {
            continue;
        }
        // on one plane with one outward normal, or pieces of one periodic face (across
        // its seam)
        let joins = match (planar[i], planar[j]) {
            (Some((_, ni)), Some((_, nj))) => {
                let surface = |k: usize| -> Result<&SurfaceGeom> {
                    work.surface(work.face(kept[k].piece.source)?.surface)
                };
                let coincident = intersect_surfaces(surface(i)?, surface(j)?, work.tolerance())?
                    == SurfaceIntersection::Coincident;
                ni.dot(nj) > 0.0 && coincident
            }
            (None, None) if kept[i].piece.source == kept[j].piece.source => {
                let s = work.surface(work.face(kept[i].piece.source)?.surface)?;
                kept[i].flip == kept[j].flip && s.periods() != (None, None)
            }
            // pieces of two faces on one curved surface (coaxial cylinders' sides) whose
            // parameters map affinely, with one outward normal
            (None, None) => {
                let side = |k: usize| -> Result<(&SurfaceGeom, bool)> {
                    let f = work.face(kept[k].piece.source)?;
                    Ok((work.surface(f.surface)?, f.reversed != kept[k].flip))
                };
                let ((si, ri), (sj, rj)) = (side(i)?, side(j)?);
                match uv_map(sj, si, work.tolerance().get()) {
                    Some(m) => (ri == rj) != m.turns_over(),
                    None => false,
                }
            }
            _ => false,
        };
        if joins {
            let (a, b) = (find(&mut root, i), find(&mut root, j));
            root[a.max(b)] = a.min(b);
            links.push((i, j, of));
        }
    }
    let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for i in 0..n {
        let r = find(&mut root, i);
        groups.entry(r).or_default().push(i);
    }
    let mut out = Vec::with_capacity(n);
    let shifts = seam_shifts(work, &kept, &links)?;
    let mut kept: Vec<Option<Kept>> = kept.into_iter().map(Some).collect();
    for (_, group) in groups {
        if group.len() == 1 {
            out.extend(kept[group[0]].take());
            continue;
        }
        let offsets: Vec<(UvMap, DVec2)> = group.iter().map(|&i| shifts[i]).collect();
        let members: Vec<Kept> = group.iter().filter_map(|&i| kept[i].take()).collect();
        let target_z = planar[group[0]].map_or(DVec3::Z, |p| p.0);
        out.extend(merge(work, paves, &members, &offsets, target_z)?);
    }
    Ok(out)
}

/// Per kept piece, the map of its parameters onto those of the first piece of its group
/// (the identity on one surface), and the whole periods its arcs then move by to join
/// the pieces it meets across a seam: zero for the first piece, then along the links.
fn seam_shifts(
    work: &Model,
    kept: &[Kept],
    links: &[(usize, usize, PieceOf)],
) -> Result<Vec<(UvMap, DVec2)>> {
    let n = kept.len();
    let mut next: Vec<Vec<(usize, PieceOf)>> = vec![Vec::new(); n];
    for &(i, j, of) in links {
        next[i].push((j, of));
        next[j].push((i, of));
    }
    let use_of = |k: usize, of: PieceOf| -> Option<&Arc> {
        kept[k].piece.loops.iter().flatten().find(|a| a.of == of)
    };
    let surface = |k: usize| -> Result<(crate::topology::SurfaceId, &SurfaceGeom)> {
        let id = work.face(kept[k].piece.source)?.surface;
        Ok((id, work.surface(id)?))
    };
    let mut place: Vec<Option<(UvMap, DVec2)>> = vec![None; n];
    for start in 0..n {
        if place[start].is_some() {
            continue;
        }
        place[start] = Some((UvMap::IDENTITY, DVec2::ZERO));
        let (target_id, target) = surface(start)?;
        let (pu, pv) = target.periods();
        let mut stack = vec![start];
        while let Some(from) = stack.pop() {
            let (map_from, base) = place[from].unwrap_or((UvMap::IDENTITY, DVec2::ZERO));
            for &(to, of) in &next[from] {
                if place[to].is_some() {
                    continue;
                }
                let (Some(a), Some(b)) = (use_of(from, of), use_of(to, of)) else {
                    continue;
                };
                let (id, s) = surface(to)?;
                let map_to = if id == target_id {
                    UvMap::IDENTITY
                } else {
                    match uv_map(s, target, work.tolerance().get()) {
                        Some(m) => m,
                        // planes: their pcurves are fitted again on the first's
                        None => UvMap::IDENTITY,
                    }
                };
                // the two uses run the piece opposite ways: one's start is the other's end
                let d = map_from.apply(a.at(0.0)?) + base - map_to.apply(b.at(1.0)?);
                let turns = DVec2::new(nearest_turn(0.0, d.x, pu), nearest_turn(0.0, d.y, pv));
                place[to] = Some((map_to, turns));
                stack.push(to);
            }
        }
    }
    Ok(place
        .into_iter()
        .map(|s| s.unwrap_or((UvMap::IDENTITY, DVec2::ZERO)))
        .collect())
}

/// How close, in the parameter plane, the ends of two uses of one edge piece must be
/// for them to run one place of it.
const MERGE_PLACE: f64 = 1e-7;

/// The pieces of a group traced as one on the first member's surface.
fn merge(
    work: &Model,
    paves: &Paves,
    members: &[Kept],
    offsets: &[(UvMap, DVec2)],
    target_z: DVec3,
) -> Result<Vec<Kept>> {
    let target = members[0].piece.source;
    let target_surface = work.face(target)?.surface;
    let mut count: BTreeMap<PieceOf, usize> = BTreeMap::new();
    for a in members.iter().flat_map(|m| m.piece.loops.iter().flatten()) {
        *count.entry(a.of).or_default() += 1;
    }
    if count
        .iter()
        .any(|(of, &k)| k > 1 && !matches!(of, PieceOf::Edge(..)))
    {
        // a section between two members: the other operand touches the face there
        return Ok(members.to_vec());
    }
    let mut arcs = Vec::new();
    for (m, &(map, offset)) in members.iter().zip(offsets) {
        let sid = work.face(m.piece.source)?.surface;
        // a plane facing the other way runs the loops the other way round, and so does
        // a curved surface whose parameters map turned over
        let (turned, planar) = match work.surface(sid)? {
            SurfaceGeom::Plane(p) => (p.frame.z().dot(target_z) < 0.0, true),
            _ => (map.turns_over(), false),
        };
        for a in m.piece.loops.iter().flatten() {
            let mut a = a.clone();
            if sid != target_surface && !planar {
                a.pcurve = map.pcurve(&a.pcurve)?.translated(offset)?;
            } else if sid != target_surface {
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
            } else if offset != DVec2::ZERO {
                a.pcurve = a.pcurve.translated(offset)?;
            }
            if turned {
                a.reversed = !a.reversed;
                a.ends = [a.ends[1], a.ends[0]];
            }
            arcs.push(a);
        }
    }
    // an edge piece two members share is inside the merged face where its two uses
    // run one place of the plane both ways; where they lie a period apart (a seam the
    // merged pieces wrap round) it stays, both uses, as the face's seam
    let mut uses: BTreeMap<PieceOf, Vec<usize>> = BTreeMap::new();
    for (i, a) in arcs.iter().enumerate() {
        uses.entry(a.of).or_default().push(i);
    }
    let mut inner = vec![false; arcs.len()];
    for u in uses.values() {
        if let &[i, j] = u.as_slice() {
            let (a, b) = (&arcs[i], &arcs[j]);
            let meets = (a.at(0.0)? - b.at(1.0)?).length() <= MERGE_PLACE
                && (a.at(1.0)? - b.at(0.0)?).length() <= MERGE_PLACE;
            inner[i] = meets;
            inner[j] = meets;
        }
    }
    let arcs: Vec<Arc> = arcs
        .into_iter()
        .zip(inner)
        .filter_map(|(a, inner)| (!inner).then_some(a))
        .collect();
    let n = arcs.len();
    let flip = members[0].flip;
    Ok(trace(work, target, arcs, n)?
        .into_iter()
        .map(|piece| Kept { piece, flip })
        .collect())
}
