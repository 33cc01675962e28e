//! Solid descriptions: the one tree a model's `features` and an implicit scene's
//! `shape` are both written in. The B-rep reader builds the primitives, sweeps, lofts
//! and Booleans exactly; the implicit reader builds fields of the primitives, Booleans,
//! blends and the rest. Each refuses, naming the node, what it cannot build.

use super::features::{AxisDoc, FrameDoc};
use super::model::CurveDoc;
use serde::{Deserialize, Serialize};

/// A field falloff in the squared distance from a blob's centre.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum FalloffDoc {
    /// Blinn's blobby molecules: `b e^(-a r^2)`.
    Blinn { a: f64, b: f64 },
    /// Nishimura's metaballs: piecewise quadratic, zero beyond `b`.
    Nishimura { a: f64, b: f64 },
    /// Wyvill's soft objects: the degree-6 polynomial in `r / radius`.
    Wyvill { radius: f64 },
}

/// One blob of a blobby field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlobDoc {
    pub centre: [f64; 3],
    pub falloff: FalloffDoc,
}

/// One term `coefficient x^i y^j z^k` of an algebraic field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TermDoc {
    pub coefficient: f64,
    pub powers: [u32; 3],
}

/// A solid: a primitive, a sweep or loft, or an operator on solids.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum SolidFeatureDoc {
    Box {
        min: [f64; 3],
        max: [f64; 3],
    },
    CylinderSolid {
        frame: FrameDoc,
        radius: f64,
        height: f64,
    },
    ConeSolid {
        frame: FrameDoc,
        radius: f64,
        height: f64,
        /// The radius at the top: absent or 0 for a cone with its apex there.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        top_radius: Option<f64>,
    },
    SphereSolid {
        frame: FrameDoc,
        radius: f64,
    },
    TorusSolid {
        frame: FrameDoc,
        major: f64,
        minor: f64,
    },
    /// A planar profile (outer loop, then holes; each a list of 3D NURBS curve
    /// documents) moved along `vector`.
    ExtrudedSolid {
        loops: Vec<Vec<CurveDoc>>,
        vector: [f64; 3],
    },
    /// A closed planar profile (3D NURBS curves in a plane through the axis) turned
    /// about the axis through `angle` radians (caps below a full turn).
    RevolvedSolid {
        profile: Vec<CurveDoc>,
        axis: AxisDoc,
        angle: f64,
    },
    /// Closed sections (3D NURBS curves; the first and last planar), lofted with
    /// `degree` across them and capped.
    LoftedSolid {
        sections: Vec<CurveDoc>,
        degree: usize,
    },
    RoundedBox {
        min: [f64; 3],
        max: [f64; 3],
        radius: f64,
    },
    Capsule {
        a: [f64; 3],
        b: [f64; 3],
        radius: f64,
    },
    /// `normal . p <= offset`.
    HalfSpace {
        normal: [f64; 3],
        offset: f64,
    },
    /// Inside where the blobs' summed field exceeds `iso`.
    Blobby {
        blobs: Vec<BlobDoc>,
        iso: f64,
    },
    /// Inside where the polynomial is negative.
    Algebraic {
        terms: Vec<TermDoc>,
    },
    /// Everything inside any operand.
    Union {
        operands: Vec<SolidFeatureDoc>,
    },
    /// The first operand minus all the others.
    Difference {
        operands: Vec<SolidFeatureDoc>,
    },
    /// What is inside every operand.
    Intersection {
        operands: Vec<SolidFeatureDoc>,
    },
    /// The polynomial smooth minimum, blending over `radius`.
    SmoothUnion {
        operands: [Box<SolidFeatureDoc>; 2],
        radius: f64,
    },
    SmoothDifference {
        operands: [Box<SolidFeatureDoc>; 2],
        radius: f64,
    },
    /// The exponential blend `-ln(e^(-k a) + e^(-k b)) / k`.
    ExponentialUnion {
        operands: [Box<SolidFeatureDoc>; 2],
        sharpness: f64,
    },
    /// `(1 - t) a + t b`.
    Morph {
        operands: [Box<SolidFeatureDoc>; 2],
        t: f64,
    },
    /// The shape moved by `p -> matrix p + translation` (rows of the matrix).
    Transform {
        shape: Box<SolidFeatureDoc>,
        #[serde(default = "identity")]
        matrix: [[f64; 3]; 3],
        #[serde(default)]
        translation: [f64; 3],
    },
    /// The exact-distance shape grown by `distance` (shrunk when negative).
    Offset {
        shape: Box<SolidFeatureDoc>,
        distance: f64,
    },
}

pub(crate) fn identity() -> [[f64; 3]; 3] {
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
}
