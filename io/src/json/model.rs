//! The model document: a whole B-rep in shared arrays (`docs/format.md`, schema in
//! `docs/schema/model.schema.json`).
//!
//! ```json
//! {"type": "model", "version": 1, "units": "mm", "tolerance": 1e-7,
//!  "curves": [...], "surfaces": [...], "vertices": [...], "edges": [...],
//!  "loops": [...], "faces": [...], "shells": [...], "solids": [...], "features": [...]}
//! ```
//!
//! Entities refer to each other by index; the arrays keep the arena's order, so a model
//! written and read back is equal to the original. `features` are solids built from
//! constructors when the document is read (they are written back as the B-rep they made).

use super::features::FrameDoc;
use super::geometry::{Geometry, NurbsCurveDoc, NurbsSurfaceDoc};
use super::solid::SolidFeatureDoc;
use crate::IoError;
use knotwork::boolean::{boolean, Operation};
use knotwork::geometry::{Cone, Cylinder, Ellipse, Frame, Line, Plane, Sphere, Torus};
use knotwork::geometry::{CurveGeom, CurveOnSurface, Pcurve, SurfaceGeom};
use knotwork::math::DVec2;
use knotwork::math::{DVec3, Tolerance};
use knotwork::nurbs::NurbsCurve3;
use knotwork::topology::primitives;
use knotwork::topology::sweeps;
use knotwork::topology::{
    Coedge, CurveId, EdgeId, FaceId, LoopId, Model, ShellId, SurfaceId, VertexId,
};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The model document versions this reader knows.
pub const MODEL_VERSION: u32 = 1;

pub use crate::units::Units;

/// A curve an edge lies on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum CurveDoc {
    NurbsCurve(NurbsCurveDoc),
    /// `origin + t direction`, unit direction.
    Line {
        origin: [f64; 3],
        direction: [f64; 3],
    },
    /// `origin + major cos t x + minor sin t y` of the frame.
    Ellipse {
        frame: FrameDoc,
        major: f64,
        minor: f64,
    },
    /// `S(c(t))`: surface `surface` (an index) along the 2D `pcurve`.
    OnSurface {
        surface: usize,
        pcurve: Box<PcurveDoc>,
    },
}

/// A curve in a face's parameter plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum PcurveDoc {
    /// 2D control points.
    NurbsCurve(NurbsCurveDoc),
    /// `origin + t direction`, `t` in `domain`.
    #[serde(rename = "line_2d")]
    Line2d {
        origin: [f64; 2],
        direction: [f64; 2],
        domain: [f64; 2],
    },
    /// `center + radius (cos a, sin a)`, `a = phase + rate t`, `t` in `domain`.
    #[serde(rename = "circle_2d")]
    Circle2d {
        center: [f64; 2],
        radius: f64,
        phase: f64,
        rate: f64,
        domain: [f64; 2],
    },
}

/// A surface a face lies on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum SurfaceDoc {
    NurbsSurface(NurbsSurfaceDoc),
    Plane {
        frame: FrameDoc,
    },
    Cylinder {
        frame: FrameDoc,
        radius: f64,
    },
    Cone {
        frame: FrameDoc,
        radius: f64,
        semi_angle: f64,
    },
    Sphere {
        frame: FrameDoc,
        radius: f64,
    },
    Torus {
        frame: FrameDoc,
        major: f64,
        minor: f64,
    },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VertexDoc {
    pub point: [f64; 3],
    pub tolerance: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeDoc {
    pub curve: usize,
    pub range: [f64; 2],
    pub start: usize,
    pub end: usize,
    /// The edge's own tolerance, where it is wider than the model's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
}

/// A use of an edge by a loop, with the edge's curve in the face's parameter plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoedgeDoc {
    pub edge: usize,
    pub reversed: bool,
    pub pcurve: PcurveDoc,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaceDoc {
    pub surface: usize,
    pub outer: usize,
    #[serde(default)]
    pub holes: Vec<usize>,
    #[serde(default)]
    pub reversed: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShellDoc {
    pub faces: Vec<usize>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolidDoc {
    pub shells: Vec<usize>,
}

/// The whole document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelDoc {
    #[serde(rename = "type")]
    pub kind: String,
    pub version: u32,
    pub units: Units,
    pub tolerance: f64,
    #[serde(default)]
    pub curves: Vec<CurveDoc>,
    #[serde(default)]
    pub surfaces: Vec<SurfaceDoc>,
    #[serde(default)]
    pub vertices: Vec<VertexDoc>,
    #[serde(default)]
    pub edges: Vec<EdgeDoc>,
    #[serde(default)]
    pub loops: Vec<Vec<CoedgeDoc>>,
    #[serde(default)]
    pub faces: Vec<FaceDoc>,
    #[serde(default)]
    pub shells: Vec<ShellDoc>,
    #[serde(default)]
    pub solids: Vec<SolidDoc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub features: Vec<SolidFeatureDoc>,
}

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

/// Reading context: the file and a field path for every error.
struct Cx<'a> {
    path: &'a str,
}

impl Cx<'_> {
    fn field(&self, field: impl Into<String>) -> impl Fn(knotwork::Error) -> IoError + '_ {
        let field = field.into();
        move |source| IoError::Field {
            path: self.path.to_string(),
            field: field.clone(),
            source,
        }
    }

    fn shape(&self, field: impl Into<String>, message: impl Into<String>) -> IoError {
        IoError::Shape {
            path: self.path.to_string(),
            field: field.into(),
            message: message.into(),
        }
    }

    fn index(&self, field: String, i: usize, len: usize, what: &str) -> Result<u32, IoError> {
        if i < len {
            Ok(i as u32)
        } else {
            Err(self.shape(
                field,
                format!("{what} {i} does not exist (there are {len})"),
            ))
        }
    }

    /// Builds a solid feature into `m`: its solids (a Boolean's result may have none
    /// or several).
    fn feature(
        &self,
        m: &mut Model,
        feature: &SolidFeatureDoc,
        field: &str,
    ) -> Result<Vec<knotwork::topology::SolidId>, IoError> {
        let built = match feature {
            SolidFeatureDoc::Box { min, max } => primitives::add_box(m, v3(*min), v3(*max)),
            SolidFeatureDoc::CylinderSolid {
                frame,
                radius,
                height,
            } => {
                let fr = self.frame(&format!("{field}.frame"), frame)?;
                primitives::add_cylinder(m, fr, *radius, *height)
            }
            SolidFeatureDoc::ConeSolid {
                frame,
                radius,
                height,
                top_radius,
            } => {
                let fr = self.frame(&format!("{field}.frame"), frame)?;
                primitives::add_frustum(m, fr, *radius, top_radius.unwrap_or(0.0), *height)
            }
            SolidFeatureDoc::SphereSolid { frame, radius } => {
                let fr = self.frame(&format!("{field}.frame"), frame)?;
                primitives::add_sphere(m, fr, *radius)
            }
            SolidFeatureDoc::TorusSolid {
                frame,
                major,
                minor,
            } => {
                let fr = self.frame(&format!("{field}.frame"), frame)?;
                primitives::add_torus(m, fr, *major, *minor)
            }
            SolidFeatureDoc::ExtrudedSolid { loops, vector } => {
                let mut ls = Vec::with_capacity(loops.len());
                for (li, l) in loops.iter().enumerate() {
                    let mut cs = Vec::with_capacity(l.len());
                    for (ci, c) in l.iter().enumerate() {
                        cs.push(self.curve3(&format!("{field}.loops[{li}][{ci}]"), c)?);
                    }
                    ls.push(cs);
                }
                sweeps::add_extruded_solid(m, &ls, v3(*vector))
            }
            SolidFeatureDoc::RevolvedSolid {
                profile,
                axis,
                angle,
            } => {
                let mut cs = Vec::with_capacity(profile.len());
                for (ci, c) in profile.iter().enumerate() {
                    cs.push(self.curve3(&format!("{field}.profile[{ci}]"), c)?);
                }
                let ax = knotwork::construct::Axis::new(v3(axis.origin), v3(axis.direction))
                    .map_err(self.field(format!("{field}.axis")))?;
                sweeps::add_revolved_solid(m, &cs, &ax, *angle)
            }
            SolidFeatureDoc::LoftedSolid { sections, degree } => {
                let mut cs = Vec::with_capacity(sections.len());
                for (ci, c) in sections.iter().enumerate() {
                    cs.push(self.curve3(&format!("{field}.sections[{ci}]"), c)?);
                }
                sweeps::add_lofted_solid(m, &cs, *degree)
            }
            SolidFeatureDoc::Union { operands } => {
                return self.boolean_feature(m, Operation::Union, operands, field)
            }
            SolidFeatureDoc::Difference { operands } => {
                return self.boolean_feature(m, Operation::Difference, operands, field)
            }
            SolidFeatureDoc::Intersection { operands } => {
                return self.boolean_feature(m, Operation::Intersection, operands, field)
            }
            _ => {
                return Err(self.shape(
                    field,
                    "an implicit shape (a blend, blob, algebraic field, transform or offset) \
                     has no B-rep; `knotwork csg` meshes it",
                ))
            }
        };
        Ok(vec![built.map_err(self.field(field))?])
    }

    /// A Boolean feature: its operands built apart, so only the result joins `m`.
    fn boolean_feature(
        &self,
        m: &mut Model,
        op: Operation,
        operands: &[SolidFeatureDoc],
        field: &str,
    ) -> Result<Vec<knotwork::topology::SolidId>, IoError> {
        if operands.is_empty() {
            return Err(self.shape(format!("{field}.operands"), "no operands"));
        }
        let mut built = Vec::with_capacity(operands.len());
        for (k, o) in operands.iter().enumerate() {
            let mut om = Model::new(m.tolerance());
            let solids = self.feature(&mut om, o, &format!("{field}.operands[{k}]"))?;
            built.push((om, solids));
        }
        let refs: Vec<(&Model, &[knotwork::topology::SolidId])> =
            built.iter().map(|(om, s)| (om, &s[..])).collect();
        let result = boolean(op, &refs).map_err(self.field(field))?;
        let mut out = Vec::new();
        for s in result.solids() {
            out.push(
                knotwork::topology::placed::add_placed_solid(
                    m,
                    &result,
                    s,
                    &knotwork::geometry::Placement::IDENTITY,
                )
                .map_err(self.field(field))?,
            );
        }
        Ok(out)
    }

    fn frame(&self, field: &str, f: &FrameDoc) -> Result<Frame, IoError> {
        Frame::from_axes(v3(f.origin), v3(f.z), v3(f.x)).map_err(self.field(field))
    }

    fn nurbs_curve(&self, field: &str, doc: &CurveDoc) -> Result<Geometry, IoError> {
        let CurveDoc::NurbsCurve(c) = doc else {
            return Err(self.shape(field, "expected a nurbs_curve"));
        };
        c.to_geometry(&format!("{} ({field})", self.path))
    }

    fn pcurve(&self, field: &str, doc: &PcurveDoc) -> Result<Pcurve, IoError> {
        let v2 = |a: [f64; 2]| DVec2::new(a[0], a[1]);
        match doc {
            PcurveDoc::NurbsCurve(c) => {
                let g = c.to_geometry(&format!("{} ({field})", self.path))?;
                match g {
                    Geometry::Curve2(c) => Ok(Pcurve::Nurbs(c)),
                    _ => Err(self.shape(field, "a pcurve needs 2D control points")),
                }
            }
            PcurveDoc::Line2d {
                origin,
                direction,
                domain,
            } => Pcurve::line(v2(*origin), v2(*direction), (domain[0], domain[1]))
                .map_err(self.field(field)),
            PcurveDoc::Circle2d {
                center,
                radius,
                phase,
                rate,
                domain,
            } => Pcurve::circle(v2(*center), *radius, *phase, *rate, (domain[0], domain[1]))
                .map_err(self.field(field)),
        }
    }

    fn curve3(&self, field: &str, doc: &CurveDoc) -> Result<NurbsCurve3, IoError> {
        match self.nurbs_curve(field, doc)? {
            Geometry::Curve3(c) => Ok(c),
            _ => Err(self.shape(field, "a model curve needs 3D control points")),
        }
    }

    fn surface(&self, field: &str, doc: &SurfaceDoc) -> Result<SurfaceGeom, IoError> {
        let f = |name: &str| format!("{field}.{name}");
        Ok(match doc {
            SurfaceDoc::NurbsSurface(n) => {
                SurfaceGeom::Nurbs(n.to_geometry(&format!("{} ({field})", self.path))?)
            }
            SurfaceDoc::Plane { frame } => SurfaceGeom::Plane(Plane {
                frame: self.frame(&f("frame"), frame)?,
            }),
            SurfaceDoc::Cylinder { frame, radius } => SurfaceGeom::Cylinder(
                Cylinder::new(self.frame(&f("frame"), frame)?, *radius)
                    .map_err(self.field(f("radius")))?,
            ),
            SurfaceDoc::Cone {
                frame,
                radius,
                semi_angle,
            } => SurfaceGeom::Cone(
                Cone::new(self.frame(&f("frame"), frame)?, *radius, *semi_angle)
                    .map_err(self.field(f("semi_angle")))?,
            ),
            SurfaceDoc::Sphere { frame, radius } => SurfaceGeom::Sphere(
                Sphere::new(self.frame(&f("frame"), frame)?, *radius)
                    .map_err(self.field(f("radius")))?,
            ),
            SurfaceDoc::Torus {
                frame,
                major,
                minor,
            } => SurfaceGeom::Torus(
                Torus::new(self.frame(&f("frame"), frame)?, *major, *minor)
                    .map_err(self.field(f("minor")))?,
            ),
        })
    }
}

fn frame_doc(f: &Frame) -> FrameDoc {
    FrameDoc {
        origin: f.origin().to_array(),
        z: f.z().to_array(),
        x: f.x().to_array(),
    }
}

fn pcurve_doc(c: &Pcurve) -> PcurveDoc {
    match c {
        Pcurve::Nurbs(n) => PcurveDoc::NurbsCurve(NurbsCurveDoc::from_curve2(n)),
        Pcurve::Line(l) => PcurveDoc::Line2d {
            origin: l.origin().to_array(),
            direction: l.direction().to_array(),
            domain: [c.domain().0, c.domain().1],
        },
        Pcurve::Circle(k) => PcurveDoc::Circle2d {
            center: k.center().to_array(),
            radius: k.radius(),
            phase: k.phase(),
            rate: k.rate(),
            domain: [c.domain().0, c.domain().1],
        },
    }
}

fn curve3_doc(c: &NurbsCurve3) -> CurveDoc {
    CurveDoc::NurbsCurve(NurbsCurveDoc::from_curve3(c))
}

fn surface_doc(s: &SurfaceGeom) -> SurfaceDoc {
    match s {
        SurfaceGeom::Nurbs(n) => SurfaceDoc::NurbsSurface(NurbsSurfaceDoc::from_surface(n)),
        SurfaceGeom::Plane(p) => SurfaceDoc::Plane {
            frame: frame_doc(&p.frame),
        },
        SurfaceGeom::Cylinder(c) => SurfaceDoc::Cylinder {
            frame: frame_doc(c.frame()),
            radius: c.radius(),
        },
        SurfaceGeom::Cone(c) => SurfaceDoc::Cone {
            frame: frame_doc(c.frame()),
            radius: c.radius(),
            semi_angle: c.semi_angle(),
        },
        SurfaceGeom::Sphere(s) => SurfaceDoc::Sphere {
            frame: frame_doc(s.frame()),
            radius: s.radius(),
        },
        SurfaceGeom::Torus(t) => SurfaceDoc::Torus {
            frame: frame_doc(t.frame()),
            major: t.major_radius(),
            minor: t.minor_radius(),
        },
    }
}

/// The document of a model (every entity, in arena order).
pub fn model_doc(m: &Model, units: Units) -> Result<ModelDoc, IoError> {
    let err = |e: knotwork::Error| IoError::Field {
        path: "model".into(),
        field: "arena".into(),
        source: e,
    };
    let c = m.counts();
    let (nv, ne, nf, nsh, nso) = (c.vertices, c.edges, c.faces, c.shells, c.solids);
    let g = m.geometry_counts();
    let (nl, nc, ns) = (g.loops, g.curves, g.surfaces);
    let mut surfaces = Vec::with_capacity(ns);
    let mut surface_list = Vec::with_capacity(ns);
    for i in 0..ns {
        let s = m.surface(SurfaceId::from_index(i)).map_err(err)?;
        surfaces.push(surface_doc(s));
        surface_list.push(s);
    }
    let mut curves = Vec::with_capacity(nc);
    for i in 0..nc {
        let c = m.curve(CurveId::from_index(i)).map_err(err)?;
        curves.push(match c {
            CurveGeom::Nurbs(n) => curve3_doc(n),
            CurveGeom::Line(l) => CurveDoc::Line {
                origin: l.origin().to_array(),
                direction: l.direction().to_array(),
            },
            CurveGeom::Ellipse(e) => {
                let (major, minor) = e.radii();
                CurveDoc::Ellipse {
                    frame: frame_doc(e.frame()),
                    major,
                    minor,
                }
            }
            CurveGeom::OnSurface(on) => {
                let surface = surface_list
                    .iter()
                    .position(|s| **s == on.surface)
                    .ok_or_else(|| IoError::Shape {
                        path: "model".into(),
                        field: format!("curves[{i}]"),
                        message: "a curve on a surface the model does not hold".into(),
                    })?;
                CurveDoc::OnSurface {
                    surface,
                    pcurve: Box::new(pcurve_doc(&on.pcurve)),
                }
            }
        });
    }
    let mut vertices = Vec::with_capacity(nv);
    for i in 0..nv {
        let v = m.vertex(VertexId::from_index(i)).map_err(err)?;
        vertices.push(VertexDoc {
            point: v.point.to_array(),
            tolerance: v.tolerance,
        });
    }
    let mut edges = Vec::with_capacity(ne);
    for i in 0..ne {
        let e = m.edge(EdgeId::from_index(i)).map_err(err)?;
        edges.push(EdgeDoc {
            curve: e.curve.index(),
            range: [e.range.0, e.range.1],
            start: e.start.index(),
            end: e.end.index(),
            tolerance: (e.tolerance > m.tolerance().get()).then_some(e.tolerance),
        });
    }
    let mut loops = Vec::with_capacity(nl);
    for i in 0..nl {
        let l = m.loop_(LoopId::from_index(i)).map_err(err)?;
        loops.push(
            l.coedges
                .iter()
                .map(|c| CoedgeDoc {
                    edge: c.edge.index(),
                    reversed: c.reversed,
                    pcurve: pcurve_doc(&c.pcurve),
                })
                .collect(),
        );
    }
    let mut faces = Vec::with_capacity(nf);
    for i in 0..nf {
        let f = m.face(FaceId::from_index(i)).map_err(err)?;
        faces.push(FaceDoc {
            surface: f.surface.index(),
            outer: f.outer.index(),
            holes: f.holes.iter().map(|h| h.index()).collect(),
            reversed: f.reversed,
        });
    }
    let mut shells = Vec::with_capacity(nsh);
    for i in 0..nsh {
        let s = m.shell(ShellId::from_index(i)).map_err(err)?;
        shells.push(ShellDoc {
            faces: s.faces.iter().map(|f| f.index()).collect(),
        });
    }
    let mut solids = Vec::with_capacity(nso);
    for i in 0..nso {
        let s = m
            .solid(knotwork::topology::SolidId::from_index(i))
            .map_err(err)?;
        solids.push(SolidDoc {
            shells: s.shells.iter().map(|s| s.index()).collect(),
        });
    }
    Ok(ModelDoc {
        kind: "model".into(),
        version: MODEL_VERSION,
        units,
        tolerance: m.tolerance().get(),
        curves,
        surfaces,
        vertices,
        edges,
        loops,
        faces,
        shells,
        solids,
        features: Vec::new(),
    })
}

/// The JSON text of a model (pretty-printed; every f64 reads back exactly).
pub fn model_to_json(m: &Model, units: Units) -> Result<String, IoError> {
    let doc = model_doc(m, units)?;
    serde_json::to_string_pretty(&doc).map_err(|e| IoError::Shape {
        path: "model".into(),
        field: "document".into(),
        message: e.to_string(),
    })
}

impl ModelDoc {
    /// Builds and validates the model (each face's loops are checked as it is added).
    pub fn to_model(&self, path: &str) -> Result<Model, IoError> {
        let cx = Cx { path };
        if self.kind != "model" {
            return Err(IoError::UnknownType {
                path: path.into(),
                found: self.kind.clone(),
                expected: "model",
            });
        }
        if self.version != MODEL_VERSION {
            return Err(cx.shape(
                "version",
                format!(
                    "version {} is not one this reader knows (it reads {MODEL_VERSION})",
                    self.version
                ),
            ));
        }
        let tol = Tolerance::new(self.tolerance).map_err(cx.field("tolerance"))?;
        let mut m = Model::new(tol);
        let mut surfaces = Vec::with_capacity(self.surfaces.len());
        for (i, s) in self.surfaces.iter().enumerate() {
            let g = cx.surface(&format!("surfaces[{i}]"), s)?;
            surfaces.push(g.clone());
            m.add_surface(g);
        }
        for (i, c) in self.curves.iter().enumerate() {
            let field = format!("curves[{i}]");
            let g = match c {
                CurveDoc::NurbsCurve { .. } => CurveGeom::Nurbs(cx.curve3(&field, c)?),
                CurveDoc::Line { origin, direction } => CurveGeom::Line(
                    Line::from_unit(v3(*origin), v3(*direction))
                        .map_err(cx.field(format!("{field}.direction")))?,
                ),
                CurveDoc::Ellipse {
                    frame,
                    major,
                    minor,
                } => CurveGeom::Ellipse(
                    Ellipse::new(cx.frame(&format!("{field}.frame"), frame)?, *major, *minor)
                        .map_err(cx.field(format!("{field}.major")))?,
                ),
                CurveDoc::OnSurface { surface, pcurve } => {
                    let k = cx.index(
                        format!("{field}.surface"),
                        *surface,
                        surfaces.len(),
                        "surface",
                    )?;
                    CurveGeom::OnSurface(Box::new(CurveOnSurface {
                        surface: surfaces[k as usize].clone(),
                        pcurve: cx.pcurve(&format!("{field}.pcurve"), pcurve)?,
                    }))
                }
            };
            m.add_curve(g);
        }
        for (i, v) in self.vertices.iter().enumerate() {
            m.add_vertex_with_tolerance(v3(v.point), v.tolerance)
                .map_err(cx.field(format!("vertices[{i}]")))?;
        }
        let (nc, nv) = (self.curves.len(), self.vertices.len());
        for (i, e) in self.edges.iter().enumerate() {
            let f = |n: &str| format!("edges[{i}].{n}");
            let c = cx.index(f("curve"), e.curve, nc, "curve")?;
            let s = cx.index(f("start"), e.start, nv, "vertex")?;
            let t = cx.index(f("end"), e.end, nv, "vertex")?;
            let id = m
                .add_edge(
                    CurveId::from_index(c as usize),
                    (e.range[0], e.range[1]),
                    VertexId::from_index(s as usize),
                    VertexId::from_index(t as usize),
                )
                .map_err(cx.field(format!("edges[{i}]")))?;
            if let Some(tol) = e.tolerance {
                m.widen_edge_tolerance(id, tol)
                    .map_err(cx.field(f("tolerance")))?;
            }
        }
        let ne = self.edges.len();
        for (i, l) in self.loops.iter().enumerate() {
            let mut coedges = Vec::with_capacity(l.len());
            for (k, c) in l.iter().enumerate() {
                let f = format!("loops[{i}][{k}]");
                let e = cx.index(format!("{f}.edge"), c.edge, ne, "edge")?;
                coedges.push(Coedge {
                    edge: EdgeId::from_index(e as usize),
                    reversed: c.reversed,
                    pcurve: cx.pcurve(&format!("{f}.pcurve"), &c.pcurve)?,
                });
            }
            m.add_loop(coedges)
                .map_err(cx.field(format!("loops[{i}]")))?;
        }
        let (nl, ns) = (self.loops.len(), self.surfaces.len());
        for (i, f) in self.faces.iter().enumerate() {
            let fl = |n: &str| format!("faces[{i}].{n}");
            let s = cx.index(fl("surface"), f.surface, ns, "surface")?;
            let o = cx.index(fl("outer"), f.outer, nl, "loop")?;
            let mut holes = Vec::with_capacity(f.holes.len());
            for (k, &h) in f.holes.iter().enumerate() {
                holes.push(LoopId::from_index(cx.index(
                    format!("faces[{i}].holes[{k}]"),
                    h,
                    nl,
                    "loop",
                )? as usize));
            }
            m.add_face(
                SurfaceId::from_index(s as usize),
                LoopId::from_index(o as usize),
                holes,
                f.reversed,
            )
            .map_err(cx.field(format!("faces[{i}]")))?;
        }
        let nf = self.faces.len();
        for (i, s) in self.shells.iter().enumerate() {
            let mut faces = Vec::with_capacity(s.faces.len());
            for (k, &f) in s.faces.iter().enumerate() {
                faces.push(FaceId::from_index(cx.index(
                    format!("shells[{i}].faces[{k}]"),
                    f,
                    nf,
                    "face",
                )? as usize));
            }
            m.add_shell(faces)
                .map_err(cx.field(format!("shells[{i}]")))?;
        }
        let nsh = self.shells.len();
        for (i, s) in self.solids.iter().enumerate() {
            let mut shells = Vec::with_capacity(s.shells.len());
            for (k, &sh) in s.shells.iter().enumerate() {
                shells.push(ShellId::from_index(cx.index(
                    format!("solids[{i}].shells[{k}]"),
                    sh,
                    nsh,
                    "shell",
                )? as usize));
            }
            m.add_solid(shells)
                .map_err(cx.field(format!("solids[{i}]")))?;
        }
        for (i, feature) in self.features.iter().enumerate() {
            cx.feature(&mut m, feature, &format!("features[{i}]"))?;
        }
        Ok(m)
    }
}

/// Parses a model document; errors name the line and column (JSON), or the field.
///
/// ```
/// use knotwork_io::json::{model_to_json, parse_model, Units};
/// let text = r#"{"type": "model", "version": 1, "units": "mm", "tolerance": 1e-7,
///   "features": [{"type": "box", "min": [0, 0, 0], "max": [10, 20, 30]}]}"#;
/// let (model, units) = parse_model(text, "box.json")?;
/// assert_eq!((model.counts().faces, units), (6, Units::Mm));
/// // written back, the document holds the B-rep the feature built
/// let (again, _) = parse_model(&model_to_json(&model, units)?, "again.json")?;
/// assert_eq!(again.counts(), model.counts());
/// // a bad field is named
/// let bad = text.replace("[10, 20, 30]", "[10, 20]");
/// assert!(parse_model(&bad, "bad.json").unwrap_err().to_string().starts_with("bad.json: "));
/// # Ok::<(), knotwork_io::IoError>(())
/// ```
pub fn parse_model(text: &str, path: &str) -> Result<(Model, Units), IoError> {
    let doc: ModelDoc = serde_json::from_str(text).map_err(super::json_error(path))?;
    Ok((doc.to_model(path)?, doc.units))
}

/// Reads a model file.
pub fn read_model(path: &Path) -> Result<(Model, Units), IoError> {
    let text = std::fs::read_to_string(path).map_err(|source| IoError::Os {
        path: path.display().to_string(),
        source,
    })?;
    parse_model(&text, &path.display().to_string())
}
