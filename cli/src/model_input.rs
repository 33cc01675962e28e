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
    match example {
        Some(name) => {
            let e = crate::examples::find(name)?;
            parse(e.text.as_bytes(), format!("example {name}"), e.file)
        }
        None => load(file),
    }
}

/// The model of `file`, or (without one) the default model.
pub fn load(file: Option<&Path>) -> Result<Loaded, Failure> {
    match file {
        Some(p) => parse(
            &std::fs::read(p).map_err(|e| Failure::Input(format!("{}: {e}", p.display())))?,
            p.display().to_string(),
            &p.display().to_string(),
        ),
        None => parse(
            DEFAULT_MODEL.as_bytes(),
            "default model (bracket)".to_string(),
            "bracket.json",
        ),
    }
}

/// True for a path ending in `.bpt` (any case): Bezier patches.
pub fn is_bpt(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("bpt"))
}

/// What a file holds: a model, or a curve (which has no faces).
pub enum Shape {
    /// A model (or a surface, as one face).
    Model(Loaded),
    /// A curve, a plane curve lifted to z = 0, and the name to call it by.
    Curve(NurbsCurve3, String),
    /// An implicit scene, and the name to call it by.
    Implicit(Box<ImplicitScene>, String),
}

/// The shape of `file`, of the embedded example `example`, or (neither given) the
/// default model: curves as well as models.
pub fn load_shape(file: Option<&Path>, example: Option<&str>) -> Result<Shape, Failure> {
    if let Some(p) = file.filter(|p| !is_step(p) && !is_bpt(p)) {
        let name = p.display().to_string();
        let bytes = std::fs::read(p).map_err(|e| Failure::Input(format!("{name}: {e}")))?;
        if let Some(shape) = faceless_document(&bytes, &name)? {
            return Ok(shape);
        }
        return parse(&bytes, name, &p.display().to_string()).map(Shape::Model);
    }
    load_either(file, example).map(Shape::Model)
}

/// The curve or implicit scene a JSON document holds, if it is one of those.
fn faceless_document(bytes: &[u8], name: &str) -> Result<Option<Shape>, Failure> {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return Ok(None);
    };
    let ty = serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .and_then(|v| v.get("type").and_then(|t| t.as_str()).map(str::to_string));
    match ty.as_deref() {
        Some("nurbs_curve") => {}
        Some("implicit") => {
            let scene = parse_implicit(text, name).map_err(|e| Failure::Input(e.to_string()))?;
            return Ok(Some(Shape::Implicit(Box::new(scene), name.to_string())));
        }
        _ => return Ok(None),
    }
    let curve = match parse_geometry(text, name).map_err(|e| Failure::Input(e.to_string()))? {
        Geometry::Curve3(c) => c,
        Geometry::Curve2(c) => {
            let points = c
                .homogeneous_points()
                .iter()
                .map(|h| DVec4::new(h.x, h.y, 0.0, h.z))
                .collect();
            NurbsCurve3::from_homogeneous(c.degree(), c.knots().as_slice().to_vec(), points)
                .map_err(|e| Failure::Input(format!("{name}: {e}")))?
        }
        Geometry::Surface(_) => return Ok(None),
    };
    Ok(Some(Shape::Curve(curve, name.to_string())))
}

/// A model from a file's bytes; `file` (its name) tells STEP and Bezier patch files by
/// extension.
fn parse(bytes: &[u8], name: String, file: &str) -> Result<Loaded, Failure> {
    let file = Path::new(file);
    if is_bpt(file) {
        let text = std::str::from_utf8(bytes)
            .map_err(|_| Failure::Input(format!("{name}: a patch file must be text")))?;
        let (model, _) = knotwork_io::bpt::read_bpt_model(&name, text)
            .map_err(|e| Failure::Input(e.to_string()))?;
        if model.counts().faces == 0 {
            return Err(Failure::NoShape(format!("{name}: the file holds no patch")));
        }
        return Ok(Loaded::built(model, name));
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
        return Ok(Loaded {
            model: r.model,
            name,
            units: r.units,
            unsupported: r.unsupported.into_iter().collect(),
            widened_from,
            repairs: r.repairs,
        });
    }
    let text = String::from_utf8(bytes.to_vec())
        .map_err(|_| Failure::Input(format!("{name}: a JSON document must be UTF-8")))?;
    let ty = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v.get("type").and_then(|t| t.as_str()).map(str::to_string))
        .unwrap_or_default();
    if ty == "model" || ty.is_empty() {
        let (model, units) =
            parse_model(&text, &name).map_err(|e| Failure::Input(e.to_string()))?;
        if model.counts().faces == 0 {
            return Err(Failure::NoShape(format!(
                "{name}: the document holds no shape (no face, shell or solid)"
            )));
        }
        return Ok(Loaded {
            model,
            name,
            units,
            unsupported: Vec::new(),
            widened_from: None,
            repairs: Vec::new(),
        });
    }
    match parse_geometry(&text, &name).map_err(|e| Failure::Input(e.to_string()))? {
        Geometry::Surface(s) => {
            let tol = Tolerance::new(1e-7).map_err(|e| Failure::Input(e.to_string()))?;
            let mut model = Model::new(tol);
            let face = faces::add_face_on_natural_boundary(&mut model, SurfaceGeom::Nurbs(s))
                .map_err(|e| Failure::Input(format!("{name}: {e}")))?;
            // an open shell of the one face, so that it is a body STEP can hold
            model
                .add_shell(vec![face])
                .map_err(|e| Failure::Input(format!("{name}: {e}")))?;
            Ok(Loaded::built(model, name))
        }
        _ => Err(Failure::Input(format!(
            "{name}: a curve has no faces; give a model or a surface document"
        ))),
    }
}
