//! The sampling grid of the meshers: a cube of `2^depth` cells per side, visited as an
//! octree whose interval bounds skip the boxes the surface cannot reach, down to blocks
//! of [`BLOCK`]³ cells that are sampled whole.
//!
//! Sampling a block evaluates its corners in one batch, finds the crossing on every
//! lattice edge whose ends differ in sign (a few bracketed secant steps, in batches) with
//! the field's gradient there, and records each cell's patches. The field is clipped to
//! the cube shrunk by half a cell, so every mesh closes at the cube's faces. Inside is a
//! negative value; NaN counts as outside.
//!
//! A block owns the lattice edges that start at one of its cells' low corners; those
//! crossings come first in its list, and neighbouring blocks look the rest up there.

use super::cell_patches::{self, edge_corners, face_corners};
use super::eval::{Dual, Evaluator};
use super::interval::Interval;
use super::tape::Tape;
use crate::error::{Error, Result};
use crate::math::DVec3;

/// Cells per side of a sampled block.
pub(crate) const BLOCK: u32 = 8;

/// Deepest supported grid (1024 cells per side).
pub const MAX_DEPTH: u32 = 10;

/// The most secant steps refining an edge crossing.
const CROSSING_STEPS: usize = 32;

/// How far off a crossing, as a fraction of its edge, a missing gradient is looked for.
const NUDGE: f64 = 1e-6;

/// A crossing is done when its value is this small (in cells) or its bracket this short
/// (as a fraction of the edge).
const CROSSING_TOLERANCE: f64 = 1e-10;

/// The cube the surface is meshed in, and how finely.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// The cube's low corner.
    pub min: DVec3,
    /// The cube's side.
    pub side: f64,
    /// Cells per side: `2^depth`.
    pub depth: u32,
}

impl Grid {
    /// The cube of side `side` centred at `centre`, with `2^depth` cells per side.
    pub fn centred(centre: DVec3, side: f64, depth: u32) -> Result<Grid> {
        if !(side.is_finite() && side > 0.0 && centre.is_finite()) {
            return Err(Error::Degenerate {
                what: "a meshing grid",
                why: "its side must be finite and positive and its centre finite",
            });
        }
        if depth > MAX_DEPTH {
            return Err(Error::TooLarge {
                what: "a meshing grid's depth",
                count: depth as usize,
                max: MAX_DEPTH as usize,
            });
        }
        Ok(Grid {
            min: centre - DVec3::splat(0.5 * side),
            side,
            depth,
        })
    }

    /// The cube about the box `[lo, hi]` with a margin of 5% and of one cell on each
    /// side, so the solid's surface lies clear of the clip at the cube's faces.
    pub fn around(lo: DVec3, hi: DVec3, depth: u32) -> Result<Grid> {
        let side = 1.1 * (hi - lo).max_element();
        let side = side + 2.0 * side / f64::powi(2.0, depth.min(MAX_DEPTH) as i32);
        Grid::centred(0.5 * (lo + hi), side, depth)
    }

    /// Cells per side.
    pub fn cells(&self) -> u32 {
        1 << self.depth
    }

    /// The side of a cell.
    pub fn cell(&self) -> f64 {
        self.side / self.cells() as f64
    }

    /// Cells per side of a block (the whole grid when it is smaller than a block).
    pub(crate) fn block(&self) -> u32 {
        BLOCK.min(self.cells())
    }

    /// Blocks per side.
    pub(crate) fn blocks(&self) -> u32 {
        self.cells() / self.block()
    }

    /// The lattice point with integer coordinates `i`.
    pub(crate) fn point(&self, i: [u32; 3]) -> DVec3 {
        let h = self.cell();
        self.min + DVec3::new(i[0] as f64, i[1] as f64, i[2] as f64) * h
    }

    /// The clip: the signed box distance (a bound) to the cube shrunk by half a cell.
    fn clip(&self, p: DVec3) -> f64 {
        let half = 0.5 * self.side - 0.5 * self.cell();
        let d = (p - self.min - DVec3::splat(0.5 * self.side)).abs() - DVec3::splat(half);
        d.max_element()
    }

    fn clip_gradient(&self, p: DVec3) -> DVec3 {
        let q = p - self.min - DVec3::splat(0.5 * self.side);
        let d = q.abs();
        let a = if d.x >= d.y && d.x >= d.z {
            0
        } else if d.y >= d.z {
            1
        } else {
            2
        };
        let mut g = DVec3::ZERO;
        g[a] = q[a].signum();
        g
    }

    fn clip_interval(&self, lo: DVec3, hi: DVec3) -> Interval {
        let c = self.min + DVec3::splat(0.5 * self.side);
        let half = 0.5 * self.side - 0.5 * self.cell();
        let mut out = Interval::point(f64::NEG_INFINITY);
        for a in 0..3 {
            let i = (Interval::new(lo[a] - c[a], hi[a] - c[a])).abs();
            out = out.max(Interval::new(i.lo - half, i.hi - half));
        }
        out
    }
}

/// A block the octree reached, with the tape simplified for it.
pub(crate) struct BlockTask {
    pub coord: [u32; 3],
    pub tape: Tape,
}

/// The blocks whose box the surface may cross, in a fixed order (the octree's).
pub(crate) fn blocks(grid: &Grid, tape: &Tape) -> Vec<BlockTask> {
    let mut out = Vec::new();
    let mut eval = Evaluator::new();
    visit(grid, tape, [0; 3], grid.cells(), &mut eval, &mut out);
    out
}

fn visit(
    grid: &Grid,
    tape: &Tape,
    at: [u32; 3],
    size: u32,
    eval: &mut Evaluator,
    out: &mut Vec<BlockTask>,
) {
    let lo = grid.point(at);
    let hi = grid.point(at.map(|i| i + size));
    let (field, simpler) = eval.interval(tape, lo, hi);
    let v = field.max(grid.clip_interval(lo, hi));
    // A margin far below any cell keeps rounding in the interval ends from skipping a
    // box whose corners differ in sign.
    let margin = 1e-9 * (hi - lo).max_element();
    if v.lo > margin || v.hi < -margin {
        return;
    }
    let tape = simpler.as_ref().unwrap_or(tape);
    if size == grid.block() {
        out.push(BlockTask {
            coord: at.map(|i| i / size),
            tape: tape.clone(),
        });
        return;
    }
    let s = size / 2;
    for k in 0..8u32 {
        let child = [
            at[0] + (k & 1) * s,
            at[1] + (k >> 1 & 1) * s,
            at[2] + (k >> 2 & 1) * s,
        ];
        visit(grid, tape, child, s, eval, out);
    }
}

/// A sampled block: its corner values, its crossings (owned ones first) and its cells'
/// patches.
pub(crate) struct Block {
    pub coord: [u32; 3],
    /// The field's tape simplified for the block.
    pub tape: Tape,
    /// Per lattice corner (`(B+1)³`), the clipped field value.
    pub values: Vec<f64>,
    /// Per lattice edge ([`Block::edge_index`]), its crossing or `u32::MAX`.
    pub crossing_of: Vec<u32>,
    /// The crossings: points, unit normals (toward positive values).
    pub points: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    /// Per crossing, its lattice edge: axis and low local corner.
    pub edges: Vec<(u8, [u32; 3])>,
    /// How many of the crossings lie on edges the block owns (they come first).
    pub owned: u32,
    /// Per cell (`B³`), `config << 6 | joined` for [`cell_patches::patches`]; 0 for a cell
    /// the surface misses.
    pub cell_patch: Vec<u16>,
}

/// The index of the lattice corner `(i, j, k)` of a block of `b` cells per side.
pub(crate) fn corner_index(b: u32, i: [u32; 3]) -> usize {
    let m = (b + 1) as usize;
    (i[2] as usize * m + i[1] as usize) * m + i[0] as usize
}

impl Block {
    /// The index of the lattice edge along `axis` from local corner `i`.
    pub(crate) fn edge_index(b: u32, axis: u8, i: [u32; 3]) -> usize {
        let m = (b + 1) as usize;
        axis as usize * m * m * m + corner_index(b, i)
    }

    /// The cells the surface crosses, with their patches, in cell order.
    pub(crate) fn surface_cells(
        &self,
        b: u32,
    ) -> impl Iterator<Item = ([u32; 3], &'static cell_patches::CellPatches)> + '_ {
        (0..b * b * b).filter_map(move |n| {
            let c = [n % b, n / b % b, n / (b * b)];
            self.patches(b, c).map(|p| (c, p))
        })
    }

    /// The patches of local cell `c`, or `None` where the surface misses it.
    pub(crate) fn patches(
        &self,
        b: u32,
        c: [u32; 3],
    ) -> Option<&'static cell_patches::CellPatches> {
        let i = ((c[2] * b + c[1]) * b + c[0]) as usize;
        let p = self.cell_patch[i];
        (p != 0).then(|| cell_patches::patches((p >> 6) as u8, (p & 63) as u8))
    }
}

/// The local lattice corner of cell corner `k` of local cell `c`.
pub(crate) fn cell_corner(c: [u32; 3], k: u8) -> [u32; 3] {
    [
        c[0] + (k & 1) as u32,
        c[1] + (k >> 1 & 1) as u32,
        c[2] + (k >> 2 & 1) as u32,
    ]
}

/// The lattice edge of cell `c`'s edge `e`: its axis and low local corner.
pub(crate) fn cell_edge(c: [u32; 3], e: u8) -> (u8, [u32; 3]) {
    let (low, _) = edge_corners(e);
    (e / 4, cell_corner(c, low))
}

/// Working memory for sampling blocks.
#[derive(Default)]
pub(crate) struct Sampler {
    eval: Evaluator,
    points: Vec<DVec3>,
    duals: Vec<Dual>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    t: Vec<(f64, f64)>,
    kept: Vec<u8>,
    ends: Vec<(DVec3, DVec3)>,
    values: Vec<f64>,
}

impl Sampler {
    /// Samples one block; `None` when none of its edges crosses the surface.
    pub(crate) fn sample(&mut self, grid: &Grid, task: BlockTask) -> Option<Block> {
        let b = grid.block();
        let base = task.coord.map(|i| i * b);
        let m = b + 1;
        self.points.clear();
        for k in 0..m {
            for j in 0..m {
                for i in 0..m {
                    self.points
                        .push(grid.point([base[0] + i, base[1] + j, base[2] + k]));
                }
            }
        }
        let mut values = vec![0.0; self.points.len()];
        self.eval.values(&task.tape, &self.points, &mut values);
        for (v, p) in values.iter_mut().zip(&self.points) {
            *v = v.max(grid.clip(*p));
        }
        let inside = |v: f64| v < 0.0;

        // Crossing edges: owned (from a corner below b on every axis) first.
        let mut crossing_of = vec![u32::MAX; 3 * (m * m * m) as usize];
        let mut edges: Vec<(u8, [u32; 3])> = Vec::new();
        let mut owned = 0;
        for first in [true, false] {
            for k in 0..m {
                for j in 0..m {
                    for i in 0..m {
                        let c = [i, j, k];
                        if (c.iter().all(|&x| x < b)) != first {
                            continue;
                        }
                        for axis in 0..3u8 {
                            if c[axis as usize] == b {
                                continue;
                            }
                            let mut d = c;
                            d[axis as usize] += 1;
                            let (va, vb) = (values[corner_index(b, c)], values[corner_index(b, d)]);
                            if inside(va) != inside(vb) {
                                crossing_of[Block::edge_index(b, axis, c)] = edges.len() as u32;
                                edges.push((axis, c));
                            }
                        }
                    }
                }
            }
            if first {
                owned = edges.len() as u32;
            }
        }
        if edges.is_empty() {
            return None;
        }

        // Crossings: bracketed secant steps (Illinois: the end kept twice running has
        // its value halved, which also gets past the kinks of min and max), on the edges
        // not yet done, in batches; the iterate of least value is the crossing.
        self.t.clear();
        self.ends.clear();
        self.lo.clear();
        self.hi.clear();
        self.kept.clear();
        for &(axis, c) in &edges {
            let mut d = c;
            d[axis as usize] += 1;
            let (pa, pb) = (
                grid.point([base[0] + c[0], base[1] + c[1], base[2] + c[2]]),
                grid.point([base[0] + d[0], base[1] + d[1], base[2] + d[2]]),
            );
            self.ends.push((pa, pb));
            self.t.push((0.0, 1.0));
            self.lo.push(values[corner_index(b, c)]);
            self.hi.push(values[corner_index(b, d)]);
            self.kept.push(0);
        }
        let n = edges.len();
        let h = grid.cell();
        let mut best: Vec<(f64, f64)> = (0..n)
            .map(|e| (secant((0.0, 1.0), self.lo[e], self.hi[e]), f64::INFINITY))
            .collect();
        let mut active: Vec<u32> = (0..n as u32).collect();
        for _ in 0..CROSSING_STEPS {
            if active.is_empty() {
                break;
            }
            self.points.clear();
            for &e in &active {
                let e = e as usize;
                let t = secant(self.t[e], self.lo[e], self.hi[e]);
                let (pa, pb) = self.ends[e];
                self.points.push(pa + (pb - pa) * t);
            }
            self.values.resize(active.len(), 0.0);
            self.eval.values(&task.tape, &self.points, &mut self.values);
            let mut still = 0;
            for q in 0..active.len() {
                let e = active[q] as usize;
                let v = self.values[q].max(grid.clip(self.points[q]));
                let (t0, t1) = self.t[e];
                let t = secant((t0, t1), self.lo[e], self.hi[e]);
                if v.abs() < best[e].1 || !best[e].1.is_finite() {
                    best[e] = (t, v.abs());
                }
                if inside(v) == inside(self.lo[e]) {
                    self.t[e] = (t, t1);
                    self.lo[e] = v;
                    if self.kept[e] == 2 {
                        self.hi[e] *= 0.5;
                    }
                    self.kept[e] = 2;
                } else {
                    self.t[e] = (t0, t);
                    self.hi[e] = v;
                    if self.kept[e] == 1 {
                        self.lo[e] *= 0.5;
                    }
                    self.kept[e] = 1;
                }
                let (t0, t1) = self.t[e];
                if !(v.abs() <= CROSSING_TOLERANCE * h || t1 - t0 <= CROSSING_TOLERANCE) {
                    active[still] = e as u32;
                    still += 1;
                }
            }
            active.truncate(still);
        }
        self.points.clear();
        for e in 0..n {
            let (pa, pb) = self.ends[e];
            self.points.push(pa + (pb - pa) * best[e].0);
        }
        let points = self.points.clone();
        let mut duals = std::mem::take(&mut self.duals);
        self.clipped_gradients(grid, &task.tape, &points, &mut duals);
        let mut normals: Vec<DVec3> = duals
            .iter()
            .map(|d| DVec3::new(d[1], d[2], d[3]).normalize_or_zero())
            .collect();
        // Exactly on the surface a field built of min, max and lengths can have no
        // gradient (the kink of an exact distance); just off it, on both sides, it has.
        let flat: Vec<usize> = (0..n)
            .filter(|&e| normals[e] == DVec3::ZERO || !normals[e].is_finite())
            .collect();
        if !flat.is_empty() {
            let mut near = Vec::with_capacity(2 * flat.len());
            for &e in &flat {
                let (pa, pb) = self.ends[e];
                let d = (pb - pa) * NUDGE;
                near.push(points[e] - d);
                near.push(points[e] + d);
            }
            self.clipped_gradients(grid, &task.tape, &near, &mut duals);
            for (q, &e) in flat.iter().enumerate() {
                let (lo, hi) = (duals[2 * q], duals[2 * q + 1]);
                let g = DVec3::new(lo[1] + hi[1], lo[2] + hi[2], lo[3] + hi[3]).normalize_or_zero();
                normals[e] = if g != DVec3::ZERO && g.is_finite() {
                    g
                } else {
                    // No gradient at all: the edge's direction from its inside end.
                    let (axis, c) = edges[e];
                    let mut d = DVec3::ZERO;
                    d[axis as usize] = if inside(values[corner_index(b, c)]) {
                        1.0
                    } else {
                        -1.0
                    };
                    d
                };
            }
        }
        self.duals = duals;

        let mut cell_patch = vec![0u16; (b * b * b) as usize];
        for k in 0..b {
            for j in 0..b {
                for i in 0..b {
                    let c = [i, j, k];
                    let v: [f64; 8] =
                        std::array::from_fn(|q| values[corner_index(b, cell_corner(c, q as u8))]);
                    let mut config = 0u8;
                    for (q, &x) in v.iter().enumerate() {
                        if inside(x) {
                            config |= 1 << q;
                        }
                    }
                    if config == 0 || config == 255 {
                        continue;
                    }
                    let mut joined = 0u8;
                    let ambiguous = cell_patches::ambiguous_faces(config);
                    for f in (0..6u8).filter(|f| ambiguous >> f & 1 == 1) {
                        let fv = face_corners(f).map(|q| v[q as usize]);
                        if cell_patches::inside_joined(fv, inside(fv[0])) {
                            joined |= 1 << f;
                        }
                    }
                    cell_patch[((k * b + j) * b + i) as usize] =
                        (config as u16) << 6 | joined as u16;
                }
            }
        }
        Some(Block {
            coord: task.coord,
            tape: task.tape,
            values,
            crossing_of,
            points,
            normals,
            edges,
            owned,
            cell_patch,
        })
    }
}

impl Sampler {
    /// The clipped field's values and gradients at `points`, into `out`.
    pub(crate) fn clipped_gradients(
        &mut self,
        grid: &Grid,
        tape: &Tape,
        points: &[DVec3],
        out: &mut Vec<Dual>,
    ) {
        out.resize(points.len(), [0.0; 4]);
        self.eval.gradients(tape, points, out);
        for (d, p) in out.iter_mut().zip(points) {
            let c = grid.clip(*p);
            if c > d[0] {
                let g = grid.clip_gradient(*p);
                *d = [c, g.x, g.y, g.z];
            }
        }
    }
}

/// The regula falsi point of a bracket with end values `a`, `b` (of opposite signs),
/// kept off the ends so a step always shrinks the bracket.
fn secant((t0, t1): (f64, f64), a: f64, b: f64) -> f64 {
    let s = if a.is_finite() && b.is_finite() && a != b {
        a / (a - b)
    } else {
        0.5
    };
    let s = if s.is_finite() {
        s.clamp(0.01, 0.99)
    } else {
        0.5
    };
    t0 + (t1 - t0) * s
}
