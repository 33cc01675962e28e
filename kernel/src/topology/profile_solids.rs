//! Solids from planar profiles: a profile (an outer loop of 3D curves and hole loops, all
//! in one plane) extruded along a vector gives side faces (extrusion surfaces) and two
//! planar caps trimmed by the loops.

use super::geom::{CurveGeom, SurfaceGeom};
use super::ids::{EdgeId, FaceId, SolidId, VertexId};
use super::model::{Coedge, Model};
use crate::construct::extrude;
use crate::geometry::{Frame, Line, Plane};
use crate::math::{DVec2, DVec3};
use crate::nurbs::{NurbsCurve2, NurbsCurve3};
use crate::{Error, Result};

/// Samples per curve for the profile's plane and orientation.
const PROFILE_SAMPLES: usize = 32;

fn segment(a: DVec2, b: DVec2, range: (f64, f64)) -> Result<NurbsCurve2> {
    NurbsCurve2::new(
        1,
        vec![range.0, range.0, range.1, range.1],
        vec![a, b],
        None,
    )
}

/// A profile curve in the plane's coordinates (exact: NURBS are affine invariant).
fn in_plane(c: &NurbsCurve3, frame: &Frame) -> Result<NurbsCurve2> {
    let o = frame.origin();
    let pts: Vec<DVec2> = c
        .control_points()
        .iter()
        .map(|p| DVec2::new((*p - o).dot(frame.x()), (*p - o).dot(frame.y())))
        .collect();
    NurbsCurve2::new(
        c.degree(),
        c.knots().as_slice().to_vec(),
        pts,
        c.is_rational().then(|| c.weights()),
    )
}

impl Model {
    /// The solid swept by the planar profile `loops` (outer loop first, then holes; each
    /// a closed chain of curves, the outer counter-clockwise about the profile's normal
    /// and the holes clockwise) moved along `d`: one side face per profile curve on the
    /// extrusion surface, a bottom cap on the profile's plane and a top cap at `+d`,
    /// both trimmed by the loops; outward normals.
    ///
    /// ```
    /// use knotwork::geometry::{circle, line_segment, Frame};
    /// use knotwork::math::{DVec3, Tolerance};
    /// use knotwork::topology::Model;
    /// let c = [DVec3::ZERO, DVec3::new(4.0, 0.0, 0.0), DVec3::new(4.0, 3.0, 0.0), DVec3::new(0.0, 3.0, 0.0)];
    /// let outer = (0..4).map(|k| line_segment(c[k], c[(k + 1) % 4])).collect::<Result<Vec<_>, _>>()?;
    /// let hole = circle(&Frame::new(DVec3::new(2.0, 1.5, 0.0), -DVec3::Z, DVec3::X)?, 1.0)?;
    /// let mut m = Model::new(Tolerance::new(1e-9)?);
    /// let s = m.add_extruded_solid(&[outer, vec![hole]], DVec3::new(0.0, 0.0, 2.0))?;
    /// let shell = m.solid(s)?.shells[0];
    /// assert!(m.check_closed_shell(shell)?.is_empty());
    /// assert!((m.shell_volume(shell)? - (12.0 - std::f64::consts::PI) * 2.0).abs() < 1e-9);
    /// # Ok::<(), knotwork::Error>(())
    /// ```
    pub fn add_extruded_solid(&mut self, loops: &[Vec<NurbsCurve3>], d: DVec3) -> Result<SolidId> {
        if loops.is_empty() || loops.iter().any(|l| l.is_empty()) {
            return Err(super::TrimError::EmptyLoop {
                loop_index: loops.iter().position(|l| l.is_empty()).unwrap_or(0),
            }
            .into());
        }
        if !d.is_finite() || d.length() == 0.0 {
            return Err(Error::ZeroLengthVector {
                what: "extrusion vector",
            });
        }
        // the plane: Newell's normal of the outer loop's samples
        let mut samples = Vec::new();
        for c in &loops[0] {
            let (a, b) = c.domain();
            for k in 0..PROFILE_SAMPLES {
                samples.push(c.point(a + (b - a) * k as f64 / PROFILE_SAMPLES as f64)?);
            }
        }
        let mut normal = DVec3::ZERO;
        for i in 0..samples.len() {
            let (p, q) = (samples[i], samples[(i + 1) % samples.len()]);
            normal += p.cross(q);
        }
        let normal = normal.try_normalize().ok_or(Error::Degenerate {
            what: "profile",
            why: "its outer loop encloses no area",
        })?;
        let origin = samples[0];
        let tol = self.tolerance().get();
        for l in loops {
            for c in l {
                for p in c.control_points() {
                    if (*p - origin).dot(normal).abs() > tol {
                        return Err(Error::Degenerate {
                            what: "profile",
                            why: "its curves do not lie in one plane",
                        });
                    }
                }
            }
        }
        if d.dot(normal).abs() <= 1e-12 * d.length() {
            return Err(Error::ExtrusionInProfilePlane);
        }
        let bottom_frame = Frame::from_normal(origin, normal)?;
        let top_frame = Frame::new(origin + d, normal, bottom_frame.x())?;
        let upward = d.dot(normal) > 0.0;
        let height = d.length();

        let mut bottom_loops = Vec::with_capacity(loops.len());
        let mut top_loops = Vec::with_capacity(loops.len());
        let mut sides: Vec<FaceId> = Vec::new();
        for l in loops {
            let n = l.len();
            let mut bottom_v: Vec<VertexId> = Vec::with_capacity(n);
            let mut top_v: Vec<VertexId> = Vec::with_capacity(n);
            for c in l {
                let p = c.point(c.domain().0)?;
                bottom_v.push(self.add_vertex(p)?);
                top_v.push(self.add_vertex(p + d)?);
            }
            let mut verticals: Vec<EdgeId> = Vec::with_capacity(n);
            for k in 0..n {
                let p = self.vertex(bottom_v[k])?.point;
                let c = self.add_curve(CurveGeom::Line(Line::new(p, d)?));
                verticals.push(self.add_edge(c, (0.0, height), bottom_v[k], top_v[k])?);
            }
            let (mut bottom_coedges, mut top_coedges) = (Vec::new(), Vec::new());
            for (k, c) in l.iter().enumerate() {
                let next = (k + 1) % n;
                let range = c.domain();
                let cb = self.add_curve(CurveGeom::Nurbs(c.clone()));
                let eb = self.add_edge(cb, range, bottom_v[k], bottom_v[next])?;
                let shifted = c.map_points(|p| p + d)?;
                let ct = self.add_curve(CurveGeom::Nurbs(shifted));
                let et = self.add_edge(ct, range, top_v[k], top_v[next])?;
                // the side: u the curve's parameter, v from the bottom (0) to the top (1)
                let surface = extrude(c, d)?;
                let (a, b) = range;
                let side_loop = vec![
                    Coedge {
                        edge: eb,
                        reversed: false,
                        pcurve: segment(DVec2::new(a, 0.0), DVec2::new(b, 0.0), range)?,
                    },
                    Coedge {
                        edge: verticals[next],
                        reversed: false,
                        pcurve: segment(DVec2::new(b, 0.0), DVec2::new(b, 1.0), (0.0, height))?,
                    },
                    Coedge {
                        edge: et,
                        reversed: true,
                        pcurve: segment(DVec2::new(a, 1.0), DVec2::new(b, 1.0), range)?,
                    },
                    Coedge {
                        edge: verticals[k],
                        reversed: true,
                        pcurve: segment(DVec2::new(a, 0.0), DVec2::new(a, 1.0), (0.0, height))?,
                    },
                ];
                let sid = self.add_surface(SurfaceGeom::Nurbs(surface));
                let lid = self.add_loop(side_loop)?;
                // S_u x S_v = C' x d points out of the material when d is along the normal
                sides.push(self.add_face(sid, lid, vec![], !upward)?);
                let uv = in_plane(c, &bottom_frame)?;
                bottom_coedges.push(Coedge {
                    edge: eb,
                    reversed: false,
                    pcurve: uv.clone(),
                });
                top_coedges.push(Coedge {
                    edge: et,
                    reversed: false,
                    pcurve: uv,
                });
            }
            bottom_loops.push(self.add_loop(bottom_coedges)?);
            top_loops.push(self.add_loop(top_coedges)?);
        }
        let bs = self.add_surface(SurfaceGeom::Plane(Plane {
            frame: bottom_frame,
        }));
        let ts = self.add_surface(SurfaceGeom::Plane(Plane { frame: top_frame }));
        // the caps' loops run as the profile's (outer counter-clockwise about the normal);
        // the cap on the side the solid leaves from faces against the normal
        let bottom = self.add_face(bs, bottom_loops[0], bottom_loops[1..].to_vec(), upward)?;
        let top = self.add_face(ts, top_loops[0], top_loops[1..].to_vec(), !upward)?;
        let mut faces = vec![bottom, top];
        faces.extend(sides);
        let shell = self.add_shell(faces)?;
        self.add_solid(vec![shell])
    }
}
