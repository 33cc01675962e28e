//! A tolerance that is finite and strictly positive by construction.

use crate::{Error, Result};

/// A length (or relative) tolerance. Invariant: finite and `> 0`.
///
/// ```
/// use knotwork::math::Tolerance;
/// assert!(Tolerance::new(1e-9).is_ok());
/// assert!(Tolerance::new(-1.0).is_err());
/// assert!(Tolerance::new(f64::NAN).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Tolerance(f64);

impl Tolerance {
    /// The default modelling tolerance for lengths, 1e-7 (OCCT's Precision::Confusion).
    pub const CONFUSION: Tolerance = Tolerance(1e-7);
    /// The tolerance below which two parameter values are taken as equal.
    pub const PARAMETRIC: Tolerance = Tolerance(1e-12);

    /// Validates `value`: it must be finite and strictly positive.
    pub fn new(value: f64) -> Result<Self> {
        if value.is_finite() && value > 0.0 {
            Ok(Tolerance(value))
        } else {
            Err(Error::InvalidTolerance { value })
        }
    }

    /// The tolerance as a number.
    pub fn get(self) -> f64 {
        self.0
    }
}
