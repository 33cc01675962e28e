//! Layer 4: surface constructors. Exact where mathematics allows (ruled, revolved,
//! extruded, bilinear, Coons, Hermite); approximations report their measured error.

mod bilinear;
mod compat;
mod coons;
mod extrude;
mod revolve;
mod ruled;

pub use bilinear::bilinear;
pub use compat::make_compatible;
pub use coons::coons;
pub use extrude::extrude;
pub use revolve::{revolve, Axis};
pub use ruled::ruled;
