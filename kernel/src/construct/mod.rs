//! Layer 4: surface constructors. Exact where mathematics allows (ruled, revolved,
//! extruded, bilinear, Coons, Hermite, loft); approximations (sweep, parametric curves)
//! report their measured error.

mod approximate;
mod bilinear;
mod compat;
mod coons;
mod extrude;
mod hermite;
mod loft;
mod parametric;
mod revolve;
mod ruled;
mod sweep;

pub use approximate::{approximate_curve, Approximation};
pub use bilinear::bilinear;
pub use compat::make_compatible;
pub use coons::coons;
pub use extrude::extrude;
pub use hermite::{ferguson_surface, hermite_patch, HermiteCorner};
pub use loft::loft;
pub use parametric::ParametricCurve;
pub use revolve::{revolve, Axis};
pub use ruled::ruled;
pub use sweep::{sweep, FrameRule, SweepReport};
