//! Kernel model to STEP AP214 (ISO 10303-21 text, `AUTOMOTIVE_DESIGN` schema): the
//! product chain OCCT needs to import anything, units and uncertainty, solids as
//! `MANIFOLD_SOLID_BREP` (`BREP_WITH_VOIDS` with inner shells) in an
//! `ADVANCED_BREP_SHAPE_REPRESENTATION`, free shells in a `SHELL_BASED_SURFACE_MODEL`.
//!
//! Geometry keeps its kind: planes, cylinders, cones, spheres and tori as their STEP
//! entities, lines, circles and ellipses as theirs, NURBS as B-spline entities (rational
//! ones as complex instances with partial records in alphabetical order). Every edge is
//! an `EDGE_CURVE` on a `SURFACE_CURVE` (or `SEAM_CURVE` where one face uses it twice)
//! with one `PCURVE` per face use, parametrized like the 3D curve. Edges given only on a
//! surface (a trim edge, a side of a closed face) get their 3D curve exactly where it is
//! an iso-curve of a line, circle or B-spline, and by a fit within half the model
//! tolerance otherwise. Degenerate edges (poles) are left out, as STEP has no curve for
//! them; a face bounded by a seam alone (a whole sphere) gets a `VERTEX_LOOP`.
//!
//! REALs are written in their shortest form that reads back to the same f64, always
//! with a '.'.

mod geometry;
mod product;
mod tokens;
mod topology;

use crate::json::Units;
use crate::IoError;
use knotwork::construct::approximate_curve;
use knotwork::geometry::{CurveGeom, CurveOnSurface, Pcurve, SurfaceGeom};
use knotwork::geometry::{Ellipse, Frame};
use knotwork::math::Homogeneous;
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::nurbs::{NurbsCurve, NurbsCurve2, NurbsCurve3, NurbsSurface3};
use knotwork::topology::components;
use knotwork::topology::{EdgeId, FaceId, Model, ShellId, SolidId, SurfaceId, VertexId};
use knotwork::Direction;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use geometry::*;
use tokens::*;
use topology::*;

/// What goes into the file's header and how lengths are labelled.
#[derive(Debug, Clone, PartialEq)]
pub struct WriteOptions {
    /// The length unit of the model's coordinates.
    pub units: Units,
    /// The product's name (also the file name in the header).
    pub name: String,
    /// ISO 8601 time stamp for the header, e.g. `2026-12-12T10:00:00`.
    pub timestamp: String,
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions {
            units: Units::Mm,
            name: "knotwork part".into(),
            timestamp: "2026-01-01T00:00:00".into(),
        }
    }
}

/// The bodies a file holds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bodies {
    /// Solids written as `MANIFOLD_SOLID_BREP`s (with voids as `BREP_WITH_VOIDS`).
    pub solids: Vec<SolidId>,
    /// Shells written as surface models (open or closed, outside any solid).
    pub shells: Vec<ShellId>,
}

impl Bodies {
    /// Every solid of the model, and every shell no solid uses.
    pub fn all(model: &Model) -> Bodies {
        let (nshells, nsolids) = (model.counts().shells, model.counts().solids);
        let solids: Vec<SolidId> = (0..nsolids).map(SolidId::from_index).collect();
        let mut used = vec![false; nshells];
        for &s in &solids {
            if let Ok(s) = model.solid(s) {
                for sh in &s.shells {
                    if let Some(u) = used.get_mut(sh.index()) {
                        *u = true;
                    }
                }
            }
        }
        let shells = (0..nshells)
            .filter(|&k| !used[k])
            .map(ShellId::from_index)
            .collect();
        Bodies { solids, shells }
    }
}

/// Writes `bodies` of `model` as a STEP file's text.
///
/// ```
/// use knotwork_io::step::{read_step, write_step, Bodies, WriteOptions};
/// use knotwork_io::json::Units;
/// use knotwork::math::{DVec3, Tolerance};
/// use knotwork::topology::{primitives, Model};
/// let mut m = Model::new(Tolerance::new(1e-7)?);
/// primitives::add_box(&mut m, DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0))?;
/// let options = WriteOptions {
///     units: Units::Mm,
///     name: "box".into(),
///     timestamp: "2026-12-24T00:00:00".into(),
/// };
/// let text = write_step(&m, &Bodies::all(&m), &options)?;
/// assert!(text.starts_with("ISO-10303-21;"));
/// let back = read_step("box.step", &text)?;
/// assert_eq!((back.solids.len(), back.model.counts().faces), (1, 6));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_step(
    model: &Model,
    bodies: &Bodies,
    options: &WriteOptions,
) -> Result<String, IoError> {
    let mut w = Writer::new(model);
    w.header(options);
    w.data(bodies, options)?;
    Ok(w.out)
}

/// [`write_step`] to `path`, atomically (a temporary file renamed over the target).
pub fn write_step_file(
    path: &Path,
    model: &Model,
    bodies: &Bodies,
    options: &WriteOptions,
) -> Result<(), IoError> {
    let text = write_step(model, bodies, options)?;
    crate::atomic::write_atomic(path, text.as_bytes())
}

/// The text written so far and what of the model it holds, by entity id.
struct Writer<'m> {
    model: &'m Model,
    out: String,
    /// The id the next entity instance gets.
    next: u64,
    /// Scratch space for formatting REALs.
    real_buf: zmij::Buffer,
    surfaces: HashMap<SurfaceId, (u64, UvMap)>,
    vertices: HashMap<VertexId, u64>,
    edges: HashMap<EdgeId, u64>,
    uses: HashMap<EdgeId, Vec<EdgeUse>>,
    /// Whether each edge asked about is a pole (asked once per use otherwise).
    degenerate: HashMap<EdgeId, bool>,
    /// The model's faces on each surface, gathered when a sphere's seam is placed.
    faces_on: Option<HashMap<SurfaceId, Vec<FaceId>>>,
    ctx2d: u64,
}

fn unwritable(what: impl Into<String>, message: impl Into<String>) -> IoError {
    IoError::Unwritable {
        what: what.into(),
        message: message.into(),
    }
}

fn kernel(what: String) -> impl Fn(knotwork::Error) -> IoError {
    move |e| unwritable(what.clone(), e.to_string())
}

impl<'m> Writer<'m> {
    fn new(model: &'m Model) -> Self {
        Writer {
            model,
            out: String::new(),
            next: 1,
            real_buf: zmij::Buffer::new(),
            surfaces: HashMap::new(),
            vertices: HashMap::new(),
            edges: HashMap::new(),
            uses: HashMap::new(),
            degenerate: HashMap::new(),
            faces_on: None,
            ctx2d: 0,
        }
    }
}
