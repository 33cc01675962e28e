//! Manifold dual contouring (Ju et al. 2002, with Nielson's dual marching cubes for the
//! topology): one vertex per cell patch, at the minimizer of the tangent planes of the
//! patch's crossings kept inside the cell, and one quad per crossing edge joining the
//! vertices of the four patches through it. A patch is a disk in the closed surface of
//! the cell patches, so the quads form a closed oriented surface, and the tangent
//! planes put vertices on the solid's edges and corners: they stay sharp.

use super::cell_patches::{edge_between, face_corners, NONE};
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
    let quads: Vec<Quads> = blocks
        .par_iter()
        .map(|block| block_quads(grid, blocks, index, &vertices, &base, &positions, block))
        .collect::<Result<_>>()?;
    let mut positions = positions;
    let mut normals: Vec<DVec3> = vertices
        .iter()
        .flat_map(|v| v.normals.iter().copied())
        .collect();
    // Segment vertices: one per key, numbered after the cell vertices in key order.
    let mut segments: Vec<(u64, DVec3, DVec3)> = quads
        .iter()
        .flat_map(|q| q.polygons.iter().flatten())
        .filter_map(|c| match *c {
            Corner::Segment(k, p, n) => Some((k, p, n)),
            Corner::Vertex(_) => None,
        })
        .collect();
    segments.sort_by_key(|s| s.0);
    segments.dedup_by_key(|s| s.0);
    let first = positions.len() as u32;
    for &(_, p, n) in &segments {
        positions.push(p);
        normals.push(n);
    }
    let mut triangles = Vec::new();
    for q in quads {
        triangles.extend_from_slice(&q.triangles);
        for poly in &q.polygons {
            let ids: Vec<u32> = poly
                .iter()
                .map(|c| match *c {
                    Corner::Vertex(v) => v,
                    Corner::Segment(k, _, _) => {
                        first + segments.partition_point(|s| s.0 < k) as u32
                    }
                })
                .collect();
            // Fan from the first segment vertex: its two edges to the cells are this
            // polygon's and its neighbour's only.
            let at = poly
                .iter()
                .position(|c| matches!(c, Corner::Segment(..)))
                .unwrap_or(0);
            let n = ids.len();
            for k in 1..n - 1 {
                triangles.push([ids[at], ids[(at + k) % n], ids[(at + k + 1) % n]]);
            }
        }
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
    for ([i, j, k], p) in block.surface_cells(b) {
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

/// A corner of a quad: a cell vertex, or the vertex put on a segment both of whose
/// cells' patches cross their shared face twice (keyed by the segment's lower edge).
#[derive(Clone, Copy)]
enum Corner {
    Vertex(u32),
    Segment(u64, DVec3, DVec3),
}

/// One block's quads: split into triangles, and those with segment vertices kept as
/// polygons until those vertices are numbered.
struct Quads {
    triangles: Vec<[u32; 3]>,
    polygons: Vec<Vec<Corner>>,
}

/// The global key of the lattice edge along `axis` from global corner `g`.
fn edge_key(grid: &Grid, axis: u8, g: [i64; 3]) -> u64 {
    let m = grid.cells() as u64 + 1;
    ((g[0] as u64 * m + g[1] as u64) * m + g[2] as u64) * 3 + axis as u64
}

/// The four edges of cell face `f`.
fn face_edges(f: u8) -> [u8; 4] {
    let c = face_corners(f);
    [0, 1, 2, 3].map(|k| edge_between(c[k], c[(k + 1) % 4]))
}

#[allow(clippy::too_many_arguments)]
fn block_quads(
    grid: &Grid,
    blocks: &[Block],
    index: &BlockIndex,
    vertices: &[Vertices],
    base: &[u32],
    positions: &[DVec3],
    block: &Block,
) -> Result<Quads> {
    let b = grid.block();
    let origin = block.coord.map(|i| (i * b) as i64);
    let mut out = Quads {
        triangles: Vec::with_capacity(2 * block.owned as usize),
        polygons: Vec::new(),
    };
    for x in 0..block.owned as usize {
        let (axis, c) = block.edges[x];
        let a = axis as usize;
        let (ab, ac) = ((a + 1) % 3, (a + 2) % 3);
        let mut quad = [0u32; 4];
        let mut cells = [(0usize, [0u32; 3], [0i64; 3], 0u8, 0u8); 4];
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
            if l == NONE {
                return Err(inconsistent());
            }
            let cell = ((local[2] * b + local[1]) * b + local[0]) as usize;
            quad[slot] = base[owner] + vertices[owner].first[cell] + l as u32;
            cells[slot] = (owner, local, g, e, l);
        }
        // Between cells s and s + 1 (they share a face through the edge), a segment
        // vertex where both patches cross that face twice.
        let mut corners: Vec<Corner> = Vec::new();
        for s in 0..4 {
            corners.push(Corner::Vertex(quad[s]));
            let t = (s + 1) % 4;
            // The shared face lies across axis b for slot pairs 0-1 and 2-3, across c
            // otherwise; each cell sees it on its high side where its offset is -1.
            let (across, off_s, off_t) = if s % 2 == 0 {
                (ab, AROUND[s].0, AROUND[t].0)
            } else {
                (ac, AROUND[s].1, AROUND[t].1)
            };
            let face = |off: i64| 2 * across as u8 + (off == -1) as u8;
            let doubly = |slot: usize, f: u8| {
                let (owner, local, _, _, l) = cells[slot];
                blocks[owner]
                    .patches(b, local)
                    .is_some_and(|p| face_edges(f).iter().all(|&fe| p.loop_of[fe as usize] == l))
            };
            if doubly(s, face(off_s)) && doubly(t, face(off_t)) {
                corners.push(segment_corner(grid, blocks, &cells[s], face(off_s)));
            }
        }
        let low_inside = block.values[super::grid::corner_index(b, c)] < 0.0;
        if corners.len() == 4 {
            // The quad turns about +a; the surface faces the outside end of the edge.
            if !low_inside {
                quad.reverse();
            }
            let [t, u] = split(quad, positions);
            out.triangles.push(t);
            out.triangles.push(u);
        } else {
            if !low_inside {
                corners.reverse();
            }
            out.polygons.push(corners);
        }
    }
    Ok(out)
}

/// The segment vertex for the segment through `cell`'s edge on face `f`: the middle of
/// the segment's two crossings.
fn segment_corner(
    grid: &Grid,
    blocks: &[Block],
    cell: &(usize, [u32; 3], [i64; 3], u8, u8),
    f: u8,
) -> Corner {
    let &(owner, local, g, e, _) = cell;
    let block = &blocks[owner];
    let b = grid.block();
    let p = block.patches(b, local);
    let on_face = face_edges(f);
    // The loop neighbour of e that lies on the face is the segment's other end.
    let partner = p
        .and_then(|p| {
            let l = p.loop_of[e as usize] as usize;
            let lp = &p.edges[p.starts[l] as usize..p.starts[l + 1] as usize];
            let i = lp.iter().position(|&x| x == e)?;
            let (prev, next) = (lp[(i + lp.len() - 1) % lp.len()], lp[(i + 1) % lp.len()]);
            [prev, next].into_iter().find(|x| on_face.contains(x))
        })
        .unwrap_or(e);
    let crossing = |edge: u8| {
        let (axis, corner) = cell_edge(local, edge);
        let k = block.crossing_of[Block::edge_index(b, axis, corner)] as usize;
        let low = super::cell_patches::edge_corners(edge).0;
        let gc = [0, 1, 2].map(|q| g[q] + (low >> q & 1) as i64);
        (
            edge_key(grid, axis, gc),
            block.points.get(k).copied(),
            block.normals.get(k).copied(),
        )
    };
    let (k0, p0, n0) = crossing(e);
    let (k1, p1, n1) = crossing(partner);
    let (p0, p1) = (p0.unwrap_or_default(), p1.unwrap_or_default());
    let n = (n0.unwrap_or_default() + n1.unwrap_or_default()).normalize_or_zero();
    Corner::Segment(
        k0.min(k1),
        0.5 * (p0 + p1),
        if n == DVec3::ZERO { DVec3::Z } else { n },
    )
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
