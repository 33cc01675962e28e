//! Layer 7: Boolean operations on solids, staged as OCCT's Boolean component is: first
//! everything is intersected, in increasing dimension, into one shared store, then faces
//! are split along the section edges, classified and selected per operation. The closed
//! forms the intersection stages use are in [`crate::geometry`]
//! ([`crate::geometry::intersect_surfaces`], [`crate::geometry::intersect_curve_surface`]).
//!
//! - [`broad_phase`]: which faces of two sets can meet, by boxes that surely hold them;
//! - [`section`]: the section edges of two faces, bounded by both faces' trims;
//! - [`paves`]: the shared store: every section end placed once as a vertex, and the
//!   parameters where operand edges are split.

pub mod broad_phase;
pub mod paves;
pub mod section;
