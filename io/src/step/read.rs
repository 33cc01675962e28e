//! STEP B-rep to kernel model: units and uncertainty, vertices, edges (with their
//! parameter ranges found by projecting the vertices onto the curves), loops, faces,
//! shells and solids. Pcurves are computed exactly from the 3D curves where the surface
//! is a plane or a cylinder (OCCT writes a plane's circle pcurves as rational B-splines
//! in another parametrization, so the file's are not used there); other surfaces are
//! reported as unsupported for now, by name.

use super::geometry::{StepCurve, StepGeometry};
use super::part21::{parse, Exchange, Instance, Param};
use crate::json::Units;
use crate::IoError;
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::topology::{
    Coedge, CurveGeom, EdgeId, FaceId, LoopId, Model, Pcurve, ShellId, SolidId, SurfaceGeom,
    VertexId,
};
use std::collections::{BTreeMap, HashMap};
use std::f64::consts::TAU;

/// The model tolerance when a file states no uncertainty.
pub const DEFAULT_UNCERTAINTY: f64 = 1e-7;

/// What a STEP file held.
#[derive(Debug)]
pub struct StepModel {
    pub model: Model,
    pub units: Units,
    pub solids: Vec<SolidId>,
    /// Shells not inside a solid (`SHELL_BASED_SURFACE_MODEL`, open shells).
    pub shells: Vec<ShellId>,
    /// Entity types the reader skipped, with their counts (never silently dropped).
    pub unsupported: BTreeMap<String, usize>,
}

/// Entity types the reader uses or knows to carry nothing for the B-rep.
const KNOWN: &[&str] = &[
    "CARTESIAN_POINT",
    "DIRECTION",
    "VECTOR",
    "AXIS1_PLACEMENT",
    "AXIS2_PLACEMENT_2D",
    "AXIS2_PLACEMENT_3D",
    "LINE",
    "CIRCLE",
    "ELLIPSE",
    "B_SPLINE_CURVE_WITH_KNOTS",
    "BEZIER_CURVE",
    "UNIFORM_CURVE",
    "QUASI_UNIFORM_CURVE",
    "TRIMMED_CURVE",
    "PLANE",
    "CYLINDRICAL_SURFACE",
    "CONICAL_SURFACE",
    "SPHERICAL_SURFACE",
    "TOROIDAL_SURFACE",
    "B_SPLINE_SURFACE_WITH_KNOTS",
    "VERTEX_POINT",
    "EDGE_CURVE",
    "ORIENTED_EDGE",
    "EDGE_LOOP",
    "VERTEX_LOOP",
    "FACE_BOUND",
    "FACE_OUTER_BOUND",
    "ADVANCED_FACE",
    "FACE_SURFACE",
    "SURFACE_CURVE",
    "SEAM_CURVE",
    "PCURVE",
    "DEFINITIONAL_REPRESENTATION",
    "CLOSED_SHELL",
    "OPEN_SHELL",
    "ORIENTED_CLOSED_SHELL",
    "MANIFOLD_SOLID_BREP",
    "BREP_WITH_VOIDS",
    "SHELL_BASED_SURFACE_MODEL",
    "ADVANCED_BREP_SHAPE_REPRESENTATION",
    "MANIFOLD_SURFACE_SHAPE_REPRESENTATION",
    "SHAPE_REPRESENTATION",
    "SHAPE_DEFINITION_REPRESENTATION",
    "SHAPE_REPRESENTATION_RELATIONSHIP",
    "PRODUCT_DEFINITION_SHAPE",
    "PRODUCT_DEFINITION",
    "PRODUCT_DEFINITION_FORMATION",
    "PRODUCT_DEFINITION_FORMATION_WITH_SPECIFIED_SOURCE",
    "PRODUCT_DEFINITION_CONTEXT",
    "PRODUCT",
    "PRODUCT_CONTEXT",
    "PRODUCT_RELATED_PRODUCT_CATEGORY",
    "PRODUCT_CATEGORY",
    "APPLICATION_CONTEXT",
    "APPLICATION_PROTOCOL_DEFINITION",
    "MECHANICAL_CONTEXT",
    "DESIGN_CONTEXT",
    "UNCERTAINTY_MEASURE_WITH_UNIT",
    "DIMENSIONAL_EXPONENTS",
    "CONVERSION_BASED_UNIT",
    "LENGTH_MEASURE_WITH_UNIT",
    "PLANE_ANGLE_MEASURE_WITH_UNIT",
    // parts of complex instances
    "BOUNDED_CURVE",
    "B_SPLINE_CURVE",
    "CURVE",
    "GEOMETRIC_REPRESENTATION_ITEM",
    "RATIONAL_B_SPLINE_CURVE",
    "REPRESENTATION_ITEM",
    "BOUNDED_SURFACE",
    "B_SPLINE_SURFACE",
    "RATIONAL_B_SPLINE_SURFACE",
    "SURFACE",
    "GEOMETRIC_REPRESENTATION_CONTEXT",
    "GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT",
    "GLOBAL_UNIT_ASSIGNED_CONTEXT",
    "REPRESENTATION_CONTEXT",
    "PARAMETRIC_REPRESENTATION_CONTEXT",
    "LENGTH_UNIT",
    "NAMED_UNIT",
    "SI_UNIT",
    "PLANE_ANGLE_UNIT",
    "SOLID_ANGLE_UNIT",
];

/// Reads a STEP file's text into a model.
pub fn read_step(path: &str, text: &str) -> Result<StepModel, IoError> {
    let x = parse(path, text)?;
    Reader::new(&x, path)?.read()
}

struct Reader<'a> {
    g: StepGeometry<'a>,
    x: &'a Exchange,
    model: Model,
    units: Units,
    vertices: HashMap<u64, VertexId>,
    /// Per EDGE_CURVE: the kernel edge, its curve's parameter scale, whether the stored
    /// edge runs like the file's (from its first vertex to its second).
    edges: HashMap<u64, (EdgeId, StepCurve, bool)>,
    unsupported: BTreeMap<String, usize>,
}

fn si_scale(prefix: &Param) -> Option<f64> {
    match prefix {
        Param::Unset => Some(1.0),
        Param::Enum(p) => Some(match p.as_str() {
            "MILLI" => 1e-3,
            "CENTI" => 1e-2,
            "DECI" => 1e-1,
            "KILO" => 1e3,
            "MICRO" => 1e-6,
            "NANO" => 1e-9,
            _ => return None,
        }),
        _ => None,
    }
}

impl<'a> Reader<'a> {
    fn new(x: &'a Exchange, path: &'a str) -> Result<Self, IoError> {
        let mut g = StepGeometry::new(x, path);
        let mut units = Units::Mm;
        let mut tolerance = f64::INFINITY;
        for i in &x.instances {
            if let (Some(_), Some(si)) = (i.record("LENGTH_UNIT"), i.record("SI_UNIT")) {
                let scale = si.first().and_then(si_scale);
                units = if scale == Some(1e-3) {
                    Units::Mm
                } else if scale == Some(1.0) {
                    Units::M
                } else {
                    return Err(g.error(i, "a length unit other than mm or m (SI)"));
                };
            }
            if let (Some(_), Some(c)) = (i.record("LENGTH_UNIT"), i.record("CONVERSION_BASED_UNIT"))
            {
                units = match c.first() {
                    Some(Param::String(n)) if n.eq_ignore_ascii_case("INCH") => Units::Inch,
                    _ => {
                        return Err(g.error(i, "a conversion-based length unit other than the inch"))
                    }
                };
            }
            if i.record("PLANE_ANGLE_UNIT").is_some() && i.record("CONVERSION_BASED_UNIT").is_some()
            {
                g.angle_unit = std::f64::consts::PI / 180.0;
            }
            if let Some(u) = i.record("UNCERTAINTY_MEASURE_WITH_UNIT") {
                if let Some(v) = u.first() {
                    let v = g.real(i, v, "the uncertainty")?;
                    if v > 0.0 {
                        tolerance = tolerance.min(v);
                    }
                }
            }
        }
        if !tolerance.is_finite() {
            tolerance = DEFAULT_UNCERTAINTY;
        }
        let model = Model::new(Tolerance::new(tolerance).map_err(|e| IoError::Field {
            path: path.into(),
            field: "UNCERTAINTY_MEASURE_WITH_UNIT".into(),
            source: e,
        })?);
        Ok(Reader {
            g,
            x,
            model,
            units,
            vertices: HashMap::new(),
            edges: HashMap::new(),
            unsupported: BTreeMap::new(),
        })
    }

    fn kerr(&self, i: &Instance) -> impl Fn(knotwork::Error) -> IoError + '_ {
        let (id, line) = (i.id, i.line);
        move |e| IoError::Entity {
            path: self.g.path.to_string(),
            id,
            line,
            message: e.to_string(),
        }
    }

    fn read(mut self) -> Result<StepModel, IoError> {
        for i in &self.x.instances {
            for (name, _) in &i.records {
                if !KNOWN.contains(&name.as_str()) {
                    *self.unsupported.entry(name.clone()).or_default() += 1;
                }
            }
        }
        let mut solids = Vec::new();
        let mut shells = Vec::new();
        for i in &self.x.instances {
            match i.records[0].0.as_str() {
                "MANIFOLD_SOLID_BREP" if !i.is_complex() => {
                    let p = self.g.simple(i, "MANIFOLD_SOLID_BREP", 2)?;
                    let sh = self.shell(self.g.reference(i, &p[1], "the outer shell")?, i)?;
                    solids.push(self.model.add_solid(vec![sh]).map_err(self.kerr(i))?);
                }
                "BREP_WITH_VOIDS" if !i.is_complex() => {
                    let p = self.g.simple(i, "BREP_WITH_VOIDS", 3)?;
                    let mut list =
                        vec![self.shell(self.g.reference(i, &p[1], "the outer shell")?, i)?];
                    for v in self.g.list(i, &p[2], "the voids")? {
                        list.push(self.shell(self.g.reference(i, v, "a void")?, i)?);
                    }
                    solids.push(self.model.add_solid(list).map_err(self.kerr(i))?);
                }
                "SHELL_BASED_SURFACE_MODEL" if !i.is_complex() => {
                    let p = self.g.simple(i, "SHELL_BASED_SURFACE_MODEL", 2)?;
                    for s in self.g.list(i, &p[1], "the shells")? {
                        let sh = self.shell(self.g.reference(i, s, "a shell")?, i)?;
                        shells.push(sh);
                    }
                }
                _ => {}
            }
        }
        Ok(StepModel {
            model: self.model,
            units: self.units,
            solids,
            shells,
            unsupported: self.unsupported,
        })
    }

    fn shell(&mut self, id: u64, from: &Instance) -> Result<ShellId, IoError> {
        let i = self.g.get(from, id)?;
        let name = i.records[0].0.as_str();
        let p = match name {
            "CLOSED_SHELL" | "OPEN_SHELL" => self.g.simple(i, name, 2)?,
            "ORIENTED_CLOSED_SHELL" => {
                return Err(self
                    .g
                    .error(i, "ORIENTED_CLOSED_SHELL is not supported yet"))
            }
            other => return Err(self.g.error(i, format!("expected a shell, found {other}"))),
        };
        let mut faces = Vec::new();
        for f in self.g.list(i, &p[1], "the faces")? {
            faces.push(self.face(self.g.reference(i, f, "a face")?, i)?);
        }
        self.model.add_shell(faces).map_err(self.kerr(i))
    }

    fn vertex(&mut self, id: u64, from: &Instance) -> Result<VertexId, IoError> {
        if let Some(&v) = self.vertices.get(&id) {
            return Ok(v);
        }
        let i = self.g.get(from, id)?;
        let p = self.g.simple(i, "VERTEX_POINT", 2)?;
        let point = self.g.point3(self.g.reference(i, &p[1], "the point")?, i)?;
        let v = self.model.add_vertex(point).map_err(self.kerr(i))?;
        self.vertices.insert(id, v);
        Ok(v)
    }

    /// The parameter of `p` on the curve (the kernel's parameter).
    fn parameter(&self, c: &CurveGeom, p: DVec3, i: &Instance) -> Result<f64, IoError> {
        Ok(match c {
            CurveGeom::Line(l) => (p - l.origin()).dot(l.direction()),
            CurveGeom::Ellipse(e) => {
                let f = e.frame();
                let (a, b) = e.radii();
                let d = p - f.origin();
                let t = (d.dot(f.y()) / b).atan2(d.dot(f.x()) / a);
                if t < 0.0 {
                    t + TAU
                } else {
                    t
                }
            }
            CurveGeom::Nurbs(n) => n.closest_point(p).map_err(self.kerr(i))?.parameter,
            CurveGeom::OnSurface(_) => {
                return Err(self.g.error(i, "a curve on a surface as an edge's curve"))
            }
        })
    }

    fn edge(&mut self, id: u64, from: &Instance) -> Result<(EdgeId, StepCurve, bool), IoError> {
        if let Some(e) = self.edges.get(&id) {
            return Ok(e.clone());
        }
        let i = self.g.get(from, id)?;
        let p = self.g.simple(i, "EDGE_CURVE", 5)?;
        let v1 = self.vertex(self.g.reference(i, &p[1], "the start vertex")?, i)?;
        let v2 = self.vertex(self.g.reference(i, &p[2], "the end vertex")?, i)?;
        let curve = self.g.curve3(self.g.reference(i, &p[3], "the curve")?, i)?;
        let same = match &p[4] {
            Param::Enum(e) => e == "T",
            _ => return Err(self.g.error(i, "same_sense must be .T. or .F.")),
        };
        let (p1, p2) = (
            self.model.vertex(v1).map_err(self.kerr(i))?.point,
            self.model.vertex(v2).map_err(self.kerr(i))?.point,
        );
        let (mut t1, mut t2) = (
            self.parameter(&curve.geom, p1, i)?,
            self.parameter(&curve.geom, p2, i)?,
        );
        let periodic = matches!(curve.geom, CurveGeom::Ellipse(_));
        // the stored edge runs with increasing parameter: from v1 when same_sense
        let (start, end) = if same { (v1, v2) } else { (v2, v1) };
        if !same {
            std::mem::swap(&mut t1, &mut t2);
        }
        if periodic && t2 <= t1 {
            t2 += TAU;
        }
        if t2 <= t1 {
            return Err(self.g.error(
                i,
                "the edge's vertices are in the wrong order along its curve",
            ));
        }
        let cid = self.model.add_curve(curve.geom.clone());
        let e = self
            .model
            .add_edge(cid, (t1, t2), start, end)
            .map_err(self.kerr(i))?;
        self.edges.insert(id, (e, curve.clone(), same));
        Ok((e, curve, same))
    }

    /// The pcurve of edge `e` on `surface`, parametrized like the edge's curve.
    fn pcurve(&self, e: EdgeId, surface: &SurfaceGeom, i: &Instance) -> Result<Pcurve, IoError> {
        let edge = self.model.edge(e).map_err(self.kerr(i))?;
        let curve = self.model.curve(edge.curve).map_err(self.kerr(i))?;
        let range = edge.range;
        let unsupported = |what: &str| {
            self.g
                .error(i, format!("pcurves of {what} are not supported yet"))
        };
        match (surface, curve) {
            (SurfaceGeom::Plane(pl), CurveGeom::Line(l)) => {
                let f = pl.frame;
                let uv =
                    |p: DVec3| DVec2::new((p - f.origin()).dot(f.x()), (p - f.origin()).dot(f.y()));
                let d = l.direction();
                Pcurve::line(
                    uv(l.origin()),
                    DVec2::new(d.dot(f.x()), d.dot(f.y())),
                    range,
                )
                .map_err(self.kerr(i))
            }
            (SurfaceGeom::Plane(pl), CurveGeom::Ellipse(c)) => {
                let f = pl.frame;
                let (a, b) = c.radii();
                if a != b || c.frame().z().cross(f.z()).length() > 1e-9 {
                    return Err(unsupported(
                        "ellipses, or circles not parallel to their plane",
                    ));
                }
                let cf = c.frame();
                let o = cf.origin() - f.origin();
                let centre = DVec2::new(o.dot(f.x()), o.dot(f.y()));
                let phase = cf.x().dot(f.y()).atan2(cf.x().dot(f.x()));
                let rate = if cf.z().dot(f.z()) > 0.0 { 1.0 } else { -1.0 };
                Pcurve::circle(centre, a, phase, rate, range).map_err(self.kerr(i))
            }
            (SurfaceGeom::Plane(pl), CurveGeom::Nurbs(n)) => {
                let f = pl.frame;
                let pts: Vec<DVec2> = n
                    .control_points()
                    .iter()
                    .map(|p| DVec2::new((*p - f.origin()).dot(f.x()), (*p - f.origin()).dot(f.y())))
                    .collect();
                let c = knotwork::nurbs::NurbsCurve2::new(
                    n.degree(),
                    n.knots().as_slice().to_vec(),
                    pts,
                    n.is_rational().then(|| n.weights()),
                )
                .map_err(self.kerr(i))?;
                Ok(Pcurve::Nurbs(c))
            }
            (SurfaceGeom::Cylinder(cy), CurveGeom::Line(l)) => {
                let f = cy.frame();
                let d = l.direction();
                if d.cross(f.z()).length() > 1e-9 {
                    return Err(unsupported("lines on a cylinder not along its axis"));
                }
                let o = l.origin() - f.origin();
                let u = o.dot(f.y()).atan2(o.dot(f.x())).rem_euclid(TAU);
                Pcurve::line(
                    DVec2::new(u, o.dot(f.z())),
                    DVec2::new(0.0, d.dot(f.z())),
                    range,
                )
                .map_err(self.kerr(i))
            }
            (SurfaceGeom::Cylinder(cy), CurveGeom::Ellipse(c)) => {
                let f = cy.frame();
                let cf = c.frame();
                let (a, b) = c.radii();
                if a != b || cf.z().cross(f.z()).length() > 1e-9 {
                    return Err(unsupported(
                        "ellipses, or circles not across a cylinder's axis",
                    ));
                }
                let o = cf.origin() - f.origin();
                let phase = cf.x().dot(f.y()).atan2(cf.x().dot(f.x())).rem_euclid(TAU);
                let rate = if cf.z().dot(f.z()) > 0.0 { 1.0 } else { -1.0 };
                // u = phase + rate t, v = height of the circle's plane
                Pcurve::line(
                    DVec2::new(phase, o.dot(f.z())),
                    DVec2::new(rate, 0.0),
                    range,
                )
                .map_err(self.kerr(i))
            }
            (s, c) => {
                let sname = match s {
                    SurfaceGeom::Nurbs(_) => "NURBS surfaces",
                    SurfaceGeom::Plane(_) | SurfaceGeom::Cylinder(_) => {
                        "these curves on planes or cylinders"
                    }
                    SurfaceGeom::Cone(_) => "cones",
                    SurfaceGeom::Sphere(_) => "spheres",
                    SurfaceGeom::Torus(_) => "tori",
                };
                let _ = c;
                Err(unsupported(sname))
            }
        }
    }

    fn face(&mut self, id: u64, from: &Instance) -> Result<FaceId, IoError> {
        let i = self.g.get(from, id)?;
        let p = self.g.simple(i, "ADVANCED_FACE", 4)?;
        let surface = self
            .g
            .surface(self.g.reference(i, &p[2], "the surface")?, i)?;
        let same = matches!(&p[3], Param::Enum(e) if e == "T");
        let periodic_u = matches!(surface, SurfaceGeom::Cylinder(_));
        let mut loops: Vec<(bool, Vec<Coedge>)> = Vec::new();
        for b in self.g.list(i, &p[1], "the bounds")? {
            let bi = self.g.get(i, self.g.reference(i, b, "a bound")?)?;
            let kind = bi.records[0].0.as_str();
            if kind != "FACE_BOUND" && kind != "FACE_OUTER_BOUND" {
                return Err(self
                    .g
                    .error(bi, format!("expected a face bound, found {kind}")));
            }
            let bp = self.g.simple(bi, kind, 3)?;
            let bound_forward = matches!(&bp[2], Param::Enum(e) if e == "T");
            let li = self.g.get(bi, self.g.reference(bi, &bp[1], "the loop")?)?;
            let lp = self.g.simple(li, "EDGE_LOOP", 2)?;
            let mut coedges = Vec::new();
            for oe in self.g.list(li, &lp[1], "the edges")? {
                let oi = self
                    .g
                    .get(li, self.g.reference(li, oe, "an oriented edge")?)?;
                let op = self.g.simple(oi, "ORIENTED_EDGE", 5)?;
                let forward = matches!(&op[4], Param::Enum(e) if e == "T");
                let (e, _, stored_forward) =
                    self.edge(self.g.reference(oi, &op[3], "the edge")?, oi)?;
                let pcurve = self.pcurve(e, &surface, oi)?;
                coedges.push(Coedge {
                    edge: e,
                    reversed: forward != stored_forward,
                    pcurve,
                });
            }
            // loops run counter-clockwise about the face's normal (outer); in the
            // surface's uv that is reversed when the face is
            if bound_forward != same {
                coedges.reverse();
                for c in coedges.iter_mut() {
                    c.reversed = !c.reversed;
                }
            }
            if periodic_u {
                self.close_in_u(&mut coedges, li)?;
            }
            loops.push((kind == "FACE_OUTER_BOUND", coedges));
        }
        if loops.is_empty() {
            return Err(self.g.error(i, "a face without bounds"));
        }
        // the outer loop: the one marked, or the one enclosing the largest area
        let outer = match loops.iter().position(|(o, _)| *o) {
            Some(k) => k,
            None => {
                let mut best = (f64::NEG_INFINITY, 0);
                for (k, (_, l)) in loops.iter().enumerate() {
                    let uses: Vec<_> = l
                        .iter()
                        .map(|c| {
                            let r = self
                                .model
                                .edge(c.edge)
                                .map(|e| e.range)
                                .unwrap_or((0.0, 1.0));
                            (&c.pcurve, r, c.reversed)
                        })
                        .collect();
                    let a = knotwork::topology::loop_signed_area(&uses);
                    if a > best.0 {
                        best = (a, k);
                    }
                }
                best.1
            }
        };
        let sid = self.model.add_surface(surface);
        let mut ids: Vec<LoopId> = Vec::new();
        let mut outer_id = None;
        for (k, (_, l)) in loops.into_iter().enumerate() {
            let lid = self.model.add_loop(l).map_err(self.kerr(i))?;
            if k == outer {
                outer_id = Some(lid);
            } else {
                ids.push(lid);
            }
        }
        let outer_id = outer_id.ok_or_else(|| self.g.error(i, "no outer loop"))?;
        self.model
            .add_face(sid, outer_id, ids, !same)
            .map_err(self.kerr(i))
    }

    /// Shifts pcurves by whole turns in u so that each starts where the one before ends
    /// (a seam's two uses then sit at u = 0 and u = 2 pi).
    fn close_in_u(&self, coedges: &mut [Coedge], i: &Instance) -> Result<(), IoError> {
        let ends = |c: &Coedge| -> Result<(DVec2, DVec2), IoError> {
            let r = self.model.edge(c.edge).map_err(self.kerr(i))?.range;
            let (a, b) = (
                c.pcurve.point(r.0).map_err(self.kerr(i))?,
                c.pcurve.point(r.1).map_err(self.kerr(i))?,
            );
            Ok(if c.reversed { (b, a) } else { (a, b) })
        };
        for k in 1..coedges.len() {
            let (_, prev_end) = ends(&coedges[k - 1])?;
            let (start, _) = ends(&coedges[k])?;
            let turns = ((prev_end.x - start.x) / TAU).round();
            if turns != 0.0 {
                coedges[k].pcurve = coedges[k]
                    .pcurve
                    .translated(DVec2::new(turns * TAU, 0.0))
                    .map_err(self.kerr(i))?;
            }
        }
        Ok(())
    }
}
