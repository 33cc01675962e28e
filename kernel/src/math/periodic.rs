//! Periodic parameters: the copy of an angle nearest a reference.

/// `x` moved by whole periods to within half a period of `near` (`None`: not periodic,
/// `x` unchanged).
pub fn nearest_turn(x: f64, near: f64, period: Option<f64>) -> f64 {
    match period {
        Some(p) => x + ((near - x) / p).round() * p,
        None => x,
    }
}
