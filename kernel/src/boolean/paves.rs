//! The intersection stage's shared store: every point where a section edge ends is
//! placed once, as the operand vertex it lies on or as one new vertex, and every
//! operand edge a section crosses records the parameters where it will be split (its
//! paves), so the split edges and the section edges share their vertices by identity.

use super::broad_phase::candidate_pairs;
use super::section::{section_edges, EdgeHit, FaceSection, SectionEdge};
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
    /// Pairs of faces on one surface (their overlap is settled by the split stage).
    pub same_domain: Vec<(FaceId, FaceId)>,
}

/// Intersects the faces of `first` with those of `second`: the candidate pairs' section
/// edges, their ends placed as vertices once, and the paves of the edges they cross.
pub fn fill(model: &Model, first: &[FaceId], second: &[FaceId]) -> Result<Paves> {
    let mut out = Paves::default();
    for (a, b) in candidate_pairs(model, first, second)? {
        match section_edges(model, a, b)? {
            FaceSection::SameDomain => out.same_domain.push((a, b)),
            FaceSection::Edges(edges) => {
                for e in edges {
                    let ends = match (&e.ends[0][..], &e.ends[1][..]) {
                        ([], _) | (_, []) => {
                            out.points.push(e.curve.point(e.range.0)?);
                            let v = VertexRef::New(out.points.len() - 1);
                            [v, v]
                        }
                        (h0, h1) => [out.place(model, h0)?, out.place(model, h1)?],
                    };
                    out.sections.push((e, ends));
                }
            }
        }
    }
    for paves in out.splits.values_mut() {
        paves.sort_by(|x, y| x.0.total_cmp(&y.0));
        paves.dedup_by(|x, y| x.1 == y.1);
    }
    Ok(out)
}

impl Paves {
    /// The vertex of one section end (the boundary edges crossing there): the operand
    /// vertex an edge ends at, if the end is one, else the new vertex within the
    /// tolerance of it, else a new one; a pave on every edge crossed inside its range
    /// (an edge that passes through the other operand's vertex is split there too).
    fn place(&mut self, model: &Model, hits: &[EdgeHit]) -> Result<VertexRef> {
        let tol = model.tolerance().get();
        let mut at_vertex = None;
        for h in hits {
            let e = model.edge(h.edge)?;
            for v in [e.start, e.end] {
                let vx = model.vertex(v)?;
                if at_vertex.is_none() && (vx.point - h.point).length() <= vx.tolerance.max(tol) {
                    at_vertex = Some(VertexRef::Operand(v));
                }
            }
        }
        let p = hits[0].point;
        let vertex = match at_vertex {
            Some(v) => v,
            None => match self.points.iter().position(|q| (*q - p).length() <= tol) {
                Some(i) => VertexRef::New(i),
                None => {
                    self.points.push(p);
                    VertexRef::New(self.points.len() - 1)
                }
            },
        };
        for h in hits {
            let e = model.edge(h.edge)?;
            if let VertexRef::Operand(v) = vertex {
                if v == e.start || v == e.end {
                    continue;
                }
            }
            self.splits.entry(h.edge).or_default().push((h.t, vertex));
        }
        Ok(vertex)
    }
}
