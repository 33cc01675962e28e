//! What a picture shows: shaded triangles, lines (feature and smooth edges, control nets,
//! curves) and control point markers, in model coordinates.

use glam::DVec3;
use knotwork::mesh::{Group, Mesh};
use knotwork::nurbs::{NurbsCurve3, NurbsSurface3};

/// How a line or marker is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A sharp edge between faces, or a free edge: dark.
    Feature,
    /// An edge where faces meet smoothly (tangent, or a seam): lighter and thinner.
    Smooth,
    /// A control net or control polygon, and its points: shows faintly where hidden.
    Control,
    /// A curve.
    Curve,
}

/// A polyline in one style.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Its points, in order.
    pub points: Vec<DVec3>,
    /// How it is drawn.
    pub style: Style,
}

/// Everything one picture shows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    /// Triangle corners: position and unit normal.
    pub vertices: Vec<(DVec3, DVec3)>,
    /// Triangles over [`Scene::vertices`].
    pub triangles: Vec<[u32; 3]>,
    /// Lines, drawn in order after the surface.
    pub lines: Vec<Line>,
    /// Point markers, drawn after the lines.
    pub markers: Vec<(DVec3, Style)>,
}

/// Angle between the normals of two faces along their common edge above which the edge
/// is drawn as a feature (sharp) edge, in radians (20 degrees).
pub const FEATURE_ANGLE: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// Samples per knot span of a curve's polyline, per degree.
const CURVE_SAMPLES_PER_DEGREE: usize = 24;
/// Most points of one curve's polyline.
const CURVE_SAMPLES_MAX: usize = 100_000;

impl Scene {
    /// An empty scene.
    pub fn new() -> Scene {
        Scene::default()
    }

    /// Every point the scene shows, to fit a camera to.
    pub fn points(&self) -> impl Iterator<Item = DVec3> + '_ {
        self.vertices
            .iter()
            .map(|v| v.0)
            .chain(self.lines.iter().flat_map(|l| l.points.iter().copied()))
            .chain(self.markers.iter().map(|m| m.0))
    }

    /// The triangles of a mesh, with its normals.
    pub fn add_mesh<G: Group>(&mut self, mesh: &Mesh<G>) {
        for g in &mesh.groups {
            let base = self.vertices.len() as u32;
            for (&p, &n) in g.vertices().iter().zip(g.normals()) {
                self.vertices.push((mesh.positions[p as usize], n));
            }
            self.triangles.extend(
                g.triangles()
                    .iter()
                    .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
            );
        }
    }

    /// The boundaries of a mesh's groups (the edges of B-rep faces), each segment a
    /// feature where the groups on its two sides turn by more than [`FEATURE_ANGLE`] or
    /// where only one group has it, and smooth otherwise. Returns (feature, smooth)
    /// segment counts.
    pub fn add_edges<G: Group>(&mut self, mesh: &Mesh<G>) -> (usize, usize) {
        // (position pair, normals at its two ends) of each group's boundary segments
        let mut sides: Vec<((u32, u32), DVec3, DVec3)> = Vec::new();
        for g in &mesh.groups {
            let mut local: Vec<(u32, u32)> = g
                .triangles()
                .iter()
                .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
                .map(|(a, b)| (a.min(b), a.max(b)))
                .collect();
            local.sort_unstable();
            let (vertices, normals) = (g.vertices(), g.normals());
            let mut k = 0;
            while k < local.len() {
                let mut m = k + 1;
                while m < local.len() && local[m] == local[k] {
                    m += 1;
                }
                if m - k == 1 {
                    let (a, b) = local[k];
                    let (pa, pb) = (vertices[a as usize], vertices[b as usize]);
                    if pa != pb {
                        let (na, nb) = (normals[a as usize], normals[b as usize]);
                        sides.push(if pa < pb {
                            ((pa, pb), na, nb)
                        } else {
                            ((pb, pa), nb, na)
                        });
                    }
                }
                k = m;
            }
        }
        sides.sort_by_key(|s| s.0);
        let cos = FEATURE_ANGLE.cos();
        let (mut features, mut smooth) = (0, 0);
        let mut k = 0;
        while k < sides.len() {
            let mut m = k + 1;
            while m < sides.len() && sides[m].0 == sides[k].0 {
                m += 1;
            }
            let group = &sides[k..m];
            let sharp = group.len() == 1
                || group.iter().any(|s| {
                    group
                        .iter()
                        .any(|t| s.1.dot(t.1) < cos || s.2.dot(t.2) < cos)
                });
            let (a, b) = group[0].0;
            let style = if sharp {
                features += 1;
                Style::Feature
            } else {
                smooth += 1;
                Style::Smooth
            };
            self.lines.push(Line {
                points: vec![mesh.positions[a as usize], mesh.positions[b as usize]],
                style,
            });
            k = m;
        }
        // smooth edges first, so features draw over them where they meet
        self.lines.sort_by_key(|l| l.style != Style::Smooth);
        (features, smooth)
    }

    /// A surface's control net: its rows and columns of control points, and the points.
    pub fn add_control_net(&mut self, s: &NurbsSurface3) {
        let (nu, nv) = (s.count_u(), s.count_v());
        for i in 0..nu {
            let points = (0..nv).map(|j| s.control_point(i, j)).collect();
            self.lines.push(Line {
                points,
                style: Style::Control,
            });
        }
        for j in 0..nv {
            let points = (0..nu).map(|i| s.control_point(i, j)).collect();
            self.lines.push(Line {
                points,
                style: Style::Control,
            });
        }
        for i in 0..nu {
            for j in 0..nv {
                self.markers.push((s.control_point(i, j), Style::Control));
            }
        }
    }

    /// A curve as a polyline (a fixed number of samples per knot span), and, with
    /// `control`, its control polygon and points. Returns the polyline's point count.
    pub fn add_curve(&mut self, c: &NurbsCurve3, control: bool) -> knotwork::Result<usize> {
        let knots = c.knots().as_slice();
        let (t0, t1) = c.domain();
        let mut breaks: Vec<f64> = knots
            .iter()
            .copied()
            .filter(|&u| u >= t0 && u <= t1)
            .collect();
        breaks.dedup();
        let spans = breaks.len().saturating_sub(1).max(1);
        let per_span = (CURVE_SAMPLES_PER_DEGREE * c.degree().max(1))
            .min(CURVE_SAMPLES_MAX / spans)
            .max(2);
        let mut params = Vec::with_capacity(spans * per_span + 1);
        for w in breaks.windows(2) {
            for k in 0..per_span {
                params.push(w[0] + (w[1] - w[0]) * k as f64 / per_span as f64);
            }
        }
        params.push(t1);
        let points = c.points_sorted(&params)?;
        let count = points.len();
        self.lines.push(Line {
            points,
            style: Style::Curve,
        });
        if control {
            self.lines.push(Line {
                points: c.control_points().to_vec(),
                style: Style::Control,
            });
            self.markers
                .extend(c.control_points().iter().map(|&p| (p, Style::Control)));
        }
        Ok(count)
    }
}
