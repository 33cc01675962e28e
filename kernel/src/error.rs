//! The kernel's error type: one variant per validation check, each carrying the
//! context (index, value, parameter) a caller needs to act on it.

use thiserror::Error;

/// Which parametric direction of a surface an error refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// The curve itself, or the u direction of a surface.
    U,
    /// The v direction of a surface.
    V,
}

impl std::fmt::Display for Direction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Direction::U => "u",
            Direction::V => "v",
        })
    }
}

/// Every fallible kernel operation returns this error.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    #[error("degree must be at least 1, got 0")]
    DegreeZero,
    #[error("degree {degree} is above the supported maximum {max}")]
    DegreeTooHigh { degree: usize, max: usize },
    #[error("degree {degree} needs at least {} control points, got {count}", degree + 1)]
    TooFewControlPoints { degree: usize, count: usize },
    #[error(
        "knot vector has {found} knots but {count} control points of degree {degree} need {expected} (control points + degree + 1)"
    )]
    KnotCountMismatch {
        expected: usize,
        found: usize,
        count: usize,
        degree: usize,
    },
    #[error(
        "knot vector has {found} knots, two short of the {expected} needed: this looks like the openNURBS convention without the end knots; add one knot at each end"
    )]
    KnotVectorTwoShort { expected: usize, found: usize },
    #[error("knot {index} is not finite ({value})")]
    KnotNotFinite { index: usize, value: f64 },
    #[error("knots decrease at index {index}: {previous} then {value}")]
    KnotsDecreasing {
        index: usize,
        previous: f64,
        value: f64,
    },
    #[error("knot {value} at index {index} has multiplicity {multiplicity}, more than degree + 1 = {max}")]
    KnotMultiplicityTooHigh {
        index: usize,
        value: f64,
        multiplicity: usize,
        max: usize,
    },
    #[error("{what}: {count} is more than the supported {max}")]
    TooLarge {
        what: &'static str,
        count: usize,
        max: usize,
    },
    #[error("the parameter domain [{start}, {end}] is empty")]
    EmptyDomain { start: f64, end: f64 },
    #[error("weight {index} is {weight}; weights must be finite and positive")]
    InvalidWeight { index: usize, weight: f64 },
    #[error("control point {index} has a non-finite coordinate")]
    ControlPointNotFinite { index: usize },
    #[error("{what} has {found} entries, expected {expected}")]
    LengthMismatch {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    /// An iterative computation used up its budget before converging.
    #[error("{what} did not converge within its budget of {budget} evaluations")]
    BudgetExceeded { what: &'static str, budget: usize },
    #[error("parameter {value} is outside the domain [{start}, {end}]")]
    ParameterOutOfDomain { value: f64, start: f64, end: f64 },
    #[error("parameter {value} is not finite")]
    ParameterNotFinite { value: f64 },
    #[error("parameters must be sorted ascending: {previous} then {value} at index {index}")]
    ParametersNotSorted {
        index: usize,
        previous: f64,
        value: f64,
    },
    #[error("inserting knot {value} would raise its multiplicity to {multiplicity}, more than the degree {degree}")]
    InsertionExceedsDegree {
        value: f64,
        multiplicity: usize,
        degree: usize,
    },
    #[error("knot {value} cannot be removed {requested} time(s) within tolerance {tolerance} (removed {removed})")]
    KnotRemovalFailed {
        value: f64,
        requested: usize,
        removed: usize,
        tolerance: f64,
    },
    #[error("knot {value} is not an interior knot of the curve")]
    NotAnInteriorKnot { value: f64 },
    #[error("target degree {target} is below the current degree {current}")]
    DegreeNotRaised { current: usize, target: usize },
    #[error("tolerance must be finite and positive, got {value}")]
    InvalidTolerance { value: f64 },
    #[error("{what} needs at least {min} points, got {count}")]
    TooFewPoints {
        what: &'static str,
        min: usize,
        count: usize,
    },
    #[error("point {index} has a non-finite coordinate")]
    PointNotFinite { index: usize },
    #[error("points {first} and {second} coincide, so the parametrization is degenerate")]
    CoincidentPoints { first: usize, second: usize },
    #[error("the linear system of {what} is singular")]
    SingularSystem { what: &'static str },
    #[error(
        "the edge's curve ends {gap:.3e} from its {end} vertex, beyond the vertex's tolerance {tolerance:.1e}"
    )]
    EdgeMissesVertex {
        end: &'static str,
        gap: f64,
        tolerance: f64,
    },
    #[error("{what} is degenerate: {why}")]
    Degenerate {
        what: &'static str,
        why: &'static str,
    },
    #[error("arc sweep {sweep} rad must be finite, non-zero and at most 2*pi")]
    InvalidSweep { sweep: f64 },
    #[error("radius {value} must be finite and positive")]
    InvalidRadius { value: f64 },
    #[error("{what} is not finite")]
    NotFinite { what: &'static str },
    #[error("surface control net row {row} has {found} points, expected {expected}")]
    RaggedControlNet {
        row: usize,
        expected: usize,
        found: usize,
    },
    #[error("{what} has zero length")]
    ZeroLengthVector { what: &'static str },
    #[error("angle {angle} rad is outside (0, 2*pi]")]
    AngleOutOfRange { angle: f64 },
    #[error("the profile lies on the revolution axis: the surface would be a line")]
    ProfileOnAxis,
    #[error("the profile crosses the revolution axis (control point {index} is on the other side), so the surface would intersect itself")]
    ProfileCrossesAxis { index: usize },
    #[error("the extrusion direction lies in the plane of the planar profile, so the surface would fold onto that plane")]
    ExtrusionInProfilePlane,
    #[error("boundary curves do not meet at corner {corner} (gap {gap})")]
    CornerMismatch { corner: &'static str, gap: f64 },
    #[error("section {index} is {found} but section 0 is {expected}: sections must be all closed or all open")]
    IncompatibleSections {
        index: usize,
        expected: &'static str,
        found: &'static str,
    },
    #[error("{what} is not supported: {why}")]
    Unsupported {
        what: &'static str,
        why: &'static str,
    },
    #[error("trim: {0}")]
    Trim(#[from] TrimError),
    #[error("face {face} cannot be meshed: {why}")]
    Tessellation { face: usize, why: String },
    #[error("edge {edge} cannot be meshed: {why}")]
    MeshEdge { edge: usize, why: String },
    #[error("{what} {index} does not exist in the model")]
    UnknownId { what: &'static str, index: usize },
    #[error("{direction} direction: {source}")]
    InDirection {
        direction: Direction,
        #[source]
        source: Box<Error>,
    },
}

impl Error {
    /// Wraps an error so it names the surface direction it came from.
    pub fn in_direction(self, direction: Direction) -> Error {
        Error::InDirection {
            direction,
            source: Box::new(self),
        }
    }
}

/// What is wrong with a face's trim loops. Loops are numbered 0 (outer), 1.. (holes).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum TrimError {
    #[error("loop {loop_index} has no edges")]
    EmptyLoop { loop_index: usize },
    #[error("loop {loop_index} is not closed: edge use {coedge} ends {gap} away from where the next begins")]
    LoopNotClosed {
        loop_index: usize,
        coedge: usize,
        gap: f64,
    },
    #[error("loop {loop_index} runs {found} but must run {expected} (signed area {signed_area})")]
    WrongOrientation {
        loop_index: usize,
        expected: &'static str,
        found: &'static str,
        signed_area: f64,
    },
    #[error("loop {loop_index} intersects itself near uv ({u}, {v})")]
    SelfIntersecting { loop_index: usize, u: f64, v: f64 },
    #[error("hole {loop_index} is not inside the outer loop")]
    HoleOutside { loop_index: usize },
    #[error("holes {first} and {second} overlap")]
    HolesOverlap { first: usize, second: usize },
    #[error("edge use {coedge} of loop {loop_index}: the pcurve is {distance} from the 3D edge (tolerance {tolerance})")]
    PcurveMismatch {
        loop_index: usize,
        coedge: usize,
        distance: f64,
        tolerance: f64,
    },
}

/// Shorthand for kernel results.
pub type Result<T, E = Error> = std::result::Result<T, E>;
