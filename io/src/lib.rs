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
//!
//! Read a model, measure it with the kernel, write it as STEP:
//!
//! ```
//! use knotwork::topology::mass;
//! let text = r#"{"type": "model", "version": 1, "units": "mm", "tolerance": 1e-7,
//!   "features": [{"type": "sphere_solid", "radius": 2,
//!                 "frame": {"origin": [0, 0, 0], "z": [0, 0, 1], "x": [1, 0, 0]}}]}"#;
//! let (model, units) = knotwork_io::json::parse_model(text, "ball.json")?;
//! let shell = model.solid(model.solids()[0])?.shells[0];
//! let volume = mass::shell_volume(&model, shell)?;
//! assert!((volume - 32.0 / 3.0 * std::f64::consts::PI).abs() < 1e-9);
//! let options = knotwork_io::step::WriteOptions {
//!     units,
//!     name: "ball".into(),
//!     timestamp: "2026-12-24T00:00:00".into(),
//! };
//! let bodies = knotwork_io::step::Bodies::all(&model);
//! let step = knotwork_io::step::write_step(&model, &bodies, &options)?;
//! assert!(step.contains("SPHERICAL_SURFACE"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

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
