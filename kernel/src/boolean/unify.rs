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
use crate::geometry::{intersect_surfaces, CurveGeom, SurfaceGeom, SurfaceIntersection};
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
            (None, None) => {
                let same =
                    kept[i].piece.source == kept[j].piece.source && kept[i].flip == kept[j].flip;
                let s = work.surface(work.face(kept[i].piece.source)?.surface)?;
                same && s.periods() != (None, None)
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
        let offsets: Vec<DVec2> = group.iter().map(|&i| shifts[i]).collect();
        let members: Vec<Kept> = group.iter().filter_map(|&i| kept[i].take()).collect();
        let target_z = planar[group[0]].map_or(DVec3::Z, |p| p.0);
        out.extend(merge(work, paves, &members, &offsets, target_z)?);
    }
    Ok(out)
}

/// Per kept piece, the whole periods its arcs move by to join the pieces it meets
/// across a seam: zero for the first piece of each group, then along the links.
fn seam_shifts(
    work: &Model,
    kept: &[Kept],
    links: &[(usize, usize, PieceOf)],
) -> Result<Vec<DVec2>> {
    let n = kept.len();
    let mut next: Vec<Vec<(usize, PieceOf)>> = vec![Vec::new(); n];
    for &(i, j, of) in links {
        next[i].push((j, of));
        next[j].push((i, of));
    }
    let use_of = |k: usize, of: PieceOf| -> Option<&Arc> {
        kept[k].piece.loops.iter().flatten().find(|a| a.of == of)
    };
    let mut shift: Vec<Option<DVec2>> = vec![None; n];
    for start in 0..n {
        if shift[start].is_some() {
            continue;
        }
        shift[start] = Some(DVec2::ZERO);
        let mut stack = vec![start];
        while let Some(from) = stack.pop() {
            let base = shift[from].unwrap_or(DVec2::ZERO);
            for &(to, of) in &next[from] {
                if shift[to].is_some() {
                    continue;
                }
                let (Some(a), Some(b)) = (use_of(from, of), use_of(to, of)) else {
                    continue;
                };
                // the two uses run the piece opposite ways: one's start is the other's end
                let d = a.at(0.0)? - b.at(1.0)?;
                let s = work.surface(work.face(kept[from].piece.source)?.surface)?;
                let (pu, pv) = s.periods();
                let turns = DVec2::new(nearest_turn(0.0, d.x, pu), nearest_turn(0.0, d.y, pv));
                shift[to] = Some(base + turns);
                stack.push(to);
            }
        }
    }
    Ok(shift
        .into_iter()
        .map(|s| s.unwrap_or(DVec2::ZERO))
        .collect())
}

/// The pieces of a group traced as one on the first member's surface.
fn merge(
    work: &Model,
    paves: &Paves,
    members: &[Kept],
    offsets: &[DVec2],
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
    for (m, &offset) in members.iter().zip(offsets) {
        let sid = work.face(m.piece.source)?.surface;
        // a plane facing the other way runs the loops the other way round
        let turned = match work.surface(sid)? {
            SurfaceGeom::Plane(p) => p.frame.z().dot(target_z) < 0.0,
            _ => false,
        };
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
    let n = arcs.len();
    let flip = members[0].flip;
    Ok(trace(work, target, arcs, n)?
        .into_iter()
        .map(|piece| Kept { piece, flip })
        .collect())
}
