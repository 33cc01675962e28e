//! STEP B-rep to kernel model: units and uncertainty, vertices, edges (their parameter
//! ranges found from the vertices), loops, faces, shells, solids and surface models,
//! placed where an assembly puts them (`assembly`). Each coedge's pcurve is the exact
//! one where there is a closed form, else the file's, else a projection (`pcurves`);
//! `loops` then makes the loops whole. Entity types the reader does not use are
//! counted by name.

mod assembly;
mod loops;
mod units;

use super::conics::UnboundedConic;
use super::geometry::StepGeometry;
use super::part21::{parse, Exchange, Instance, Param};
use crate::json::Units;
use crate::{EntityFault, IoError};
use knotwork::geometry::pcurve_fit as pcurves;
use knotwork::geometry::{CurveGeom, Pcurve, SurfaceGeom};
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::topology::check;
use knotwork::topology::components;
use knotwork::topology::faces;
use knotwork::topology::placed;
use knotwork::topology::{Coedge, EdgeId, FaceId, LoopId, Model, ShellId, SolidId, VertexId};
use std::cell::{Cell, RefCell};
use std::collections::{BTreeMap, HashMap};
use std::f64::consts::{FRAC_PI_2, TAU};

/// The entities that are bodies: a solid, a solid with voids, a set of shells.
const BODIES: &[&str] = &[
    "MANIFOLD_SOLID_BREP",
    "BREP_WITH_VOIDS",
    "SHELL_BASED_SURFACE_MODEL",
];

/// The model tolerance when a file states no uncertainty.
pub const DEFAULT_UNCERTAINTY: f64 = 1e-7;

/// What a STEP file held.
#[derive(Debug)]
pub struct StepModel {
    /// The B-rep read.
    pub model: Model,
    /// The unit of the model's lengths (the file's, or the one asked for).
    pub units: Units,
    /// The solids, in the file's order.
    pub solids: Vec<SolidId>,
    /// Shells not inside a solid (`SHELL_BASED_SURFACE_MODEL`, open shells).
    pub shells: Vec<ShellId>,
    /// Entity types the reader skipped, with their counts (never silently dropped).
    pub unsupported: BTreeMap<String, usize>,
    /// The uncertainty the file states (or [`DEFAULT_UNCERTAINTY`]). The model's
    /// tolerance is larger when the file's geometry does not meet within it (see
    /// [`read_step`]).
    pub file_uncertainty: f64,
    /// Every departure from the standard the reader accepted and every repair it made,
    /// by kind.
    pub repairs: Vec<Repair>,
}

/// One kind of departure or repair: how often, and the entities (or the line) where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Repair {
    /// The kind, one of [`crate::step::repair_kinds`] or a Part 21 departure.
    pub what: String,
    /// How often it occurred.
    pub count: usize,
    /// The first few entities it concerns (`#id`s), at most [`MAX_REPAIR_IDS`].
    pub entities: Vec<u64>,
    /// The line of its first occurrence, for departures in the text itself.
    pub line: Option<usize>,
}

/// How many entity ids a [`Repair`] lists.
pub const MAX_REPAIR_IDS: usize = 8;

/// A closed shell in a surface model, read as the shell the file says.
pub const CLOSED_SURFACE_MODEL: &str =
    "a closed shell in a surface model: it encloses a volume, but is read as the shell the file says";
/// A closed shell of bodies that share no edge, split into one solid per body.
pub const SHELL_SPLIT: &str =
    "a closed shell of several bodies that share no edge, read as one solid each";
/// A band's bound with its reversed flag ignored, the seam's pcurves pairing with the listed uses.
pub const BAND_FLAG_IGNORED: &str = "a band round a periodic surface bounded as listed, its bound's reversed flag ignored (the seam's pcurves pair with the listed uses)";
/// A hole wound like its outer loop, read the other way round.
pub const HOLE_REVERSED: &str = "a hole wound like its face's outer loop, read the other way round";
/// An edge through a closed B-spline curve's seam, made one curve.
pub const SEAM_CROSSED: &str =
    "an edge on a closed B-spline curve that runs through the curve's seam, made one curve";
/// A pcurve's domain moved onto its edge's range.
pub const PCURVE_DOMAIN_MOVED: &str =
    "a pcurve's domain moved onto its edge's range (the two differed by rounding)";
/// A body no placement reaches, kept where its representation puts it.
pub const BODY_UNPLACED: &str =
    "a body that no placement of the assembly reaches, kept where its representation puts it";
/// An edge off its face beyond the model's tolerance, given a tolerance of its own.
pub const EDGE_TOLERANCE_WIDENED: &str =
    "an edge off its face by more than the model's tolerance, given a tolerance of its own that covers the distance";
/// A vertex loop that bounds nothing, dropped.
pub const VERTEX_BOUND_DROPPED: &str =
    "a vertex loop beside a face's other bounds, a point of the face that bounds nothing, dropped";
/// A face bounded only by holes on a closed surface, given the surface's seams and poles as its outer loop.
pub const NATURAL_BOUNDARY_ADDED: &str =
    "a face on a closed surface bounded only by holes, given the surface's seams and poles as its outer loop";
/// A body's lengths scaled from its context's unit into the model's.
pub const LENGTHS_SCALED: &str =
    "a body's lengths scaled into the model's unit from its context's (another unit, or one of no common size)";

/// How far, in model tolerances, an edge may lie off a face and be read with a tolerance
/// of its own (as far as the model's tolerance is widened for a whole file, below), and
/// the margin its tolerance gets over the distance measured.
const EDGE_OFF_FACE_LIMIT: f64 = 1000.0;
const EDGE_OFF_FACE_MARGIN: f64 = 1.25;

/// How many times, and by what factor, the reader widens the tolerance of a file whose
/// edges miss their vertices or surfaces by more than its stated uncertainty.
const WIDENINGS: usize = 3;
const WIDEN_BY: f64 = 10.0;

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
    "HYPERBOLA",
    "PARABOLA",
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
    "BEZIER_SURFACE",
    "UNIFORM_SURFACE",
    "QUASI_UNIFORM_SURFACE",
    "SURFACE_OF_LINEAR_EXTRUSION",
    "SURFACE_OF_REVOLUTION",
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
    "REPRESENTATION_RELATIONSHIP",
    "REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION",
    "ITEM_DEFINED_TRANSFORMATION",
    "CONTEXT_DEPENDENT_SHAPE_REPRESENTATION",
    "NEXT_ASSEMBLY_USAGE_OCCURRENCE",
    "MAPPED_ITEM",
    "REPRESENTATION_MAP",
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
///
/// A file whose geometry does not meet within its stated uncertainty (an edge's curve
/// missing its vertex, a pcurve off its edge: writers that keep tolerances per edge,
/// as OCCT does, produce them) is read again with the tolerance widened tenfold, up to
/// three times; [`StepModel::file_uncertainty`] keeps what the file said. Past that the
/// first error is returned, naming the gap.
pub fn read_step(path: &str, text: impl AsRef<[u8]>) -> Result<StepModel, IoError> {
    read_step_with_progress(path, text, &|_, _| {})
}

/// [`read_step`], calling `progress(faces built, faces in the file)` as each face is
/// built (a read that widens its tolerance starts over, and so does the count).
pub fn read_step_with_progress(
    path: &str,
    text: impl AsRef<[u8]>,
    progress: &dyn Fn(usize, usize),
) -> Result<StepModel, IoError> {
    let x = parse(path, text)?;
    let faces_total = x
        .instances
        .iter()
        .filter(|i| matches!(i.records[0].0.as_str(), "ADVANCED_FACE" | "FACE_SURFACE"))
        .count();
    let observe = FaceProgress {
        report: progress,
        total: faces_total,
        done: Cell::new(0),
    };
    // an uncertainty finer than f64 coordinates of the model's size resolve (some
    // writers state 1e-17 m) starts at the finest tolerance they do
    let extent = points_extent(&x);
    let floor = FINEST_RELATIVE_TOLERANCE * extent;
    let first = Reader::new(&x, path, None, &observe)?;
    let stated = first.model.tolerance().get();
    if let Some(i) = first.uncertainty_entity {
        if stated > COARSEST_RELATIVE_TOLERANCE * extent {
            return Err(first.geometry.error(
                i,
                format!(
                    "the uncertainty {stated:e} is more than {COARSEST_RELATIVE_TOLERANCE} of the extent {extent:e} of the file's points: every point would be within it of every other"
                ),
            ));
        }
    }
    let first = if stated < floor {
        Reader::new(&x, path, Some(floor), &observe)?
    } else {
        first
    };
    let start = first.model.tolerance().get();
    let err = match first.read() {
        Ok(m) => return Ok(m),
        Err(e) if e.is_tolerance_failure() => e,
        Err(e) => return Err(e),
    };
    let mut tolerance = start;
    for _ in 0..WIDENINGS {
        tolerance *= WIDEN_BY;
        let mut r = Reader::new(&x, path, Some(tolerance), &observe)?;
        r.fit_tolerance = Some(start);
        match r.read() {
            Ok(m) => return Ok(m),
            Err(e) if e.is_tolerance_failure() => continue,
            Err(e) => return Err(e),
        }
    }
    Err(err)
}

/// The finest tolerance a model is read with, relative to the extent of its points:
/// a thousand times f64's resolution of coordinates that size, what closest-point and
/// intersection computations hold to.
const FINEST_RELATIVE_TOLERANCE: f64 = 1e-12;

/// The coarsest uncertainty a file may state, relative to the extent of its points.
const COARSEST_RELATIVE_TOLERANCE: f64 = 0.1;

/// The diagonal of the box of the file's 3D points (in the file's numbers; 0 without
/// any).
fn points_extent(x: &Exchange) -> f64 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for i in &x.instances {
        if let Some([_, Param::List(c)]) = i.record("CARTESIAN_POINT") {
            if let [a, b, c] = c.as_slice() {
                let num = |p: &Param| match p {
                    Param::Real(v) => Some(*v),
                    Param::Integer(n) => Some(*n as f64),
                    _ => None,
                };
                if let (Some(a), Some(b), Some(c)) = (num(a), num(b), num(c)) {
                    let p = DVec3::new(a, b, c);
                    if p.is_finite() {
                        lo = lo.min(p);
                        hi = hi.max(p);
                    }
                }
            }
        }
    }
    if lo.x <= hi.x {
        (hi - lo).length()
    } else {
        0.0
    }
}

struct Reader<'a> {
    geometry: StepGeometry<'a>,
    exchange: &'a Exchange,
    model: Model,
    units: Units,
    /// Every representation context's units, by id.
    contexts: HashMap<u64, units::Context>,
    /// Every representation: its items and context.
    reps: HashMap<u64, assembly::Representation>,
    /// Each body's representation and that one's context.
    body_context: HashMap<u64, (u64, units::Context)>,
    vertices: HashMap<u64, VertexId>,
    /// Per EDGE_CURVE: the edge as read.
    edges: HashMap<u64, ReadEdge>,
    unsupported: BTreeMap<String, usize>,
    file_uncertainty: f64,
    /// The entity stating the uncertainty the model is read with.
    uncertainty_entity: Option<&'a Instance>,
    /// What projected pcurves are fitted to, where the model's tolerance was widened
    /// (a few edges off their faces): the tolerance the reading started at.
    fit_tolerance: Option<f64>,
    /// Repairs made, by kind: count and the first entities.
    repairs: RefCell<BTreeMap<&'static str, (usize, Vec<u64>)>>,
    /// Whom to tell as faces are built.
    progress: &'a FaceProgress<'a>,
}

/// Faces built so far of the file's faces, and whom to tell.
struct FaceProgress<'a> {
    report: &'a dyn Fn(usize, usize),
    total: usize,
    done: Cell<usize>,
}

impl FaceProgress<'_> {
    fn face_built(&self) {
        let n = self.done.get() + 1;
        self.done.set(n);
        (self.report)(n, self.total.max(n));
    }
}

impl<'a> Reader<'a> {
    /// A reader with the file's units and uncertainty; `widened` overrides the model's
    /// tolerance (a retry, see [`read_step`]).
    fn new(
        x: &'a Exchange,
        path: &'a str,
        widened: Option<f64>,
        progress: &'a FaceProgress<'a>,
    ) -> Result<Self, IoError> {
        progress.done.set(0);
        let g = StepGeometry::new(x, path);
        let contexts = units::contexts(&g, x)?;
        let reps = assembly::representations(x);
        // each body in the context of the representation that holds it
        let mut body_context = HashMap::new();
        for (&rep, r) in &reps {
            let Some(c) = r.context.and_then(|c| contexts.get(&c)) else {
                continue;
            };
            for &item in &r.items {
                if x.get(item)
                    .is_some_and(|i| BODIES.contains(&i.records[0].0.as_str()))
                {
                    body_context.entry(item).or_insert((rep, *c));
                }
            }
        }
        let lengths: Vec<Option<f64>> = x
            .instances
            .iter()
            .filter(|i| BODIES.contains(&i.records[0].0.as_str()))
            .map(|i| body_context.get(&i.id).and_then(|(_, c)| c.length_mm))
            .collect();
        let units = units::model_unit(&lengths);
        let mut tolerance = f64::INFINITY;
        let mut uncertainty_entity = None;
        for i in &x.instances {
            if let Some(u) = i.record("UNCERTAINTY_MEASURE_WITH_UNIT") {
                if let (Some(v), Some(unit)) = (u.first(), u.get(1)) {
                    let v = g.real(i, v, "the uncertainty")?;
                    let unit = units::length_mm(&g, g.reference(i, unit, "its unit")?, i)?;
                    let v = v * unit / units.mm();
                    if v > 0.0 && v < tolerance {
                        tolerance = v;
                        uncertainty_entity = Some(i);
                    }
                }
            }
        }
        if !tolerance.is_finite() {
            tolerance = DEFAULT_UNCERTAINTY;
        }
        let file_uncertainty = tolerance;
        let model = Model::new(Tolerance::new(widened.unwrap_or(tolerance)).map_err(|e| {
            IoError::Field {
                path: path.into(),
                field: "UNCERTAINTY_MEASURE_WITH_UNIT".into(),
                source: e,
            }
        })?);
        Ok(Reader {
            geometry: g,
            exchange: x,
            model,
            units,
            contexts,
            reps,
            body_context,
            vertices: HashMap::new(),
            edges: HashMap::new(),
            unsupported: BTreeMap::new(),
            file_uncertainty,
            uncertainty_entity,
            fit_tolerance: None,
            repairs: Default::default(),
            progress,
        })
    }

    /// Notes a repair of kind `what` on entity `id`.
    fn repaired(&self, what: &'static str, id: u64) {
        let mut r = self.repairs.borrow_mut();
        let e = r.entry(what).or_default();
        e.0 += 1;
        if e.1.len() < MAX_REPAIR_IDS && !e.1.contains(&id) {
            e.1.push(id);
        }
    }

    /// The parser's departures and the reader's repairs, for [`StepModel::repairs`].
    fn repair_list(&self) -> Vec<Repair> {
        let mut out: Vec<Repair> = self
            .exchange
            .deviations
            .iter()
            .map(|d| Repair {
                what: d.what.to_string(),
                count: d.count,
                entities: Vec::new(),
                line: Some(d.first_line),
            })
            .collect();
        for (what, (count, ids)) in self.repairs.borrow().iter() {
            out.push(Repair {
                what: what.to_string(),
                count: *count,
                entities: ids.clone(),
                line: None,
            });
        }
        out
    }

    /// Reads what follows in the units of context `c` (scaled into the model's unit).
    fn enter_context(&mut self, c: Option<units::Context>) {
        let c = c.unwrap_or(units::Context {
            length_mm: None,
            angle: 1.0,
        });
        self.geometry.length = c.length_mm.unwrap_or(1.0) / self.units.mm();
        self.geometry.angle_unit = c.angle;
    }

    fn kerr(&self, i: &Instance) -> impl Fn(knotwork::Error) -> IoError + '_ {
        let (id, line) = (i.id, i.line);
        move |e| IoError::Entity {
            path: self.geometry.path.to_string(),
            id,
            line,
            message: e.to_string(),
            fault: EntityFault::Refused(e),
        }
    }

    fn read(mut self) -> Result<StepModel, IoError> {
        for i in &self.exchange.instances {
            for (name, _) in &i.records {
                if !KNOWN.contains(&name.as_str()) {
                    *self.unsupported.entry(name.clone()).or_default() += 1;
                }
            }
        }
        // every body once, where its own representation puts it; bodies by instance id
        let mut bodies: BTreeMap<u64, Body> = BTreeMap::new();
        for i in &self.exchange.instances {
            if BODIES.contains(&i.records[0].0.as_str()) {
                let c = self.body_context.get(&i.id).map(|(_, c)| *c);
                self.enter_context(c);
                if self.geometry.length != 1.0 {
                    self.repaired(LENGTHS_SCALED, i.id);
                }
            }
            match i.records[0].0.as_str() {
                "MANIFOLD_SOLID_BREP" if !i.is_complex() => {
                    let p = self.geometry.simple(i, "MANIFOLD_SOLID_BREP", 2)?;
                    let shell = self.geometry.reference(i, &p[1], "the outer shell")?;
                    let (faces, si) = self.shell_faces(shell, i, 0)?;
                    // a closed shell of several bodies that share no edge: one solid each
                    let parts = components::connected_faces(&self.model, &faces, |_| true)
                        .map_err(self.kerr(si))?;
                    if parts.len() > 1 {
                        self.repaired(SHELL_SPLIT, i.id);
                    }
                    let mut solids = Vec::with_capacity(parts.len());
                    for part in parts {
                        let sh = self.model.add_shell(part).map_err(self.kerr(si))?;
                        solids.push(self.model.add_solid(vec![sh]).map_err(self.kerr(i))?);
                    }
                    bodies.insert(i.id, Body::Solids(solids));
                }
                "BREP_WITH_VOIDS" if !i.is_complex() => {
                    let p = self.geometry.simple(i, "BREP_WITH_VOIDS", 3)?;
                    let mut list =
                        vec![self.shell(self.geometry.reference(i, &p[1], "the outer shell")?, i)?];
                    for v in self.geometry.list(i, &p[2], "the voids")? {
                        list.push(self.shell(self.geometry.reference(i, v, "a void")?, i)?);
                    }
                    let s = self.model.add_solid(list).map_err(self.kerr(i))?;
                    bodies.insert(i.id, Body::Solids(vec![s]));
                }
                "SHELL_BASED_SURFACE_MODEL" if !i.is_complex() => {
                    let p = self.geometry.simple(i, "SHELL_BASED_SURFACE_MODEL", 2)?;
                    let mut list = Vec::new();
                    for s in self.geometry.list(i, &p[1], "the shells")? {
                        let sh = self.shell(self.geometry.reference(i, s, "a shell")?, i)?;
                        // kept a shell, as the file says, but a closed one is worth a word
                        if check::check_closed_shell(&self.model, sh)
                            .map_err(self.kerr(i))?
                            .is_empty()
                        {
                            self.repaired(CLOSED_SURFACE_MODEL, i.id);
                        }
                        list.push(sh);
                    }
                    bodies.insert(i.id, Body::Shells(list));
                }
                _ => {}
            }
        }
        let placements = self.assembly()?;
        if placements.is_empty() {
            let mut solids = Vec::new();
            let mut shells = Vec::new();
            for b in bodies.into_values() {
                match b {
                    Body::Solids(l) => solids.extend(l),
                    Body::Shells(l) => shells.extend(l),
                }
            }
            let repairs = self.repair_list();
            return Ok(StepModel {
                model: self.model,
                units: self.units,
                solids,
                shells,
                repairs,
                unsupported: self.unsupported,
                file_uncertainty: self.file_uncertainty,
            });
        }
        // an assembly: each body as often, and where, its representation is placed
        let mut out = Model::new(self.model.tolerance());
        let (mut solids, mut shells) = (Vec::new(), Vec::new());
        // bodies no placement reaches stay where their representation puts them
        let reached: std::collections::HashSet<u64> = placements.iter().map(|p| p.0).collect();
        let mut placements = placements;
        for &b in bodies.keys() {
            if !reached.contains(&b) {
                self.repaired(BODY_UNPLACED, b);
                placements.push((b, knotwork::geometry::Placement::IDENTITY));
            }
        }
        for (body, m) in placements {
            let Some(b) = bodies.get(&body) else { continue };
            let i = self.exchange.get(body).ok_or_else(|| {
                self.geometry
                    .error(&self.exchange.instances[0], "a body vanished")
            })?;
            match b {
                Body::Solids(l) => {
                    for &s in l {
                        solids.push(
                            placed::add_placed_solid(&mut out, &self.model, s, &m)
                                .map_err(self.kerr(i))?,
                        );
                    }
                }
                Body::Shells(l) => {
                    for &sh in l {
                        shells.push(
                            placed::add_placed_shell(&mut out, &self.model, sh, &m)
                                .map_err(self.kerr(i))?,
                        );
                    }
                }
            }
        }
        Ok(StepModel {
            repairs: self.repair_list(),
            model: out,
            units: self.units,
            solids,
            shells,
            unsupported: self.unsupported,
            file_uncertainty: self.file_uncertainty,
        })
    }

    fn shell(&mut self, id: u64, from: &Instance) -> Result<ShellId, IoError> {
        let (faces, i) = self.shell_faces(id, from, 0)?;
        self.model.add_shell(faces).map_err(self.kerr(i))
    }

    /// The faces of a shell; an `ORIENTED_CLOSED_SHELL` used reversed flips them.
    fn shell_faces(
        &mut self,
        id: u64,
        from: &Instance,
        depth: usize,
    ) -> Result<(Vec<FaceId>, &'a Instance), IoError> {
        let i = self.geometry.get(from, id)?;
        let name = i.records[0].0.as_str();
        match name {
            "CLOSED_SHELL" | "OPEN_SHELL" => {
                let p = self.geometry.simple(i, name, 2)?;
                let mut faces = Vec::new();
                for f in self.geometry.list(i, &p[1], "the faces")? {
                    faces.push(self.face(self.geometry.reference(i, f, "a face")?, i)?);
                }
                Ok((faces, i))
            }
            "ORIENTED_CLOSED_SHELL" if depth < 4 => {
                let p = self.geometry.simple(i, name, 4)?;
                let forward = matches!(&p[3], Param::Enum(e) if e == "T");
                let (faces, _) = self.shell_faces(
                    self.geometry.reference(i, &p[2], "the shell")?,
                    i,
                    depth + 1,
                )?;
                if !forward {
                    for &f in &faces {
                        let r = self.model.face(f).map_err(self.kerr(i))?.reversed;
                        self.model.set_face_reversed(f, !r).map_err(self.kerr(i))?;
                    }
                }
                Ok((faces, i))
            }
            other => Err(self
                .geometry
                .error(i, format!("expected a shell, found {other}"))),
        }
    }

    fn vertex(&mut self, id: u64, from: &Instance) -> Result<VertexId, IoError> {
        if let Some(&v) = self.vertices.get(&id) {
            return Ok(v);
        }
        let i = self.geometry.get(from, id)?;
        let p = self.geometry.simple(i, "VERTEX_POINT", 2)?;
        let point = self
            .geometry
            .point3(self.geometry.reference(i, &p[1], "the point")?, i)?;
        let v = self.model.add_vertex(point).map_err(self.kerr(i))?;
        self.vertices.insert(id, v);
        Ok(v)
    }

    /// The parameter of `p` on the curve (the kernel's parameter); on a B-spline, a
    /// point within tolerance of an end is that end exactly.
    fn parameter(&self, c: &CurveGeom, p: DVec3, i: &Instance) -> Result<f64, IoError> {
        Ok(match c {
            CurveGeom::Line(l) => l.parameter(p),
            CurveGeom::Ellipse(e) => e.parameter(p),
            CurveGeom::Nurbs(n) => {
                let (a, b) = n.domain();
                let tol = self.model.tolerance().get();
                let at = |t: f64| n.point(t).map(|q| (q - p).length());
                if at(a).map_err(self.kerr(i))? <= tol {
                    a
                } else if at(b).map_err(self.kerr(i))? <= tol {
                    b
                } else {
                    n.closest_point(p).map_err(self.kerr(i))?.parameter
                }
            }
            CurveGeom::OnSurface(_) => {
                return Err(self
                    .geometry
                    .error(i, "a curve on a surface as an edge's curve"))
            }
        })
    }

    fn edge(&mut self, id: u64, from: &Instance) -> Result<ReadEdge, IoError> {
        if let Some(e) = self.edges.get(&id) {
            return Ok(*e);
        }
        let i = self.geometry.get(from, id)?;
        let p = self.geometry.simple(i, "EDGE_CURVE", 5)?;
        let (f1, f2) = (
            self.geometry.reference(i, &p[1], "the start vertex")?,
            self.geometry.reference(i, &p[2], "the end vertex")?,
        );
        let v1 = self.vertex(f1, i)?;
        let v2 = self.vertex(f2, i)?;
        let curve_entity = self.geometry.reference(i, &p[3], "the curve")?;
        if let Some(conic) = self.geometry.unbounded_conic(curve_entity, i)? {
            return self.conic_edge(id, i, &conic, (f1, f2), (v1, v2), &p[4], curve_entity);
        }
        let curve = self.geometry.curve3(curve_entity, i)?;
        let same = match &p[4] {
            Param::Enum(e) => e == "T",
            _ => return Err(self.geometry.error(i, "same_sense must be .T. or .F.")),
        };
        let (p1, p2) = (
            self.model.vertex(v1).map_err(self.kerr(i))?.point,
            self.model.vertex(v2).map_err(self.kerr(i))?.point,
        );
        // the stored edge runs with increasing parameter: from v1 when same_sense
        let (start, end) = if same { (v1, v2) } else { (v2, v1) };
        let (t1, t2) = match &curve.geom {
            // a closed B-spline between one vertex and itself: all of it, from where
            // the vertex is (through the curve's seam when that is not its start)
            CurveGeom::Nurbs(n) if f1 == f2 => {
                let (a, _) = n.domain();
                let at_start = (n.point(a).map_err(self.kerr(i))? - p1).length()
                    <= self.model.tolerance().get();
                if at_start {
                    n.domain()
                } else {
                    let t = self.parameter(&curve.geom, p1, i)?;
                    (t, t)
                }
            }
            geom => {
                let (mut t1, mut t2) = (self.parameter(geom, p1, i)?, self.parameter(geom, p2, i)?);
                if !same {
                    std::mem::swap(&mut t1, &mut t2);
                }
                if matches!(geom, CurveGeom::Ellipse(_)) && (t2 <= t1 || f1 == f2) {
                    t2 = if f1 == f2 { t1 + TAU } else { t2 + TAU };
                }
                (t1, t2)
            }
        };
        // an edge on a closed B-spline curve from a parameter past its end vertex's:
        // it runs through the curve's seam, the end of its domain back to the start
        let (geom, (t1, t2), scale) = match curve.geom {
            CurveGeom::Nurbs(n) if t2 <= t1 && self.is_closed(&n) => {
                let wrapped = through_seam(&n, t1, t2).map_err(self.kerr(i))?;
                self.repaired(SEAM_CROSSED, i.id);
                let range = wrapped.domain();
                // the file's pcurves follow the file's parameter, which this is not
                (CurveGeom::Nurbs(wrapped), range, f64::NAN)
            }
            g => (g, (t1, t2), curve.scale),
        };
        if t2 <= t1 {
            return Err(self.geometry.error(
                i,
                "the edge's vertices are in the wrong order along its curve",
            ));
        }
        let cid = self.model.add_curve(geom);
        let e = self
            .model
            .add_edge(cid, (t1, t2), start, end)
            .map_err(self.kerr(i))?;
        let r = ReadEdge {
            edge: e,
            scale,
            forward: same,
            curve_entity,
        };
        self.edges.insert(id, r);
        Ok(r)
    }

    /// An edge on a hyperbola or parabola: the exact arc between its vertices.
    #[allow(clippy::too_many_arguments)]
    fn conic_edge(
        &mut self,
        id: u64,
        i: &Instance,
        conic: &UnboundedConic,
        (f1, f2): (u64, u64),
        (v1, v2): (VertexId, VertexId),
        sense: &Param,
        curve_entity: u64,
    ) -> Result<ReadEdge, IoError> {
        let same = match sense {
            Param::Enum(e) => e == "T",
            _ => return Err(self.geometry.error(i, "same_sense must be .T. or .F.")),
        };
        if f1 == f2 {
            return Err(self
                .geometry
                .error(i, "an edge on an open conic from a vertex to itself"));
        }
        let (p1, p2) = (
            self.model.vertex(v1).map_err(self.kerr(i))?.point,
            self.model.vertex(v2).map_err(self.kerr(i))?.point,
        );
        let (mut t1, mut t2) = (conic.parameter(p1), conic.parameter(p2));
        let (mut start, mut end) = (v1, v2);
        if !same {
            std::mem::swap(&mut t1, &mut t2);
            std::mem::swap(&mut start, &mut end);
        }
        if t2 <= t1 {
            return Err(self.geometry.error(
                i,
                "the edge's vertices are in the wrong order along its curve",
            ));
        }
        let arc = conic.arc(t1, t2).map_err(self.kerr(i))?;
        let range = arc.domain();
        let cid = self.model.add_curve(CurveGeom::Nurbs(arc));
        let e = self
            .model
            .add_edge(cid, range, start, end)
            .map_err(self.kerr(i))?;
        // the arc's parameter is not the file's: the file's pcurves do not fit it
        let r = ReadEdge {
            edge: e,
            scale: f64::NAN,
            forward: same,
            curve_entity,
        };
        self.edges.insert(id, r);
        Ok(r)
    }

    /// The pcurves the file gives edge `e` on the surface `surface_id`, mapped into the
    /// kernel's parameters (the 3D curve's parameter scale, the cone's v along its
    /// generatrix, angles in radians); those that stray from the edge are dropped.
    fn file_pcurves(
        &self,
        e: &ReadEdge,
        surface_id: u64,
        surface: &SurfaceGeom,
        i: &Instance,
        tol: f64,
    ) -> Result<Vec<Pcurve>, IoError> {
        // an edge whose curve is not parametrized like the file's (a conic arc)
        if !e.scale.is_finite() {
            return Ok(Vec::new());
        }
        let sc = self.geometry.get(i, e.curve_entity)?;
        let name = sc.records[0].0.as_str();
        if !matches!(name, "SURFACE_CURVE" | "SEAM_CURVE") || sc.is_complex() {
            return Ok(Vec::new());
        }
        let p = self.geometry.simple(sc, name, 4)?;
        let edge = self.model.edge(e.edge).map_err(self.kerr(i))?;
        let curve = self.model.curve(edge.curve).map_err(self.kerr(i))?;
        let range = edge.range;
        let scale = e.scale;
        let au = self.geometry.angle_unit;
        let (su, sv) = match surface {
            SurfaceGeom::Plane(_) | SurfaceGeom::Nurbs(_) => (1.0, 1.0),
            SurfaceGeom::Cylinder(_) => (au, 1.0),
            SurfaceGeom::Cone(c) => (au, 1.0 / c.semi_angle().cos()),
            SurfaceGeom::Sphere(_) | SurfaceGeom::Torus(_) => (au, au),
        };
        let map = |q: DVec2| DVec2::new(q.x * su, q.y * sv);
        let mut out = Vec::new();
        for g in self.geometry.list(sc, &p[2], "the associated geometry")? {
            let pi = self
                .geometry
                .get(sc, self.geometry.reference(sc, g, "a pcurve")?)?;
            if pi.records[0].0 != "PCURVE" || pi.is_complex() {
                continue;
            }
            let pp = self.geometry.simple(pi, "PCURVE", 3)?;
            if self.geometry.reference(pi, &pp[1], "the basis surface")? != surface_id {
                continue;
            }
            let rep = self.geometry.get(
                pi,
                self.geometry.reference(pi, &pp[2], "the representation")?,
            )?;
            let rp = self
                .geometry
                .simple(rep, "DEFINITIONAL_REPRESENTATION", 3)?;
            let Some(first) = self.geometry.list(rep, &rp[1], "the items")?.first() else {
                continue;
            };
            // the file's parameter is t / scale
            let step_domain = (range.0 / scale, range.1 / scale);
            let Some(c2) = self.geometry.curve2(
                self.geometry.reference(rep, first, "a 2D curve")?,
                rep,
                step_domain,
            )?
            else {
                continue;
            };
            let mapped = match c2 {
                Pcurve::Line(l) => Pcurve::line(map(l.origin()), map(l.direction()) / scale, range),
                Pcurve::Circle(k) if su == 1.0 && sv == 1.0 => {
                    Pcurve::circle(k.center(), k.radius(), k.phase(), k.rate() / scale, range)
                }
                Pcurve::Circle(_) => continue,
                Pcurve::Nurbs(n) => {
                    let (a, b) = n.domain();
                    n.map_points(map)
                        .and_then(|c| c.reparametrized(a * scale, b * scale))
                        .map(Pcurve::Nurbs)
                }
            }
            .map_err(self.kerr(pi))?;
            let Some(mapped) = self.onto_range(mapped, curve, range, sc.id) else {
                continue;
            };
            if pcurves::deviation(surface, curve, &mapped, range) <= tol {
                out.push(mapped);
            }
        }
        Ok(out)
    }

    /// A file's B-spline pcurve over exactly its edge's range: writers round the two
    /// apart (1e-9 is common), so ends that differ by no more than the parameter step
    /// that moves the edge's curve by the tolerance are moved onto the range (a
    /// repair); a pcurve that falls short by more is no pcurve of the edge (`None`).
    fn onto_range(
        &self,
        p: Pcurve,
        curve: &CurveGeom,
        range: (f64, f64),
        id: u64,
    ) -> Option<Pcurve> {
        let Pcurve::Nurbs(n) = &p else { return Some(p) };
        let (a, b) = n.domain();
        if (a, b) == range {
            return Some(p);
        }
        let tol = self.model.tolerance().get();
        let slack = |t: f64| {
            let speed = curve
                .derivatives2(t)
                .map_or(f64::INFINITY, |d| d[1].length());
            (tol / speed).min(1e-6 * (range.1 - range.0))
        };
        if (a - range.0).abs() <= slack(range.0) && (b - range.1).abs() <= slack(range.1) {
            self.repaired(PCURVE_DOMAIN_MOVED, id);
            n.reparametrized(range.0, range.1).ok().map(Pcurve::Nurbs)
        } else if a <= range.0 && b >= range.1 {
            Some(p)
        } else {
            None
        }
    }

    /// How far a pcurve read or fitted may stray from its edge: the model tolerance (the
    /// kernel checks every pcurve against it).
    fn accept_tolerance(&self) -> f64 {
        self.model.tolerance().get()
    }

    /// The candidate pcurves of edge `e` on the face's surface: the exact one where
    /// there is a closed form, else the file's (two for a seam), else a projection; and,
    /// for an edge that lies off the surface by more than the model's tolerance (but
    /// within [`EDGE_OFF_FACE_LIMIT`] times it), the tolerance the edge needs.
    fn pcurves(
        &self,
        e: &ReadEdge,
        surface_id: u64,
        surface: &SurfaceGeom,
        i: &Instance,
    ) -> Result<(Vec<Pcurve>, Option<f64>), IoError> {
        let edge = self.model.edge(e.edge).map_err(self.kerr(i))?;
        let curve = self.model.curve(edge.curve).map_err(self.kerr(i))?;
        let range = edge.range;
        let tol = self.accept_tolerance().max(edge.tolerance);
        let exact = pcurves::affine_pcurve(surface, curve, range, tol)
            .or_else(|| pcurves::plane_circle(surface, curve, range))
            .or_else(|| pcurves::plane_nurbs(surface, curve))
            .filter(|p| pcurves::deviation(surface, curve, p, range) <= tol);
        if let Some(p) = exact {
            return Ok((vec![p], None));
        }
        let from_file = self.file_pcurves(e, surface_id, surface, i, tol)?;
        if !from_file.is_empty() {
            return Ok((from_file, None));
        }
        let fit = 0.5 * self.fit_tolerance.unwrap_or(tol).min(tol);
        // an edge off this surface by more than the tolerance, but within the limit, keeps
        // a tolerance of its own that covers the distance (with a margin for what 17
        // samples miss), as the writer's kernel did: the surface's nearest points, else
        // the file's pcurve within the limit
        let limit = EDGE_OFF_FACE_LIMIT * self.accept_tolerance();
        let projected = pcurves::projected_pcurve(surface, curve, range, fit, limit)
            .map(|p| (pcurves::deviation(surface, curve, &p, range), p))
            .map_err(|e| match e {
                knotwork::Error::NoPcurve { why } => why,
                other => other.to_string(),
            });
        let (p, off) = match projected {
            Ok((d, p)) if d <= tol => (p, None),
            Ok((d, p)) if d <= limit => (p, Some(d * EDGE_OFF_FACE_MARGIN)),
            projected => {
                let from_file = self.file_pcurves(e, surface_id, surface, i, limit)?;
                if !from_file.is_empty() {
                    let d = from_file
                        .iter()
                        .map(|p| pcurves::deviation(surface, curve, p, range))
                        .fold(0.0, f64::max);
                    return Ok((from_file, (d > tol).then_some(d * EDGE_OFF_FACE_MARGIN)));
                }
                let why = match projected {
                    Err(why) => why,
                    Ok((d, _)) => format!("the curve is {d:.3e} away from the surface"),
                };
                // an edge off its surface by more than the limit, most likely
                return Err(IoError::Entity {
                    path: self.geometry.path.to_string(),
                    id: i.id,
                    line: i.line,
                    message: format!("no pcurve for the edge: {why}"),
                    fault: EntityFault::OffFace,
                });
            }
        };
        // on a closed B-spline surface, a pcurve along the seam has a twin a "period"
        // over: both are candidates, and the loop picks
        let mut out = vec![p.clone()];
        if let SurfaceGeom::Nurbs(n) = surface {
            let ((u0, u1), (v0, v1)) = n.domain();
            let (pu, pv) = surface.seam_periods(tol);
            let (lo, hi) = pcurves::pcurve_box(&p, range).map_err(self.kerr(i))?;
            let on = |a: f64, b: f64, x: f64, span: f64| {
                (a - x).abs() <= 1e-9 * span && (b - x).abs() <= 1e-9 * span
            };
            let twin = if pu.is_some() && on(lo.x, hi.x, u0, u1 - u0) {
                Some(DVec2::new(u1 - u0, 0.0))
            } else if pu.is_some() && on(lo.x, hi.x, u1, u1 - u0) {
                Some(DVec2::new(u0 - u1, 0.0))
            } else if pv.is_some() && on(lo.y, hi.y, v0, v1 - v0) {
                Some(DVec2::new(0.0, v1 - v0))
            } else if pv.is_some() && on(lo.y, hi.y, v1, v1 - v0) {
                Some(DVec2::new(0.0, v0 - v1))
            } else {
                None
            };
            if let Some(d) = twin {
                out.push(p.translated(d).map_err(self.kerr(i))?);
            }
        }
        Ok((out, off))
    }

    /// Points along every edge of a face's bounds (which reads the edges).
    fn bound_points(&mut self, bounds: &Param, i: &'a Instance) -> Result<Vec<DVec3>, IoError> {
        let mut out = Vec::new();
        for b in self.geometry.list(i, bounds, "the bounds")? {
            let bi = self
                .geometry
                .get(i, self.geometry.reference(i, b, "a bound")?)?;
            let bp = self.geometry.simple(bi, bi.records[0].0.as_str(), 3)?;
            let li = self
                .geometry
                .get(bi, self.geometry.reference(bi, &bp[1], "the loop")?)?;
            if li.records[0].0 != "EDGE_LOOP" {
                continue;
            }
            let lp = self.geometry.simple(li, "EDGE_LOOP", 2)?;
            for oe in self.geometry.list(li, &lp[1], "the edges")? {
                let oi = self
                    .geometry
                    .get(li, self.geometry.reference(li, oe, "an oriented edge")?)?;
                let op = self.geometry.simple(oi, "ORIENTED_EDGE", 5)?;
                let e = self.edge(self.geometry.reference(oi, &op[3], "the edge")?, oi)?;
                let edge = self.model.edge(e.edge).map_err(self.kerr(oi))?;
                let c = self.model.curve(edge.curve).map_err(self.kerr(oi))?;
                for k in 0..=16 {
                    let t = knotwork::math::sample_param(edge.range.0, edge.range.1, k, 16);
                    out.push(c.point(t).map_err(self.kerr(oi))?);
                }
            }
        }
        Ok(out)
    }

    fn face(&mut self, id: u64, from: &Instance) -> Result<FaceId, IoError> {
        let f = self.read_face(id, from)?;
        self.progress.face_built();
        Ok(f)
    }

    fn read_face(&mut self, id: u64, from: &Instance) -> Result<FaceId, IoError> {
        let i = self.geometry.get(from, id)?;
        let kind = i.records[0].0.as_str();
        if kind != "ADVANCED_FACE" && kind != "FACE_SURFACE" {
            return Err(self
                .geometry
                .error(i, format!("expected a face, found {kind}")));
        }
        let p = self.geometry.simple(i, kind, 4)?;
        let surface_id = self.geometry.reference(i, &p[2], "the surface")?;
        let (surface, file_params) = if self.geometry.is_swept(surface_id, i)? {
            let points = self.bound_points(&p[1], i)?;
            self.geometry.swept_surface(surface_id, i, &points)?
        } else {
            (self.geometry.surface(surface_id, i)?, true)
        };
        // pcurves are looked up by their surface's entity; none fit a re-parametrized one
        let pcurve_surface = if file_params { surface_id } else { 0 };
        let same = matches!(&p[3], Param::Enum(e) if e == "T");
        let periods = surface.periods();
        let bounds = self.geometry.list(i, &p[1], "the bounds")?;
        let mut loops: Vec<(bool, Vec<Coedge>)> = Vec::new();
        for b in bounds {
            let bi = self
                .geometry
                .get(i, self.geometry.reference(i, b, "a bound")?)?;
            let kind = bi.records[0].0.as_str();
            if kind != "FACE_BOUND" && kind != "FACE_OUTER_BOUND" {
                return Err(self
                    .geometry
                    .error(bi, format!("expected a face bound, found {kind}")));
            }
            let bp = self.geometry.simple(bi, kind, 3)?;
            let bound_forward = matches!(&bp[2], Param::Enum(e) if e == "T");
            let li = self
                .geometry
                .get(bi, self.geometry.reference(bi, &bp[1], "the loop")?)?;
            if li.records[0].0 == "VERTEX_LOOP" && bounds.len() > 1 {
                // a point beside other bounds (OCCT marks a pole of a sphere less a cap
                // so): it bounds nothing, the other loops bound the face
                self.repaired(VERTEX_BOUND_DROPPED, li.id);
                continue;
            }
            if li.records[0].0 == "VERTEX_LOOP" {
                // a closed surface bounded by a point: all of a sphere
                if !matches!(surface, SurfaceGeom::Sphere(_)) {
                    return Err(self.geometry.error(
                        li,
                        "a vertex loop bounds only a whole sphere here (one bound on a sphere)",
                    ));
                }
                let (f, _) = faces::add_closed_box_face(
                    &mut self.model,
                    surface,
                    ((0.0, TAU), (-FRAC_PI_2, FRAC_PI_2)),
                )
                .map_err(self.kerr(i))?;
                self.model
                    .set_face_reversed(f, !same)
                    .map_err(self.kerr(i))?;
                return Ok(f);
            }
            let lp = self.geometry.simple(li, "EDGE_LOOP", 2)?;
            let mut uses = Vec::new();
            for oe in self.geometry.list(li, &lp[1], "the edges")? {
                let oi = self
                    .geometry
                    .get(li, self.geometry.reference(li, oe, "an oriented edge")?)?;
                let op = self.geometry.simple(oi, "ORIENTED_EDGE", 5)?;
                let forward = matches!(&op[4], Param::Enum(e) if e == "T");
                let id = self.geometry.reference(oi, &op[3], "the edge")?;
                let e = self.edge(id, oi)?;
                let (cands, off) = self.pcurves(&e, pcurve_surface, &surface, oi)?;
                if let Some(distance) = off {
                    self.model
                        .widen_edge_tolerance(e.edge, distance)
                        .map_err(self.kerr(oi))?;
                    self.repaired(EDGE_TOLERANCE_WIDENED, id);
                }
                uses.push((e.edge, forward != e.forward, cands));
            }
            // loops run counter-clockwise about the face's normal (outer); in the
            // surface's uv that is reversed when the face is
            let flip = |uses: &mut Vec<(EdgeId, bool, Vec<Pcurve>)>| {
                uses.reverse();
                for u in uses.iter_mut() {
                    u.1 = !u.1;
                }
            };
            // a band round a periodic surface (a seam used twice) whose bound is marked
            // reversed may be OCCT's: its flag was written for a reversed wire whose
            // seam uses swap pcurves with it, so the loop as listed is the band's, and
            // the flag would make it the rest of the surface (kept to try below)
            let band_as_listed = (bound_forward != same
                && periods.0.is_some()
                && uses
                    .iter()
                    .any(|u| uses.iter().filter(|w| w.0 == u.0).count() == 2))
            .then(|| uses.clone());
            if bound_forward != same {
                flip(&mut uses);
            }
            let mut coedges = self.resolve(uses, &surface, li)?;
            if periods != (None, None) {
                self.close_periodic(&mut coedges, &surface, li)?;
            }
            // such a band that runs clockwise with the flag is read as listed
            if let Some(listed) = band_as_listed {
                if self.area_u_dv(&coedges, li)? < 0.0 {
                    let mut again = self.resolve(listed, &surface, li)?;
                    self.close_periodic(&mut again, &surface, li)?;
                    if self.area_u_dv(&again, li)? > 0.0 {
                        coedges = again;
                        self.repaired(BAND_FLAG_IGNORED, li.id);
                    }
                }
            }
            let coedges = self.insert_poles(coedges, &surface, li)?;
            loops.push((kind == "FACE_OUTER_BOUND", coedges));
        }
        if loops.is_empty() {
            return Err(self.geometry.error(i, "a face without bounds"));
        }
        if periods != (None, None) && self.join_wrapping_loops(&mut loops, &surface, i)? {
            // the joined loop is the outer one
            for l in loops.iter_mut().skip(1) {
                l.0 = false;
            }
        }
        if self.add_natural_outer_loop(&mut loops, &surface, periods, i)? {
            self.repaired(NATURAL_BOUNDARY_ADDED, i.id);
        }
        // the outer loop: the one marked, or the one enclosing the largest area
        let areas: Vec<f64> = loops.iter().map(|(_, l)| self.loop_area(l)).collect();
        let widest = |key: &dyn Fn(f64) -> f64| {
            (0..areas.len())
                .max_by(|&x, &y| key(areas[x]).total_cmp(&key(areas[y])))
                .unwrap_or(0)
        };
        let outer = if periods == (None, None) {
            // in a plane of parameters the outer loop is the one round the others, the
            // largest, however the file winds or marks it
            widest(&|a: f64| a.abs())
        } else {
            match loops.iter().position(|(o, _)| *o) {
                Some(k) => k,
                None => widest(&|a: f64| a),
            }
        };
        if periods == (None, None) {
            // holes run clockwise; a file that winds one like the outer loop is read the
            // other way round
            for (k, (_, l)) in loops.iter_mut().enumerate() {
                if k != outer && areas[k] > 0.0 {
                    l.reverse();
                    for c in l.iter_mut() {
                        c.reversed = !c.reversed;
                    }
                    self.repaired(HOLE_REVERSED, i.id);
                }
            }
        }
        if periods != (None, None) {
            let b = self.shift_loop(&mut loops[outer].1, periods, None, i)?;
            for (k, (_, l)) in loops.iter_mut().enumerate() {
                if k != outer {
                    self.shift_loop(l, periods, Some(b), i)?;
                }
            }
        }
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
        let outer_id = outer_id.ok_or_else(|| self.geometry.error(i, "no outer loop"))?;
        self.model
            .add_face(sid, outer_id, ids, !same)
            .map_err(self.kerr(i))
    }
}

impl Reader<'_> {
    /// Whether a B-spline curve ends where it starts (within the tolerance).
    fn is_closed(&self, n: &knotwork::nurbs::NurbsCurve3) -> bool {
        let (a, b) = n.domain();
        match (n.point(a), n.point(b)) {
            (Ok(p), Ok(q)) => (p - q).length() <= self.model.tolerance().get(),
            _ => false,
        }
    }
}

/// The part of a closed curve from `t1` to its end followed by the part from its start
/// to `t2` (`t2 <= t1`), as one curve over `[t1, b + (t2 - a)]`: the pieces joined where
/// the curve closes (their knots there at multiplicity `degree`, the second piece's
/// weights scaled to meet the first's).
fn through_seam(
    n: &knotwork::nurbs::NurbsCurve3,
    t1: f64,
    t2: f64,
) -> knotwork::Result<knotwork::nurbs::NurbsCurve3> {
    let n = n.clamped()?;
    let (a, b) = n.domain();
    let tail = if t1 > a { n.split(t1)?.1 } else { n.clone() };
    let head = if t2 < b { n.split(t2)?.0 } else { n.clone() };
    let head = head.reparametrized(b, b + (t2 - a))?;
    let p = n.degree();
    let (k1, k2) = (tail.knots().as_slice(), head.knots().as_slice());
    // both pieces are clamped at the seam: b appears p + 1 times at each side
    let mut knots = k1[..k1.len() - 1].to_vec();
    knots.extend_from_slice(&k2[p + 1..]);
    let mut points = tail.control_points().to_vec();
    points.extend_from_slice(&head.control_points()[1..]);
    let weights = (tail.is_rational() || head.is_rational()).then(|| {
        let (w1, w2) = (tail.weights(), head.weights());
        let s = w1[w1.len() - 1] / w2[0];
        let mut w = w1;
        w.extend(head.weights()[1..].iter().map(|x| x * s));
        w
    });
    knotwork::nurbs::NurbsCurve3::new(p, knots, points, weights)
}

impl Reader<'_> {
    /// A loop's signed area in uv (positive counter-clockwise).
    fn loop_area(&self, l: &[Coedge]) -> f64 {
        let uses: Vec<_> = l
            .iter()
            .map(|c| {
                let r = self
                    .model
                    .edge(c.edge)
                    .map(|e| e.range)
                    .unwrap_or((0.0, 1.0));
                knotwork::topology::PcurveUse {
                    curve: &c.pcurve,
                    range: r,
                    reversed: c.reversed,
                }
            })
            .collect();
        knotwork::topology::loop_signed_area(&uses)
    }
}

/// A body read where its representation puts it.
enum Body {
    Solids(Vec<SolidId>),
    Shells(Vec<ShellId>),
}

/// An edge as read: the kernel edge, its curve's parameter scale, whether the kernel
/// edge runs like the file's (from its first vertex to its second), and the file's
/// curve entity (whose `SURFACE_CURVE` lists the pcurves).
#[derive(Debug, Clone, Copy)]
struct ReadEdge {
    edge: EdgeId,
    scale: f64,
    forward: bool,
    curve_entity: u64,
}
