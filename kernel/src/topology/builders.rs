//! Solids built from scratch: boxes (more primitives come with the B-rep issue's next
//! steps).

use super::geom::{CurveGeom, SurfaceGeom};
use super::ids::{EdgeId, SolidId, VertexId};
use super::model::{Coedge, Model};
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
            let uv = |p: DVec3| DVec2::new((p - p0).dot(frame.x()), (p - p0).dot(frame.y()));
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
                let pcurve =
                    NurbsCurve2::new(1, vec![0.0, 0.0, len, len], vec![uv(s), uv(t)], None)?;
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
