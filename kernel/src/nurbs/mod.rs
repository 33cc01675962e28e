//! Layer 2: knot vectors, basis functions, and one B-spline type over homogeneous points.

mod basis;
mod bezier;
mod blocks;
mod clamp;
mod convert;
mod curve;
mod curve_ops;
mod elevate;
mod evaluator;
mod fit;
mod grid;
mod insert;
mod knots;
mod refine;
mod remove;
mod split;
mod surface;
mod surface_evaluator;
mod surface_ops;

pub use basis::{basis_derivatives, basis_functions, derivative_table, MAX_DEGREE};
pub use bezier::{BezierCurve, BezierCurve3};
pub use convert::{
    catmull_rom, four_point, from_power_basis, hermite, hermite_spline, uniform_cubic_bspline,
};
pub use curve::{NurbsCurve, NurbsCurve2, NurbsCurve3};
pub use evaluator::CurveEvaluator;
pub use fit::{
    averaged_knots, fit_least_squares, interpolate, interpolate_points, parameters, FitReport,
    Parametrization,
};
pub use knots::KnotVector;
pub use surface::{NurbsSurface, NurbsSurface3};
pub use surface_evaluator::SurfaceEvaluator;
