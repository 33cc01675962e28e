//! What a mesh is: counts, how its edges are used (0 used once and 0 used more than
//! twice for a closed manifold), its area and enclosed volume, and its measured largest
//! distance from the exact surfaces.

use super::sampler::Sampler;
use crate::math::DVec2;
use crate::topology::Model;
use crate::Result;
use rayon::prelude::*;

/// Figures of a mesh, all measured on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshReport {
    /// Triangles.
    pub triangles: usize,
    /// Positions used by at least one triangle.
    pub vertices: usize,
    /// The largest distance from the mesh to its face's surface over every triangle's
    /// centroid and edge midpoints (each an upper bound found by projection).
    pub max_deviation: f64,
    /// The largest ratio of a face's measured deviation to the tolerance it was meshed to
    /// ([`super::FaceMesh::tolerance`]): at most 1 when every face is within its own.
    pub max_tolerance_ratio: f64,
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

impl super::Mesh {
    /// The full report; the deviation is measured against `model`'s surfaces.
    pub fn report(&self, model: &Model) -> Result<MeshReport> {
        let deviations: Vec<Result<(f64, f64)>> = self
            .groups
            .par_iter()
            .map(|f| {
                let face = model.face(f.face)?;
                let surface = model.surface(face.surface)?;
                let sampler = Sampler::new(surface, face.reversed, DVec2::ZERO);
                let mut worst: f64 = 0.0;
                for t in &f.triangles {
                    let [a, b, c] = t.map(|i| i as usize);
                    let p = [a, b, c].map(|i| self.positions[f.vertices[i] as usize]);
                    let uv = [a, b, c].map(|i| f.uv[i]);
                    let samples = [
                        ((p[0] + p[1] + p[2]) / 3.0, (uv[0] + uv[1] + uv[2]) / 3.0),
                        (0.5 * (p[0] + p[1]), 0.5 * (uv[0] + uv[1])),
                        (0.5 * (p[1] + p[2]), 0.5 * (uv[1] + uv[2])),
                        (0.5 * (p[2] + p[0]), 0.5 * (uv[2] + uv[0])),
                    ];
                    for (q, g) in samples {
                        // Newton from the uv guess and from each corner: near a pole
                        // the uv of a mesh point is a poor guess, a corner a good one
                        let d = [g, uv[0], uv[1], uv[2]]
                            .into_iter()
                            .map(|s| sampler.distance_from(q, s))
                            .fold(f64::INFINITY, f64::min);
                        worst = worst.max(d);
                    }
                }
                Ok((worst, worst / f.tolerance))
            })
            .collect();
        let (mut max_deviation, mut max_tolerance_ratio): (f64, f64) = (0.0, 0.0);
        for d in deviations {
            let (d, r) = d?;
            max_deviation = max_deviation.max(d);
            max_tolerance_ratio = max_tolerance_ratio.max(r);
        }
        let m = self.measures();
        Ok(MeshReport {
            triangles: m.triangles,
            vertices: m.vertices,
            max_deviation,
            max_tolerance_ratio,
            edges_used_once: m.edges_used_once,
            edges_used_more: m.edges_used_more,
            area: m.area,
            volume: m.volume,
        })
    }
}
