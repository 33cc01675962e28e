//! Layer 3: the curves and surfaces a B-rep uses, and the geometry computed on them:
//! analytic surfaces and curves, the surface a face lies on and the curve an edge lies
//! on behind one vocabulary, pcurves, frames, exact conics, closest points, differential
//! geometry.

pub mod analytic;
mod area;
mod closest;
mod conic;
mod continuity;
mod curve;
mod differential;
mod frame;
mod intersect;
mod iso_curve;
mod pcurve;
pub mod pcurve_fit;
mod placement;
mod recognise;
mod surface;
mod uv_map;

pub use analytic::{AnalyticSurface, Circle, Cone, Cylinder, Ellipse, Line, Plane, Sphere, Torus};
pub use closest::{CurveProjection, SurfaceProjection};
pub use conic::{circle, circle_uv, circular_arc, ellipse, ellipse_arc, line_segment};
pub use continuity::{classify_joint, Continuity};
pub use curve::{CurveGeom, CurveOnSurface};
pub use differential::{CurveFrame, SurfaceCurvature};
pub use frame::Frame;
pub(crate) use intersect::surface_distance;
pub use intersect::{
    intersect_coplanar_curves, intersect_curve_piece, intersect_curve_surface, intersect_surfaces,
    march_surfaces, signed_distance, CurveCurve, CurveHit, CurveIntersection, MarchRegion,
    SectionCurve, SurfaceIntersection,
};
pub use iso_curve::IsoCurve;
pub use pcurve::{Pcurve, UvCircle, UvLine};
pub use placement::Placement;
pub use recognise::{circular_arc_of, straight_direction};
pub use surface::{ParametricSurface, SurfaceGeom};
pub use uv_map::{uv_map, UvMap};
