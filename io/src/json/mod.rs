//! The JSON forms of knotwork geometry (documented in `docs/format.md`).
//!
//! Numbers are written in the shortest form that reads back to the same f64 and are read
//! with correct rounding, so a write-read cycle is bit-exact.

mod features;
mod geometry;
mod implicit;
mod model;
mod solid;

pub use features::FEATURE_TYPES;
pub use geometry::{parse_geometry, read_geometry, to_json, Geometry};
pub use implicit::{parse_implicit, parse_model_as_implicit, ImplicitScene, IMPLICIT_VERSION};
pub use model::{model_to_json, parse_model, read_model, Units, MODEL_VERSION};

use features::FeatureDoc;
use geometry::GeometryDoc;

use crate::IoError;
use serde_json::Value;

/// The error for a document serde could not read, at its line and column.
pub(crate) fn json_error(path: &str) -> impl Fn(serde_json::Error) -> IoError + '_ {
    move |e| IoError::Json {
        path: path.to_string(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    }
}

/// The `type` names of primitive geometry documents.
pub const GEOMETRY_TYPES: &[&str] = &["nurbs_curve", "nurbs_surface"];

/// Parses a nested document (a curve inside a feature, say) given as a JSON value;
/// `field` names where it sits, for errors.
pub(crate) fn parse_value(v: &Value, path: &str, field: &str) -> Result<Geometry, IoError> {
    let ty = v.get("type").and_then(|t| t.as_str()).unwrap_or("");
    let shape = |e: serde_json::Error| IoError::Shape {
        path: path.to_string(),
        field: field.to_string(),
        message: e.to_string(),
    };
    let nested = format!("{path} ({field})");
    if GEOMETRY_TYPES.contains(&ty) {
        let doc: GeometryDoc = serde_json::from_value(v.clone()).map_err(shape)?;
        doc.to_geometry(&nested)
    } else if FEATURE_TYPES.contains(&ty) {
        let doc: FeatureDoc = serde_json::from_value(v.clone()).map_err(shape)?;
        doc.to_geometry(&nested)
    } else {
        Err(IoError::UnknownType {
            path: nested,
            found: ty.to_string(),
            expected: ALL_TYPES,
        })
    }
}

/// Every document type, for error messages.
pub const ALL_TYPES: &str = "nurbs_curve, nurbs_surface, ruled, revolve, extrude, bilinear, coons, loft, sweep, plane, cylinder, cone, sphere, torus, parametric_curve";
