//! Solids from profiles: a planar profile (an outer loop of 3D curves and hole loops, all
//! in one plane) extruded along a vector or revolved about an axis, and closed sections
//! lofted; side faces on the swept surfaces, planar caps trimmed by the loops.

use super::generatrix::{Generatrix, Meridian, Side, SideMap};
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
/// extrusion surface (a plane where the curve is straight, a cylinder where it is a
/// circular arc and `d` is square to the profile, so the side keeps its analytic type
/// and meets other analytic surfaces in closed form), a bottom cap on the profile's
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
    // whether d is square to the profile's plane (within the tolerance over its length)
    let across = (d - normal * d.dot(normal)).length() <= tol;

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
            let (p0, p1) = (
                model.vertex(bottom_v[k])?.point,
                model.vertex(bottom_v[next])?.point,
            );
            // a circular arc across the extrusion sweeps a cylinder, so its edges are
            // circles, parametrized by angle
            let arc = if across {
                crate::geometry::circular_arc_of(c, tol)?
            } else {
                None
            };
            let (bottom_curve, top_curve, range, cap_pcurve) = match &arc {
                Some((e, sweep)) => {
                    let f = e.frame();
                    let r = e.radii().0;
                    let top = Frame::new(f.origin() + d, f.z(), f.x())?;
                    let local = bottom_frame.local(f.origin()).truncate();
                    let phase = f
                        .x()
                        .dot(bottom_frame.y())
                        .atan2(f.x().dot(bottom_frame.x()));
                    let rate = f.z().dot(normal).signum();
                    (
                        CurveGeom::Ellipse(*e),
                        CurveGeom::Ellipse(crate::geometry::Ellipse::circle(top, r)?),
                        (0.0, *sweep),
                        Pcurve::circle(local, r, phase, rate, (0.0, *sweep))?,
                    )
                }
                None => (
                    CurveGeom::Nurbs(c.clone()),
                    CurveGeom::Nurbs(c.map_points(|p| p + d)?),
                    c.domain(),
                    in_plane(c, &bottom_frame)?.into(),
                ),
            };
            let cb = model.add_curve(bottom_curve);
            let eb = model.add_edge(cb, range, bottom_v[k], bottom_v[next])?;
            let ct = model.add_curve(top_curve);
            let et = model.add_edge(ct, range, top_v[k], top_v[next])?;
            let (a, b) = range;
            // the side's pcurves: along the bottom and top edges, then up the next
            // vertical and the curve's own; `flip` where they run clockwise in uv
            let line = |p: (f64, f64), q: (f64, f64), r: (f64, f64)| {
                Pcurve::segment(DVec2::new(p.0, p.1), DVec2::new(q.0, q.1), r)
            };
            let straight = crate::geometry::straight_direction(c, tol);
            let (surface, [bottom, top, up_next, up_here], flip) = match (&arc, straight) {
                // the cylinder about the arc's axis, u from its start about d, v up
                (Some((e, sweep)), _) => {
                    let f = e.frame();
                    let up = d / height;
                    let frame = Frame::new(f.origin(), up, f.x())?;
                    let cylinder = crate::geometry::Cylinder::new(frame, e.radii().0)?;
                    let u1 = f.z().dot(up).signum() * sweep;
                    let pcurves = [
                        line((0.0, 0.0), (u1, 0.0), range)?,
                        line((0.0, height), (u1, height), range)?,
                        line((u1, 0.0), (u1, height), (0.0, height))?,
                        line((0.0, 0.0), (0.0, height), (0.0, height))?,
                    ];
                    (SurfaceGeom::Cylinder(cylinder), pcurves, u1 < 0.0)
                }
                // a straight piece of the profile sweeps a plane: x along it, y toward d
                (None, Some(along)) => {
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
                    (SurfaceGeom::Plane(Plane { frame }), pcurves, false)
                }
                // the side: u the curve's parameter, v from the bottom (0) to the top (1)
                (None, None) => {
                    let pcurves = [
                        line((a, 0.0), (b, 0.0), range)?,
                        line((a, 1.0), (b, 1.0), range)?,
                        line((b, 0.0), (b, 1.0), (0.0, height))?,
                        line((a, 0.0), (a, 1.0), (0.0, height))?,
                    ];
                    (SurfaceGeom::Nurbs(extrude(c, d)?), pcurves, false)
                }
            };
            let mut side_loop = [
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
            if flip {
                // the outer loop must run counter-clockwise in uv
                side_loop.reverse();
                for c in &mut side_loop {
                    c.reversed = !c.reversed;
                }
            }
            let sid = model.add_surface(surface);
            let lid = model.add_loop(side_loop)?;
            // S_u x S_v = C' x d points out of the material when d is along the normal
            // (against it where the loop was turned)
            sides.push(model.add_face(sid, lid, vec![], !upward ^ flip)?);
            bottom_coedges.push(Coedge {
                edge: eb,
                reversed: false,
                pcurve: cap_pcurve.clone(),
            });
            top_coedges.push(Coedge {
                edge: et,
                reversed: false,
                pcurve: cap_pcurve,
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
///
/// When every profile curve is straight or a circular arc that sweeps a sphere or ring
/// torus, the sides are analytic and the arcs the vertices sweep are circles, all
/// parametrized by the angle of the turn. Otherwise every side is a NURBS surface of
/// revolution and the arcs its iso-curves on `[0, 1]`: an arc is shared by two sides,
/// so both must run along it with one parameter.
struct Revolution<'a> {
    axis: &'a crate::construct::Axis,
    angle: f64,
    full: bool,
    tol: f64,
    meridian: Meridian,
    /// The profile, counter-clockwise in (r, h).
    curves: Vec<NurbsCurve3>,
    /// Per curve, what it is (all [`Generatrix::Free`] or on the axis when not analytic).
    generatrices: Vec<Generatrix>,
    /// Per curve, the side it sweeps (`None`: the curve lies along the axis).
    sides: Vec<Option<Side>>,
    /// Whether every side is analytic.
    analytic: bool,
    /// The parameter range of the turn along an arc: the angle, or 1 on NURBS sides.
    turn: f64,
    /// Per curve, the vertex at its start at angle 0 and at the end angle.
    v0: Vec<VertexId>,
    v1: Vec<VertexId>,
    /// Per curve start off the axis, the arc its vertex sweeps (shared by neighbours).
    arcs: Vec<Option<EdgeId>>,
}

impl<'a> Revolution<'a> {
    /// Checks the profile (closed chain in one plane through the axis, off it) and
    /// orients it; recognises the curves and computes the sides. Adds nothing to a
    /// model.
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
        let meridian = Meridian {
            origin: o,
            z,
            x: ref_dir,
        };
        // make the profile counter-clockwise in (r, h)
        let mut area = 0.0;
        for c in profile {
            let (a, b) = c.domain();
            let n = PROFILE_SAMPLES;
            for k in 0..n {
                let p = meridian.rh(c.point(crate::math::sample_param(a, b, k, n))?);
                let q = meridian.rh(c.point(crate::math::sample_param(a, b, k + 1, n))?);
                area += p.x * q.y - q.x * p.y;
            }
        }
        let curves: Vec<NurbsCurve3> = if area > 0.0 {
            profile.to_vec()
        } else {
            profile.iter().rev().map(|c| c.reversed()).collect()
        };
        let on_axis = |p: DVec3| radial(p).length() <= tol;
        let mut generatrices = Vec::with_capacity(curves.len());
        for c in &curves {
            let along_axis = c.control_points().iter().all(|p| on_axis(*p));
            generatrices.push(Generatrix::recognise(c, &meridian, tol, along_axis)?);
        }
        let mut sides = Vec::with_capacity(curves.len());
        for g in &generatrices {
            sides.push(g.side(&meridian, tol)?);
        }
        let analytic = generatrices
            .iter()
            .zip(&sides)
            .all(|(g, s)| s.is_some() || matches!(g, Generatrix::Axis { .. }));
        if !analytic {
            for (k, c) in curves.iter().enumerate() {
                if !matches!(generatrices[k], Generatrix::Axis { .. }) {
                    generatrices[k] = Generatrix::Free;
                    sides[k] = Some(Side {
                        surface: SurfaceGeom::Nurbs(crate::construct::revolve(c, axis, angle)?),
                        range: c.domain(),
                        map: SideMap::Box { v0: 0.0, rate: 1.0 },
                    });
                }
            }
        }
        Ok(Revolution {
            axis,
            angle,
            full: angle >= TAU,
            tol,
            meridian,
            curves,
            generatrices,
            sides,
            analytic,
            turn: if analytic { angle } else { 1.0 },
            v0: Vec::new(),
            v1: Vec::new(),
            arcs: Vec::new(),
        })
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

    /// The arcs the off-axis vertices sweep: circles through the turn's angle on
    /// analytic sides, else iso-curves of a NURBS side starting or ending there.
    fn add_arcs(&mut self, model: &mut Model) -> Result<()> {
        use crate::Direction::V;
        let n = self.curves.len();
        self.arcs = vec![None; n];
        for k in 0..n {
            let p = model.vertex(self.v0[k])?.point;
            if self.on_axis(p) {
                continue;
            }
            let arc = if self.analytic {
                let rh = self.meridian.rh(p);
                let frame = Frame::new(
                    self.meridian.origin + self.meridian.z * rh.y,
                    self.meridian.z,
                    self.meridian.x,
                )?;
                CurveGeom::Ellipse(crate::geometry::Ellipse::circle(frame, rh.x)?)
            } else {
                let at = |s: &Option<Side>, end: bool| match s {
                    Some(Side {
                        surface: SurfaceGeom::Nurbs(s),
                        ..
                    }) => {
                        let (a, b) = s.domain().1;
                        Some(s.iso_curve(V, if end { b } else { a }))
                    }
                    _ => None,
                };
                match at(&self.sides[k], false).or_else(|| at(&self.sides[(k + n - 1) % n], true)) {
                    Some(arc) => CurveGeom::Nurbs(arc?),
                    None => continue,
                }
            };
            let cid = model.add_curve(arc);
            self.arcs[k] = Some(model.add_edge(cid, (0.0, self.turn), self.v0[k], self.v1[k])?);
        }
        Ok(())
    }

    /// Curve `k`'s edge at the start of the turn (`end` false) or at its end, and the
    /// edge's parameter range.
    fn profile_edge(&self, k: usize, end: bool) -> Result<(CurveGeom, (f64, f64))> {
        use crate::Direction::U;
        let c = &self.curves[k];
        let angle = if end { self.angle } else { 0.0 };
        if let Some(e) = self.generatrices[k].edge(&self.meridian, angle)? {
            return Ok(e);
        }
        Ok(match (&self.sides[k], end) {
            (
                Some(Side {
                    surface: SurfaceGeom::Nurbs(s),
                    ..
                }),
                true,
            ) => (CurveGeom::Nurbs(s.iso_curve(U, 1.0)?), c.domain()),
            _ => (CurveGeom::Nurbs(c.clone()), c.domain()),
        })
    }

    /// Curve `k`'s pcurve on a cap, in the half-plane's (r, h) coordinates.
    fn cap_pcurve(&self, k: usize) -> Result<Pcurve> {
        if let Some(p) = self.generatrices[k].cap_pcurve()? {
            return Ok(p);
        }
        let c = &self.curves[k];
        let pts: Vec<DVec2> = c
            .control_points()
            .iter()
            .map(|p| self.meridian.rh(*p))
            .collect();
        Ok(NurbsCurve2::new(
            c.degree(),
            c.knots().as_slice().to_vec(),
            pts,
            c.is_rational().then(|| c.weights()),
        )?
        .into())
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
        let next = (k + 1) % self.curves.len();
        let (v0, v1) = (&self.v0, &self.v1);
        let cap_pcurve = |e: EdgeId, cap: &mut Vec<Coedge>| -> Result<()> {
            cap.push(Coedge {
                edge: e,
                reversed: false,
                pcurve: self.cap_pcurve(k)?,
            });
            Ok(())
        };
        let Some(side) = &self.sides[k] else {
            // along the axis: an edge of the caps only
            if !self.full {
                let (curve, range) = self.profile_edge(k, false)?;
                let cid = model.add_curve(curve);
                let e = model.add_edge(cid, range, v0[k], v0[next])?;
                cap_pcurve(e, start_cap)?;
                cap_pcurve(e, end_cap)?;
            }
            return Ok(None);
        };
        let polar = matches!(side.map, SideMap::Polar { .. });
        let sid = model.add_surface(side.surface.clone());
        let reversed = !side.counter_clockwise();
        if polar && self.full {
            return self.add_full_disc(model, k, sid, reversed).map(Some);
        }
        let (a, b) = side.range;
        let edge = |me: &mut Model, end: bool, from: VertexId, to: VertexId| -> Result<EdgeId> {
            let (curve, range) = self.profile_edge(k, end)?;
            let cid = me.add_curve(curve);
            me.add_edge(cid, range, from, to)
        };
        let first = edge(model, false, v0[k], v0[next])?;
        let last = if self.full {
            first
        } else {
            edge(model, true, v1[k], v1[next])?
        };
        // bottom (t = a) and top (t = b): the arcs, or a pole (none on a plane)
        let across = |me: &mut Model, at: usize, t: f64| -> Result<Option<(EdgeId, Pcurve)>> {
            let Some(pcurve) = side.across(t, self.turn)? else {
                return Ok(None);
            };
            let e = match self.arcs[at] {
                Some(e) => e,
                None if polar => return Ok(None),
                None => {
                    let pole = pole_curve(side, &pcurve)?;
                    let cid = me.add_curve(pole);
                    me.add_edge(cid, (0.0, self.turn), v0[at], v0[at])?
                }
            };
            Ok(Some((e, pcurve)))
        };
        let bottom = across(model, k, a)?;
        let top = across(model, next, b)?;
        let mut coedges = Vec::with_capacity(4);
        if let Some((e, pcurve)) = bottom {
            coedges.push(Coedge {
                edge: e,
                reversed: false,
                pcurve,
            });
        }
        coedges.push(Coedge {
            edge: last,
            reversed: false,
            pcurve: side.along_profile(self.turn)?,
        });
        if let Some((e, pcurve)) = top {
            coedges.push(Coedge {
                edge: e,
                reversed: true,
                pcurve,
            });
        }
        coedges.push(Coedge {
            edge: first,
            reversed: true,
            pcurve: side.along_profile(0.0)?,
        });
        if reversed {
            // the loop runs clockwise in uv: the outer loop must not
            coedges.reverse();
            for c in &mut coedges {
                c.reversed = !c.reversed;
            }
        }
        let l = model.add_loop(coedges)?;
        let face = model.add_face(sid, l, vec![], reversed)?;
        if !self.full {
            cap_pcurve(first, start_cap)?;
            cap_pcurve(last, end_cap)?;
        }
        Ok(Some(face))
    }

    /// The full turn of a straight curve across the axis: a disc or an annulus on its
    /// plane, bounded by the circles its ends sweep.
    fn add_full_disc(
        &self,
        model: &mut Model,
        k: usize,
        surface: super::ids::SurfaceId,
        reversed: bool,
    ) -> Result<FaceId> {
        let next = (k + 1) % self.curves.len();
        let mut circles = Vec::with_capacity(2);
        for at in [k, next] {
            if let Some(e) = self.arcs[at] {
                let r = self.meridian.rh(model.vertex(self.v0[at])?.point).x;
                circles.push((r, e));
            }
        }
        circles.sort_by(|p, q| q.0.total_cmp(&p.0));
        let mut loops = Vec::with_capacity(2);
        for (i, &(r, e)) in circles.iter().enumerate() {
            let pcurve = Pcurve::circle(DVec2::ZERO, r, 0.0, 1.0, (0.0, self.turn))?;
            loops.push(model.add_loop(vec![Coedge {
                edge: e,
                // the outer circle runs with the turn (counter-clockwise), a hole against it
                reversed: i > 0,
                pcurve,
            }])?);
        }
        let outer = loops.remove(0);
        model.add_face(surface, outer, loops, reversed)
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
        let x = self.meridian.x;
        let start_frame = Frame::new(o, x.cross(z), x)?;
        let end_frame = Frame::new(o, rotation * start_frame.z(), rotation * x)?;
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

/// The curve of a pole: an iso-curve of a NURBS side, else the side along the pole's
/// pcurve (a point).
fn pole_curve(side: &Side, pcurve: &Pcurve) -> Result<CurveGeom> {
    use crate::Direction::V;
    Ok(match &side.surface {
        SurfaceGeom::Nurbs(s) => {
            let v = pcurve.point(0.0)?.y;
            CurveGeom::Nurbs(s.iso_curve(V, v)?)
        }
        other => CurveGeom::OnSurface(Box::new(crate::geometry::CurveOnSurface {
            surface: other.clone(),
            pcurve: pcurve.clone(),
        })),
    })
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
    fn straight_profile_curves_sweep_planes_and_arcs_cylinders() {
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
        let reversed: Vec<_> = profile.iter().rev().map(|c| c.reversed()).collect();
        // square to the profile the arc sweeps a cylinder; slanted, an elliptic one (a
        // B-spline); either way round the profile, up or down
        // square to the profile: two quarter discs, two 2 x 3 walls, a quarter round
        let square_area = Some(5.0 * std::f64::consts::PI + 12.0);
        for (d, arc_side, area) in [
            (DVec3::new(0.0, 0.0, 3.0), "cylinder", square_area),
            (DVec3::new(0.0, 0.0, -3.0), "cylinder", square_area),
            (DVec3::new(0.7, -0.4, 3.0), "nurbs", None),
        ] {
            for p in [&profile, &reversed] {
                let mut m = Model::new(Tolerance::new(1e-9).unwrap());
                let s = add_extruded_solid(&mut m, std::slice::from_ref(p), d).unwrap();
                let shell = m.solid(s).unwrap().shells[0];
                assert!(check::check_closed_shell(&m, shell).unwrap().is_empty());
                let mut kinds: Vec<&str> = m
                    .shell(shell)
                    .unwrap()
                    .faces
                    .iter()
                    .map(|&f| match m.surface(m.face(f).unwrap().surface).unwrap() {
                        SurfaceGeom::Plane(_) => "plane",
                        SurfaceGeom::Cylinder(_) => "cylinder",
                        SurfaceGeom::Nurbs(_) => "nurbs",
                        _ => "other",
                    })
                    .collect();
                kinds.sort();
                // the caps and the two lines' sides are planes
                let mut want_kinds = vec!["plane"; 4];
                want_kinds.push(arc_side);
                want_kinds.sort();
                assert_eq!(kinds, want_kinds, "{d}");
                let want = std::f64::consts::PI * 3.0;
                let v = mass::shell_volume(&m, shell).unwrap();
                assert!((v - want).abs() <= 1e-12 * want, "{d}: {v}");
                if let Some(want) = area {
                    let a = mass::shell_area(&m, shell).unwrap();
                    assert!((a - want).abs() <= 1e-12 * want, "{d}: {a}");
                }
            }
        }
    }
}
