//! Constrained minimum-time planning: a speed bound, per-axis velocity and
//! acceleration boxes and a convex workspace on top of `||a|| <= rbar`,
//! with a nonzero terminal velocity allowed.
//!
//! No closed form covers these, so [`transcription`] writes the problem as
//! a second-order cone program (piecewise-constant acceleration on `N`
//! steps, the double integrator discretised exactly) and solves it with
//! Clarabel; the minimum time is found by bisection on `T`. [`terminal`]
//! solves the unconstrained move to a nonzero goal velocity exactly, and
//! [`via`] chains such moves through via points.
//! [`plan`] is the one entry point: it returns the exact solution
//! ([`crate::solve`] or [`solve_terminal`]) when no constraint binds it,
//! since the constrained minimum time can only be larger, and the
//! transcription otherwise, and says which it used.
//!
//! Everything here is in the base frame, with absolute positions (unlike
//! [`crate::solve`], whose positions are relative to the goal).

pub mod terminal;
pub mod transcription;
pub mod via;

pub use terminal::{solve_terminal, TerminalSolution, TerminalStatus};
pub use via::{plan_via, Via, ViaOptions, ViaPlan};

pub use transcription::{
    Check, ConicStatus, FixedTime, MinimumTime, Pin, Sample, TimeSearch, Transcription,
    TranscriptionOptions,
};

use nalgebra::SVector;
use thiserror::Error;

/// A convex region the path must stay in.
#[derive(Debug, Clone, PartialEq)]
pub enum Region<const D: usize> {
    /// `min <= p <= max`, axis by axis.
    Box {
        /// Smallest corner.
        min: SVector<f64, D>,
        /// Largest corner.
        max: SVector<f64, D>,
    },
    /// `normal . p <= offset`.
    HalfSpace {
        /// The outward normal (any nonzero length).
        normal: SVector<f64, D>,
        /// The offset.
        offset: f64,
    },
    /// `||p - center|| <= radius`.
    Ball {
        /// The centre.
        center: SVector<f64, D>,
        /// The radius (> 0).
        radius: f64,
    },
}

impl<const D: usize> Region<D> {
    /// How far `p` is inside the region: positive inside, negative outside
    /// (a signed distance for the half-space and the ball, the least
    /// per-axis margin for the box).
    pub fn depth(&self, p: &SVector<f64, D>) -> f64 {
        match self {
            Region::Box { min, max } => (0..D)
                .map(|i| (p[i] - min[i]).min(max[i] - p[i]))
                .fold(f64::INFINITY, f64::min),
            Region::HalfSpace { normal, offset } => (offset - normal.dot(p)) / normal.norm(),
            Region::Ball { center, radius } => radius - (p - center).norm(),
        }
    }
}

/// What the path must respect besides `||a|| <= rbar`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Constraints<const D: usize> {
    /// `||v|| <= zbar` (m/s).
    pub speed: Option<f64>,
    /// `|v_i| <= vmax_i`, axis by axis.
    pub velocity_box: Option<SVector<f64, D>>,
    /// `|a_i| <= amax_i`, axis by axis.
    pub acceleration_box: Option<SVector<f64, D>>,
    /// Convex regions, all of which the whole path stays in.
    pub regions: Vec<Region<D>>,
}

impl<const D: usize> Constraints<D> {
    /// `true` when nothing but the acceleration bound constrains the move.
    pub fn is_empty(&self) -> bool {
        self.speed.is_none()
            && self.velocity_box.is_none()
            && self.acceleration_box.is_none()
            && self.regions.is_empty()
    }
}

/// A move between two states under `||a|| <= rbar`.
#[derive(Debug, Clone, PartialEq)]
pub struct Move<const D: usize> {
    /// Start position (m).
    pub start: SVector<f64, D>,
    /// Start velocity (m/s).
    pub start_velocity: SVector<f64, D>,
    /// Goal position (m).
    pub goal: SVector<f64, D>,
    /// Velocity at the goal (m/s; zero to stop there).
    pub goal_velocity: SVector<f64, D>,
    /// The acceleration bound (m/s^2).
    pub rbar: f64,
}

/// Input the constrained planner rejects.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ConstrainedError {
    /// A number is NaN or infinite, or a bound is not positive.
    #[error("{field}: {message}")]
    Invalid {
        /// The field, e.g. `"speed"` or `"regions[1].radius"`.
        field: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// The exact solver rejected the move.
    #[error(transparent)]
    Solve(#[from] crate::SolveError),
}

/// Which method produced a [`Planned`] result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Method {
    /// The exact solution: no constraint binds it (checked along it).
    Exact,
    /// The cone-program transcription.
    Transcription,
}

impl Method {
    /// `"exact"` or `"transcription"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Exact => "exact",
            Method::Transcription => "transcription",
        }
    }
}

/// The result of [`plan`].
#[derive(Debug, Clone)]
pub enum Planned<const D: usize> {
    /// The exact minimum-time solution (positions relative to the goal).
    Exact(crate::Solution<D>),
    /// The exact minimum-time solution to a nonzero goal velocity.
    ExactTerminal(Box<TerminalSolution<D>>),
    /// The transcription's minimum-time search.
    Transcription(Box<MinimumTime<D>>),
}

impl<const D: usize> Planned<D> {
    /// Which method produced it.
    pub fn method(&self) -> Method {
        match self {
            Planned::Exact(_) | Planned::ExactTerminal(_) => Method::Exact,
            Planned::Transcription(_) => Method::Transcription,
        }
    }

    /// The move's duration, when one was found.
    pub fn t_final(&self) -> Option<f64> {
        match self {
            Planned::Exact(s) => Some(s.t_final()),
            Planned::ExactTerminal(s) => Some(s.t_final),
            Planned::Transcription(m) => m.best.as_ref().map(|b| b.t_final),
        }
    }
}

/// Samples of the exact solution checked against the constraints in
/// [`plan`] (the checks add the largest change between samples, so they
/// are conservative).
pub const EXACT_CHECK_SAMPLES: usize = 4096;

/// Plans the move: the exact solution (to rest, [`crate::solve`], or to a
/// goal velocity, [`solve_terminal`]) when it keeps every constraint (then
/// it is optimal for the constrained problem too), the transcription
/// otherwise.
pub fn plan<const D: usize>(
    m: &Move<D>,
    constraints: &Constraints<D>,
    options: &TranscriptionOptions,
) -> Result<Planned<D>, ConstrainedError> {
    let t = Transcription::new(m.clone(), constraints.clone(), options.clone())?;
    let w0 = m.start - m.goal;
    if m.goal_velocity == SVector::<f64, D>::zeros() {
        let exact = crate::solve(&w0, &m.start_velocity, m.rbar)?;
        if exact_keeps(exact.t_final(), |t| exact.state(t), m, constraints) {
            return Ok(Planned::Exact(exact));
        }
    } else {
        let exact = solve_terminal(&w0, &m.start_velocity, &m.goal_velocity, m.rbar)?;
        if exact.status == TerminalStatus::Converged
            && exact_keeps(exact.t_final, |t| exact.state(t), m, constraints)
        {
            return Ok(Planned::ExactTerminal(Box::new(exact)));
        }
    }
    Ok(Planned::Transcription(Box::new(t.minimum_time()?)))
}

/// `true` when the exact solution keeps every constraint at
/// [`EXACT_CHECK_SAMPLES`] samples, with the most that speed (`rbar dt`)
/// and position (`rbar dt^2 / 8` off the chord) can change between them
/// added.
fn exact_keeps<const D: usize>(
    tf: f64,
    state: impl Fn(f64) -> crate::State<D>,
    m: &Move<D>,
    c: &Constraints<D>,
) -> bool {
    // The control's direction turns along the move, so a box on the
    // acceleration is kept between samples only when the norm bound
    // implies it.
    if c.acceleration_box
        .is_some_and(|amax| amax.iter().any(|&a| a < m.rbar))
    {
        return false;
    }
    let dt = tf / EXACT_CHECK_SAMPLES as f64;
    let (dv, dp) = (m.rbar * dt, m.rbar * dt * dt / 8.0);
    for i in 0..=EXACT_CHECK_SAMPLES {
        let st = state(i as f64 * dt);
        let (p, v) = (m.goal + st.position, st.velocity);
        if c.speed.is_some_and(|zbar| v.norm() + dv > zbar) {
            return false;
        }
        if let Some(vmax) = &c.velocity_box {
            if (0..D).any(|k| v[k].abs() + dv > vmax[k]) {
                return false;
            }
        }
        // Between samples the path is within dp of the chord between them,
        // and the chord is in a convex region when both ends are dp inside.
        if c.regions.iter().any(|r| r.depth(&p) < dp) {
            return false;
        }
    }
    true
}
