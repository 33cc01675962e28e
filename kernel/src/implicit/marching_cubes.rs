//! Marching cubes (Lorensen and Cline 1987) over the sampled blocks: the vertices are
//! the edge crossings, shared by every cell around an edge; each cell patch is fanned
//! into triangles. The patches resolve ambiguous faces by the asymptotic decider, so the
//! surface is closed and oriented; its edges and corners are cut off at the cell scale.

use super::grid::{cell_edge, Block, Grid};
use super::meshing::{inconsistent, BlockIndex};
use crate::error::Result;
use crate::mesh::{Mesh, TriangleGroup};
use rayon::prelude::*;

/// The mesh whose vertices are the crossings the blocks own.
pub(crate) fn extract(grid: &Grid, blocks: &[Block], index: &BlockIndex) -> Result<Mesh> {
    let mut base = Vec::with_capacity(blocks.len() + 1);
    base.push(0u32);
    for b in blocks {
        base.push(base[base.len() - 1] + b.owned);
    }
    let triangles: Vec<Vec<[u32; 3]>> = blocks
        .par_iter()
        .map(|block| block_triangles(grid, blocks, index, &base, block))
        .collect::<Result<_>>()?;
    let mut positions = Vec::with_capacity(base[blocks.len()] as usize);
    let mut normals = Vec::with_capacity(positions.capacity());
    for b in blocks {
        positions.extend_from_slice(&b.points[..b.owned as usize]);
        normals.extend_from_slice(&b.normals[..b.owned as usize]);
    }
    Ok(Mesh {
        groups: vec![TriangleGroup {
            vertices: (0..positions.len() as u32).collect(),
            normals,
            triangles: triangles.concat(),
        }],
        positions,
    })
}

fn block_triangles(
    grid: &Grid,
    blocks: &[Block],
    index: &BlockIndex,
    base: &[u32],
    block: &Block,
) -> Result<Vec<[u32; 3]>> {
    let b = grid.block();
    let origin = block.coord.map(|i| (i * b) as i64);
    let mut out = Vec::new();
    let mut ring = Vec::with_capacity(12);
    for k in 0..b {
        for j in 0..b {
            for i in 0..b {
                let Some(p) = block.patches(b, [i, j, k]) else {
                    continue;
                };
                for l in 0..p.count as usize {
                    ring.clear();
                    for &e in &p.edges[p.starts[l] as usize..p.starts[l + 1] as usize] {
                        let (axis, c) = cell_edge([i, j, k], e);
                        let g = [0, 1, 2].map(|q| origin[q] + c[q] as i64);
                        let (owner, local) = index.locate(grid, g).ok_or_else(inconsistent)?;
                        let ob = &blocks[owner];
                        let x = ob.crossing_of[Block::edge_index(b, axis, local)];
                        if x >= ob.owned {
                            return Err(inconsistent());
                        }
                        ring.push(base[owner] + x);
                    }
                    for t in 1..ring.len() - 1 {
                        out.push([ring[0], ring[t], ring[t + 1]]);
                    }
                }
            }
        }
    }
    Ok(out)
}
