//! Loops as files leave them, made whole: a seam's two pcurves told apart, pcurves on
//! periodic surfaces shifted by whole turns to join up, the degenerate edges STEP leaves
//! out at poles put back, and loops placed in the surface's domain.

use super::Reader;
use crate::step::part21::Instance;
use crate::IoError;
use knotwork::geometry::pcurve_fit as pcurves;
use knotwork::math::{nearest_turn, DVec2};
use knotwork::topology::faces;

/// How many ways of shifting a loop's chains between poles are tried (3 per chain).
const MAX_POLE_COMBINATIONS: usize = 729;
use knotwork::geometry::{CurveGeom, Pcurve, SurfaceGeom};
use knotwork::topology::{Coedge, EdgeId};

impl Reader<'_> {
    /// A loop's ends in uv, in the loop's direction.
    pub(super) fn ends(
        &self,
        edge: EdgeId,
        reversed: bool,
        p: &Pcurve,
        i: &Instance,
    ) -> Result<(DVec2, DVec2), IoError> {
        let r = self.model.edge(edge).map_err(self.kerr(i))?.range;
        let (a, b) = (
            p.point(r.0).map_err(self.kerr(i))?,
            p.point(r.1).map_err(self.kerr(i))?,
        );
        Ok(if reversed { (b, a) } else { (a, b) })
    }

    /// How far apart two loop points are in uv, 0 where the surface is one point all
    /// along the segment between them (a pole, which a degenerate edge will bridge).
    pub(super) fn junction(&self, surface: &SurfaceGeom, a: DVec2, b: DVec2) -> f64 {
        let tol = self.model.tolerance().get();
        let p = |q: DVec2| surface.derivatives1_clamped(q.x, q.y)[0][0];
        let (pa, pb, pm) = (p(a), p(b), p((a + b) * 0.5));
        if (pa - pb).length() <= tol && (pa - pm).length() <= tol && (a - b).length() > 0.0 {
            0.0
        } else {
            (a - b).length()
        }
    }

    /// Picks one pcurve per coedge: a seam's two candidates are told apart by which
    /// one continues from the coedge before and leads into the one after (junctions at
    /// a pole tell nothing).
    pub(super) fn resolve(
        &self,
        uses: Vec<(EdgeId, bool, Vec<Pcurve>)>,
        surface: &SurfaceGeom,
        i: &Instance,
    ) -> Result<Vec<Coedge>, IoError> {
        let n = uses.len();
        let mut chosen: Vec<Option<Pcurve>> = uses
            .iter()
            .map(|(_, _, c)| (c.len() == 1).then(|| c[0].clone()))
            .collect();
        // a pass that decides only where the neighbours tell the candidates apart, then
        // one that takes the best even on a tie
        let mut decisive = true;
        loop {
            let mut progress = false;
            for k in 0..n {
                if chosen[k].is_some() {
                    continue;
                }
                let (e, rev, cands) = &uses[k];
                let (prev, next) = ((k + n - 1) % n, (k + 1) % n);
                let before = match &chosen[prev] {
                    Some(p) => Some(self.ends(uses[prev].0, uses[prev].1, p, i)?.1),
                    None => None,
                };
                let after = match &chosen[next] {
                    Some(q) => Some(self.ends(uses[next].0, uses[next].1, q, i)?.0),
                    None => None,
                };
                if before.is_none() && after.is_none() && decisive {
                    continue;
                }
                let mut scores = Vec::with_capacity(cands.len());
                for c in cands {
                    let (s, t) = self.ends(*e, *rev, c, i)?;
                    let mut score = 0.0;
                    if let Some(b) = before {
                        score += self.junction(surface, b, s);
                    }
                    if let Some(a) = after {
                        score += self.junction(surface, t, a);
                    }
                    scores.push(score);
                }
                let best = (0..cands.len())
                    .min_by(|&x, &y| scores[x].total_cmp(&scores[y]))
                    .unwrap_or(0);
                let tie = scores
                    .iter()
                    .enumerate()
                    .any(|(j, &sc)| j != best && sc <= scores[best] + 1e-12);
                if tie && decisive {
                    continue;
                }
                chosen[k] = Some(cands[best].clone());
                progress = true;
            }
            if chosen.iter().all(Option::is_some) {
                break;
            }
            if !progress {
                if !decisive {
                    break;
                }
                decisive = false;
            }
        }
        uses.into_iter()
            .zip(chosen)
            .map(|((edge, reversed, cands), c)| {
                let pcurve = c
                    .or_else(|| cands.into_iter().next())
                    .ok_or_else(|| self.geometry.error(i, "an edge without a pcurve"))?;
                Ok(Coedge {
                    edge,
                    reversed,
                    pcurve,
                })
            })
            .collect()
    }

    /// Inserts the degenerate edges STEP leaves out: where consecutive coedges meet in
    /// 3D but not in uv, and the surface is one point all along the gap (a pole), an
    /// edge along the pole joins them.
    pub(super) fn insert_poles(
        &mut self,
        coedges: Vec<Coedge>,
        surface: &SurfaceGeom,
        i: &Instance,
    ) -> Result<Vec<Coedge>, IoError> {
        if matches!(surface, SurfaceGeom::Plane(_)) {
            return Ok(coedges);
        }
        let n = coedges.len();
        let mut out = Vec::with_capacity(n + 2);
        let tol = self.model.tolerance().get();
        for k in 0..n {
            let c = &coedges[k];
            let next = &coedges[(k + 1) % n];
            let (_, end) = self.ends(c.edge, c.reversed, &c.pcurve, i)?;
            let (start, _) = self.ends(next.edge, next.reversed, &next.pcurve, i)?;
            out.push(c.clone());
            if (end - start).length() <= 1e-9 * (1.0 + end.length()) {
                continue;
            }
            let (pa, pb, pm) = (
                surface.point(end.x, end.y).map_err(self.kerr(i))?,
                surface.point(start.x, start.y).map_err(self.kerr(i))?,
                surface
                    .point(0.5 * (end.x + start.x), 0.5 * (end.y + start.y))
                    .map_err(self.kerr(i))?,
            );
            if (pa - pb).length() > tol || (pa - pm).length() > tol {
                continue;
            }
            let edge = self.model.edge(c.edge).map_err(self.kerr(i))?;
            let v = if c.reversed { edge.start } else { edge.end };
            out.push(self.uv_segment_edge(surface, end, start, v, v, i)?);
        }
        Ok(out)
    }

    /// Shifts a loop by whole periods so that its smallest u (and v) lies in
    /// `[0, period)`, or, with `near`, so that its middle is nearest `near`'s middle.
    pub(super) fn shift_loop(
        &self,
        coedges: &mut [Coedge],
        periods: (Option<f64>, Option<f64>),
        near: Option<(DVec2, DVec2)>,
        i: &Instance,
    ) -> Result<(DVec2, DVec2), IoError> {
        let (lo, hi) = self.uv_box(coedges, i)?;
        let shift = |lo: f64, hi: f64, p: Option<f64>, target: Option<(f64, f64)>| match p {
            None => 0.0,
            Some(p) => match target {
                None => -((lo + 1e-9) / p).floor() * p,
                Some((a, b)) => ((0.5 * (a + b) - 0.5 * (lo + hi)) / p).round() * p,
            },
        };
        let d = DVec2::new(
            shift(lo.x, hi.x, periods.0, near.map(|(a, b)| (a.x, b.x))),
            shift(lo.y, hi.y, periods.1, near.map(|(a, b)| (a.y, b.y))),
        );
        if d != DVec2::ZERO {
            for c in coedges.iter_mut() {
                c.pcurve = c.pcurve.translated(d).map_err(self.kerr(i))?;
            }
        }
        Ok((lo + d, hi + d))
    }

    /// The box of a loop's pcurves, sampled.
    pub(super) fn uv_box(
        &self,
        coedges: &[Coedge],
        i: &Instance,
    ) -> Result<(DVec2, DVec2), IoError> {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for c in coedges {
            let r = self.model.edge(c.edge).map_err(self.kerr(i))?.range;
            let (a, b) = pcurves::pcurve_box(&c.pcurve, r).map_err(self.kerr(i))?;
            lo = lo.min(a);
            hi = hi.max(b);
        }
        Ok((lo, hi))
    }

    /// Shifts pcurves by whole periods so that each starts where the one before ends
    /// (a seam's two uses then sit a period apart). At a pole, where the angle means
    /// nothing, the loop is cut into chains (the degenerate edge inserted there bridges
    /// them); the chains after the first take the shifts, by a whole turn or none each,
    /// that keep the loop within one turn and counter-clockwise (it bounds its face from
    /// outside), enclosing the most area, the way a face wrapping round the pole does.
    pub(super) fn close_periodic(
        &self,
        coedges: &mut [Coedge],
        surface: &SurfaceGeom,
        i: &Instance,
    ) -> Result<(), IoError> {
        let (pu, pv) = surface.periods();
        let tol = self.model.tolerance().get();
        let n = coedges.len();
        let mut at_pole = Vec::with_capacity(n);
        for k in 0..n {
            let prev = &coedges[(k + n - 1) % n];
            let (_, end) = self.ends(prev.edge, prev.reversed, &prev.pcurve, i)?;
            at_pole.push(surface.is_pole(end, tol));
        }
        if let Some(k0) = at_pole.iter().position(|&p| p) {
            coedges.rotate_left(k0);
            at_pole.rotate_left(k0);
        }
        let mut chains = vec![0];
        for k in 1..n {
            if at_pole[k] {
                chains.push(k);
                continue;
            }
            let prev = &coedges[k - 1];
            let (_, prev_end) = self.ends(prev.edge, prev.reversed, &prev.pcurve, i)?;
            let c = &coedges[k];
            let (start, _) = self.ends(c.edge, c.reversed, &c.pcurve, i)?;
            let d = DVec2::new(
                nearest_turn(start.x, prev_end.x, pu) - start.x,
                nearest_turn(start.y, prev_end.y, pv) - start.y,
            );
            if d != DVec2::ZERO {
                coedges[k].pcurve = coedges[k].pcurve.translated(d).map_err(self.kerr(i))?;
            }
        }
        let Some(period) = pu else {
            return Ok(());
        };
        chains.push(n);
        // every chain after the first shifted by -1, 0 or +1 turns, all together (each
        // choice changes what the others may do); few chains in practice, so every
        // combination is tried up to a bound
        let shifted = chains.len() - 2;
        if shifted == 0 {
            return Ok(());
        }
        let combinations = 3usize.checked_pow(shifted as u32).unwrap_or(usize::MAX);
        if combinations > MAX_POLE_COMBINATIONS {
            return Err(self.geometry.error(
                i,
                format!("a loop through a pole {shifted} times: too many ways round to try"),
            ));
        }
        let shift_of = |mut code: usize, w: usize| {
            for _ in 0..w {
                code /= 3;
            }
            [0.0, period, -period][code % 3]
        };
        // the chains of a loop moved by the turns a combination says
        let apply = |l: &mut [Coedge], code: usize| -> Result<(), IoError> {
            for w in 0..shifted {
                let shift = shift_of(code, w);
                if shift != 0.0 {
                    for c in l[chains[w + 1]..chains[w + 2]].iter_mut() {
                        c.pcurve = c
                            .pcurve
                            .translated(DVec2::new(shift, 0.0))
                            .map_err(self.kerr(i))?;
                    }
                }
            }
            Ok(())
        };
        // (counter-clockwise, area, combination): a loop through a pole bounds its face
        // from outside, so it runs counter-clockwise where the shifts let it
        let mut best = (false, f64::NEG_INFINITY, 0usize);
        for code in 0..combinations {
            let mut trial = coedges.to_vec();
            apply(&mut trial, code)?;
            // a face round a pole spans at most one turn
            let (lo, hi) = self.uv_box(&trial, i)?;
            if hi.x - lo.x > period * (1.0 + 1e-9) {
                continue;
            }
            let signed = self.area_u_dv(&trial, i)?;
            let ccw = signed > 0.0;
            if (ccw, signed.abs()) > (best.0, best.1 + 1e-9) {
                best = (ccw, signed.abs(), code);
            }
        }
        apply(coedges, best.2)
    }

    /// The integral of u dv round a loop, sampled: its enclosed area, which gaps along
    /// u at a pole (constant v) do not change.
    pub(super) fn area_u_dv(&self, coedges: &[Coedge], i: &Instance) -> Result<f64, IoError> {
        let mut area = 0.0;
        for c in coedges {
            let r = self.model.edge(c.edge).map_err(self.kerr(i))?.range;
            let mut seg = 0.0;
            let mut prev: Option<DVec2> = None;
            for k in 0..=16 {
                let q = c
                    .pcurve
                    .point(knotwork::math::sample_param(r.0, r.1, k, 16))
                    .map_err(self.kerr(i))?;
                if let Some(p) = prev {
                    seg += 0.5 * (p.x + q.x) * (q.y - p.y);
                }
                prev = Some(q);
            }
            // sampled forwards; a reversed use runs it backwards
            area += if c.reversed { -seg } else { seg };
        }
        Ok(area)
    }

    /// How far a loop's end lies from its start in uv: zero for a closed loop, a whole
    /// period along one axis for a loop that wraps once round a periodic surface.
    pub(super) fn loop_gap(&self, coedges: &[Coedge], i: &Instance) -> Result<DVec2, IoError> {
        let (Some(first), Some(last)) = (coedges.first(), coedges.last()) else {
            return Ok(DVec2::ZERO);
        };
        let (start, _) = self.ends(first.edge, first.reversed, &first.pcurve, i)?;
        let (_, end) = self.ends(last.edge, last.reversed, &last.pcurve, i)?;
        Ok(end - start)
    }

    /// Joins the two loops that each wrap once round a periodic surface (a band between
    /// two circles on a cylinder, cone or torus, written without a seam) into one, cut
    /// open by a seam edge used both ways from a vertex of one to a vertex of the other
    /// (an iso-line where they are at the same angle, else a straight line in uv): the
    /// loop the kernel needs, which is what OCCT builds on reading.
    /// Returns whether it joined; other loops are left as they are.
    pub(super) fn join_wrapping_loops(
        &mut self,
        loops: &mut Vec<(bool, Vec<Coedge>)>,
        surface: &SurfaceGeom,
        i: &Instance,
    ) -> Result<bool, IoError> {
        let (pu, pv) = surface.periods();
        let mut wrapping = Vec::new();
        for (k, (_, l)) in loops.iter().enumerate() {
            let g = self.loop_gap(l, i)?;
            let whole =
                |x: f64, p: Option<f64>| p.is_some_and(|p| ((x.abs() - p) / p).abs() < 1e-9);
            if whole(g.x, pu) && g.y.abs() < 1e-9 {
                wrapping.push((k, 0usize, g.x));
            } else if whole(g.y, pv) && g.x.abs() < 1e-9 {
                wrapping.push((k, 1usize, g.y));
            }
        }
        if wrapping.len() != 2 {
            return Ok(false);
        }
        let ((ka, axis, ga), (kb, axis_b, gb)) = (wrapping[0], wrapping[1]);
        if axis != axis_b || ga.signum() == gb.signum() {
            return Err(self.geometry.error(
                i,
                "two loops wrap round the surface in the same sense: not the two sides of a band",
            ));
        }
        // a runs forwards along the axis, b backwards
        let (ka, kb) = if ga > 0.0 { (ka, kb) } else { (kb, ka) };
        let period = ga.abs();
        let mut a = loops[ka].1.clone();
        let mut b = loops[kb].1.clone();
        // start both loops at a vertex, at the same angle where they have one
        let at = |v: DVec2| if axis == 0 { v.x } else { v.y };
        let along = |x: f64| {
            if axis == 0 {
                DVec2::new(x, 0.0)
            } else {
                DVec2::new(0.0, x)
            }
        };
        let mut pick = (0, 0, f64::INFINITY);
        for ja in 0..a.len() {
            let (sa, _) = self.ends(a[ja].edge, a[ja].reversed, &a[ja].pcurve, i)?;
            for jb in 0..b.len() {
                let (sb, _) = self.ends(b[jb].edge, b[jb].reversed, &b[jb].pcurve, i)?;
                let d = (at(sb) - at(sa)).rem_euclid(period);
                let d = d.min(period - d);
                if d < pick.2 {
                    pick = (ja, jb, d);
                }
            }
        }
        a.rotate_left(pick.0);
        b.rotate_left(pick.1);
        // b starts nearest a period past a's start, so that the loop runs a, seam, b,
        // and the seam back a period over
        let (sa, _) = self.ends(a[0].edge, a[0].reversed, &a[0].pcurve, i)?;
        let (sb, _) = self.ends(b[0].edge, b[0].reversed, &b[0].pcurve, i)?;
        let shift = along(((at(sa) + period - at(sb)) / period).round() * period);
        if shift != DVec2::ZERO {
            for c in b.iter_mut() {
                c.pcurve = c.pcurve.translated(shift).map_err(self.kerr(i))?;
            }
        }
        let last = &a[a.len() - 1];
        let (_, a_end) = self.ends(last.edge, last.reversed, &last.pcurve, i)?;
        let (b_start, _) = self.ends(b[0].edge, b[0].reversed, &b[0].pcurve, i)?;
        let va = self.loop_vertex(&a[0], i)?;
        let vb = self.loop_vertex(&b[0], i)?;
        let up = self.uv_segment_edge(surface, a_end, b_start, va, vb, i)?;
        let down = Coedge {
            edge: up.edge,
            reversed: true,
            pcurve: up.pcurve.translated(-along(period)).map_err(self.kerr(i))?,
        };
        let mut joined = a;
        joined.push(up);
        joined.extend(b);
        joined.push(down);
        self.repaired(SEAM_ADDED, i.id);
        let (hi, lo) = (ka.max(kb), ka.min(kb));
        loops.remove(hi);
        loops.remove(lo);
        loops.insert(0, (true, joined));
        Ok(true)
    }

    /// The vertex a coedge starts at.
    fn loop_vertex(
        &self,
        c: &Coedge,
        i: &Instance,
    ) -> Result<knotwork::topology::VertexId, IoError> {
        let e = self.model.edge(c.edge).map_err(self.kerr(i))?;
        Ok(if c.reversed { e.end } else { e.start })
    }

    /// An edge on the surface along the straight uv segment from `from` to `to` (a
    /// seam, or a degenerate edge along a pole), between vertices `v0` and `v1`, used
    /// forwards.
    fn uv_segment_edge(
        &mut self,
        surface: &SurfaceGeom,
        from: DVec2,
        to: DVec2,
        v0: knotwork::topology::VertexId,
        v1: knotwork::topology::VertexId,
        i: &Instance,
    ) -> Result<Coedge, IoError> {
        let len = (to - from).length();
        let pcurve = Pcurve::line(from, (to - from) / len, (0.0, len)).map_err(self.kerr(i))?;
        let cid = self.model.add_curve(CurveGeom::OnSurface(Box::new(
            knotwork::geometry::CurveOnSurface {
                surface: surface.clone(),
                pcurve: pcurve.clone(),
            },
        )));
        let e = self
            .model
            .add_edge(cid, (0.0, len), v0, v1)
            .map_err(self.kerr(i))?;
        Ok(Coedge {
            edge: e,
            reversed: false,
            pcurve,
        })
    }
}

/// The repair [`Reader::join_wrapping_loops`] makes.
pub(super) const SEAM_ADDED: &str =
    "a seam edge added between two loops that wrap round a periodic surface";

/// The natural parameter box of a surface that closes on itself (a sphere: a turn of
/// longitude between the poles; a torus: a turn each way), starting at `start` in each
/// periodic direction; none for surfaces with a boundary of their own.
fn natural_box(surface: &SurfaceGeom, start: DVec2) -> Option<((f64, f64), (f64, f64))> {
    let turn = std::f64::consts::TAU;
    match surface {
        SurfaceGeom::Sphere(_) => Some((
            (start.x, start.x + turn),
            (-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
        )),
        SurfaceGeom::Torus(_) => Some(((start.x, start.x + turn), (start.y, start.y + turn))),
        _ => None,
    }
}

/// Where, along one periodic direction of period `p`, a seam can run clear of every
/// interval in `spans` (taken modulo `p`): the middle of the widest gap between them.
fn clear_of(spans: &[(f64, f64)], p: f64) -> Option<f64> {
    let mut s: Vec<(f64, f64)> = spans
        .iter()
        .map(|&(a, b)| {
            let k = (a / p).floor() * p;
            (a - k, b - k)
        })
        .collect();
    s.sort_by(|x, y| x.0.total_cmp(&y.0));
    // walk the intervals once round, from the first one's start
    let first = s.first()?.0;
    let mut reach = first;
    let mut best: Option<(f64, f64)> = None;
    for &(a, b) in s.iter().chain(std::iter::once(&(first + p, first + p))) {
        if a > reach && best.is_none_or(|(w, _)| a - reach > w) {
            best = Some((a - reach, 0.5 * (a + reach)));
        }
        reach = reach.max(b);
    }
    best.map(|(_, mid)| mid - (mid / p).floor() * p)
}

impl Reader<'_> {
    /// A face on a closed surface bounded only by loops that run clockwise (holes: the
    /// surface less caps, as OCCT writes a sphere less a cap) gets the surface's natural
    /// boundary as its outer loop, its seams placed clear of the holes; the holes are
    /// shifted by whole turns into that box. Returns false (and changes nothing) for
    /// other faces.
    pub(super) fn add_natural_outer_loop(
        &mut self,
        loops: &mut Vec<(bool, Vec<Coedge>)>,
        surface: &SurfaceGeom,
        periods: (Option<f64>, Option<f64>),
        i: &Instance,
    ) -> Result<bool, IoError> {
        if natural_box(surface, DVec2::ZERO).is_none()
            || loops
                .iter()
                .any(|(outer, l)| *outer || self.area_u_dv(l, i).map_or(true, |a| a >= 0.0))
        {
            return Ok(false);
        }
        let mut boxes = Vec::with_capacity(loops.len());
        for (_, l) in loops.iter() {
            boxes.push(self.uv_box(l, i)?);
        }
        let mut start = DVec2::ZERO;
        for (axis, p) in [periods.0, periods.1].into_iter().enumerate() {
            let Some(p) = p else { continue };
            let spans: Vec<(f64, f64)> =
                boxes.iter().map(|(lo, hi)| (lo[axis], hi[axis])).collect();
            start[axis] = clear_of(&spans, p).ok_or_else(|| {
                self.geometry.error(
                    i,
                    "the holes of a face on a closed surface leave no room for its seam",
                )
            })?;
        }
        let Some(domain) = natural_box(surface, start) else {
            return Ok(false);
        };
        let lo = DVec2::new(domain.0 .0, domain.1 .0);
        let hi = DVec2::new(domain.0 .1, domain.1 .1);
        for (_, l) in loops.iter_mut() {
            self.shift_loop(l, periods, Some((lo, hi)), i)?;
        }
        let (coedges, _) =
            faces::add_box_boundary(&mut self.model, surface, domain).map_err(self.kerr(i))?;
        loops.insert(0, (true, coedges));
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::clear_of;
    use std::f64::consts::TAU;

    #[test]
    fn a_seam_runs_in_the_widest_gap_between_the_holes() {
        // holes over [1, 2] and [3, 4] (given a turn on): gaps (2, 3) and (4, 1 + TAU),
        // the latter wider
        let mid = clear_of(&[(1.0, 2.0), (3.0 + TAU, 4.0 + TAU)], TAU).unwrap();
        let expect = 0.5 * (4.0 + 1.0 + TAU);
        assert!((mid - expect).abs() < 1e-12, "{mid} vs {expect}");
        // one hole: the seam opposite it
        let mid = clear_of(&[(3.0, 3.5)], TAU).unwrap();
        assert!(
            (mid - (3.5 + 0.5 * (TAU - 0.5) - TAU)).abs() < 1e-12,
            "{mid}"
        );
        // holes all round: no room
        assert_eq!(clear_of(&[(0.0, 4.0), (3.0, 7.0)], TAU), None);
    }
}
