//! knotwork: a boundary-representation CAD kernel with trimmed NURBS.
//!
//! Layers, bottom-up; a layer uses only those before it, and the test `layers` checks
//! it:
//! - [`error`]: the typed errors every layer returns;
//! - [`math`]: tolerances, control-point spaces, quadrature, small solves;
//! - [`mesh`]: indexed triangle meshes (shared positions, groups of triangles with
//!   their normals), their edge use, area and volume, whatever made them;
//! - [`nurbs`]: knot vectors, basis functions, curves and surfaces over homogeneous
//!   points, and the knot and degree algorithms;
//! - [`subdivision`]: subdivision curves (Chaikin, four-point), checked against the
//!   NURBS core;
//! - [`geometry`]: analytic surfaces and curves, the surface a face lies on and the curve
//!   an edge lies on, pcurves, frames, exact conics, closest points, differential
//!   geometry;
//! - [`construct`]: ruled, revolved, extruded, Coons, swept and lofted surfaces;
//! - [`topology`]: the B-rep arena (vertices, edges, loops, faces, shells, solids), trim
//!   loops, checks, and the operations on it (primitives, sweeps, mass properties,
//!   sewing);
//! - [`implicit`]: implicit solids (fields of signed distances, blends and blobs, compiled
//!   to tapes evaluated in batches and over intervals) and the meshers for them;
//! - [`tessellate`]: watertight meshes of faces, shells and solids;
//! - [`boolean`]: Boolean operations on solids (union, difference, intersection).
//!
//! The kernel does no I/O.

#![warn(missing_docs)]

pub mod boolean;
pub mod construct;
pub mod error;
pub mod geometry;
pub mod implicit;
pub mod math;
pub mod mesh;
pub mod nurbs;
pub mod subdivision;
pub mod tessellate;
pub mod topology;

pub use error::{Direction, Error, Result, TrimError};
