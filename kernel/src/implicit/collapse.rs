//! Adaptive leaves for dual contouring: the octree inside one block, built bottom-up
//! from its cells, where eight leaves merge into their parent when one vertex can stand
//! for all of them (Ju et al. 2002, §4).
//!
//! A merge must keep the surface's topology. The parent's corner signs must give one
//! disk (one loop, no ambiguous face), and the signs at the middle of each of its edges
//! and faces, and at its centre, must each agree with one of the corners of that edge,
//! face or cube. Every child is then a disk or empty, joined to the others as the
//! parent's single patch is. A merge must also keep the geometry: the merged planes'
//! minimizer lies in the parent and within the caller's distance of the planes (RMS),
//! so flat faces, straight edges and corners merge, and curved parts only where they
//! are flat to that distance.

use super::cell_patches::{ambiguous_faces, edge_corners, face_corners, patches};
use super::grid::{corner_index, Block};
use super::qef::Qef;
use crate::math::DVec3;

/// A node of the block's octree.
#[derive(Clone, Copy)]
enum Node {
    /// The surface misses it.
    Empty,
    /// One vertex stands for its surface, at the minimizer of these planes.
    Leaf(Qef),
    /// It keeps its children.
    Split,
}

/// A merged leaf: its low local corner, its side in cells, and its crossings' planes.
pub(crate) struct Cluster {
    pub corner: [u32; 3],
    pub side: u32,
    pub qef: Qef,
}

/// No cluster.
pub(crate) const UNCLUSTERED: u32 = u32::MAX;

/// The merged leaves of `block` (`b` cells per side, a power of two) and, per cell, the
/// index of the one covering it ([`UNCLUSTERED`] for a cell that keeps its own
/// vertices). `leaf(cell)` gives the planes of a cell with one patch and no ambiguous
/// face (the cells that may merge); `split` lists nodes (low corner, side) that keep
/// their children; `point` maps a local lattice corner to space; `limit` is the RMS
/// distance a merged vertex may keep from its planes.
pub(crate) fn collapse(
    block: &Block,
    b: u32,
    leaf: impl Fn(usize) -> Option<Qef>,
    split: &[([u32; 3], u32)],
    point: impl Fn([u32; 3]) -> DVec3,
    limit: f64,
) -> (Vec<Cluster>, Vec<u32>) {
    let cell = |c: [u32; 3]| {
        let i = ((c[2] * b + c[1]) * b + c[0]) as usize;
        match leaf(i) {
            _ if block.cell_patch[i] == 0 => Node::Empty,
            Some(q) => Node::Leaf(q),
            None => Node::Split,
        }
    };
    let inside = |p: [u32; 3]| block.values[corner_index(b, p)] < 0.0;
    // levels[l]: the nodes of side 2^(l + 1) cells.
    let mut levels: Vec<Vec<Node>> = Vec::new();
    let mut side = 2;
    while side <= b {
        let n = b / side;
        let mut parents = Vec::with_capacity((n * n * n) as usize);
        for z in 0..n {
            for y in 0..n {
                for x in 0..n {
                    let kids = (0..8u32).map(|k| {
                        let c = [2 * x + (k & 1), 2 * y + (k >> 1 & 1), 2 * z + (k >> 2)];
                        match levels.last() {
                            None => cell(c),
                            Some(children) => {
                                let m = 2 * n;
                                children[((c[2] * m + c[1]) * m + c[0]) as usize]
                            }
                        }
                    });
                    let corner = [x, y, z].map(|q| q * side);
                    parents.push(if split.contains(&(corner, side)) {
                        Node::Split
                    } else {
                        merge(kids, corner, side, &inside, &point, limit)
                    });
                }
            }
        }
        levels.push(parents);
        side *= 2;
    }
    // A leaf whose parent is not one is a cluster's root.
    let mut clusters = Vec::new();
    let mut cover = vec![UNCLUSTERED; (b * b * b) as usize];
    for level in (0..levels.len()).rev() {
        let side = 2u32 << level;
        let n = b / side;
        for (i, node) in levels[level].iter().enumerate() {
            let Node::Leaf(qef) = *node else { continue };
            let i = i as u32;
            let c = [i % n, i / n % n, i / (n * n)];
            let parent_leaf = level + 1 < levels.len() && {
                let m = n / 2;
                let p = c.map(|q| q / 2);
                matches!(
                    levels[level + 1][((p[2] * m + p[1]) * m + p[0]) as usize],
                    Node::Leaf(_)
                )
            };
            if parent_leaf {
                continue;
            }
            let corner = c.map(|q| q * side);
            let id = clusters.len() as u32;
            for k in corner[2]..corner[2] + side {
                for j in corner[1]..corner[1] + side {
                    for i in corner[0]..corner[0] + side {
                        cover[((k * b + j) * b + i) as usize] = id;
                    }
                }
            }
            clusters.push(Cluster { corner, side, qef });
        }
    }
    (clusters, cover)
}

/// The parent of eight nodes, the cube of `side` cells from local corner `corner`.
fn merge(
    kids: impl Iterator<Item = Node>,
    corner: [u32; 3],
    side: u32,
    inside: &impl Fn([u32; 3]) -> bool,
    point: &impl Fn([u32; 3]) -> DVec3,
    limit: f64,
) -> Node {
    let mut planes: Option<Qef> = None;
    for kid in kids {
        match kid {
            Node::Split => return Node::Split,
            Node::Empty => {}
            Node::Leaf(q) => match &mut planes {
                Some(p) => p.merge(&q),
                None => planes = Some(q),
            },
        }
    }
    let Some(planes) = planes else {
        return Node::Empty;
    };
    if !keeps_topology(corner, side, inside) {
        return Node::Split;
    }
    let (lo, hi) = (point(corner), point(corner.map(|q| q + side)));
    let (x, minimizer) = planes.solve(lo, hi);
    let mean_square = planes.error(x) / planes.count().max(1) as f64;
    if minimizer && mean_square <= limit * limit {
        Node::Leaf(planes)
    } else {
        Node::Split
    }
}

/// Whether the cube's surface stays one disk with one vertex: its corners give one loop
/// crossing no face twice, and the middles of its edges and faces and its centre each
/// have the sign of one of their corners.
fn keeps_topology(corner: [u32; 3], side: u32, inside: &impl Fn([u32; 3]) -> bool) -> bool {
    let at = |k: u8| [0, 1, 2].map(|a| corner[a] + side * (k as u32 >> a & 1));
    let config = (0..8u8).fold(0u8, |c, k| c | (inside(at(k)) as u8) << k);
    if ambiguous_faces(config) != 0 || patches(config, 0).count != 1 {
        return false;
    }
    let agrees = |ks: &[u8]| {
        let mut sum = [0u32; 3];
        for &k in ks {
            let p = at(k);
            for a in 0..3 {
                sum[a] += p[a];
            }
        }
        let middle = sum.map(|q| q / ks.len() as u32);
        let sign = inside(middle);
        ks.iter().any(|&k| (config >> k & 1 == 1) == sign)
    };
    (0..12u8).all(|e| {
        let (a, b) = edge_corners(e);
        agrees(&[a, b])
    }) && (0..6u8).all(|f| agrees(&face_corners(f)))
        && agrees(&[0, 1, 2, 3, 4, 5, 6, 7])
}
