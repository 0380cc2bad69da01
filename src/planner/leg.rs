//! One leg of a move: an exact minimum-time solve from a joint
//! configuration (and tip velocity) to a tip position, followed in joint
//! space and checked against the joint limits, at a given or the largest
//! feasible `rbar`.
//!
//! From rest the largest feasible `rbar` has a closed form: the path is the
//! same segment for every bound and the time law scales (joint speeds like
//! `sqrt(rbar)`, accelerations like `rbar`), so one reference trajectory
//! gives `rbar* = r_ref * min_j min((v_j / max|q_j'|)^2, a_j / max|q_j''|)`.
//! It is then sampled at the output rate and checked; a sample that still
//! exceeds a limit (the peaks fall between reference samples) lowers the
//! bound by [`RBAR_BRACKET`](crate::tolerances::RBAR_BRACKET) until every
//! sample holds. From a moving start the path depends on `rbar`, and
//! [`max_rbar`] bisects.

use crate::error::RobotError;
use crate::robot::motion::{
    follow, JointTrajectory, LimitKind, LimitReport, Orientation, Violation,
};
use crate::robot::rbar::{max_rbar, RbarOptions};
use crate::robot::Chain;
use crate::solver::Solution;
use crate::timing::{retime, RetimeOptions, Retimed, TimingError, TimingLimits};
use crate::tolerances;
use nalgebra::Vector3;

/// How the acceleration bound of a move is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rbar {
    /// This bound (m/s^2).
    Fixed(f64),
    /// The largest bound that keeps every joint within its limits (at most
    /// [`RbarOptions::highest`]'s default, 1000 m/s^2).
    Auto,
    /// The largest bound that keeps every joint within its limits, and at
    /// most this (m/s^2): a cap for chains whose limits do not bind (URDF
    /// has no acceleration limits, so velocity limits alone can allow a
    /// very large bound on a short move).
    AtMost(f64),
}

impl Rbar {
    /// The largest bound an automatic choice may take; `None` for a fixed
    /// bound.
    pub fn cap(self) -> Option<f64> {
        match self {
            Rbar::Fixed(_) => None,
            Rbar::Auto => Some(RbarOptions::default().highest),
            Rbar::AtMost(m) => Some(m),
        }
    }
}

/// A leg that could be planned and followed.
#[derive(Debug, Clone)]
pub struct Leg {
    /// The exact plan (positions relative to `goal`).
    pub plan: Solution<3>,
    /// The leg's goal (base frame).
    pub goal: Vector3<f64>,
    /// The bound it was planned with (m/s^2).
    pub rbar: f64,
    /// Its joint trajectory at the output rate.
    pub trajectory: JointTrajectory,
    /// The joint limit check of that trajectory.
    pub limits: LimitReport,
    /// The limit that binds just above `rbar` (auto only).
    pub binding: Option<Violation>,
    /// How the tip's orientation moves over the leg.
    pub orientation: Orientation,
    /// The re-timing whose samples `trajectory` holds, when the leg was
    /// re-timed ([`retime_leg`]); `None`: the law's own timing.
    pub retimed: Option<Box<Retimed>>,
}

impl Leg {
    /// The leg's duration as sampled (the re-timed `T` when re-timed).
    pub fn t_final(&self) -> f64 {
        self.trajectory.times.last().copied().unwrap_or(0.0)
    }

    /// The tip's acceleration bound that holds over the leg (m/s^2): the
    /// re-timing's when re-timed, else `rbar`, the law's.
    pub fn tip_bound(&self) -> f64 {
        self.retimed.as_ref().map_or(self.rbar, |r| r.tip_bound)
    }

    /// The tip (position in the base frame, velocity, acceleration) at the
    /// leg's time `t`.
    pub fn tip_at(&self, t: f64) -> [Vector3<f64>; 3] {
        match &self.retimed {
            Some(r) => {
                let tip = r.tip_at(t);
                [tip.position, tip.velocity, tip.acceleration]
            }
            None => {
                let s = self.plan.state(t);
                [self.goal + s.position, s.velocity, s.acceleration]
            }
        }
    }
}

/// Re-times `leg` along its path within the chain's limits and the tip
/// bound `tip_bound`, sampled at `rate_hz`. The leg takes the re-timed
/// samples when they are faster than the law's, or when the law breaks a
/// limit and they do not; otherwise it keeps the law, the fastest timing
/// of its own path when it is within the limits. Returns the re-timing
/// (`None` for a leg that does not move).
pub fn retime_leg(
    chain: &Chain,
    leg: &mut Leg,
    tip_bound: f64,
    rate_hz: f64,
) -> Result<Option<Retimed>, TimingError> {
    if !(leg.plan.t_final() > 0.0) {
        return Ok(None);
    }
    let q0 = leg.trajectory.q_at(0).to_vec();
    let limits = TimingLimits::from_chain(chain, tip_bound);
    let r = retime(
        chain,
        &leg.plan,
        &leg.goal,
        &q0,
        leg.orientation,
        &limits,
        &RetimeOptions::default(),
    )?;
    if let Some((traj, _)) = r.sample(rate_hz) {
        let report = traj.check_limits(chain);
        let faster = r.t_final < leg.plan.t_final();
        if report.ok() && (faster || !leg.limits.ok()) {
            leg.trajectory = traj;
            leg.limits = report;
            leg.retimed = Some(Box::new(r.clone()));
        }
    }
    Ok(Some(r))
}

/// The outcome of [`plan_leg`].
#[derive(Debug, Clone)]
pub enum LegOutcome {
    /// Planned and followed (check [`Leg::limits`]).
    Planned(Box<Leg>),
    /// The tip cannot follow the straight plan (a singularity, or the goal
    /// is outside the reachable set): the reason.
    Unreachable(String),
    /// No bound keeps the move within the joint limits (auto): the reason.
    NoFeasibleRbar(String),
}

/// Samples per move of the reference trajectory of the closed-form bound
/// (its first guess; the output-rate samples then refine it).
const REFERENCE_SAMPLES: f64 = 200.0;

/// The factor by which the bound of a rest-to-rest trajectory can grow
/// before a sample reaches a velocity or acceleration limit (speeds scale
/// like `sqrt(rbar)`, accelerations like `rbar`), and the limit that binds.
/// Position limits do not change with the bound and are not considered.
fn headroom(chain: &Chain, traj: &JointTrajectory) -> (f64, Option<Violation>) {
    let mut scale = f64::INFINITY;
    let mut binding = None;
    for i in 0..traj.len() {
        for (j, joint) in chain.joints().iter().enumerate() {
            let l = &joint.limits;
            let (v, a) = (traj.qd_at(i)[j].abs(), traj.qdd_at(i)[j].abs());
            for (kind, s, value, limit) in [
                (LimitKind::Velocity, (l.velocity / v).powi(2), v, l.velocity),
                (
                    LimitKind::Acceleration,
                    l.acceleration / a,
                    a,
                    l.acceleration,
                ),
            ] {
                if s < scale {
                    scale = s;
                    binding = Some(Violation {
                        t: traj.times[i],
                        joint: j,
                        name: joint.name.clone(),
                        kind,
                        value,
                        limit,
                    });
                }
            }
        }
    }
    (scale, binding)
}

/// Plans one leg from `q0` (tip velocity `v0`) to `goal`.
pub fn plan_leg(
    chain: &Chain,
    q0: &[f64],
    v0: &Vector3<f64>,
    goal: &Vector3<f64>,
    orientation: Orientation,
    rbar: Rbar,
    rate_hz: f64,
) -> Result<LegOutcome, RobotError> {
    let start = chain.fk(q0)?.translation.vector;
    let w0 = start - goal;
    let run =
        |r: f64, rate: f64| -> Result<Result<(Solution<3>, JointTrajectory), String>, RobotError> {
            let plan = crate::solve(&w0, v0, r)?;
            match follow(chain, &plan, goal, q0, orientation, rate) {
                Ok(t) => Ok(Ok((plan, t))),
                Err(e @ RobotError::TrackingLost { .. }) => Ok(Err(e.to_string())),
                Err(e) => Err(e),
            }
        };
    let finish = |plan: Solution<3>, r: f64, trajectory: JointTrajectory, binding| {
        let limits = trajectory.check_limits(chain);
        LegOutcome::Planned(Box::new(Leg {
            plan,
            goal: *goal,
            rbar: r,
            trajectory,
            limits,
            binding,
            orientation,
            retimed: None,
        }))
    };
    let defaults = RbarOptions {
        highest: rbar.cap().unwrap_or(RbarOptions::default().highest),
        ..RbarOptions::default()
    };
    let bisect = || -> Result<LegOutcome, RobotError> {
        let options = RbarOptions {
            output_rate_hz: Some(rate_hz),
            ..defaults
        };
        match max_rbar(chain, q0, v0, goal, orientation, &options) {
            Ok(found) => {
                let plan = crate::solve(&w0, v0, found.rbar)?;
                Ok(finish(plan, found.rbar, found.trajectory, found.binding))
            }
            Err(RobotError::NoFeasibleRbar { cause, .. }) => Ok(LegOutcome::NoFeasibleRbar(cause)),
            Err(e) => Err(e),
        }
    };
    match rbar {
        Rbar::Fixed(r) => Ok(match run(r, rate_hz)? {
            Ok((plan, t)) => finish(plan, r, t, None),
            Err(why) => LegOutcome::Unreachable(why),
        }),
        Rbar::Auto | Rbar::AtMost(_) if *v0 != Vector3::zeros() => bisect(),
        Rbar::Auto | Rbar::AtMost(_) => {
            let reference = 1.0;
            let t_ref = crate::solve(&w0, v0, reference)?.t_final();
            let rate = if t_ref > 0.0 {
                REFERENCE_SAMPLES / t_ref
            } else {
                1.0
            };
            let (_, traj) = match run(reference, rate)? {
                Ok(x) => x,
                Err(why) => return Ok(LegOutcome::Unreachable(why)),
            };
            let (scale, mut binding) = headroom(chain, &traj);
            let mut r =
                (reference * scale * (1.0 - tolerances::RBAR_BRACKET)).min(defaults.highest);
            // The output-rate samples have their own peaks: rescale by them
            // until every one holds (the time law scales exactly from rest).
            for _ in 0..8 {
                if !(r >= defaults.lowest) {
                    return Ok(LegOutcome::NoFeasibleRbar(format!(
                        "the largest bound within the joint limits is {r:e} m/s^2, below {:e}",
                        defaults.lowest
                    )));
                }
                match run(r, rate_hz)? {
                    Ok((plan, t)) => {
                        let (s, b) = headroom(chain, &t);
                        if s >= 1.0 {
                            binding = b.or(binding);
                            return Ok(finish(plan, r, t, binding));
                        }
                        r *= s * (1.0 - tolerances::RBAR_BRACKET);
                    }
                    Err(why) => return Ok(LegOutcome::Unreachable(why)),
                }
            }
            // The samples keep a violation as the bound falls: bisect instead.
            bisect()
        }
    }
}
