//! Faces in connected parts: two faces are in one part when a chain of shared edges
//! joins them.

use super::ids::{EdgeId, FaceId};
use super::model::Model;
use crate::Result;
use std::collections::HashMap;

/// `faces` grouped into parts joined by the edges that `joins` admits, each part
/// in the order its faces come in `faces`, the parts in the order of their first
/// faces.
pub fn connected_faces(
    model: &Model,
    faces: &[FaceId],
    joins: impl Fn(EdgeId) -> bool,
) -> Result<Vec<Vec<FaceId>>> {
    // union-find over the faces, by the first face to use each edge
    let mut parent: Vec<usize> = (0..faces.len()).collect();
    fn root(p: &mut [usize], mut k: usize) -> usize {
        while p[k] != k {
            p[k] = p[p[k]];
            k = p[k];
        }
        k
    }
    let mut first_use: HashMap<EdgeId, usize> = HashMap::new();
    for (k, &f) in faces.iter().enumerate() {
        let face = model.face(f)?;
        for &l in std::iter::once(&face.outer).chain(&face.holes) {
            for c in &model.loop_(l)?.coedges {
                if !joins(c.edge) {
                    continue;
                }
                match first_use.get(&c.edge) {
                    Some(&j) => {
                        let (a, b) = (root(&mut parent, j), root(&mut parent, k));
                        parent[a] = b;
                    }
                    None => {
                        first_use.insert(c.edge, k);
                    }
                }
            }
        }
    }
    let mut parts: Vec<(usize, Vec<FaceId>)> = Vec::new();
    for (k, &f) in faces.iter().enumerate() {
        let r = root(&mut parent, k);
        match parts.iter_mut().find(|(x, _)| *x == r) {
            Some((_, v)) => v.push(f),
            None => parts.push((r, vec![f])),
        }
    }
    Ok(parts.into_iter().map(|(_, v)| v).collect())
}
