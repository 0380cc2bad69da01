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
/// 1e-3`) or near bang-bang (`|p2| < 1e-3 |P|`), where the second-order
/// term is large.
pub const NEWTON_FINAL_STEP: f64 = 1e-9;

/// Below this `|J + sqrt 2|` the solver also tries Newton in the coordinates
/// `(ln|G|, Re G / |G|^2)` of the switching surface when the plain shape
/// Newton fails (the same bound as the edge chart of the start table).
pub const NEAR_SWITCHING_SURFACE: f64 = 0.05;

/// Data whose shape is this close to the switching surface
/// (`|J + sqrt 2|`, dimensionless) get a refinement on the state equations,
/// which carry no cancellation.
pub const STATE_REFINEMENT_BELOW: f64 = 1e-2;

/// Planar data next to the switching surface whose velocity across `w` is
/// below this fraction of the velocity along it get a second start for the
/// double-double finish, from the 1-D law of the part along `w` (where the
/// f64 solve can stop on a near-root: `solver::colinear_start`).
pub const COLINEAR_START_BELOW: f64 = 1e-4;

/// A refinement on the state equations is accepted (and makes the solve
/// converged) when its error in the verification's measure
/// (`|dw| / (rbar T^2) + |dz| / (rbar T)`) is below this, inside
/// [`STATE_RESIDUAL`], the verification contract.
pub const STATE_REFINED: f64 = 8e-12;

/// The double-double finish next to the switching surface
/// (`solver::precise`, residuals of the scaled state equations relative to
/// the data's size): Newton on the four state equations has converged at
/// this (their double-double floor is near `1e-31`).
pub const PRECISE_STATE_CONVERGED: f64 = 1e-28;

/// A shape solution of the double-double finish is taken as it is when its
/// state residual is below this (the independent reference certifies a
/// root at the same level).
pub const PRECISE_STATE_ACCEPTED: f64 = 1e-26;

/// A shape solution that the state equations cannot finish is still taken
/// below this: 1e4 below f64's resolution of them. Where `|J + sqrt 2|` is
/// near 1e-12 the shape's floor, which grows as `1/|J + sqrt 2|^2`, stops it
/// there, and the reference certifies its `T`.
pub const PRECISE_STATE_CLOSE: f64 = 1e-20;

/// When nothing else of the double-double finish is taken, the lowest
/// state residual its Newton runs reached without converging is still
/// taken below this, under f64's own resolution of the state equations:
/// on 3-D data within rounding of the 1-D switching curve, 1e-14 off
/// colinear, Newton crawls there (by a tenth a step from about 4e-17)
/// while the f64 solution it would otherwise keep misses the data by 3e-11
/// to 8e-11 of the move's scale.
pub const PRECISE_STATE_CRAWLED: f64 = 1e-16;

/// A costate slope `P = (p1, p2)` is near bang-bang when `p2^2` is below
/// this times `|P|^2` (the costate line passes within `sqrt` of this of the
/// origin, relative): there the moments curve sharply in `P`, Newton's last
/// step is not shortened, and the solve is finished on the state equations
/// (the shape is steep in the unknowns, whose rounding alone left `T` up to
/// 160 eps low on data 1e-15 to 6e-12 rad off colinear).
pub const NEAR_BANG_BANG: f64 = 1e-6;

/// Data whose velocity is within this angle (rad, as `|z0 perp| / |z0|`) of
/// the line of the position is solved as colinear (the exact 1-D law): the
/// planar solver's `T` loses up to 1e-14 there (found by
/// `tests/verify_certificate.rs` at 3.5e-17 rad), while the 1-D time differs
/// from the true one by the square of the angle.
pub const COLINEAR_DATA: f64 = 1e-15;

/// Most Newton iterations of the fast planar solver before it reports
/// `SolveStatus::NotConverged`.
pub const MAX_NEWTON_ITERATIONS: usize = 60;

/// Contract checked by [`crate::verify`] and [`crate::verify::law::certify`]:
/// the final state of the law integrated forward from the data,
/// `|w(T)| / (rbar T^2) + |z(T)| / (rbar T)`, and likewise the closed-form
/// trajectory against the data at `t = 0` and against the forward
/// integration at `T/2`, relative to the move's scale.
pub const STATE_RESIDUAL: f64 = 1e-11;

/// Contract checked by [`crate::verify`]: `| |r(t)| - rbar | / rbar` at every
/// sampled instant (the control has unit direction by construction).
pub const CONTROL_NORM: f64 = 1e-12;

/// A planar solve has converged when its shape residual is below
/// [`SHAPE_RESIDUAL`] or below this multiple of the residual's rounding level
/// (estimated from the moments; large near the switching surface, where
/// `J + sqrt 2` cancels, and near `w0 = 0`, where `|B|` is small).
pub const SHAPE_NOISE_FACTOR: f64 = 64.0;

// ---- Robot kinematics ([`crate::robot`]) ----

/// Inverse kinematics has converged when the tip is within this distance (m)
/// of the target position.
pub const IK_POSITION: f64 = 1e-10;

/// Inverse kinematics has converged when the tip's orientation is within
/// this angle (rad) of the target orientation (pose targets only).
pub const IK_ORIENTATION: f64 = 1e-9;

/// A joint trajectory tracks its Cartesian plan when every sample's tip is
/// within this distance of the planned position, relative to the plan's
/// size (the largest of the chain's length scale and the start's and the
/// goal's distances from the base: 1e-9 m for a plan of 1 m); otherwise
/// the conversion stops with `TrackingLost`. Newton's convergence test in
/// that conversion scales [`IK_POSITION`] the same way.
pub const TRACKING_POSITION: f64 = 1e-9;

/// Orientation counterpart of [`TRACKING_POSITION`] (rad).
pub const TRACKING_ORIENTATION: f64 = 1e-8;

/// Newton iterations per sample when a joint trajectory follows its plan
/// (one is nearly always enough: the prediction from the previous sample is
/// off by `O(dt^3)`).
pub const TRACKING_ITERATIONS: usize = 8;

/// A plan starts at the robot's tip when FK(q0) is within this distance of
/// the plan's first position, relative to the plan's size (as for
/// [`TRACKING_POSITION`]).
pub const START_MATCH: f64 = 1e-9;

/// Relative width of the final bracket when searching the largest `rbar`
/// that keeps a move within the joint limits.
pub const RBAR_BRACKET: f64 = 1e-3;

// ---- Collision ([`crate::collision`]) ----

/// Collision contract: the path check declares a contact once a body's
/// clearance (exact distance minus the padding) is at or below this (m). A
/// pass closer than this is reported as a contact, never missed.
pub const CONTACT_DISTANCE: f64 = 1e-6;

/// Algorithm setting of conservative advancement: each step may move a body
/// by at most this fraction of its current clearance (dimensionless, in
/// (0, 1]). Below 1 it certifies that the clearance between checked
/// instants stays above `(1 - fraction)` times the clearance at the last
/// one, which is the reported lower bound on the minimum clearance; 1 gives
/// the fewest steps and certifies only "no contact".
pub const ADVANCE_FRACTION: f64 = 0.5;

/// Algorithm setting of conservative advancement: most steps for one body
/// (or pair of bodies) along one path before the check reports
/// `NoProgress` (a bug; far more than any real path needs).
pub const MAX_ADVANCE_STEPS: usize = 1_000_000;

// ---- Certificates of claimed solutions ([`crate::verify::law`]) ----

/// Contract checked by [`crate::verify::law::certify`]: relative slack for
/// the rounding of the claimed `T` itself when it is compared with the time
/// bounds computed from the data (64 eps; the bounds' own rounding is added
/// from their computation).
pub const CLAIMED_TIME_ROUNDING: f64 = 64.0 * f64::EPSILON;

/// Contract checked by [`crate::verify::law::certify`]: relative rounding
/// of the time bounds' double-double arithmetic, 16 roundings of `2^-104`
/// (`EPSILON^2`), for their condition; near the switching curve, where the
/// bounds are Hoelder-1/2 in the data, its square root.
pub const BOUND_ROUNDING: f64 = 16.0 * f64::EPSILON * f64::EPSILON;

/// Contract checked by [`crate::verify::law::certify`]: the velocity
/// across the line of `w0`, relative to the move's speed scale `|z0| +
/// sqrt(rbar |w0|)`, below which the data is treated as colinear by the
/// `turn` check (closer than that, the optimal law's closest approach to
/// zero is at rounding level and its turn is pi within rounding).
pub const COLINEAR_ANGLE: f64 = 1e-10;

/// Contract checked by [`crate::verify::law::certify`]: the position across
/// the line of `z0`, relative to the move's length scale `|w0| +
/// |z0|^2 / rbar`, below which the data is treated as colinear by the
/// `turn` check. A tiny offset `d` beside a fast velocity is stopped and
/// brought back with a turn of `pi` less `0.014 d` to `0.043 d` (measured
/// from `d = 1e-12` up to 1e-4), which rounds to `pi` below `d` of about
/// 1e-14. A law that ignores the offset misses the goal by `d / 5.8` of
/// `rbar T^2` (measured from 1e-12 to 1e-4),
/// within the end-state tolerance ([`STATE_RESIDUAL`]) at this ratio, so
/// treating such data as colinear accepts nothing that check would not.
pub const NEGLIGIBLE_OFFSET: f64 = 1e-12;

// ---- Robot model ([`crate::robot::ur`], [`crate::robot::workspace`]) ----

/// Agreement required between the chain and the DH model (m and rotation
/// matrix entries) for [`crate::robot::ur::UrArm::from_chain`], and for a
/// returned solution to reach its target.
pub const UR_MATCH: f64 = 1e-9;

/// Distance (m) from the plane within which a point counts as in a planar
/// workspace.
pub const PLANE_TOLERANCE: f64 = 1e-9;

/// A workspace is planar when the samples' smallest spread is below this
/// fraction of the largest (rounding level of FK).
pub const PLANAR_SPREAD: f64 = 1e-9;

// ---- Files ([`crate::format`]) ----

/// How far a quaternion's norm in a scene or plan file may be from 1.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// The constrained transcription's minimum-time search stops when its
/// bracket is this small relative to its top (s/s), below the
/// transcription's own error at practical step counts (1.7e-5 at 100 steps
/// without constraints). Near the least feasible time Clarabel sometimes
/// reports numerical trouble on a feasible time (counted as not feasible),
/// so the time found is good to about 1e-5, not to this.
pub const TRANSCRIPTION_TIME: f64 = 1e-6;

/// A transcription's solution is accepted when forward evaluation finds
/// its end state, `||r|| <= rbar` and every other constraint met to this
/// (relative; Clarabel's own tolerances are about 1e-8).
pub const TRANSCRIPTION_CHECK: f64 = 1e-6;

// ---- The servo side ([`crate::servo`]) ----

/// Disk-pole LQR: a weight counts as symmetric when its entries and their
/// transposes differ by at most this, relative to its largest entry.
pub const WEIGHT_SYMMETRY: f64 = 1e-12;

/// Disk-pole LQR: `Q`'s smallest eigenvalue may be this far below zero and
/// `R`'s must be above this, relative to the weight's largest entry
/// (eigenvalues carry a rounding of that order).
pub const WEIGHT_DEFINITENESS: f64 = 1e-12;

/// Disk-pole LQR: `(A, B)` counts as uncontrollable when `[A - lambda I, B]`
/// has a singular value below this, relative to `max(||A||, ||B||)`, at a
/// computed eigenvalue of `A` (about the square root of eps: an eigenvalue
/// of a Jordan block is computed only to that accuracy).
pub const UNCONTROLLABLE: f64 = 1e-8;

/// The Riccati doubling iteration stops when its iterate changes by less
/// than this, relative (it converges quadratically: the step after is at
/// rounding level).
pub const RICCATI_CHANGE: f64 = 1e-14;

/// Radius of the disk (centred at 0) of the re-planning loop's terminal
/// law: its Lyapunov function falls by this squared every sample.
pub const TERMINAL_ALPHA: f64 = 0.25;

/// The re-planning loop's plan ends on its committed sample when its
/// minimum time is within this of the time left to it (relative).
pub const ALIGN_TIME: f64 = 1e-12;

/// The re-planning loop keeps its committed sample while the plan at the
/// full bound ends at most this fraction of a sample after it. On a
/// switching curve the minimum time grows as the square root of a state's
/// distance past the curve, so the rounding of the held controls (1e-16 a
/// sample) moves it by 1e-8 and more: only the finishing law, on the held
/// controls themselves, can tell whether the committed sample is still in
/// reach.
pub const ALIGN_SAMPLE: f64 = 1e-3;

/// Most steps of each phase (bracketing, then the Illinois method) when the
/// re-planning loop fits a plan's bound to the time left (two or three
/// solves are typical in all).
pub const ALIGN_ITERATIONS: usize = 40;

/// The re-planning loop's finishing law accepts a sequence of held
/// controls whose peak norm is up to this much above `rbar` (relative;
/// Clarabel's accuracy), and scales its first control down onto the bound.
pub const FINISH_PEAK: f64 = 1e-7;

/// The finishing law's last sample: one held control arrives when the
/// state lies on the one-sample line to this (relative to the state's size
/// in units of the sample).
pub const FINISH_ONE_SAMPLE: f64 = 1e-9;

/// Fixed modes: a polynomial matrix loses rank at `s` when a singular value
/// of its value there is below this fraction of the size of its entries'
/// terms at `s` (about the square root of eps: a multiple root of `det A`
/// is computed only to that accuracy).
pub const FIXED_MODE_RANK: f64 = 1e-8;

/// Fixed modes: a determinant's leading coefficients below this fraction of
/// the sum of the absolute terms that formed them are rounding left by
/// cancellation, and dropped.
pub const POLY_CANCELLATION: f64 = 1e-12;

/// Re-timing: a stage's interval of `s''` counts as non-empty when its
/// ends cross by at most this fraction of their size (rounding in the
/// bounds that formed them).
pub const STAGE_EMPTY: f64 = 1e-12;

/// Re-timing with the conic stage method: the largest `x` of a stage is
/// Clarabel's interior-point answer (gap and feasibility tolerances 1e-12),
/// accurate to about 1e-10 relative (3e-10 below the closed form measured
/// at a start on its limit), so the start is compared with it with this
/// slack instead of [`STAGE_EMPTY`].
pub const CONIC_STAGE: f64 = 1e-8;

/// Re-timing: the tip's cone `|A u + B x| <= rbar` is taken as the strip it
/// nearly is when `|A x B| <= CONE_PARALLEL |A| |B|` (on a straight path
/// `A` and `B` are parallel to rounding); the norm then changes by a
/// relative `CONE_PARALLEL^2 / 2` at most.
pub const CONE_PARALLEL: f64 = 1e-8;

/// Re-timing: bisection steps at most for a stage with a cone (each halves
/// the interval; it stops earlier when the interval stops shrinking in f64).
pub const STAGE_BISECTION: usize = 200;

/// Re-timing: the grid the automatic choice starts from (stages).
pub const RETIME_START_STAGES: usize = 500;

/// Re-timing: the largest grid (stages).
pub const RETIME_MAX_STAGES: usize = 1 << 17;

/// Re-timing: the automatic grid is refined until the estimate of `T`'s
/// discretisation error (the change from every other grid point) is below
/// this fraction of `T`.
pub const RETIME_TIME_ERROR: f64 = 1e-4;

/// Re-timing: every limit is tightened by this fraction for the motion
/// between grid points, which the grid does not constrain.
pub const RETIME_MARGIN: f64 = 1e-4;

/// Re-timing: the path's knots are solved to this fraction of the IK
/// tolerances ([`IK_POSITION`], [`IK_ORIENTATION`]), or until Newton stops
/// improving: `q_ss` between knots comes from `q` at them, so an error `e`
/// in `q` shows as `e / h^2` there.
pub const PATH_POLISH: f64 = 1e-5;

/// Re-timing: instants per stage (both ends included) at which the
/// automatic grid checks the motion against the untightened limits; a
/// value above a limit refines the grid.
pub const RETIME_CHECK_POINTS: usize = 4;

/// Re-timing: a limit holds at a check point when the value is at most
/// this fraction above it (rounding in the path's derivatives).
pub const RETIME_LIMIT_SLACK: f64 = 1e-9;

/// Re-timing: the automatic grid is not refined beyond this many stages.
pub const RETIME_AUTO_MAX_STAGES: usize = 16_000;
