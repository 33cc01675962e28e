//! Layer 5: B-rep topology. An arena (`Model`) owns vertices, edges, loops, faces, shells
//! and solids, referred to by typed ids; each coedge (a use of an edge by a face's loop)
//! carries the edge's curve in that face's parameter plane (its pcurve).
//!

mod bbox;
mod builders;
mod check;
mod components;
mod ids;
mod mass;
mod model;
mod placed;
mod profile_solids;
mod sew;
mod trim;
mod trimmed;

pub use bbox::BoundingBox;
pub use check::ShellProblem;
pub use ids::{CurveId, EdgeId, FaceId, LoopId, ShellId, SolidId, SurfaceId, VertexId};
pub use model::{Coedge, Counts, Edge, Face, GeometryCounts, Loop, Model, Shell, Solid, Vertex};
pub use sew::SewReport;
pub use trim::{classify_in_loops, loop_signed_area, Classification, PcurveUse};
