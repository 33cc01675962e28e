//! The intersection stage's shared store: every point where a section edge ends is
//! placed once, as the operand vertex it lies on or as one new vertex, and every
//! operand edge a section crosses records the parameters where it will be split (its
//! paves), so the split edges and the section edges share their vertices by identity.
//! The operands' vertices that coincide are merged first, and the edges of faces on
//! one surface are cut where they cross and matched where they coincide.

use super::broad_phase::candidate_pairs;
use super::same_domain;
use super::section::{face_edges, on_edge, section_edges, EdgeHit, FaceSection, SectionEdge};
use crate::math::DVec3;
use crate::topology::{EdgeId, FaceId, Model, VertexId};
use crate::Result;
use std::collections::BTreeMap;

/// A vertex of the result: one of the operands', or one the intersection placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum VertexRef {
    /// An operand vertex (a section ends where the operand already has one).
    Operand(VertexId),
    /// The `n`-th point of [`Paves::points`].
    New(usize),
}

/// What the intersection of two face sets found, with every vertex placed once.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Paves {
    /// The points of the new vertices.
    pub points: Vec<DVec3>,
    /// Per operand edge a section crosses inside its range: the parameters where it is
    /// split, increasing, with the vertex there.
    pub splits: BTreeMap<EdgeId, Vec<(f64, VertexRef)>>,
    /// The section edges, with the vertices they start and end at (a closed section no
    /// boundary crosses starts and ends at one new vertex, at the start of its range).
    pub sections: Vec<(SectionEdge, [VertexRef; 2])>,
    /// Pairs of faces on one surface, the first operand's face first.
    pub same_domain: Vec<(FaceId, FaceId)>,
    /// Each vertex of the second operand that lies on one of the first's: that one.
    pub merged: BTreeMap<VertexId, VertexId>,
    /// Each piece of a second operand edge that is a piece of a first operand edge:
    /// that piece, and whether the two run the same way.
    pub coincident: BTreeMap<EdgePieceId, (EdgePieceId, bool)>,
    /// Per face with faces of the other operand on its surface: the other operand's
    /// edges bounding those faces, whose pieces inside the face cut it.
    pub foreign: BTreeMap<FaceId, Vec<EdgeId>>,
    /// The operands' vertices by increasing x, with their reach (own or the model's
    /// tolerance, the wider), so a point on one finds it.
    known: Vec<KnownVertex>,
}

/// An operand vertex as a point finds it: its point, its reach and its id.
type KnownVertex = (DVec3, f64, VertexId);

/// A piece of an operand edge: the edge and the piece's place among its pieces.
pub type EdgePieceId = (EdgeId, usize);

/// A piece of an operand edge between two paves: its parameter range and vertices.
pub type EdgePiece = ((f64, f64), [VertexRef; 2]);

/// Intersects the faces of `first` with those of `second`: the vertices they share
/// merged; the candidate pairs' section edges, their ends placed as vertices once, and
/// the paves of the edges they cross; the edges of faces on one surface cut where they
/// cross and matched where they coincide.
pub fn fill(model: &Model, first: &[FaceId], second: &[FaceId]) -> Result<Paves> {
    let (merged, known) = merge_vertices(model, first, second)?;
    let mut out = Paves {
        merged,
        known,
        ..Paves::default()
    };
    let mut found = Vec::new();
    for (a, b) in candidate_pairs(model, first, second)? {
        match section_edges(model, a, b)? {
            FaceSection::SameDomain => out.same_domain.push((a, b)),
            FaceSection::Edges(edges) => found.extend(edges),
        }
    }
    let overlaps = same_domain::cross_edges(model, &mut out)?;
    for e in found {
        let ends = if e.closed {
            out.points.push(e.curve.point(e.range.0)?);
            let v = VertexRef::New(out.points.len() - 1);
            [v, v]
        } else {
            let mut ends = [VertexRef::New(0); 2];
            for (k, t) in [e.range.0, e.range.1].into_iter().enumerate() {
                ends[k] = match &e.ends[k][..] {
                    // where another section crosses it
                    [] => out.vertex_at(model, e.curve.point(t)?, &[])?,
                    hits => out.place(model, hits)?,
                };
            }
            ends
        };
        match e.along {
            // the edge is the section: cut at its ends, it cuts the other face
            Some(edge) => {
                if !e.closed {
                    for (v, t) in [(ends[0], e.range.0), (ends[1], e.range.1)] {
                        if let Some(s) = on_edge(model, edge, e.curve.point(t)?)? {
                            out.split_at(model, edge, s, v)?;
                        }
                    }
                }
                let of_first = face_edges(model, e.faces.0)?;
                let on_first = of_first.seams.contains(&edge) || of_first.boundary.contains(&edge);
                let other = if on_first { e.faces.1 } else { e.faces.0 };
                out.foreign.entry(other).or_default().push(edge);
            }
            None => out.sections.push((e, ends)),
        }
    }
    for edges in out.foreign.values_mut() {
        edges.sort_unstable();
        edges.dedup();
    }
    for paves in out.splits.values_mut() {
        paves.sort_by(|x, y| x.0.total_cmp(&y.0));
        paves.dedup_by(|x, y| x.1 == y.1);
    }
    same_domain::match_coincident(model, &mut out, &overlaps)?;
    Ok(out)
}

/// The vertices of the faces' edges.
fn vertices_of(model: &Model, faces: &[FaceId]) -> Result<Vec<VertexId>> {
    let mut out = Vec::new();
    for &f in faces {
        let face = model.face(f)?;
        for &l in std::iter::once(&face.outer).chain(&face.holes) {
            for c in &model.loop_(l)?.coedges {
                let e = model.edge(c.edge)?;
                out.extend([e.start, e.end]);
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// The vertices of the faces, with their reach, by increasing x.
fn known_vertices(model: &Model, faces: &[FaceId]) -> Result<Vec<KnownVertex>> {
    let tol = model.tolerance().get();
    let mut out = Vec::new();
    for v in vertices_of(model, faces)? {
        let x = model.vertex(v)?;
        out.push((x.point, x.tolerance.max(tol), v));
    }
    out.sort_by(|p, q| p.0.x.total_cmp(&q.0.x));
    Ok(out)
}

/// The vertex of `known` nearest `p` within both reaches (`reach` is the point's).
fn nearest_known(known: &[KnownVertex], p: DVec3, reach: f64) -> Option<VertexId> {
    let widest = known.iter().map(|k| k.1).fold(reach, f64::max);
    let start = known.partition_point(|k| k.0.x < p.x - widest);
    let mut best: Option<(f64, VertexId)> = None;
    for &(q, t, w) in known[start..].iter().take_while(|k| k.0.x <= p.x + widest) {
        let d = (q - p).length();
        if d <= t.max(reach) && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, w));
        }
    }
    best.map(|b| b.1)
}

/// Each vertex of the second faces within the tolerance (the wider of the two
/// vertices' and the model's) of a vertex of the first: the nearest such; and the
/// vertices of both, known.
fn merge_vertices(
    model: &Model,
    first: &[FaceId],
    second: &[FaceId],
) -> Result<(BTreeMap<VertexId, VertexId>, Vec<KnownVertex>)> {
    let a = known_vertices(model, first)?;
    let b = known_vertices(model, second)?;
    let mut merged = BTreeMap::new();
    for &(p, reach, v) in &b {
        if let Some(w) = nearest_known(&a, p, reach) {
            merged.insert(v, w);
        }
    }
    let mut known = a;
    known.extend(b.into_iter().filter(|k| !merged.contains_key(&k.2)));
    known.sort_by(|p, q| p.0.x.total_cmp(&q.0.x));
    Ok((merged, known))
}

impl Paves {
    /// The result's vertex of an operand vertex: the first operand's one it was merged
    /// with, or itself.
    pub fn vertex(&self, v: VertexId) -> VertexRef {
        VertexRef::Operand(*self.merged.get(&v).unwrap_or(&v))
    }

    /// The pieces of an operand edge between its paves, in the edge's direction.
    pub fn edge_pieces(&self, model: &Model, edge: EdgeId) -> Result<Vec<EdgePiece>> {
        let e = model.edge(edge)?;
        let mut cuts = vec![(e.range.0, self.vertex(e.start))];
        if let Some(split) = self.splits.get(&edge) {
            cuts.extend(split.iter().copied());
        }
        cuts.push((e.range.1, self.vertex(e.end)));
        Ok(cuts
            .windows(2)
            .map(|w| ((w[0].0, w[1].0), [w[0].1, w[1].1]))
            .collect())
    }

    /// The vertex at `p`: the (merged) vertex among `candidates` it lies on, else any
    /// operand vertex it lies on (a pole a section runs into), else the new vertex
    /// within the tolerance of it, else a new one.
    pub(super) fn vertex_at(
        &mut self,
        model: &Model,
        p: DVec3,
        candidates: &[VertexId],
    ) -> Result<VertexRef> {
        let tol = model.tolerance().get();
        for &v in candidates {
            let vx = model.vertex(v)?;
            if (vx.point - p).length() <= vx.tolerance.max(tol) {
                return Ok(self.vertex(v));
            }
        }
        if let Some(v) = nearest_known(&self.known, p, tol) {
            return Ok(self.vertex(v));
        }
        Ok(
            match self.points.iter().position(|q| (*q - p).length() <= tol) {
                Some(i) => VertexRef::New(i),
                None => {
                    self.points.push(p);
                    VertexRef::New(self.points.len() - 1)
                }
            },
        )
    }

    /// A pave of `edge` at `t` with `vertex`, unless that is one of the edge's ends.
    pub(super) fn split_at(
        &mut self,
        model: &Model,
        edge: EdgeId,
        t: f64,
        vertex: VertexRef,
    ) -> Result<()> {
        let e = model.edge(edge)?;
        if vertex != self.vertex(e.start) && vertex != self.vertex(e.end) {
            self.splits.entry(edge).or_default().push((t, vertex));
        }
        Ok(())
    }

    /// The vertex of one section end (the boundary edges crossing there): the operand
    /// vertex an edge ends at, if the end is one, else the new vertex within the
    /// tolerance of it, else a new one; a pave on every edge crossed inside its range
    /// (an edge that passes through the other operand's vertex is split there too).
    fn place(&mut self, model: &Model, hits: &[EdgeHit]) -> Result<VertexRef> {
        let mut ends = Vec::with_capacity(2 * hits.len());
        for h in hits {
            let e = model.edge(h.edge)?;
            ends.extend([e.start, e.end]);
        }
        let vertex = self.vertex_at(model, hits[0].point, &ends)?;
        for h in hits {
            self.split_at(model, h.edge, h.t, vertex)?;
        }
        Ok(vertex)
    }
}
