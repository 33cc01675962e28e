//! The vector spaces control points live in, and the homogeneous form of rational points.
//!
//! Every spline algorithm is written once over [`ControlPoint`]; rational curves store
//! their control points in homogeneous form ([`Homogeneous`]: `(w x, w y, w z, w)`), so
//! knot insertion, refinement, elevation and splitting need no special rational case.

use glam::{DVec2, DVec3, DVec4};
use std::ops::{Add, Mul, Sub};

/// A point of a real vector space of small dimension.
pub trait ControlPoint:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<f64, Output = Self>
    + PartialEq
    + std::fmt::Debug
{
    /// The dimension of the space.
    const DIM: usize;
    /// The origin.
    const ZERO: Self;
    /// Coordinates as a slice-like array accessor.
    fn coord(&self, i: usize) -> f64;
    /// Builds a point from `DIM` coordinates.
    fn from_coords(c: &[f64]) -> Self;
    /// Euclidean length.
    fn norm(&self) -> f64;
    /// Dot product.
    fn dot(&self, other: &Self) -> f64;
    /// True when every coordinate is finite.
    fn is_finite(&self) -> bool;
}

macro_rules! impl_control_point {
    ($t:ty, $dim:expr) => {
        impl ControlPoint for $t {
            const DIM: usize = $dim;
            const ZERO: Self = <$t>::ZERO;
            #[inline]
            fn coord(&self, i: usize) -> f64 {
                self.to_array()[i]
            }
            #[inline]
            fn from_coords(c: &[f64]) -> Self {
                <$t>::from_slice(c)
            }
            #[inline]
            fn norm(&self) -> f64 {
                self.length()
            }
            #[inline]
            fn dot(&self, other: &Self) -> f64 {
                <$t>::dot(*self, *other)
            }
            #[inline]
            fn is_finite(&self) -> bool {
                <$t>::is_finite(*self)
            }
        }
    };
}
impl_control_point!(DVec2, 2);
impl_control_point!(DVec3, 3);
impl_control_point!(DVec4, 4);

impl ControlPoint for f64 {
    const DIM: usize = 1;
    const ZERO: Self = 0.0;
    fn coord(&self, _i: usize) -> f64 {
        *self
    }
    fn from_coords(c: &[f64]) -> Self {
        c[0]
    }
    fn norm(&self) -> f64 {
        self.abs()
    }
    fn dot(&self, other: &Self) -> f64 {
        self * other
    }
    fn is_finite(&self) -> bool {
        f64::is_finite(*self)
    }
}

/// A homogeneous point `(w p, w)` of a rational spline, over Cartesian points `Point`.
pub trait Homogeneous: ControlPoint {
    /// The Cartesian space (2D for trim curves, 3D for model space).
    type Point: ControlPoint;
    /// `(w p, w)`.
    fn weighted(p: Self::Point, w: f64) -> Self;
    /// The weight `w`.
    fn weight(&self) -> f64;
    /// The weighted part `w p` (not divided by the weight).
    fn weighted_part(&self) -> Self::Point;
    /// The Cartesian point `p = (w p) / w`.
    #[inline]
    fn project(&self) -> Self::Point {
        self.weighted_part() * (1.0 / self.weight())
    }
}

impl Homogeneous for DVec4 {
    type Point = DVec3;
    #[inline]
    fn weighted(p: DVec3, w: f64) -> Self {
        DVec4::new(p.x * w, p.y * w, p.z * w, w)
    }
    #[inline]
    fn weight(&self) -> f64 {
        self.w
    }
    #[inline]
    fn weighted_part(&self) -> DVec3 {
        self.truncate()
    }
}

impl Homogeneous for DVec3 {
    type Point = DVec2;
    #[inline]
    fn weighted(p: DVec2, w: f64) -> Self {
        DVec3::new(p.x * w, p.y * w, w)
    }
    #[inline]
    fn weight(&self) -> f64 {
        self.z
    }
    #[inline]
    fn weighted_part(&self) -> DVec2 {
        self.truncate()
    }
}
