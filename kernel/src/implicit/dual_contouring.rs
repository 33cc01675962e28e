//! Manifold dual contouring (Ju et al. 2002, with Nielson's dual marching cubes for the
//! topology): one vertex per cell patch, at the minimizer of the tangent planes of the
//! patch's crossings kept inside the cell, and one quad per crossing edge joining the
//! vertices of the four patches through it. A patch is a disk in the closed surface of
//! the cell patches, so the quads form a closed oriented surface, and the tangent
//! planes put vertices on the solid's edges and corners: they stay sharp.

use super::grid::{cell_edge, Block, Grid, Sampler};
use super::meshing::{inconsistent, BlockIndex};
use super::qef::Qef;
use crate::error::Result;
use crate::math::DVec3;
use crate::mesh::{Mesh, TriangleGroup};
use rayon::prelude::*;

/// Around an edge along axis `a`, the four cells counter-clockwise about `+a`, as
/// offsets on the axes `a + 1` and `a + 2`.
const AROUND: [(i64, i64); 4] = [(-1, -1), (0, -1), (0, 0), (-1, 0)];

/// One block's vertices: per cell, the index of its first patch's vertex.
struct Vertices {
    positions: Vec<DVec3>,
    normals: Vec<DVec3>,
    first: Vec<u32>,
}

/// The mesh with a vertex per cell patch and a quad (two triangles) per crossing edge.
pub(crate) fn extract(grid: &Grid, blocks: &[Block], index: &BlockIndex) -> Result<Mesh> {
    let vertices: Vec<Vertices> = blocks
        .par_iter()
        .map_init(Sampler::default, |s, b| block_vertices(grid, s, b))
        .collect();
    let mut base = Vec::with_capacity(blocks.len() + 1);
    base.push(0u32);
    for v in &vertices {
        base.push(base[base.len() - 1] + v.positions.len() as u32);
    }
    let positions: Vec<DVec3> = vertices
        .iter()
        .flat_map(|v| v.positions.iter().copied())
        .collect();
    let quads: Vec<Vec<[u32; 3]>> = blocks
        .par_iter()
        .map(|block| block_quads(grid, blocks, index, &vertices, &base, &positions, block))
        .collect::<Result<_>>()?;
    let normals = vertices
        .iter()
        .flat_map(|v| v.normals.iter().copied())
        .collect();
    Ok(Mesh {
        groups: vec![TriangleGroup {
            vertices: (0..positions.len() as u32).collect(),
            normals,
            triangles: quads.concat(),
        }],
        positions,
    })
}

fn block_vertices(grid: &Grid, sampler: &mut Sampler, block: &Block) -> Vertices {
    let b = grid.block();
    let h = grid.cell();
    let mut out = Vertices {
        positions: Vec::new(),
        normals: Vec::new(),
        first: vec![u32::MAX; (b * b * b) as usize],
    };
    let origin = block.coord.map(|i| i * b);
    let mut cells = Vec::new();
    for k in 0..b {
        for j in 0..b {
            for i in 0..b {
                let Some(p) = block.patches(b, [i, j, k]) else {
                    continue;
                };
                let lo = grid.point([origin[0] + i, origin[1] + j, origin[2] + k]);
                let hi = lo + DVec3::splat(h);
                out.first[((k * b + j) * b + i) as usize] = out.positions.len() as u32;
                for l in 0..p.count as usize {
                    let mut q = Qef::default();
                    for &e in &p.edges[p.starts[l] as usize..p.starts[l + 1] as usize] {
                        let (axis, c) = cell_edge([i, j, k], e);
                        let x = block.crossing_of[Block::edge_index(b, axis, c)] as usize;
                        q.add(block.points[x], block.normals[x]);
                    }
                    let (x, minimizer) = q.solve(lo, hi);
                    out.positions.push(x);
                    out.normals.push(q.normal(DVec3::Z));
                    cells.push((lo, hi, if minimizer { 1.0 / 3.0 } else { 1.0 }));
                }
            }
        }
    }
    // The minimizer of the tangent planes lies outside a convex patch by about 3/2 of
    // what makes the mesh enclose the right volume (the circumscribed polygon's error is
    // half the inscribed one's, of the other sign): a third of a Newton step toward the
    // surface leaves the balance. Vertices on the surface (edges, corners) stay; one
    // the planes could not place goes onto the surface.
    let mut duals = Vec::new();
    sampler.clipped_gradients(grid, &block.tape, &out.positions, &mut duals);
    for ((p, d), (lo, hi, fraction)) in out.positions.iter_mut().zip(&duals).zip(&cells) {
        let g = DVec3::new(d[1], d[2], d[3]);
        let step = d[0] / g.length_squared() * g;
        if step.is_finite() {
            *p = (*p - step * *fraction).clamp(*lo, *hi);
        }
    }
    out
}

fn block_quads(
    grid: &Grid,
    blocks: &[Block],
    index: &BlockIndex,
    vertices: &[Vertices],
    base: &[u32],
    positions: &[DVec3],
    block: &Block,
) -> Result<Vec<[u32; 3]>> {
    let b = grid.block();
    let origin = block.coord.map(|i| (i * b) as i64);
    let mut out = Vec::with_capacity(2 * block.owned as usize);
    for x in 0..block.owned as usize {
        let (axis, c) = block.edges[x];
        let a = axis as usize;
        let (ab, ac) = ((a + 1) % 3, (a + 2) % 3);
        let mut quad = [0u32; 4];
        for (slot, &(db, dc)) in AROUND.iter().enumerate() {
            let mut g = [0, 1, 2].map(|q| origin[q] + c[q] as i64);
            g[ab] += db;
            g[ac] += dc;
            let (owner, local) = index.locate(grid, g).ok_or_else(inconsistent)?;
            let p = blocks[owner].patches(b, local).ok_or_else(inconsistent)?;
            // The edge as the cell names it: the bit of each other axis is set where
            // the edge lies on the cell's high side.
            let e = 4 * axis + (db == -1) as u8 + 2 * (dc == -1) as u8;
            let l = p.loop_of[e as usize];
            if l == super::cell_patches::NONE {
                return Err(inconsistent());
            }
            let cell = ((local[2] * b + local[1]) * b + local[0]) as usize;
            quad[slot] = base[owner] + vertices[owner].first[cell] + l as u32;
        }
        // The quad turns about +a; the surface faces the outside end of the edge.
        let low_inside = block.values[super::grid::corner_index(b, c)] < 0.0;
        if !low_inside {
            quad.reverse();
        }
        let [t, u] = split(quad, positions);
        out.push(t);
        out.push(u);
    }
    Ok(out)
}

/// The two triangles of a quad, split along the diagonal whose triangles fold least.
fn split(q: [u32; 4], positions: &[DVec3]) -> [[u32; 3]; 2] {
    let p = q.map(|i| positions[i as usize]);
    let normal =
        |a: usize, b: usize, c: usize| (p[b] - p[a]).cross(p[c] - p[a]).normalize_or_zero();
    let fold02 = normal(0, 1, 2).dot(normal(0, 2, 3));
    let fold13 = normal(0, 1, 3).dot(normal(1, 2, 3));
    if fold02 >= fold13 {
        [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
    } else {
        [[q[0], q[1], q[3]], [q[1], q[2], q[3]]]
    }
}
