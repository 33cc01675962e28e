//! Faces split along their section edges, in the parameter plane: the face's boundary
//! edges cut at their paves (run the way the face's loops run them) and each section
//! edge on the face in both directions make a graph of arcs between uv nodes; walking
//! it with the face on the left, turning at each node to the arc next clockwise from
//! the way back, traces the loops of the pieces. Loops that run counter-clockwise are
//! outer loops; the clockwise ones are holes, each given to the smallest outer loop of
//! another part of the graph that holds it (nesting, not the stored winding, decides).
//! A vertex on a seam or a pole is one node per place it has in the plane.

use super::paves::{EdgePiece, EdgePieceId, Paves, VertexRef};
use super::section::inside_face;
use crate::geometry::pcurve_fit::{pcurve_box, pcurve_on};
use crate::geometry::{CurveGeom, Pcurve, SurfaceGeom};
use crate::math::{nearest_turn, DVec2};
use crate::topology::{
    check, classify_in_polylines, loop_points, loop_signed_area, Classification, EdgeId, FaceId,
    Model, PcurveUse,
};
use crate::{Error, Result};
use std::collections::BTreeSet;
use std::f64::consts::TAU;

/// What a piece of a split face's boundary runs along.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum PieceOf {
    /// The operand edge between its `k`-th and `k + 1`-th pave (its ends count).
    Edge(EdgeId, usize),
    /// The section edge with this index in [`Paves::sections`].
    Section(usize),
    /// A span of a pole's point edge (its `k`-th piece) between the places in the
    /// plane where edges reach the pole: the `j`-th from the piece's start.
    PoleSpan(EdgeId, usize, usize),
}

/// One use of a piece by a loop of a split face.
#[derive(Debug, Clone, PartialEq)]
pub struct Arc {
    /// The piece.
    pub of: PieceOf,
    /// The piece's range of its 3D curve's parameter.
    pub range: (f64, f64),
    /// Whether the loop runs it from `range.1` to `range.0`.
    pub reversed: bool,
    /// The piece on this face, parametrized like its 3D curve.
    pub pcurve: Pcurve,
    /// Its vertices where the loop enters and leaves it.
    pub ends: [VertexRef; 2],
}

impl Arc {
    fn pcurve_use(&self) -> PcurveUse<'_> {
        PcurveUse {
            curve: &self.pcurve,
            range: self.range,
            reversed: self.reversed,
        }
    }

    /// The pcurve's parameter at `s` of the way along, as the loop runs it.
    fn parameter(&self, s: f64) -> f64 {
        let (a, b) = self.range;
        let s = if self.reversed { 1.0 - s } else { s };
        let (d0, d1) = self.pcurve.domain();
        (a + (b - a) * s).clamp(d0, d1)
    }

    /// The uv point at `s` of the way along it (0 where the loop enters it).
    pub fn at(&self, s: f64) -> Result<DVec2> {
        self.pcurve.point(self.parameter(s))
    }

    /// The unit uv direction the loop runs it in at `s` of the way along.
    fn direction(&self, s: f64) -> Result<DVec2> {
        let d = self.pcurve.derivatives(self.parameter(s), 1)?[1];
        let d = if self.reversed { -d } else { d };
        Ok(d.normalize_or_zero())
    }
}

/// A piece of a split face: the face it came from and its loops, the outer one first.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitFace {
    /// The operand face it is part of.
    pub source: FaceId,
    /// Its loops, outer first.
    pub loops: Vec<Vec<Arc>>,
}

impl SplitFace {
    /// Its loops as the pcurve uses the trim classification takes.
    pub fn pcurve_uses(&self) -> Vec<Vec<PcurveUse<'_>>> {
        self.loops
            .iter()
            .map(|l| l.iter().map(Arc::pcurve_use).collect())
            .collect()
    }
}

fn unsupported(face: FaceId, why: &'static str) -> Error {
    Error::UnsupportedFace {
        face: face.index(),
        what: "splitting a face along its section edges",
        why,
    }
}

/// How close, in model tolerances, a section edge's fitted pcurve follows it: far
/// inside the tolerance, so the exact area and volume of the pieces (integrated over
/// their uv regions) are not limited by the fit.
pub(super) const SECTION_PCURVE_SHARE: f64 = 1e-4;

/// The pcurve on `face` of the piece `range` of `curve` (a section or another operand's
/// edge), moved by whole periods so that its middle lies in the face's parameter box,
/// whose lower corner is `lo`: fitted, or a traced section's own (`given`).
fn pcurve_in_box(
    model: &Model,
    face: FaceId,
    curve: &CurveGeom,
    range: (f64, f64),
    given: Option<&Pcurve>,
    lo: DVec2,
) -> Result<Pcurve> {
    let s = model.surface(model.face(face)?.surface)?;
    let pc = match given {
        Some(p) => p.clone(),
        None => fitted(model, face, s, curve, range)?,
    };
    let mid = pc.point(0.5 * (range.0 + range.1))?;
    let (pu, pv) = s.periods();
    let shift = |x: f64, lo: f64, p: Option<f64>| match p {
        // the slack keeps a middle on the box's lower side from going a period up
        Some(p) => -p * ((x - lo + 1e-9 * p) / p).floor(),
        None => 0.0,
    };
    let d = DVec2::new(shift(mid.x, lo.x, pu), shift(mid.y, lo.y, pv));
    if d == DVec2::ZERO {
        Ok(pc)
    } else {
        pc.translated(d)
    }
}

/// The pcurve of a piece of a curve on the face's surface, to a share of the tolerance.
fn fitted(
    model: &Model,
    face: FaceId,
    s: &SurfaceGeom,
    curve: &CurveGeom,
    range: (f64, f64),
) -> Result<Pcurve> {
    pcurve_on(
        s,
        curve,
        range,
        SECTION_PCURVE_SHARE * model.tolerance().get(),
    )
    .map_err(|e| match e {
        Error::NoPcurve { .. } => Error::UnsupportedFace {
            face: face.index(),
            what: "the pcurve of a section edge",
            why: "no spline through the section's parameters reached the fit (a pole near it)",
        },
        other => other,
    })
}

/// The arc of a piece of a second operand edge that coincides with a first operand
/// edge's piece: on that piece, its pcurve on the face moved by whole periods to where
/// the arc's was.
fn as_coincident(model: &Model, paves: &Paves, face: FaceId, arc: Arc) -> Result<Arc> {
    let PieceOf::Edge(e, k) = arc.of else {
        return Ok(arc);
    };
    let Some(&((e2, k2), same)) = paves.coincident.get(&(e, k)) else {
        return Ok(arc);
    };
    let s = model.surface(model.face(face)?.surface)?;
    let (range, ends) = paves.edge_pieces(model, e2)?[k2];
    let reversed = if same { arc.reversed } else { !arc.reversed };
    let curve = model.curve(model.edge(e2)?.curve)?;
    let mut out = Arc {
        of: PieceOf::Edge(e2, k2),
        range,
        reversed,
        pcurve: fitted(model, face, s, curve, range)?,
        ends: if reversed { [ends[1], ends[0]] } else { ends },
    };
    let d = arc.at(0.0)? - out.at(0.0)?;
    let (pu, pv) = s.periods();
    let shift = DVec2::new(nearest_turn(0.0, d.x, pu), nearest_turn(0.0, d.y, pv));
    if shift != DVec2::ZERO {
        out.pcurve = out.pcurve.translated(shift)?;
    }
    Ok(out)
}

/// A place of a vertex in the face's parameter plane.
struct Node {
    vertex: VertexRef,
    uv: DVec2,
}

/// Splits `face` of `model` along the section edges `sections` (indices into
/// `paves.sections`) into its pieces.
pub fn split_face(
    model: &Model,
    paves: &Paves,
    face: FaceId,
    sections: &[usize],
) -> Result<Vec<SplitFace>> {
    let f = model.face(face)?;
    let mut arcs: Vec<Arc> = Vec::new();
    for &l in std::iter::once(&f.outer).chain(&f.holes) {
        for c in &model.loop_(l)?.coedges {
            let mut pieces: Vec<(usize, EdgePiece)> = paves
                .edge_pieces(model, c.edge)?
                .into_iter()
                .enumerate()
                .collect();
            if c.reversed {
                pieces.reverse();
            }
            for (k, (range, ends)) in pieces {
                let arc = Arc {
                    of: PieceOf::Edge(c.edge, k),
                    range,
                    reversed: c.reversed,
                    pcurve: c.pcurve.clone(),
                    ends: if c.reversed { [ends[1], ends[0]] } else { ends },
                };
                arcs.push(as_coincident(model, paves, face, arc)?);
            }
        }
    }
    // the arcs of a section come in twins: index i and i ^ 1 from here on
    let first_section = arcs.len();
    let foreign = paves.foreign.get(&face).map(Vec::as_slice).unwrap_or(&[]);
    let mut lo = DVec2::splat(f64::INFINITY);
    if !sections.is_empty() || !foreign.is_empty() {
        for c in &model.loop_(f.outer)?.coedges {
            lo = lo.min(pcurve_box(&c.pcurve, model.edge(c.edge)?.range)?.0);
        }
    }
    let mut twins = |of: PieceOf, range: (f64, f64), pcurve: Pcurve, ends: [VertexRef; 2]| {
        for reversed in [false, true] {
            arcs.push(Arc {
                of,
                range,
                reversed,
                pcurve: pcurve.clone(),
                ends: if reversed { [ends[1], ends[0]] } else { ends },
            });
        }
    };
    for &s in sections {
        let (sec, ends) = &paves.sections[s];
        let given = sec
            .pcurves
            .as_ref()
            .map(|p| if face == sec.faces.0 { &p[0] } else { &p[1] });
        let pcurve = pcurve_in_box(model, face, &sec.curve, sec.range, given, lo)?;
        twins(PieceOf::Section(s), sec.range, pcurve, *ends);
    }
    if !foreign.is_empty() {
        // the other operand's pieces inside the face; those on its boundary are its own
        let on_boundary: BTreeSet<EdgePieceId> = paves
            .coincident
            .iter()
            .flat_map(|(&k, &(v, _))| [k, v])
            .collect();
        for &e in foreign {
            let curve = model.curve(model.edge(e)?.curve)?;
            for (k, (range, ends)) in paves.edge_pieces(model, e)?.into_iter().enumerate() {
                if on_boundary.contains(&(e, k))
                    || !inside_face(model, face, curve.point(0.5 * (range.0 + range.1))?)?
                {
                    continue;
                }
                let pcurve = pcurve_in_box(model, face, curve, range, None, lo)?;
                twins(PieceOf::Edge(e, k), range, pcurve, ends);
            }
        }
    }
    let (arcs, first_section) = split_poles(model, arcs, first_section)?;
    trace(model, face, arcs, first_section)
}

/// How close, in the parameter plane, two ends must be to be one place of a pole.
const POLE_PLACE: f64 = 1e-9;

/// The face's own arcs along a pole (a point edge, a line in the plane) cut where the
/// other arcs reach the pole, so each piece's loop runs only its own span of it; and
/// where the twins start now.
fn split_poles(model: &Model, arcs: Vec<Arc>, first_section: usize) -> Result<(Vec<Arc>, usize)> {
    let mut out = Vec::with_capacity(arcs.len());
    let mut added = 0;
    for (i, a) in arcs.iter().enumerate() {
        let PieceOf::Edge(e, k) = a.of else {
            out.push(a.clone());
            continue;
        };
        let line = a.pcurve.as_line();
        let (Some((o, d)), true) = (line, i < first_section && check::is_degenerate(model, e)?)
        else {
            out.push(a.clone());
            continue;
        };
        let (r0, r1) = a.range;
        let mut cuts = Vec::new();
        for b in &arcs[first_section..] {
            for (s, v) in [(0.0, b.ends[0]), (1.0, b.ends[1])] {
                if v != a.ends[0] {
                    continue;
                }
                let q = b.at(s)?;
                let t = (q - o).dot(d) / d.length_squared();
                let gap = (o + d * t - q).length();
                let inside = t > r0.min(r1) + POLE_PLACE && t < r0.max(r1) - POLE_PLACE;
                if gap <= POLE_PLACE && inside {
                    cuts.push(t);
                }
            }
        }
        if cuts.is_empty() {
            out.push(a.clone());
            continue;
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|x, y| (*x - *y).abs() <= POLE_PLACE);
        let mut bounds = vec![r0];
        bounds.extend(cuts);
        bounds.push(r1);
        added += bounds.len() - 2;
        for (j, w) in bounds.windows(2).enumerate() {
            out.push(Arc {
                of: PieceOf::PoleSpan(e, k, j),
                range: (w[0], w[1]),
                ..a.clone()
            });
        }
    }
    Ok((out, first_section + added))
}

/// The pieces of `face` whose boundaries the arcs make: the face's own (each one way),
/// then from `first_section` on twins (each both ways, at indices `i` and `i ^ 1`
/// counted from there).
pub(super) fn trace(
    model: &Model,
    face: FaceId,
    arcs: Vec<Arc>,
    first_section: usize,
) -> Result<Vec<SplitFace>> {
    let surface = model.surface(model.face(face)?.surface)?;
    let twin = |i: usize| -> Option<usize> {
        (i >= first_section).then(|| first_section + ((i - first_section) ^ 1))
    };
    // the nodes: one per vertex and place in the plane (a closed B-spline surface's
    // seam has two places, a domain apart)
    let (pu, pv) = surface.seam_periods(model.tolerance().get());
    let radius = match (pu, pv) {
        (None, None) => f64::INFINITY,
        (a, b) => 0.25 * a.unwrap_or(f64::INFINITY).min(b.unwrap_or(f64::INFINITY)),
    };
    // the places of a pole along its line in the plane are apart by the spans between
    // (an octant of a sphere reaches its pole along a quarter of the line)
    let mut poles: BTreeSet<VertexRef> = BTreeSet::new();
    for a in &arcs {
        let on_pole = match a.of {
            PieceOf::PoleSpan(..) => true,
            PieceOf::Edge(e, _) => check::is_degenerate(model, e)?,
            PieceOf::Section(_) => false,
        };
        if on_pole {
            poles.insert(a.ends[0]);
        }
    }
    let mut nodes: Vec<Node> = Vec::new();
    let mut node_of = |vertex: VertexRef, uv: DVec2| -> usize {
        let reach = if poles.contains(&vertex) {
            10.0 * POLE_PLACE
        } else {
            radius
        };
        let near = nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| n.vertex == vertex && (n.uv - uv).length() <= reach)
            .min_by(|a, b| (a.1.uv - uv).length().total_cmp(&(b.1.uv - uv).length()));
        match near {
            Some((i, _)) => i,
            None => {
                nodes.push(Node { vertex, uv });
                nodes.len() - 1
            }
        }
    };
    let mut from = Vec::with_capacity(arcs.len());
    let mut to = Vec::with_capacity(arcs.len());
    for a in &arcs {
        from.push(node_of(a.ends[0], a.at(0.0)?));
        to.push(node_of(a.ends[1], a.at(1.0)?));
    }
    let mut leaving: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
    for (i, &n) in from.iter().enumerate() {
        leaving[n].push(i);
    }
    // the directions that decide the turn: the tangent, and for arcs leaving along one
    // tangent, the chord a little way along
    const NEAR: f64 = 1e-2;
    let mut out_dir = Vec::with_capacity(arcs.len());
    let mut back_dir = Vec::with_capacity(arcs.len());
    for a in &arcs {
        let (p0, p1) = (a.at(0.0)?, a.at(1.0)?);
        out_dir.push((a.direction(0.0)?, (a.at(NEAR)? - p0).normalize_or_zero()));
        back_dir.push((
            -a.direction(1.0)?,
            (a.at(1.0 - NEAR)? - p1).normalize_or_zero(),
        ));
    }
    let angle = |d: DVec2| d.y.atan2(d.x);
    // clockwise turn from `r` to `d`, in [0, 2 pi)
    let clockwise = |r: DVec2, d: DVec2| (angle(r) - angle(d)).rem_euclid(TAU);
    const SAME: f64 = 1e-9;
    let next = |i: usize| -> Option<usize> {
        let (rt, rc) = back_dir[i];
        let mut best: Option<(usize, f64, f64)> = None;
        for &j in &leaving[to[i]] {
            let (dt, dc) = out_dir[j];
            let (mut ct, mut cc) = (clockwise(rt, dt), clockwise(rc, dc));
            if ct > TAU - SAME {
                ct = 0.0;
            }
            if Some(j) == twin(i) {
                // back along the same section only at a dead end
                ct = TAU;
                cc = TAU;
            }
            let better = match best {
                None => true,
                Some((_, bt, bc)) => {
                    if (ct - bt).abs() > SAME {
                        ct < bt
                    } else {
                        cc < bc
                    }
                }
            };
            if better {
                best = Some((j, ct, cc));
            }
        }
        best.map(|b| b.0)
    };

    // trace the loops
    let mut seen = vec![false; arcs.len()];
    let mut loops: Vec<Vec<usize>> = Vec::new();
    for start in 0..arcs.len() {
        if seen[start] {
            continue;
        }
        let mut l = vec![start];
        seen[start] = true;
        let mut cur = start;
        loop {
            let Some(n) = next(cur) else {
                return Err(unsupported(face, "an arc ends where no other leaves"));
            };
            if n == start {
                break;
            }
            if seen[n] || l.len() > arcs.len() {
                return Err(unsupported(face, "the arcs do not close into loops"));
            }
            seen[n] = true;
            l.push(n);
            cur = n;
        }
        if l.iter().any(|&k| twin(k).is_some_and(|t| l.contains(&t))) {
            return Err(unsupported(
                face,
                "a section edge ends inside the face (a loop runs it both ways)",
            ));
        }
        loops.push(l);
    }

    // parts of the graph: nodes joined by arcs
    let mut part: Vec<usize> = (0..nodes.len()).collect();
    fn root(p: &mut [usize], mut k: usize) -> usize {
        while p[k] != k {
            p[k] = p[p[k]];
            k = p[k];
        }
        k
    }
    for i in 0..arcs.len() {
        let (a, b) = (root(&mut part, from[i]), root(&mut part, to[i]));
        part[a] = b;
    }
    let areas: Vec<f64> = loops
        .iter()
        .map(|l| {
            let uses: Vec<PcurveUse> = l.iter().map(|&k| arcs[k].pcurve_use()).collect();
            loop_signed_area(&uses)
        })
        .collect();
    let outers: Vec<usize> = (0..loops.len()).filter(|&k| areas[k] > 0.0).collect();
    let mut holes_of: Vec<Vec<usize>> = vec![Vec::new(); loops.len()];
    // each outer loop's polyline and its box, made once for all the holes
    let mut outer_polys: Vec<(Vec<DVec2>, DVec2, DVec2)> = Vec::new();
    if areas.iter().any(|&a| a <= 0.0) {
        for &o in &outers {
            let uses: Vec<PcurveUse> = loops[o].iter().map(|&k| arcs[k].pcurve_use()).collect();
            let poly = loop_points(&uses);
            let lo = poly
                .iter()
                .fold(DVec2::splat(f64::INFINITY), |a, &b| a.min(b));
            let hi = poly
                .iter()
                .fold(DVec2::splat(f64::NEG_INFINITY), |a, &b| a.max(b));
            outer_polys.push((poly, lo, hi));
        }
    }
    for h in (0..loops.len()).filter(|&k| areas[k] <= 0.0) {
        let hp = root(&mut part, from[loops[h][0]]);
        let probe = arcs[loops[h][0]].at(0.5)?;
        let mut best: Option<usize> = None;
        for (n, &o) in outers.iter().enumerate() {
            let (poly, lo, hi) = &outer_polys[n];
            if probe.cmplt(*lo).any() || probe.cmpgt(*hi).any() {
                continue;
            }
            if root(&mut part, from[loops[o][0]]) == hp {
                continue;
            }
            if classify_in_polylines([poly], probe) == Classification::Inside
                && best.is_none_or(|b| areas[o] < areas[b])
            {
                best = Some(o);
            }
        }
        match best {
            Some(o) => holes_of[o].push(h),
            None => return Err(unsupported(face, "a hole lies in no piece of the face")),
        }
    }
    let mut out = Vec::with_capacity(outers.len());
    for &o in &outers {
        let mut ls = vec![loops[o].iter().map(|&k| arcs[k].clone()).collect()];
        for &h in &holes_of[o] {
            ls.push(loops[h].iter().map(|&k| arcs[k].clone()).collect());
        }
        out.push(SplitFace {
            source: face,
            loops: ls,
        });
    }
    Ok(out)
}
