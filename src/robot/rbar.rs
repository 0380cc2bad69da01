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
//! start the path changes with `rbar`; the search then returns a feasible
//! bound at which a slightly larger one fails, which need not be the largest.

use super::chain::Chain;
use super::motion::{follow, JointTrajectory, LimitReport, Orientation, Violation};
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
}

impl Default for RbarOptions {
    fn default() -> Self {
        RbarOptions {
            samples: 1000,
            lowest: 1e-3,
            highest: 1e3,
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
        let rate = if tf > 0.0 {
            options.samples as f64 / tf
        } else {
            1.0
        };
        match follow(chain, &plan, goal, q0, orientation, rate) {
            Ok(traj) => {
                let report = traj.check_limits(chain);
                Ok(match &report.first_violation {
                    None => Outcome::Feasible(Box::new((tf, traj, report))),
                    Some(v) => Outcome::Infeasible(v.to_string(), Some(v.clone())),
                })
            }
            Err(e @ RobotError::TrackingLost { .. }) => {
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
    // Bracket: lo feasible, hi infeasible (or hi = highest feasible).
    let mut r = 1.0f64.clamp(options.lowest, options.highest);
    let (mut lo, mut best, mut hi, mut binding);
    match eval(r)? {
        Outcome::Feasible(f) => {
            lo = r;
            best = f;
            loop {
                if r >= options.highest {
                    return finish(lo, best, None);
                }
                r = (r * 4.0).min(options.highest);
                match eval(r)? {
                    Outcome::Feasible(f) => {
                        lo = r;
                        best = f;
                    }
                    Outcome::Infeasible(_, v) => {
                        hi = r;
                        binding = v;
                        break;
                    }
                }
            }
        }
        Outcome::Infeasible(mut why, mut v) => loop {
            hi = r;
            binding = v;
            if r <= options.lowest {
                return Err(RobotError::NoFeasibleRbar {
                    lowest: options.lowest,
                    violation: why,
                });
            }
            r = (r / 4.0).max(options.lowest);
            match eval(r)? {
                Outcome::Feasible(f) => {
                    lo = r;
                    best = f;
                    break;
                }
                Outcome::Infeasible(w, u) => {
                    why = w;
                    v = u;
                }
            }
        },
    }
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
