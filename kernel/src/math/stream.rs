//! A pseudo-random stream in [0, 1) for the kernel's tests: a fixed LCG, so the cases
//! are the same every run.

/// The stream from a seed.
pub(crate) struct Stream(pub u64);

impl Stream {
    /// The next value in [0, 1).
    pub(crate) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}
