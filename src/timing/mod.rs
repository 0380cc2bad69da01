//! The fastest timing of a planned path under joint limits: time-optimal
//! path parameterisation by reachability analysis (Pham & Pham, "A New
//! Approach to Time-Optimal Path Parameterization Based on Reachability
//! Analysis", IEEE T-RO 2018), with the tip's Euclidean bound as a
//! second-order cone.
//!
//! The path is the bilinear tangent law's own ([`JointPath`]: the tip path
//! and its joint-space image, `s` in `[0, 1]`). Along it, with `u = s''`
//! and `x = s'^2`, a joint's velocity is `q_s s'`, its acceleration
//! `q_s u + q_ss x` and the tip's acceleration `x_s u + x_ss x`: the joint
//! limits are linear in `(u, x)` and `|x''| <= rbar` is a cone. On a grid
//! of stages (`u` constant over a stage, `x` linear in `s`), every stage's
//! constraints are imposed at both of its ends with the stage's own `u` (the
//! "interpolation" discretisation, so that the motion between grid points
//! is constrained too). A backward pass computes each grid point's
//! controllable set `[0, X_i]` (the largest `x` from which the rest of the
//! path can still be followed, [`Stage::max_x`]); a forward pass takes the
//! largest `u` at each stage that stays in the next set. In exact
//! arithmetic that is the fastest timing on the grid.
//!
//! Along the law's own path the law itself is a feasible timing (`s = t/T`,
//! `u = 0`, `x = 1/T^2`), so where no joint limit binds the re-timing
//! reproduces the law's `T` to the grid's error; where one binds, it is
//! faster than lowering `rbar` until the law fits, because it slows only
//! where the limit binds.
//!
//! The grid's error is estimated by re-timing on every other grid point
//! ([`Retimed::error_estimate`]); with [`RetimeOptions::stages`] unset the
//! grid is doubled until that estimate is below
//! [`RetimeOptions::tolerance`]. The limits are tightened by
//! [`RetimeOptions::margin`] for the motion between grid points, which the
//! grid does not see; [`Retimed::check`] measures the result on a dense
//! sampling against the untightened limits.
//!
//! ```
//! use nalgebra::Vector3;
//! use tangent::robot::{Orientation, Robot};
//! use tangent::timing::{retime, RetimeOptions, TimingLimits};
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/ur5e/ur5e.urdf");
//! let mut chain = Robot::from_file(urdf)?.chain("base_link", "tool0")?;
//! chain.set_acceleration_limits(&[40.0])?; // UR publishes none
//! let q0 = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
//! let goal = Vector3::new(0.3, 0.4, 0.4);
//! let start = chain.fk(&q0)?.translation.vector;
//! let plan = tangent::solve(&(start - goal), &Vector3::zeros(), 13.09)?;
//! let limits = TimingLimits::from_chain(&chain, f64::INFINITY); // no tip bound
//! let r = retime(&chain, &plan, &goal, &q0, Orientation::Hold, &limits, &RetimeOptions::default())?;
//! let (traj, tips) = r.sample(1000.0).unwrap(); // q, q', q'' and the tip at 1 kHz
//! assert!(traj.check_limits(&chain).ok());
//! assert!(r.t_final < 0.84 * plan.t_final()); // 0.1930 s against the law's 0.2313 s
//! assert!((tips.last().unwrap().position - goal).norm() < 1e-12);
//! let kinds: Vec<&str> = r.bindings().iter().map(|b| b.constraint.kind()).collect();
//! assert_eq!(kinds, ["joint_acceleration", "joint_velocity", "joint_acceleration"]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod path;
pub mod stage;

pub use path::{JointPath, PathPoint, TipPoint};
pub use stage::{Constraint, Stage};

use crate::error::RobotError;
use crate::robot::motion::{JointTrajectory, Orientation};
use crate::robot::Chain;
use crate::solver::Solution;
use crate::tolerances;
use nalgebra::Vector3;

/// Errors of the re-timing: the input was rejected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TimingError {
    /// Building the path failed (start not at FK(q0), tracking lost, ...).
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// A limit is not a positive number (`INFINITY` for none), or the
    /// limits do not have one value per joint.
    #[error("{field}: value {index} must be positive (infinity for none), got {value}")]
    InvalidLimit {
        /// Which limit.
        field: &'static str,
        /// Joint index (0 for `rbar`).
        index: usize,
        /// The value.
        value: f64,
    },
    /// The limits do not have one value per joint.
    #[error("{field} has {got} values but the path has {expected} joints")]
    LimitCount {
        /// Which limit.
        field: &'static str,
        /// Values given.
        got: usize,
        /// Joints.
        expected: usize,
    },
    /// An option is out of range.
    #[error("{field} must be {expected}, got {value}")]
    InvalidOption {
        /// Which option.
        field: &'static str,
        /// What it must be.
        expected: &'static str,
        /// The value.
        value: f64,
    },
    /// Nothing bounds the acceleration at some point of the path (no
    /// finite `rbar` and no joint acceleration limit that sees the motion
    /// there): the fastest timing is infinitely fast.
    #[error("nothing bounds the acceleration at s = {s}: give rbar or joint acceleration limits")]
    Unbounded {
        /// Where.
        s: f64,
    },
}

/// The limits a timing must hold.
#[derive(Debug, Clone, PartialEq)]
pub struct TimingLimits {
    /// Joint velocity limits (`INFINITY` for none).
    pub velocity: Vec<f64>,
    /// Joint acceleration limits (`INFINITY` for none).
    pub acceleration: Vec<f64>,
    /// The tip's acceleration bound `|x''| <= rbar` (`INFINITY` for none).
    pub rbar: f64,
}

impl TimingLimits {
    /// The chain's velocity and acceleration limits (URDF, or as set by
    /// [`Chain::set_acceleration_limits`]) and the tip bound `rbar`.
    pub fn from_chain(chain: &Chain, rbar: f64) -> TimingLimits {
        TimingLimits {
            velocity: chain.joints().iter().map(|j| j.limits.velocity).collect(),
            acceleration: chain
                .joints()
                .iter()
                .map(|j| j.limits.acceleration)
                .collect(),
            rbar,
        }
    }

    fn validate(&self, dof: usize) -> Result<(), TimingError> {
        for (field, v) in [
            ("velocity limits", &self.velocity),
            ("acceleration limits", &self.acceleration),
        ] {
            if v.len() != dof {
                return Err(TimingError::LimitCount {
                    field,
                    got: v.len(),
                    expected: dof,
                });
            }
            if let Some(i) = v.iter().position(|x| !(*x > 0.0)) {
                return Err(TimingError::InvalidLimit {
                    field,
                    index: i,
                    value: v[i],
                });
            }
        }
        if !(self.rbar > 0.0) {
            return Err(TimingError::InvalidLimit {
                field: "rbar",
                index: 0,
                value: self.rbar,
            });
        }
        Ok(())
    }

    /// These limits tightened by the fraction `margin`.
    fn tightened(&self, margin: f64) -> TimingLimits {
        let k = 1.0 - margin;
        TimingLimits {
            velocity: self.velocity.iter().map(|v| v * k).collect(),
            acceleration: self.acceleration.iter().map(|v| v * k).collect(),
            rbar: self.rbar * k,
        }
    }
}

/// Which timing a move uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum TimingMode {
    /// The bilinear tangent law's own (`T` at the move's `rbar`).
    Law,
    /// The fastest timing of the law's path within the joint limits and
    /// the tip bound ([`retime`]); the law when that is as fast.
    #[default]
    Optimal,
}

impl TimingMode {
    /// `law` or `optimal`.
    pub fn name(self) -> &'static str {
        match self {
            TimingMode::Law => "law",
            TimingMode::Optimal => "optimal",
        }
    }

    /// Parses [`TimingMode::name`].
    pub fn parse(s: &str) -> Option<TimingMode> {
        match s {
            "law" => Some(TimingMode::Law),
            "optimal" => Some(TimingMode::Optimal),
            _ => None,
        }
    }
}

/// How each stage's largest `x` is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum StageMethod {
    /// Closed form ([`Stage::max_x`]).
    #[default]
    ClosedForm,
    /// A two-variable SOCP in Clarabel ([`Stage::max_x_conic`]).
    Conic,
}

/// Options of [`retime`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RetimeOptions {
    /// Stages of the grid; `None` doubles it from
    /// [`tolerances::RETIME_START_STAGES`] until the error estimate is
    /// below `tolerance`.
    pub stages: Option<usize>,
    /// The relative error estimate of `T` the automatic grid aims at.
    pub tolerance: f64,
    /// The fraction by which every limit is tightened for the motion
    /// between grid points.
    pub margin: f64,
    /// The stage solver.
    pub method: StageMethod,
}

impl Default for RetimeOptions {
    fn default() -> Self {
        RetimeOptions {
            stages: None,
            tolerance: tolerances::RETIME_TIME_ERROR,
            margin: tolerances::RETIME_MARGIN,
            method: StageMethod::ClosedForm,
        }
    }
}

/// The outcome of a re-timing for valid input.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum TimingStatus {
    /// A timing within every limit.
    Ok,
    /// The moving start cannot be kept within the limits: its speed along
    /// the path is above the largest controllable one at `s = 0` (`x0`
    /// against `limit`, both `s'^2`), set by `constraint`.
    Infeasible {
        /// The start's `s'^2`.
        x0: f64,
        /// The largest controllable `s'^2` there.
        limit: f64,
        /// What bounds it.
        constraint: Constraint,
    },
}

/// A stretch of the timing where one constraint binds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Binding {
    /// The constraint.
    pub constraint: Constraint,
    /// Where it starts and ends in `s`.
    pub s: [f64; 2],
    /// When it starts and ends (s).
    pub t: [f64; 2],
}

/// A re-timed path.
#[derive(Debug, Clone)]
pub struct Retimed {
    /// The path.
    pub path: JointPath,
    /// The outcome.
    pub status: TimingStatus,
    /// `s'^2` at the grid points (the path's knots).
    pub x: Vec<f64>,
    /// `s''` over each stage.
    pub u: Vec<f64>,
    /// Time at each grid point (s).
    pub t: Vec<f64>,
    /// The constraint that binds on each stage.
    pub stage_binding: Vec<Constraint>,
    /// Duration (s).
    pub t_final: f64,
    /// `|T - T'|` with `T'` on every other grid point (s).
    pub error_estimate: f64,
    /// The margin the joint limits were tightened by (the option's, or 0
    /// for a moving start that the option's makes infeasible).
    pub margin: f64,
    /// Whether the tip bound was tightened by it too (not for a moving
    /// start that uses the bound to the full, as the law's does).
    pub tip_margin: bool,
    /// The tip's acceleration bound it was re-timed within (m/s^2,
    /// `INFINITY` for none), before any margin.
    pub tip_bound: f64,
    /// Grids tried, the last one kept.
    pub refinements: usize,
}

/// The re-timed motion at one instant (caller-owned joint buffers).
#[derive(Debug, Clone, PartialEq)]
pub struct TimedSample {
    /// The time, the path parameter and its rate, and the tip.
    pub tip: TipState,
    /// `s''`.
    pub sdd: f64,
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    point: PathPoint,
}

impl TimedSample {
    /// Buffers for `dof` joints.
    pub fn new(dof: usize) -> TimedSample {
        TimedSample {
            tip: TipState {
                t: 0.0,
                s: 0.0,
                sd: 0.0,
                position: Vector3::zeros(),
                velocity: Vector3::zeros(),
                acceleration: Vector3::zeros(),
            },
            sdd: 0.0,
            q: vec![0.0; dof],
            qd: vec![0.0; dof],
            qdd: vec![0.0; dof],
            point: PathPoint::new(dof),
        }
    }
}

/// Times every `1 / rate_hz` s from 0 to `tf`, and `tf` itself when it is
/// not on that grid; `None` for a rate that is not positive and finite or
/// more than 1e9 samples.
pub fn uniform_times(tf: f64, rate_hz: f64) -> Option<Vec<f64>> {
    if !(rate_hz > 0.0 && rate_hz.is_finite() && tf >= 0.0) {
        return None;
    }
    let n = (tf * rate_hz).floor();
    if !(n < 1e9) {
        return None;
    }
    let mut times: Vec<f64> = (0..=n as u64)
        .map(|k| (k as f64 / rate_hz).min(tf))
        .collect();
    if times.last().is_some_and(|&t| t < tf) {
        times.push(tf);
    }
    Some(times)
}

/// The tip at one sample of a re-timed motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipState {
    /// Time (s).
    pub t: f64,
    /// Path parameter.
    pub s: f64,
    /// `s'`.
    pub sd: f64,
    /// Position (base frame).
    pub position: Vector3<f64>,
    /// Velocity.
    pub velocity: Vector3<f64>,
    /// Acceleration.
    pub acceleration: Vector3<f64>,
}

/// A profile on one grid.
struct Profile {
    status: TimingStatus,
    x: Vec<f64>,
    u: Vec<f64>,
    t: Vec<f64>,
    binding: Vec<Constraint>,
}

/// Fills `stage` with the constraints of the stage from knot `i` to knot
/// `k` whose end must land in `[0, next]`.
fn build_stage(
    path: &JointPath,
    i: usize,
    k: usize,
    limits: &TimingLimits,
    next: f64,
    stage: &mut Stage,
) {
    stage.clear();
    let knots = path.knots();
    let d2 = 2.0 * (knots[k] - knots[i]);
    let (_, qs0, qss0, _) = path.knot(i);
    let (_, qs1, _, qss1) = path.knot(k);
    for j in 0..path.dof() {
        let (v, a) = (limits.velocity[j], limits.acceleration[j]);
        stage.row(0.0, qs0[j] * qs0[j], v * v, Constraint::JointVelocity(j));
        // At the start: q_s u + q_ss x; at the end: with x + 2 h u there.
        stage.strip(qs0[j], qss0[j], a, Constraint::JointAcceleration(j));
        stage.strip(
            qs1[j] + d2 * qss1[j],
            qss1[j],
            a,
            Constraint::JointAcceleration(j),
        );
    }
    let (xs0, xss0, _) = path.knot_tip(i);
    let (xs1, _, xss1) = path.knot_tip(k);
    stage.cone(xs0, xss0, limits.rbar, Constraint::TipAcceleration);
    stage.cone(
        xs1 + xss1 * d2,
        xss1,
        limits.rbar,
        Constraint::TipAcceleration,
    );
    stage.row(d2, 1.0, next, Constraint::Ahead);
    stage.row(-d2, -1.0, 0.0, Constraint::Free);
    stage.row(0.0, -1.0, 0.0, Constraint::Free);
}

/// The largest `x` at the last grid point and what bounds it.
fn end_cap(path: &JointPath, k: usize, limits: &TimingLimits) -> (f64, Constraint) {
    let (_, qs, _, _) = path.knot(k);
    let mut cap = (f64::INFINITY, Constraint::Free);
    for (j, &v) in limits.velocity.iter().enumerate() {
        let x = v * v / (qs[j] * qs[j]);
        if x < cap.0 {
            cap = (x, Constraint::JointVelocity(j));
        }
    }
    cap
}

/// Reachability analysis on the grid `grid` (knot indices).
fn solve_grid(
    path: &JointPath,
    grid: &[usize],
    limits: &TimingLimits,
    method: StageMethod,
) -> Result<Profile, TimingError> {
    let m = grid.len() - 1;
    let knots = path.knots();
    let mut cap = vec![(0.0, Constraint::Free); m + 1];
    cap[m] = end_cap(path, grid[m], limits);
    let mut stage = Stage::default();
    for i in (0..m).rev() {
        build_stage(path, grid[i], grid[i + 1], limits, cap[i + 1].0, &mut stage);
        let found = match method {
            StageMethod::ClosedForm => stage.max_x(),
            StageMethod::Conic => stage.max_x_conic().map(|x| (x, Constraint::Free)),
        };
        cap[i] = found.ok_or(TimingError::Unbounded { s: knots[grid[i]] })?;
    }
    // The start: free along the path from rest, else the plan's own s'.
    let plan = path.plan();
    let x0 = if plan.z0 == Vector3::zeros() {
        cap[0].0
    } else {
        let tf = plan.t_final();
        1.0 / (tf * tf)
    };
    let slack = match method {
        StageMethod::ClosedForm => tolerances::STAGE_EMPTY,
        StageMethod::Conic => tolerances::CONIC_STAGE,
    };
    if x0 > cap[0].0 * (1.0 + slack) {
        return Ok(Profile {
            status: TimingStatus::Infeasible {
                x0,
                limit: cap[0].0,
                constraint: cap[0].1,
            },
            x: vec![x0],
            u: Vec::new(),
            t: vec![0.0],
            binding: Vec::new(),
        });
    }
    let mut x = Vec::with_capacity(m + 1);
    let mut u = Vec::with_capacity(m);
    let mut t = Vec::with_capacity(m + 1);
    let mut binding = Vec::with_capacity(m);
    x.push(x0.min(cap[0].0));
    t.push(0.0);
    for i in 0..m {
        build_stage(path, grid[i], grid[i + 1], limits, cap[i + 1].0, &mut stage);
        let xi = x[i];
        let iv = stage.interval(xi);
        let d2 = 2.0 * (knots[grid[i + 1]] - knots[grid[i]]);
        let mut next = xi + d2 * iv.hi;
        let mut tag = iv.hi_tag;
        if tag == Constraint::Ahead || next >= cap[i + 1].0 {
            tag = cap[i + 1].1;
            next = cap[i + 1].0;
        }
        let next = next.max(0.0);
        let ui = (next - xi) / d2;
        let dt = d2 / (xi.sqrt() + next.sqrt());
        if !dt.is_finite() {
            return Err(TimingError::Unbounded { s: knots[grid[i]] });
        }
        x.push(next);
        u.push(ui);
        t.push(t[i] + dt);
        binding.push(tag);
    }
    Ok(Profile {
        status: TimingStatus::Ok,
        x,
        u,
        t,
        binding,
    })
}

/// Every other grid point, keeping the last one and the switch (a knot
/// whose two sides differ).
fn coarse(path: &JointPath, grid: &[usize]) -> Vec<usize> {
    let m = grid.len() - 1;
    (0..=m)
        .filter(|&i| {
            let (_, _, r, l) = path.knot(grid[i]);
            i % 2 == 0 || i == m || r != l
        })
        .map(|i| grid[i])
        .collect()
}

/// Re-times `path` on all of its knots, with the error estimate from every
/// other knot.
pub fn retime_path(
    path: JointPath,
    limits: &TimingLimits,
    options: &RetimeOptions,
) -> Result<Retimed, TimingError> {
    limits.validate(path.dof())?;
    if !(options.margin >= 0.0 && options.margin < 0.5) {
        return Err(TimingError::InvalidOption {
            field: "margin",
            expected: "in [0, 0.5)",
            value: options.margin,
        });
    }
    let grid: Vec<usize> = (0..path.knots().len()).collect();
    let mut margin = options.margin;
    let mut tight = limits.tightened(margin);
    let mut fine = solve_grid(&path, &grid, &tight, options.method)?;
    if matches!(fine.status, TimingStatus::Infeasible { .. }) && margin > 0.0 {
        // A moving start that uses a limit to the full (the law's own start
        // uses all of rbar) is infeasible only by the margin: then the tip
        // bound itself, and if need be every limit itself; the check says
        // how the motion between grid points holds them.
        let tip_exact = TimingLimits {
            rbar: limits.rbar,
            ..tight.clone()
        };
        for (m, l) in [(margin, tip_exact), (0.0, limits.clone())] {
            let p = solve_grid(&path, &grid, &l, options.method)?;
            if p.status == TimingStatus::Ok {
                (margin, tight, fine) = (m, l, p);
                break;
            }
        }
    }
    let estimate = if fine.status == TimingStatus::Ok && grid.len() > 3 {
        let c = solve_grid(&path, &coarse(&path, &grid), &tight, options.method)?;
        match c.status {
            TimingStatus::Ok => (fine.t[fine.t.len() - 1] - c.t[c.t.len() - 1]).abs(),
            _ => f64::INFINITY,
        }
    } else {
        f64::INFINITY
    };
    let t_final = *fine.t.last().expect("grid");
    Ok(Retimed {
        path,
        status: fine.status,
        x: fine.x,
        u: fine.u,
        t: fine.t,
        stage_binding: fine.binding,
        t_final,
        error_estimate: estimate,
        margin,
        tip_margin: tight.rbar < limits.rbar,
        tip_bound: limits.rbar,
        refinements: 1,
    })
}

/// Re-times the path of `plan` (positions relative to `goal`, followed
/// from `q0` with `orientation`) within `limits`.
///
/// `Err` for rejected input (bad limits or options, a path that cannot be
/// followed, nothing bounding the acceleration); a start that cannot be
/// kept within the limits is [`TimingStatus::Infeasible`].
pub fn retime(
    chain: &Chain,
    plan: &Solution<3>,
    goal: &Vector3<f64>,
    q0: &[f64],
    orientation: Orientation,
    limits: &TimingLimits,
    options: &RetimeOptions,
) -> Result<Retimed, TimingError> {
    limits.validate(chain.dof())?;
    if !(options.tolerance > 0.0) {
        return Err(TimingError::InvalidOption {
            field: "tolerance",
            expected: "positive",
            value: options.tolerance,
        });
    }
    let mut stages = options.stages.unwrap_or(tolerances::RETIME_START_STAGES);
    if !(2..=tolerances::RETIME_MAX_STAGES).contains(&stages) {
        return Err(TimingError::InvalidOption {
            field: "stages",
            expected: "in [2, RETIME_MAX_STAGES]",
            value: stages as f64,
        });
    }
    let mut refinements = 0;
    loop {
        refinements += 1;
        let path = JointPath::from_plan(chain, plan, goal, q0, orientation, stages)?;
        let mut r = retime_path(path, limits, options)?;
        r.refinements = refinements;
        // Between grid points the margin must cover the motion: measured
        // against the limits themselves, else the grid is refined.
        let held = r.status != TimingStatus::Ok
            || r.check(None, limits, tolerances::RETIME_CHECK_POINTS)
                .holds(tolerances::RETIME_LIMIT_SLACK, 0.0);
        let done = options.stages.is_some()
            || r.status != TimingStatus::Ok
            || (held && r.error_estimate <= options.tolerance * r.t_final)
            || 2 * stages > tolerances::RETIME_AUTO_MAX_STAGES;
        if done {
            return Ok(r);
        }
        stages *= 2;
    }
}

impl Retimed {
    /// Stages of the grid.
    pub fn stages(&self) -> usize {
        self.path.knots().len() - 1
    }

    /// The grid points in `s`: the path's knots.
    pub fn grid_s(&self) -> impl Iterator<Item = f64> + '_ {
        self.path.knots().iter().copied()
    }

    /// The stretches where one constraint binds, in order.
    pub fn bindings(&self) -> Vec<Binding> {
        let s = self.path.knots();
        let mut out: Vec<Binding> = Vec::new();
        for (i, &c) in self.stage_binding.iter().enumerate() {
            match out.last_mut() {
                Some(b) if b.constraint == c => {
                    b.s[1] = s[i + 1];
                    b.t[1] = self.t[i + 1];
                }
                _ => out.push(Binding {
                    constraint: c,
                    s: [s[i], s[i + 1]],
                    t: [self.t[i], self.t[i + 1]],
                }),
            }
        }
        out
    }

    /// The motion at time `t` (clamped to `[0, T]`) into `out`; O(log N),
    /// allocates nothing.
    pub fn at(&self, t: f64, out: &mut TimedSample) {
        let (i, t) = self.stage_of(t);
        self.at_in(i, t, out);
    }

    /// `(s, s')` at time `t` on stage (knot interval) `i`; `s''` is `u[i]`.
    fn path_speed(&self, i: usize, t: f64) -> (f64, f64) {
        let knots = self.path.knots();
        let tau = t - self.t[i];
        let u = self.u[i];
        let v0 = self.x[i].sqrt();
        let s = (knots[i] + tau * (v0 + 0.5 * u * tau)).clamp(knots[i], knots[i + 1]);
        (s, (v0 + u * tau).max(0.0))
    }

    /// The tip at time `t` on stage `i`.
    fn tip_in(&self, i: usize, t: f64) -> TipState {
        let (s, sd) = self.path_speed(i, t);
        let u = self.u[i];
        let tip = self.path.tip_in(i, s);
        TipState {
            t,
            s,
            sd,
            position: tip.x,
            velocity: tip.xs * sd,
            acceleration: tip.xs * u + tip.xss * (sd * sd),
        }
    }

    fn at_in(&self, i: usize, t: f64, out: &mut TimedSample) {
        let (s, sd) = self.path_speed(i, t);
        let u = self.u[i];
        out.sdd = u;
        self.path.eval_in(i, s, &mut out.point);
        let p = &out.point;
        for j in 0..self.path.dof() {
            out.q[j] = p.q[j];
            out.qd[j] = p.qs[j] * sd;
            out.qdd[j] = p.qs[j] * u + p.qss[j] * sd * sd;
        }
        out.tip = self.tip_in(i, t);
    }

    /// The stage holding time `t` (clamped to `[0, T]`), and `t` clamped.
    fn stage_of(&self, t: f64) -> (usize, f64) {
        let t = t.clamp(0.0, self.t_final);
        let m = self.stages();
        let i = (self.t.partition_point(|&v| v <= t).max(1) - 1).min(m.saturating_sub(1));
        (i, t)
    }

    /// The tip at time `t` (clamped to `[0, T]`); O(log N), allocates
    /// nothing and evaluates no joint.
    pub fn tip_at(&self, t: f64) -> TipState {
        let (i, t) = self.stage_of(t);
        self.tip_in(i, t)
    }

    /// Samples every `1 / rate_hz` s from 0, and at `T`, as a joint
    /// trajectory (tip errors are the path's); `None` for a rate that is
    /// not positive and finite or a timing that is not
    /// [`TimingStatus::Ok`].
    pub fn sample(&self, rate_hz: f64) -> Option<(JointTrajectory, Vec<TipState>)> {
        if self.status != TimingStatus::Ok {
            return None;
        }
        let n = self.path.dof();
        let times = uniform_times(self.t_final, rate_hz)?;
        let mut traj =
            JointTrajectory::with_capacity(self.path.joint_names().to_vec(), times.len());
        traj.max_position_error = self.path.max_position_error();
        let mut tips = Vec::with_capacity(times.len());
        let mut out = TimedSample::new(n);
        let mut i = 0;
        let m = self.stages();
        for &t in &times {
            while i + 1 < m && self.t[i + 1] <= t {
                i += 1;
            }
            self.at_in(i, t, &mut out);
            traj.times.push(t);
            traj.q.extend_from_slice(&out.q);
            traj.qd.extend_from_slice(&out.qd);
            traj.qdd.extend_from_slice(&out.qdd);
            tips.push(out.tip);
        }
        Some((traj, tips))
    }

    /// Measures the timing against `limits` at `per_stage` instants per
    /// stage (both ends included) and, with `chain`, the joint path
    /// against the tip path by FK (else `path_error` is 0).
    pub fn check(
        &self,
        chain: Option<&Chain>,
        limits: &TimingLimits,
        per_stage: usize,
    ) -> TimingCheck {
        let n = self.path.dof();
        let mut c = TimingCheck::default();
        if self.status != TimingStatus::Ok {
            return c;
        }
        let mut out = TimedSample::new(n);
        let per = per_stage.max(2);
        for i in 0..self.stages() {
            for k in 0..per {
                let t = self.t[i] + (self.t[i + 1] - self.t[i]) * (k as f64 / (per - 1) as f64);
                self.at_in(i, t, &mut out);
                for j in 0..n {
                    let rv = out.qd[j].abs() / limits.velocity[j];
                    if rv > c.joint_velocity.0 {
                        c.joint_velocity = (rv, j, t);
                    }
                    let ra = out.qdd[j].abs() / limits.acceleration[j];
                    if ra > c.joint_acceleration.0 {
                        c.joint_acceleration = (ra, j, t);
                    }
                }
                let rt = out.tip.acceleration.norm() / limits.rbar;
                if rt > c.tip_acceleration.0 {
                    c.tip_acceleration = (rt, t);
                }
                if let Some(chain) = chain {
                    c.path_error = match chain.fk(&out.q) {
                        Ok(pose) => c
                            .path_error
                            .max((pose.translation.vector - out.tip.position).norm()),
                        Err(_) => f64::INFINITY,
                    };
                }
                c.samples += 1;
            }
        }
        c
    }
}

/// What [`Retimed::check`] measured: the largest ratio of each kind of
/// value to its limit, with where it was.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TimingCheck {
    /// `(|q'| / limit, joint, t)`.
    pub joint_velocity: (f64, usize, f64),
    /// `(|q''| / limit, joint, t)`.
    pub joint_acceleration: (f64, usize, f64),
    /// `(|x''| / rbar, t)`.
    pub tip_acceleration: (f64, f64),
    /// Largest distance between FK of the sampled joints and the tip path (m).
    pub path_error: f64,
    /// Instants measured.
    pub samples: usize,
}

impl TimingCheck {
    /// `true` when every ratio is at most `1 + tolerance` and the path
    /// error at most `path_tolerance`.
    pub fn holds(&self, tolerance: f64, path_tolerance: f64) -> bool {
        self.samples > 0
            && self.joint_velocity.0 <= 1.0 + tolerance
            && self.joint_acceleration.0 <= 1.0 + tolerance
            && self.tip_acceleration.0 <= 1.0 + tolerance
            && self.path_error <= path_tolerance
    }
}
