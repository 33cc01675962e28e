//! Topology entities: vertices, edges with their surface curves and pcurves, bounds,
//! faces, shells and solids.

use super::*;
use knotwork::topology::Coedge;

/// One use of an edge by a written face.
pub(super) struct EdgeUse {
    pub(super) surface: SurfaceId,
    pub(super) pcurve: Pcurve,
    pub(super) face: FaceId,
}

impl<'m> Writer<'m> {
    pub(super) fn vertex(&mut self, v: VertexId) -> Result<u64, IoError> {
        if let Some(&id) = self.vertices.get(&v) {
            return Ok(id);
        }
        let p = self
            .model
            .vertex(v)
            .map_err(kernel(format!("vertex {}", v.index())))?
            .point;
        let pt = self.point3(p);
        let id = self.entity(&format!("VERTEX_POINT('',#{pt})"));
        self.vertices.insert(v, id);
        Ok(id)
    }

    /// True when the edge is a point (a pole): closed on one vertex and nowhere away
    /// from it.
    pub(super) fn degenerate(&mut self, e: EdgeId) -> Result<bool, IoError> {
        if let Some(&d) = self.degenerate.get(&e) {
            return Ok(d);
        }
        let d = self.is_pole(e)?;
        self.degenerate.insert(e, d);
        Ok(d)
    }

    pub(super) fn is_pole(&self, e: EdgeId) -> Result<bool, IoError> {
        let what = || format!("edge {}", e.index());
        let edge = self.model.edge(e).map_err(kernel(what()))?;
        if edge.start != edge.end {
            return Ok(false);
        }
        let v = self.model.vertex(edge.start).map_err(kernel(what()))?;
        let c = self.model.curve(edge.curve).map_err(kernel(what()))?;
        let (a, b) = edge.range;
        for k in 1..8 {
            let t = knotwork::math::sample_param(a, b, k, 8);
            let p = c.point(t).map_err(kernel(what()))?;
            if (p - v.point).length() > v.tolerance {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The edge's `EDGE_CURVE`, with its 3D curve and a pcurve per face use.
    pub(super) fn edge(&mut self, e: EdgeId) -> Result<u64, IoError> {
        if let Some(&id) = self.edges.get(&e) {
            return Ok(id);
        }
        let what = format!("edge {}", e.index());
        let m = self.model;
        let edge = m.edge(e).map_err(kernel(what.clone()))?;
        let geom = m.curve(edge.curve).map_err(kernel(what.clone()))?;
        let curve = match geom {
            CurveGeom::Nurbs(n) => Curve3::Nurbs(n.clone()),
            CurveGeom::Line(l) => Curve3::Line {
                origin: l.origin(),
                velocity: l.direction(),
            },
            CurveGeom::Ellipse(el) => Curve3::Conic { ellipse: *el },
            CurveGeom::OnSurface(c) => self.curve_on_surface(c, edge.range, &what)?,
        };
        let uses = self.uses.remove(&e).unwrap_or_default();
        // a circle whose pcurve on a plane runs clockwise is written the other way round
        // (s = -t), since a 2D circle in STEP always runs counter-clockwise
        let clockwise = uses
            .iter()
            .filter_map(|u| match &u.pcurve {
                Pcurve::Circle(k) => Some(k.rate() < 0.0),
                _ => None,
            })
            .collect::<Vec<bool>>();
        let flip = clockwise.first().copied().unwrap_or(false);
        if clockwise.iter().any(|&c| c != flip) {
            return Err(unwritable(
                &what,
                "its circle pcurves run both ways round (one would need a reflected frame)",
            ));
        }
        let c3 = match &curve {
            Curve3::Line { origin, velocity } => {
                let p = self.point3(*origin);
                let speed = velocity.length();
                let d = self.direction3(*velocity / speed);
                let vid = self.begin();
                let _ = write!(self.out, "VECTOR('',#{d},");
                self.real(speed);
                self.out.push(')');
                self.end();
                self.entity(&format!("LINE('',#{p},#{vid})"))
            }
            Curve3::Conic { ellipse } => {
                let f = ellipse.frame();
                let (a, b) = ellipse.radii();
                let y_sign = if flip { -1.0 } else { 1.0 };
                let ax = self.placement3(f.origin(), f.z() * y_sign, f.x());
                let id = self.begin();
                if a == b {
                    let _ = write!(self.out, "CIRCLE('',#{ax},");
                    self.real(a);
                } else {
                    let _ = write!(self.out, "ELLIPSE('',#{ax},");
                    self.real(a);
                    self.out.push(',');
                    self.real(b);
                }
                self.out.push(')');
                self.end();
                id
            }
            Curve3::Nurbs(n) => {
                if flip {
                    return Err(unwritable(&what, "a B-spline edge with a circle pcurve"));
                }
                self.nurbs(n, Self::point3)
            }
        };
        let mut pcurves = Vec::with_capacity(uses.len());
        let mut faces: Vec<FaceId> = Vec::with_capacity(uses.len());
        for u in &uses {
            let (sid, map) = self.surface(u.surface)?;
            let p = if flip {
                flipped(&u.pcurve, edge.range).map_err(kernel(what.clone()))?
            } else {
                u.pcurve.clone()
            };
            let c2 = self.pcurve2(&p, map, &what)?;
            let ctx = self.ctx2d;
            let rep = self.entity(&format!("DEFINITIONAL_REPRESENTATION('',(#{c2}),#{ctx})"));
            pcurves.push(self.entity(&format!("PCURVE('',#{sid},#{rep})")));
            faces.push(u.face);
        }
        let seam = faces.len() == 2 && faces[0] == faces[1];
        let kind = if seam { "SEAM_CURVE" } else { "SURFACE_CURVE" };
        let id = self.begin();
        let _ = write!(self.out, "{kind}('',#{c3},");
        self.refs(&pcurves);
        self.out.push_str(",.PCURVE_S1.)");
        self.end();
        let sc = id;
        let (v1, v2) = (self.vertex(edge.start)?, self.vertex(edge.end)?);
        let same = if flip { ".F." } else { ".T." };
        let id = self.entity(&format!("EDGE_CURVE('',#{v1},#{v2},#{sc},{same})"));
        self.edges.insert(e, id);
        Ok(id)
    }

    /// A loop's bounds: `EDGE_LOOP` of its edges (poles left out), or, on a whole
    /// sphere (`sphere`: one loop, and only a seam in it), a `VERTEX_LOOP` as OCCT
    /// writes it. A loop that touches itself (it passes a vertex twice at one place of
    /// the face: a hole tangent to the boundary) is written as one bound per closed
    /// piece, as OCCT holds such a face: the piece running counter-clockwise is the
    /// outer bound of an outer loop, the others are holes.
    pub(super) fn bound(
        &mut self,
        lid: knotwork::topology::LoopId,
        outer: bool,
        sense: bool,
        sphere: bool,
    ) -> Result<Vec<u64>, IoError> {
        let what = format!("loop {}", lid.index());
        let l = self.model.loop_(lid).map_err(kernel(what.clone()))?;
        let mut kept = Vec::with_capacity(l.coedges.len());
        for c in &l.coedges {
            if !self.degenerate(c.edge)? {
                kept.push(c);
            }
        }
        if kept.is_empty() && !sphere {
            return Err(unwritable(
                &what,
                "every edge of it is degenerate (within its vertex's tolerance of it)",
            ));
        }
        let seam_only = kept.len() == 2 && kept[0].edge == kept[1].edge;
        if sphere && (seam_only || kept.is_empty()) {
            let v = match kept.first() {
                Some(c) => self.model.edge(c.edge).map_err(kernel(what.clone()))?.start,
                None => {
                    let c = l
                        .coedges
                        .first()
                        .ok_or_else(|| unwritable(&what, "an empty loop"))?;
                    self.model.edge(c.edge).map_err(kernel(what.clone()))?.start
                }
            };
            let v = self.vertex(v)?;
            let loop_id = self.entity(&format!("VERTEX_LOOP('',#{v})"));
            let kind = if outer {
                "FACE_OUTER_BOUND"
            } else {
                "FACE_BOUND"
            };
            let o = if sense { ".T." } else { ".F." };
            return Ok(vec![self.entity(&format!("{kind}('',#{loop_id},{o})"))]);
        }
        let pieces = self.closed_pieces(&kept, &what)?;
        let whole = pieces.len() == 1;
        let mut out = Vec::with_capacity(pieces.len());
        for piece in pieces {
            let outer_piece = outer && (whole || uv_area(&piece, self.model, &what)? > 0.0);
            let mut oriented = Vec::with_capacity(piece.len());
            for c in piece {
                let ec = self.edge(c.edge)?;
                let o = if c.reversed { ".F." } else { ".T." };
                oriented.push(self.entity(&format!("ORIENTED_EDGE('',*,*,#{ec},{o})")));
            }
            let id = self.begin();
            self.out.push_str("EDGE_LOOP('',");
            self.refs(&oriented);
            self.out.push(')');
            self.end();
            let kind = if outer_piece {
                "FACE_OUTER_BOUND"
            } else {
                "FACE_BOUND"
            };
            let o = if sense { ".T." } else { ".F." };
            out.push(self.entity(&format!("{kind}('',#{id},{o})")));
        }
        Ok(out)
    }

    /// The closed pieces of a loop: cut wherever it comes back to a vertex it left at
    /// the same place in the face's parameter plane (a seam's vertex, met again a
    /// period away, does not cut).
    fn closed_pieces<'c>(
        &self,
        coedges: &[&'c Coedge],
        what: &str,
    ) -> Result<Vec<Vec<&'c Coedge>>, IoError> {
        let mut chain: Vec<(VertexId, DVec2, &'c Coedge)> = Vec::with_capacity(coedges.len());
        let mut pieces = Vec::new();
        for &c in coedges {
            let e = self.model.edge(c.edge).map_err(kernel(what.to_string()))?;
            let (v, t) = if c.reversed {
                (e.end, e.range.1)
            } else {
                (e.start, e.range.0)
            };
            let uv = c.pcurve.point(t).map_err(kernel(what.to_string()))?;
            let back = chain
                .iter()
                .position(|&(w, at, _)| w == v && (at - uv).length() <= SAME_PLACE);
            if let Some(p) = back {
                pieces.push(chain.drain(p..).map(|(_, _, c)| c).collect());
            }
            chain.push((v, uv, c));
        }
        pieces.push(chain.into_iter().map(|(_, _, c)| c).collect());
        Ok(pieces)
    }

    /// `flip` writes the face with its normal reversed (a void's shell, seen from the
    /// void).
    pub(super) fn face(&mut self, fid: FaceId, flip: bool) -> Result<u64, IoError> {
        let f = self
            .model
            .face(fid)
            .map_err(kernel(format!("face {}", fid.index())))?
            .clone();
        let (sid, _) = self.surface(f.surface)?;
        let sphere = matches!(self.model.surface(f.surface), Ok(SurfaceGeom::Sphere(_)))
            && f.holes.is_empty();
        let same = f.reversed == flip;
        let mut bounds = self.bound(f.outer, true, same, sphere)?;
        for &h in &f.holes {
            bounds.extend(self.bound(h, false, same, false)?);
        }
        let id = self.begin();
        self.out.push_str("ADVANCED_FACE('',");
        self.refs(&bounds);
        let s = if same { ".T." } else { ".F." };
        let _ = write!(self.out, ",#{sid},{s})");
        self.end();
        Ok(id)
    }

    /// Records every use of an edge by `faces` (with the face's surface and the
    /// pcurve), and whether they close (every edge used twice).
    pub(super) fn collect_uses(&mut self, faces: &[FaceId], what: &str) -> Result<bool, IoError> {
        let what = what.to_string();
        let m = self.model;
        let mut count: HashMap<EdgeId, usize> = HashMap::new();
        for &fid in faces {
            let f = m.face(fid).map_err(kernel(what.clone()))?;
            for lid in std::iter::once(&f.outer).chain(&f.holes) {
                let l = m.loop_(*lid).map_err(kernel(what.clone()))?;
                for c in &l.coedges {
                    if self.degenerate(c.edge)? {
                        continue;
                    }
                    *count.entry(c.edge).or_default() += 1;
                    self.uses.entry(c.edge).or_default().push(EdgeUse {
                        surface: f.surface,
                        pcurve: c.pcurve.clone(),
                        face: fid,
                    });
                }
            }
        }
        Ok(count.values().all(|&n| n == 2))
    }

    /// A shell's `CLOSED_SHELL` or `OPEN_SHELL`.
    pub(super) fn shell(&mut self, shell: ShellId, flip: bool) -> Result<(u64, bool), IoError> {
        let what = format!("shell {}", shell.index());
        let faces = self
            .model
            .shell(shell)
            .map_err(kernel(what.clone()))?
            .faces
            .clone();
        self.shell_of(&faces, flip, &what)
    }

    /// The connected parts of a free shell, each its own STEP shell (OCCT splits a
    /// shell whose faces do not all connect, and warns).
    pub(super) fn free_shells(&mut self, shell: ShellId) -> Result<Vec<u64>, IoError> {
        let what = format!("shell {}", shell.index());
        let m = self.model;
        let faces = m.shell(shell).map_err(kernel(what.clone()))?.faces.clone();
        // faces that share an edge other than a pole's
        let mut poles = std::collections::HashSet::new();
        for &fid in &faces {
            let f = m.face(fid).map_err(kernel(what.clone()))?;
            for lid in std::iter::once(&f.outer).chain(&f.holes) {
                for c in &m.loop_(*lid).map_err(kernel(what.clone()))?.coedges {
                    if self.degenerate(c.edge)? {
                        poles.insert(c.edge);
                    }
                }
            }
        }
        let parts = components::connected_faces(m, &faces, |e| !poles.contains(&e))
            .map_err(kernel(what.clone()))?;
        let mut out = Vec::with_capacity(parts.len());
        for part in parts {
            out.push(self.shell_of(&part, false, &what)?.0);
        }
        Ok(out)
    }

    pub(super) fn shell_of(
        &mut self,
        faces: &[FaceId],
        flip: bool,
        what: &str,
    ) -> Result<(u64, bool), IoError> {
        let closed = self.collect_uses(faces, what)?;
        let mut ids = Vec::with_capacity(faces.len());
        for &f in faces {
            ids.push(self.face(f, flip)?);
        }
        let kind = if closed { "CLOSED_SHELL" } else { "OPEN_SHELL" };
        let id = self.begin();
        let _ = write!(self.out, "{kind}('',");
        self.refs(&ids);
        self.out.push(')');
        self.end();
        Ok((id, closed))
    }

    pub(super) fn solid(&mut self, s: SolidId) -> Result<u64, IoError> {
        let what = format!("solid {}", s.index());
        let shells = self
            .model
            .solid(s)
            .map_err(kernel(what.clone()))?
            .shells
            .clone();
        let Some((&outer, voids)) = shells.split_first() else {
            return Err(unwritable(&what, "a solid without shells"));
        };
        let (o, closed) = self.shell(outer, false)?;
        if !closed {
            return Err(unwritable(&what, "its outer shell is open"));
        }
        if voids.is_empty() {
            return Ok(self.entity(&format!("MANIFOLD_SOLID_BREP('',#{o})")));
        }
        let mut vs = Vec::with_capacity(voids.len());
        for &v in voids {
            // STEP's void is a closed shell facing out of the void, used reversed
            let (id, closed) = self.shell(v, true)?;
            if !closed {
                return Err(unwritable(&what, "a void shell is open"));
            }
            vs.push(self.entity(&format!("ORIENTED_CLOSED_SHELL('',*,#{id},.F.)")));
        }
        let id = self.begin();
        let _ = write!(self.out, "BREP_WITH_VOIDS('',#{o},");
        self.refs(&vs);
        self.out.push(')');
        self.end();
        Ok(id)
    }
}

/// How close, in the parameter plane, a loop's return to a vertex must come to be the
/// place it left (a seam's two copies of a vertex lie a period apart).
const SAME_PLACE: f64 = 1e-9;

/// The signed area a closed piece of a loop encloses in the parameter plane (positive:
/// counter-clockwise), by the shoelace formula on its pcurves, 16 chords per coedge.
fn uv_area(piece: &[&Coedge], model: &Model, what: &str) -> Result<f64, IoError> {
    let mut pts = Vec::with_capacity(16 * piece.len());
    for c in piece {
        let (t0, t1) = model.edge(c.edge).map_err(kernel(what.to_string()))?.range;
        for k in 0..16 {
            let f = k as f64 / 16.0;
            let t = if c.reversed {
                t1 + (t0 - t1) * f
            } else {
                t0 + (t1 - t0) * f
            };
            pts.push(c.pcurve.point(t).map_err(kernel(what.to_string()))?);
        }
    }
    let n = pts.len();
    Ok((0..n)
        .map(|i| pts[i].perp_dot(pts[(i + 1) % n]))
        .sum::<f64>()
        * 0.5)
}
