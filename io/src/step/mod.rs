//! STEP (ISO 10303-21) files, `docs/step.md`: [`read_step`] builds a B-rep from an AP203,
//! AP214 or AP242 file, listing every repair it makes; [`write_step`] writes a model as
//! an AP214 file that OCCT imports clean. [`part21`] is the exchange-structure parser
//! both stand on (entity instances with their lines).
//!
//! Inside: `geometry` maps geometry entities to kernel curves and surfaces (`conics` the
//! unbounded ones), `pcurves` finds curves in a face's parameter plane, `read` builds the
//! B-rep and `write` writes one.

mod conics;
mod geometry;
pub mod part21;
mod read;
mod write;

pub use read::{
    read_step, read_step_with_progress, Repair, StepModel, DEFAULT_UNCERTAINTY, MAX_REPAIR_IDS,
};
pub use write::{write_step, write_step_file, Bodies, WriteOptions};

/// The kinds of repair the reader makes, as [`Repair::what`] names them.
pub mod repair_kinds {
    pub use super::read::{
        BAND_FLAG_IGNORED, BODY_UNPLACED, CLOSED_SURFACE_MODEL, EDGE_TOLERANCE_WIDENED,
        HOLE_REVERSED, LENGTHS_SCALED, NATURAL_BOUNDARY_ADDED, PCURVE_DOMAIN_MOVED, SEAM_CROSSED,
        SHELL_SPLIT, VERTEX_BOUND_DROPPED,
    };
}
