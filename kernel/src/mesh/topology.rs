//! Polygon-mesh topology: an indexed triangle set welded from a triangle soup, and the
//! connectivity of one (half-edges, boundary loops, components), with the Euler
//! characteristic and the genus it gives.

use crate::math::{DVec3, Tolerance};
use crate::{Error, Result};
use std::collections::HashMap;

/// Triangles over shared positions, welded from a soup.
#[derive(Debug, Clone, PartialEq)]
pub struct Welded {
    /// The positions, each the first of the soup's corners welded into it.
    pub positions: Vec<DVec3>,
    /// The triangles that kept three distinct corners.
    pub triangles: Vec<[u32; 3]>,
    /// Triangles dropped because welding joined two of their corners.
    pub collapsed: usize,
}

/// Welds a triangle soup: corners within `tolerance` of a position already made become
/// that position (the first corner, in soup order, is kept, so the result does not
/// depend on a cell grid's placement); triangles left with two equal corners are
/// dropped and counted.
pub fn weld(soup: &[[DVec3; 3]], tolerance: Tolerance) -> Result<Welded> {
    let tol = tolerance.get();
    if let Some(index) = soup.iter().position(|t| t.iter().any(|p| !p.is_finite())) {
        return Err(Error::PointNotFinite { index });
    }
    if soup.len() * 3 > u32::MAX as usize {
        return Err(Error::TooLarge {
            what: "corners of a triangle soup",
            count: soup.len() * 3,
            max: u32::MAX as usize,
        });
    }
    // cells of the tolerance's size: a position within it of a corner is in one of the
    // 27 cells round the corner's
    let cell = |p: DVec3| (p / tol).floor().as_i64vec3().to_array();
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut positions: Vec<DVec3> = Vec::new();
    let mut triangles = Vec::with_capacity(soup.len());
    let mut collapsed = 0;
    for t in soup {
        let ids = t.map(|p| {
            let c = cell(p);
            let mut best: Option<(f64, u32)> = None;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                            continue;
                        };
                        for &i in list {
                            let d = (positions[i as usize] - p).length();
                            if d <= tol && best.is_none_or(|(bd, bi)| d < bd || d == bd && i < bi) {
                                best = Some((d, i));
                            }
                        }
                    }
                }
            }
            match best {
                Some((_, i)) => i,
                None => {
                    let i = positions.len() as u32;
                    positions.push(p);
                    grid.entry(c).or_default().push(i);
                    i
                }
            }
        });
        if ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2] {
            collapsed += 1;
        } else {
            triangles.push(ids);
        }
    }
    Ok(Welded {
        positions,
        triangles,
        collapsed,
    })
}

/// The connectivity of a triangle mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshTopology {
    /// Vertices used by a triangle.
    pub vertices: usize,
    /// Undirected edges.
    pub edges: usize,
    /// Triangles.
    pub faces: usize,
    /// Edges of one triangle each, as closed loops of vertices (each in the direction
    /// its triangle runs along it).
    pub boundary_loops: Vec<Vec<u32>>,
    /// Edge-connected components.
    pub components: usize,
    /// Edges used by more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges that two triangles run along in the same direction (their orientations
    /// disagree).
    pub misoriented_edges: usize,
}

/// One triangle's use of an undirected edge: the edge (smaller vertex first), the vertex
/// the triangle runs along it from, and the triangle.
#[derive(Debug, Clone, Copy)]
pub(super) struct EdgeUse {
    pub key: (u32, u32),
    pub from: u32,
    pub face: u32,
}

/// Every triangle's edge uses, sorted by edge (then triangle): an edge's uses are one
/// run ([`slice::chunk_by`] on the key). Edge use counts, boundaries and manifoldness
/// are all read off it.
pub(super) fn edge_uses(triangles: impl Iterator<Item = [u32; 3]>) -> Vec<EdgeUse> {
    let mut uses = Vec::new();
    for (f, t) in triangles.enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            uses.push(EdgeUse {
                key: (a.min(b), a.max(b)),
                from: a,
                face: f as u32,
            });
        }
    }
    uses.sort_unstable_by_key(|u| (u.key, u.face));
    uses
}

impl MeshTopology {
    /// The connectivity of `triangles` (vertex indices).
    pub fn new(triangles: &[[u32; 3]]) -> Self {
        let uses = edge_uses(triangles.iter().copied());
        let mut used: Vec<u32> = triangles.iter().flatten().copied().collect();
        used.sort_unstable();
        used.dedup();
        let mut parent: Vec<usize> = (0..triangles.len()).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        let (mut edges, mut non_manifold_edges, mut misoriented_edges) = (0, 0, 0);
        // boundary half-edges by their start, in a fixed order
        let mut boundary: std::collections::BTreeMap<u32, Vec<u32>> = Default::default();
        for run in uses.chunk_by(|x, y| x.key == y.key) {
            edges += 1;
            let (a, b) = run[0].key;
            match run.len() {
                1 => {
                    let to = if run[0].from == a { b } else { a };
                    boundary.entry(run[0].from).or_default().push(to);
                }
                2 if run[0].from == run[1].from => misoriented_edges += 1,
                2 => {}
                _ => non_manifold_edges += 1,
            }
            for w in run.windows(2) {
                let (x, y) = (
                    root(&mut parent, w[0].face as usize),
                    root(&mut parent, w[1].face as usize),
                );
                parent[x] = y;
            }
        }
        let components = (0..triangles.len())
            .filter(|&i| root(&mut parent, i) == i)
            .count();
        let mut boundary_loops = Vec::new();
        while let Some((&start, _)) = boundary.iter().find(|(_, v)| !v.is_empty()) {
            let mut lp = vec![start];
            let mut at = start;
            while let Some(next) = boundary.get_mut(&at).and_then(|v| v.pop()) {
                if next == start {
                    break;
                }
                lp.push(next);
                at = next;
            }
            boundary_loops.push(lp);
        }
        MeshTopology {
            vertices: used.len(),
            edges,
            faces: triangles.len(),
            boundary_loops,
            components,
            non_manifold_edges,
            misoriented_edges,
        }
    }

    /// V - E + F.
    pub fn euler_characteristic(&self) -> i64 {
        self.vertices as i64 - self.edges as i64 + self.faces as i64
    }

    /// The genus, for a manifold, consistently oriented mesh, from
    /// `V - E + F = 2c - 2g - b` over its `c` components and `b` boundary loops; `None`
    /// otherwise (the formula does not hold).
    pub fn genus(&self) -> Option<i64> {
        if self.non_manifold_edges > 0 || self.misoriented_edges > 0 {
            return None;
        }
        let twice = 2 * self.components as i64
            - self.boundary_loops.len() as i64
            - self.euler_characteristic();
        (twice >= 0 && twice % 2 == 0).then_some(twice / 2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of `n x m` quads as triangles, its last row and column joined to its first
    /// when `wrap` (a torus), else open (a disc).
    fn grid(n: u32, m: u32, wrap: bool) -> Vec<[u32; 3]> {
        let (rows, cols) = if wrap { (n, m) } else { (n + 1, m + 1) };
        let id = |i: u32, j: u32| (i % rows) * cols + (j % cols);
        let mut t = Vec::new();
        for i in 0..n {
            for j in 0..m {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                t.push([a, b, c]);
                t.push([a, c, d]);
            }
        }
        t
    }

    #[test]
    fn a_torus_has_genus_one_and_a_disc_one_boundary_loop() {
        let torus = MeshTopology::new(&grid(6, 8, true));
        assert_eq!(torus.euler_characteristic(), 0);
        assert_eq!(torus.genus(), Some(1));
        assert!(torus.boundary_loops.is_empty());
        let disc = MeshTopology::new(&grid(3, 4, false));
        assert_eq!(disc.euler_characteristic(), 1);
        assert_eq!(disc.genus(), Some(0));
        assert_eq!(disc.boundary_loops.len(), 1);
        assert_eq!(disc.boundary_loops[0].len(), 2 * (3 + 4));
        // two discs: two components, two loops
        let mut two = grid(2, 2, false);
        two.extend(grid(2, 2, false).iter().map(|t| t.map(|v| v + 100)));
        let both = MeshTopology::new(&two);
        assert_eq!((both.components, both.boundary_loops.len()), (2, 2));
        assert_eq!(both.genus(), Some(0));
    }

    #[test]
    fn a_welded_cube_soup_is_a_closed_sphere() {
        // the 12 triangles of a unit cube, each with its own corners, a hair apart
        let c = |i: u32| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let mut soup = Vec::new();
        for (k, q) in quads.iter().enumerate() {
            let jitter = DVec3::splat(1e-9 * k as f64);
            let p = q.map(|i| c(i) + jitter);
            soup.push([p[0], p[1], p[2]]);
            soup.push([p[0], p[2], p[3]]);
        }
        let w = weld(&soup, Tolerance::new(1e-6).unwrap()).unwrap();
        assert_eq!(
            (w.positions.len(), w.triangles.len(), w.collapsed),
            (8, 12, 0)
        );
        let t = MeshTopology::new(&w.triangles);
        assert_eq!(t.euler_characteristic(), 2);
        assert_eq!(t.genus(), Some(0));
        assert_eq!((t.non_manifold_edges, t.misoriented_edges), (0, 0));
        assert!(t.boundary_loops.is_empty());
        // welded tighter than the jitter, the faces come apart: six open squares
        let apart = weld(&soup, Tolerance::new(1e-12).unwrap()).unwrap();
        let t = MeshTopology::new(&apart.triangles);
        assert_eq!((t.components, t.boundary_loops.len()), (6, 6));
        // a sliver welded flat is dropped and counted
        let sliver = [[DVec3::ZERO, DVec3::X, DVec3::X * (1.0 + 1e-9)]];
        let w = weld(&sliver, Tolerance::new(1e-6).unwrap()).unwrap();
        assert_eq!((w.triangles.len(), w.collapsed), (0, 1));
        let bad = [[DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 0.0, 0.0)]];
        assert!(matches!(
            weld(&bad, Tolerance::new(1e-6).unwrap()),
            Err(Error::PointNotFinite { index: 0 })
        ));
    }

    #[test]
    fn a_flipped_triangle_and_a_fin_are_found() {
        let mut t = grid(2, 2, false);
        t[0] = [t[0][0], t[0][2], t[0][1]];
        let flipped = MeshTopology::new(&t);
        assert!(flipped.misoriented_edges > 0 && flipped.genus().is_none());
        // a third triangle on the square's diagonal
        let mut fin = grid(1, 1, false);
        fin.push([0, 3, 9]);
        let fin = MeshTopology::new(&fin);
        assert_eq!(fin.non_manifold_edges, 1);
        assert!(fin.genus().is_none());
    }
}
