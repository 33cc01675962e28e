//! Solids built from scratch: boxes (more primitives come with the B-rep issue's next
//! steps).

use super::ids::{EdgeId, SolidId, VertexId};
use super::model::{Coedge, Model};
use crate::geometry::{CurveGeom, Pcurve, SurfaceGeom};
use crate::geometry::{Frame, Line, Plane};
use crate::math::{DVec2, DVec3};
use crate::nurbs::NurbsCurve2;
use crate::{Error, Result};
use std::collections::BTreeMap;

impl Model {
    /// The box with opposite corners `a` and `b` (edges parallel to the axes): 8
    /// vertices, 12 line edges each shared by two faces, 6 planar faces with outward
    /// normals, one closed shell.
    pub fn add_box(&mut self, a: DVec3, b: DVec3) -> Result<SolidId> {
        let (lo, hi) = (a.min(b), a.max(b));
        let d = hi - lo;
        if !(d.x > 0.0 && d.y > 0.0 && d.z > 0.0 && d.is_finite()) {
            return Err(Error::Degenerate {
                what: "box",
                why: "its sides must have positive finite length",
            });
        }
        let corner = |i: usize| {
            DVec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        };
        let mut vs = Vec::with_capacity(8);
        for i in 0..8 {
            vs.push(self.add_vertex(corner(i))?);
        }
        let mut edges: BTreeMap<(usize, usize), EdgeId> = BTreeMap::new();
        // faces as corner cycles, counter-clockwise seen from outside
        let faces: [[usize; 4]; 6] = [
            [0, 2, 3, 1], // z = lo, normal -z
            [4, 5, 7, 6], // z = hi, normal +z
            [0, 1, 5, 4], // y = lo, normal -y
            [2, 6, 7, 3], // y = hi, normal +y
            [0, 4, 6, 2], // x = lo, normal -x
            [1, 3, 7, 5], // x = hi, normal +x
        ];
        let mut face_ids = Vec::with_capacity(6);
        for cyc in faces {
            let (p0, p1, p3) = (corner(cyc[0]), corner(cyc[1]), corner(cyc[3]));
            let (ea, eb) = (p1 - p0, p3 - p0);
            let frame = Frame::new(p0, ea.cross(eb), ea)?;
            let uv = |p: DVec3| frame.local(p).truncate();
            let sid = self.add_surface(SurfaceGeom::Plane(Plane { frame }));
            let mut coedges = Vec::with_capacity(4);
            for k in 0..4 {
                let (i, j) = (cyc[k], cyc[(k + 1) % 4]);
                let key = (i.min(j), i.max(j));
                let edge = match edges.get(&key) {
                    Some(&e) => e,
                    None => {
                        let e = self.line_edge(vs[key.0], vs[key.1])?;
                        edges.insert(key, e);
                        e
                    }
                };
                let reversed = i > j;
                let (s, t) = (corner(key.0), corner(key.1));
                let len = (t - s).length();
                let pcurve = Pcurve::segment(uv(s), uv(t), (0.0, len))?;
                coedges.push(Coedge {
                    edge,
                    reversed,
                    pcurve,
                });
            }
            let l = self.add_loop(coedges)?;
            face_ids.push(self.add_face(sid, l, vec![], false)?);
        }
        let shell = self.add_shell(face_ids)?;
        self.add_solid(vec![shell])
    }

    /// A straight edge between two vertices, parametrized by length.
    fn line_edge(&mut self, a: VertexId, b: VertexId) -> Result<EdgeId> {
        let (p, q) = (self.vertex(a)?.point, self.vertex(b)?.point);
        let line = Line::new(p, q - p)?;
        let c = self.add_curve(CurveGeom::Line(line));
        self.add_edge(c, (0.0, (q - p).length()), a, b)
    }
}

/// How far two boundary curves may be apart and still be one seam, relative to size.
const SEAM_TOLERANCE: f64 = 1e-12;

fn same_curve(a: &CurveGeom, b: &CurveGeom, range: (f64, f64), size: f64) -> bool {
    let (s, e) = range;
    (0..=16).all(|k| {
        let t = crate::math::sample_param(s, e, k, 16);
        match (a.point(t), b.point(t)) {
            (Ok(p), Ok(q)) => (p - q).length() <= SEAM_TOLERANCE * size.max(1.0),
            _ => false,
        }
    })
}

impl Model {
    /// A face on the whole domain of a NURBS surface whose opposite boundaries may
    /// coincide (seams: one edge used twice by the face, with two pcurves) and whose
    /// boundaries may collapse to points (poles: degenerate edges). Returns the face and
    /// the edges of its four sides (bottom, right, top, left; a seam's two sides share).
    pub fn add_closed_patch(
        &mut self,
        s: crate::nurbs::NurbsSurface3,
    ) -> Result<(super::ids::FaceId, [EdgeId; 4])> {
        use crate::Direction::{U, V};
        let ((u0, u1), (v0, v1)) = s.domain();
        let size = s.size();
        let sides = [
            CurveGeom::Nurbs(s.iso_curve(V, v0)?), // bottom, along u
            CurveGeom::Nurbs(s.iso_curve(U, u1)?), // right, along v
            CurveGeom::Nurbs(s.iso_curve(V, v1)?), // top, along u
            CurveGeom::Nurbs(s.iso_curve(U, u0)?), // left, along v
        ];
        let surface = SurfaceGeom::Nurbs(s);
        let (coedges, eids) = self.add_closed_loop(&surface, ((u0, u1), (v0, v1)), sides, size)?;
        let l = self.add_loop(coedges)?;
        let sid = self.add_surface(surface);
        Ok((self.add_face(sid, l, vec![], false)?, eids))
    }

    /// [`Model::add_closed_patch`] for any surface over the parameter box `domain`: the
    /// sides' 3D curves are the surface along them ([`CurveGeom::OnSurface`]), exact for
    /// analytic surfaces too.
    pub fn add_closed_box_face(
        &mut self,
        surface: SurfaceGeom,
        domain: ((f64, f64), (f64, f64)),
    ) -> Result<(super::ids::FaceId, [EdgeId; 4])> {
        let (coedges, eids) = self.add_box_boundary(&surface, domain)?;
        let l = self.add_loop(coedges)?;
        let sid = self.add_surface(surface);
        Ok((self.add_face(sid, l, vec![], false)?, eids))
    }

    /// The vertices and edges round the parameter box `domain` of `surface` (its natural
    /// boundary where the box is a period or reaches the poles), and the coedges of the
    /// counter-clockwise loop they make: the sides' 3D curves are the surface along them,
    /// a seam one edge used twice, a pole a degenerate edge. Returns the coedges and the
    /// sides' edges (bottom, right, top, left).
    pub fn add_box_boundary(
        &mut self,
        surface: &SurfaceGeom,
        domain: ((f64, f64), (f64, f64)),
    ) -> Result<(Vec<Coedge>, [EdgeId; 4])> {
        let ((u0, u1), (v0, v1)) = domain;
        if !(u0 < u1
            && v0 < v1
            && u1.is_finite()
            && v1.is_finite()
            && u0.is_finite()
            && v0.is_finite())
        {
            return Err(Error::Degenerate {
                what: "face parameter box",
                why: "its ranges must be finite and increasing",
            });
        }
        let on = |a: (f64, f64), b: (f64, f64), r: (f64, f64)| -> Result<CurveGeom> {
            Ok(CurveGeom::OnSurface(Box::new(
                crate::geometry::CurveOnSurface {
                    surface: surface.clone(),
                    pcurve: Pcurve::segment(DVec2::new(a.0, a.1), DVec2::new(b.0, b.1), r)?,
                },
            )))
        };
        let sides = [
            on((u0, v0), (u1, v0), (u0, u1))?,
            on((u1, v0), (u1, v1), (v0, v1))?,
            on((u0, v1), (u1, v1), (u0, u1))?,
            on((u0, v0), (u0, v1), (v0, v1))?,
        ];
        let mut size: f64 = 0.0;
        for k in 0..=4 {
            for l in 0..=4 {
                let (u, v) = (
                    u0 + (u1 - u0) * k as f64 / 4.0,
                    v0 + (v1 - v0) * l as f64 / 4.0,
                );
                size = size.max(surface.point(u, v)?.length());
            }
        }
        self.add_closed_loop(surface, domain, sides, size)
    }

    fn add_closed_loop(
        &mut self,
        surface: &SurfaceGeom,
        ((u0, u1), (v0, v1)): ((f64, f64), (f64, f64)),
        sides: [CurveGeom; 4],
        size: f64,
    ) -> Result<(Vec<Coedge>, [EdgeId; 4])> {
        let ranges = [(u0, u1), (v0, v1), (u0, u1), (v0, v1)];
        let seam_u = same_curve(&sides[1], &sides[3], ranges[1], size);
        let seam_v = same_curve(&sides[0], &sides[2], ranges[0], size);
        // corner vertices, merged where seams or poles make corners coincide
        let corners = [(u0, v0), (u1, v0), (u1, v1), (u0, v1)];
        let mut vids: Vec<VertexId> = Vec::with_capacity(4);
        for (k, &(u, v)) in corners.iter().enumerate() {
            let p = surface.point(u, v)?;
            let found = vids
                .iter()
                .take(k)
                .find(|&&id| {
                    self.vertex(id)
                        .map(|x| (x.point - p).length() <= self.tolerance().get())
                        .unwrap_or(false)
                })
                .copied();
            vids.push(match found {
                Some(id) => id,
                None => self.add_vertex(p)?,
            });
        }
        // each side's edge runs with its curve's parameter: bottom and top left to right,
        // right and left bottom to top
        let ends = [(0, 1), (1, 2), (3, 2), (0, 3)];
        let mut eids = [EdgeId(0); 4];
        let [c0, c1, c2, c3] = sides;
        for (k, c) in [c0, c1, c2, c3].into_iter().enumerate() {
            if (k == 3 && seam_u) || (k == 2 && seam_v) {
                eids[k] = eids[k - 2];
                continue;
            }
            let c = self.add_curve(c);
            eids[k] = self.add_edge(c, ranges[k], vids[ends[k].0], vids[ends[k].1])?;
        }
        let line = |a: (f64, f64), b: (f64, f64), r: (f64, f64)| {
            Pcurve::segment(DVec2::new(a.0, a.1), DVec2::new(b.0, b.1), r)
        };
        let coedges = vec![
            Coedge {
                edge: eids[0],
                reversed: false,
                pcurve: line((u0, v0), (u1, v0), ranges[0])?,
            },
            Coedge {
                edge: eids[1],
                reversed: false,
                pcurve: line((u1, v0), (u1, v1), ranges[1])?,
            },
            Coedge {
                edge: eids[2],
                reversed: true,
                pcurve: line((u0, v1), (u1, v1), ranges[2])?,
            },
            Coedge {
                edge: eids[3],
                reversed: true,
                pcurve: line((u0, v0), (u0, v1), ranges[3])?,
            },
        ];
        Ok((coedges, eids))
    }

    /// A planar face bounded by one closed edge (a cap), on the plane through `frame`;
    /// `reversed` runs the edge backwards (so the cap's loop is counter-clockwise about
    /// the frame's normal).
    pub(crate) fn add_cap(
        &mut self,
        frame: Frame,
        edge: EdgeId,
        reversed: bool,
    ) -> Result<super::ids::FaceId> {
        let e = self.edge(edge)?.clone();
        let CurveGeom::Nurbs(c) = self.curve(e.curve)?.clone() else {
            return Err(Error::Unsupported {
                what: "a cap on a non-NURBS edge",
                why: "caps map the edge's control points into the plane",
            });
        };
        let uv: Vec<DVec2> = c
            .control_points()
            .iter()
            .map(|p| frame.local(*p).truncate())
            .collect();
        let pcurve = NurbsCurve2::new(
            c.degree(),
            c.knots().as_slice().to_vec(),
            uv,
            Some(c.weights()),
        )?;
        let sid = self.add_surface(SurfaceGeom::Plane(Plane { frame }));
        let l = self.add_loop(vec![Coedge {
            edge,
            reversed,
            pcurve: pcurve.into(),
        }])?;
        self.add_face(sid, l, vec![], false)
    }

    /// A planar cap on the circle edge `edge` (an iso-curve of a surface of revolution
    /// about `frame`'s z axis at height `height`, parametrized by angle from the frame's x
    /// axis): the cap's pcurve is the angle-parametrized circle; `bottom` caps face down
    /// the axis.
    fn add_circle_cap(
        &mut self,
        frame: Frame,
        height: f64,
        radius: f64,
        edge: EdgeId,
        bottom: bool,
    ) -> Result<super::ids::FaceId> {
        let centre = frame.origin() + frame.z() * height;
        let normal = if bottom { -frame.z() } else { frame.z() };
        let cap = Frame::new(centre, normal, frame.x())?;
        let range = self.edge(edge)?.range;
        // seen from below, the angle runs clockwise
        let rate = if bottom { -1.0 } else { 1.0 };
        let pcurve = crate::geometry::Pcurve::circle(DVec2::ZERO, radius, 0.0, rate, range)?;
        let sid = self.add_surface(SurfaceGeom::Plane(Plane { frame: cap }));
        let l = self.add_loop(vec![Coedge {
            edge,
            reversed: bottom,
            pcurve,
        }])?;
        self.add_face(sid, l, vec![], false)
    }

    /// The closed cylinder of `radius` and `height` on the z axis of `frame` (from its
    /// origin up): a lateral face on the analytic cylinder with a seam, and two planar
    /// caps trimmed by angle-parametrized circles.
    pub fn add_cylinder(&mut self, frame: Frame, radius: f64, height: f64) -> Result<SolidId> {
        use crate::geometry::Cylinder;
        if !(height.is_finite() && height > 0.0) {
            return Err(Error::Degenerate {
                what: "cylinder",
                why: "the height must be positive and finite",
            });
        }
        let lateral = SurfaceGeom::Cylinder(Cylinder::new(frame, radius)?);
        let (side, e) =
            self.add_closed_box_face(lateral, ((0.0, std::f64::consts::TAU), (0.0, height)))?;
        let b = self.add_circle_cap(frame, 0.0, radius, e[0], true)?;
        let t = self.add_circle_cap(frame, height, radius, e[2], false)?;
        let shell = self.add_shell(vec![side, b, t])?;
        self.add_solid(vec![shell])
    }

    /// The closed cone of base `radius` and `height` on the z axis of `frame` (base at its
    /// origin, apex above): a lateral face on the analytic cone with a seam and a pole at
    /// the apex, and a planar base.
    pub fn add_cone(&mut self, frame: Frame, radius: f64, height: f64) -> Result<SolidId> {
        use crate::geometry::Cone;
        if !(height.is_finite() && height > 0.0 && radius.is_finite() && radius > 0.0) {
            return Err(Error::Degenerate {
                what: "cone",
                why: "the radius and height must be positive and finite",
            });
        }
        let semi = -(radius / height).atan();
        let slant = radius.hypot(height);
        let lateral = SurfaceGeom::Cone(Cone::new(frame, radius, semi)?);
        let (side, e) =
            self.add_closed_box_face(lateral, ((0.0, std::f64::consts::TAU), (0.0, slant)))?;
        let b = self.add_circle_cap(frame, 0.0, radius, e[0], true)?;
        let shell = self.add_shell(vec![side, b])?;
        self.add_solid(vec![shell])
    }

    /// The sphere of `radius` about `frame`'s origin: one face on the analytic sphere,
    /// with a seam and two poles.
    pub fn add_sphere(&mut self, frame: Frame, radius: f64) -> Result<SolidId> {
        use crate::geometry::Sphere;
        let h = std::f64::consts::FRAC_PI_2;
        let s = SurfaceGeom::Sphere(Sphere::new(frame, radius)?);
        let (f, _) = self.add_closed_box_face(s, ((0.0, std::f64::consts::TAU), (-h, h)))?;
        let shell = self.add_shell(vec![f])?;
        self.add_solid(vec![shell])
    }

    /// The torus about `frame`'s z axis: one face on the analytic torus, with two seams.
    pub fn add_torus(&mut self, frame: Frame, major: f64, minor: f64) -> Result<SolidId> {
        use crate::geometry::Torus;
        let t = std::f64::consts::TAU;
        let s = SurfaceGeom::Torus(Torus::new(frame, major, minor)?);
        let (f, _) = self.add_closed_box_face(s, ((0.0, t), (0.0, t)))?;
        let shell = self.add_shell(vec![f])?;
        self.add_solid(vec![shell])
    }
}
