//! The largest acceleration bound `rbar` a move can use within the joint
//! limits: the paper leaves open how to choose `rbar` for a manipulator;
//! this answers it for one move by bisection on the fast solver.
//!
//! For a given `rbar` the move is planned ([`crate::solve`]), followed in
//! joint space ([`follow`]) and checked ([`JointTrajectory::check_limits`]).
//! From a start at rest the path is the same segment for every `rbar` and
//! the time law scales: joint speeds grow like `sqrt(rbar)` and joint
//! accelerations like `rbar`, so feasibility is monotone and the bisection
//! finds the exact threshold (to [`tolerances::RBAR_BRACKET`]). From a moving
//! start the path changes with `rbar`, and too small a bound can fail as
//! well (the overshoot grows as `rbar` falls), so the bracket is searched
//! from [`RbarOptions::highest`] down by factors of 4: the result is the top
//! of the feasible set when that set is an interval, and in any case a
//! feasible bound at which one 0.1% larger fails.

use super::chain::Chain;
use super::motion::{follow, JointTrajectory, LimitKind, LimitReport, Orientation, Violation};
use crate::error::RobotError;
use crate::tolerances;
use nalgebra::Vector3;

/// Options of [`max_rbar`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RbarOptions {
    /// Samples per move when checking limits (spread over the move's
    /// duration, whatever it is).
    pub samples: usize,
    /// Smallest bound tried (m/s^2).
    pub lowest: f64,
    /// Largest bound tried (m/s^2).
    pub highest: f64,
    /// The rate the chosen move will be sampled at, if known: the search
    /// then samples at a whole multiple of it (at least `samples` per move),
    /// so every sample of the final trajectory is one the search checked.
    pub output_rate_hz: Option<f64>,
}

impl Default for RbarOptions {
    fn default() -> Self {
        RbarOptions {
            samples: 1000,
            lowest: 1e-3,
            highest: 1e3,
            output_rate_hz: None,
        }
    }
}

/// The result of [`max_rbar`].
#[derive(Debug, Clone)]
pub struct RbarResult {
    /// The largest feasible bound found (m/s^2).
    pub rbar: f64,
    /// The move's minimum time at that bound (s).
    pub t_final: f64,
    /// The joint trajectory at that bound.
    pub trajectory: JointTrajectory,
    /// Its limit report (every limit holds; `peak` is the closest).
    pub report: LimitReport,
    /// The limit that fails just above `rbar` (the binding joint, limit and
    /// time); `None` when `rbar` reached [`RbarOptions::highest`].
    pub binding: Option<Violation>,
    /// Number of plans evaluated.
    pub evaluations: usize,
}

enum Outcome {
    Feasible(Box<(f64, JointTrajectory, LimitReport)>),
    Infeasible(String, Option<Violation>),
}

/// Finds the largest `rbar` for which the move from joint configuration
/// `q0` with tip velocity `v0` to the tip position `goal` respects every
/// joint limit.
pub fn max_rbar(
    chain: &Chain,
    q0: &[f64],
    v0: &Vector3<f64>,
    goal: &Vector3<f64>,
    orientation: Orientation,
    options: &RbarOptions,
) -> Result<RbarResult, RobotError> {
    let p0 = chain.fk(q0)?.translation.vector;
    for (field, v) in [
        ("lowest", options.lowest),
        ("highest", options.highest),
        ("samples", options.samples as f64),
        ("output_rate_hz", options.output_rate_hz.unwrap_or(1.0)),
    ] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(RobotError::InvalidValue {
                field,
                index: 0,
                value: v,
            });
        }
    }
    let w0 = p0 - goal;
    let evaluate = |rbar: f64| -> Result<Outcome, RobotError> {
        let plan = crate::solve(&w0, v0, rbar)?;
        let tf = plan.t_final();
        let dense = if tf > 0.0 {
            options.samples as f64 / tf
        } else {
            1.0
        };
        let rate = match options.output_rate_hz {
            Some(r) => r * (dense / r).ceil().max(1.0),
            None => dense,
        };
        match follow(chain, &plan, goal, q0, orientation, rate) {
            Ok(traj) => {
                let report = traj.check_limits(chain);
                Ok(match &report.first_violation {
                    None => Outcome::Feasible(Box::new((tf, traj, report))),
                    Some(v) => Outcome::Infeasible(v.to_string(), Some(v.clone())),
                })
            }
            // Too long a move to sample at the output rate is no use at
            // that rate: a failure of this bound, not of the search.
            Err(e @ (RobotError::TrackingLost { .. } | RobotError::TooLarge { .. })) => {
                Ok(Outcome::Infeasible(e.to_string(), None))
            }
            Err(e) => Err(e),
        }
    };
    let evaluations = std::cell::Cell::new(0);
    let eval = |r: f64| {
        evaluations.set(evaluations.get() + 1);
        evaluate(r)
    };
    let finish = |rbar: f64, best: Box<(f64, JointTrajectory, LimitReport)>, binding| {
        let (t_final, trajectory, report) = *best;
        Ok(RbarResult {
            rbar,
            t_final,
            trajectory,
            report,
            binding,
            evaluations: evaluations.get(),
        })
    };
    // Bracket from the top down, by factors of 4: the first feasible bound
    // is `lo`, the one above it `hi`. From a moving start a small bound can
    // fail too (the overshoot grows as rbar falls), so the search does not
    // assume that lowering rbar helps; it finds the top of the feasible set.
    let mut r = options.highest;
    let (mut lo, mut best);
    let mut hi = None;
    let mut binding = None;
    let mut at_highest = None;
    loop {
        match eval(r)? {
            Outcome::Feasible(f) => {
                lo = r;
                best = f;
                break;
            }
            Outcome::Infeasible(why, v) => {
                let first = at_highest.get_or_insert_with(|| (why.clone(), v.clone()));
                if r <= options.lowest {
                    return Err(RobotError::NoFeasibleRbar {
                        lowest: options.lowest,
                        highest: options.highest,
                        cause: cause_for_every_bound(v0, orientation, first, (&why, &v), options),
                    });
                }
                hi = Some(r);
                binding = v;
                r = (r / 4.0).max(options.lowest);
            }
        }
    }
    let Some(mut hi) = hi else {
        return finish(lo, best, None);
    };
    while hi / lo > 1.0 + tolerances::RBAR_BRACKET {
        let mid = (lo * hi).sqrt();
        match eval(mid)? {
            Outcome::Feasible(f) => {
                lo = mid;
                best = f;
            }
            Outcome::Infeasible(_, v) => {
                hi = mid;
                binding = v;
            }
        }
    }
    finish(lo, best, binding)
}

/// Why no bound in `[lowest, highest]` works, from the failures at both
/// ends: a cause that holds for every bound when one does (the start
/// velocity already exceeds a joint's limit; from rest, a position limit
/// or a lost path, since the path is then the same segment for every
/// bound), otherwise both ends' failures.
fn cause_for_every_bound(
    v0: &Vector3<f64>,
    orientation: Orientation,
    (why_high, at_high): &(String, Option<Violation>),
    (why_low, at_low): (&String, &Option<Violation>),
    options: &RbarOptions,
) -> String {
    // At t = 0 the joint rates are J^+ (v0, 0) whatever the bound when the
    // orientation is held or free (a turn's rate at t = 0 depends on it).
    let fixed_rates = matches!(orientation, Orientation::Hold | Orientation::Free);
    if let Some(h) = at_high
        .as_ref()
        .filter(|v| fixed_rates && v.t == 0.0 && v.kind == LimitKind::Velocity)
    {
        return format!(
            "the start velocity already needs joint `{}` at {} (limit {}), whatever rbar",
            h.name, h.value, h.limit
        );
    }
    let path_bound = at_low
        .as_ref()
        .is_none_or(|v| v.kind == LimitKind::Position);
    if *v0 == Vector3::zeros() && path_bound {
        return format!(
            "{why_low}; from rest the path is the same for every rbar, so no bound avoids it"
        );
    }
    format!(
        "at rbar = {:e}: {why_high}; at rbar = {:e}: {why_low}",
        options.highest, options.lowest
    )
}
