//! Layer 3: the curves and surfaces a B-rep uses, and the geometry computed on them:
//! frames, exact conics, closest points, differential geometry.

pub mod analytic;
mod area;
mod closest;
mod conic;
mod continuity;
mod differential;
mod frame;
mod placement;

pub use analytic::{
    Circle, Cone, Cylinder, Ellipse, Line, ParametricSurface, Plane, Sphere, Torus,
};
pub use closest::{CurveProjection, SurfaceProjection};
pub use conic::{circle, circle_uv, circular_arc, ellipse, ellipse_arc, line_segment};
pub use continuity::{classify_joint, Continuity};
pub use differential::{CurveFrame, SurfaceCurvature};
pub use frame::Frame;
pub use placement::Placement;
