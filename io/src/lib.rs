//! File formats for knotwork. This crate reads and writes files; the kernel knows
//! nothing of them.
//!
//! - [`json`]: the JSON forms of curves, surfaces and models (`docs/format.md`).
//! - [`bpt`]: Bezier patch files (Newell's teapot format).
//! - [`step`]: STEP AP203/AP214/AP242 files, read and written (`docs/step.md`).
//! - [`mesh`]: mesh export (STL, OBJ, PLY, glb).
//! - [`render`]: pictures of models, surfaces and curves (PNG, SVG).
//! - [`units`]: the length units a model's numbers are in.
//! - [`atomic`]: writing a file so that readers never see a half-written one.

#![warn(missing_docs)]

pub mod atomic;
pub mod bpt;
mod error;
pub mod json;
pub mod mesh;
pub mod render;
pub mod step;
pub mod units;

pub use error::{EntityFault, IoError};
