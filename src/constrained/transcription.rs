//! Direct transcription of the constrained minimum-time problem as a
//! second-order cone program, solved by Clarabel.
//!
//! The acceleration is constant on each of `N` steps of length `dt = T /
//! N`, so the double integrator is discretised exactly: with `r_j` the
//! acceleration of step `j`, the knots are
//!
//! ```text
//! z_k = z0 + dt sum_{j<k} r_j,
//! p_k = p0 + k dt z0 + dt^2 sum_{j<k} (k - j - 1/2) r_j,
//! ```
//!
//! linear in the unknowns. The constraints are cones in them: `||r_j|| <=
//! rbar` (second-order cones), `p_N = goal` and `z_N = zf` (zero cone),
//! `||z_k|| <= zbar` and the velocity box at the knots (the velocity is
//! linear within a step, so knots suffice), the acceleration box per step,
//! and each convex region at the knots, tightened by `rbar dt^2 / 8`: within
//! a step the position is a parabola within that distance of the chord
//! between its knots, and the chord stays in a convex set when both ends
//! are that far inside. The start and the goal are fixed, so the first and
//! the last step are also held at [`END_SUBSTEPS`] sub-knots with a
//! sub-step's margin; what is left unguarded is the first and the last
//! sub-step next to a start or goal that lies within `rbar (dt / 8)^2 / 8`
//! of a boundary ([`Transcription::check`] measures any excess). The
//! objective is the control effort `dt sum ||r_j||^2`, which only picks one
//! point of the feasible set.
//!
//! At a fixed `T` this is a feasibility problem ([`Transcription::solve_at`],
//! with Clarabel's status, never a silent answer). The minimum `T` is found
//! by bisection ([`Transcription::minimum_time`]) from a lower bound (the
//! exact unconstrained time when the goal is reached at rest), doubling up
//! to a feasible time first. For a move that ends at rest in a region
//! holding the goal, the feasible times form the interval `[T*, inf)` in
//! continuous time (arrive early and wait), which is what makes bisection
//! the right search; for a fixed `N` that holds only up to the
//! discretisation, and the result is always a time that was solved
//! feasible, within the tolerance of one that was not.
//!
//! Without extra constraints the transcription's minimum time converges to
//! the exact one from above as `N` grows (`tests/constrained.rs` shows the
//! rate).

use super::{ConstrainedError, Constraints, Move, Region};
use crate::tolerances;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::SVector;

/// Options of the transcription.
#[derive(Debug, Clone, PartialEq)]
pub struct TranscriptionOptions {
    /// Steps `N` of piecewise-constant acceleration.
    pub steps: usize,
    /// The bisection stops when the bracket is this small relative to its
    /// top (default [`tolerances::TRANSCRIPTION_TIME`]).
    pub time_tolerance: f64,
    /// Doublings of `T` tried before the move is called infeasible.
    pub max_doublings: usize,
    /// Clarabel's iteration limit per solve.
    pub max_iterations: u32,
}

impl Default for TranscriptionOptions {
    fn default() -> Self {
        TranscriptionOptions {
            steps: 100,
            time_tolerance: tolerances::TRANSCRIPTION_TIME,
            max_doublings: 30,
            max_iterations: 200,
        }
    }
}

/// Largest number of steps (a solve's memory and time grow like `N`).
pub const MAX_STEPS: usize = 100_000;

/// Clarabel's verdict on one fixed-time problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ConicStatus {
    /// Solved to Clarabel's full accuracy: `T` is feasible.
    Solved,
    /// Solved to reduced accuracy (Clarabel's `AlmostSolved`).
    AlmostSolved,
    /// A certificate of infeasibility: no trajectory of this form takes `T`.
    Infeasible,
    /// Iteration or time limit before an answer.
    IterationLimit,
    /// Numerical trouble (Clarabel's numerical error or lack of progress).
    NumericalTrouble,
}

impl ConicStatus {
    fn from_clarabel(s: SolverStatus) -> ConicStatus {
        match s {
            SolverStatus::Solved => ConicStatus::Solved,
            SolverStatus::AlmostSolved => ConicStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                ConicStatus::Infeasible
            }
            SolverStatus::MaxIterations | SolverStatus::MaxTime => ConicStatus::IterationLimit,
            _ => ConicStatus::NumericalTrouble,
        }
    }

    /// A short name: `"solved"`, `"almost_solved"`, `"infeasible"`,
    /// `"iteration_limit"` or `"numerical_trouble"`.
    pub fn name(self) -> &'static str {
        match self {
            ConicStatus::Solved => "solved",
            ConicStatus::AlmostSolved => "almost_solved",
            ConicStatus::Infeasible => "infeasible",
            ConicStatus::IterationLimit => "iteration_limit",
            ConicStatus::NumericalTrouble => "numerical_trouble",
        }
    }

    /// `true` for a solution (full or reduced accuracy).
    pub fn is_solved(self) -> bool {
        matches!(self, ConicStatus::Solved | ConicStatus::AlmostSolved)
    }
}

/// One fixed-time problem and its answer.
#[derive(Debug, Clone)]
pub struct FixedTime<const D: usize> {
    /// The duration tried (s).
    pub t_final: f64,
    /// Clarabel's verdict.
    pub status: ConicStatus,
    /// Clarabel's status as it names it.
    pub solver_status: String,
    /// Clarabel's iterations.
    pub iterations: u32,
    /// The acceleration of each step (empty unless solved).
    pub accelerations: Vec<SVector<f64, D>>,
    /// The duration of each step (s).
    pub durations: Vec<f64>,
    start: SVector<f64, D>,
    start_velocity: SVector<f64, D>,
}

/// Position, velocity and acceleration at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const D: usize> {
    /// Time (s).
    pub t: f64,
    /// Position (m).
    pub position: SVector<f64, D>,
    /// Velocity (m/s).
    pub velocity: SVector<f64, D>,
    /// Acceleration (m/s^2).
    pub acceleration: SVector<f64, D>,
}

impl<const D: usize> FixedTime<D> {
    /// The trajectory at time `t` (clamped to `[0, T]`), integrated exactly
    /// from the start through the steps; `None` unless solved.
    pub fn state(&self, t: f64) -> Option<Sample<D>> {
        let n = self.accelerations.len();
        if n == 0 {
            return None;
        }
        let t = t.clamp(0.0, self.t_final);
        let (mut p, mut v) = (self.start, self.start_velocity);
        let mut left = t;
        for (r, &dt) in self.accelerations.iter().zip(&self.durations) {
            let s = left.min(dt);
            p += v * s + r * (0.5 * s * s);
            v += r * s;
            left -= s;
            if left <= 0.0 {
                let a = *r;
                return Some(Sample {
                    t,
                    position: p,
                    velocity: v,
                    acceleration: a,
                });
            }
        }
        Some(Sample {
            t,
            position: p,
            velocity: v,
            acceleration: self.accelerations[n - 1],
        })
    }
}

/// How the minimum-time search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum TimeSearch {
    /// The bracket closed to the tolerance; [`MinimumTime::best`] holds
    /// the feasible end.
    Converged,
    /// No feasible time up to the last doubling: the constraints exclude
    /// the move (e.g. the start or goal outside a region, a speed bound
    /// below the start or goal speed).
    Infeasible,
}

/// The result of [`Transcription::minimum_time`].
#[derive(Debug, Clone)]
pub struct MinimumTime<const D: usize> {
    /// How the search ended.
    pub status: TimeSearch,
    /// The feasible solution at the top of the final bracket.
    pub best: Option<FixedTime<D>>,
    /// The bottom of the final bracket (a lower bound, or a time solved
    /// infeasible or not solved).
    pub lower: f64,
    /// The lower bound the search started from (s).
    pub lower_bound: f64,
    /// Fixed-time problems solved.
    pub solves: usize,
    /// Of those, how many ended in numerical trouble or an iteration limit
    /// (each counted as not feasible).
    pub troubled: usize,
    /// Solutions that forward evaluation did not confirm (counted as not
    /// feasible).
    pub rejected: usize,
}

/// Times per step at which [`Transcription::minimum_time`] checks each
/// solution by forward evaluation before accepting it.
pub const CHECK_PER_STEP: usize = 16;

/// The problem, checked, ready to be solved at any `T`.
#[derive(Debug, Clone)]
pub struct Transcription<const D: usize> {
    m: Move<D>,
    c: Constraints<D>,
    o: TranscriptionOptions,
}

fn invalid(field: impl Into<String>, message: String) -> ConstrainedError {
    ConstrainedError::Invalid {
        field: field.into(),
        message,
    }
}

fn finite<const D: usize>(field: &str, v: &SVector<f64, D>) -> Result<(), ConstrainedError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(invalid(
            format!("{field}[{i}]"),
            format!("not finite: {}", v[i]),
        )),
        None => Ok(()),
    }
}

fn positive(field: &str, v: f64) -> Result<(), ConstrainedError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must be positive and finite, got {v}"),
        ))
    }
}

/// Rows of `A x + s = b, s in K`, one cone at a time.
struct Rows {
    n: usize,
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Rows {
    /// A cone over expressions `c + G x` (each row: its constant and its
    /// `(column, coefficient)` terms): `s = c + G x`, so `A = -G`, `b = c`.
    fn cone(&mut self, cone: SupportedConeT<f64>, rows: Vec<(f64, Vec<(usize, f64)>)>) {
        for (c, terms) in rows {
            let r = self.b.len();
            for (col, coef) in terms {
                if coef != 0.0 {
                    self.i.push(r);
                    self.j.push(col);
                    self.v.push(-coef);
                }
            }
            self.b.push(c);
        }
        self.cones.push(cone);
    }
}

/// A knot held at a position (and a velocity, if given) in
/// [`Transcription::solve_steps`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pin<const D: usize> {
    /// The knot (1 to N - 1).
    pub knot: usize,
    /// Its position (m).
    pub position: SVector<f64, D>,
    /// Its velocity, if prescribed (m/s).
    pub velocity: Option<SVector<f64, D>>,
}

/// Sub-steps of the first and the last step at which the regions are
/// imposed (with the margin of a sub-step).
pub const END_SUBSTEPS: usize = 8;

/// The rows that keep the point `at(i) = (constant, terms)` (axis by axis)
/// `margin` inside `region`.
fn region_rows<const D: usize>(
    rows: &mut Rows,
    region: &Region<D>,
    margin: f64,
    at: impl Fn(usize) -> (f64, Vec<(usize, f64)>),
) {
    match region {
        Region::Box { min, max } => {
            let mut r = Vec::with_capacity(2 * D);
            for i in 0..D {
                let (c0, t0) = at(i);
                let neg: Vec<_> = t0.iter().map(|&(j, a)| (j, -a)).collect();
                r.push((c0 - min[i] - margin, t0));
                r.push((max[i] - margin - c0, neg));
            }
            rows.cone(SupportedConeT::NonnegativeConeT(r.len()), r);
        }
        Region::HalfSpace { normal, offset } => {
            let mut constant = offset - margin * normal.norm();
            let mut terms = Vec::new();
            for i in 0..D {
                let (c0, t0) = at(i);
                constant -= normal[i] * c0;
                terms.extend(t0.into_iter().map(|(j, a)| (j, -normal[i] * a)));
            }
            rows.cone(SupportedConeT::NonnegativeConeT(1), vec![(constant, terms)]);
        }
        Region::Ball { center, radius } => {
            let mut r = vec![(radius - margin, Vec::new())];
            r.extend((0..D).map(|i| {
                let (c0, t0) = at(i);
                (c0 - center[i], t0)
            }));
            rows.cone(SupportedConeT::SecondOrderConeT(D + 1), r);
        }
    }
}

impl<const D: usize> Transcription<D> {
    /// Checks the move, the constraints and the options.
    pub fn new(
        m: Move<D>,
        c: Constraints<D>,
        o: TranscriptionOptions,
    ) -> Result<Transcription<D>, ConstrainedError> {
        finite("start", &m.start)?;
        finite("start_velocity", &m.start_velocity)?;
        finite("goal", &m.goal)?;
        finite("goal_velocity", &m.goal_velocity)?;
        positive("rbar", m.rbar)?;
        if let Some(z) = c.speed {
            positive("speed", z)?;
        }
        for (name, b) in [
            ("velocity_box", &c.velocity_box),
            ("acceleration_box", &c.acceleration_box),
        ] {
            if let Some(b) = b {
                for (i, &x) in b.iter().enumerate() {
                    positive(&format!("{name}[{i}]"), x)?;
                }
            }
        }
        for (k, r) in c.regions.iter().enumerate() {
            let at = |f: &str| format!("regions[{k}].{f}");
            match r {
                Region::Box { min, max } => {
                    finite(&at("min"), min)?;
                    finite(&at("max"), max)?;
                    if let Some(i) = (0..D).find(|&i| !(min[i] < max[i])) {
                        return Err(invalid(
                            at("max"),
                            format!("max[{i}] = {} is not above min[{i}] = {}", max[i], min[i]),
                        ));
                    }
                }
                Region::HalfSpace { normal, offset } => {
                    finite(&at("normal"), normal)?;
                    if !(normal.norm() > 0.0) || !offset.is_finite() {
                        return Err(invalid(
                            at("normal"),
                            "needs a nonzero normal and a finite offset".into(),
                        ));
                    }
                }
                Region::Ball { center, radius } => {
                    finite(&at("center"), center)?;
                    positive(&at("radius"), *radius)?;
                }
            }
        }
        if !(1..=MAX_STEPS).contains(&o.steps) {
            return Err(invalid(
                "steps",
                format!("must be 1 to {MAX_STEPS}, got {}", o.steps),
            ));
        }
        if !(o.time_tolerance > 0.0 && o.time_tolerance < 1.0) {
            return Err(invalid(
                "time_tolerance",
                format!("must be in (0, 1), got {}", o.time_tolerance),
            ));
        }
        Ok(Transcription { m, c, o })
    }

    /// The move.
    pub fn problem(&self) -> &Move<D> {
        &self.m
    }

    /// The constraints.
    pub fn constraints(&self) -> &Constraints<D> {
        &self.c
    }

    /// The region margin at knots for duration `t`: `rbar dt^2 / 8`.
    pub fn margin(&self, t: f64) -> f64 {
        let dt = t / self.o.steps as f64;
        self.m.rbar * dt * dt / 8.0
    }

    /// Solves the fixed-time problem: is there a trajectory of `N`
    /// constant-acceleration steps taking exactly `t` seconds?
    pub fn solve_at(&self, t: f64) -> Result<FixedTime<D>, ConstrainedError> {
        positive("t", t)?;
        let n = self.o.steps;
        self.solve_steps(&vec![t / n as f64; n], &[])
    }

    /// The fixed-time problem on steps of the given durations, with knots
    /// pinned (via points at fixed passing times). Pinned knots are data
    /// like the ends; the regions are not imposed at them.
    pub fn solve_steps(
        &self,
        durations: &[f64],
        pins: &[Pin<D>],
    ) -> Result<FixedTime<D>, ConstrainedError> {
        let (m, c) = (&self.m, &self.c);
        let n = durations.len();
        if !(1..=MAX_STEPS).contains(&n) {
            return Err(invalid(
                "steps",
                format!("must be 1 to {MAX_STEPS}, got {n}"),
            ));
        }
        for (j, &d) in durations.iter().enumerate() {
            positive(&format!("durations[{j}]"), d)?;
        }
        if let Some(p) = pins.iter().find(|p| p.knot == 0 || p.knot >= n) {
            return Err(invalid(
                "pins",
                format!("knot {} is not an interior knot of {n} steps", p.knot),
            ));
        }
        let t: f64 = durations.iter().sum();
        // Fixed ends that break a constraint: infeasible at any time, before
        // any rows are built.
        if let Err(why) = self.ends_allowed() {
            return Ok(FixedTime {
                t_final: t,
                status: ConicStatus::Infeasible,
                solver_status: why.to_string(),
                iterations: 0,
                accelerations: Vec::new(),
                durations: durations.to_vec(),
                start: m.start,
                start_velocity: m.start_velocity,
            });
        }
        let dt_of = |j: usize| durations[j];
        let knot_margin = |k: usize| {
            let d = dt_of(k - 1).max(dt_of(k));
            m.rbar * d * d / 8.0
        };
        // Unknowns: the accelerations r_j, then the interior knots' velocity
        // z_k and position p_k (k = 1..N-1); the end knots are data. With
        // the states as unknowns every row is short and the KKT system is
        // banded, so a solve costs O(N).
        let col = |j: usize, i: usize| j * D + i;
        let zcol = |k: usize, i: usize| n * D + (k - 1) * D + i;
        let pcol = |k: usize, i: usize| n * D + (n - 1) * D + (k - 1) * D + i;
        let unknowns = n * D + 2 * (n - 1) * D;
        let mut rows = Rows {
            n: unknowns,
            i: Vec::new(),
            j: Vec::new(),
            v: Vec::new(),
            b: Vec::new(),
            cones: Vec::new(),
        };
        // Knot k's velocity and position, axis i, as constant + terms.
        let velocity = |k: usize, i: usize| match k {
            0 => (m.start_velocity[i], Vec::new()),
            k if k == n => (m.goal_velocity[i], Vec::new()),
            k => (0.0, vec![(zcol(k, i), 1.0)]),
        };
        let position = |k: usize, i: usize| match k {
            0 => (m.start[i], Vec::new()),
            k if k == n => (m.goal[i], Vec::new()),
            k => (0.0, vec![(pcol(k, i), 1.0)]),
        };
        // The dynamics of each step, exact for constant acceleration:
        // z_{j+1} = z_j + dt r_j, p_{j+1} = p_j + dt z_j + dt^2 / 2 r_j.
        let mut dynamics = Vec::with_capacity(2 * n * D);
        for j in 0..n {
            let dt = dt_of(j);
            for i in 0..D {
                let (c1, mut t1) = velocity(j + 1, i);
                let (c0, t0) = velocity(j, i);
                t1.extend(t0.iter().map(|&(k, a)| (k, -a)));
                t1.push((col(j, i), -dt));
                dynamics.push((c1 - c0, t1));
                let (d1, mut u1) = position(j + 1, i);
                let (d0, u0) = position(j, i);
                u1.extend(u0.into_iter().map(|(k, a)| (k, -a)));
                u1.extend(t0.into_iter().map(|(k, a)| (k, -dt * a)));
                u1.push((col(j, i), -0.5 * dt * dt));
                dynamics.push((d1 - d0 - dt * c0, u1));
            }
        }
        rows.cone(SupportedConeT::ZeroConeT(dynamics.len()), dynamics);
        // ||r_j|| <= rbar.
        for j in 0..n {
            let mut r = vec![(m.rbar, Vec::new())];
            r.extend((0..D).map(|i| (0.0, vec![(col(j, i), 1.0)])));
            rows.cone(SupportedConeT::SecondOrderConeT(D + 1), r);
        }
        if let Some(amax) = &c.acceleration_box {
            let mut r = Vec::with_capacity(2 * n * D);
            for j in 0..n {
                for i in 0..D {
                    r.push((amax[i], vec![(col(j, i), -1.0)]));
                    r.push((amax[i], vec![(col(j, i), 1.0)]));
                }
            }
            rows.cone(SupportedConeT::NonnegativeConeT(r.len()), r);
        }
        // The first and the last step: the regions at sub-knots, since the
        // chord argument needs both knots inside by the margin and the end
        // knots are fixed data (a start near a wall, moving towards it,
        // would otherwise leave between knots 0 and 1).
        if !c.regions.is_empty() {
            let ends: &[usize] = if n == 1 { &[0] } else { &[0, n - 1] };
            for &step in ends {
                let dt = dt_of(step);
                let sub_margin = m.rbar * dt * dt / (8 * END_SUBSTEPS * END_SUBSTEPS) as f64;
                for q in 1..END_SUBSTEPS {
                    let s = dt * q as f64 / END_SUBSTEPS as f64;
                    // p_step + z_step s + r_step s^2 / 2, axis by axis.
                    let at = |i: usize| {
                        let (c0, mut t0) = position(step, i);
                        let (c1, t1) = velocity(step, i);
                        t0.extend(t1.into_iter().map(|(j, a)| (j, a * s)));
                        t0.push((col(step, i), 0.5 * s * s));
                        (c0 + c1 * s, t0)
                    };
                    for region in &c.regions {
                        region_rows(&mut rows, region, sub_margin, at);
                    }
                }
            }
        }
        // Interior knots (the end knots are fixed data, checked below).
        for k in 1..n {
            if let Some(zbar) = c.speed {
                let mut r = vec![(zbar, Vec::new())];
                r.extend((0..D).map(|i| velocity(k, i)));
                rows.cone(SupportedConeT::SecondOrderConeT(D + 1), r);
            }
            if let Some(vmax) = &c.velocity_box {
                let mut r = Vec::with_capacity(2 * D);
                for i in 0..D {
                    let (c0, t0) = velocity(k, i);
                    let neg: Vec<_> = t0.iter().map(|&(j, a)| (j, -a)).collect();
                    r.push((vmax[i] - c0, neg));
                    r.push((vmax[i] + c0, t0));
                }
                rows.cone(SupportedConeT::NonnegativeConeT(r.len()), r);
            }
            if pins.iter().any(|p| p.knot == k) {
                continue;
            }
            let margin = knot_margin(k);
            for region in &c.regions {
                region_rows(&mut rows, region, margin, |i| position(k, i));
            }
        }
        // Pinned knots.
        for pin in pins {
            let k = pin.knot;
            let mut r: Vec<(f64, Vec<(usize, f64)>)> = (0..D)
                .map(|i| (-pin.position[i], vec![(pcol(k, i), 1.0)]))
                .collect();
            if let Some(v) = &pin.velocity {
                r.extend((0..D).map(|i| (-v[i], vec![(zcol(k, i), 1.0)])));
            }
            rows.cone(SupportedConeT::ZeroConeT(r.len()), r);
        }
        let a = CscMatrix::new_from_triplets(rows.b.len(), rows.n, rows.i, rows.j, rows.v);
        // Effort dt sum ||r_j||^2 (upper triangle of P: the diagonal).
        let p = CscMatrix::new_from_triplets(
            rows.n,
            rows.n,
            (0..n * D).collect(),
            (0..n * D).collect(),
            (0..n * D).map(|c| 2.0 * dt_of(c / D)).collect(),
        );
        let q = vec![0.0; rows.n];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.o.max_iterations)
            .build()
            .map_err(|e| invalid("options", format!("{e:?}")))?;
        let mut solver = DefaultSolver::new(&p, &q, &a, &rows.b, &rows.cones, settings)
            .map_err(|e| invalid("problem", format!("Clarabel refused it: {e:?}")))?;
        solver.solve();
        let status = ConicStatus::from_clarabel(solver.solution.status);
        let accelerations = if status.is_solved() {
            (0..n)
                .map(|j| SVector::from_fn(|i, _| solver.solution.x[col(j, i)]))
                .collect()
        } else {
            Vec::new()
        };
        Ok(FixedTime {
            t_final: t,
            status,
            solver_status: format!("{:?}", solver.solution.status),
            iterations: solver.solution.iterations,
            accelerations,
            durations: durations.to_vec(),
            start: m.start,
            start_velocity: m.start_velocity,
        })
    }

    /// The fixed end states against the constraints that bind them: speed
    /// and velocity box at both ends, regions at both ends.
    fn ends_allowed(&self) -> Result<(), &'static str> {
        let (m, c) = (&self.m, &self.c);
        for v in [&m.start_velocity, &m.goal_velocity] {
            if c.speed.is_some_and(|z| v.norm() > z) {
                return Err("the start or goal speed exceeds the speed bound");
            }
            if let Some(b) = &c.velocity_box {
                if (0..D).any(|i| v[i].abs() > b[i]) {
                    return Err("the start or goal velocity is outside the velocity box");
                }
            }
        }
        for p in [&m.start, &m.goal] {
            if c.regions.iter().any(|r| r.depth(p) < 0.0) {
                return Err("the start or goal is outside a region");
            }
        }
        Ok(())
    }

    /// A lower bound on the minimum time: the exact unconstrained time when
    /// the move ends at rest (constraints only add time), otherwise the
    /// time to change the velocity, `|zf - z0| / rbar`.
    pub fn lower_bound(&self) -> Result<f64, ConstrainedError> {
        let m = &self.m;
        let change = (m.goal_velocity - m.start_velocity).norm() / m.rbar;
        if m.goal_velocity == SVector::<f64, D>::zeros() {
            let exact = crate::solve(&(m.start - m.goal), &m.start_velocity, m.rbar)?;
            Ok(exact.t_final().max(change))
        } else {
            Ok(change)
        }
    }

    /// The least feasible `T` for `N` steps, by doubling to a feasible time
    /// and bisection (see the module's notes on why bisection).
    pub fn minimum_time(&self) -> Result<MinimumTime<D>, ConstrainedError> {
        let lower_bound = self.lower_bound()?;
        let mut solves = 0;
        let mut troubled = 0;
        let mut rejected = 0;
        let mut try_at = |t: f64| -> Result<Option<FixedTime<D>>, ConstrainedError> {
            solves += 1;
            let f = self.solve_at(t)?;
            Ok(match f.status {
                // A solution counts when forward evaluation confirms it
                // (long steps can hide an excursion next to a fixed end).
                s if s.is_solved() => match self.check(&f, CHECK_PER_STEP) {
                    Some(c) if c.holds(tolerances::TRANSCRIPTION_CHECK) => Some(f),
                    _ => {
                        rejected += 1;
                        None
                    }
                },
                ConicStatus::Infeasible => None,
                _ => {
                    troubled += 1;
                    None
                }
            })
        };
        // A start scale when the bound is 0 (a move that starts and ends at
        // the same state, or only changes position): the time to cover the
        // distance from rest at rbar.
        let d = (self.m.goal - self.m.start).norm();
        let scale = lower_bound.max((d / self.m.rbar).sqrt());
        if !(scale > 0.0) {
            // Same state at both ends: nothing to do.
            return Ok(MinimumTime {
                status: TimeSearch::Converged,
                best: None,
                lower: 0.0,
                lower_bound,
                solves,
                troubled,
                rejected,
            });
        }
        let mut lo = lower_bound;
        let mut hi = scale * (1.0 + 1e-3);
        let mut best = None;
        for _ in 0..=self.o.max_doublings {
            if let Some(f) = try_at(hi)? {
                best = Some(f);
                break;
            }
            lo = hi;
            hi *= 2.0;
        }
        let Some(mut best_f) = best else {
            return Ok(MinimumTime {
                status: TimeSearch::Infeasible,
                best: None,
                lower: lo,
                lower_bound,
                solves,
                troubled,
                rejected,
            });
        };
        while hi - lo > self.o.time_tolerance * hi {
            let mid = 0.5 * (lo + hi);
            match try_at(mid)? {
                Some(f) => {
                    hi = mid;
                    best_f = f;
                }
                None => lo = mid,
            }
        }
        Ok(MinimumTime {
            status: TimeSearch::Converged,
            best: Some(best_f),
            lower: lo,
            lower_bound,
            solves,
            troubled,
            rejected,
        })
    }

    /// Checks a solved fixed-time result by exact forward evaluation:
    /// the end state's error (relative to the move's size), the largest
    /// `||r_j|| / rbar - 1`, and the largest violation of each other
    /// constraint over the whole path (positive = violated; relative to the
    /// bound, or to the move's size for regions): speeds at the knots,
    /// half-spaces and boxes exactly within each step, balls at `per_step`
    /// points a step with the most the path can dip between them.
    /// `None` unless `f` is solved.
    pub fn check(&self, f: &FixedTime<D>, per_step: usize) -> Option<Check> {
        let end = f.state(f.t_final)?;
        let m = &self.m;
        // The move's own scales, not the trial time's: the distance and the
        // stopping distances; speeds relative to sqrt(rbar size).
        let size = (m.goal - m.start)
            .norm()
            .max((m.start_velocity.norm_squared() + m.goal_velocity.norm_squared()) / m.rbar)
            .max(f64::MIN_POSITIVE);
        let speed = (m.rbar * size).sqrt();
        let end_error =
            (end.position - m.goal).norm() / size + (end.velocity - m.goal_velocity).norm() / speed;
        let bound_excess = f
            .accelerations
            .iter()
            .map(|r| r.norm() / m.rbar - 1.0)
            .fold(f64::NEG_INFINITY, f64::max);
        let c = &self.c;
        // Speed and the velocity box are convex in the velocity, which is
        // linear within a step: the knots suffice.
        let at_knot = |v: &SVector<f64, D>| {
            let mut e = f64::NEG_INFINITY;
            if let Some(z) = c.speed {
                e = e.max(v.norm() / z - 1.0);
            }
            if let Some(b) = &c.velocity_box {
                e = (0..D).fold(e, |e, i| e.max(v[i].abs() / b[i] - 1.0));
            }
            e
        };
        let per_step = per_step.max(1);
        let (mut p, mut v) = (m.start, m.start_velocity);
        let mut constraint_excess = at_knot(&v);
        for (r, &dt) in f.accelerations.iter().zip(&f.durations) {
            if let Some(b) = &c.acceleration_box {
                constraint_excess =
                    (0..D).fold(constraint_excess, |e, i| e.max(r[i].abs() / b[i] - 1.0));
            }
            for region in &c.regions {
                let depth = step_depth(region, &p, &v, r, dt, per_step);
                constraint_excess = constraint_excess.max(-depth / size);
            }
            p += v * dt + r * (0.5 * dt * dt);
            v += r * dt;
            constraint_excess = constraint_excess.max(at_knot(&v));
        }
        Some(Check {
            end_error,
            bound_excess,
            constraint_excess,
        })
    }
}

/// The least depth in `region` of the step `p + v s + r s^2 / 2`, `s` in
/// `[0, dt]`: exact for half-spaces and boxes (each side is a quadratic in
/// `s`, least at an end or at its vertex), and for balls the least of
/// `per_step + 1` evenly spaced points less the most the parabola can
/// dip between them (`|r| (dt / per_step)^2 / 8`).
fn step_depth<const D: usize>(
    region: &Region<D>,
    p: &SVector<f64, D>,
    v: &SVector<f64, D>,
    r: &SVector<f64, D>,
    dt: f64,
    per_step: usize,
) -> f64 {
    // The least of g(s) = g0 + g1 s + g2 s^2 / 2 over [0, dt].
    let least = |g0: f64, g1: f64, g2: f64| {
        let mut m = g0.min(g0 + g1 * dt + 0.5 * g2 * dt * dt);
        if g2 > 0.0 {
            let s = -g1 / g2;
            if s > 0.0 && s < dt {
                m = m.min(g0 + g1 * s + 0.5 * g2 * s * s);
            }
        }
        m
    };
    match region {
        Region::HalfSpace { normal, offset } => {
            let k = normal.norm();
            least(
                (offset - normal.dot(p)) / k,
                -normal.dot(v) / k,
                -normal.dot(r) / k,
            )
        }
        Region::Box { min, max } => (0..D)
            .map(|i| least(p[i] - min[i], v[i], r[i]).min(least(max[i] - p[i], -v[i], -r[i])))
            .fold(f64::INFINITY, f64::min),
        Region::Ball { .. } => {
            let h = dt / per_step as f64;
            let dip = r.norm() * h * h / 8.0;
            (0..=per_step)
                .map(|q| {
                    let s = h * q as f64;
                    region.depth(&(p + v * s + r * (0.5 * s * s)))
                })
                .fold(f64::INFINITY, f64::min)
                - dip
        }
    }
}

/// What [`Transcription::check`] measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check {
    /// End position error relative to the move's size (its distance or
    /// stopping distance, the larger) plus end velocity error relative to
    /// `sqrt(rbar size)`.
    pub end_error: f64,
    /// Largest `||r_j|| / rbar - 1` (Clarabel's tolerance: about 1e-8).
    pub bound_excess: f64,
    /// Largest relative violation of a speed, box or region constraint at
    /// the samples (negative when every one holds with room).
    pub constraint_excess: f64,
}

impl Check {
    /// `true` when everything holds to `tolerance` (relative).
    pub fn holds(&self, tolerance: f64) -> bool {
        self.end_error <= tolerance
            && self.bound_excess <= tolerance
            && self.constraint_excess <= tolerance
    }
}
