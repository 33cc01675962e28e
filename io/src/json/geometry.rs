//! `{"type":"nurbs_curve", ...}` and `{"type":"nurbs_surface", ...}` documents.

use crate::IoError;
use knotwork::math::{DVec2, DVec3};
use knotwork::nurbs::{NurbsCurve2, NurbsCurve3, NurbsSurface3};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The serde form of a geometry document, field for field as in `docs/format.md`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum GeometryDoc {
    /// A NURBS curve.
    NurbsCurve(NurbsCurveDoc),
    /// A NURBS surface.
    NurbsSurface(NurbsSurfaceDoc),
}

/// A NURBS curve's document; 2D control points make a curve in the plane (a trim curve).
/// Geometry, model curves and pcurves all use this one form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NurbsCurveDoc {
    pub degree: usize,
    pub knots: Vec<f64>,
    pub control_points: Vec<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<f64>>,
}

/// A NURBS surface's document; `control_points[i][j]` has u index i and v index j.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NurbsSurfaceDoc {
    pub degree_u: usize,
    pub degree_v: usize,
    pub knots_u: Vec<f64>,
    pub knots_v: Vec<f64>,
    pub control_points: Vec<Vec<Vec<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<Vec<f64>>>,
}

/// A validated geometry read from a document.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A 2D NURBS curve (a pcurve, a profile in a plane).
    Curve2(NurbsCurve2),
    /// A 3D NURBS curve.
    Curve3(NurbsCurve3),
    /// A NURBS surface.
    Surface(NurbsSurface3),
}

fn field_err(path: &str, field: &str) -> impl Fn(knotwork::Error) -> IoError {
    let path = path.to_string();
    let field = field.to_string();
    move |source| IoError::Field {
        path: path.clone(),
        field: field.clone(),
        source,
    }
}

/// Which field of a curve document a kernel error is about.
fn curve_field(e: &knotwork::Error) -> &'static str {
    use knotwork::Error::*;
    match e {
        InvalidWeight { .. } => "weights",
        ControlPointNotFinite { .. } | TooFewControlPoints { .. } => "control_points",
        DegreeZero | DegreeTooHigh { .. } => "degree",
        LengthMismatch { what, .. } if *what == "weights" => "weights",
        _ => "knots",
    }
}

fn shape(path: &str, field: String, message: String) -> IoError {
    IoError::Shape {
        path: path.to_string(),
        field,
        message,
    }
}

impl GeometryDoc {
    /// Validates the document into kernel geometry; errors name the field. `path` is only
    /// used in messages.
    pub fn to_geometry(&self, path: &str) -> Result<Geometry, IoError> {
        match self {
            GeometryDoc::NurbsCurve(c) => c.to_geometry(path),
            GeometryDoc::NurbsSurface(s) => s.to_geometry(path).map(Geometry::Surface),
        }
    }

    /// The document form of kernel geometry (weights omitted when all are 1).
    pub fn from_geometry(g: &Geometry) -> GeometryDoc {
        match g {
            Geometry::Curve2(c) => GeometryDoc::NurbsCurve(NurbsCurveDoc::from_curve2(c)),
            Geometry::Curve3(c) => GeometryDoc::NurbsCurve(NurbsCurveDoc::from_curve3(c)),
            Geometry::Surface(s) => GeometryDoc::NurbsSurface(NurbsSurfaceDoc::from_surface(s)),
        }
    }
}

impl NurbsCurveDoc {
    /// Validates the document into a 2D or 3D curve (by its points' dimension).
    pub fn to_geometry(&self, path: &str) -> Result<Geometry, IoError> {
        let NurbsCurveDoc {
            degree,
            knots,
            control_points,
            weights,
        } = self;
        {
            let dim = control_points.first().map_or(3, |p| p.len());
            for (i, p) in control_points.iter().enumerate() {
                if p.len() != dim || !(dim == 2 || dim == 3) {
                    return Err(shape(
                        path,
                        format!("control_points[{i}]"),
                        format!(
                            "has {} coordinates; every point needs 2 or 3, all the same",
                            p.len()
                        ),
                    ));
                }
            }
            let wrap = |e: knotwork::Error| {
                let f = curve_field(&e);
                field_err(path, f)(e)
            };
            if dim == 2 {
                let pts = control_points
                    .iter()
                    .map(|p| DVec2::new(p[0], p[1]))
                    .collect();
                NurbsCurve2::new(*degree, knots.clone(), pts, weights.clone())
                    .map(Geometry::Curve2)
                    .map_err(wrap)
            } else {
                let pts = control_points
                    .iter()
                    .map(|p| DVec3::new(p[0], p[1], p[2]))
                    .collect();
                NurbsCurve3::new(*degree, knots.clone(), pts, weights.clone())
                    .map(Geometry::Curve3)
                    .map_err(wrap)
            }
        }
    }

    /// The document of a 2D curve.
    pub fn from_curve2(c: &NurbsCurve2) -> Self {
        NurbsCurveDoc {
            degree: c.degree(),
            knots: c.knots().as_slice().to_vec(),
            control_points: c.control_points().iter().map(|p| vec![p.x, p.y]).collect(),
            weights: c.is_rational().then(|| c.weights()),
        }
    }

    /// The document of a 3D curve.
    pub fn from_curve3(c: &NurbsCurve3) -> Self {
        NurbsCurveDoc {
            degree: c.degree(),
            knots: c.knots().as_slice().to_vec(),
            control_points: c
                .control_points()
                .iter()
                .map(|p| vec![p.x, p.y, p.z])
                .collect(),
            weights: c.is_rational().then(|| c.weights()),
        }
    }
}

impl NurbsSurfaceDoc {
    /// Validates the document into a surface.
    pub fn to_geometry(&self, path: &str) -> Result<NurbsSurface3, IoError> {
        let NurbsSurfaceDoc {
            degree_u,
            degree_v,
            knots_u,
            knots_v,
            control_points,
            weights,
        } = self;
        {
            let mut net = Vec::with_capacity(control_points.len());
            for (i, row) in control_points.iter().enumerate() {
                let mut r = Vec::with_capacity(row.len());
                for (j, p) in row.iter().enumerate() {
                    if p.len() != 3 {
                        return Err(shape(
                            path,
                            format!("control_points[{i}][{j}]"),
                            format!("has {} coordinates, expected 3", p.len()),
                        ));
                    }
                    r.push(DVec3::new(p[0], p[1], p[2]));
                }
                net.push(r);
            }
            NurbsSurface3::from_net(
                *degree_u,
                *degree_v,
                knots_u.clone(),
                knots_v.clone(),
                &net,
                weights.as_deref(),
            )
            .map_err(|e| {
                let f = surface_field(&e);
                field_err(path, &f)(e)
            })
        }
    }

    /// The document of a surface (weights omitted when all are 1).
    pub fn from_surface(s: &NurbsSurface3) -> Self {
        let (nu, nv) = (s.count_u(), s.count_v());
        NurbsSurfaceDoc {
            degree_u: s.degree_u(),
            degree_v: s.degree_v(),
            knots_u: s.knots_u().as_slice().to_vec(),
            knots_v: s.knots_v().as_slice().to_vec(),
            control_points: (0..nu)
                .map(|i| {
                    (0..nv)
                        .map(|j| {
                            let p = s.control_point(i, j);
                            vec![p.x, p.y, p.z]
                        })
                        .collect()
                })
                .collect(),
            weights: s.is_rational().then(|| {
                (0..nu)
                    .map(|i| (0..nv).map(|j| s.weight(i, j)).collect())
                    .collect()
            }),
        }
    }
}

fn surface_field(e: &knotwork::Error) -> String {
    use knotwork::{Direction, Error::*};
    match e {
        InDirection { direction, source } => {
            let base = match source.as_ref() {
                DegreeZero | DegreeTooHigh { .. } => "degree",
                TooFewControlPoints { .. } => "control_points",
                _ => "knots",
            };
            let d = if *direction == Direction::U { "u" } else { "v" };
            if base == "control_points" {
                base.to_string()
            } else {
                format!("{base}_{d}")
            }
        }
        InvalidWeight { .. } => "weights".into(),
        LengthMismatch { what, .. } if what.starts_with("weight") => "weights".into(),
        RaggedControlNet { .. } => "control_points".into(),
        _ => "control_points".into(),
    }
}

/// Parses and validates a geometry or feature document. `path` names the source in errors.
///
/// ```
/// use knotwork_io::json::{parse_geometry, Geometry};
/// let line = r#"{"type": "nurbs_curve", "degree": 1, "knots": [0, 0, 2, 2],
///                "control_points": [[0, 0, 0], [4, 2, 0]]}"#;
/// let Geometry::Curve3(c) = parse_geometry(line, "line.json")? else { panic!() };
/// assert_eq!(c.point(0.5)?, knotwork::math::DVec3::new(1.0, 0.5, 0.0));
/// // two knots short: the error names the field and says what is missing
/// let short = line.replace("[0, 0, 2, 2]", "[0, 2]");
/// let e = parse_geometry(&short, "line.json").unwrap_err().to_string();
/// assert!(e.contains("field `knots`"), "{e}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn parse_geometry(text: &str, path: &str) -> Result<Geometry, IoError> {
    let json = super::json_error(path);
    let v: serde_json::Value = serde_json::from_str(text).map_err(&json)?;
    let ty = v.get("type").and_then(|t| t.as_str()).unwrap_or("");
    if super::FEATURE_TYPES.contains(&ty) {
        // parse again from the text so that shape errors carry line and column
        let doc: super::FeatureDoc = serde_json::from_str(text).map_err(&json)?;
        return doc.to_geometry(path);
    }
    if !super::GEOMETRY_TYPES.contains(&ty) {
        return Err(IoError::UnknownType {
            path: path.to_string(),
            found: ty.to_string(),
            expected: super::ALL_TYPES,
        });
    }
    let doc: GeometryDoc = serde_json::from_str(text).map_err(&json)?;
    doc.to_geometry(path)
}

/// Reads, parses and validates a geometry file.
pub fn read_geometry(path: &Path) -> Result<Geometry, IoError> {
    let text = std::fs::read_to_string(path).map_err(|source| IoError::Os {
        path: path.display().to_string(),
        source,
    })?;
    parse_geometry(&text, &path.display().to_string())
}

/// The JSON text of a geometry (pretty-printed, f64 round-trip exact).
pub fn to_json(g: &Geometry) -> String {
    // Serializing plain numbers and vectors cannot fail.
    serde_json::to_string_pretty(&GeometryDoc::from_geometry(g))
        .expect("geometry documents hold only numbers and arrays")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_round_trip_is_bit_exact() {
        let text = r#"{"type":"nurbs_curve","degree":2,"knots":[0,0,0,0.1,1,1,1],
            "control_points":[[0.1,0.2,0.3],[1e-300,2.5,-3],[0.30000000000000004,1,1],[7,8,9]],
            "weights":[1,0.7071067811865476,1,2]}"#;
        let g = parse_geometry(text, "t.json").unwrap();
        let back = parse_geometry(&to_json(&g), "t.json").unwrap();
        assert_eq!(g, back);
    }

    #[test]
    fn errors_name_the_field() {
        let bad_weight = r#"{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],
            "control_points":[[0,0,0],[1,0,0]],"weights":[1,-1]}"#;
        let e = parse_geometry(bad_weight, "w.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`weights`") && e.contains("weight 1"), "{e}");
        let short = r#"{"type":"nurbs_curve","degree":2,"knots":[0,1,1,1],
            "control_points":[[0,0,0],[1,0,0],[1,1,0]]}"#;
        let e = parse_geometry(short, "k.json").unwrap_err().to_string();
        assert!(e.contains("`knots`") && e.contains("openNURBS"), "{e}");
        let unknown = r#"{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],
            "control_points":[[0,0,0],[1,0,0]],"colour":"red"}"#;
        let e = parse_geometry(unknown, "u.json").unwrap_err().to_string();
        assert!(e.contains("colour") && e.contains("line"), "{e}");
        let e = parse_geometry(r#"{"type":"nurbs_blob"}"#, "t.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("nurbs_blob"), "{e}");
        let e = parse_geometry("{\"type\":\"nurbs_curve\",", "x.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1"), "{e}");
        let surf = r#"{"type":"nurbs_surface","degree_u":1,"degree_v":1,"knots_u":[0,0,1,1],
            "knots_v":[0,0,1],"control_points":[[[0,0,0],[1,0,0]],[[0,1,0],[1,1,0]]]}"#;
        let e = parse_geometry(surf, "s.json").unwrap_err().to_string();
        assert!(e.contains("knots_v"), "{e}");
    }
}
