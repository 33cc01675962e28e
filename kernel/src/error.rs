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
    /// A curve or surface of degree 0 was asked for.
    #[error("degree must be at least 1, got 0")]
    DegreeZero,
    /// The degree exceeds what the fixed-size evaluators support.
    #[error("degree {degree} is above the supported maximum {max}")]
    DegreeTooHigh {
        /// The degree given.
        degree: usize,
        /// The highest supported degree.
        max: usize,
    },
    /// Fewer than `degree + 1` control points.
    #[error("degree {degree} needs at least {} control points, got {count}", degree + 1)]
    TooFewControlPoints {
        /// The degree given.
        degree: usize,
        /// The control points given.
        count: usize,
    },
    /// The knot vector's length is not control points + degree + 1.
    #[error(
        "knot vector has {found} knots but {count} control points of degree {degree} need {expected} (control points + degree + 1)"
    )]
    KnotCountMismatch {
        /// The knots needed.
        expected: usize,
        /// The knots given.
        found: usize,
        /// The control points given.
        count: usize,
        /// The degree given.
        degree: usize,
    },
    /// The knot vector is two short: openNURBS's convention without the end knots.
    #[error(
        "knot vector has {found} knots, two short of the {expected} needed: this looks like the openNURBS convention without the end knots; add one knot at each end"
    )]
    KnotVectorTwoShort {
        /// The knots needed.
        expected: usize,
        /// The knots given.
        found: usize,
    },
    /// A knot is NaN or infinite.
    #[error("knot {index} is not finite ({value})")]
    KnotNotFinite {
        /// Its index in the knot vector.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The knots decrease somewhere.
    #[error("knots decrease at index {index}: {previous} then {value}")]
    KnotsDecreasing {
        /// The index of the smaller knot.
        index: usize,
        /// The knot before it.
        previous: f64,
        /// The knot at `index`.
        value: f64,
    },
    /// A knot is repeated more than degree + 1 times.
    #[error("knot {value} at index {index} has multiplicity {multiplicity}, more than degree + 1 = {max}")]
    KnotMultiplicityTooHigh {
        /// The index where the run of the knot starts.
        index: usize,
        /// The knot.
        value: f64,
        /// How often it appears.
        multiplicity: usize,
        /// The most it may appear.
        max: usize,
    },
    /// An input is larger than the kernel's limit for it (memory or budget).
    #[error("{what}: {count} is more than the supported {max}")]
    TooLarge {
        /// What was counted.
        what: &'static str,
        /// How many were asked for.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A parameter range is empty (or reversed).
    #[error("the parameter domain [{start}, {end}] is empty")]
    EmptyDomain {
        /// Where the range starts.
        start: f64,
        /// Where it ends.
        end: f64,
    },
    /// A weight is not finite and positive.
    #[error("weight {index} is {weight}; weights must be finite and positive")]
    InvalidWeight {
        /// The control point it belongs to.
        index: usize,
        /// Its value.
        weight: f64,
    },
    /// A control point has a NaN or infinite coordinate.
    #[error("control point {index} has a non-finite coordinate")]
    ControlPointNotFinite {
        /// Its index.
        index: usize,
    },
    /// Two inputs that must have the same length do not.
    #[error("{what} has {found} entries, expected {expected}")]
    LengthMismatch {
        /// The input that is off.
        what: &'static str,
        /// The length needed.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// An iterative computation used up its budget before converging.
    #[error("{what} did not converge within its budget of {budget} evaluations")]
    BudgetExceeded {
        /// The computation.
        what: &'static str,
        /// Its budget.
        budget: usize,
    },
    /// A parameter lies outside the domain.
    #[error("parameter {value} is outside the domain [{start}, {end}]")]
    ParameterOutOfDomain {
        /// The parameter.
        value: f64,
        /// The domain's start.
        start: f64,
        /// The domain's end.
        end: f64,
    },
    /// A parameter is NaN or infinite.
    #[error("parameter {value} is not finite")]
    ParameterNotFinite {
        /// The parameter.
        value: f64,
    },
    /// Parameters that must ascend do not.
    #[error("parameters must be sorted ascending: {previous} then {value} at index {index}")]
    ParametersNotSorted {
        /// The index of the one out of order.
        index: usize,
        /// The parameter before it.
        previous: f64,
        /// The parameter at `index`.
        value: f64,
    },
    /// Knot insertion would make a knot's multiplicity exceed the degree.
    #[error("inserting knot {value} would raise its multiplicity to {multiplicity}, more than the degree {degree}")]
    InsertionExceedsDegree {
        /// The knot.
        value: f64,
        /// The multiplicity it would reach.
        multiplicity: usize,
        /// The degree.
        degree: usize,
    },
    /// A knot cannot be removed as often as asked within the tolerance.
    #[error("knot {value} cannot be removed {requested} time(s) within tolerance {tolerance} (removed {removed})")]
    KnotRemovalFailed {
        /// The knot.
        value: f64,
        /// The removals asked for.
        requested: usize,
        /// The removals that held.
        removed: usize,
        /// The tolerance.
        tolerance: f64,
    },
    /// The knot to remove is not an interior knot.
    #[error("knot {value} is not an interior knot of the curve")]
    NotAnInteriorKnot {
        /// The knot.
        value: f64,
    },
    /// Degree elevation to a degree below the current one.
    #[error("target degree {target} is below the current degree {current}")]
    DegreeNotRaised {
        /// The current degree.
        current: usize,
        /// The degree asked for.
        target: usize,
    },
    /// A tolerance is not finite and positive.
    #[error("tolerance must be finite and positive, got {value}")]
    InvalidTolerance {
        /// The value given.
        value: f64,
    },
    /// Fewer points than a fit or construction needs.
    #[error("{what} needs at least {min} points, got {count}")]
    TooFewPoints {
        /// The construction.
        what: &'static str,
        /// The fewest it takes.
        min: usize,
        /// The points given.
        count: usize,
    },
    /// A point has a NaN or infinite coordinate.
    #[error("point {index} has a non-finite coordinate")]
    PointNotFinite {
        /// Its index.
        index: usize,
    },
    /// Two consecutive data points coincide, so chord-length parameters are degenerate.
    #[error("points {first} and {second} coincide, so the parametrization is degenerate")]
    CoincidentPoints {
        /// The first point's index.
        first: usize,
        /// The second point's index.
        second: usize,
    },
    /// A linear system (interpolation, fitting) is singular.
    #[error("the linear system of {what} is singular")]
    SingularSystem {
        /// The computation.
        what: &'static str,
    },
    /// An edge's curve does not end at its vertex within the vertex's tolerance.
    #[error(
        "the edge's curve ends {gap:.3e} from its {end} vertex, beyond the vertex's tolerance {tolerance:.1e}"
    )]
    EdgeMissesVertex {
        /// Which end: "start" or "end".
        end: &'static str,
        /// How far the curve ends from the vertex.
        gap: f64,
        /// The vertex's tolerance.
        tolerance: f64,
    },
    /// The surface normal is undefined at a point: the partial derivatives are parallel
    /// (a pole, an apex, a cusp). Callers that can step off the point do.
    #[error("the surface normal at ({u}, {v}) is undefined: the partial derivatives are parallel")]
    SingularNormal {
        /// The u parameter.
        u: f64,
        /// The v parameter.
        v: f64,
    },
    /// A curve's tangent is undefined at a parameter: its first derivative vanishes.
    #[error("the curve's tangent at {t} is undefined: the first derivative vanishes")]
    SingularTangent {
        /// The parameter.
        t: f64,
    },
    /// The Frenet frame is undefined where the curvature is zero (a straight piece):
    /// rotation-minimizing frames have no such gap.
    #[error("the curve's curvature at {t} is zero, so its principal normal is undefined")]
    ZeroCurvature {
        /// The parameter.
        t: f64,
    },
    /// Curves that must lie in one plane do not.
    #[error("{what}: its curves do not lie in one plane")]
    NotPlanar {
        /// What was to be planar.
        what: &'static str,
    },
    /// A loop that must bound a region encloses no area.
    #[error("{what} encloses no area")]
    NoArea {
        /// The loop.
        what: &'static str,
    },
    /// An input is degenerate in a way no other variant names (the message says how).
    #[error("{what} is degenerate: {why}")]
    Degenerate {
        /// The input.
        what: &'static str,
        /// What is wrong with it.
        why: &'static str,
    },
    /// An arc's sweep angle is not finite, zero, or more than a full turn.
    #[error("arc sweep {sweep} rad must be finite, non-zero and at most 2*pi")]
    InvalidSweep {
        /// The sweep given.
        sweep: f64,
    },
    /// A radius is not finite and positive.
    #[error("radius {value} must be finite and positive")]
    InvalidRadius {
        /// The radius given.
        value: f64,
    },
    /// A subdivision scheme's tension outside the range where its limit is smooth.
    #[error(
        "the four-point scheme's tension {value} is outside 0..1/8, where its limit is smooth"
    )]
    TensionOutOfRange {
        /// The tension given.
        value: f64,
    },
    /// An input is NaN or infinite.
    #[error("{what} is not finite")]
    NotFinite {
        /// The input.
        what: &'static str,
    },
    /// A surface's control net has rows of different lengths.
    #[error("surface control net row {row} has {found} points, expected {expected}")]
    RaggedControlNet {
        /// The row.
        row: usize,
        /// The length of the first row.
        expected: usize,
        /// This row's length.
        found: usize,
    },
    /// A vector that must have a direction has zero length.
    #[error("{what} has zero length")]
    ZeroLengthVector {
        /// The vector.
        what: &'static str,
    },
    /// An angle lies outside `(0, 2 pi]`.
    #[error("angle {angle} rad is outside (0, 2*pi]")]
    AngleOutOfRange {
        /// The angle given.
        angle: f64,
    },
    /// A revolution profile lies on its axis.
    #[error("the profile lies on the revolution axis: the surface would be a line")]
    ProfileOnAxis,
    /// A revolution profile crosses its axis, so the surface would intersect itself.
    #[error("the profile crosses the revolution axis (control point {index} is on the other side), so the surface would intersect itself")]
    ProfileCrossesAxis {
        /// The control point on the far side.
        index: usize,
    },
    /// An extrusion direction lies in the plane of its planar profile.
    #[error("the extrusion direction lies in the plane of the planar profile, so the surface would fold onto that plane")]
    ExtrusionInProfilePlane,
    /// A Coons patch's boundary curves do not meet at a corner.
    #[error("boundary curves do not meet at corner {corner} (gap {gap})")]
    CornerMismatch {
        /// The corner.
        corner: &'static str,
        /// How far apart the curves end there.
        gap: f64,
    },
    /// Loft sections mix closed and open curves.
    #[error("section {index} is {found} but section 0 is {expected}: sections must be all closed or all open")]
    IncompatibleSections {
        /// The section that differs.
        index: usize,
        /// What section 0 is.
        expected: &'static str,
        /// What this section is.
        found: &'static str,
    },
    /// A case the kernel does not handle yet, named (never approximated).
    #[error("{what} is not supported: {why}")]
    Unsupported {
        /// The case.
        what: &'static str,
        /// Why, and what to do instead.
        why: &'static str,
    },
    /// A pair of faces a Boolean operation meets in a configuration the kernel does not
    /// handle yet (named, never approximated).
    #[error("faces {} and {}: {what} is not supported: {why}", faces.0, faces.1)]
    UnsupportedFacePair {
        /// The two faces' indices.
        faces: (usize, usize),
        /// The case.
        what: &'static str,
        /// Why.
        why: &'static str,
    },
    /// A face a Boolean operation cannot split or place yet (named, never approximated).
    #[error("face {face}: {what} is not supported: {why}")]
    UnsupportedFace {
        /// The face's index.
        face: usize,
        /// The case.
        what: &'static str,
        /// Why.
        why: &'static str,
    },
    /// An operand of a Boolean operation is not a valid closed solid.
    #[error("operand {operand} is not a valid closed solid: {why}")]
    InvalidOperand {
        /// The operand's position (0 for the first).
        operand: usize,
        /// What is wrong.
        why: String,
    },
    /// A Boolean operation assembled a result that fails the shell check: a case it
    /// mishandles, reported instead of returned.
    #[error("the result is not a valid closed solid: {why}")]
    InvalidResult {
        /// What is wrong.
        why: String,
    },
    /// No pcurve of a curve on a surface could be found or fitted.
    #[error("no pcurve: {why}")]
    NoPcurve {
        /// Why.
        why: String,
    },
    /// A face's trim loops are invalid.
    #[error("trim: {0}")]
    Trim(#[from] TrimError),
    /// A face could not be meshed within its tolerances and budget.
    #[error("face {face} cannot be meshed: {why}")]
    Tessellation {
        /// The face's index.
        face: usize,
        /// Why.
        why: String,
    },
    /// An edge could not be discretized within its tolerances and budget.
    #[error("edge {edge} cannot be meshed: {why}")]
    MeshEdge {
        /// The edge's index.
        edge: usize,
        /// Why.
        why: String,
    },
    /// An id names no entity of the model.
    #[error("{what} {index} does not exist in the model")]
    UnknownId {
        /// The kind of entity.
        what: &'static str,
        /// The index given.
        index: usize,
    },
    /// An error of one direction of a surface.
    #[error("{direction} direction: {source}")]
    InDirection {
        /// The direction.
        direction: Direction,
        /// The error in that direction.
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
    /// A loop has no edge uses.
    #[error("loop {loop_index} has no edges")]
    EmptyLoop {
        /// The loop.
        loop_index: usize,
    },
    /// An edge use ends away from where the next begins.
    #[error("loop {loop_index} is not closed: edge use {coedge} ends {gap} away from where the next begins")]
    LoopNotClosed {
        /// The loop.
        loop_index: usize,
        /// The edge use.
        coedge: usize,
        /// The gap in the parameter plane.
        gap: f64,
    },
    /// The outer loop runs clockwise, or a hole counter-clockwise.
    #[error("loop {loop_index} runs {found} but must run {expected} (signed area {signed_area})")]
    WrongOrientation {
        /// The loop.
        loop_index: usize,
        /// The way it must run.
        expected: &'static str,
        /// The way it runs.
        found: &'static str,
        /// Its signed area in the parameter plane.
        signed_area: f64,
    },
    /// A loop crosses itself.
    #[error("loop {loop_index} intersects itself near uv ({u}, {v})")]
    SelfIntersecting {
        /// The loop.
        loop_index: usize,
        /// Where, in u.
        u: f64,
        /// Where, in v.
        v: f64,
    },
    /// A hole lies outside the outer loop.
    #[error("hole {loop_index} is not inside the outer loop")]
    HoleOutside {
        /// The hole's loop.
        loop_index: usize,
    },
    /// Two holes overlap.
    #[error("holes {first} and {second} overlap")]
    HolesOverlap {
        /// One hole's loop.
        first: usize,
        /// The other's.
        second: usize,
    },
    /// A pcurve does not follow its 3D edge within the edge's tolerance.
    #[error("edge use {coedge} of loop {loop_index}: the pcurve is {distance} from the 3D edge (tolerance {tolerance})")]
    PcurveMismatch {
        /// The loop.
        loop_index: usize,
        /// The edge use.
        coedge: usize,
        /// The largest distance found.
        distance: f64,
        /// The edge's tolerance.
        tolerance: f64,
    },
}

/// Shorthand for kernel results.
pub type Result<T, E = Error> = std::result::Result<T, E>;
