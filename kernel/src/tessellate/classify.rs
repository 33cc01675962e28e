//! Point-in-solid classification: the winding number of a fine mesh of the solid's
//! boundary decides points away from it (the mesh is within its tolerance of the exact
//! surfaces, and the winding number of a closed mesh is exactly 0 or 1 off the mesh);
//! points within that band are projected onto the nearest face and decided by the side
//! of its exact surface they are on.

use super::sampler::Sampler;
use super::{Mesh, MeshOptions};
use crate::math::{DVec2, DVec3};
use crate::topology::bbox;
use crate::topology::check;
use crate::topology::{Model, SolidId};
use crate::{Error, Result};

/// Mesh tolerance for classification, relative to the solid's size.
const MESH_SHARE: f64 = 1e-3;

/// Where a point is relative to a solid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointClass {
    /// Inside the solid, farther than the tolerance from its boundary.
    Inside,
    /// Outside the solid, farther than the tolerance from its boundary.
    Outside,
    /// Within the model tolerance of the boundary.
    OnBoundary,
}

/// A solid prepared for classifying many points: its boundary meshed once.
pub struct SolidClassifier<'a> {
    model: &'a Model,
    mesh: Mesh,
    /// The mesh's chordal tolerance: points farther than this from the mesh are decided
    /// by the winding number alone.
    band: f64,
}

/// The solid angle of triangle `abc` seen from the origin (Van Oosterom and Strackee).
fn solid_angle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let num = a.dot(b.cross(c));
    let den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    2.0 * num.atan2(den)
}

fn point_triangle_distance(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> (f64, [f64; 3]) {
    // closest point by region tests (Ericson, Real-Time Collision Detection, 5.1.5)
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return ((p - a).length(), [1.0, 0.0, 0.0]);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return ((p - b).length(), [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return ((p - (a + ab * v)).length(), [1.0 - v, v, 0.0]);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return ((p - c).length(), [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return ((p - (a + ac * w)).length(), [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return ((p - (b + (c - b) * w)).length(), [0.0, 1.0 - w, w]);
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    ((p - (a + ab * v + ac * w)).length(), [1.0 - v - w, v, w])
}

impl<'a> SolidClassifier<'a> {
    /// Meshes the solid's shells (closed ones: an open shell is an error).
    pub fn new(model: &'a Model, solid: SolidId) -> Result<Self> {
        let mut faces = Vec::new();
        for &s in &model.solid(solid)?.shells {
            if !check::check_closed_shell(model, s)?.is_empty() {
                return Err(Error::Degenerate {
                    what: "solid",
                    why: "a shell is not closed: inside and outside are undefined",
                });
            }
            faces.extend(model.shell(s)?.faces.iter().copied());
        }
        let b = bbox::bounding_box(model, &faces)?;
        let size = (b.max - b.min).length();
        if !(size.is_finite() && size > 0.0) {
            return Err(Error::Degenerate {
                what: "solid",
                why: "it has no extent",
            });
        }
        let band = size * MESH_SHARE;
        let mesh = super::mesh_faces(model, &faces, &MeshOptions::new(band, 0.5)?)?;
        Ok(SolidClassifier { model, mesh, band })
    }

    /// Whether `p` is inside, outside or on the boundary (within the model tolerance).
    pub fn classify(&self, p: DVec3) -> Result<PointClass> {
        if !p.is_finite() {
            return Err(Error::NotFinite { what: "point" });
        }
        let mut winding = 0.0;
        // the nearest triangle: (distance, face index, triangle, barycentric)
        let mut nearest = (f64::INFINITY, 0usize, [0u32; 3], [0.0; 3]);
        for (fi, f) in self.mesh.groups.iter().enumerate() {
            for t in &f.triangles {
                let [a, b, c] = t.map(|i| self.mesh.positions[f.vertices[i as usize] as usize]);
                winding += solid_angle(a - p, b - p, c - p);
                let (d, bary) = point_triangle_distance(p, a, b, c);
                if d < nearest.0 {
                    nearest = (d, fi, *t, bary);
                }
            }
        }
        let winding = winding / (4.0 * std::f64::consts::PI);
        let tol = self.model.tolerance().get();
        if nearest.0 > 2.0 * self.band + tol {
            return Ok(if winding > 0.5 {
                PointClass::Inside
            } else {
                PointClass::Outside
            });
        }
        // near the boundary: the exact surface decides
        let (_, fi, t, bary) = nearest;
        let fm = &self.mesh.groups[fi];
        let face = self.model.face(fm.face)?;
        let surface = self.model.surface(face.surface)?;
        let sampler = Sampler::new(surface, face.reversed, DVec2::ZERO);
        let guess = fm.uv[t[0] as usize] * bary[0]
            + fm.uv[t[1] as usize] * bary[1]
            + fm.uv[t[2] as usize] * bary[2];
        let (q, uv) = sampler.closest(p, guess);
        if !q.is_finite() {
            return Ok(if winding > 0.5 {
                PointClass::Inside
            } else {
                PointClass::Outside
            });
        }
        if (p - q).length() <= tol {
            return Ok(PointClass::OnBoundary);
        }
        let n = sampler.sample(uv).normal;
        Ok(if (p - q).dot(n) < 0.0 {
            PointClass::Inside
        } else {
            PointClass::Outside
        })
    }
}
