//! Layer 1: validated tolerances, control-point vector spaces, small dense solves.

mod binomial;
mod control_point;
mod periodic;
mod quadrature;
mod sample;
mod solve;
#[cfg(test)]
pub(crate) mod stream;
mod sweep;
mod tolerance;

pub use binomial::binomial;
pub use control_point::{ControlPoint, Homogeneous};
pub use periodic::nearest_turn;
pub use quadrature::{gauss_legendre, gauss_legendre_rule};
pub use sample::sample_param;
pub use solve::{solve_banded, solve_dense};
pub use sweep::{overlapping_boxes, BoxCorner};
pub use tolerance::Tolerance;

pub use glam::{DMat3, DVec2, DVec3, DVec4};
