//! The classic parametric curves, each with its exact point and derivative, and their
//! NURBS approximations to a tolerance.

use super::approximate::{approximate_curve, Approximation};
use crate::math::{DVec3, Tolerance};
use crate::nurbs::NurbsCurve3;
use crate::Result;
use std::f64::consts::TAU;

/// A curve given by formula, over its natural parameter range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParametricCurve {
    /// `(r cos t, r sin t, pitch t / 2pi)`, `t` in `[0, 2pi turns]`.
    Helix {
        /// The radius.
        radius: f64,
        /// The rise per turn.
        pitch: f64,
        /// The number of turns.
        turns: f64,
    },
    /// `(a + b t)(cos t, sin t, 0)`, `t` in `[0, 2pi turns]`.
    ArchimedesSpiral {
        /// The radius at t = 0.
        a: f64,
        /// The growth of the radius per radian.
        b: f64,
        /// The number of turns.
        turns: f64,
    },
    /// Viviani's curve, the sphere-cylinder intersection:
    /// `a (1 + cos t, sin t, 2 sin(t/2))`, `t` in `[0, 4pi]`.
    Viviani {
        /// The cylinder's radius (half the sphere's).
        a: f64,
    },
    /// `(A sin(a t + delta), B sin(b t), 0)`, `t` in `[0, 2pi]`.
    Lissajous {
        /// The amplitude in x.
        amp_x: f64,
        /// The amplitude in y.
        amp_y: f64,
        /// The frequency in x.
        a: f64,
        /// The frequency in y.
        b: f64,
        /// The phase of x.
        delta: f64,
    },
    /// The superellipse `|x/a|^n + |y/b|^n = 1`:
    /// `(a sgn(cos t)|cos t|^(2/n), b sgn(sin t)|sin t|^(2/n), 0)`, `t` in `[0, 2pi]`.
    Superquadric {
        /// The semi-axis in x.
        a: f64,
        /// The semi-axis in y.
        b: f64,
        /// The exponent.
        n: f64,
    },
    /// Fay's butterfly: `r(t) = e^cos t - 2 cos 4t - sin^5(t/12)`, `(r sin t, r cos t, 0)`,
    /// `t` in `[0, 24pi]`.
    Butterfly,
}

impl ParametricCurve {
    /// The parameter range.
    pub fn range(&self) -> (f64, f64) {
        match *self {
            ParametricCurve::Helix { turns, .. }
            | ParametricCurve::ArchimedesSpiral { turns, .. } => (0.0, TAU * turns),
            ParametricCurve::Viviani { .. } => (0.0, 2.0 * TAU),
            ParametricCurve::Lissajous { .. } | ParametricCurve::Superquadric { .. } => (0.0, TAU),
            ParametricCurve::Butterfly => (0.0, 12.0 * TAU),
        }
    }

    /// The point at `t`.
    pub fn point(&self, t: f64) -> DVec3 {
        match *self {
            ParametricCurve::Helix { radius, pitch, .. } => {
                DVec3::new(radius * t.cos(), radius * t.sin(), pitch * t / TAU)
            }
            ParametricCurve::ArchimedesSpiral { a, b, .. } => {
                let r = a + b * t;
                DVec3::new(r * t.cos(), r * t.sin(), 0.0)
            }
            ParametricCurve::Viviani { a } => {
                DVec3::new(a * (1.0 + t.cos()), a * t.sin(), 2.0 * a * (0.5 * t).sin())
            }
            ParametricCurve::Lissajous {
                amp_x,
                amp_y,
                a,
                b,
                delta,
            } => DVec3::new(amp_x * (a * t + delta).sin(), amp_y * (b * t).sin(), 0.0),
            ParametricCurve::Superquadric { a, b, n } => {
                let e = 2.0 / n;
                let (c, s) = (t.cos(), t.sin());
                DVec3::new(
                    a * c.signum() * c.abs().powf(e),
                    b * s.signum() * s.abs().powf(e),
                    0.0,
                )
            }
            ParametricCurve::Butterfly => {
                let r = t.cos().exp() - 2.0 * (4.0 * t).cos() - (t / 12.0).sin().powi(5);
                DVec3::new(r * t.sin(), r * t.cos(), 0.0)
            }
        }
    }

    /// The derivative at `t` (exact where the formula is smooth; the superquadric's is
    /// infinite at its corners for n > 2, so a central difference stands in there).
    pub fn derivative(&self, t: f64) -> DVec3 {
        match *self {
            ParametricCurve::Helix { radius, pitch, .. } => {
                DVec3::new(-radius * t.sin(), radius * t.cos(), pitch / TAU)
            }
            ParametricCurve::ArchimedesSpiral { a, b, .. } => {
                let r = a + b * t;
                DVec3::new(b * t.cos() - r * t.sin(), b * t.sin() + r * t.cos(), 0.0)
            }
            ParametricCurve::Viviani { a } => {
                DVec3::new(-a * t.sin(), a * t.cos(), a * (0.5 * t).cos())
            }
            ParametricCurve::Lissajous {
                amp_x,
                amp_y,
                a,
                b,
                delta,
            } => DVec3::new(
                amp_x * a * (a * t + delta).cos(),
                amp_y * b * (b * t).cos(),
                0.0,
            ),
            ParametricCurve::Superquadric { .. } => {
                let h = 1e-6;
                (self.point(t + h) - self.point(t - h)) / (2.0 * h)
            }
            ParametricCurve::Butterfly => {
                let r = t.cos().exp() - 2.0 * (4.0 * t).cos() - (t / 12.0).sin().powi(5);
                let dr = -t.sin() * t.cos().exp() + 8.0 * (4.0 * t).sin()
                    - 5.0 / 12.0 * (t / 12.0).sin().powi(4) * (t / 12.0).cos();
                DVec3::new(dr * t.sin() + r * t.cos(), dr * t.cos() - r * t.sin(), 0.0)
            }
        }
    }

    /// The NURBS approximation within `tolerance` (measured), parametrized by `t`.
    pub fn to_nurbs(&self, tolerance: Tolerance) -> Result<(NurbsCurve3, Approximation)> {
        approximate_curve(
            |t| self.point(t),
            |t| self.derivative(t),
            self.range(),
            tolerance,
        )
    }
}
