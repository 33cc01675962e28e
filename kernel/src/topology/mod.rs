//! Layer 5: B-rep topology. An arena (`Model`) owns vertices, edges, loops, faces, shells
//! and solids, referred to by typed ids; each coedge (a use of an edge by a face's loop)
//! carries the edge's curve in that face's parameter plane (its pcurve).
//!
//! The arena keeps storage, ids and validation; each operation is a module of functions
//! taking the model: [`primitives`], [`faces`], [`sweeps`], [`placed`] and [`sew`] add
//! to it, [`mass`], [`bbox`], [`check`] and [`components`] measure and inspect it.

pub mod bbox;
pub mod check;
pub mod components;
pub mod faces;
mod generatrix;
mod ids;
pub mod mass;
mod model;
pub mod placed;
pub mod primitives;
pub mod sew;
pub mod sweeps;
mod trim;

pub use bbox::BoundingBox;
pub use check::ShellProblem;
pub use ids::{CurveId, EdgeId, FaceId, LoopId, ShellId, SolidId, SurfaceId, VertexId};
pub use model::{Coedge, Counts, Edge, Face, GeometryCounts, Loop, Model, Shell, Solid, Vertex};
pub use sew::SewReport;
pub use trim::{classify_in_loops, loop_signed_area, Classification, PcurveUse};
pub(crate) use trim::{classify_in_polylines, loop_points, point_segment_distance};
