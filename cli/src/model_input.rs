//! The model a command works on: a STEP file (`.step`/`.stp`), a JSON model document, a
//! single surface document (one face on its natural boundary, in an open shell), a
//! Bezier patch file (`.bpt`, its patches sewn), an embedded example, or, without a
//! file, the embedded default model.

use crate::progress::Progress;
use crate::Failure;
use knotwork::geometry::SurfaceGeom;
use knotwork::math::{DVec4, Tolerance};
use knotwork::nurbs::NurbsCurve3;
use knotwork::topology::faces;
use knotwork::topology::{FaceId, Model};
use knotwork_io::json::{
    parse_geometry, parse_implicit, parse_model, Geometry, ImplicitScene, Units,
};
use knotwork_io::step::Repair;
use std::path::Path;

/// The default model: a bracket plate extruded from a profile of lines, arcs and a
/// B-spline edge, with three round holes (`src/defaults/bracket.json`).
pub const DEFAULT_MODEL: &str = include_str!("defaults/bracket.json");

/// A loaded model and the name to call it by.
pub struct Loaded {
    pub model: Model,
    pub name: String,
    pub units: Units,
    /// STEP entity types the reader skipped, with counts (empty for JSON).
    pub unsupported: Vec<(String, usize)>,
    /// The uncertainty a STEP file states, when the reader had to widen the tolerance
    /// past it for the file's geometry to meet.
    pub widened_from: Option<f64>,
    /// What the STEP reader accepted or repaired (empty for JSON).
    pub repairs: Vec<Repair>,
}

/// True for a path ending in `.step` or `.stp` (any case).
pub fn is_step(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("step") || e.eq_ignore_ascii_case("stp"))
}

impl Loaded {
    /// A model built from a file that states no units (millimetres) and needed no
    /// repair.
    fn built(model: Model, name: String) -> Loaded {
        Loaded {
            model,
            name,
            units: Units::Mm,
            unsupported: Vec::new(),
            widened_from: None,
            repairs: Vec::new(),
        }
    }

    /// A line saying the tolerance was widened past the file's, if it was.
    pub fn tolerance_note(&self) -> Option<String> {
        self.widened_from.map(|f| {
            format!(
                "tolerance {:.1e}: the file states {f:.1e}, but its geometry meets only within the wider one",
                self.model.tolerance().get()
            )
        })
    }

    /// All faces, in arena order.
    pub fn faces(&self) -> Vec<FaceId> {
        (0..self.model.counts().faces)
            .map(FaceId::from_index)
            .collect()
    }
}

/// A repair as one line: what, how often, where.
pub fn repair_line(r: &Repair) -> String {
    let mut t = format!("repaired {} x {}", r.count, r.what);
    if let Some(line) = r.line {
        t.push_str(&format!(" (first on line {line})"));
    }
    if !r.entities.is_empty() {
        let ids: Vec<String> = r.entities.iter().map(|i| format!("#{i}")).collect();
        let more = if r.count > r.entities.len() {
            ", ..."
        } else {
            ""
        };
        t.push_str(&format!(" ({}{more})", ids.join(", ")));
    }
    t
}

/// The model of `file`, of the embedded example `example`, or (neither given) the
/// default model.
pub fn load_either(file: Option<&Path>, example: Option<&str>) -> Result<Loaded, Failure> {
    model_only(load_shape(file, example)?)
}

/// The model of `file`, or (without one) the default model.
pub fn load(file: Option<&Path>) -> Result<Loaded, Failure> {
    load_either(file, None)
}

/// True for a path ending in `.bpt` (any case): Bezier patches.
pub fn is_bpt(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("bpt"))
}

/// What a file holds: a model, or what has no faces (a curve, an implicit scene).
pub enum Shape {
    /// A model (or a surface, as one face).
    Model(Loaded),
    /// A curve, a plane curve lifted to z = 0, and the name to call it by.
    Curve(NurbsCurve3, String),
    /// An implicit scene, and the name to call it by.
    Implicit(Box<ImplicitScene>, String),
}

/// The shape of `file`, of the embedded example `example`, or (neither given) the
/// default model: curves and implicit scenes as well as models.
pub fn load_shape(file: Option<&Path>, example: Option<&str>) -> Result<Shape, Failure> {
    match (file, example) {
        (_, Some(name)) => {
            let e = crate::examples::find(name)?;
            parse(e.text.as_bytes(), format!("example {name}"), e.file)
        }
        (Some(p), None) => parse(
            &std::fs::read(p).map_err(|e| Failure::Input(format!("{}: {e}", p.display())))?,
            p.display().to_string(),
            &p.display().to_string(),
        ),
        (None, None) => parse(
            DEFAULT_MODEL.as_bytes(),
            "default model (bracket)".to_string(),
            "bracket.json",
        ),
    }
}

/// The model a shape is, or an error saying it has no faces.
fn model_only(shape: Shape) -> Result<Loaded, Failure> {
    match shape {
        Shape::Model(l) => Ok(l),
        Shape::Curve(_, name) => Err(Failure::Input(format!(
            "{name}: a curve has no faces; give a model or a surface document"
        ))),
        Shape::Implicit(_, name) => Err(Failure::Input(format!(
            "{name}: an implicit scene has no faces; mesh it with `knotwork csg`"
        ))),
    }
}

/// The shape of a file's bytes; `file` (its name) tells STEP and Bezier patch files by
/// extension, and a JSON document's `type` the rest.
fn parse(bytes: &[u8], name: String, file: &str) -> Result<Shape, Failure> {
    let file = Path::new(file);
    if is_bpt(file) {
        let text = std::str::from_utf8(bytes)
            .map_err(|_| Failure::Input(format!("{name}: a patch file must be text")))?;
        let (model, _) = knotwork_io::bpt::read_bpt_model(&name, text)
            .map_err(|e| Failure::Input(e.to_string()))?;
        if model.counts().faces == 0 {
            return Err(Failure::NoShape(format!("{name}: the file holds no patch")));
        }
        return Ok(Shape::Model(Loaded::built(model, name)));
    }
    if is_step(file) || bytes.trim_ascii_start().starts_with(b"ISO-10303-21") {
        let progress = Progress::new("faces read", 0);
        let r = knotwork_io::step::read_step_with_progress(&name, bytes, &|done, total| {
            progress.set(done, total)
        })
        .map_err(|e| Failure::Input(e.to_string()))?;
        progress.finish();
        if r.model.counts().faces == 0 {
            return Err(Failure::NoShape(format!(
                "{name}: the file holds no shape (no solid, shell or face)"
            )));
        }
        let widened_from =
            (r.model.tolerance().get() != r.file_uncertainty).then_some(r.file_uncertainty);
        return Ok(Shape::Model(Loaded {
            model: r.model,
            name,
            units: r.units,
            unsupported: r.unsupported.into_iter().collect(),
            widened_from,
            repairs: r.repairs,
        }));
    }
    let text = String::from_utf8(bytes.to_vec())
        .map_err(|_| Failure::Input(format!("{name}: a JSON document must be UTF-8")))?;
    let ty = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v.get("type").and_then(|t| t.as_str()).map(str::to_string))
        .unwrap_or_default();
    let input = |e: knotwork_io::IoError| Failure::Input(e.to_string());
    if ty == "model" || ty.is_empty() {
        let (model, units) = parse_model(&text, &name).map_err(input)?;
        if model.counts().faces == 0 {
            return Err(Failure::NoShape(format!(
                "{name}: the document holds no shape (no face, shell or solid)"
            )));
        }
        return Ok(Shape::Model(Loaded {
            model,
            name,
            units,
            unsupported: Vec::new(),
            widened_from: None,
            repairs: Vec::new(),
        }));
    }
    if ty == "implicit" {
        let scene = parse_implicit(&text, &name).map_err(input)?;
        return Ok(Shape::Implicit(Box::new(scene), name));
    }
    let kernel = |e: knotwork::Error| Failure::Input(format!("{name}: {e}"));
    match parse_geometry(&text, &name).map_err(input)? {
        Geometry::Surface(s) => {
            let tol = Tolerance::new(1e-7).map_err(kernel)?;
            let mut model = Model::new(tol);
            let face = faces::add_face_on_natural_boundary(&mut model, SurfaceGeom::Nurbs(s))
                .map_err(kernel)?;
            // an open shell of the one face, so that it is a body STEP can hold
            model.add_shell(vec![face]).map_err(kernel)?;
            Ok(Shape::Model(Loaded::built(model, name)))
        }
        Geometry::Curve3(c) => Ok(Shape::Curve(c, name)),
        Geometry::Curve2(c) => {
            let points = c
                .homogeneous_points()
                .iter()
                .map(|h| DVec4::new(h.x, h.y, 0.0, h.z))
                .collect();
            let lifted =
                NurbsCurve3::from_homogeneous(c.degree(), c.knots().as_slice().to_vec(), points)
                    .map_err(kernel)?;
            Ok(Shape::Curve(lifted, name))
        }
    }
}
