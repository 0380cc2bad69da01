//! A certificate for any claimed solution, computed from the claim alone:
//! the data `(w0, z0, rbar)`, a time `T` and a control law
//! `r(t) = rbar (a + b t) / |a + b t|` in the data's coordinates. Nothing
//! here calls the solver or its closed-form moments; the bounds borrow only
//! its double-double arithmetic.
//!
//! What the checks prove, together:
//! * **`end_state`**: the law, integrated forward from the data by adaptive
//!   Gauss-Kronrod quadrature in compensated sums, ends at rest at the goal
//!   at `T`, to [`STATE_RESIDUAL`](crate::tolerances::STATE_RESIDUAL) in the
//!   measure `|w(T)| / (rbar T^2) + |z(T)| / (rbar T)`. So `T` is feasible,
//!   `T >= T*`.
//! * **The law's form is the optimality condition.** With the costates
//!   `h(t) = -k (a + b t)` and `g = k b`, the control `-rbar h/|h|` is the law,
//!   the Hamiltonian `1 + g.z - rbar |h|` is constant along the motion, and
//!   at `T` (where `z = 0`) it is `1 - k rbar |a + b T|`, zero for
//!   `k = 1 / (rbar |a + b T|) > 0`. So a law of this form that reaches the
//!   goal meets every condition of Pontryagin's principle (`H = 0`, eq. (17)
//!   included), which for this linear problem are sufficient: `T = T*`. No
//!   separate costate check is needed, and none is made.
//! * **`lower_bound`, `upper_bound`**: `T` lies between the largest 1-D
//!   projection bound and the stop-then-go bound, each computed here from
//!   the data's components in double-double (next to the switching curve
//!   they are Hoelder-1/2 in the data, so an f64 rounding of the data's
//!   projections moves them by `sqrt(eps)`), with a slack from rounding
//!   only: of those computations (16 double-double roundings of their
//!   condition, at most the square root of that of the data's size, plus
//!   one f64 rounding of the bound) and of the claimed `T` itself (the
//!   bound's again, plus
//!   [`CLAIMED_TIME_ROUNDING`](crate::tolerances::CLAIMED_TIME_ROUNDING)).
//!   Near the switching surface a law that nearly reaches the goal can
//!   belong to a `T` off by the square root of the end-state tolerance;
//!   these bounds pin `T` there.
//! * **`turn`**: for data that is not colinear (`z0` more than
//!   [`COLINEAR_ANGLE`] off the line of `w0`, and `w0` more than
//!   [`NEGLIGIBLE_OFFSET`](crate::tolerances::NEGLIGIBLE_OFFSET) of the
//!   move's length off the line of `z0`) the line `a + b t` must not
//!   pass through zero on `[0, T]` (the control turns by less than 180
//!   degrees, strictly); a bang-bang law is optimal only for colinear data.
//!
//! ```
//! use nalgebra::Vector3;
//! use tangent::verify::law::{certify, Claim};
//! let (w0, z0) = (Vector3::new(0.4, -0.2, 0.1), Vector3::new(0.0, 0.5, 0.0));
//! let sol = tangent::solve(&w0, &z0, 2.0)?;
//! let (a, b) = sol.law_coefficients();
//! let claim = Claim { w0: w0.as_slice(), z0: z0.as_slice(), rbar: 2.0, t_final: sol.t_final(), a: a.as_slice(), b: b.as_slice() };
//! assert!(certify(&claim)?.ok());
//! // One part in 1e8 too long: the law no longer ends at rest at the goal.
//! let late = Claim { t_final: sol.t_final() * (1.0 + 1e-8), ..claim };
//! assert!(!certify(&late)?.get("end_state").unwrap().ok);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::quadrature::integrate;
use crate::error::InputError;
use crate::scale::{lifted, Scale};
use crate::solver::dd::Dd;
use crate::solver::one_d;
use crate::tolerances;
use nalgebra::Vector2;
use thiserror::Error;

/// A claimed solution, in the data's coordinates (n = 1, 2 or 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Claim<'a> {
    /// Initial position relative to the goal.
    pub w0: &'a [f64],
    /// Initial velocity.
    pub z0: &'a [f64],
    /// The acceleration bound.
    pub rbar: f64,
    /// The claimed minimum time.
    pub t_final: f64,
    /// The law's direction at t = 0 (any scale).
    pub a: &'a [f64],
    /// Its rate.
    pub b: &'a [f64],
}

/// Why a claim cannot be checked.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ClaimError {
    /// The vectors do not all have the same length 1 to 3.
    #[error("w0, z0, a and b must have the same length, 1 to 3; got {0:?}")]
    Dimension([usize; 4]),
    /// A number is NaN or infinite, or `rbar` is not positive (the solver's
    /// own input errors).
    #[error(transparent)]
    Input(#[from] InputError),
    /// `T` is negative.
    #[error("T must be non-negative, got {0}")]
    InvalidTime(f64),
}

impl ClaimError {
    /// A short machine-readable name of the error kind.
    pub fn kind(&self) -> &'static str {
        match self {
            ClaimError::Dimension(_) => "dimension_mismatch",
            ClaimError::Input(InputError::NonFinite { .. }) => "non_finite",
            ClaimError::Input(InputError::InvalidBound(_)) => "invalid_bound",
            ClaimError::Input(_) => "invalid_input",
            ClaimError::InvalidTime(_) => "invalid_time",
        }
    }
}

/// One check of a certificate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check {
    /// Its name (`end_state`, `lower_bound`, `upper_bound`, `turn`).
    pub name: &'static str,
    /// The measured value.
    pub value: f64,
    /// The limit it must not exceed (`turn`: must stay below, strictly,
    /// for data that is not colinear).
    pub limit: f64,
    /// Whether it holds.
    pub ok: bool,
}

/// The checks of a claim.
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// Every check, in a fixed order.
    pub checks: Vec<Check>,
    /// The largest 1-D projection bound found (s), a lower bound on `T`.
    pub lower_bound: f64,
    /// The stop-then-go time (s), an upper bound on `T`.
    pub upper_bound: f64,
}

impl Certificate {
    /// `true` when every check holds.
    pub fn ok(&self) -> bool {
        self.checks.iter().all(|c| c.ok)
    }

    /// The check called `name`.
    pub fn get(&self, name: &str) -> Option<&Check> {
        self.checks.iter().find(|c| c.name == name)
    }
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

fn norm(x: &[f64]) -> f64 {
    let m = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * x.iter().map(|v| (v / m).powi(2)).sum::<f64>().sqrt()
}

/// Re-exported from [`crate::tolerances`].
pub use crate::tolerances::COLINEAR_ANGLE;

/// The data in plane coordinates of its own (Gram-Schmidt on `w0`, `z0`),
/// and whether the `turn` check applies to it (neither colinear nor a
/// negligible offset beside the velocity).
fn planar(w0: &[f64], z0: &[f64]) -> Planar {
    let nw = norm(w0);
    let nz = norm(z0);
    // w0 lifted by an exact power of two first: a subnormal w0 divided by
    // its own norm is no unit vector.
    let e1: Vec<f64> = if let Some((lifted, _)) = lifted(w0) {
        let n = norm(&lifted);
        lifted.iter().map(|v| v / n).collect()
    } else if nz > 0.0 {
        z0.iter().map(|v| v / nz).collect()
    } else {
        return Planar {
            w: Vector2::zeros(),
            z: Vector2::zeros(),
            is_planar: false,
            basis: [vec![0.0; w0.len()], vec![0.0; w0.len()]],
        };
    };
    let along = dot(z0, &e1);
    let across: Vec<f64> = z0.iter().zip(&e1).map(|(z, e)| z - along * e).collect();
    let nc = norm(&across);
    // Colinear for the turn check when the velocity across the line of w0
    // is within COLINEAR_ANGLE of the move's speed scale, |z0| +
    // sqrt(|w0|) (data already divided by rbar): closer than that, the
    // optimal law's closest approach to zero is at rounding level and its
    // turn is pi within rounding (this includes a tiny z0 across a large
    // w0, which is nearly at rest).
    let colinear = !(nc > COLINEAR_ANGLE * (nz + nw.sqrt()));
    let w = Vector2::new(dot(w0, &e1), 0.0);
    let z = Vector2::new(along, if colinear { 0.0 } else { nc });
    // The other way round: an offset across the line of z0 that is
    // negligible beside the move's length |w0| + |z0|^2 turns the law by pi
    // within rounding as well. The data is kept as it is for the bounds.
    let offset = nc * nw / nz.max(f64::MIN_POSITIVE);
    let negligible = !(offset > tolerances::NEGLIGIBLE_OFFSET * (nw + nz * nz));
    let e2 = if nc > 0.0 {
        across.iter().map(|v| v / nc).collect()
    } else {
        vec![0.0; w0.len()]
    };
    Planar {
        w,
        z,
        is_planar: !(colinear || negligible),
        basis: [e1, e2],
    }
}

/// The data in plane coordinates of its own.
struct Planar {
    /// `w0` in the plane: `(|w0|, 0)`.
    w: Vector2<f64>,
    /// `z0` in the plane (its part across `w0` zero when colinear).
    z: Vector2<f64>,
    /// Whether the `turn` check applies.
    is_planar: bool,
    /// The plane's basis in `R^n` (the second zero where `z0` has no part
    /// across `w0`).
    basis: [Vec<f64>; 2],
}

/// Absolute rounding error (s) of a time `v + 2 sqrt(q)` (scaled problem)
/// whose radicand `q` was computed in double-double from terms of size
/// `size`: [`BOUND_ROUNDING`](tolerances::BOUND_ROUNDING) of `size / sqrt(q)`, but at most
/// `2 sqrt(BOUND_ROUNDING size)` (where `q` is at rounding level, the time
/// is Hoelder-1/2 in the data), and one f64 rounding of the time itself.
fn sqrt_slack(v: f64, q: f64, size: f64) -> f64 {
    let e = tolerances::BOUND_ROUNDING;
    let linear = e * (v.abs() + size / q.max(f64::MIN_POSITIVE).sqrt());
    linear.min(e * v.abs() + 2.0 * (e * size).sqrt()) + f64::EPSILON * (v.abs() + 2.0 * q.sqrt())
}

/// The direction `phi` of the plane that maximises the 1-D time of the
/// projected data, and that time (rbar = `rbar`): a coarse scan of 256
/// directions, then a golden-section refinement. Any value is a valid
/// lower bound on `T`.
fn best_projection(w: Vector2<f64>, z: Vector2<f64>, rbar: f64) -> (f64, f64) {
    let t1 = |phi: f64| {
        let d = Vector2::new(phi.cos(), phi.sin());
        one_d::solve(d.dot(&w) / rbar, d.dot(&z) / rbar).t_final
    };
    let n = 256;
    let (mut best, mut arg) = (0.0, 0.0);
    for k in 0..n {
        let phi = std::f64::consts::TAU * k as f64 / n as f64;
        let v = t1(phi);
        if v > best {
            (best, arg) = (v, phi);
        }
    }
    let h = std::f64::consts::TAU / n as f64;
    let (mut a, mut b) = (arg - h, arg + h);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if t1(c) > t1(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let mid = 0.5 * (a + b);
    let at_mid = t1(mid);
    if at_mid > best {
        (mid, at_mid)
    } else {
        (arg, best)
    }
}

/// `x / rbar` for each component, in double-double.
fn over(x: &[f64], rbar: f64) -> Vec<Dd> {
    let r = Dd::from(rbar);
    x.iter().map(|&v| Dd::from(v) / r).collect()
}

fn dot_dd(x: &[Dd], y: &[Dd]) -> Dd {
    x.iter().zip(y).fold(Dd::ZERO, |s, (a, b)| s + *a * *b)
}

/// The largest 1-D projection bound (scaled problem) and its slack: for
/// every `d`, `T >= T1(d.w0, d.z0)` under the bound `|d| rbar`. The
/// direction is the best of the plane's found in f64 from the planar data;
/// the projection and the 1-D time are taken from the components in
/// double-double, since next to the switching curve the time is
/// Hoelder-1/2 in the projected data, so an f64 rounding of them (or of
/// the plane reduction) moves it by `sqrt(eps)`.
fn lower_bound(plane: &Planar, w0: &[f64], z0: &[f64], rbar: f64) -> (f64, f64) {
    let (phi, _) = best_projection(plane.w, plane.z, 1.0);
    let [e1, e2] = &plane.basis;
    let d: Vec<Dd> = e1
        .iter()
        .zip(e2)
        .map(|(a, b)| Dd::from(a * phi.cos()) + Dd::from(b * phi.sin()))
        .collect();
    let nd = dot_dd(&d, &d).sqrt();
    if !(nd.hi > 0.0) {
        // At rest at the goal (no plane): the bound is T >= 0.
        return (0.0, 0.0);
    }
    let (x, v) = (dot_dd(&d, &over(w0, rbar)), dot_dd(&d, &over(z0, rbar)));
    // Mirrored so that the radicand is v^2 / 2 + |d| x with
    // |d| x + v|v|/2 >= 0.
    let vabs = if v.hi < 0.0 { -v } else { v };
    let (x, v) = if (nd * x + (v * vabs).scale(0.5)).hi < 0.0 {
        (-x, -v)
    } else {
        (x, v)
    };
    let q = (v * v).scale(0.5) + nd * x;
    let q = if q.hi > 0.0 { q } else { Dd::ZERO };
    let t = (v + q.sqrt().scale(2.0)) / nd;
    let size = (v * v).hi / 2.0 + (nd * x).hi.abs();
    let slack = sqrt_slack(v.hi, q.hi, size) / nd.hi;
    (t.value(), slack)
}

/// The stop-then-go bound (scaled problem) and its slack, from the
/// components in double-double: brake to rest along `z0` (`|z0|/rbar`),
/// then move rest to rest to the goal (`2 sqrt(s/rbar)`, `s` the distance
/// left, which cancels next to the switching curve).
fn upper_bound(w0: &[f64], z0: &[f64], rbar: f64) -> (f64, f64) {
    let (w, z) = (over(w0, rbar), over(z0, rbar));
    let nz = dot_dd(&z, &z).sqrt();
    let stop: Vec<Dd> = w
        .iter()
        .zip(&z)
        .map(|(w, z)| *w + (*z * nz).scale(0.5))
        .collect();
    let s = dot_dd(&stop, &stop).sqrt();
    let size = dot_dd(&w, &w).sqrt().hi + nz.hi * nz.hi / 2.0;
    let t = nz + s.sqrt().scale(2.0);
    (t.value(), sqrt_slack(nz.hi, s.hi, size))
}

/// A claim in units where `rbar` and the time scale are near 1 (exact
/// powers of two, [`crate::scale`]): every check is invariant under that
/// rescaling, and nothing over- or underflows for any finite claim.
struct Scaled {
    scale: Scale,
    w0: Vec<f64>,
    z0: Vec<f64>,
    rbar: f64,
    t_final: f64,
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Scaled {
    fn of(claim: &Claim<'_>) -> Scaled {
        let amax = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let scale = Scale::of(amax(claim.w0), amax(claim.z0), claim.rbar);
        Scaled {
            scale,
            w0: claim.w0.iter().map(|&x| scale.position(x)).collect(),
            z0: claim.z0.iter().map(|&x| scale.velocity(x)).collect(),
            rbar: scale.bound(claim.rbar),
            t_final: scale.time(claim.t_final),
            a: claim.a.to_vec(),
            // r(t) = rbar (a + b t): with t = k t', the rate per scaled unit is b k.
            b: claim.b.iter().map(|&x| scale.time_back(x)).collect(),
        }
    }

    fn claim(&self) -> Claim<'_> {
        Claim {
            w0: &self.w0,
            z0: &self.z0,
            rbar: self.rbar,
            t_final: self.t_final,
            a: &self.a,
            b: &self.b,
        }
    }
}

/// Checks a claim; see the module documentation for what each check
/// proves.
pub fn certify(claim: &Claim<'_>) -> Result<Certificate, ClaimError> {
    let n = claim.w0.len();
    let lengths = [n, claim.z0.len(), claim.a.len(), claim.b.len()];
    if !(1..=3).contains(&n) || lengths.iter().any(|&l| l != n) {
        return Err(ClaimError::Dimension(lengths));
    }
    for (field, v) in [
        ("w0", claim.w0),
        ("z0", claim.z0),
        ("a", claim.a),
        ("b", claim.b),
    ] {
        if let Some(index) = v.iter().position(|x| !x.is_finite()) {
            return Err(InputError::NonFinite {
                field,
                index,
                value: v[index],
            }
            .into());
        }
    }
    if !(claim.rbar > 0.0 && claim.rbar.is_finite()) {
        return Err(InputError::InvalidBound(claim.rbar).into());
    }
    if !(claim.t_final >= 0.0 && claim.t_final.is_finite()) {
        return Err(ClaimError::InvalidTime(claim.t_final));
    }
    let scaled = Scaled::of(claim);
    let scale = scaled.scale;
    let claim = &scaled.claim();
    let (tf, rbar) = (claim.t_final, claim.rbar);
    let scaled = |v: &[f64]| -> Vec<f64> { v.iter().map(|x| x / rbar).collect() };
    let plane = planar(&scaled(claim.w0), &scaled(claim.z0));
    let is_planar = plane.is_planar;
    let mut checks = Vec::with_capacity(4);
    let end = end_state(claim);
    checks.push(Check {
        name: "end_state",
        value: end,
        limit: tolerances::STATE_RESIDUAL,
        ok: end <= tolerances::STATE_RESIDUAL,
    });
    let (lb, lb_slack) = lower_bound(&plane, claim.w0, claim.z0, rbar);
    let (ub, ub_slack) = upper_bound(claim.w0, claim.z0, rbar);
    let relative = |x: f64| if tf > 0.0 { x / tf } else { x };
    let own = tolerances::CLAIMED_TIME_ROUNDING;
    // Where T is close to a bound it is the same function of the data, so
    // its own rounding is as large as the bound's: the slack counts twice.
    let (value, limit) = (relative(lb - tf), 2.0 * relative(lb_slack) + own);
    checks.push(Check {
        name: "lower_bound",
        value,
        limit,
        ok: value <= limit,
    });
    let (value, limit) = (relative(tf - ub), 2.0 * relative(ub_slack) + own);
    checks.push(Check {
        name: "upper_bound",
        value,
        limit,
        ok: value <= limit,
    });
    let turn = turn(claim.a, claim.b, tf);
    checks.push(Check {
        name: "turn",
        value: turn,
        limit: std::f64::consts::PI,
        ok: if is_planar {
            turn < std::f64::consts::PI
        } else {
            turn <= std::f64::consts::PI
        },
    });
    Ok(Certificate {
        checks,
        lower_bound: scale.time_back(lb),
        upper_bound: scale.time_back(ub),
    })
}

/// Total turn of the direction of `a + b t` over `[0, T]`: pi when the line
/// passes through zero there.
fn turn(a: &[f64], b: &[f64], tf: f64) -> f64 {
    let bb = dot(b, b);
    let s = if bb > 0.0 {
        (-dot(a, b) / bb).clamp(0.0, tf)
    } else {
        0.0
    };
    let at = |t: f64| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + y * t).collect() };
    let (v0, v1, vs) = (at(0.0), at(tf), at(s));
    let scale = norm(a) + norm(b) * tf;
    if !(norm(&vs) > 4.0 * f64::EPSILON * scale) {
        return std::f64::consts::PI;
    }
    // Kahan's angle between unit vectors, accurate near 0 and near pi.
    let (n0, n1) = (norm(&v0), norm(&v1));
    if !(n0 > 0.0 && n1 > 0.0) {
        return std::f64::consts::PI;
    }
    let diff: Vec<f64> = v0.iter().zip(&v1).map(|(x, y)| x / n0 - y / n1).collect();
    let sum: Vec<f64> = v0.iter().zip(&v1).map(|(x, y)| x / n0 + y / n1).collect();
    2.0 * norm(&diff).atan2(norm(&sum))
}

/// The forward residual `|w(T)| / (rbar T^2) + |z(T)| / (rbar T)` of the law
/// from the data (exactly zero data for `T = 0`); infinite when the
/// quadrature does not converge.
fn end_state(claim: &Claim<'_>) -> f64 {
    if claim.t_final == 0.0 {
        let rest = claim.w0.iter().chain(claim.z0).all(|&v| v == 0.0);
        return if rest { 0.0 } else { f64::INFINITY };
    }
    match forward_state(claim, claim.t_final) {
        Some((w, z)) => norm(&w) + norm(&z),
        None => f64::INFINITY,
    }
}

/// The state at `t` in `[0, T]` (`T > 0`) of the claimed law integrated
/// forward from the data by adaptive Gauss-Kronrod quadrature in
/// compensated sums, in the dimensionless form `(w(t) / (rbar T^2), z(t) /
/// (rbar T))` (length n each); `None` when the quadrature does not
/// converge. Shares no code with the solver.
pub fn forward_state(claim: &Claim<'_>, t: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let scaled = Scaled::of(claim);
    let t = scaled.scale.time(t);
    let claim = &scaled.claim();
    let (tf, rbar, n) = (claim.t_final, claim.rbar, claim.w0.len());
    let (a, b) = (claim.a, claim.b);
    let (na, nb) = (norm(a), norm(b));
    // Dimensionless integrands u(s) / T and (t - s)/T u(s) / T, so that
    // z(t) / (rbar T) = z0 / (rbar T) + I1 and
    // w(t) / (rbar T^2) = w0 / (rbar T^2) + z0 t / (rbar T^2) + I2. The
    // direction of a + b s carries the rounding of that sum, eps (|a| +
    // |b| s) / |a + b s| (large where a large costate nearly cancels): the
    // claim's own precision, reported to the quadrature.
    let f = |s: f64| {
        let mut v = [0.0; 3];
        for i in 0..n {
            v[i] = a[i] + b[i] * s;
        }
        let m = norm(&v[..n]);
        let mut out = [0.0; 6];
        if !(m > 0.0) {
            return (out, 1.0 / tf);
        }
        for i in 0..n {
            let u = v[i] / m / tf;
            out[i] = u;
            out[3 + i] = ((t - s) / tf) * u;
        }
        (out, 2.0 * f64::EPSILON * (na + nb * s) / m / tf)
    };
    let bb = dot(b, b);
    let mut breaks = Vec::new();
    if bb > 0.0 {
        let s = -dot(a, b) / bb;
        if s > 0.0 && s < t {
            breaks.push(s);
        }
    }
    let q = integrate(f, 0.0, t, &breaks, 1e-15, 60);
    if !q.converged {
        return None;
    }
    let mut w = vec![0.0; n];
    let mut z = vec![0.0; n];
    for i in 0..n {
        let zs = claim.z0[i] / (rbar * tf);
        z[i] = zs + q.value[i];
        let mut w_t = super::quadrature::Sum::default();
        w_t.add(claim.w0[i] / (rbar * tf * tf));
        w_t.add(zs * (t / tf));
        w_t.add(q.value[3 + i]);
        w[i] = w_t.value();
    }
    Some((w, z))
}
