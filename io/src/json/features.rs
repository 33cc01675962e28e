//! Constructor features: documents that build geometry (`{"type":"revolve", ...}`), each
//! evaluated through the kernel's constructors. Nested curves are documents of their own
//! (a `nurbs_curve`, a `parametric_curve`, ...).

use super::geometry::Geometry;
use crate::IoError;
use knotwork::construct::{self, Axis, FrameRule, ParametricCurve};
use knotwork::geometry::{AnalyticSurface, Cone, Cylinder, Frame, Plane, Sphere, Torus};
use knotwork::math::{DVec3, Tolerance};
use knotwork::nurbs::NurbsCurve3;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// A frame: origin, normal (z) and x direction (made orthogonal to z).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameDoc {
    pub origin: [f64; 3],
    pub z: [f64; 3],
    pub x: [f64; 3],
}

/// An axis: a point and a direction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisDoc {
    pub origin: [f64; 3],
    pub direction: [f64; 3],
}

/// The serde form of a feature document (see `docs/format.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum FeatureDoc {
    Ruled {
        curves: [Value; 2],
    },
    Revolve {
        profile: Value,
        axis: AxisDoc,
        angle: f64,
    },
    Extrude {
        curve: Value,
        vector: [f64; 3],
    },
    Bilinear {
        corners: [[f64; 3]; 4],
    },
    Coons {
        v0: Value,
        v1: Value,
        u0: Value,
        u1: Value,
        #[serde(default = "default_tol")]
        tolerance: f64,
    },
    Loft {
        sections: Vec<Value>,
        #[serde(default = "default_degree")]
        degree: usize,
        #[serde(default = "default_tol")]
        closure: f64,
    },
    Sweep {
        profile: Value,
        path: Value,
        #[serde(default)]
        frame: FrameRuleDoc,
        tolerance: f64,
    },
    Plane {
        frame: FrameDoc,
        u_range: [f64; 2],
        v_range: [f64; 2],
    },
    Cylinder {
        frame: FrameDoc,
        radius: f64,
        u_range: [f64; 2],
        v_range: [f64; 2],
    },
    Cone {
        frame: FrameDoc,
        radius: f64,
        semi_angle: f64,
        u_range: [f64; 2],
        v_range: [f64; 2],
    },
    Sphere {
        frame: FrameDoc,
        radius: f64,
        u_range: [f64; 2],
        v_range: [f64; 2],
    },
    Torus {
        frame: FrameDoc,
        major_radius: f64,
        minor_radius: f64,
        u_range: [f64; 2],
        v_range: [f64; 2],
    },
    ParametricCurve {
        curve: ParametricDoc,
        tolerance: f64,
    },
}

/// Sweep frames in documents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameRuleDoc {
    #[default]
    RotationMinimizing,
    Frenet,
}

/// The parametric curves in documents.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ParametricDoc {
    Helix {
        radius: f64,
        pitch: f64,
        turns: f64,
    },
    ArchimedesSpiral {
        a: f64,
        b: f64,
        turns: f64,
    },
    Viviani {
        a: f64,
    },
    Lissajous {
        amp_x: f64,
        amp_y: f64,
        a: f64,
        b: f64,
        delta: f64,
    },
    Superquadric {
        a: f64,
        b: f64,
        n: f64,
    },
    Butterfly,
}

fn default_tol() -> f64 {
    1e-9
}
fn default_degree() -> usize {
    3
}

/// The `type` names of feature documents.
pub const FEATURE_TYPES: &[&str] = &[
    "ruled",
    "revolve",
    "extrude",
    "bilinear",
    "coons",
    "loft",
    "sweep",
    "plane",
    "cylinder",
    "cone",
    "sphere",
    "torus",
    "parametric_curve",
];

fn v3(a: &[f64; 3]) -> DVec3 {
    DVec3::from_array(*a)
}

struct Ctx<'a> {
    path: &'a str,
}

impl Ctx<'_> {
    fn field(&self, field: &str) -> impl Fn(knotwork::Error) -> IoError + '_ {
        let field = field.to_string();
        move |source| IoError::Field {
            path: self.path.to_string(),
            field: field.clone(),
            source,
        }
    }

    fn tolerance(&self, field: &str, t: f64) -> Result<Tolerance, IoError> {
        Tolerance::new(t).map_err(self.field(field))
    }

    /// A nested document that must make a 3D curve.
    fn curve(&self, field: &str, v: &Value) -> Result<NurbsCurve3, IoError> {
        match super::parse_value(v, self.path, field)? {
            Geometry::Curve3(c) => Ok(c),
            _ => Err(IoError::Shape {
                path: self.path.to_string(),
                field: field.to_string(),
                message: "expected a 3D curve".into(),
            }),
        }
    }

    fn frame(&self, field: &str, f: &FrameDoc) -> Result<Frame, IoError> {
        Frame::new(v3(&f.origin), v3(&f.z), v3(&f.x)).map_err(self.field(field))
    }
}

impl FeatureDoc {
    /// Runs the constructor the document describes.
    pub fn to_geometry(&self, path: &str) -> Result<Geometry, IoError> {
        let cx = Ctx { path };
        let surface = |s: knotwork::Result<knotwork::nurbs::NurbsSurface3>, field: &str| {
            s.map(Geometry::Surface).map_err(cx.field(field))
        };
        let range = |r: &[f64; 2]| (r[0], r[1]);
        match self {
            FeatureDoc::Ruled { curves } => {
                let (a, b) = (
                    cx.curve("curves[0]", &curves[0])?,
                    cx.curve("curves[1]", &curves[1])?,
                );
                surface(construct::ruled(&a, &b), "curves")
            }
            FeatureDoc::Revolve {
                profile,
                axis,
                angle,
            } => {
                let p = cx.curve("profile", profile)?;
                let ax =
                    Axis::new(v3(&axis.origin), v3(&axis.direction)).map_err(cx.field("axis"))?;
                let field = if angle.is_finite() && *angle > 0.0 && *angle <= std::f64::consts::TAU
                {
                    "profile"
                } else {
                    "angle"
                };
                surface(construct::revolve(&p, &ax, *angle), field)
            }
            FeatureDoc::Extrude { curve, vector } => {
                let c = cx.curve("curve", curve)?;
                surface(construct::extrude(&c, v3(vector)), "vector")
            }
            FeatureDoc::Bilinear { corners } => {
                let [a, b, c, d] = corners;
                surface(construct::bilinear(v3(a), v3(b), v3(c), v3(d)), "corners")
            }
            FeatureDoc::Coons {
                v0,
                v1,
                u0,
                u1,
                tolerance,
            } => {
                let t = cx.tolerance("tolerance", *tolerance)?;
                let (a, b) = (cx.curve("v0", v0)?, cx.curve("v1", v1)?);
                let (c, d) = (cx.curve("u0", u0)?, cx.curve("u1", u1)?);
                surface(construct::coons(&a, &b, &c, &d, t), "v0")
            }
            FeatureDoc::Loft {
                sections,
                degree,
                closure,
            } => {
                let secs = sections
                    .iter()
                    .enumerate()
                    .map(|(i, s)| cx.curve(&format!("sections[{i}]"), s))
                    .collect::<Result<Vec<_>, _>>()?;
                surface(construct::loft(&secs, *degree, *closure), "sections")
            }
            FeatureDoc::Sweep {
                profile,
                path: p,
                frame,
                tolerance,
            } => {
                let t = cx.tolerance("tolerance", *tolerance)?;
                let (pr, pa) = (cx.curve("profile", profile)?, cx.curve("path", p)?);
                let rule = match frame {
                    FrameRuleDoc::RotationMinimizing => FrameRule::RotationMinimizing,
                    FrameRuleDoc::Frenet => FrameRule::Frenet,
                };
                surface(construct::sweep(&pr, &pa, rule, t).map(|(s, _)| s), "path")
            }
            FeatureDoc::Plane {
                frame,
                u_range,
                v_range,
            } => {
                let s = Plane {
                    frame: cx.frame("frame", frame)?,
                };
                surface(s.to_nurbs(range(u_range), range(v_range)), "u_range")
            }
            FeatureDoc::Cylinder {
                frame,
                radius,
                u_range,
                v_range,
            } => {
                let s = Cylinder::new(cx.frame("frame", frame)?, *radius)
                    .map_err(cx.field("radius"))?;
                surface(s.to_nurbs(range(u_range), range(v_range)), "u_range")
            }
            FeatureDoc::Cone {
                frame,
                radius,
                semi_angle,
                u_range,
                v_range,
            } => {
                let s = Cone::new(cx.frame("frame", frame)?, *radius, *semi_angle)
                    .map_err(cx.field("semi_angle"))?;
                surface(s.to_nurbs(range(u_range), range(v_range)), "v_range")
            }
            FeatureDoc::Sphere {
                frame,
                radius,
                u_range,
                v_range,
            } => {
                let s =
                    Sphere::new(cx.frame("frame", frame)?, *radius).map_err(cx.field("radius"))?;
                surface(s.to_nurbs(range(u_range), range(v_range)), "v_range")
            }
            FeatureDoc::Torus {
                frame,
                major_radius,
                minor_radius,
                u_range,
                v_range,
            } => {
                let s = Torus::new(cx.frame("frame", frame)?, *major_radius, *minor_radius)
                    .map_err(cx.field("major_radius"))?;
                surface(s.to_nurbs(range(u_range), range(v_range)), "u_range")
            }
            FeatureDoc::ParametricCurve { curve, tolerance } => {
                let t = cx.tolerance("tolerance", *tolerance)?;
                let c = match *curve {
                    ParametricDoc::Helix {
                        radius,
                        pitch,
                        turns,
                    } => ParametricCurve::Helix {
                        radius,
                        pitch,
                        turns,
                    },
                    ParametricDoc::ArchimedesSpiral { a, b, turns } => {
                        ParametricCurve::ArchimedesSpiral { a, b, turns }
                    }
                    ParametricDoc::Viviani { a } => ParametricCurve::Viviani { a },
                    ParametricDoc::Lissajous {
                        amp_x,
                        amp_y,
                        a,
                        b,
                        delta,
                    } => ParametricCurve::Lissajous {
                        amp_x,
                        amp_y,
                        a,
                        b,
                        delta,
                    },
                    ParametricDoc::Superquadric { a, b, n } => {
                        ParametricCurve::Superquadric { a, b, n }
                    }
                    ParametricDoc::Butterfly => ParametricCurve::Butterfly,
                };
                c.to_nurbs(t)
                    .map(|(c, _)| Geometry::Curve3(c))
                    .map_err(cx.field("curve"))
            }
        }
    }
}
