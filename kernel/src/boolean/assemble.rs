//! The result of a Boolean operation built from the pieces it keeps: one vertex per
//! placed vertex, one edge per piece of an operand edge or section edge (shared by
//! every face that uses it), the faces on their operands' surfaces, then shells by
//! connectivity and solids (a shell of negative volume is a void of the solid whose
//! outer shell holds it). The result is checked before it is returned.

use super::paves::{Paves, VertexRef};
use super::split::{PieceOf, SplitFace};
use crate::geometry::{uv_map, CurveGeom, CurveOnSurface, SurfaceGeom};
use crate::tessellate::{PointClass, SolidClassifier};
use crate::topology::{
    check, components, mass, Coedge, CurveId, EdgeId, Model, ShellId, SurfaceId, VertexId,
};
use crate::{Error, Result};
use std::collections::BTreeMap;

/// A kept piece and whether its orientation is flipped (the tool's pieces inside the
/// first operand bound a difference from the other side).
#[derive(Debug, Clone)]
pub struct Kept {
    /// The piece.
    pub piece: SplitFace,
    /// Whether the face's normal is turned.
    pub flip: bool,
}

struct Builder<'a> {
    work: &'a Model,
    paves: &'a Paves,
    out: Model,
    vertices: BTreeMap<VertexRef, VertexId>,
    vertex_tolerance: BTreeMap<VertexRef, f64>,
    curves: BTreeMap<CurveId, CurveId>,
    section_curves: BTreeMap<usize, CurveId>,
    surfaces: BTreeMap<SurfaceId, SurfaceId>,
    edges: BTreeMap<PieceOf, EdgeId>,
    /// The surfaces of the kept faces.
    held: Vec<SurfaceGeom>,
}

impl Builder<'_> {
    fn point(&self, v: VertexRef) -> Result<crate::math::DVec3> {
        Ok(match v {
            VertexRef::Operand(id) => self.work.vertex(id)?.point,
            VertexRef::New(i) => self.paves.points[i],
        })
    }

    /// The tolerance each vertex needs: its own, and how far from it the curves of the
    /// pieces ending there end (a pave is placed once, where an edge crosses a surface;
    /// the section curve from the surfaces passes within rounding of it).
    fn measure_vertex_tolerances(&mut self) -> Result<()> {
        let mut gaps: Vec<(VertexRef, f64)> = Vec::new();
        for (sec, ends) in &self.paves.sections {
            for (v, t) in [(ends[0], sec.range.0), (ends[1], sec.range.1)] {
                gaps.push((v, (sec.curve.point(t)? - self.point(v)?).length()));
            }
        }
        for (&e, split) in &self.paves.splits {
            let edge = self.work.edge(e)?;
            let c = self.work.curve(edge.curve)?;
            for &(t, v) in split {
                gaps.push((v, (c.point(t)? - self.point(v)?).length()));
            }
        }
        for (&b, &a) in &self.paves.merged {
            let (vb, va) = (self.work.vertex(b)?, self.work.vertex(a)?);
            gaps.push((
                VertexRef::Operand(a),
                (vb.point - va.point).length() + vb.tolerance,
            ));
        }
        let base = self.work.tolerance().get();
        for (v, gap) in gaps {
            let t = self.vertex_tolerance.entry(v).or_insert(base);
            *t = t.max(gap);
        }
        Ok(())
    }

    fn vertex(&mut self, v: VertexRef) -> Result<VertexId> {
        if let Some(&id) = self.vertices.get(&v) {
            return Ok(id);
        }
        let base = self.work.tolerance().get();
        let own = match v {
            VertexRef::Operand(id) => self.work.vertex(id)?.tolerance,
            VertexRef::New(_) => base,
        };
        let tol = own.max(self.vertex_tolerance.get(&v).copied().unwrap_or(base));
        let id = self.out.add_vertex_with_tolerance(self.point(v)?, tol)?;
        self.vertices.insert(v, id);
        Ok(id)
    }

    fn edge(&mut self, a: &super::split::Arc) -> Result<EdgeId> {
        if let Some(&id) = self.edges.get(&a.of) {
            return Ok(id);
        }
        // the piece's vertices in its curve's direction
        let [s, e] = if a.reversed {
            [a.ends[1], a.ends[0]]
        } else {
            a.ends
        };
        let (vs, ve) = (self.vertex(s)?, self.vertex(e)?);
        let (curve, tolerance) = match a.of {
            PieceOf::Edge(edge, _) | PieceOf::PoleSpan(edge, ..) => {
                let src = self.work.edge(edge)?;
                let c = match self.curves.get(&src.curve) {
                    Some(&c) => c,
                    None => {
                        let curve = self.held_curve(self.work.curve(src.curve)?)?;
                        let c = self.out.add_curve(curve);
                        self.curves.insert(src.curve, c);
                        c
                    }
                };
                (c, src.tolerance)
            }
            PieceOf::Section(k) => {
                let c = match self.section_curves.get(&k) {
                    Some(&c) => c,
                    None => {
                        let c = self.out.add_curve(self.paves.sections[k].0.curve.clone());
                        self.section_curves.insert(k, c);
                        c
                    }
                };
                (c, self.work.tolerance().get())
            }
        };
        let id = self.out.add_edge(curve, a.range, vs, ve)?;
        if tolerance > self.out.tolerance().get() {
            self.out.widen_edge_tolerance(id, tolerance)?;
        }
        self.edges.insert(a.of, id);
        Ok(id)
    }

    /// A curve on a surface no kept face holds (the seam of a cylinder's side that
    /// coincides with the other operand's, now inside that one's face) moved onto a kept
    /// face's surface by the change of parameters between them; else its surface is
    /// added, so the result holds every surface its curves lie on.
    fn held_curve(&mut self, c: &CurveGeom) -> Result<CurveGeom> {
        let CurveGeom::OnSurface(on) = c else {
            return Ok(c.clone());
        };
        if self.held.contains(&on.surface) {
            return Ok(c.clone());
        }
        let tol = self.work.tolerance().get();
        for s in &self.held {
            if let Some(m) = uv_map(&on.surface, s, tol) {
                return Ok(CurveGeom::OnSurface(Box::new(CurveOnSurface {
                    surface: s.clone(),
                    pcurve: m.pcurve(&on.pcurve)?,
                })));
            }
        }
        self.out.add_surface(on.surface.clone());
        self.held.push(on.surface.clone());
        Ok(c.clone())
    }

    fn face(&mut self, k: &Kept) -> Result<crate::topology::FaceId> {
        let src = self.work.face(k.piece.source)?;
        let sid = match self.surfaces.get(&src.surface) {
            Some(&s) => s,
            None => {
                let s = self
                    .out
                    .add_surface(self.work.surface(src.surface)?.clone());
                self.surfaces.insert(src.surface, s);
                s
            }
        };
        let mut loops = Vec::with_capacity(k.piece.loops.len());
        for l in &k.piece.loops {
            let mut coedges = Vec::with_capacity(l.len());
            for a in l {
                coedges.push(Coedge {
                    edge: self.edge(a)?,
                    reversed: a.reversed,
                    pcurve: a.pcurve.clone(),
                });
            }
            loops.push(self.out.add_loop(coedges)?);
        }
        let outer = loops.remove(0);
        self.out
            .add_face(sid, outer, loops, src.reversed != k.flip)
            .map_err(|e| match e {
                Error::Trim(t) => Error::InvalidResult {
                    why: format!("a piece of face {}: {t}", k.piece.source.index()),
                },
                other => other,
            })
    }
}

/// The model of the kept pieces: faces, shells and solids, checked.
pub fn assemble(work: &Model, paves: &Paves, kept: &[Kept]) -> Result<Model> {
    let mut b = Builder {
        work,
        paves,
        out: Model::new(work.tolerance()),
        vertices: BTreeMap::new(),
        vertex_tolerance: BTreeMap::new(),
        curves: BTreeMap::new(),
        section_curves: BTreeMap::new(),
        surfaces: BTreeMap::new(),
        edges: BTreeMap::new(),
        held: Vec::new(),
    };
    for k in kept {
        let s = work.surface(work.face(k.piece.source)?.surface)?;
        if !b.held.contains(s) {
            b.held.push(s.clone());
        }
    }
    b.measure_vertex_tolerances()?;
    let mut faces = Vec::with_capacity(kept.len());
    for k in kept {
        faces.push(b.face(k)?);
    }
    let mut out = b.out;
    // a hole tangent to a wall: the faces meeting along the line, pair by pair
    super::touching::separate_touching_pairs(&mut out, &faces)?;
    let mut outer: Vec<(ShellId, f64)> = Vec::new();
    let mut voids: Vec<ShellId> = Vec::new();
    let parts = components::connected_faces(&out, &faces, |_| true)?;
    let single = parts.len() == 1;
    for part in parts {
        let shell = out.add_shell(part)?;
        let problems = check::check_closed_shell(&out, shell)?;
        if let Some(p) = problems.first() {
            return Err(Error::InvalidResult {
                why: format!("{p}"),
            });
        }
        // one closed shell bounds a solid from outside (its faces keep the operands'
        // outward sides); among several, the sign of the volume tells voids apart
        let v = if single {
            1.0
        } else {
            mass::shell_volume(&out, shell)?
        };
        if v > 0.0 {
            outer.push((shell, v));
        } else {
            voids.push(shell);
        }
    }
    // outer shells, smallest first, so a void goes to the smallest that holds it
    outer.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut solids: Vec<Vec<ShellId>> = outer.iter().map(|&(s, _)| vec![s]).collect();
    if !voids.is_empty() {
        let mut probe = out.clone();
        let mut holders = Vec::with_capacity(outer.len());
        for &(s, _) in &outer {
            holders.push(probe.add_solid(vec![s])?);
        }
        for v in voids {
            let f = out.shell(v)?.faces[0];
            let face = out.face(f)?;
            let e = out.loop_(face.outer)?.coedges[0].edge;
            let p = out.vertex(out.edge(e)?.start)?.point;
            let mut home = None;
            for (k, &h) in holders.iter().enumerate() {
                if SolidClassifier::new(&probe, h)?.classify(p)? == PointClass::Inside {
                    home = Some(k);
                    break;
                }
            }
            match home {
                Some(k) => solids[k].push(v),
                None => {
                    return Err(Error::InvalidResult {
                        why: "a shell turned inside out lies in no solid".into(),
                    })
                }
            }
        }
    }
    for shells in solids {
        out.add_solid(shells)?;
    }
    Ok(out)
}
