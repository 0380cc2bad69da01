//! Inverse kinematics: damped least squares with Levenberg-Marquardt
//! damping, joint limits by projection, and seeded random restarts.
//!
//! Each iteration solves `(J_s J_s^T + mu I) y = r_s`, `dq = J_s^T y`, where
//! the orientation rows of the Jacobian and of the residual are scaled by the
//! chain's length scale so that radians and metres weigh alike. A step that
//! lowers the residual is kept and `mu` shrinks; one that does not is undone
//! and `mu` grows. As `mu -> 0` this is Gauss-Newton, which converges
//! quadratically on a regular solution. When `mu` grows past a bound (a
//! local minimum, or a joint limit in the way) the solver restarts from a
//! random configuration within the limits, drawn by splitmix64 from
//! [`IkOptions::seed`], so results are reproducible.

use super::chain::{Chain, Kinematics, TaskRows};
use crate::error::RobotError;
use crate::rng::SplitMix64;
use crate::tolerances;
use nalgebra::{Cholesky, Isometry3, Matrix3, Matrix6, Rotation3, Vector3, Vector6, U6};
use std::f64::consts::PI;

/// What the tip should reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// A position; the orientation is free.
    Position(Vector3<f64>),
    /// A full pose.
    Pose(Isometry3<f64>),
}

impl Target {
    /// The target position.
    pub fn position(&self) -> Vector3<f64> {
        match self {
            Target::Position(p) => *p,
            Target::Pose(iso) => iso.translation.vector,
        }
    }

    fn rows(&self) -> TaskRows {
        match self {
            Target::Position(_) => TaskRows::Position,
            Target::Pose(_) => TaskRows::Pose,
        }
    }

    fn check(&self) -> Result<(), RobotError> {
        let bad = |field, index, value| {
            Err(RobotError::InvalidValue {
                field,
                index,
                value,
            })
        };
        let p = self.position();
        if let Some(i) = p.iter().position(|v| !v.is_finite()) {
            return bad("position", i, p[i]);
        }
        if let Target::Pose(iso) = self {
            let q = iso.rotation.coords;
            if let Some(i) = q.iter().position(|v| !v.is_finite()) {
                return bad("orientation", i, q[i]);
            }
        }
        Ok(())
    }
}

/// Options of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Position tolerance (m).
    pub position_tolerance: f64,
    /// Orientation tolerance (rad), for pose targets.
    pub orientation_tolerance: f64,
    /// Iterations per attempt.
    pub max_iterations: usize,
    /// Random restarts after the first attempt.
    pub restarts: usize,
    /// Seed of the restart generator.
    pub seed: u64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            position_tolerance: tolerances::IK_POSITION,
            orientation_tolerance: tolerances::IK_ORIENTATION,
            max_iterations: 100,
            restarts: 50,
            seed: 0x5EED,
        }
    }
}

/// Whether [`solve`] reached the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum IkStatus {
    /// Within both tolerances.
    Converged,
    /// No attempt reached the tolerances (the target may be unreachable);
    /// the best configuration found is returned.
    NotConverged,
}

impl IkStatus {
    /// `"converged"` or `"not_converged"`.
    pub fn name(self) -> &'static str {
        match self {
            IkStatus::Converged => "converged",
            IkStatus::NotConverged => "not_converged",
        }
    }
}

/// The result of [`solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint positions (within the limits).
    pub q: Vec<f64>,
    /// Whether the tolerances were met.
    pub status: IkStatus,
    /// Distance from the tip to the target position (m).
    pub position_error: f64,
    /// Angle between the tip's and the target's orientation (rad; 0 for
    /// position targets).
    pub orientation_error: f64,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Restarts used.
    pub restarts: usize,
}

/// Position error and rotation-vector orientation error (base frame) of the
/// tip in `k` relative to `target`.
pub fn errors(target: &Target, k: &Kinematics) -> (Vector3<f64>, Vector3<f64>) {
    match target {
        Target::Position(p) => pose_errors(p, None, k),
        Target::Pose(iso) => pose_errors(
            &iso.translation.vector,
            Some(&iso.rotation.to_rotation_matrix()),
            k,
        ),
    }
}

/// [`errors`] for a target position and, if given, rotation.
pub fn pose_errors(
    position: &Vector3<f64>,
    rotation: Option<&Rotation3<f64>>,
    k: &Kinematics,
) -> (Vector3<f64>, Vector3<f64>) {
    let ep = position - k.position();
    let eo = rotation.map_or_else(Vector3::zeros, |r| rotation_error(r, &k.tip.rotation));
    (ep, eo)
}

/// Solves `fk(q) = target` starting from `seed` (default: the middle of the
/// joint ranges), within the joint limits.
pub fn solve(
    chain: &Chain,
    target: &Target,
    seed: Option<&[f64]>,
    options: &IkOptions,
) -> Result<IkSolution, RobotError> {
    target.check()?;
    if let Some(s) = seed {
        chain.check_joints("seed", s)?;
    }
    for (field, v) in [
        ("position_tolerance", options.position_tolerance),
        ("orientation_tolerance", options.orientation_tolerance),
    ] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(RobotError::InvalidValue {
                field,
                index: 0,
                value: v,
            });
        }
    }
    let n = chain.dof();
    let mut q: Vec<f64> = match seed {
        Some(s) => s.to_vec(),
        None => chain.joints().iter().map(|j| middle(j.limits)).collect(),
    };
    chain.clamp_to_limits(&mut q);
    let mut work = Work::new(chain);
    let mut rng = SplitMix64::new(options.seed);
    let mut best: Option<IkSolution> = None;
    let mut iterations = 0;
    for attempt in 0..=options.restarts {
        if attempt > 0 {
            for (v, j) in q.iter_mut().zip(chain.joints()) {
                let (lo, hi) = sample_range(j.limits, chain.length_scale());
                *v = rng.uniform(lo, hi);
            }
        }
        let out = work.attempt(chain, target, &mut q, options);
        iterations += out.iterations;
        let better = best.as_ref().is_none_or(|b| {
            out.position_error + chain.length_scale() * out.orientation_error
                < b.position_error + chain.length_scale() * b.orientation_error
        });
        if better {
            best = Some(IkSolution {
                q: q.clone(),
                status: if out.converged {
                    IkStatus::Converged
                } else {
                    IkStatus::NotConverged
                },
                position_error: out.position_error,
                orientation_error: out.orientation_error,
                iterations: 0,
                restarts: attempt,
            });
        }
        if out.converged {
            break;
        }
    }
    let mut best = best.expect("at least one attempt runs");
    best.iterations = iterations;
    debug_assert_eq!(best.q.len(), n);
    Ok(best)
}

/// A configuration in the middle of the limits (0 for unbounded joints).
fn middle(l: super::Limits) -> f64 {
    if l.lower.is_finite() && l.upper.is_finite() {
        0.5 * (l.lower + l.upper)
    } else {
        0.0f64.clamp(l.lower, l.upper)
    }
}

/// The range restarts draw from: the joint range, cut to `[-pi, pi]` when it
/// is wider than a turn (every angle is reached within one turn) or
/// half-open, and to `+-max(pi, length scale)` when unbounded.
pub(crate) fn sample_range(l: super::Limits, scale: f64) -> (f64, f64) {
    if l.upper - l.lower > 2.0 * PI && l.upper.is_finite() {
        // Revolute with more than one turn, or a long prismatic stroke.
        (l.lower.max(-PI), l.upper.min(PI))
    } else if l.upper.is_finite() && l.lower.is_finite() {
        (l.lower, l.upper)
    } else {
        let r = if l.upper.is_infinite() && l.lower.is_infinite() {
            PI.max(scale)
        } else {
            PI
        };
        (l.lower.max(-r), l.upper.min(r))
    }
}

/// An attempt is abandoned when its squared residual has not fallen below
/// `STALL_RATIO` times its value `STALL_WINDOW` iterations earlier.
const STALL_WINDOW: usize = 10;
const STALL_RATIO: f64 = 0.25;
/// Re-solves per iteration when joints at their bounds are frozen.
const ACTIVE_SET_PASSES: usize = 3;

struct AttemptResult {
    converged: bool,
    position_error: f64,
    orientation_error: f64,
    iterations: usize,
}

/// Scratch storage reused across attempts.
struct Work {
    /// Frames at the current configuration.
    k: Kinematics,
    /// Frames at the trial configuration (swapped in when it is kept).
    k_trial: Kinematics,
    dq: Vec<f64>,
    trial: Vec<f64>,
    active: Vec<bool>,
}

impl Work {
    fn new(chain: &Chain) -> Work {
        Work {
            k: chain.kinematics(),
            k_trial: chain.kinematics(),
            dq: vec![0.0; chain.dof()],
            trial: vec![0.0; chain.dof()],
            active: vec![true; chain.dof()],
        }
    }

    fn attempt(
        &mut self,
        chain: &Chain,
        target: &Target,
        q: &mut [f64],
        options: &IkOptions,
    ) -> AttemptResult {
        let rows = target.rows();
        let scale = chain.length_scale().max(1e-3);
        let weigh = |ep: &Vector3<f64>, eo: &Vector3<f64>| {
            Vector6::new(ep.x, ep.y, ep.z, scale * eo.x, scale * eo.y, scale * eo.z)
        };
        chain.kinematics_into(q, &mut self.k);
        let (mut ep, mut eo) = errors(target, &self.k);
        let mut cost = weigh(&ep, &eo).norm_squared();
        let mut lambda = 1e-3;
        let mut iterations = 0;
        let done = |ep: &Vector3<f64>, eo: &Vector3<f64>| {
            ep.norm() <= options.position_tolerance && eo.norm() <= options.orientation_tolerance
        };
        let mut checkpoint = cost;
        while iterations < options.max_iterations && !done(&ep, &eo) {
            iterations += 1;
            if iterations % STALL_WINDOW == 0 {
                // Stalled (a local minimum or a limit in the way): restart.
                if cost > STALL_RATIO * checkpoint {
                    break;
                }
                checkpoint = cost;
            }
            // Active set: a joint at a bound whose step points outward is
            // frozen and the step is solved again without it.
            self.active.fill(true);
            let r = weigh(&ep, &eo);
            let mut solved = true;
            for _ in 0..=ACTIVE_SET_PASSES {
                let mut a = self.k.jjt_active(rows, Some(&self.active));
                scale_orientation(&mut a, scale, rows);
                let trace = a.trace().max(f64::MIN_POSITIVE) / 6.0;
                let Some(mut y) = damped_solve(&a, &r, lambda * trace) else {
                    solved = false;
                    break;
                };
                y.fixed_rows_mut::<3>(3).scale_mut(scale);
                self.k
                    .jt_mul_active(rows, &y, Some(&self.active), &mut self.dq);
                let mut changed = false;
                for (i, j) in chain.joints().iter().enumerate() {
                    let outward = (q[i] <= j.limits.lower && self.dq[i] < 0.0)
                        || (q[i] >= j.limits.upper && self.dq[i] > 0.0);
                    if self.active[i] && outward {
                        self.active[i] = false;
                        changed = true;
                    }
                }
                if !changed {
                    break;
                }
            }
            if !solved {
                lambda *= 10.0;
                continue;
            }
            for ((t, &v), &d) in self.trial.iter_mut().zip(q.iter()).zip(&self.dq) {
                *t = v + d;
            }
            chain.clamp_to_limits(&mut self.trial);
            chain.kinematics_into(&self.trial, &mut self.k_trial);
            let (tp, to) = errors(target, &self.k_trial);
            let trial_cost = weigh(&tp, &to).norm_squared();
            if trial_cost < cost {
                q.copy_from_slice(&self.trial);
                std::mem::swap(&mut self.k, &mut self.k_trial);
                cost = trial_cost;
                ep = tp;
                eo = to;
                lambda = (lambda * 0.2).max(1e-14);
            } else {
                lambda *= 8.0;
                if lambda > 1e8 {
                    break;
                }
            }
        }
        AttemptResult {
            converged: done(&ep, &eo),
            position_error: ep.norm(),
            orientation_error: eo.norm(),
            iterations,
        }
    }
}

/// Scales the orientation rows and columns of `J J^T` by `s` (pose tasks).
fn scale_orientation(a: &mut Matrix6<f64>, s: f64, rows: TaskRows) {
    if rows == TaskRows::Pose {
        a.fixed_view_mut::<3, 6>(3, 0).scale_mut(s);
        a.fixed_view_mut::<6, 3>(0, 3).scale_mut(s);
    }
}

/// `(A + mu I)^{-1} r` by Cholesky; `None` if `A + mu I` is not positive
/// definite in floating point.
pub(crate) fn damped_solve(a: &Matrix6<f64>, r: &Vector6<f64>, mu: f64) -> Option<Vector6<f64>> {
    damped_factor(a, mu).map(|c| c.solve(r))
}

/// The Cholesky factor of `A + mu I`, if it is positive definite.
pub(crate) fn damped_factor(a: &Matrix6<f64>, mu: f64) -> Option<Cholesky<f64, U6>> {
    let mut m = *a;
    for i in 0..6 {
        m[(i, i)] += mu;
    }
    m.cholesky()
}

/// The rotation vector (axis times angle, base frame) that turns `from`
/// into `to`: `log(to from^T)`. Accurate to rounding for small angles
/// (`atan2` of the skew part's norm and the trace, where `acos` of the trace
/// alone would lose half the digits).
pub fn rotation_error(to: &Rotation3<f64>, from: &Rotation3<f64>) -> Vector3<f64> {
    let r = (to * from.inverse()).into_inner();
    let v = 0.5
        * Vector3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        );
    let s = v.norm();
    let c = 0.5 * (r.trace() - 1.0);
    if s < 1e-6 && c > 0.0 {
        // theta / sin(theta) = 1 + s^2/6 + ... ; the first term is exact to 1e-13.
        return v * (1.0 + s * s / 6.0);
    }
    let theta = s.atan2(c);
    if s > 1e-6 {
        return v * (theta / s);
    }
    // theta near pi: the axis from the symmetric part.
    let b = (r + r.transpose()) * 0.5 - Matrix3::identity() * c;
    let col = (0..3)
        .map(|i| b.column(i).into_owned())
        .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))
        .unwrap_or_else(Vector3::x);
    let axis = col.normalize();
    let axis = if axis.dot(&v) < 0.0 { -axis } else { axis };
    axis * theta
}
