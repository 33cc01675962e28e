//! The JSON forms of knotwork geometry (documented in `docs/format.md`).
//!
//! Numbers are written in the shortest form that reads back to the same f64 and are read
//! with correct rounding, so a write-read cycle is bit-exact.

mod geometry;

pub use geometry::{parse_geometry, read_geometry, to_json, Geometry, GeometryDoc};
