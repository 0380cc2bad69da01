//! Typed errors of the library.

use thiserror::Error;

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
    /// The data scaled by `1/rbar` is outside `[1e-150, 1e150]` (and not zero).
    #[error("{field} is out of the range solved in f64 (|{field}| / rbar = {magnitude:e}, allowed 1e-150 to 1e150)")]
    OutOfRange {
        /// `"w0"` or `"z0"`.
        field: &'static str,
        /// The scaled magnitude that overflowed.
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
