//! How closely any mesh follows a B-rep: distances both ways between the mesh and the
//! exact faces, the distance of the exact edges from the mesh (how sharp its edges
//! are), the deviation of its normals, and its volume and area against the exact ones.
//!
//! Exact points come from the faces' own surfaces: points spread over each face (by
//! area, through a fine mesh's parameter triangles, which lie inside the face's trim),
//! points along each edge's curve, and the vertices. A mesh point is measured by its
//! projection onto each face's surface where that lands inside the face's trim, and by
//! its distance to finely sampled edges otherwise.

use super::{mesh_faces, MeshOptions};
use crate::error::{Error, Result};
use crate::geometry::SurfaceGeom;
use crate::math::{DVec2, DVec3};
use crate::mesh::{Group, Mesh, TriangleGroup, TriangleLocator};
use crate::topology::classify_in_polylines;
use crate::topology::{Classification, EdgeId, FaceId, Model};
use rayon::prelude::*;

/// Points per edge of the edge polylines a mesh point is measured against (their
/// chords lie within about 1e-6 of the radius of a circle).
const EDGE_POINTS: usize = 4096;

/// Points per coedge of the trim polylines.
const TRIM_POINTS: usize = 4096;

/// Newton steps refining a projection that has no closed form.
const PROJECTION_STEPS: usize = 12;

/// Points on the exact boundary of a model, and what measures a point against it.
pub struct ExactBoundary<'a> {
    faces: Vec<FaceData<'a>>,
    /// Points spread over the faces by area.
    pub face_points: Vec<DVec3>,
    /// Points along the edges.
    pub edge_points: Vec<DVec3>,
    /// The vertices.
    pub vertex_points: Vec<DVec3>,
    edges: TriangleLocator,
}

/// A face as the measure needs it: its surface, orientation, trim polylines in uv,
/// periods, and a box about it.
struct FaceData<'a> {
    surface: &'a SurfaceGeom,
    reversed: bool,
    polylines: Vec<Vec<DVec2>>,
    periods: (Option<f64>, Option<f64>),
    lo: DVec3,
    hi: DVec3,
}

impl FaceData<'_> {
    /// Whether `uv`, or its copy a period away, lies inside the trim.
    fn contains(&self, uv: DVec2) -> bool {
        // A copy a period away, where the direction has one (NaN: none).
        let shifts = |p: Option<f64>| [0.0, p.unwrap_or(f64::NAN), -p.unwrap_or(f64::NAN)];
        for du in shifts(self.periods.0) {
            for dv in shifts(self.periods.1) {
                let q = uv + DVec2::new(du, dv);
                if !q.is_finite() {
                    continue;
                }
                if classify_in_polylines(&self.polylines, q) == Classification::Inside {
                    return true;
                }
            }
        }
        false
    }

    /// The distance from `p` to the face's box.
    fn box_distance(&self, p: DVec3) -> f64 {
        (self.lo - p).max(p - self.hi).max(DVec3::ZERO).length()
    }
}

/// The figures of a mesh against the exact boundary (lengths in model units, angles in
/// degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fidelity {
    /// Largest and root-mean-square distance from mesh vertices and triangle centroids
    /// to the exact boundary.
    pub mesh_to_exact: (f64, f64),
    /// Largest and RMS distance from exact face, edge and vertex points to the mesh.
    pub exact_to_mesh: (f64, f64),
    /// Largest and RMS distance from exact edge points to the mesh.
    pub edge: (f64, f64),
    /// Largest and RMS angle between a triangle's normal and the exact normal where its
    /// centroid projects inside a face.
    pub normal: (f64, f64),
}

impl<'a> ExactBoundary<'a> {
    /// Samples `faces` of `model`: about `count` points over the faces, and the edges
    /// and vertices they use.
    pub fn new(model: &'a Model, faces: &[FaceId], count: usize) -> Result<ExactBoundary<'a>> {
        let fine = mesh_faces(
            model,
            faces,
            &MeshOptions::new(1e-3, 0.2)?.with_best_effort(),
        )?;
        let total: f64 = fine
            .groups
            .iter()
            .flat_map(|g| {
                g.triangles
                    .iter()
                    .map(|t| triangle_area(&fine.positions, g, t))
            })
            .sum();
        let mut face_points = Vec::with_capacity(count);
        for g in &fine.groups {
            let surface = model.surface(model.face(g.face)?.surface)?;
            for t in &g.triangles {
                let share = triangle_area(&fine.positions, g, t) / total.max(f64::MIN_POSITIVE);
                let n = (share * count as f64).round() as usize;
                let uv = t.map(|i| g.uv[i as usize]);
                for k in 0..n {
                    // A low-discrepancy point of the triangle (golden-ratio lattice).
                    let (a, b) = (
                        ((k as f64 + 0.5) * 0.618_033_988_749_895).fract(),
                        ((k as f64 + 0.5) / n as f64).fract(),
                    );
                    let (a, b) = if a + b > 1.0 {
                        (1.0 - a, 1.0 - b)
                    } else {
                        (a, b)
                    };
                    let p = uv[0] + (uv[1] - uv[0]) * a + (uv[2] - uv[0]) * b;
                    face_points.push(surface.point(p.x, p.y)?);
                }
            }
        }
        let mut edge_ids = Vec::new();
        for &f in faces {
            let face = model.face(f)?;
            for &l in std::iter::once(&face.outer).chain(&face.holes) {
                for c in &model.loop_(l)?.coedges {
                    if !edge_ids.contains(&c.edge) {
                        edge_ids.push(c.edge);
                    }
                }
            }
        }
        let mut edge_points = Vec::new();
        let mut vertex_points = Vec::new();
        let mut polylines = Mesh {
            positions: Vec::new(),
            groups: vec![TriangleGroup::default()],
        };
        for &e in &edge_ids {
            let pts = edge_polyline(model, e, EDGE_POINTS)?;
            let first = polylines.positions.len() as u32;
            for w in 0..pts.len().saturating_sub(1) as u32 {
                // A segment as a triangle with two corners alike.
                polylines.groups[0]
                    .triangles
                    .push([first + w, first + w + 1, first + w + 1]);
            }
            polylines.positions.extend_from_slice(&pts);
            edge_points.extend(pts.iter().step_by(EDGE_POINTS / 256));
            let edge = model.edge(e)?;
            for v in [edge.start, edge.end] {
                let p = model.vertex(v)?.point;
                if !vertex_points.contains(&p) {
                    vertex_points.push(p);
                }
            }
        }
        let mut face_data = Vec::with_capacity(faces.len());
        for g in &fine.groups {
            let face = model.face(g.face)?;
            let surface = model.surface(face.surface)?;
            let mut polylines = Vec::new();
            for &l in std::iter::once(&face.outer).chain(&face.holes) {
                polylines.push(trim_polyline(model, l)?);
            }
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            for &v in &g.vertices {
                lo = lo.min(fine.positions[v as usize]);
                hi = hi.max(fine.positions[v as usize]);
            }
            // The fine mesh lies within its tolerance of the face.
            let pad = DVec3::splat(2e-3 + 1e-9 * (hi - lo).max_element());
            face_data.push(FaceData {
                surface,
                reversed: face.reversed,
                polylines,
                periods: surface.periods(),
                lo: lo - pad,
                hi: hi + pad,
            });
        }
        let n = polylines.positions.len() as u32;
        polylines.groups[0].vertices = (0..n).collect();
        polylines.groups[0].normals = vec![DVec3::Z; n as usize];
        Ok(ExactBoundary {
            faces: face_data,
            face_points,
            edge_points,
            vertex_points,
            edges: TriangleLocator::new(&polylines),
        })
    }

    /// The distance from `p` to the exact boundary, and the outward normal where the
    /// nearest point lies inside a face (`None` where it lies on an edge).
    pub fn distance(&self, p: DVec3) -> Result<(f64, Option<DVec3>)> {
        // The faces by the distance to their surfaces: the nearest one whose trim holds
        // the projection is the nearest face point, and only an edge can be nearer.
        let mut candidates: Vec<(f64, usize, DVec2)> = Vec::with_capacity(self.faces.len());
        for (k, f) in self.faces.iter().enumerate() {
            let uv = project(f.surface, p)?;
            let d = (f.surface.point(uv.x, uv.y)? - p).length();
            candidates.push((d, k, uv));
        }
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best = (f64::INFINITY, None);
        for (d, k, uv) in candidates {
            let f = &self.faces[k];
            if f.box_distance(p) > d + 1e-9 || !f.contains(uv) {
                continue;
            }
            let [[_, sv, _], [su, _, _], _] = f.surface.derivatives1_clamped(uv.x, uv.y);
            let n = su.cross(sv).normalize_or_zero();
            best = (d, Some(if f.reversed { -n } else { n }));
            break;
        }
        let e = self.edges.distance_within(p, best.0);
        if e < best.0 {
            best = (e, None);
        }
        Ok(best)
    }

    /// The figures of `mesh` against the boundary.
    pub fn measure<G: Group + Sync>(&self, mesh: &Mesh<G>) -> Result<Fidelity> {
        let triangles: Vec<[u32; 3]> = mesh.triangles().collect();
        let per_triangle: Vec<(f64, Option<f64>)> = triangles
            .par_iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
                let (d, n) = self.distance((a + b + c) / 3.0)?;
                let tn = (b - a).cross(c - a).normalize_or_zero();
                let angle = n
                    .filter(|_| tn != DVec3::ZERO)
                    .map(|n| tn.dot(n).clamp(-1.0, 1.0).acos().to_degrees());
                Ok((d, angle))
            })
            .collect::<Result<_>>()?;
        let mut used = vec![false; mesh.positions.len()];
        for t in &triangles {
            for &i in t {
                used[i as usize] = true;
            }
        }
        let used: Vec<DVec3> = mesh
            .positions
            .iter()
            .zip(&used)
            .filter(|(_, u)| **u)
            .map(|(p, _)| *p)
            .collect();
        let per_vertex: Vec<f64> = used
            .par_iter()
            .map(|p| self.distance(*p).map(|d| d.0))
            .collect::<Result<_>>()?;
        let (mut to_exact, mut normal) = (Stat::default(), Stat::default());
        for (d, a) in &per_triangle {
            to_exact.add(*d);
            if let Some(a) = a {
                normal.add(*a);
            }
        }
        per_vertex.iter().for_each(|d| to_exact.add(*d));
        let near = TriangleLocator::new(mesh);
        let edge_d: Vec<f64> = self
            .edge_points
            .par_iter()
            .map(|p| near.distance(*p))
            .collect();
        let rest: Vec<f64> = self
            .face_points
            .par_iter()
            .chain(self.vertex_points.par_iter())
            .map(|p| near.distance(*p))
            .collect();
        let (mut to_mesh, mut edge) = (Stat::default(), Stat::default());
        for d in &edge_d {
            edge.add(*d);
            to_mesh.add(*d);
        }
        rest.iter().for_each(|d| to_mesh.add(*d));
        Ok(Fidelity {
            mesh_to_exact: to_exact.get(),
            exact_to_mesh: to_mesh.get(),
            edge: edge.get(),
            normal: normal.get(),
        })
    }
}

/// Largest value and root mean square.
#[derive(Default)]
struct Stat {
    max: f64,
    squares: f64,
    count: usize,
}

impl Stat {
    fn add(&mut self, x: f64) {
        self.max = self.max.max(x);
        self.squares += x * x;
        self.count += 1;
    }

    fn get(&self) -> (f64, f64) {
        (self.max, (self.squares / self.count.max(1) as f64).sqrt())
    }
}

fn triangle_area(positions: &[DVec3], g: &super::FaceMesh, t: &[u32; 3]) -> f64 {
    let [a, b, c] = t.map(|i| positions[g.vertices[i as usize] as usize]);
    0.5 * (b - a).cross(c - a).length()
}

/// A loop's pcurves as one dense uv polyline: a point near the trim is classified as
/// the exact loop would within about 1e-6 of the loop's size.
fn trim_polyline(model: &Model, l: crate::topology::LoopId) -> Result<Vec<DVec2>> {
    let mut out = Vec::new();
    for c in &model.loop_(l)?.coedges {
        let (t0, t1) = model.edge(c.edge)?.range;
        for k in 0..TRIM_POINTS {
            let s = k as f64 / TRIM_POINTS as f64;
            let t = if c.reversed {
                t1 + (t0 - t1) * s
            } else {
                t0 + (t1 - t0) * s
            };
            out.push(c.pcurve.point(t)?);
        }
    }
    Ok(out)
}

/// `count` points along an edge's curve, end to end.
fn edge_polyline(model: &Model, e: EdgeId, count: usize) -> Result<Vec<DVec3>> {
    let edge = model.edge(e)?;
    let curve = model.curve(edge.curve)?;
    let (t0, t1) = edge.range;
    (0..count)
        .map(|k| curve.point(t0 + (t1 - t0) * k as f64 / (count - 1) as f64))
        .collect()
}

/// The parameters of the point of `surface` nearest `p`: closed forms on planes,
/// cylinders, spheres and tori; Newton from the closed-form guess on cones; a search on
/// B-splines.
fn project(surface: &SurfaceGeom, p: DVec3) -> Result<DVec2> {
    match surface {
        SurfaceGeom::Plane(_)
        | SurfaceGeom::Cylinder(_)
        | SurfaceGeom::Sphere(_)
        | SurfaceGeom::Torus(_) => surface.analytic_parameters(p).ok_or(Error::Unsupported {
            what: "projecting onto a surface",
            why: "the surface has no closed-form parameters",
        }),
        SurfaceGeom::Nurbs(s) => s.closest_point(p).map(|r| DVec2::new(r.u, r.v)),
        SurfaceGeom::Cone(_) => {
            let mut uv = surface.analytic_parameters(p).unwrap_or_default();
            for _ in 0..PROJECTION_STEPS {
                let [[s, sv, _], [su, _, _], _] = surface.derivatives1_clamped(uv.x, uv.y);
                let r = p - s;
                let (a, b, c) = (su.dot(su), su.dot(sv), sv.dot(sv));
                let det = a * c - b * b;
                if det.abs() < f64::MIN_POSITIVE {
                    break;
                }
                let (gu, gv) = (su.dot(r), sv.dot(r));
                uv += DVec2::new(c * gu - b * gv, a * gv - b * gu) / det;
            }
            Ok(uv)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Frame;
    use crate::math::Tolerance;
    use crate::topology::primitives;

    /// A cylinder (discs bounded by circles, a side with a seam) and a sphere (poles, a
    /// seam) in one model.
    fn cylinder_and_sphere() -> Model {
        let mut m = Model::new(Tolerance::CONFUSION);
        let frame = |o: DVec3| Frame::from_axes(o, DVec3::Z, DVec3::X).unwrap();
        primitives::add_cylinder(&mut m, frame(DVec3::ZERO), 8.3, 5.0).unwrap();
        primitives::add_sphere(&mut m, frame(DVec3::new(30.0, 0.0, 0.0)), 13.0).unwrap();
        m
    }

    #[test]
    fn a_brep_mesh_measures_within_its_tolerance() {
        let m = cylinder_and_sphere();
        let faces: Vec<FaceId> = (0..m.counts().faces).map(FaceId::from_index).collect();
        let exact = ExactBoundary::new(&m, &faces, 20_000).unwrap();
        let mesh = mesh_faces(&m, &faces, &MeshOptions::new(1e-3, 0.5).unwrap()).unwrap();
        let worst = mesh
            .triangles()
            .map(|t| {
                let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
                let p = (a + b + c) / 3.0;
                (exact.distance(p).unwrap().0, p)
            })
            .fold((0.0, DVec3::ZERO), |a, b| if b.0 > a.0 { b } else { a });
        let f = exact.measure(&mesh).unwrap();
        assert!(f.mesh_to_exact.0 <= 1.05e-3, "{f:?} worst vertex {worst:?}");
        assert!(f.exact_to_mesh.0 <= 1.05e-3, "{f:?}");
        assert!(f.edge.0 <= 1.05e-3, "{f:?}");
    }
}
