//! Layer 5 (beside topology): implicit solids, their fields and the meshers that turn
//! them into [`Mesh`](crate::mesh::Mesh)es.
//!
//! A solid is where a scalar [`Field`] is negative. Fields are [`Expr`]essions over the
//! coordinates (a DAG with shared subexpressions) built from signed distance
//! [`primitives`], blobby and algebraic fields, and the operators of implicit modelling
//! (min and max, smooth blends, morphs, affine maps, offsets); a field says whether its
//! value is an exact distance, a bound, or only a sign. A field compiles to a [`Tape`],
//! which an [`Evaluator`] runs over batches of points (values and gradients) and over
//! boxes (intervals, which also prune the min and max a box cannot change).
//!
//! ```
//! use knotwork::implicit::{primitives, Field, Tape};
//! use knotwork::math::DVec3;
//! let part = Field::difference(&[
//!     primitives::cuboid(DVec3::ZERO, DVec3::new(20.0, 20.0, 10.0))?,
//!     primitives::cylinder(DVec3::new(10.0, 10.0, -1.0), DVec3::new(10.0, 10.0, 11.0), 3.0)?,
//! ])?;
//! let tape = Tape::new(&part.expr);
//! assert!(tape.value(DVec3::new(1.0, 1.0, 1.0)) < 0.0);
//! assert!(tape.value(DVec3::new(10.0, 10.0, 5.0)) > 0.0);
//! # Ok::<(), knotwork::Error>(())
//! ```

mod cell_patches;
mod collapse;
mod dual_contouring;
mod eval;
mod expr;
mod field;
mod grid;
mod interval;
mod marching_cubes;
mod meshing;
pub mod primitives;
mod qef;
mod tape;

pub use eval::{Dual, Evaluator, BATCH};
pub use expr::{Expr, Falloff};
pub use field::{Distance, Field};
pub use grid::{Grid, MAX_DEPTH};
pub use interval::Interval;
pub use meshing::{mesh, ImplicitMesh, Method, COLLAPSE};
pub use tape::Tape;
