//! The implicit scene document (`docs/format.md`): a tree of field primitives and
//! operators, built into a kernel [`Field`].
//!
//! ```json
//! {"type": "implicit", "version": 1, "units": "mm",
//!  "shape": {"type": "difference", "operands": [
//!     {"type": "box", "min": [0, 0, 0], "max": [20, 20, 10]},
//!     {"type": "cylinder_solid", "frame": {"origin": [10, 10, -1], "z": [0, 0, 1],
//!      "x": [1, 0, 0]}, "radius": 3, "height": 12}]},
//!  "bounds": {"min": [-1, -1, -1], "max": [21, 21, 11]}}
//! ```
//!
//! The shape is a [`SolidFeatureDoc`], the tree a model's `features` are written in,
//! so one description is built both ways: a model's features read as a scene, and a
//! scene of primitives, sweeps and Booleans alone builds the exact B-rep.

use super::features::FrameDoc;
use super::model::{ModelDoc, MODEL_VERSION};
use super::solid::{FalloffDoc, SolidFeatureDoc};
use crate::units::Units;
use crate::IoError;
use knotwork::implicit::{primitives, Falloff, Field};
use knotwork::math::{DMat3, DVec3};
use knotwork::topology::Model;
use serde::{Deserialize, Serialize};

/// The scene document versions this reader knows.
pub const IMPLICIT_VERSION: u32 = 1;

/// A box the scene lies in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsDoc {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

/// The whole document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImplicitDoc {
    #[serde(rename = "type")]
    pub kind: String,
    pub version: u32,
    #[serde(default = "default_units")]
    pub units: Units,
    pub shape: SolidFeatureDoc,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<BoundsDoc>,
}

fn default_units() -> Units {
    Units::Mm
}

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

/// A scene read from a document: its field, and the box it lies in where the document
/// gives it or its shape bounds it.
#[derive(Debug, Clone)]
pub struct ImplicitScene {
    /// The scene's tree as read.
    pub shape: SolidFeatureDoc,
    /// Its field.
    pub field: Field,
    /// The document's length unit.
    pub units: Units,
    /// The box it lies in (the document's `bounds`, else what its shape bounds).
    pub bounds: Option<(DVec3, DVec3)>,
}

/// Parses an implicit scene document.
pub fn parse_implicit(text: &str, path: &str) -> Result<ImplicitScene, IoError> {
    let doc: ImplicitDoc = serde_json::from_str(text).map_err(super::json_error(path))?;
    let shape_err = |field: &str, message: String| IoError::Shape {
        path: path.to_string(),
        field: field.to_string(),
        message,
    };
    if doc.kind != "implicit" {
        return Err(shape_err(
            "type",
            format!("expected \"implicit\", got {:?}", doc.kind),
        ));
    }
    if doc.version != IMPLICIT_VERSION {
        return Err(shape_err(
            "version",
            format!("version {} is not {IMPLICIT_VERSION}", doc.version),
        ));
    }
    let field = doc.shape.field(path, "shape")?;
    let bounds = match &doc.bounds {
        Some(b) => {
            let (lo, hi) = (v3(b.min), v3(b.max));
            if !(lo.is_finite() && hi.is_finite() && lo.cmplt(hi).all()) {
                return Err(shape_err(
                    "bounds",
                    "min must lie below max on every axis".into(),
                ));
            }
            Some((lo, hi))
        }
        None => doc.shape.bounds(),
    };
    Ok(ImplicitScene {
        shape: doc.shape,
        field,
        units: doc.units,
        bounds,
    })
}

/// Reads a model document's features as one scene (their union). Its explicit B-rep
/// solids have no field and are refused.
pub fn parse_model_as_implicit(text: &str, path: &str) -> Result<ImplicitScene, IoError> {
    let doc: ModelDoc = serde_json::from_str(text).map_err(super::json_error(path))?;
    let shape_err = |field: &str, message: &str| IoError::Shape {
        path: path.to_string(),
        field: field.to_string(),
        message: message.to_string(),
    };
    if !doc.solids.is_empty() {
        return Err(shape_err(
            "solids",
            "explicit B-rep solids have no implicit field; describe them as features",
        ));
    }
    let mut shapes = doc.features.clone();
    let shape = match shapes.len() {
        0 => return Err(shape_err("features", "the model has no features to mesh")),
        1 => shapes.remove(0),
        _ => SolidFeatureDoc::Union { operands: shapes },
    };
    // Each feature's field on its own, so errors name it as the document does.
    let fields = doc
        .features
        .iter()
        .enumerate()
        .map(|(k, f)| f.field(path, &format!("features[{k}]")))
        .collect::<Result<Vec<_>, _>>()?;
    let field = Field::union(&fields).map_err(|source| IoError::Field {
        path: path.to_string(),
        field: "features".into(),
        source,
    })?;
    Ok(ImplicitScene {
        bounds: shape.bounds(),
        shape,
        field,
        units: doc.units,
    })
}

impl ImplicitScene {
    /// The exact B-rep of the scene, where every node is a B-rep primitive or Boolean
    /// (`None` otherwise), built as the model document's features are.
    pub fn brep(&self, path: &str) -> Option<Result<Model, IoError>> {
        if !self.shape.has_brep() {
            return None;
        }
        let feature = self.shape.clone();
        let doc = ModelDoc {
            kind: "model".into(),
            version: MODEL_VERSION,
            units: self.units,
            tolerance: 1e-7,
            curves: Vec::new(),
            surfaces: Vec::new(),
            vertices: Vec::new(),
            edges: Vec::new(),
            loops: Vec::new(),
            faces: Vec::new(),
            shells: Vec::new(),
            solids: Vec::new(),
            features: vec![feature],
        };
        Some(doc.to_model(path))
    }
}

impl SolidFeatureDoc {
    /// The node's field; errors name the node's place in the document.
    pub fn field(&self, path: &str, at: &str) -> Result<Field, IoError> {
        let err = |source| IoError::Field {
            path: path.to_string(),
            field: at.to_string(),
            source,
        };
        let frame = |f: &FrameDoc| -> Result<(DVec3, DVec3), IoError> {
            let z = v3(f.z);
            if !(z.is_finite() && z.length() > 0.0) {
                return Err(IoError::Shape {
                    path: path.to_string(),
                    field: format!("{at}.frame.z"),
                    message: "the axis must be a finite, nonzero vector".into(),
                });
            }
            Ok((v3(f.origin), z.normalize()))
        };
        let two = |ops: &[Box<SolidFeatureDoc>; 2]| -> Result<(Field, Field), IoError> {
            Ok((
                ops[0].field(path, &format!("{at}.operands[0]"))?,
                ops[1].field(path, &format!("{at}.operands[1]"))?,
            ))
        };
        let many = |ops: &[SolidFeatureDoc]| -> Result<Vec<Field>, IoError> {
            ops.iter()
                .enumerate()
                .map(|(k, o)| o.field(path, &format!("{at}.operands[{k}]")))
                .collect()
        };
        Ok(match self {
            SolidFeatureDoc::ExtrudedSolid { .. }
            | SolidFeatureDoc::RevolvedSolid { .. }
            | SolidFeatureDoc::LoftedSolid { .. } => {
                return Err(IoError::Shape {
                    path: path.to_string(),
                    field: at.to_string(),
                    message: "a swept or lofted solid has no implicit field yet; use the \
                              primitives (box, cylinder_solid, cone_solid, sphere_solid, \
                              torus_solid) and Booleans"
                        .into(),
                })
            }
            SolidFeatureDoc::Box { min, max } => {
                primitives::cuboid(v3(*min), v3(*max)).map_err(err)?
            }
            SolidFeatureDoc::CylinderSolid {
                frame: f,
                radius,
                height,
            } => {
                let (o, z) = frame(f)?;
                primitives::cylinder(o, o + z * *height, *radius).map_err(err)?
            }
            SolidFeatureDoc::ConeSolid {
                frame: f,
                radius,
                height,
                top_radius,
            } => {
                let (o, z) = frame(f)?;
                primitives::cone(o, o + z * *height, *radius, top_radius.unwrap_or(0.0))
                    .map_err(err)?
            }
            SolidFeatureDoc::SphereSolid { frame: f, radius } => {
                primitives::sphere(frame(f)?.0, *radius).map_err(err)?
            }
            SolidFeatureDoc::TorusSolid {
                frame: f,
                major,
                minor,
            } => {
                let (o, z) = frame(f)?;
                primitives::torus(o, z, *major, *minor).map_err(err)?
            }
            SolidFeatureDoc::RoundedBox { min, max, radius } => {
                primitives::rounded_box(v3(*min), v3(*max), *radius).map_err(err)?
            }
            SolidFeatureDoc::Capsule { a, b, radius } => {
                primitives::capsule(v3(*a), v3(*b), *radius).map_err(err)?
            }
            SolidFeatureDoc::HalfSpace { normal, offset } => {
                primitives::half_space(v3(*normal), *offset).map_err(err)?
            }
            SolidFeatureDoc::Blobby { blobs, iso } => {
                let b: Vec<(DVec3, Falloff)> = blobs
                    .iter()
                    .map(|b| {
                        let f = match b.falloff {
                            FalloffDoc::Blinn { a, b } => Falloff::Blinn { a, b },
                            FalloffDoc::Nishimura { a, b } => Falloff::Nishimura { a, b },
                            FalloffDoc::Wyvill { radius } => Falloff::Wyvill { radius },
                        };
                        (v3(b.centre), f)
                    })
                    .collect();
                primitives::blobby(&b, *iso).map_err(err)?
            }
            SolidFeatureDoc::Algebraic { terms } => {
                let t: Vec<(f64, [u32; 3])> =
                    terms.iter().map(|t| (t.coefficient, t.powers)).collect();
                primitives::algebraic(&t).map_err(err)?
            }
            SolidFeatureDoc::Union { operands } => Field::union(&many(operands)?).map_err(err)?,
            SolidFeatureDoc::Difference { operands } => {
                Field::difference(&many(operands)?).map_err(err)?
            }
            SolidFeatureDoc::Intersection { operands } => {
                Field::intersection(&many(operands)?).map_err(err)?
            }
            SolidFeatureDoc::SmoothUnion { operands, radius } => {
                let (a, b) = two(operands)?;
                a.smooth_union(&b, *radius).map_err(err)?
            }
            SolidFeatureDoc::SmoothDifference { operands, radius } => {
                let (a, b) = two(operands)?;
                a.smooth_difference(&b, *radius).map_err(err)?
            }
            SolidFeatureDoc::ExponentialUnion {
                operands,
                sharpness,
            } => {
                let (a, b) = two(operands)?;
                a.exponential_union(&b, *sharpness).map_err(err)?
            }
            SolidFeatureDoc::Morph { operands, t } => {
                let (a, b) = two(operands)?;
                a.morph(&b, *t).map_err(err)?
            }
            SolidFeatureDoc::Transform {
                shape,
                matrix,
                translation,
            } => {
                let inner = shape.field(path, &format!("{at}.shape"))?;
                let m = DMat3::from_cols_array_2d(matrix).transpose();
                inner.transformed(m, v3(*translation)).map_err(err)?
            }
            SolidFeatureDoc::Offset { shape, distance } => shape
                .field(path, &format!("{at}.shape"))?
                .offset(*distance)
                .map_err(err)?,
        })
    }

    /// A box holding the shape, where its nodes bound it (blobs, algebraic fields and
    /// half-spaces do not: give the document's `bounds`).
    pub fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let round = |c: DVec3, r: DVec3| Some((c - r, c + r));
        let frame_axis = |f: &FrameDoc| (v3(f.origin), v3(f.z).normalize_or_zero());
        // The box of a disc of radius r about c across unit axis z.
        let disc = |c: DVec3, z: DVec3, r: f64| {
            let e = (DVec3::ONE - z * z)
                .max(DVec3::ZERO)
                .to_array()
                .map(f64::sqrt);
            let e = DVec3::from_array(e) * r;
            (c - e, c + e)
        };
        let join = |a: (DVec3, DVec3), b: (DVec3, DVec3)| (a.0.min(b.0), a.1.max(b.1));
        match self {
            SolidFeatureDoc::Box { min, max } | SolidFeatureDoc::RoundedBox { min, max, .. } => {
                Some((v3(*min), v3(*max)))
            }
            SolidFeatureDoc::CylinderSolid {
                frame,
                radius,
                height,
            } => {
                let (o, z) = frame_axis(frame);
                Some(join(disc(o, z, *radius), disc(o + z * *height, z, *radius)))
            }
            SolidFeatureDoc::ConeSolid {
                frame,
                radius,
                height,
                top_radius,
            } => {
                let (o, z) = frame_axis(frame);
                let top = top_radius.unwrap_or(0.0);
                Some(join(disc(o, z, *radius), disc(o + z * *height, z, top)))
            }
            SolidFeatureDoc::SphereSolid { frame, radius } => {
                round(v3(frame.origin), DVec3::splat(*radius))
            }
            SolidFeatureDoc::TorusSolid {
                frame,
                major,
                minor,
            } => {
                let (o, z) = frame_axis(frame);
                let (lo, hi) = disc(o, z, major + minor);
                Some((lo - z.abs() * *minor, hi + z.abs() * *minor))
            }
            SolidFeatureDoc::Capsule { a, b, radius } => {
                let r = DVec3::splat(*radius);
                Some((v3(*a).min(v3(*b)) - r, v3(*a).max(v3(*b)) + r))
            }
            SolidFeatureDoc::HalfSpace { .. }
            | SolidFeatureDoc::Blobby { .. }
            | SolidFeatureDoc::Algebraic { .. }
            | SolidFeatureDoc::ExtrudedSolid { .. }
            | SolidFeatureDoc::RevolvedSolid { .. }
            | SolidFeatureDoc::LoftedSolid { .. } => None,
            SolidFeatureDoc::Union { operands } => operands
                .iter()
                .map(SolidFeatureDoc::bounds)
                .reduce(|a, b| Some(join(a?, b?)))
                .flatten(),
            SolidFeatureDoc::Intersection { operands } => {
                let known: Vec<_> = operands
                    .iter()
                    .filter_map(SolidFeatureDoc::bounds)
                    .collect();
                known
                    .into_iter()
                    .reduce(|a, b| (a.0.max(b.0), a.1.min(b.1)))
                    .filter(|b| b.0.cmplt(b.1).all())
            }
            SolidFeatureDoc::Difference { operands } => {
                operands.first().and_then(SolidFeatureDoc::bounds)
            }
            SolidFeatureDoc::SmoothUnion { operands, radius } => {
                let (a, b) = (operands[0].bounds()?, operands[1].bounds()?);
                let (lo, hi) = join(a, b);
                Some((lo - DVec3::splat(*radius), hi + DVec3::splat(*radius)))
            }
            SolidFeatureDoc::SmoothDifference { operands, .. } => operands[0].bounds(),
            SolidFeatureDoc::ExponentialUnion { .. } | SolidFeatureDoc::Morph { .. } => None,
            SolidFeatureDoc::Transform {
                shape,
                matrix,
                translation,
            } => {
                let (lo, hi) = shape.bounds()?;
                let m = DMat3::from_cols_array_2d(matrix).transpose();
                let corners = (0..8).map(|k| {
                    let p = DVec3::new(
                        if k & 1 == 0 { lo.x } else { hi.x },
                        if k & 2 == 0 { lo.y } else { hi.y },
                        if k & 4 == 0 { lo.z } else { hi.z },
                    );
                    m * p + v3(*translation)
                });
                corners.fold(None, |acc: Option<(DVec3, DVec3)>, p| {
                    Some(acc.map_or((p, p), |(a, b)| (a.min(p), b.max(p))))
                })
            }
            SolidFeatureDoc::Offset { shape, distance } => {
                let (lo, hi) = shape.bounds()?;
                let d = DVec3::splat(distance.max(0.0));
                Some((lo - d, hi + d))
            }
        }
        .filter(|(lo, hi)| lo.is_finite() && hi.is_finite())
    }

    /// Whether the node and all below it have an exact B-rep (primitives, sweeps,
    /// lofts and Booleans).
    pub fn has_brep(&self) -> bool {
        match self {
            SolidFeatureDoc::Box { .. }
            | SolidFeatureDoc::CylinderSolid { .. }
            | SolidFeatureDoc::ConeSolid { .. }
            | SolidFeatureDoc::SphereSolid { .. }
            | SolidFeatureDoc::TorusSolid { .. }
            | SolidFeatureDoc::ExtrudedSolid { .. }
            | SolidFeatureDoc::RevolvedSolid { .. }
            | SolidFeatureDoc::LoftedSolid { .. } => true,
            SolidFeatureDoc::Union { operands }
            | SolidFeatureDoc::Difference { operands }
            | SolidFeatureDoc::Intersection { operands } => {
                operands.iter().all(SolidFeatureDoc::has_brep)
            }
            _ => false,
        }
    }
}
