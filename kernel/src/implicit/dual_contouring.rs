//! Manifold dual contouring (Ju et al. 2002, with Nielson's dual marching cubes for the
//! topology): one vertex per cell patch, at the minimizer of the tangent planes of the
//! patch's crossings kept inside the cell, and one quad per crossing edge joining the
//! vertices of the four patches through it. A patch is a disk in the closed surface of
//! the cell patches, so the quads form a closed oriented surface, and the tangent
//! planes put vertices on the solid's edges and corners: they stay sharp. Where cells
//! merge into a larger leaf ([`collapse`]) they share its vertex, and a quad through it
//! loses the corners that coincide, as on an adaptive octree's minimal edges.

use super::cell_patches::{ambiguous_faces, edge_between, face_corners, NONE};
use super::collapse::{self, UNCLUSTERED};
use super::grid::{cell_edge, Block, Grid, Sampler};
use super::meshing::{inconsistent, BlockIndex};
use super::qef::Qef;
use crate::error::Result;
use crate::math::DVec3;
use crate::mesh::{Mesh, TriangleGroup};
use rayon::prelude::*;
use std::sync::OnceLock;

/// Around an edge along axis `a`, the four cells counter-clockwise about `+a`, as
/// offsets on the axes `a + 1` and `a + 2`.
const AROUND: [(i64, i64); 4] = [(-1, -1), (0, -1), (0, 0), (-1, 0)];

/// One block's vertices: per cell, the index of its first patch's vertex; the merged
/// leaves' vertices come first, one per entry of `clusters` (low corner, side).
struct Vertices {
    positions: Vec<DVec3>,
    normals: Vec<DVec3>,
    first: Vec<u32>,
    clusters: Vec<([u32; 3], u32)>,
}

/// The mesh with a vertex per cell patch (or merged leaf) and a quad (two triangles)
/// per crossing edge. A merged leaf's vertex may fold a triangle it shares with smaller
/// leaves over (a sliver whose apex lies past its base); such a leaf is split and the
/// block's vertices made again, so the mesh keeps its orientation everywhere.
pub(crate) fn extract(
    grid: &Grid,
    blocks: &[Block],
    index: &BlockIndex,
    collapse: f64,
) -> Result<Mesh> {
    let mut split: Vec<Vec<([u32; 3], u32)>> = vec![Vec::new(); blocks.len()];
    let mut vertices: Vec<Vertices> = blocks
        .par_iter()
        .map_init(Sampler::default, |s, b| {
            block_vertices(grid, s, b, collapse, &[])
        })
        .collect();
    // A block's crossing edges touch its cells and those of the blocks one lower on
    // any axes: it is checked where one of those has merged leaves, then again where
    // one was made again.
    let neighbours = |b: usize, sign: i64| {
        let c = blocks[b].coord.map(i64::from);
        (0..8).filter_map(move |k| index.block_at([0, 1, 2].map(|a| c[a] + sign * (k >> a & 1))))
    };
    let mut check: Vec<usize> = (0..blocks.len())
        .filter(|&b| neighbours(b, -1).any(|n| !vertices[n].clusters.is_empty()))
        .collect();
    // Each round splits at least one merged leaf, and leaves never merge again: the
    // rounds end, at the latest when no merged leaf is left near a fold.
    while collapse > 0.0 && !check.is_empty() {
        let mut folded: Vec<(usize, usize)> = check
            .par_iter()
            .map(|&b| block_folds(grid, blocks, index, &vertices, &blocks[b]))
            .collect::<Result<Vec<_>>>()?
            .concat();
        if folded.is_empty() {
            break;
        }
        folded.sort_unstable();
        folded.dedup();
        for &(b, c) in &folded {
            split[b].push(vertices[b].clusters[c]);
        }
        let mut again: Vec<usize> = folded.iter().map(|f| f.0).collect();
        again.dedup();
        let redone: Vec<Vertices> = again
            .par_iter()
            .map_init(Sampler::default, |s, &b| {
                block_vertices(grid, s, &blocks[b], collapse, &split[b])
            })
            .collect();
        for (&b, v) in again.iter().zip(redone) {
            vertices[b] = v;
        }
        check = again.iter().flat_map(|&b| neighbours(b, 1)).collect();
        check.sort_unstable();
        check.dedup();
    }
    assemble(grid, blocks, index, &vertices)
}

/// The merged leaves (block, index in its `clusters`) that a triangle of one of the
/// crossing edges `block` owns turns against: its normal and the leaf vertex's point
/// opposite ways.
fn block_folds(
    grid: &Grid,
    blocks: &[Block],
    index: &BlockIndex,
    vertices: &[Vertices],
    block: &Block,
) -> Result<Vec<(usize, usize)>> {
    let merged = |c: &Corner| match *c {
        Corner::Vertex(owner, local) => {
            (local < vertices[owner as usize].clusters.len() as u32).then_some((owner, local))
        }
        Corner::Segment(..) => None,
    };
    let mut folded = Vec::new();
    let wanted = |four: &[Corner; 4]| four.iter().any(|c| merged(c).is_some());
    rings(grid, blocks, index, vertices, block, wanted, |ring| {
        let at = |c: &Corner| position(vertices, c);
        triangulate(ring, at, |t| {
            let p = t.map(|k| at(&ring[k]));
            let normal = (p[1] - p[0]).cross(p[2] - p[0]);
            for k in t {
                if let Some((owner, local)) = merged(&ring[k]) {
                    let n = vertices[owner as usize].normals[local as usize];
                    if normal.dot(n) < 0.0 {
                        folded.push((owner as usize, local as usize));
                    }
                }
            }
        });
    })?;
    Ok(folded)
}

/// Where a corner lies.
fn position(vertices: &[Vertices], c: &Corner) -> DVec3 {
    match *c {
        Corner::Vertex(owner, local) => vertices[owner as usize].positions[local as usize],
        Corner::Segment(_, p, _) => p,
    }
}

/// The mesh of the blocks' vertices: quads (and polygons with segment vertices) over
/// every crossing edge.
fn assemble(
    grid: &Grid,
    blocks: &[Block],
    index: &BlockIndex,
    vertices: &[Vertices],
) -> Result<Mesh> {
    let mut base = Vec::with_capacity(blocks.len() + 1);
    base.push(0u32);
    for v in vertices {
        base.push(base[base.len() - 1] + v.positions.len() as u32);
    }
    let quads: Vec<Quads> = blocks
        .par_iter()
        .map(|block| block_quads(grid, blocks, index, vertices, &base, block))
        .collect::<Result<_>>()?;
    let mut positions: Vec<DVec3> = vertices
        .iter()
        .flat_map(|v| v.positions.iter().copied())
        .collect();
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
            Corner::Vertex(..) => None,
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
        for ring in &q.polygons {
            let id = |c: &Corner| match *c {
                Corner::Vertex(owner, local) => base[owner as usize] + local,
                Corner::Segment(k, _, _) => first + segments.partition_point(|s| s.0 < k) as u32,
            };
            let at = |c: &Corner| position(vertices, c);
            triangulate(ring, at, |t| triangles.push(t.map(|k| id(&ring[k]))));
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

fn block_vertices(
    grid: &Grid,
    sampler: &mut Sampler,
    block: &Block,
    collapse: f64,
    split: &[([u32; 3], u32)],
) -> Vertices {
    let b = grid.block();
    let h = grid.cell();
    let origin = block.coord.map(|i| i * b);
    let local = |c: [u32; 3]| grid.point([origin[0] + c[0], origin[1] + c[1], origin[2] + c[2]]);
    let about = local([0, 0, 0]);
    // The planes of every patch, in cell order.
    let mut planes: Vec<([u32; 3], Qef)> = Vec::new();
    // Per cell, its patch's index in `planes` where it may merge.
    let mut leaves = vec![u32::MAX; (b * b * b) as usize];
    for ([i, j, k], p) in block.surface_cells(b) {
        for l in 0..p.count as usize {
            let mut q = Qef::about(about);
            for &e in &p.edges[p.starts[l] as usize..p.starts[l + 1] as usize] {
                let (axis, c) = cell_edge([i, j, k], e);
                let x = block.crossing_of[Block::edge_index(b, axis, c)] as usize;
                q.add(block.points[x], block.normals[x]);
            }
            planes.push(([i, j, k], q));
        }
        let config = (block.cell_patch[((k * b + j) * b + i) as usize] >> 6) as u8;
        if p.count == 1 && ambiguous_faces(config) == 0 {
            leaves[((k * b + j) * b + i) as usize] = planes.len() as u32 - 1;
        }
    }
    let (clusters, cover) = if collapse > 0.0 {
        let leaf = |c: usize| planes.get(leaves[c] as usize).map(|p| p.1);
        collapse::collapse(block, b, leaf, split, local, collapse * h)
    } else {
        (Vec::new(), vec![UNCLUSTERED; (b * b * b) as usize])
    };
    let mut out = Vertices {
        positions: Vec::with_capacity(planes.len()),
        normals: Vec::with_capacity(planes.len()),
        first: vec![u32::MAX; (b * b * b) as usize],
        clusters: clusters.iter().map(|c| (c.corner, c.side)).collect(),
    };
    // Per vertex: its box and the share of the Newton step it takes.
    let mut boxes = Vec::with_capacity(planes.len());
    let mut push = |out: &mut Vertices, q: &Qef, lo: DVec3, hi: DVec3| {
        let (x, minimizer) = q.solve(lo, hi);
        out.positions.push(x);
        out.normals.push(q.normal(DVec3::Z));
        boxes.push((lo, hi, if minimizer { 1.0 / 3.0 } else { 1.0 }));
    };
    for c in &clusters {
        let lo = local(c.corner);
        push(&mut out, &c.qef, lo, local(c.corner.map(|q| q + c.side)));
    }
    let mut previous = None;
    for (cell, q) in &planes {
        let [i, j, k] = *cell;
        let n = ((k * b + j) * b + i) as usize;
        if cover[n] != UNCLUSTERED {
            out.first[n] = cover[n];
            continue;
        }
        if previous != Some(n) {
            out.first[n] = out.positions.len() as u32;
            previous = Some(n);
        }
        let lo = local(*cell);
        push(&mut out, q, lo, lo + DVec3::splat(h));
    }
    // The minimizer of the tangent planes lies outside a convex patch by about 3/2 of
    // what makes the mesh enclose the right volume (the circumscribed polygon's error is
    // half the inscribed one's, of the other sign): a third of a Newton step toward the
    // surface leaves the balance. Vertices on the surface (edges, corners) stay; one
    // the planes could not place goes onto the surface.
    let mut duals = Vec::new();
    sampler.clipped_gradients(grid, &block.tape, &out.positions, &mut duals);
    for ((p, d), (lo, hi, fraction)) in out.positions.iter_mut().zip(&duals).zip(&boxes) {
        let g = DVec3::new(d[1], d[2], d[3]);
        let step = d[0] / g.length_squared() * g;
        if step.is_finite() {
            *p = (*p - step * *fraction).clamp(*lo, *hi);
        }
    }
    out
}

/// A corner of a quad: vertex `local` of block `owner`, or the vertex put on a segment
/// both of whose cells' patches cross their shared face twice (keyed by the segment's
/// lower edge).
#[derive(Clone, Copy)]
enum Corner {
    Vertex(u32, u32),
    Segment(u64, DVec3, DVec3),
}

impl Corner {
    fn same_vertex(&self, other: &Corner) -> bool {
        matches!((self, other), (Corner::Vertex(a, b), Corner::Vertex(c, d)) if a == c && b == d)
    }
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
    static TABLE: OnceLock<[[u8; 4]; 6]> = OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|f| {
            let c = face_corners(f as u8);
            [0, 1, 2, 3].map(|k| edge_between(c[k], c[(k + 1) % 4]))
        })
    })[f as usize]
}

/// The triangles of `block`'s quads, numbered by `base` (each block's first vertex).
fn block_quads(
    grid: &Grid,
    blocks: &[Block],
    index: &BlockIndex,
    vertices: &[Vertices],
    base: &[u32],
    block: &Block,
) -> Result<Quads> {
    let mut out = Quads {
        triangles: Vec::with_capacity(2 * block.owned as usize),
        polygons: Vec::new(),
    };
    rings(
        grid,
        blocks,
        index,
        vertices,
        block,
        |_| true,
        |ring| {
            if ring.iter().any(|c| matches!(c, Corner::Segment(..))) {
                out.polygons.push(ring.to_vec());
                return;
            }
            let id = |c: &Corner| match *c {
                Corner::Vertex(owner, local) => base[owner as usize] + local,
                Corner::Segment(..) => u32::MAX,
            };
            let at = |c: &Corner| position(vertices, c);
            triangulate(ring, at, |t| out.triangles.push(t.map(|k| id(&ring[k]))));
        },
    )?;
    Ok(out)
}

/// Calls `emit` with the corners around each crossing edge `block` owns whose four cell
/// vertices are `wanted`, in turn counter-clockwise seen from outside the solid. Cells
/// merged into one leaf share a vertex, so the ring loses a corner for each pair of
/// them: a triangle where a merged leaf meets smaller ones, nothing (not emitted)
/// inside one or between two of a size.
fn rings(
    grid: &Grid,
    blocks: &[Block],
    index: &BlockIndex,
    vertices: &[Vertices],
    block: &Block,
    wanted: impl Fn(&[Corner; 4]) -> bool,
    mut emit: impl FnMut(&[Corner]),
) -> Result<()> {
    let b = grid.block();
    let origin = block.coord.map(|i| (i * b) as i64);
    for x in 0..block.owned as usize {
        let (axis, c) = block.edges[x];
        let a = axis as usize;
        let (ab, ac) = ((a + 1) % 3, (a + 2) % 3);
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
            cells[slot] = (owner, local, g, e, l);
        }
        let four = cells.map(|(owner, local, _, _, l)| {
            let cell = ((local[2] * b + local[1]) * b + local[0]) as usize;
            Corner::Vertex(owner as u32, vertices[owner].first[cell] + l as u32)
        });
        if !wanted(&four) {
            continue;
        }
        // Between cells s and s + 1 (they share a face through the edge), a segment
        // vertex where both patches cross that face twice.
        let mut corners = [Corner::Vertex(0, 0); 8];
        let mut n = 0;
        for s in 0..4 {
            corners[n] = four[s];
            n += 1;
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
                corners[n] = segment_corner(grid, blocks, &cells[s], face(off_s));
                n += 1;
            }
        }
        // The quad turns about +a; the surface faces the outside end of the edge.
        let corners = &mut corners[..n];
        if block.values[super::grid::corner_index(b, c)] >= 0.0 {
            corners.reverse();
        }
        let mut ring = [Corner::Vertex(0, 0); 8];
        let mut m = 0;
        for s in 0..n {
            if !corners[s].same_vertex(&corners[(s + 1) % n]) {
                ring[m] = corners[s];
                m += 1;
            }
        }
        if m >= 3 {
            emit(&ring[..m]);
        }
    }
    Ok(())
}

/// Calls `out` with the triangles of a ring, as indices into it: a quad split along the
/// diagonal whose triangles fold least, a polygon with segment vertices fanned from its
/// first one (its two edges to the cells are this polygon's and its neighbour's only).
fn triangulate(ring: &[Corner], at: impl Fn(&Corner) -> DVec3, mut out: impl FnMut([usize; 3])) {
    let n = ring.len();
    let segment = ring.iter().position(|c| matches!(c, Corner::Segment(..)));
    if n == 4 && segment.is_none() {
        let p = [0, 1, 2, 3].map(|k| at(&ring[k]));
        let normal =
            |a: usize, b: usize, c: usize| (p[b] - p[a]).cross(p[c] - p[a]).normalize_or_zero();
        let fold02 = normal(0, 1, 2).dot(normal(0, 2, 3));
        let fold13 = normal(0, 1, 3).dot(normal(1, 2, 3));
        if fold02 >= fold13 {
            out([0, 1, 2]);
            out([0, 2, 3]);
        } else {
            out([0, 1, 3]);
            out([1, 2, 3]);
        }
        return;
    }
    let first = segment.unwrap_or(0);
    for k in 1..n - 1 {
        out([first, (first + k) % n, (first + k + 1) % n]);
    }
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
