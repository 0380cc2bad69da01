//! Verification of a solution: is the state reached, the bound respected,
//! and are the optimality conditions met?
//!
//! [`law::certify`] checks any claimed solution from the claim alone (data,
//! `T`, and the law's `(a, b)`), sharing no code with the solver: the law
//! integrated forward by quadrature ([`quadrature`]) must end at rest at the
//! goal, and `T` must lie between bounds computed from the data; see
//! [`law`] for what that proves. [`verify`] recomputes the residuals of a
//! [`Solution`], its `end_error` by that forward integration;
//! [`Verification::check`] compares them with the contract in
//! [`crate::tolerances`].

pub mod law;
pub mod quadrature;

use crate::solver::{one_d, Case, Solution};
use crate::tolerances;
use nalgebra::Vector2;
use std::f64::consts::PI;

/// Residuals of a solution (all dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verification {
    /// `|w(0) - w0| / (rbar T^2) + |z(0) - z0| / (rbar T)`, with `w(0), z(0)`
    /// the closed-form trajectory at `t = 0`.
    pub start_error: f64,
    /// The same measure of `(w(T), z(T))` against rest at the goal, with
    /// `w(T), z(T)` from the law integrated forward from the data by
    /// quadrature ([`law::certify`]'s `end_state`), not from the closed form.
    pub end_error: f64,
    /// Largest `| |r(t)| - rbar | / rbar` over 65 instants in `[0, T)`.
    pub control_norm_error: f64,
    /// Hamiltonian at `t = 0`, `1 + g.z0 + h(0).r(0)` (zero when optimal).
    pub hamiltonian: f64,
    /// Size of the costate terms, `1 + |g| (|z0| + rbar T) + rbar |h(0)|`:
    /// `H(0)` and eq. (17) are differences of terms this large, so they are
    /// checked relative to it.
    pub hamiltonian_scale: f64,
    /// Paper eq. (17), `1 - rbar |h(T)|`.
    pub transversality: f64,
    /// Largest 1-D projection bound `max_d T1(d.w0, d.z0; rbar)` found (a lower bound on T).
    pub lower_bound: f64,
    /// Stop-then-go time, an upper bound on T.
    pub upper_bound: f64,
    /// The minimum time being checked.
    pub t_final: f64,
    /// Total turn of the control direction (radians); `pi` only for bang-bang.
    pub turn: f64,
    /// Whether the solution is the bang-bang (colinear) case.
    pub bang_bang: bool,
    /// Distance `|J + sqrt 2|` of the data's shape from the 1-D switching
    /// surface (infinite for the 1-D and rest cases).
    pub switching_distance: f64,
    /// Relative condition number of the lower bound (and of `T` where the
    /// bound is nearly attained): a relative change `e` of the data moves
    /// them by about `e * conditioning`. Large only at the switching surface.
    pub conditioning: f64,
}

/// Which part of the contract a solution violates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Violation {
    /// The closed-form trajectory does not start at the data.
    #[error("trajectory does not start at the initial state")]
    Start,
    /// The closed-form trajectory does not end at rest at the goal.
    #[error("trajectory does not end at rest at the goal")]
    End,
    /// The control does not have norm `rbar`.
    #[error("control norm differs from rbar")]
    ControlNorm,
    /// `H(0) != 0` or eq. (17) fails.
    #[error("optimality conditions (H = 0, eq. (17)) fail")]
    Optimality,
    /// `T` below the 1-D lower bound or above the stop-then-go bound.
    #[error("T outside its lower and upper bounds")]
    TimeBounds,
    /// The control turns by 180 degrees or more (planar case).
    #[error("control turns by 180 degrees or more")]
    Turn,
}

impl Verification {
    /// Checks the residuals against the contract of [`crate::tolerances`].
    pub fn check(&self) -> Result<(), Violation> {
        use tolerances::*;
        if !(self.start_error <= STATE_RESIDUAL) {
            return Err(Violation::Start);
        }
        if !(self.end_error <= STATE_RESIDUAL) {
            return Err(Violation::End);
        }
        if !(self.control_norm_error <= CONTROL_NORM) {
            return Err(Violation::ControlNorm);
        }
        // The solution is exact for data perturbed by its backward error
        // (start_error); near the switching surface that moves T, the bound
        // and the costate (which is not unique on the surface itself).
        let forward = CONDITIONING_FACTOR * (self.start_error + f64::EPSILON) * self.conditioning;
        let optimality = TRANSVERSALITY + forward;
        // H(0) and eq. (17) are differences of costate terms, which grow
        // without bound as the control turns faster (|P| -> inf): check them
        // relative to the size of those terms.
        if !(self.hamiltonian.abs() <= optimality * self.hamiltonian_scale
            && self.transversality.abs() <= optimality * self.hamiltonian_scale)
        {
            return Err(Violation::Optimality);
        }
        let slack = self.t_final * (TIME_BOUND_SLACK + forward);
        if !(self.t_final >= self.lower_bound - slack && self.t_final <= self.upper_bound + slack) {
            return Err(Violation::TimeBounds);
        }
        let turn_limit = if self.bang_bang { PI } else { PI - TURN_SLACK };
        if !(self.turn <= turn_limit) {
            return Err(Violation::Turn);
        }
        Ok(())
    }
}

/// Largest 1-D projection bound over directions in the plane of the motion:
/// for every unit `d`, `T >= T1(d.w0, d.z0; rbar)` since `|d.r| <= rbar`.
/// A coarse scan and a golden-section refinement; any value found is a valid
/// lower bound.
pub fn projection_lower_bound(w: Vector2<f64>, z: Vector2<f64>, rbar: f64) -> f64 {
    projection_bound(w, z, rbar).0
}

/// The projection bound and the relative condition number of the 1-D time
/// at the best direction, `(|x| + v^2) / (S T1)` (scaled problem): how much a
/// relative perturbation of the data moves that bound, and with it `T` where
/// the bound is nearly attained (at the switching surface, `S -> 0`).
fn projection_bound(w: Vector2<f64>, z: Vector2<f64>, rbar: f64) -> (f64, f64) {
    let project = |phi: f64| {
        let d = Vector2::new(phi.cos(), phi.sin());
        (d.dot(&w) / rbar, d.dot(&z) / rbar)
    };
    let (phi, bound) = law::best_projection(w, z, rbar);
    let (x, v) = project(phi);
    let b1 = one_d::solve(x, v);
    let s = if b1.s1 < b1.t_final {
        b1.s1
    } else {
        f64::INFINITY
    };
    let cond = if bound > 0.0 {
        (x.abs() + v * v) / (s * bound)
    } else {
        0.0
    };
    (bound, cond)
}

/// Stop-then-go time: brake to rest, then a rest-to-rest 1-D move.
pub fn stop_then_go_bound(w: Vector2<f64>, z: Vector2<f64>, rbar: f64) -> f64 {
    let nz = z.norm();
    let stop = w + z * (nz / (2.0 * rbar));
    nz / rbar + 2.0 * (stop.norm() / rbar).sqrt()
}

/// Recomputes every residual of the solution.
pub fn verify<const N: usize>(sol: &Solution<N>) -> Verification {
    let law = sol.law;
    let (tf, rbar) = (law.t_final, law.rbar);
    let w = sol.plane.project(&sol.w0);
    let z = sol.plane.project(&sol.z0);
    let (lower_bound, conditioning) = projection_bound(w, z, rbar);
    let upper_bound = stop_then_go_bound(w, z, rbar);
    let bang_bang = matches!(sol.case, Case::BangBang(_));
    let switching_distance = if matches!(sol.case, Case::Planar { .. }) {
        // J = z conj(w) / |w|^(3/2) in the scaled problem (rbar = 1).
        let (ws, zs) = (w / rbar, z / rbar);
        let k = ws.norm().powf(1.5);
        let j = (zs.x * ws.x + zs.y * ws.y, zs.y * ws.x - zs.x * ws.y);
        ((j.0 / k + std::f64::consts::SQRT_2).powi(2) + (j.1 / k).powi(2)).sqrt()
    } else {
        f64::INFINITY
    };
    if tf == 0.0 {
        return Verification {
            start_error: sol.w0.norm() + sol.z0.norm(),
            end_error: 0.0,
            control_norm_error: 0.0,
            hamiltonian: 0.0,
            hamiltonian_scale: 1.0,
            transversality: 0.0,
            lower_bound,
            upper_bound,
            t_final: 0.0,
            turn: 0.0,
            bang_bang,
            switching_distance,
            conditioning,
        };
    }
    let err = |dw: f64, dz: f64| dw / (rbar * tf * tf) + dz / (rbar * tf);
    let s0 = sol.state(0.0);
    let start_error = err((s0.position - sol.w0).norm(), (s0.velocity - sol.z0).norm());
    let (a, b) = sol.law_coefficients();
    let claim = law::Claim {
        w0: sol.w0.as_slice(),
        z0: sol.z0.as_slice(),
        rbar,
        t_final: tf,
        a: a.as_slice(),
        b: b.as_slice(),
    };
    let end_error = law::certify(&claim)
        .ok()
        .and_then(|c| c.get("end_state").map(|e| e.value))
        .unwrap_or(f64::INFINITY);
    let control_norm_error = (0..65)
        .map(|k| {
            let t = tf * k as f64 / 65.0;
            ((sol.acceleration(t).norm() - rbar) / rbar).abs()
        })
        .fold(0.0, f64::max);
    let c = law.paper_constants();
    let g = Vector2::new(c[0], c[1]);
    let h0 = Vector2::new(c[2], c[3]);
    let ht = h0 - g * tf;
    let hamiltonian = 1.0 + g.dot(&z) - rbar * h0.norm();
    let hamiltonian_scale = 1.0 + g.norm() * (z.norm() + rbar * tf) + rbar * h0.norm();
    let transversality = 1.0 - rbar * ht.norm();
    let u0 = law.e + law.p * tf;
    let turn = (law.e.perp(&u0)).atan2(law.e.dot(&u0)).abs();
    Verification {
        start_error,
        end_error,
        control_norm_error,
        hamiltonian,
        hamiltonian_scale,
        transversality,
        lower_bound,
        upper_bound,
        t_final: tf,
        turn,
        bang_bang,
        switching_distance,
        conditioning,
    }
}
