//! The exact minimum time to reach the goal at a given velocity `zf`.
//!
//! In the frame of a point that moves with velocity `zf` and is at the goal
//! at time `T`, the start is `(w0 + zf T, z0 - zf)` and the goal is rest at
//! the origin. The frame does not accelerate, so the bound is the same, and
//! a point at rest there may stay: `T` is feasible exactly when
//!
//! ```text
//! h(T) = T0(w0 + zf T, z0 - zf) <= T,
//! ```
//!
//! with `T0` the rest-to-rest minimum time ([`crate::solve`]). The feasible
//! set need not be an interval (a start near the goal, moving at about
//! `zf`, is feasible early, then not, then for every later time), so the
//! least feasible `T` is found from a structural fact, not by a scan:
//!
//! * The states that can be brought to rest at the origin within `tau`
//!   form a convex set (a linear system, a convex control set, and rest is
//!   kept by zero control), so `T0(., z)` is quasi-convex and `h`, its
//!   restriction to a line, is unimodal: non-increasing up to a minimiser
//!   `T*`, non-decreasing after.
//! * Before `T*`, `h(T) - T` is strictly decreasing: if `h(T*) <= T*` the
//!   least feasible time is its only root in `[0, T*]` (bisection).
//! * Otherwise nothing up to `T*` is feasible, and beyond it `h` is
//!   non-decreasing, so every `T` in `[a, h(a))` is infeasible when `a` is:
//!   the iteration `a <- h(a)` from `T*` rises to the least root and never
//!   steps over a feasible time. An upper point is tried each step to
//!   close the bracket faster (it only ever lowers the upper end).
//!
//! The result is the moving-frame solution, shifted back: it starts at the
//! data, arrives at the goal with velocity `zf` at `T`, and uses the full
//! bound until `h(T)` (within rounding of `T`) and none after.

use super::ConstrainedError;
use crate::Solution;
use nalgebra::SVector;

/// Golden-section steps for the minimiser of `h` (the bracket shrinks by
/// 0.618 a step: 1e-16 of its width after 80).
const GOLDEN_STEPS: usize = 80;

/// Most `a <- h(a)` steps before the search reports the bracket it has.
pub const MAX_FIXED_POINT_STEPS: usize = 1_000_000;

/// How the search for the least feasible time ended.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum TerminalStatus {
    /// The least feasible time, to rounding.
    Converged,
    /// [`MAX_FIXED_POINT_STEPS`] ran out (`h` crosses the diagonal almost
    /// tangentially): the least feasible time is in `[lower, t_final]`.
    NotConverged {
        /// Every time below this is infeasible.
        lower: f64,
    },
}

/// A minimum-time move that ends at the goal with velocity `zf`.
#[derive(Debug, Clone)]
pub struct TerminalSolution<const D: usize> {
    /// The move's duration (s).
    pub t_final: f64,
    /// The velocity at the goal.
    pub zf: SVector<f64, D>,
    /// The rest-to-rest solution in the moving frame (positions relative
    /// to the frame's origin, which is at the goal at `t_final`); it ends at
    /// `h(T) <= t_final`.
    pub moving: Solution<D>,
    /// How the search ended.
    pub status: TerminalStatus,
    /// Evaluations of `h` (rest-to-rest solves).
    pub evaluations: usize,
}

impl<const D: usize> TerminalSolution<D> {
    /// Position relative to the goal, velocity and acceleration at `t`
    /// (clamped to `[0, T]`).
    pub fn state(&self, t: f64) -> crate::State<D> {
        let t = t.clamp(0.0, self.t_final);
        let s = self.moving.state(t);
        crate::State {
            t,
            position: s.position + self.zf * (t - self.t_final),
            velocity: s.velocity + self.zf,
            acceleration: s.acceleration,
        }
    }
}

/// The least `T` at which the data `(w0, z0)` (position relative to the
/// goal, velocity) can arrive at the goal with velocity `zf` under `||r||
/// <= rbar`.
pub fn solve_terminal<const D: usize>(
    w0: &SVector<f64, D>,
    z0: &SVector<f64, D>,
    zf: &SVector<f64, D>,
    rbar: f64,
) -> Result<TerminalSolution<D>, ConstrainedError> {
    if let Some(i) = zf.iter().position(|v| !v.is_finite()) {
        return Err(ConstrainedError::Invalid {
            field: format!("zf[{i}]"),
            message: format!("not finite: {}", zf[i]),
        });
    }
    let z = z0 - zf;
    let mut evaluations = 0;
    let mut h = |t: f64| -> Result<Solution<D>, ConstrainedError> {
        evaluations += 1;
        Ok(crate::solve(&(w0 + zf * t), &z, rbar)?)
    };
    let finish = |t: f64, moving: Solution<D>, status, evaluations| TerminalSolution {
        t_final: t,
        zf: *zf,
        moving,
        status,
        evaluations,
    };
    let at_zero = h(0.0)?;
    if at_zero.t_final() == 0.0 || *zf == SVector::<f64, D>::zeros() {
        let t = at_zero.t_final();
        return Ok(finish(t, at_zero, TerminalStatus::Converged, evaluations));
    }
    // Bracket the minimiser of the unimodal h: double until h stops
    // falling (h grows without bound, like sqrt(T), for zf != 0).
    let scale = at_zero.t_final().max(zf.norm() / rbar);
    let (mut lo, mut hi) = (0.0, scale);
    let mut h_hi = h(hi)?.t_final();
    loop {
        let h2 = h(2.0 * hi)?.t_final();
        if h2 >= h_hi {
            hi *= 2.0;
            break;
        }
        lo = hi;
        hi *= 2.0;
        h_hi = h2;
    }
    // Golden section on [lo, hi] for T*.
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut hc, mut hd) = (h(c)?.t_final(), h(d)?.t_final());
    for _ in 0..GOLDEN_STEPS {
        if hc <= hd {
            b = d;
            d = c;
            hd = hc;
            c = b - g * (b - a);
            hc = h(c)?.t_final();
        } else {
            a = c;
            c = d;
            hc = hd;
            d = a + g * (b - a);
            hd = h(d)?.t_final();
        }
        if b - a <= f64::EPSILON * b {
            break;
        }
    }
    let t_star = if hc <= hd { c } else { d };
    let at_star = h(t_star)?;
    if at_star.t_final() <= t_star {
        // h(T) - T is strictly decreasing on [0, T*]: bisect its root.
        let (mut lo, mut hi, mut best) = (0.0, t_star, at_star);
        while hi - lo > 2.0 * f64::EPSILON * hi {
            let mid = 0.5 * (lo + hi);
            let s = h(mid)?;
            if s.t_final() <= mid {
                hi = mid;
                best = s;
            } else {
                lo = mid;
            }
        }
        return Ok(finish(hi, best, TerminalStatus::Converged, evaluations));
    }
    // Beyond T*, h is non-decreasing: a <- h(a) never steps over a feasible
    // time. It converges linearly (ratio h' at the crossing); an Aitken
    // guess of the limit, when feasible, is an upper end to return early.
    let mut a = at_star.t_final();
    let mut prev_step = f64::INFINITY;
    let mut upper: Option<(f64, Solution<D>)> = None;
    for _ in 0..MAX_FIXED_POINT_STEPS {
        let s = h(a)?;
        let ha = s.t_final();
        // Feasible, or a fixed point to rounding (the moving-frame solution
        // from a ends at h(a), so T = h(a) starts zf (h(a) - a) off: nothing).
        if ha <= a + 8.0 * f64::EPSILON * a {
            let t = ha.max(a);
            return Ok(finish(t, s, TerminalStatus::Converged, evaluations));
        }
        let step = ha - a;
        let rho = step / prev_step;
        if rho > 0.0 && rho < 1.0 {
            let guess = ha + step * rho / (1.0 - rho) * (1.0 + 1e-9);
            if upper.as_ref().is_none_or(|(u, _)| guess < *u) {
                let sg = h(guess)?;
                if sg.t_final() <= guess {
                    upper = Some((guess, sg));
                }
            }
        }
        prev_step = step;
        a = ha;
        if let Some((u, _)) = &upper {
            if *u - a <= 8.0 * f64::EPSILON * *u {
                let (u, s) = upper.take().expect("just checked");
                return Ok(finish(u, s, TerminalStatus::Converged, evaluations));
            }
        }
    }
    // Out of steps: an upper end that is feasible (h grows like sqrt(T), so
    // doubling reaches one).
    let (t, s) = match upper {
        Some(u) => u,
        None => {
            let mut t = 2.0 * a;
            loop {
                let s = h(t)?;
                if s.t_final() <= t {
                    break (t, s);
                }
                t *= 2.0;
            }
        }
    };
    Ok(finish(
        t,
        s,
        TerminalStatus::NotConverged { lower: a },
        evaluations,
    ))
}
