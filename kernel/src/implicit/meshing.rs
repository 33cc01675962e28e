//! Meshing an implicit solid: sample the grid's blocks (in parallel, in a fixed order),
//! then extract the surface by marching cubes or by dual contouring.

use super::dual_contouring;
use super::field::Field;
use super::grid::{blocks, Block, Grid, Sampler};
use super::marching_cubes;
use super::tape::Tape;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use rayon::prelude::*;
use std::time::Instant;

/// How the surface is extracted from the sampled grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Marching cubes: a vertex on each crossing edge, a fan of triangles per cell
    /// patch. Sharp edges are cut off at the cell scale.
    MarchingCubes,
    /// Manifold dual contouring: a vertex per cell patch at the minimizer of its
    /// crossings' tangent planes, a quad per crossing edge. Sharp edges and corners are
    /// kept. With `collapse`, the octree's leaves are adaptive: up to 8³ cells merge into
    /// one leaf where that keeps the surface's topology and one vertex lies within
    /// `collapse` cells (RMS) of all their tangent planes; `None` keeps every cell a leaf.
    DualContouring {
        /// The merged vertex's RMS distance from its planes, in cells.
        collapse: Option<f64>,
    },
}

/// The default collapse of [`Method::DUAL_CONTOURING`], in cells.
pub const COLLAPSE: f64 = 1e-3;

impl Method {
    /// Dual contouring with adaptive leaves at the default [`COLLAPSE`].
    pub const DUAL_CONTOURING: Method = Method::DualContouring {
        collapse: Some(COLLAPSE),
    };
}

/// A mesh of an implicit solid and what it took.
#[derive(Debug, Clone)]
pub struct ImplicitMesh {
    /// The mesh: one group, closed and oriented outward.
    pub mesh: Mesh,
    /// Blocks sampled (the others were skipped by their interval bounds).
    pub blocks: usize,
    /// Seconds spent evaluating the field (the octree's intervals, block corners,
    /// crossings and their gradients).
    pub sampling_seconds: f64,
    /// Seconds spent building the mesh from the samples.
    pub extraction_seconds: f64,
}

/// Meshes the solid where `field` is negative, inside the grid's cube (the mesh is
/// closed where the solid leaves the cube).
pub fn mesh(field: &Field, grid: &Grid, method: Method) -> Result<ImplicitMesh> {
    if let Method::DualContouring {
        collapse: Some(value),
    } = method
    {
        if !(value.is_finite() && value > 0.0) {
            return Err(Error::InvalidTolerance { value });
        }
    }
    let start = Instant::now();
    let tape = Tape::new(&field.expr);
    let tasks = blocks(grid, &tape);
    let sampled: Vec<Block> = tasks
        .into_par_iter()
        .map_init(Sampler::default, |s, t| s.sample(grid, t))
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .collect();
    let sampled_at = Instant::now();
    let index = BlockIndex::new(grid, &sampled);
    let mesh = match method {
        Method::MarchingCubes => marching_cubes::extract(grid, &sampled, &index)?,
        Method::DualContouring { collapse } => {
            dual_contouring::extract(grid, &sampled, &index, collapse.unwrap_or(0.0))?
        }
    };
    let done = Instant::now();
    Ok(ImplicitMesh {
        mesh,
        blocks: sampled.len(),
        sampling_seconds: (sampled_at - start).as_secs_f64(),
        extraction_seconds: (done - sampled_at).as_secs_f64(),
    })
}

/// Where each sampled block is, by block coordinate.
pub(crate) struct BlockIndex {
    per_side: u32,
    slot: Vec<u32>,
}

impl BlockIndex {
    fn new(grid: &Grid, blocks: &[Block]) -> BlockIndex {
        let per_side = grid.blocks();
        let mut slot = vec![u32::MAX; (per_side as usize).pow(3)];
        for (i, b) in blocks.iter().enumerate() {
            slot[Self::key(per_side, b.coord)] = i as u32;
        }
        BlockIndex { per_side, slot }
    }

    fn key(per_side: u32, c: [u32; 3]) -> usize {
        ((c[2] * per_side + c[1]) * per_side + c[0]) as usize
    }

    /// The sampled block at block coordinate `c`, if any.
    pub(crate) fn block_at(&self, c: [i64; 3]) -> Option<usize> {
        let n = self.per_side as i64;
        if c.iter().any(|&x| x < 0 || x >= n) {
            return None;
        }
        let s = self.slot[Self::key(self.per_side, c.map(|x| x as u32))];
        (s != u32::MAX).then_some(s as usize)
    }

    /// The block and local cell (or lattice corner) of global cell `g`; `None` off the
    /// grid or in a block that was not sampled.
    pub(crate) fn locate(&self, grid: &Grid, g: [i64; 3]) -> Option<(usize, [u32; 3])> {
        let b = grid.block() as i64;
        let n = grid.cells() as i64;
        if g.iter().any(|&x| x < 0 || x >= n) {
            return None;
        }
        let coord = g.map(|x| (x / b) as u32);
        let s = self.slot[Self::key(self.per_side, coord)];
        (s != u32::MAX).then(|| (s as usize, g.map(|x| (x % b) as u32)))
    }
}

/// The error for samples that do not join up, which the grid's construction rules out.
pub(crate) fn inconsistent() -> Error {
    Error::Degenerate {
        what: "an implicit surface's samples",
        why: "neighbouring blocks disagree on a crossing edge",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::implicit::primitives;
    use crate::math::DVec3;
    use std::f64::consts::PI;

    fn box_minus_cylinder() -> Field {
        Field::difference(&[
            primitives::cuboid(DVec3::ZERO, DVec3::new(20.0, 20.0, 10.0)).unwrap(),
            primitives::cylinder(
                DVec3::new(10.0, 10.0, -1.0),
                DVec3::new(10.0, 10.0, 11.0),
                3.0,
            )
            .unwrap(),
        ])
        .unwrap()
    }

    #[test]
    fn both_methods_close_the_part_and_dual_contouring_is_closer() {
        let grid = Grid::centred(DVec3::new(10.0, 10.0, 5.0), 22.0, 6).unwrap();
        let exact = 4000.0 - 90.0 * PI;
        let mut errors = Vec::new();
        for method in [Method::MarchingCubes, Method::DUAL_CONTOURING] {
            let m = mesh(&box_minus_cylinder(), &grid, method).unwrap();
            let r = m.mesh.measures();
            assert_eq!((r.edges_used_once, r.edges_used_more), (0, 0), "{method:?}");
            errors.push(((r.volume - exact) / exact).abs());
        }
        assert!(
            errors[0] < 1e-3 && errors[1] < errors[0] / 4.0,
            "{errors:?}"
        );
    }

    #[test]
    fn a_box_is_meshed_exactly_by_dual_contouring() {
        // Faces, edges and corners off the grid's planes: every vertex lands on them.
        let b = primitives::cuboid(DVec3::new(0.1, 0.2, 0.3), DVec3::new(3.3, 2.9, 1.7)).unwrap();
        let grid = Grid::centred(DVec3::new(1.7, 1.5, 1.0), 4.0, 4).unwrap();
        let r = mesh(&b, &grid, Method::DualContouring { collapse: None })
            .unwrap()
            .mesh
            .measures();
        let exact = 3.2 * 2.7 * 1.4;
        assert!((r.volume - exact).abs() < 1e-9 * exact, "{}", r.volume);
    }

    #[test]
    fn adaptive_leaves_take_a_box_in_eight_blocks_down_to_its_eight_corners() {
        let (lo, hi) = (DVec3::new(0.1, 0.2, 0.3), DVec3::new(3.3, 2.9, 1.7));
        let b = primitives::cuboid(lo, hi).unwrap();
        // 16 cells a side: 2 x 2 x 2 blocks, each holding one corner of the box.
        let grid = Grid::centred(DVec3::new(1.7, 1.5, 1.0), 4.0, 4).unwrap();
        let m = mesh(&b, &grid, Method::DUAL_CONTOURING).unwrap().mesh;
        let r = m.measures();
        assert_eq!((r.triangles, r.vertices), (12, 8));
        for p in &m.positions {
            let corner = DVec3::select(p.cmplt((lo + hi) / 2.0), lo, hi);
            assert!((*p - corner).length() < 1e-12, "{p}");
        }
        let exact = 3.2 * 2.7 * 1.4;
        assert!((r.volume - exact).abs() < 1e-9 * exact, "{}", r.volume);
    }

    #[test]
    fn a_collapse_that_is_not_a_positive_distance_is_refused() {
        let b = primitives::sphere(DVec3::ZERO, 1.0).unwrap();
        let grid = Grid::centred(DVec3::ZERO, 3.0, 3).unwrap();
        for value in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let method = Method::DualContouring {
                collapse: Some(value),
            };
            assert!(
                matches!(mesh(&b, &grid, method), Err(Error::InvalidTolerance { .. })),
                "{value}"
            );
        }
    }
}
