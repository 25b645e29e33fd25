//! The one error type of the core crate.
use thiserror::Error;

/// Everything that can be wrong with an input to the core crate.
///
/// Every variant names the problem and, where there is one, the place (control point index or
/// curve parameter) so that the message alone tells a user what to change.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GraspError {
    /// A coordinate is NaN or infinite.
    #[error("control point {index} has a non-finite coordinate ({value})")]
    NonFinite {
        /// Index of the offending control point.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A coordinate is too large for the solvers' arithmetic (see
    /// [`crate::geometry::MAX_COORDINATE`]).
    #[error("control point {index} has a coordinate of magnitude {value:e}, above the {max:e} the solvers can square without overflow: rescale the object")]
    CoordinateTooLarge {
        /// Index of the offending control point.
        index: usize,
        /// The offending value.
        value: f64,
        /// The bound.
        max: f64,
    },
    /// Fewer control points than the curve type needs.
    #[error("a {kind} uniform cubic B-spline needs at least {needed} control points, got {got}")]
    TooFewPoints {
        /// "closed" or "open".
        kind: &'static str,
        /// The minimum number.
        needed: usize,
        /// The number given.
        got: usize,
    },
    /// The control points have the wrong number of coordinates.
    #[error("control points must have {expected} coordinates each, got {got}")]
    WrongDimension {
        /// Expected number of coordinates.
        expected: usize,
        /// Number given.
        got: usize,
    },
    /// p'(u) = 0 somewhere (or could not be proved non-zero): the curve is not regular.
    #[error("the curve is not regular: p'(u) vanishes (|p'| <= {speed:.3e}) near u = {u:.6} in segment {segment}")]
    Irregular {
        /// Segment index.
        segment: usize,
        /// Approximate global parameter of the stationary point.
        u: f64,
        /// The smallest speed seen there.
        speed: f64,
    },
    /// A curve (closed, or one open piece) crosses or touches itself.
    #[error("the curve intersects itself: p({u1:.6}) = p({u2:.6}) = ({x:.6}, {y:.6})")]
    SelfIntersecting {
        /// First parameter.
        u1: f64,
        /// Second parameter.
        u2: f64,
        /// x of the crossing.
        x: f64,
        /// y of the crossing.
        y: f64,
    },
    /// Two open pieces of one boundary (or one piece in an object of several) meet somewhere
    /// other than at a junction (the end of one piece and the start of the next).
    #[error("the boundary meets itself: piece {piece1} at u = {u1:.6} and piece {piece2} at u = {u2:.6} are both at ({x:.6}, {y:.6}); pieces of one boundary may only share the end of one piece with the start of the next")]
    PiecesIntersect {
        /// First piece.
        piece1: usize,
        /// Parameter on the first piece.
        u1: f64,
        /// Second piece.
        piece2: usize,
        /// Parameter on the second piece.
        u2: f64,
        /// x of the common point.
        x: f64,
        /// y of the common point.
        y: f64,
    },
    /// A closed curve that encloses no area (all points collinear, or a curve folded onto itself).
    #[error("the closed curve encloses zero area (signed area {area:.3e}): its orientation cannot be decided")]
    ZeroArea {
        /// The signed area found.
        area: f64,
    },
    /// The friction coefficient is not a positive finite number.
    #[error("the friction coefficient mu must be finite and > 0, got {0}")]
    InvalidFriction(f64),
    /// The torsional friction coefficient is not a non-negative finite number.
    #[error("the torsional friction coefficient gamma must be finite and >= 0, got {0}")]
    InvalidTorsion(f64),
    /// The spring constant is not a positive finite number.
    #[error("the spring constant kappa must be finite and > 0, got {0}")]
    InvalidKappa(f64),
    /// A parameter outside the curve's domain.
    #[error("parameter {value} is outside the domain [{lo}, {hi}] of the curve")]
    ParameterOutOfRange {
        /// The value given.
        value: f64,
        /// Lower end of the domain.
        lo: f64,
        /// Upper end of the domain.
        hi: f64,
    },
    /// A malformed option (width filter, excluded interval, thread count, depth...).
    #[error("invalid option {name}: {reason}")]
    InvalidOption {
        /// The option's name.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The object has no piece, or pieces of mixed kinds.
    #[error("invalid object: {0}")]
    InvalidObject(String),
    /// An error in one of the two curves of a spherical product (R-1: both must be valid,
    /// regular uniform cubic B-splines).
    #[error("{curve}: {source}")]
    InCurve {
        /// "profile" or "section".
        curve: &'static str,
        /// What is wrong with it.
        source: Box<GraspError>,
    },
    /// the profile does not start or end on the axis (`f1 ≠ 0` at a pole).
    #[error("profile: the pole at u = {u} is off the axis: f1({u}) = {r:.6e} (R-2 needs f1 = 0 at both ends; mirror the end control points, docs/conventions.md)")]
    ProfileEndOffAxis {
        /// The end parameter (0 or m).
        u: f64,
        /// The distance from the axis there.
        r: f64,
    },
    /// the profile touches or crosses the axis between its ends.
    #[error("profile: it touches or crosses the axis inside, near u = {u:.6} (f1 = {r:.6e}); R-2 needs f1 > 0 for 0 < u < m")]
    ProfileTouchesAxis {
        /// Approximate parameter of the touching point.
        u: f64,
        /// f1 there.
        r: f64,
    },
    /// the profile's tangent at a pole is not horizontal (the surface would have a cone point).
    #[error("profile: the tangent at the pole u = {u} is not horizontal: slope f2'/f1' = {slope:.6e} (R-2 needs f2'({u}) = 0)")]
    PoleNotHorizontal {
        /// The end parameter (0 or m).
        u: f64,
        /// The slope there.
        slope: f64,
    },
    /// the section is not star-shaped about the axis (`g1 g2' − g1' g2` vanishes).
    #[error("section: not star-shaped about the axis near v = {v:.6}: g1 g2' - g1' g2 = {cross:.6e} (R-3 needs it non-zero everywhere)")]
    SectionNotStarShaped {
        /// Approximate parameter where the cross product vanishes or changes sign.
        v: f64,
        /// Its value there.
        cross: f64,
    },
    /// the star-shaped section goes round the axis more than once (or the wrong number of
    /// times): each ray from the axis would meet it `|winding|` times.
    #[error("section: it winds {winding} times round the axis (R-3 needs a star-shaped section that goes round it exactly once, so that every ray from the axis meets it once)")]
    SectionWinding {
        /// The winding number of the section about the axis.
        winding: i64,
    },
    /// A superquadric radius that is not finite, > 0 and at most
    /// [`crate::geometry::MAX_COORDINATE`].
    #[error("superquadric: radius a{} must be finite, > 0 and at most 1e60, got {value}", .index + 1)]
    InvalidRadius {
        /// 0, 1 or 2.
        index: usize,
        /// The value given.
        value: f64,
    },
    /// A superquadric exponent outside `[MIN_EXPONENT, 2)` (at 2 and beyond the surface is not
    /// smooth and convex; below `MIN_EXPONENT` its powers `|x|^(2/e)` leave the range of a float).
    #[error("superquadric: exponent e{} must be in [0.05, 2), got {value}", .index + 1)]
    InvalidExponent {
        /// 0 or 1.
        index: usize,
        /// The value given.
        value: f64,
    },
    /// A contact (point and normal) given as plain data is malformed.
    #[error("invalid contact: {0}")]
    InvalidContact(String),
    /// A gripper parameter is out of range.
    #[error("invalid gripper: {0}")]
    InvalidGripper(String),
    /// A triangle mesh given for an interference check is malformed.
    #[error("invalid mesh: {0}")]
    InvalidMesh(String),
    /// The conic solver did not reach an answer (never reported as a verdict).
    #[error("the conic solver failed: {0}")]
    SolverFailed(String),
    /// Data given to a fit is unusable: too few samples, a non-finite coordinate, points that
    /// coincide or are collinear, samples that cannot be ordered into one contour.
    #[error("fit: {0}")]
    BadData(String),
    /// A fit could not meet what was asked of it (a tolerance, or a valid object).
    #[error("fit: {0}")]
    FitFailed(String),
    /// The call was cancelled through its [`crate::Control`] before it finished (a search that
    /// has a proof record returns its partial result instead, with `proof.stopped` set).
    #[error("the search was cancelled before it finished")]
    Cancelled,
    /// A bug: a panic caught at a boundary (a batch slot, the Python bindings), never the
    /// caller's fault.
    #[error("internal error (a bug: please report it with the input that caused it): {0}")]
    Internal(String),
}

/// Result alias of the core crate.
pub type Result<T> = std::result::Result<T, GraspError>;

/// Checks a friction coefficient (finite, > 0).
pub fn check_mu(mu: f64) -> Result<()> {
    if mu.is_finite() && mu > 0.0 {
        Ok(())
    } else {
        Err(GraspError::InvalidFriction(mu))
    }
}

/// Checks a spring constant (finite, > 0).
pub fn check_kappa(kappa: f64) -> Result<()> {
    if kappa.is_finite() && kappa > 0.0 {
        Ok(())
    } else {
        Err(GraspError::InvalidKappa(kappa))
    }
}

/// Checks a torsional friction coefficient (finite, >= 0).
pub fn check_gamma(gamma: f64) -> Result<()> {
    if gamma.is_finite() && gamma >= 0.0 {
        Ok(())
    } else {
        Err(GraspError::InvalidTorsion(gamma))
    }
}
