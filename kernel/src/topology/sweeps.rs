//! Solids from profiles: a planar profile (an outer loop of 3D curves and hole loops, all
//! in one plane) extruded along a vector or revolved about an axis, and closed sections
//! lofted; side faces on the swept surfaces, planar caps trimmed by the loops.

use super::ids::{EdgeId, FaceId, SolidId, VertexId};
use super::model::{Coedge, Model};
use crate::construct::extrude;
use crate::geometry::{CurveGeom, Pcurve, SurfaceGeom};
use crate::geometry::{Frame, Line, Plane};
use crate::math::{DVec2, DVec3};
use crate::nurbs::{NurbsCurve2, NurbsCurve3};
use crate::topology::faces;
use crate::topology::primitives;
use crate::{Error, Result};

/// Samples per curve for the profile's plane and orientation.
const PROFILE_SAMPLES: usize = 32;

/// The unit direction of the line a profile curve runs along, if all its control points
/// lie on it within `tol` (so the curve does, in their hull): its side is a plane.
fn straight(c: &NurbsCurve3, tol: f64) -> Option<DVec3> {
    let pts = c.control_points();
    let (a, b) = (pts[0], pts[pts.len() - 1]);
    let along = (b - a).try_normalize()?;
    pts.iter()
        .all(|&p| ((p - a) - along * (p - a).dot(along)).length() <= tol)
        .then_some(along)
}

/// A profile curve in the plane's coordinates (exact: NURBS are affine invariant).
fn in_plane(c: &NurbsCurve3, frame: &Frame) -> Result<NurbsCurve2> {
    let pts: Vec<DVec2> = c
        .control_points()
        .iter()
        .map(|p| frame.local(*p).truncate())
        .collect();
    NurbsCurve2::new(
        c.degree(),
        c.knots().as_slice().to_vec(),
        pts,
        c.is_rational().then(|| c.weights()),
    )
}

/// The solid swept by the planar profile `loops` (outer loop first, then holes; each
/// a closed chain of curves, the outer counter-clockwise about the profile's normal
/// and the holes clockwise) moved along `d`: one side face per profile curve on the
/// extrusion surface (a plane where the curve is straight, so the side keeps its
/// analytic type and meets other planes in closed form), a bottom cap on the profile's
/// plane and a top cap at `+d`, both trimmed by the loops; outward normals.
///
/// ```
/// use knotwork::topology::{check, mass, sweeps};
/// use knotwork::geometry::{circle, line_segment, Frame};
/// use knotwork::math::{DVec3, Tolerance};
/// use knotwork::topology::Model;
/// let c = [DVec3::ZERO, DVec3::new(4.0, 0.0, 0.0), DVec3::new(4.0, 3.0, 0.0), DVec3::new(0.0, 3.0, 0.0)];
/// let outer = (0..4).map(|k| line_segment(c[k], c[(k + 1) % 4])).collect::<Result<Vec<_>, _>>()?;
/// let hole = circle(&Frame::new(DVec3::new(2.0, 1.5, 0.0), -DVec3::Z, DVec3::X)?, 1.0)?;
/// let mut m = Model::new(Tolerance::new(1e-9)?);
/// let s = sweeps::add_extruded_solid(&mut m, &[outer, vec![hole]], DVec3::new(0.0, 0.0, 2.0))?;
/// let shell = m.solid(s)?.shells[0];
/// assert!(check::check_closed_shell(&m, shell)?.is_empty());
/// assert!((mass::shell_volume(&m, shell)? - (12.0 - std::f64::consts::PI) * 2.0).abs() < 1e-9);
/// # Ok::<(), knotwork::Error>(())
/// ```
pub fn add_extruded_solid(
    model: &mut Model,
    loops: &[Vec<NurbsCurve3>],
    d: DVec3,
) -> Result<SolidId> {
    if loops.is_empty() || loops.iter().any(|l| l.is_empty()) {
        return Err(crate::error::TrimError::EmptyLoop {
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
            samples.push(c.point(crate::math::sample_param(a, b, k, PROFILE_SAMPLES))?);
        }
    }
    let mut normal = DVec3::ZERO;
    for i in 0..samples.len() {
        let (p, q) = (samples[i], samples[(i + 1) % samples.len()]);
        normal += p.cross(q);
    }
    let normal = normal.try_normalize().ok_or(Error::NoArea {
        what: "the profile's outer loop",
    })?;
    let origin = samples[0];
    let tol = model.tolerance().get();
    for l in loops {
        for c in l {
            for p in c.control_points() {
                if (*p - origin).dot(normal).abs() > tol {
                    return Err(Error::NotPlanar { what: "profile" });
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
            bottom_v.push(model.add_vertex(p)?);
            top_v.push(model.add_vertex(p + d)?);
        }
        let mut verticals: Vec<EdgeId> = Vec::with_capacity(n);
        for k in 0..n {
            let p = model.vertex(bottom_v[k])?.point;
            let c = model.add_curve(CurveGeom::Line(Line::new(p, d)?));
            verticals.push(model.add_edge(c, (0.0, height), bottom_v[k], top_v[k])?);
        }
        let (mut bottom_coedges, mut top_coedges) = (Vec::new(), Vec::new());
        for (k, c) in l.iter().enumerate() {
            let next = (k + 1) % n;
            let range = c.domain();
            let cb = model.add_curve(CurveGeom::Nurbs(c.clone()));
            let eb = model.add_edge(cb, range, bottom_v[k], bottom_v[next])?;
            let shifted = c.map_points(|p| p + d)?;
            let ct = model.add_curve(CurveGeom::Nurbs(shifted));
            let et = model.add_edge(ct, range, top_v[k], top_v[next])?;
            let (a, b) = range;
            let (p0, p1) = (
                model.vertex(bottom_v[k])?.point,
                model.vertex(bottom_v[next])?.point,
            );
            // the side's pcurves: along the bottom and top edges, then up the next
            // vertical and the curve's own
            let (surface, [bottom, top, up_next, up_here]) = match straight(c, tol) {
                // a straight piece of the profile sweeps a plane: x along it, y toward d
                Some(along) => {
                    let frame = Frame::new(p0, along.cross(d), along)?;
                    let local = |p: DVec3| frame.local(p).truncate();
                    let lifted = |q: DVec2| q + local(origin + d) - local(origin);
                    let bottom = in_plane(c, &frame)?;
                    let top = bottom.map_points(lifted)?;
                    let (q0, q1) = (local(p0), local(p1));
                    let pcurves = [
                        bottom.into(),
                        top.into(),
                        Pcurve::segment(q1, lifted(q1), (0.0, height))?,
                        Pcurve::segment(q0, lifted(q0), (0.0, height))?,
                    ];
                    (SurfaceGeom::Plane(Plane { frame }), pcurves)
                }
                // the side: u the curve's parameter, v from the bottom (0) to the top (1)
                None => {
                    let uv = DVec2::new;
                    let pcurves = [
                        Pcurve::segment(uv(a, 0.0), uv(b, 0.0), range)?,
                        Pcurve::segment(uv(a, 1.0), uv(b, 1.0), range)?,
                        Pcurve::segment(uv(b, 0.0), uv(b, 1.0), (0.0, height))?,
                        Pcurve::segment(uv(a, 0.0), uv(a, 1.0), (0.0, height))?,
                    ];
                    (SurfaceGeom::Nurbs(extrude(c, d)?), pcurves)
                }
            };
            let side_loop = [
                (eb, false, bottom),
                (verticals[next], false, up_next),
                (et, true, top),
                (verticals[k], true, up_here),
            ]
            .map(|(edge, reversed, pcurve)| Coedge {
                edge,
                reversed,
                pcurve,
            })
            .to_vec();
            let sid = model.add_surface(surface);
            let lid = model.add_loop(side_loop)?;
            // S_u x S_v = C' x d points out of the material when d is along the normal
            sides.push(model.add_face(sid, lid, vec![], !upward)?);
            let uv = in_plane(c, &bottom_frame)?;
            bottom_coedges.push(Coedge {
                edge: eb,
                reversed: false,
                pcurve: uv.clone().into(),
            });
            top_coedges.push(Coedge {
                edge: et,
                reversed: false,
                pcurve: uv.into(),
            });
        }
        bottom_loops.push(model.add_loop(bottom_coedges)?);
        top_loops.push(model.add_loop(top_coedges)?);
    }
    let bs = model.add_surface(SurfaceGeom::Plane(Plane {
        frame: bottom_frame,
    }));
    let ts = model.add_surface(SurfaceGeom::Plane(Plane { frame: top_frame }));
    // the caps' loops run as the profile's (outer counter-clockwise about the normal);
    // the cap on the side the solid leaves from faces against the normal
    let bottom = model.add_face(bs, bottom_loops[0], bottom_loops[1..].to_vec(), upward)?;
    let top = model.add_face(ts, top_loops[0], top_loops[1..].to_vec(), !upward)?;
    let mut faces = vec![bottom, top];
    faces.extend(sides);
    let shell = model.add_shell(faces)?;
    model.add_solid(vec![shell])
}

/// The solid swept by the closed planar profile `profile` (a chain of curves in a
/// plane through the axis, on one side of it; either orientation) turning about
/// `axis` through `angle` (radians, in `(0, 2 pi]`): one side face per profile curve on
/// its surface of revolution, poles where profile vertices lie on the axis, curves
/// along the axis dropped (they sweep nothing), and planar caps at both ends when the
/// angle is below a full turn. Outward normals.
///
/// ```
/// use knotwork::topology::{check, mass, sweeps};
/// use knotwork::construct::Axis;
/// use knotwork::geometry::line_segment;
/// use knotwork::math::{DVec3, Tolerance};
/// use knotwork::topology::Model;
/// // a rectangle beside the z axis: a washer, and half of one
/// let c = [DVec3::new(2.0, 0.0, 0.0), DVec3::new(3.0, 0.0, 0.0), DVec3::new(3.0, 0.0, 1.0), DVec3::new(2.0, 0.0, 1.0)];
/// let profile: Vec<_> = (0..4).map(|k| line_segment(c[k], c[(k + 1) % 4])).collect::<Result<_, _>>()?;
/// let axis = Axis::new(DVec3::ZERO, DVec3::Z)?;
/// let pi = std::f64::consts::PI;
/// for (angle, volume) in [(2.0 * pi, 5.0 * pi), (pi, 2.5 * pi)] {
///     let mut m = Model::new(Tolerance::new(1e-9)?);
///     let s = sweeps::add_revolved_solid(&mut m, &profile, &axis, angle)?;
///     let shell = m.solid(s)?.shells[0];
///     assert!(check::check_closed_shell(&m, shell)?.is_empty());
///     assert!((mass::shell_volume(&m, shell)? - volume).abs() < 1e-9);
/// }
/// # Ok::<(), knotwork::Error>(())
/// ```
pub fn add_revolved_solid(
    model: &mut Model,
    profile: &[NurbsCurve3],
    axis: &crate::construct::Axis,
    angle: f64,
) -> Result<SolidId> {
    let mut r = Revolution::new(model.tolerance().get(), profile, axis, angle)?;
    r.add_vertices(model)?;
    r.add_arcs(model)?;
    let mut faces = Vec::with_capacity(r.curves.len() + 2);
    let (mut start_cap, mut end_cap) = (Vec::new(), Vec::new());
    for k in 0..r.curves.len() {
        if let Some(f) = r.add_side(model, k, &mut start_cap, &mut end_cap)? {
            faces.push(f);
        }
    }
    if !r.full {
        faces.extend(r.add_caps(model, start_cap, end_cap)?);
    }
    let shell = model.add_shell(faces)?;
    model.add_solid(vec![shell])
}

/// A profile turning about an axis, built up vertex, edge, loop, face: the profile
/// checked and made counter-clockwise in its half-plane's (r, h) coordinates, then the
/// entities each stage adds.
struct Revolution<'a> {
    axis: &'a crate::construct::Axis,
    angle: f64,
    full: bool,
    tol: f64,
    /// The direction from the axis to the profile's half-plane.
    ref_dir: DVec3,
    /// The profile, counter-clockwise in (r, h).
    curves: Vec<NurbsCurve3>,
    /// Per curve, its surface of revolution (`None`: the curve lies along the axis).
    surfaces: Vec<Option<crate::nurbs::NurbsSurface3>>,
    /// Per curve, the vertex at its start at angle 0 and at the end angle.
    v0: Vec<VertexId>,
    v1: Vec<VertexId>,
    /// Per curve start off the axis, the arc its vertex sweeps (shared by neighbours).
    arcs: Vec<Option<EdgeId>>,
}

impl<'a> Revolution<'a> {
    /// Checks the profile (closed chain in one plane through the axis, off it) and
    /// orients it; computes the surfaces. Adds nothing to a model.
    fn new(
        tol: f64,
        profile: &[NurbsCurve3],
        axis: &'a crate::construct::Axis,
        angle: f64,
    ) -> Result<Self> {
        use std::f64::consts::TAU;
        if profile.is_empty() {
            return Err(crate::error::TrimError::EmptyLoop { loop_index: 0 }.into());
        }
        if !(angle.is_finite() && angle > 0.0 && angle <= TAU) {
            return Err(Error::AngleOutOfRange { angle });
        }
        let (o, z) = (axis.origin(), axis.direction());
        let radial = |p: DVec3| {
            let d = p - o;
            d - z * d.dot(z)
        };
        // the half-plane of the profile: (r, h) coordinates
        let ref_dir = profile
            .iter()
            .flat_map(|c| c.control_points().iter())
            .map(|p| radial(*p))
            .find(|r| r.length() > tol)
            .map(|r| r.normalize())
            .ok_or(Error::ProfileOnAxis)?;
        for c in profile {
            for p in c.control_points() {
                let d = *p - o;
                let off = d - ref_dir * d.dot(ref_dir) - z * d.dot(z);
                if off.length() > tol {
                    return Err(Error::Degenerate {
                        what: "revolution profile",
                        why: "it must lie in one plane through the axis",
                    });
                }
            }
        }
        let mut r = Revolution {
            axis,
            angle,
            full: angle >= TAU,
            tol,
            ref_dir,
            curves: Vec::new(),
            surfaces: Vec::new(),
            v0: Vec::new(),
            v1: Vec::new(),
            arcs: Vec::new(),
        };
        // make the profile counter-clockwise in (r, h)
        let mut area = 0.0;
        for c in profile {
            let (a, b) = c.domain();
            let n = PROFILE_SAMPLES;
            for k in 0..n {
                let p = r.to_rh(c.point(crate::math::sample_param(a, b, k, n))?);
                let q = r.to_rh(c.point(crate::math::sample_param(a, b, k + 1, n))?);
                area += p.x * q.y - q.x * p.y;
            }
        }
        r.curves = if area > 0.0 {
            profile.to_vec()
        } else {
            profile.iter().rev().map(|c| c.reversed()).collect()
        };
        for c in &r.curves {
            let along_axis = c.control_points().iter().all(|p| r.on_axis(*p));
            r.surfaces.push(if along_axis {
                None
            } else {
                Some(crate::construct::revolve(c, axis, angle)?)
            });
        }
        Ok(r)
    }

    fn to_rh(&self, p: DVec3) -> DVec2 {
        let (o, z) = (self.axis.origin(), self.axis.direction());
        DVec2::new((p - o).dot(self.ref_dir), (p - o).dot(z))
    }

    fn on_axis(&self, p: DVec3) -> bool {
        let (o, z) = (self.axis.origin(), self.axis.direction());
        let d = p - o;
        (d - z * d.dot(z)).length() <= self.tol
    }

    fn rotation(&self) -> glam::DQuat {
        glam::DQuat::from_axis_angle(self.axis.direction(), self.angle)
    }

    /// The vertices at the start of each curve, at angle 0 and at the end angle (one
    /// vertex on the axis or for a full turn).
    fn add_vertices(&mut self, model: &mut Model) -> Result<()> {
        let (o, rotation) = (self.axis.origin(), self.rotation());
        for c in &self.curves {
            let p = c.point(c.domain().0)?;
            let a = model.add_vertex(p)?;
            self.v0.push(a);
            self.v1.push(if self.full || self.on_axis(p) {
                a
            } else {
                model.add_vertex(o + rotation * (p - o))?
            });
        }
        Ok(())
    }

    /// The arcs the off-axis vertices sweep, each from a surface starting or ending there.
    fn add_arcs(&mut self, model: &mut Model) -> Result<()> {
        use crate::Direction::V;
        let n = self.curves.len();
        self.arcs = vec![None; n];
        for k in 0..n {
            let p = model.vertex(self.v0[k])?.point;
            if self.on_axis(p) {
                continue;
            }
            let arc = match (&self.surfaces[k], &self.surfaces[(k + n - 1) % n]) {
                (Some(s), _) => s.iso_curve(V, s.domain().1 .0)?,
                (None, Some(s)) => s.iso_curve(V, s.domain().1 .1)?,
                (None, None) => continue,
            };
            let cid = model.add_curve(CurveGeom::Nurbs(arc));
            self.arcs[k] = Some(model.add_edge(cid, (0.0, 1.0), self.v0[k], self.v1[k])?);
        }
        Ok(())
    }

    /// Curve `k`'s side face on its surface (its profile edges at both ends, the arcs or
    /// poles between), and its uses in the caps; a curve along the axis adds only a cap
    /// edge.
    fn add_side(
        &self,
        model: &mut Model,
        k: usize,
        start_cap: &mut Vec<Coedge>,
        end_cap: &mut Vec<Coedge>,
    ) -> Result<Option<FaceId>> {
        use crate::Direction::{U, V};
        let next = (k + 1) % self.curves.len();
        let c = &self.curves[k];
        let range = c.domain();
        let uv_cap = {
            let pts: Vec<DVec2> = c.control_points().iter().map(|p| self.to_rh(*p)).collect();
            NurbsCurve2::new(
                c.degree(),
                c.knots().as_slice().to_vec(),
                pts,
                c.is_rational().then(|| c.weights()),
            )?
        };
        let (v0, v1) = (&self.v0, &self.v1);
        let Some(s) = &self.surfaces[k] else {
            // along the axis: an edge of the caps only
            if !self.full {
                let cid = model.add_curve(CurveGeom::Nurbs(c.clone()));
                let e = model.add_edge(cid, range, v0[k], v0[next])?;
                start_cap.push(Coedge {
                    edge: e,
                    reversed: false,
                    pcurve: uv_cap.clone().into(),
                });
                end_cap.push(Coedge {
                    edge: e,
                    reversed: false,
                    pcurve: uv_cap.into(),
                });
            }
            return Ok(None);
        };
        let (a, b) = range;
        let first = {
            let cid = model.add_curve(CurveGeom::Nurbs(c.clone()));
            model.add_edge(cid, range, v0[k], v0[next])?
        };
        let last = if self.full {
            first
        } else {
            let cid = model.add_curve(CurveGeom::Nurbs(s.iso_curve(U, 1.0)?));
            model.add_edge(cid, range, v1[k], v1[next])?
        };
        // bottom (v = a) and top (v = b): the arcs, or a pole
        let side = |me: &mut Model, at: usize, v: f64| -> Result<EdgeId> {
            match self.arcs[at] {
                Some(e) => Ok(e),
                None => {
                    let cid = me.add_curve(CurveGeom::Nurbs(s.iso_curve(V, v)?));
                    me.add_edge(cid, (0.0, 1.0), v0[at], v0[at])
                }
            }
        };
        let bottom = side(model, k, a)?;
        let top = side(model, next, b)?;
        let coedges = vec![
            Coedge {
                edge: bottom,
                reversed: false,
                pcurve: Pcurve::segment(DVec2::new(0.0, a), DVec2::new(1.0, a), (0.0, 1.0))?,
            },
            Coedge {
                edge: last,
                reversed: false,
                pcurve: Pcurve::segment(DVec2::new(1.0, a), DVec2::new(1.0, b), range)?,
            },
            Coedge {
                edge: top,
                reversed: true,
                pcurve: Pcurve::segment(DVec2::new(0.0, b), DVec2::new(1.0, b), (0.0, 1.0))?,
            },
            Coedge {
                edge: first,
                reversed: true,
                pcurve: Pcurve::segment(DVec2::new(0.0, a), DVec2::new(0.0, b), range)?,
            },
        ];
        let sid = model.add_surface(SurfaceGeom::Nurbs(s.clone()));
        let l = model.add_loop(coedges)?;
        // counter-clockwise in (r, h): S_u x S_v points out of the material
        let face = model.add_face(sid, l, vec![], false)?;
        if !self.full {
            start_cap.push(Coedge {
                edge: first,
                reversed: false,
                pcurve: uv_cap.clone().into(),
            });
            end_cap.push(Coedge {
                edge: last,
                reversed: false,
                pcurve: uv_cap.into(),
            });
        }
        Ok(Some(face))
    }

    /// The planar caps of a partial turn: the start cap faces against the turn, the end
    /// cap with it.
    fn add_caps(
        &self,
        model: &mut Model,
        start_cap: Vec<Coedge>,
        end_cap: Vec<Coedge>,
    ) -> Result<[FaceId; 2]> {
        let (o, z) = (self.axis.origin(), self.axis.direction());
        let rotation = self.rotation();
        let start_frame = Frame::new(o, self.ref_dir.cross(z), self.ref_dir)?;
        let end_frame = Frame::new(o, rotation * start_frame.z(), rotation * self.ref_dir)?;
        let ss = model.add_surface(SurfaceGeom::Plane(Plane { frame: start_frame }));
        let es = model.add_surface(SurfaceGeom::Plane(Plane { frame: end_frame }));
        let sl = model.add_loop(start_cap)?;
        let el = model.add_loop(end_cap)?;
        Ok([
            model.add_face(ss, sl, vec![], false)?,
            model.add_face(es, el, vec![], true)?,
        ])
    }
}

/// Newell's normal of a closed curve's samples (its area vector; zero when it encloses
/// nothing) and the samples' centroid.
fn area_vector(c: &NurbsCurve3) -> Result<(DVec3, DVec3)> {
    let (a, b) = c.domain();
    let n = PROFILE_SAMPLES * 4;
    let pts: Vec<DVec3> = (0..n)
        .map(|k| c.point(crate::math::sample_param(a, b, k, n)))
        .collect::<Result<_>>()?;
    let mut area = DVec3::ZERO;
    let mut centre = DVec3::ZERO;
    for i in 0..n {
        area += pts[i].cross(pts[(i + 1) % n]);
        centre += pts[i];
    }
    Ok((area * 0.5, centre / n as f64))
}

/// The solid through closed section curves (each one closed curve; the first and
/// last planar, as they get planar caps): a lofted side face (degree `degree` across
/// the sections, at most 3) with a seam, and the two caps. Sections may run either
/// way round; they are turned to run counter-clockwise about the direction from the
/// first to the last. Outward normals.
///
/// ```
/// use knotwork::topology::{check, mass, sweeps};
/// use knotwork::geometry::{circle, Frame};
/// use knotwork::math::{DVec3, Tolerance};
/// use knotwork::topology::Model;
/// // a frustum: radius 2 at z = 0, radius 1 at z = 3
/// let s0 = circle(&Frame::new(DVec3::ZERO, DVec3::Z, DVec3::X)?, 2.0)?;
/// let s1 = circle(&Frame::new(DVec3::new(0.0, 0.0, 3.0), DVec3::Z, DVec3::X)?, 1.0)?;
/// let mut m = Model::new(Tolerance::new(1e-9)?);
/// let s = sweeps::add_lofted_solid(&mut m, &[s0, s1], 1)?;
/// let shell = m.solid(s)?.shells[0];
/// assert!(check::check_closed_shell(&m, shell)?.is_empty());
/// let exact = std::f64::consts::PI * 3.0 * (4.0 + 2.0 + 1.0) / 3.0;
/// assert!((mass::shell_volume(&m, shell)? - exact).abs() < 1e-9 * exact);
/// # Ok::<(), knotwork::Error>(())
/// ```
pub fn add_lofted_solid(
    model: &mut Model,
    sections: &[NurbsCurve3],
    degree: usize,
) -> Result<SolidId> {
    if sections.len() < 2 {
        return Err(Error::TooFewPoints {
            what: "a lofted solid's sections",
            min: 2,
            count: sections.len(),
        });
    }
    let tol = model.tolerance().get();
    for (i, c) in sections.iter().enumerate() {
        let (a, b) = c.domain();
        if (c.point(a)? - c.point(b)?).length() > tol {
            return Err(Error::IncompatibleSections {
                index: i,
                expected: "closed",
                found: "open",
            });
        }
    }
    let last = sections.len() - 1;
    let (a0, c0) = area_vector(&sections[0])?;
    let (a1, c1) = area_vector(&sections[last])?;
    let along = c1 - c0;
    let (n0, n1) = (
        a0.try_normalize().ok_or(Error::NoArea {
            what: "the first loft section",
        })?,
        a1.try_normalize().ok_or(Error::NoArea {
            what: "the last loft section",
        })?,
    );
    for (c, n, centre) in [(&sections[0], n0, c0), (&sections[last], n1, c1)] {
        if c.control_points()
            .iter()
            .any(|p| (*p - centre).dot(n).abs() > tol)
        {
            return Err(Error::NotPlanar {
                what: "a loft end section (for its cap)",
            });
        }
    }
    if along.dot(n0) == 0.0 {
        return Err(Error::Degenerate {
            what: "loft",
            why: "the first section's plane contains the direction to the last",
        });
    }
    let sections: Vec<NurbsCurve3> = if along.dot(n0) > 0.0 {
        sections.to_vec()
    } else {
        sections.iter().map(|c| c.reversed()).collect()
    };
    let d0 = n0 * along.dot(n0).signum();
    let d1 = n1 * along.dot(n1).signum();
    let surface = crate::construct::loft(&sections, degree, tol)?;
    // u along the sections (closed: a seam), v from the first to the last
    let (side, e) = faces::add_closed_patch(model, surface)?;
    let x0 = (sections[0].point(sections[0].domain().0)? - c0)
        .try_normalize()
        .unwrap_or(DVec3::X);
    let bottom = Frame::new(c0, -d0, x0)?;
    let top = Frame::new(c1, d1, x0)?;
    let b = primitives::add_cap(model, bottom, e[0], true)?;
    let t = primitives::add_cap(model, top, e[2], false)?;
    let shell = model.add_shell(vec![side, b, t])?;
    model.add_solid(vec![shell])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{circular_arc, line_segment};
    use crate::math::Tolerance;
    use crate::topology::{check, mass};

    /// A quarter disc of radius 2 (two lines and an arc) extruded straight up and
    /// obliquely: the lines' sides are planes, the arc's a B-spline, and the volume is
    /// the area times the height across the profile.
    #[test]
    fn straight_profile_curves_sweep_planes() {
        let o = DVec3::new(1.0, -1.0, 0.5);
        let (a, b) = (o + DVec3::new(2.0, 0.0, 0.0), o + DVec3::new(0.0, 2.0, 0.0));
        let quarter = std::f64::consts::FRAC_PI_2;
        let arc = circular_arc(
            &Frame::new(o, DVec3::Z, DVec3::X).unwrap(),
            2.0,
            0.0,
            quarter,
        )
        .unwrap();
        let profile = vec![
            line_segment(o, a).unwrap(),
            arc,
            line_segment(b, o).unwrap(),
        ];
        for d in [DVec3::new(0.0, 0.0, 3.0), DVec3::new(0.7, -0.4, 3.0)] {
            let mut m = Model::new(Tolerance::new(1e-9).unwrap());
            let s = add_extruded_solid(&mut m, std::slice::from_ref(&profile), d).unwrap();
            let shell = m.solid(s).unwrap().shells[0];
            assert!(check::check_closed_shell(&m, shell).unwrap().is_empty());
            let kinds: Vec<bool> = m
                .shell(shell)
                .unwrap()
                .faces
                .iter()
                .map(|&f| {
                    matches!(
                        m.surface(m.face(f).unwrap().surface).unwrap(),
                        SurfaceGeom::Plane(_)
                    )
                })
                .collect();
            // the caps, the two lines' sides; the arc's is not a plane
            assert_eq!(kinds, vec![true, true, true, false, true], "{d}");
            let want = std::f64::consts::PI * 3.0;
            let v = mass::shell_volume(&m, shell).unwrap();
            assert!((v - want).abs() <= 1e-12 * want, "{d}: {v}");
        }
    }
}
