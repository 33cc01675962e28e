//! Primitive solids built from scratch: the box, and the cylinder, cone, sphere and torus
//! on their analytic surfaces with exact circle edges and planar caps.

use super::ids::{EdgeId, SolidId, VertexId};
use super::model::{Coedge, Model};
use crate::geometry::{CurveGeom, Pcurve, SurfaceGeom};
use crate::geometry::{Frame, Line, Plane};
use crate::math::{DVec2, DVec3};
use crate::nurbs::NurbsCurve2;
use crate::topology::faces;
use crate::{Error, Result};
use std::collections::BTreeMap;

/// The box with opposite corners `a` and `b` (edges parallel to the axes): 8
/// vertices, 12 line edges each shared by two faces, 6 planar faces with outward
/// normals, one closed shell.
pub fn add_box(model: &mut Model, a: DVec3, b: DVec3) -> Result<SolidId> {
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
        vs.push(model.add_vertex(corner(i))?);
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
        let sid = model.add_surface(SurfaceGeom::Plane(Plane { frame }));
        let mut coedges = Vec::with_capacity(4);
        for k in 0..4 {
            let (i, j) = (cyc[k], cyc[(k + 1) % 4]);
            let key = (i.min(j), i.max(j));
            let edge = match edges.get(&key) {
                Some(&e) => e,
                None => {
                    let e = line_edge(model, vs[key.0], vs[key.1])?;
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
        let l = model.add_loop(coedges)?;
        face_ids.push(model.add_face(sid, l, vec![], false)?);
    }
    let shell = model.add_shell(face_ids)?;
    model.add_solid(vec![shell])
}

/// A straight edge between two vertices, parametrized by length.
fn line_edge(model: &mut Model, a: VertexId, b: VertexId) -> Result<EdgeId> {
    let (p, q) = (model.vertex(a)?.point, model.vertex(b)?.point);
    let line = Line::new(p, q - p)?;
    let c = model.add_curve(CurveGeom::Line(line));
    model.add_edge(c, (0.0, (q - p).length()), a, b)
}

/// A planar face bounded by one closed edge (a cap), on the plane through `frame`;
/// `reversed` runs the edge backwards (so the cap's loop is counter-clockwise about
/// the frame's normal).
pub(crate) fn add_cap(
    model: &mut Model,
    frame: Frame,
    edge: EdgeId,
    reversed: bool,
) -> Result<super::ids::FaceId> {
    let e = model.edge(edge)?.clone();
    let CurveGeom::Nurbs(c) = model.curve(e.curve)?.clone() else {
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
    let sid = model.add_surface(SurfaceGeom::Plane(Plane { frame }));
    let l = model.add_loop(vec![Coedge {
        edge,
        reversed,
        pcurve: pcurve.into(),
    }])?;
    model.add_face(sid, l, vec![], false)
}

/// A planar cap on the circle edge `edge` (an iso-curve of a surface of revolution
/// about `frame`'s z axis at height `height`, parametrized by angle from the frame's x
/// axis): the cap's pcurve is the angle-parametrized circle; `bottom` caps face down
/// the axis.
fn add_circle_cap(
    model: &mut Model,
    frame: Frame,
    height: f64,
    radius: f64,
    edge: EdgeId,
    bottom: bool,
) -> Result<super::ids::FaceId> {
    let centre = frame.origin() + frame.z() * height;
    let normal = if bottom { -frame.z() } else { frame.z() };
    let cap = Frame::new(centre, normal, frame.x())?;
    let range = model.edge(edge)?.range;
    // seen from below, the angle runs clockwise
    let rate = if bottom { -1.0 } else { 1.0 };
    let pcurve = crate::geometry::Pcurve::circle(DVec2::ZERO, radius, 0.0, rate, range)?;
    let sid = model.add_surface(SurfaceGeom::Plane(Plane { frame: cap }));
    let l = model.add_loop(vec![Coedge {
        edge,
        reversed: bottom,
        pcurve,
    }])?;
    model.add_face(sid, l, vec![], false)
}

/// The closed cylinder of `radius` and `height` on the z axis of `frame` (from its
/// origin up): a lateral face on the analytic cylinder with a seam, and two planar
/// caps trimmed by angle-parametrized circles.
pub fn add_cylinder(model: &mut Model, frame: Frame, radius: f64, height: f64) -> Result<SolidId> {
    use crate::geometry::Cylinder;
    if !(height.is_finite() && height > 0.0) {
        return Err(Error::Degenerate {
            what: "cylinder",
            why: "the height must be positive and finite",
        });
    }
    let lateral = SurfaceGeom::Cylinder(Cylinder::new(frame, radius)?);
    let (side, e) = faces::add_closed_box_face(
        model,
        lateral,
        ((0.0, std::f64::consts::TAU), (0.0, height)),
    )?;
    let b = add_circle_cap(model, frame, 0.0, radius, e[0], true)?;
    let t = add_circle_cap(model, frame, height, radius, e[2], false)?;
    let shell = model.add_shell(vec![side, b, t])?;
    model.add_solid(vec![shell])
}

/// The closed cone of base `radius` and `height` on the z axis of `frame` (base at its
/// origin, apex above): a lateral face on the analytic cone with a seam and a pole at
/// the apex, and a planar base.
pub fn add_cone(model: &mut Model, frame: Frame, radius: f64, height: f64) -> Result<SolidId> {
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
        faces::add_closed_box_face(model, lateral, ((0.0, std::f64::consts::TAU), (0.0, slant)))?;
    let b = add_circle_cap(model, frame, 0.0, radius, e[0], true)?;
    let shell = model.add_shell(vec![side, b])?;
    model.add_solid(vec![shell])
}

/// The closed frustum of a cone on the z axis of `frame`: `base` radius at its origin,
/// `top` radius at `height` above (OCCT's MakeCone with two radii): a lateral face on
/// the analytic cone with a seam, and two planar caps. A top radius of 0 is the cone
/// of [`add_cone`], equal radii the cylinder of [`add_cylinder`].
pub fn add_frustum(
    model: &mut Model,
    frame: Frame,
    base: f64,
    top: f64,
    height: f64,
) -> Result<SolidId> {
    use crate::geometry::Cone;
    let finite = [base, top, height].iter().all(|x| x.is_finite());
    if !(finite && height > 0.0 && base > 0.0 && top >= 0.0) {
        return Err(Error::Degenerate {
            what: "frustum",
            why: "the height and base radius must be positive and finite, the top radius not negative",
        });
    }
    if top == 0.0 {
        return add_cone(model, frame, base, height);
    }
    if top == base {
        return add_cylinder(model, frame, base, height);
    }
    let semi = ((top - base) / height).atan();
    let slant = (top - base).hypot(height);
    let lateral = SurfaceGeom::Cone(Cone::new(frame, base, semi)?);
    let (side, e) =
        faces::add_closed_box_face(model, lateral, ((0.0, std::f64::consts::TAU), (0.0, slant)))?;
    let b = add_circle_cap(model, frame, 0.0, base, e[0], true)?;
    let t = add_circle_cap(model, frame, height, top, e[2], false)?;
    let shell = model.add_shell(vec![side, b, t])?;
    model.add_solid(vec![shell])
}

/// The sphere of `radius` about `frame`'s origin: one face on the analytic sphere,
/// with a seam and two poles.
pub fn add_sphere(model: &mut Model, frame: Frame, radius: f64) -> Result<SolidId> {
    use crate::geometry::Sphere;
    let h = std::f64::consts::FRAC_PI_2;
    let s = SurfaceGeom::Sphere(Sphere::new(frame, radius)?);
    let (f, _) = faces::add_closed_box_face(model, s, ((0.0, std::f64::consts::TAU), (-h, h)))?;
    let shell = model.add_shell(vec![f])?;
    model.add_solid(vec![shell])
}

/// The torus about `frame`'s z axis: one face on the analytic torus, with two seams.
pub fn add_torus(model: &mut Model, frame: Frame, major: f64, minor: f64) -> Result<SolidId> {
    use crate::geometry::Torus;
    let t = std::f64::consts::TAU;
    let s = SurfaceGeom::Torus(Torus::new(frame, major, minor)?);
    let (f, _) = faces::add_closed_box_face(model, s, ((0.0, t), (0.0, t)))?;
    let shell = model.add_shell(vec![f])?;
    model.add_solid(vec![shell])
}
