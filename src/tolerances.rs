//! Every numerical tolerance of the crate, in one place, with its meaning.
//!
//! The solver works in the scaled problem `rbar = 1` (position divided by
//! `rbar`, velocity divided by `rbar`); tolerances stated "relative" are
//! relative to the natural scale of the quantity they bound (named on each).

/// Newton on the planar shape equations stops once the complex residual
/// `|log((J + sqrt 2)/(J_data + sqrt 2))|` is below this value (dimensionless,
/// a relative error in the shape invariant `J`).
pub const SHAPE_RESIDUAL: f64 = 4.0 * f64::EPSILON;

/// A Newton step taken from a shape residual below this is the last: its
/// error is of the order of the residual squared (below `1e-18` here), so it
/// is applied with a first-order correction of `P`, `A` and `B` instead of a
/// new evaluation. Not used near the switching surface (`|J + sqrt 2| <
/// 1e-3`), where the second-order term is large.
pub const NEWTON_FINAL_STEP: f64 = 1e-9;

/// Most Newton iterations of the fast planar solver before it reports
/// `SolveStatus::NotConverged`.
pub const MAX_NEWTON_ITERATIONS: usize = 60;

/// Contract checked by [`crate::verify`]: the final state of the closed-form
/// trajectory, `|w(T)| / (rbar T^2) + |z(T)| / (rbar T)` and likewise the
/// reconstructed initial state against the data, relative to the move's scale.
pub const STATE_RESIDUAL: f64 = 1e-11;

/// Contract checked by [`crate::verify`]: `| |r(t)| - rbar | / rbar` at every
/// sampled instant (the control has unit direction by construction).
pub const CONTROL_NORM: f64 = 1e-12;

/// Contract checked by [`crate::verify`]: the Hamiltonian `H(0)` and the
/// transversality condition `1 - rbar |h(T)|` (paper eq. (17)), dimensionless.
pub const TRANSVERSALITY: f64 = 1e-9;

/// Contract checked by [`crate::verify`]: slack allowed on the lower and upper
/// bounds of `T`, relative to `T`.
pub const TIME_BOUND_SLACK: f64 = 1e-12;

/// Contract checked by [`crate::verify`]: near the 1-D switching surface the
/// planar solver evaluates `J + sqrt 2` with cancellation, so the slack on
/// the bounds of `T` grows by this many `eps / sqrt(|J + sqrt 2|)` (relative
/// to `T`). At `|J + sqrt 2| = 1e-8` that is `1.8e-11`.
pub const SWITCHING_SURFACE_FACTOR: f64 = 8.0;

/// Contract checked by [`crate::verify`]: the total turn of the control
/// direction must be below `pi` by at least this (radians). Zero admits the
/// bang-bang limit, which turns by exactly `pi`.
pub const TURN_SLACK: f64 = 0.0;

/// Two vectors are treated as colinear (the 1-D bang-bang case) only when the
/// accurately computed perpendicular part of the velocity is exactly zero or
/// below this fraction of the smallest normal number times the magnitudes;
/// near-colinear data (angles down to 1e-300) goes to the planar solver.
pub const COLINEAR_ABS: f64 = f64::MIN_POSITIVE;

/// A planar solve has converged when its shape residual is below
/// [`SHAPE_RESIDUAL`] or below this multiple of the residual's rounding level
/// (estimated from the moments; large near the switching surface, where
/// `J + sqrt 2` cancels, and near `w0 = 0`, where `|B|` is small).
pub const SHAPE_NOISE_FACTOR: f64 = 64.0;
