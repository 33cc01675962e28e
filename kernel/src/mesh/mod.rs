//! Layer 2: indexed triangle meshes, whatever made them.
//!
//! A [`Mesh`] is shared positions and groups of triangles over them; each group has its
//! own vertices (indices into the positions) with a normal each, so a position on a
//! crease between two groups has one normal per group. The tessellator makes one group
//! per B-rep face; an implicit surface is one group. Edge use, area and enclosed volume
//! are measured here once for both, and the exporters read any mesh.

use crate::math::DVec3;

mod distance;
mod ray;
mod topology;

pub use distance::{closest_on_triangle, TriangleLocator};
pub use ray::{face_normals, ray_triangle, vertex_normals, RayHit};
pub use topology::{weld, MeshTopology, Welded};

/// What a mesh group offers: its vertices (each an index into [`Mesh::positions`]),
/// one unit normal per vertex, triangles over the vertices (counter-clockwise seen from
/// the side the normals point to), and a name for formats that keep groups.
pub trait Group {
    /// Per vertex, its index into [`Mesh::positions`].
    fn vertices(&self) -> &[u32];
    /// Per vertex, its unit normal.
    fn normals(&self) -> &[DVec3];
    /// Triangles over the vertices.
    fn triangles(&self) -> &[[u32; 3]];
    /// The group's name (an OBJ group).
    fn name(&self) -> String;
}

/// A group of triangles and nothing else: the whole surface of an implicit solid.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleGroup {
    /// Per vertex, its index into [`Mesh::positions`].
    pub vertices: Vec<u32>,
    /// Per vertex, its unit normal.
    pub normals: Vec<DVec3>,
    /// Triangles over the vertices.
    pub triangles: Vec<[u32; 3]>,
}

impl Group for TriangleGroup {
    fn vertices(&self) -> &[u32] {
        &self.vertices
    }
    fn normals(&self) -> &[DVec3] {
        &self.normals
    }
    fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
    fn name(&self) -> String {
        "surface".to_string()
    }
}

/// An indexed triangle mesh: shared positions, and groups of triangles over them.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh<G = TriangleGroup> {
    /// The shared positions.
    pub positions: Vec<DVec3>,
    /// The groups, each with its vertices, normals and triangles.
    pub groups: Vec<G>,
}

/// Figures every mesh has, measured on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshMeasures {
    /// Triangles.
    pub triangles: usize,
    /// Positions used by at least one triangle.
    pub vertices: usize,
    /// Undirected mesh edges used by one triangle (open boundary or cracks).
    pub edges_used_once: usize,
    /// Undirected mesh edges used by more than two triangles (non-manifold).
    pub edges_used_more: usize,
    /// The total area of the triangles.
    pub area: f64,
    /// The volume enclosed, by the divergence theorem over the oriented triangles
    /// (meaningful for closed meshes).
    pub volume: f64,
}

impl<G: Group> Mesh<G> {
    /// All triangles as indices into [`Mesh::positions`], group after group.
    pub fn triangles(&self) -> impl Iterator<Item = [u32; 3]> + '_ {
        self.groups.iter().flat_map(|g| {
            let v = g.vertices();
            g.triangles().iter().map(move |t| t.map(|i| v[i as usize]))
        })
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.groups.iter().map(|g| g.triangles().len()).sum()
    }

    /// Mesh edges used once and used more than twice, over all groups.
    pub fn edge_use(&self) -> (usize, usize) {
        let uses = topology::edge_uses(self.triangles());
        let (mut once, mut more) = (0, 0);
        for run in uses.chunk_by(|x, y| x.key == y.key) {
            match run.len() {
                1 => once += 1,
                2 => {}
                _ => more += 1,
            }
        }
        (once, more)
    }

    /// Area and enclosed volume of the triangles.
    pub fn area_volume(&self) -> (f64, f64) {
        let (mut area, mut volume) = (0.0, 0.0);
        for t in self.triangles() {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            area += 0.5 * (b - a).cross(c - a).length();
            volume += a.dot(b.cross(c)) / 6.0;
        }
        (area, volume)
    }

    /// Counts, edge use, area and volume.
    pub fn measures(&self) -> MeshMeasures {
        let mut used = vec![false; self.positions.len()];
        for t in self.triangles() {
            for i in t {
                used[i as usize] = true;
            }
        }
        let (edges_used_once, edges_used_more) = self.edge_use();
        let (area, volume) = self.area_volume();
        MeshMeasures {
            triangles: self.triangle_count(),
            vertices: used.iter().filter(|&&u| u).count(),
            edges_used_once,
            edges_used_more,
            area,
            volume,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit tetrahedron, outward: closed, volume 1/6.
    fn tetrahedron() -> Mesh {
        let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
        let triangles = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        Mesh {
            positions,
            groups: vec![TriangleGroup {
                vertices: vec![0, 1, 2, 3],
                normals: vec![DVec3::ONE.normalize(); 4],
                triangles,
            }],
        }
    }

    #[test]
    fn a_closed_tetrahedron_measures_its_volume_and_area() {
        let m = tetrahedron().measures();
        assert_eq!((m.triangles, m.vertices), (4, 4));
        assert_eq!((m.edges_used_once, m.edges_used_more), (0, 0));
        assert!((m.volume - 1.0 / 6.0).abs() < 1e-15);
        let area = 1.5 + 0.5 * 3f64.sqrt();
        assert!((m.area - area).abs() < 1e-15);
    }

    #[test]
    fn an_open_or_crowded_mesh_shows_in_its_edge_use() {
        let mut t = tetrahedron();
        t.groups[0].triangles.pop();
        assert_eq!(t.edge_use(), (3, 0));
        let mut t = tetrahedron();
        t.groups[0].triangles.push([0, 1, 3]);
        assert_eq!(t.edge_use(), (0, 3));
    }
}
