//! Marching cubes (Lorensen and Cline 1987) over the sampled blocks: the vertices are
//! the edge crossings, shared by every cell around an edge; each cell patch is fanned
//! into triangles. The patches resolve ambiguous faces by the asymptotic decider, so the
//! surface is closed and oriented; its edges and corners are cut off at the cell scale.
//!
//! A patch that crosses one face twice is fanned from a vertex at its centre instead: a
//! diagonal between two crossings of that face could also be the neighbour's, and the
//! mesh edge would then have four triangles.

use super::grid::{cell_edge, Block, Grid};
use super::meshing::{inconsistent, BlockIndex};
use crate::error::Result;
use crate::math::DVec3;
use crate::mesh::{Mesh, TriangleGroup};
use rayon::prelude::*;

/// The mesh whose vertices are the crossings the blocks own.
pub(crate) fn extract(grid: &Grid, blocks: &[Block], index: &BlockIndex) -> Result<Mesh> {
    let mut base = Vec::with_capacity(blocks.len() + 1);
    base.push(0u32);
    for b in blocks {
        base.push(base[base.len() - 1] + b.owned);
    }
    let parts: Vec<Part> = blocks
        .par_iter()
        .map(|block| block_triangles(grid, blocks, index, &base, block))
        .collect::<Result<_>>()?;
    let mut positions = Vec::with_capacity(base[blocks.len()] as usize);
    let mut normals = Vec::with_capacity(positions.capacity());
    for b in blocks {
        positions.extend_from_slice(&b.points[..b.owned as usize]);
        normals.extend_from_slice(&b.normals[..b.owned as usize]);
    }
    let mut triangles = Vec::new();
    for part in parts {
        let first = positions.len() as u32;
        positions.extend_from_slice(&part.centres);
        normals.extend_from_slice(&part.centre_normals);
        triangles.extend(part.triangles.iter().map(|t| {
            t.map(|v| {
                if v & CENTRE != 0 {
                    first + (v & !CENTRE)
                } else {
                    v
                }
            })
        }));
    }
    Ok(Mesh {
        groups: vec![TriangleGroup {
            vertices: (0..positions.len() as u32).collect(),
            normals,
            triangles,
        }],
        positions,
    })
}

/// Marks a block's own centre vertex in its triangles until the vertices are numbered.
const CENTRE: u32 = 1 << 31;

/// One block's triangles and the centre vertices they use.
struct Part {
    triangles: Vec<[u32; 3]>,
    centres: Vec<DVec3>,
    centre_normals: Vec<DVec3>,
}

/// The faces of the cell edge `e` lies on, as bits `2 axis + side`.
fn faces_of(e: u8) -> u8 {
    let a = e / 4;
    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
    1 << (2 * b + (e & 1)) | 1 << (2 * c + (e >> 1 & 1))
}

/// Whether two crossings of the loop that are not neighbours on it share a face.
fn crosses_a_face_twice(edges: &[u8]) -> bool {
    let n = edges.len();
    (0..n).any(|i| {
        (i + 2..n).any(|j| (i, j) != (0, n - 1) && faces_of(edges[i]) & faces_of(edges[j]) != 0)
    })
}

fn block_triangles(
    grid: &Grid,
    blocks: &[Block],
    index: &BlockIndex,
    base: &[u32],
    block: &Block,
) -> Result<Part> {
    let b = grid.block();
    let origin = block.coord.map(|i| (i * b) as i64);
    let mut out = Part {
        triangles: Vec::new(),
        centres: Vec::new(),
        centre_normals: Vec::new(),
    };
    let mut ring = Vec::with_capacity(12);
    let mut at = Vec::with_capacity(12);
    for ([i, j, k], p) in block.surface_cells(b) {
        for l in 0..p.count as usize {
            ring.clear();
            at.clear();
            let edges = &p.edges[p.starts[l] as usize..p.starts[l + 1] as usize];
            for &e in edges {
                let (axis, c) = cell_edge([i, j, k], e);
                let g = [0, 1, 2].map(|q| origin[q] + c[q] as i64);
                let (owner, local) = index.locate(grid, g).ok_or_else(inconsistent)?;
                let ob = &blocks[owner];
                let x = ob.crossing_of[Block::edge_index(b, axis, local)];
                if x >= ob.owned {
                    return Err(inconsistent());
                }
                ring.push(base[owner] + x);
                at.push((ob.points[x as usize], ob.normals[x as usize]));
            }
            if crosses_a_face_twice(edges) {
                let k = at.len() as f64;
                let c = CENTRE | out.centres.len() as u32;
                out.centres.push(at.iter().map(|a| a.0).sum::<DVec3>() / k);
                let n = at.iter().map(|a| a.1).sum::<DVec3>().normalize_or_zero();
                out.centre_normals
                    .push(if n == DVec3::ZERO { at[0].1 } else { n });
                for t in 0..ring.len() {
                    out.triangles.push([c, ring[t], ring[(t + 1) % ring.len()]]);
                }
            } else {
                for t in 1..ring.len() - 1 {
                    out.triangles.push([ring[0], ring[t], ring[t + 1]]);
                }
            }
        }
    }
    Ok(out)
}
