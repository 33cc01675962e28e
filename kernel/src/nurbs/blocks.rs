//! A sequence of equal-length blocks of control points, so that each spline algorithm is
//! written once for curves (blocks of one point) and for surfaces (a block is a whole row
//! of the control net, the algorithm running across the other direction).

use crate::math::ControlPoint;

/// The number of points in a block: `One` for curves (known at compile time, so the
/// per-block loops vanish), a `usize` for surface rows.
pub(crate) trait Width: Copy + std::fmt::Debug {
    fn get(self) -> usize;
}

/// Blocks of a single point.
#[derive(Debug, Clone, Copy)]
pub(crate) struct One;

impl Width for One {
    #[inline(always)]
    fn get(self) -> usize {
        1
    }
}

impl Width for usize {
    #[inline(always)]
    fn get(self) -> usize {
        self
    }
}

#[derive(Debug, Clone)]
pub(crate) struct Blocks<P, W: Width = usize> {
    pub data: Vec<P>,
    pub width: W,
}

impl<P: ControlPoint, W: Width> Blocks<P, W> {
    pub fn zeros(count: usize, width: W) -> Self {
        Blocks {
            data: vec![P::ZERO; count * width.get()],
            width,
        }
    }

    pub fn from_vec(data: Vec<P>, width: W) -> Self {
        debug_assert!(width.get() > 0 && data.len().is_multiple_of(width.get()));
        Blocks { data, width }
    }

    #[inline]
    pub fn count(&self) -> usize {
        self.data.len() / self.width.get()
    }

    #[inline]
    pub fn block(&self, i: usize) -> &[P] {
        &self.data[i * self.width.get()..(i + 1) * self.width.get()]
    }

    /// `self[dst] = src`.
    #[inline]
    pub fn set(&mut self, dst: usize, src: &[P]) {
        let w = self.width.get();
        for (d, s) in self.data[dst * w..(dst + 1) * w].iter_mut().zip(src) {
            *d = *s;
        }
    }

    /// `self[dst] = self[src]`.
    #[inline]
    pub fn copy(&mut self, dst: usize, src: usize) {
        let w = self.width.get();
        // element by element: for one-point blocks this is a single move, not a memmove call
        for c in 0..w {
            self.data[dst * w + c] = self.data[src * w + c];
        }
    }

    /// `self[dst] = a self[i] + b self[j]` (any of the three may coincide).
    #[inline]
    pub fn combine(&mut self, dst: usize, a: f64, i: usize, b: f64, j: usize) {
        let w = self.width.get();
        for c in 0..w {
            let v = self.data[i * w + c] * a + self.data[j * w + c] * b;
            self.data[dst * w + c] = v;
        }
    }

    pub fn truncate(&mut self, count: usize) {
        self.data.truncate(count * self.width.get());
    }
}

/// Transposes a row-major `rows x cols` array.
pub(crate) fn transpose<P: Copy>(data: &[P], rows: usize, cols: usize) -> Vec<P> {
    let mut out = Vec::with_capacity(data.len());
    for j in 0..cols {
        for i in 0..rows {
            out.push(data[i * cols + j]);
        }
    }
    out
}
