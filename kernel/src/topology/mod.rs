//! Layer 5: B-rep topology. An arena (`Model`) owns vertices, edges, loops, faces, shells
//! and solids, referred to by typed ids; each coedge (a use of an edge by a face's loop)
//! carries the edge's curve in that face's parameter plane (its pcurve).
//!
//! This is the first step of the B-rep issue: the arena, the geometry a face or edge can
//! sit on, trim loops in uv with their validation, faces on a surface's natural boundary,
//! and point-in-face classification.

mod bbox;
mod builders;
mod check;
mod components;
mod geom;
mod ids;
mod mass;
mod model;
mod pcurve;
mod placed;
mod profile_solids;
mod sew;
mod trim;
mod trimmed;

pub use bbox::BoundingBox;
pub use check::ShellProblem;
pub use geom::{CurveGeom, CurveOnSurface, SurfaceGeom};
pub use ids::{CurveId, EdgeId, FaceId, LoopId, ShellId, SolidId, SurfaceId, VertexId};
pub use model::{Coedge, Counts, Edge, Face, GeometryCounts, Loop, Model, Shell, Solid, Vertex};
pub use pcurve::Pcurve;
pub use sew::SewReport;
pub use trim::{classify_in_loops, loop_signed_area, Classification, PcurveUse, TrimError};
