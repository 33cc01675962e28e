//! knotwork: a boundary-representation CAD kernel with trimmed NURBS.
//!
//! Layers (lower never imports higher): [`math`] (tolerances, control-point spaces,
//! solves), [`nurbs`] (knot vectors, basis functions, curves and surfaces over
//! homogeneous points), [`geometry`] (analytic surfaces, conics, closest points,
//! differential geometry), [`construct`] (ruled, revolved, extruded, Coons surfaces).
//! The kernel does no I/O.

pub mod construct;
pub mod error;
pub mod geometry;
pub mod math;
pub mod nurbs;
pub mod tessellate;
pub mod topology;

pub use error::{Direction, Error, Result};
