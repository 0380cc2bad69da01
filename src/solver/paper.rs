//! The paper's own method, kept as the reference path: the five equations
//! (13)-(17) in closed form, solved by Newton along the continuation (20)
//! from the 1-D solution (18)-(19).
//!
//! Feng & Krogh write the optimal control in forward time as
//! `u(t) = (c1 t - c3, c2 t - c4) / |.|` (eq. (12)) and the boundary
//! conditions as (13)-(16) (positions, velocities at `T`) and (17)
//! (`|q(T)| = 1`). As printed, the equations contain three misprints, which
//! [`equations`] corrects and [`printed_equations`] keeps (the tests show
//! that Table I satisfies the corrected form and not the printed one):
//!
//! 1. the integral terms of (13)-(16) carry the opposite sign to (12): the
//!    printed equations hold for `-c` (with `(12)` and Table I's `+c`);
//! 2. `sqrt(c^2 T^2 + bT + a)` in (13)-(14) is `sqrt(c T^2 + bT + a)`;
//! 3. (14) writes `B` for `b` in the first `asinh`.
//!
//! The continuation follows Table I: `x0(alpha) = |x0| (cos(alpha phi),
//! sin(alpha phi))` and `v0(alpha) = |v0| (cos b, sin b)` with
//! `b = pi + alpha (theta - pi)` (not `alpha theta` as (20) prints), so that
//! `alpha = 0` is the colinear problem moving towards the origin.

use super::one_d;
use nalgebra::{SMatrix, SVector};
use std::f64::consts::PI;

/// The unknowns `(c1, c2, c3, c4, T)`.
pub type Unknowns = [f64; 5];

/// (13)-(16) exactly as printed (with misprint 3 corrected so that (14) is
/// the second component of (13)); `x = (x1, x2, x3, x4)` is the initial
/// position and velocity. Returns `None` where the closed forms are undefined
/// (`q = 4ac - b^2 <= 0`, colinear costate).
pub fn printed_equations(u: &Unknowns, x: [f64; 4], literal_sqrt: bool) -> Option<[f64; 4]> {
    let [c1, c2, c3, c4, t] = *u;
    let a = c3 * c3 + c4 * c4;
    let b = -2.0 * (c1 * c3 + c2 * c4);
    let c = c1 * c1 + c2 * c2;
    let q = 4.0 * a * c - b * b;
    if !(q > 0.0 && c > 0.0) {
        return None;
    }
    let k = 4.0 * c / q;
    let sq = q.sqrt();
    let ash_t = ((2.0 * c * t + b) / sq).asinh();
    let ash_0 = (b / sq).asinh();
    // The misprinted root sqrt(c^2 T^2 + bT + a), or the correct sqrt(c T^2 + bT + a).
    let root_t = if literal_sqrt {
        (c * c * t * t + b * t + a).sqrt()
    } else {
        (c * t * t + b * t + a).sqrt()
    };
    let root_tc = (c * c * t * t + b * c * t + a * c).sqrt();
    let sa = a.sqrt();
    let position = |ci: f64, cj: f64, xp: f64, xv: f64| {
        let m = cj + ci * b / (2.0 * c);
        (0.5 * m * (2.0 * c * t + b) - ci / (2.0 * k)) * ash_t / c.powf(1.5)
            - ((ci / 4.0) * (2.0 * c * t + b) * root_t + c.sqrt() * m * root_tc) / (c * c)
            - (m * ash_0 / c.sqrt() - ci / c * sa) * t
            - ((b / 2.0) * m - ci / (2.0 * k)) * ash_0 / c.powf(1.5)
            + ((ci / 4.0) * b * sa + c * sa * m) / (c * c)
            + xv * t
            + xp
    };
    let velocity = |ci: f64, cj: f64, xv: f64| {
        let m = cj + ci * b / (2.0 * c);
        m * ash_t / c.sqrt() - ci / c * root_t - m * ash_0 / c.sqrt() + ci / c * sa + xv
    };
    Some([
        position(c1, c3, x[0], x[2]),
        position(c2, c4, x[1], x[3]),
        velocity(c1, c3, x[2]),
        velocity(c2, c4, x[3]),
    ])
}

/// The corrected equations (13)-(17): final position, final velocity and
/// `1 - |q(T)|^2` for the control (12) with constants `c` (all zero at the
/// solution).
pub fn equations(u: &Unknowns, x: [f64; 4]) -> Option<[f64; 5]> {
    let neg = [-u[0], -u[1], -u[2], -u[3], u[4]];
    let r = printed_equations(&neg, x, false)?;
    let [c1, c2, c3, c4, t] = *u;
    let q17 = 1.0 - (c3 - c1 * t).powi(2) - (c4 - c2 * t).powi(2);
    Some([r[0], r[1], r[2], r[3], q17])
}

/// The 1-D solution (18)-(19) in the paper's constants, for the colinear
/// state `x0 = (x, 0)`, `v0 = (v, 0)`: `c1 t - c3` changes sign at the switch.
pub fn one_d_constants(x: f64, v: f64) -> Unknowns {
    let b = one_d::solve(x, v);
    // u = -u_final before the switch at t1 = T - s1, u_final after.
    let t1 = b.t_final - b.s1;
    let c1 = b.u_final / b.s1;
    [c1, 0.0, c1 * t1, 0.0, b.t_final]
}

/// One step of the continuation: the state at `alpha` and its solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Continuation parameter.
    pub alpha: f64,
    /// `(x1, x2, v1, v2)` at `alpha`.
    pub state: [f64; 4],
    /// `(c1, c2, c3, c4, T)`.
    pub unknowns: Unknowns,
}

/// Why the reference path failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PaperError {
    /// Newton did not converge even with the smallest continuation step.
    #[error("continuation stalled at alpha = {alpha}")]
    Stalled {
        /// Where it stalled.
        alpha: f64,
    },
    /// Zero position or velocity (the path (20) needs both).
    #[error("the continuation (20) needs nonzero x0 and v0")]
    Degenerate,
}

/// The state (20) (as Table I uses it) at `alpha`: the position turns from
/// the x axis to `x0`, the velocity from the negative x axis to `v0`.
pub fn path_state(x0: [f64; 2], v0: [f64; 2], alpha: f64) -> [f64; 4] {
    let (nx, nv) = (x0[0].hypot(x0[1]), v0[0].hypot(v0[1]));
    let phi = x0[1].atan2(x0[0]);
    let mut theta = v0[1].atan2(v0[0]);
    if theta <= 0.0 {
        theta += 2.0 * PI;
    }
    let a = alpha * phi;
    let b = PI + alpha * (theta - PI);
    [nx * a.cos(), nx * a.sin(), nv * b.cos(), nv * b.sin()]
}

fn newton(mut u: Unknowns, x: [f64; 4]) -> Option<Unknowns> {
    let norm = |r: &[f64; 5]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut r = equations(&u, x)?;
    let scale = 1.0 + x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for _ in 0..50 {
        if norm(&r) < 1e-13 * scale {
            return Some(u);
        }
        let mut jac = SMatrix::<f64, 5, 5>::zeros();
        for j in 0..5 {
            let h = 1e-7 * (1.0 + u[j].abs());
            let (mut up, mut um) = (u, u);
            up[j] += h;
            um[j] -= h;
            let (rp, rm) = (equations(&up, x)?, equations(&um, x)?);
            for i in 0..5 {
                jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let step = jac.lu().solve(&-SVector::<f64, 5>::from(r))?;
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let mut trial = u;
            for j in 0..5 {
                trial[j] += lambda * step[j];
            }
            if let Some(rt) = equations(&trial, x) {
                if norm(&rt) < norm(&r) {
                    u = trial;
                    r = rt;
                    accepted = true;
                    break;
                }
            }
            lambda *= 0.5;
        }
        if !accepted {
            return (norm(&r) < 1e-10 * scale).then_some(u);
        }
    }
    (norm(&r) < 1e-10 * scale).then_some(u)
}

/// Solves the 2-D problem (rbar = 1) by the paper's continuation, returning
/// the solution at each `alpha` of `report` (increasing, in `(0, 1]`).
/// Internally the step in `alpha` adapts (halving on failure).
pub fn solve_continuation(
    x0: [f64; 2],
    v0: [f64; 2],
    report: &[f64],
) -> Result<Vec<Row>, PaperError> {
    if x0 == [0.0, 0.0] || v0 == [0.0, 0.0] {
        return Err(PaperError::Degenerate);
    }
    // The alpha = 0 problem is colinear along the x axis, moving towards the origin.
    let s0 = path_state(x0, v0, 0.0);
    let mut u = one_d_constants(s0[0], s0[2]);
    let mut alpha: f64 = 0.0;
    let mut step: f64 = 0.01;
    let mut rows = Vec::with_capacity(report.len());
    let mut next = report.iter().copied().peekable();
    while let Some(&target) = next.peek() {
        let a1 = (alpha + step).min(target);
        let mut guess = u;
        if alpha == 0.0 {
            // Equations (13)-(16) are 0/0 on the colinear costate: start just off it.
            guess[1] += 1e-6 * (1.0 + u[0].abs());
            guess[3] += 1e-6 * (1.0 + u[2].abs());
        }
        match newton(guess, path_state(x0, v0, a1)) {
            Some(sol) => {
                u = sol;
                alpha = a1;
                step = (step * 1.5).min(0.05);
                if alpha == target {
                    rows.push(Row {
                        alpha,
                        state: path_state(x0, v0, alpha),
                        unknowns: u,
                    });
                    next.next();
                }
            }
            None => {
                step *= 0.5;
                if step < 1e-6 {
                    return Err(PaperError::Stalled { alpha });
                }
            }
        }
    }
    Ok(rows)
}
