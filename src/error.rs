//! Typed errors of the library.

use thiserror::Error;

pub use crate::collision::CollisionError;

/// What was wrong with the input of a solve.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum InputError {
    /// A component of the initial position or velocity is NaN or infinite.
    #[error("{field}[{index}] is not finite: {value}")]
    NonFinite {
        /// `"w0"` or `"z0"`.
        field: &'static str,
        /// Index of the offending component.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The acceleration bound is not a positive finite number.
    #[error("rbar must be positive and finite, got {0}")]
    InvalidBound(f64),
    /// Position and velocity have different lengths.
    #[error("w0 has {w0} components but z0 has {z0}")]
    DimensionMismatch {
        /// Length of `w0`.
        w0: usize,
        /// Length of `z0`.
        z0: usize,
    },
    /// The dimension is zero or larger than the dynamic entry point supports.
    #[error("dimension {0} is not supported (1 to {max})", max = crate::MAX_DYNAMIC_DIM)]
    UnsupportedDimension(usize),
    /// The minimum time of this data (or the law's rate, `1/T` times its
    /// shape) overflows f64 or falls below its normal range.
    #[error("the minimum time for this data is out of the range of f64 (largest |{field}| = {magnitude:e}, relative to rbar)")]
    OutOfRange {
        /// `"w0"` or `"z0"`, whichever has the larger component.
        field: &'static str,
        /// That component's magnitude.
        magnitude: f64,
    },
}

/// Errors from [`crate::solve`] and friends.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SolveError {
    /// The input was rejected before solving.
    #[error(transparent)]
    Input(#[from] InputError),
    /// Newton on the shape equations did not converge (a bug: please report
    /// the input, which the error carries).
    #[error("planar solver did not converge for w = {w:?}, z = {z:?} (residual {residual:e})")]
    NotConverged {
        /// Planar position (scaled by 1/rbar).
        w: [f64; 2],
        /// Planar velocity (scaled by 1/rbar).
        z: [f64; 2],
        /// Final residual.
        residual: f64,
    },
}

impl SolveError {
    /// A short machine-readable name of the error kind, used in JSON records.
    pub fn kind(&self) -> &'static str {
        match self {
            SolveError::Input(InputError::NonFinite { .. }) => "non_finite",
            SolveError::Input(InputError::InvalidBound(_)) => "invalid_bound",
            SolveError::Input(InputError::DimensionMismatch { .. }) => "dimension_mismatch",
            SolveError::Input(InputError::UnsupportedDimension(_)) => "unsupported_dimension",
            SolveError::Input(InputError::OutOfRange { .. }) => "out_of_range",
            SolveError::NotConverged { .. } => "not_converged",
        }
    }
}

/// Errors of a robot model's use: chains, kinematics, inverse kinematics,
/// motion and the automatic bound ([`crate::robot`]). Loading has its own
/// [`LoadError`](crate::robot::LoadError), next to the loader, wrapped here
/// as [`RobotError::Load`] where both can occur.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RobotError {
    /// The URDF could not be loaded ([`crate::robot::LoadError`]).
    #[error(transparent)]
    Load(#[from] crate::robot::LoadError),
    /// A link name is not in the model (named by a joint or requested).
    #[error("unknown link `{link}` ({context})")]
    UnknownLink {
        /// The name that was not found.
        link: String,
        /// Where it was named.
        context: String,
    },
    /// A joint on the chain has a type the kinematics does not handle
    /// (floating, planar, spherical), or is a mimic joint (`kind` then
    /// says so: mimic joints are what is unsupported).
    #[error("joint `{joint}` on the chain is unsupported: {kind}")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type as written in the URDF.
        kind: String,
    },
    /// The requested base link is not an ancestor of the tip link.
    #[error("link `{base}` is not an ancestor of `{tip}`: no serial chain from base to tip")]
    NotAChain {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// The model has no single deepest leaf to use as the default tip.
    #[error(
        "no default tip link: the leaves {} are equally deep; name one with --tip",
        short_list(leaves)
    )]
    AmbiguousTip {
        /// The candidate leaves.
        leaves: Vec<String>,
    },
    /// A joint vector has the wrong length.
    #[error("{field} has {got} values but the chain has {expected} joints")]
    JointCount {
        /// The argument, e.g. `"q"`.
        field: &'static str,
        /// Its length.
        got: usize,
        /// The chain's number of joints.
        expected: usize,
    },
    /// A number in the input is NaN or infinite, or a parameter is out of
    /// its range.
    #[error("{field}[{index}] is invalid: {value}")]
    InvalidValue {
        /// The argument.
        field: &'static str,
        /// Index of the offending component (0 for a scalar).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The plan does not start at the tip's position for `q0`.
    #[error("the plan starts {distance:e} m away from the tip's position at q0 (the plan's size: {size:e} m)")]
    StartMismatch {
        /// Distance between the plan's start and FK(q0).
        distance: f64,
        /// The plan's size, which the tolerance is relative to.
        size: f64,
    },
    /// Inverse kinematics lost the Cartesian path (a singularity, or the path
    /// leaves the reachable set or the joint ranges).
    #[error("joint tracking lost at t = {t} s, tip planned at ({}, {}, {}): position error {position_error:e} m, orientation error {orientation_error:e} rad (a singularity, a joint range, or the path leaves the reachable set)", position[0], position[1], position[2])]
    TrackingLost {
        /// Time of the sample that failed.
        t: f64,
        /// Where the plan had the tip then (base frame, m).
        position: [f64; 3],
        /// Position error left at that sample.
        position_error: f64,
        /// Orientation error left at that sample.
        orientation_error: f64,
    },
    /// The Cartesian solve failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// An input or output would need more memory than the library allows.
    #[error("{what} would take {bytes} bytes, above the limit of {limit}; {advice}")]
    TooLarge {
        /// What would be built.
        what: &'static str,
        /// Its estimated size.
        bytes: u64,
        /// The limit.
        limit: u64,
        /// What to change.
        advice: &'static str,
    },
    /// No acceleration bound makes the move respect the joint limits.
    #[error("no rbar in [{lowest:e}, {highest:e}] m/s^2 keeps the move within the joint limits: {cause}")]
    NoFeasibleRbar {
        /// The smallest bound tried.
        lowest: f64,
        /// The largest bound tried.
        highest: f64,
        /// Why: a cause that holds for every bound when there is one,
        /// otherwise the failures at both ends of the range.
        cause: String,
    },
}

impl RobotError {
    /// A short machine-readable name of the error kind, used in JSON records.
    pub fn kind(&self) -> &'static str {
        match self {
            RobotError::Load(e) => e.kind(),
            RobotError::UnknownLink { .. } => "unknown_link",
            RobotError::UnsupportedJoint { .. } => "unsupported_joint",
            RobotError::NotAChain { .. } => "not_a_chain",
            RobotError::AmbiguousTip { .. } => "ambiguous_tip",
            RobotError::JointCount { .. } => "joint_count",
            RobotError::InvalidValue { .. } => "invalid_value",
            RobotError::StartMismatch { .. } => "start_mismatch",
            RobotError::TrackingLost { .. } => "tracking_lost",
            RobotError::Solve(e) => e.kind(),
            RobotError::NoFeasibleRbar { .. } => "no_feasible_rbar",
            RobotError::TooLarge { .. } => "too_large",
        }
    }
}

/// At most eight names, then how many more: keeps a message on one
/// readable line for models with thousands of links.
pub(crate) fn short_list(names: &[String]) -> String {
    const SHOWN: usize = 8;
    if names.len() <= SHOWN {
        names.join(", ")
    } else {
        format!(
            "{}, ... and {} more",
            names[..SHOWN].join(", "),
            names.len() - SHOWN
        )
    }
}
