//! Verification of a solution: is the state reached, the bound respected,
//! and are the optimality conditions met?
//!
//! [`law::certify`] checks any claimed solution from the claim alone (data,
//! `T`, and the law's `(a, b)`), sharing no code with the solver: the law
//! integrated forward by quadrature ([`quadrature`]) must end at rest at the
//! goal, `T` must lie between bounds computed from the data with a slack
//! from rounding only, and the control must turn by less than 180 degrees;
//! see [`law`] for why that proves `T` optimal. [`verify`] runs that
//! certificate on a [`Solution`]'s own `T` and law, and checks in addition
//! that the closed-form trajectory users sample ([`Solution::state`]) is
//! that law's motion: it starts at the data, and at `T/2` it agrees with
//! the forward quadrature. What each check proves:
//!
//! | check | fails when |
//! |---|---|
//! | `start_error` | the closed-form trajectory does not start at the data |
//! | `mid_error` | the closed form at `T/2` is not the law's motion from the data (quadrature) |
//! | `end_error` | the law does not bring the data to rest at the goal at `T` (`T` is not feasible for it) |
//! | `control_norm_error` | the closed-form acceleration does not have norm `rbar` |
//! | `lower_bound`, `upper_bound` | `T` is outside the 1-D projection and stop-then-go bounds beyond rounding |
//! | `turn` | the control of non-colinear data turns by 180 degrees or more |
//!
//! A law of the bilinear tangent form that reaches the goal meets every
//! condition of Pontryagin's principle (`H = 0` and the paper's eq. (17)
//! included, see [`law`]), so no costate is checked separately.

pub mod law;
pub mod quadrature;

use crate::scale::{exponent, ldexp, well_inside, Scale};
use crate::solver::{Case, Solution};
use crate::tolerances;
use nalgebra::SVector;

/// Residuals of a solution (all dimensionless) and its certificate.
#[derive(Debug, Clone, PartialEq)]
pub struct Verification {
    /// `|w(0) - w0| / (rbar T^2) + |z(0) - z0| / (rbar T)`, with `w(0), z(0)`
    /// the closed-form trajectory at `t = 0`.
    pub start_error: f64,
    /// The same measure of the closed-form state at `T/2` against the law
    /// integrated forward from the data to `T/2` by quadrature
    /// ([`law::forward_state`]).
    pub mid_error: f64,
    /// The same measure of `(w(T), z(T))` against rest at the goal, with
    /// `w(T), z(T)` from the law integrated forward from the data by
    /// quadrature ([`law::certify`]'s `end_state`), not from the closed form.
    pub end_error: f64,
    /// Largest `| |r(t)| - rbar | / rbar` over 65 instants in `[0, T)`.
    pub control_norm_error: f64,
    /// The independent certificate of the solution's `T` and law
    /// (`end_state`, `lower_bound`, `upper_bound`, `turn`, each with its
    /// value and limit); empty, and failing, when the claim cannot be formed
    /// (a non-finite law).
    pub certificate: law::Certificate,
    /// Largest 1-D projection bound `max_d T1(d.w0, d.z0; rbar)` found (a lower bound on T).
    pub lower_bound: f64,
    /// Stop-then-go time, an upper bound on T.
    pub upper_bound: f64,
    /// The minimum time being checked.
    pub t_final: f64,
    /// Total turn of the control direction (radians), from the certificate;
    /// `pi` only for bang-bang.
    pub turn: f64,
    /// Whether the solution is the bang-bang (colinear) case.
    pub bang_bang: bool,
    /// Distance `|J + sqrt 2|` of the data's shape from the 1-D switching
    /// surface (infinite for the 1-D and rest cases).
    pub switching_distance: f64,
}

/// Which part of the contract a solution violates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Violation {
    /// The closed-form trajectory does not start at the initial state.
    #[error("trajectory does not start at the initial state")]
    Start,
    /// The closed-form trajectory is not the law's motion from the data.
    #[error("closed-form trajectory differs from the law integrated forward")]
    Trajectory,
    /// The law integrated forward does not end at rest at the goal.
    #[error("the law does not end at rest at the goal")]
    End,
    /// The control does not have norm `rbar`.
    #[error("control norm differs from rbar")]
    ControlNorm,
    /// `T` below the 1-D lower bound or above the stop-then-go bound
    /// beyond rounding.
    #[error("T outside its lower and upper bounds")]
    TimeBounds,
    /// The control turns by 180 degrees or more (data not colinear).
    #[error("control turns by 180 degrees or more")]
    Turn,
}

impl Verification {
    /// Checks the residuals against the contract of [`crate::tolerances`]
    /// and every check of the certificate; the first violation found.
    pub fn check(&self) -> Result<(), Violation> {
        use tolerances::*;
        if !(self.start_error <= STATE_RESIDUAL) {
            return Err(Violation::Start);
        }
        if !(self.mid_error <= STATE_RESIDUAL) {
            return Err(Violation::Trajectory);
        }
        if !(self.end_error <= STATE_RESIDUAL) {
            return Err(Violation::End);
        }
        if !(self.control_norm_error <= CONTROL_NORM) {
            return Err(Violation::ControlNorm);
        }
        let holds = |name: &str| self.certificate.get(name).is_some_and(|c| c.ok);
        if !(holds("lower_bound") && holds("upper_bound")) {
            return Err(Violation::TimeBounds);
        }
        if !holds("turn") {
            return Err(Violation::Turn);
        }
        Ok(())
    }
}

/// Recomputes every residual of the solution and certifies its `T` and law.
pub fn verify<const N: usize>(sol: &Solution<N>) -> Verification {
    let law = sol.law;
    let (tf, rbar) = (law.t_final, law.rbar);
    let bang_bang = matches!(sol.case, Case::BangBang(_));
    let switching_distance = if matches!(sol.case, Case::Planar { .. }) {
        // J = z conj(w) / |w|^(3/2) in the problem scaled to rbar = 1, in
        // units where the time scale is near 1 (projected after scaling:
        // |w0| itself may overflow).
        let scale = Scale::of(sol.w0.amax(), sol.z0.amax(), rbar);
        let rs = scale.bound(rbar);
        let ws = sol.plane.project(&sol.w0.map(|x| scale.position(x))) / rs;
        let zs = sol.plane.project(&sol.z0.map(|x| scale.velocity(x))) / rs;
        let k = ws.norm().powf(1.5);
        let j = (zs.x * ws.x + zs.y * ws.y, zs.y * ws.x - zs.x * ws.y);
        ((j.0 / k + std::f64::consts::SQRT_2).powi(2) + (j.1 / k).powi(2)).sqrt()
    } else {
        f64::INFINITY
    };
    let (a, b) = sol.law_coefficients();
    let claim = law::Claim {
        w0: sol.w0.as_slice(),
        z0: sol.z0.as_slice(),
        rbar,
        t_final: tf,
        a: a.as_slice(),
        b: b.as_slice(),
    };
    let certificate = law::certify(&claim).unwrap_or(law::Certificate {
        checks: Vec::new(),
        lower_bound: f64::NAN,
        upper_bound: f64::NAN,
    });
    let (lower_bound, upper_bound) = (certificate.lower_bound, certificate.upper_bound);
    let from = |name: &str| certificate.get(name).map_or(f64::INFINITY, |c| c.value);
    let (end_error, turn) = (from("end_state"), from("turn"));
    if tf == 0.0 {
        return Verification {
            start_error: sol.w0.norm() + sol.z0.norm(),
            mid_error: 0.0,
            end_error,
            control_norm_error: 0.0,
            certificate,
            lower_bound,
            upper_bound,
            t_final: 0.0,
            turn,
            bang_bang,
            switching_distance,
        };
    }
    // Positions over rbar T^2 and velocities over rbar T, each vector
    // divided before its norm; where rbar T or rbar T^2 is far from 1 the
    // powers of two of rbar and T are taken out exactly first.
    let (position, velocity) = relative_to_move(rbar, tf);
    let s0 = sol.state(0.0);
    let start_error =
        position(&(s0.position - sol.w0)).norm() + velocity(&(s0.velocity - sol.z0)).norm();
    let half = 0.5 * tf;
    let mid_error = match law::forward_state(&claim, half) {
        Some((fw, fz)) => {
            let s = sol.state(half);
            let dw = position(&s.position) - SVector::<f64, N>::from_column_slice(&fw);
            let dz = velocity(&s.velocity) - SVector::<f64, N>::from_column_slice(&fz);
            dw.norm() + dz.norm()
        }
        None => f64::INFINITY,
    };
    // A component below the normal range is a multiple of 2^-1074: for a
    // subnormal rbar that rounding, up to sqrt(n) 2^-1075 / rbar of |r|, is
    // the representation's, not the solver's, and is not counted.
    let floor = (N as f64).sqrt() * f64::from_bits(1) / 2.0 / rbar;
    let control_norm_error = (0..65)
        .map(|k| {
            let t = tf * k as f64 / 65.0;
            // Divided first: |r| near the top of the range would overflow.
            let off = ((sol.acceleration(t) / rbar).norm() - 1.0).abs();
            if rbar < f64::MIN_POSITIVE {
                (off - floor).max(0.0)
            } else {
                off
            }
        })
        .fold(0.0, f64::max);
    Verification {
        start_error,
        mid_error,
        end_error,
        control_norm_error,
        certificate,
        lower_bound,
        upper_bound,
        t_final: tf,
        turn,
        bang_bang,
        switching_distance,
    }
}

/// The maps `w -> w / (rbar T^2)` and `z -> z / (rbar T)` (`T > 0`): plain
/// divisions where both scales are well inside the normal range, else with
/// the powers of two of `rbar` and `T` taken out exactly first, so that
/// neither scale overflows or underflows.
#[allow(clippy::type_complexity)]
fn relative_to_move<const N: usize>(
    rbar: f64,
    tf: f64,
) -> (
    impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
    impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
) {
    let k = rbar * tf;
    let plain = well_inside(k) && well_inside(k * tf);
    let (b, e) = if plain {
        (0, 0)
    } else {
        (exponent(rbar), exponent(tf))
    };
    let (rs, ts) = (ldexp(rbar, -b), ldexp(tf, -e));
    (
        move |w: &SVector<f64, N>| w.map(|x| ldexp(x, -(b + 2 * e))) / (rs * ts) / ts,
        move |z: &SVector<f64, N>| z.map(|x| ldexp(x, -(b + e))) / (rs * ts),
    )
}
