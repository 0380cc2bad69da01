//! Open-loop-feedback re-planning (the closing proposal of Feng & Krogh):
//! at every sample, measure the double integrator's state, re-solve the
//! minimum-time problem from it, and hold that solution's first control for
//! one sample.
//!
//! Two refinements make the sampled loop arrive when the plan says:
//!
//! * **The control held** is the optimal control's mean over the first
//!   sample, `(z*(h) - z0) / h` from the closed-form solution: a
//!   zero-order-hold value of norm at most the bound (a mean of vectors of
//!   that norm) that lands the nominal plant on the planned velocity at the
//!   next sample.
//! * **Arrival on a sample.** A held control cannot stop between samples,
//!   and a plan that uses the full bound to its last instant leaves no slack
//!   to do so (re-solving as `T -> 0` chatters). So the loop commits to the
//!   arrival sample `N = ceil(T0 / h)` and re-solves each sample under the
//!   largest bound `r_k <= rbar` whose minimum time is exactly the time left
//!   to that sample, `(N - k) h` (secant iteration on `ln r`, two or three
//!   solves). The nominal plant then ends each plan on a sample boundary and
//!   arrives at `N h`, in `[T, T + h)`. When a disturbance makes `N` out of
//!   reach even at `rbar`, the loop commits to a later sample.
//!
//! After the committed sample, what is left (rounding, the disturbance's
//! last effect) is handed to the terminal law [`Terminal`], a disk-pole LQR
//! ([`super::lqr`]) whose capture region keeps the control within `rbar`
//! and whose Lyapunov function falls by `alpha^2` every sample.

use super::lqr::{DiskLqr, LqrError};
use crate::error::SolveError;
use crate::rng::SplitMix64;
use crate::tolerances;
use nalgebra::{DMatrix, Matrix2, SVector, Vector2};
use std::sync::OnceLock;
use std::time::Instant;

/// Why a re-planning run was rejected or stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReplanError {
    /// A field of the specification is out of its range.
    #[error("{field} = {value}: {expected}")]
    InvalidField {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The state has an unsupported dimension, or a vector does not match it.
    #[error("{field} has {got} components; expected {expected}")]
    Dimension {
        /// The field.
        field: &'static str,
        /// Its length.
        got: usize,
        /// The length it must have (1 to 3, or the state's).
        expected: String,
    },
    /// The run would take more than [`MAX_SAMPLES`] samples (`max_time`
    /// times the rate; `max_time` defaults to ten times the planned `T`).
    #[error("the run would simulate {samples:e} samples (T = {t_planned} s, up to {max_time} s at this rate); at most {max} are allowed: lower rate_hz or set max_time", max = MAX_SAMPLES)]
    TooLong {
        /// Samples the run would take.
        samples: f64,
        /// The planned minimum time (s).
        t_planned: f64,
        /// How long the run may last (s).
        max_time: f64,
    },
    /// The plant's state left the range of f64 (a disturbance of the order
    /// of 1e300).
    #[error("the plant's state overflowed at t = {t} s (the disturbance is too large for f64)")]
    Diverged {
        /// Time of the sample whose state overflowed.
        t: f64,
    },
    /// The minimum-time problem from the initial state cannot be solved.
    #[error("the plan from the initial state: {0}")]
    Plan(SolveError),
    /// The terminal law's design failed (a constant problem: a bug).
    #[error("the terminal law's design failed: {0}")]
    Terminal(LqrError),
    /// A re-solve failed at a measured state (the state left the range of
    /// f64 under the disturbance).
    #[error("re-solve at t = {t} s: {source}")]
    Resolve {
        /// Time of the sample.
        t: f64,
        /// The solver's error.
        source: SolveError,
    },
}

/// A disturbance acting on the plant's acceleration (in specification
/// files: `{"kind": "pulse", ..}` or `{"kind": "noise", ..}`).
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum Disturbance {
    /// A constant acceleration from `t` for `duration` seconds.
    Pulse {
        /// Start (s).
        t: f64,
        /// Duration (s).
        duration: f64,
        /// The added acceleration (one component per axis).
        acceleration: Vec<f64>,
    },
    /// White acceleration noise, constant over each sample: every component
    /// normal with standard deviation `sigma`, drawn from splitmix64 with
    /// `seed` (Box-Muller).
    Noise {
        /// Standard deviation of each component (m/s^2).
        sigma: f64,
        /// Seed of the generator.
        seed: u64,
    },
}

/// Arrival tolerances: arrived once `|w| <= position` and `|z| <= velocity`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Distance from the goal (m).
    pub position: f64,
    /// Speed (m/s).
    pub velocity: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            position: 1e-6,
            velocity: 1e-6,
        }
    }
}

/// A re-planning run: the plant, the controller's rate and bound, what
/// disturbs the plant.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanSpec {
    /// Initial position relative to the goal (1 to 3 components).
    pub w0: Vec<f64>,
    /// Initial velocity.
    pub z0: Vec<f64>,
    /// The acceleration bound of the plans and of every applied control.
    pub rbar: f64,
    /// Samples per second.
    pub rate_hz: f64,
    /// What disturbs the plant, if anything.
    pub disturbance: Option<Disturbance>,
    /// The plant's acceleration is `actuator_gain` times the control
    /// (`< 1`: an actuator weaker than modelled), in `(0, 10]`.
    pub actuator_gain: f64,
    /// When the run counts as arrived.
    pub tolerance: Tolerance,
    /// Give up after this long (s); `None`: ten times the planned `T` plus
    /// one hundred samples.
    pub max_time: Option<f64>,
}

/// Most samples a run simulates (ten million: 10^4 s at 1 kHz).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Median and 99th percentile of the re-solve times.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ResolveTimes {
    /// Median (ns).
    pub median: f64,
    /// 99th percentile (ns).
    pub p99: f64,
}

/// Distance and speed at the end of the run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FinalError {
    /// `|w|` (m).
    pub position: f64,
    /// `|z|` (m/s).
    pub velocity: f64,
}

/// How a run went.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReplanReport {
    /// Whether the state came within the tolerance.
    pub arrived: bool,
    /// Time of the first sample within the tolerance (s).
    pub t_arrival: Option<f64>,
    /// The minimum time from the initial state (s).
    #[serde(rename = "T_planned")]
    pub t_planned: f64,
    /// Distance and speed at the last sample.
    pub final_error: FinalError,
    /// Minimum-time re-solves made.
    pub resolves: usize,
    /// Their cost.
    pub ns_per_resolve: ResolveTimes,
    /// Largest norm of a commanded control (never above `rbar`).
    pub max_control_norm: f64,
    /// Samples under the finishing law ([`finishing_sequence`]).
    pub finishing_samples: usize,
    /// Re-solves that fell back to the state's colinear projection (the
    /// solver did not converge on data colinear to within about `1e-9` rad
    /// at the switching surface).
    pub colinear_fallbacks: usize,
    /// Samples under the terminal law.
    pub terminal_samples: usize,
    /// Time of the first sample under the terminal law (s).
    pub t_terminal: Option<f64>,
    /// Samples simulated.
    pub samples: usize,
}

/// The terminal law: a disk-pole LQR for the double integrator sampled at
/// the loop's rate, designed once in units of the sample (position in
/// `rbar h^2`, velocity in `rbar h`, control in `rbar`), where the sampled
/// system is `A = [[1, 1], [0, 1]]`, `B = [1/2, 1]'` whatever `h` and
/// `rbar`; weights `Q = I`, `R = 1`, disk `|z| < alpha` with
/// `alpha =` [`tolerances::TERMINAL_ALPHA`].
///
/// Capture region: `V = sum over axes of x_i' P x_i <= c` with
/// `c = 1 / (K P^-1 K')`, in the scaled units. Inside it `|K x| <= 1`, so
/// the control is within `rbar`; and since `P` solves the Riccati equation
/// of `(A / alpha, B / alpha)`, `(A - BK)' P (A - BK) = alpha^2 (P - Q -
/// K'RK) <= alpha^2 P`: `V` falls by at least `alpha^2` every sample, the
/// region is invariant and the state is within any tolerance after
/// [`Terminal::steps_to`] samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Terminal {
    /// Gain `[k_w, k_z]` in scaled units.
    pub k: [f64; 2],
    /// The Lyapunov matrix.
    pub p: Matrix2<f64>,
    /// Level of the capture region.
    pub capture: f64,
    /// Contraction of `V` per sample (`alpha^2`).
    pub contraction: f64,
}

static TERMINAL: OnceLock<Result<Terminal, LqrError>> = OnceLock::new();

impl Terminal {
    /// The terminal law (designed on first use).
    pub fn get() -> Result<&'static Terminal, LqrError> {
        TERMINAL
            .get_or_init(Terminal::design)
            .as_ref()
            .map_err(Clone::clone)
    }

    fn design() -> Result<Terminal, LqrError> {
        let alpha = tolerances::TERMINAL_ALPHA;
        let d = DiskLqr {
            a: DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]),
            b: DMatrix::from_row_slice(2, 1, &[0.5, 1.0]),
            q: DMatrix::identity(2, 2),
            r: DMatrix::identity(1, 1),
            alpha,
            beta: 0.0,
        }
        .design()?;
        let k = [d.k[(0, 0)], d.k[(0, 1)]];
        let p = Matrix2::new(d.p[(0, 0)], d.p[(0, 1)], d.p[(1, 0)], d.p[(1, 1)]);
        let kv = Vector2::new(k[0], k[1]);
        let p_inv = p.try_inverse().ok_or(LqrError::NotConverged {
            iterations: d.iterations,
            change: f64::NAN,
        })?;
        Ok(Terminal {
            k,
            p,
            capture: 1.0 / kv.dot(&(p_inv * kv)),
            contraction: alpha * alpha,
        })
    }

    /// `V` of a state in scaled units (`w`, `z` per axis).
    pub fn lyapunov<const N: usize>(&self, w: &SVector<f64, N>, z: &SVector<f64, N>) -> f64 {
        let p = &self.p;
        (0..N)
            .map(|i| {
                p[(0, 0)] * w[i] * w[i] + 2.0 * p[(0, 1)] * w[i] * z[i] + p[(1, 1)] * z[i] * z[i]
            })
            .sum()
    }

    /// The control in scaled units, `-(k_w w + k_z z)`.
    pub fn control<const N: usize>(
        &self,
        w: &SVector<f64, N>,
        z: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        -(w * self.k[0] + z * self.k[1])
    }

    /// Samples after which a state starting at `V = v0` is certainly within
    /// the tolerance (scaled units: position `tol_w`, velocity `tol_z`), from
    /// `V(k) <= alpha^(2k) V(0)` and `|w| <= sqrt(V (P^-1)_11)`,
    /// `|z| <= sqrt(V (P^-1)_22)`.
    pub fn steps_to(&self, v0: f64, tol_w: f64, tol_z: f64) -> usize {
        let Some(pi) = self.p.try_inverse() else {
            return usize::MAX;
        };
        let target = (tol_w * tol_w / pi[(0, 0)]).min(tol_z * tol_z / pi[(1, 1)]);
        if v0 <= target {
            return 0;
        }
        ((v0 / target).ln() / (1.0 / self.contraction).ln()).ceil() as usize
    }
}

/// [`crate::solve`], and where it reports `NotConverged` (data colinear to
/// within about `1e-9` rad on the switching surface) the solve of the
/// state's projection onto the line of `w`: its law differs from the exact
/// one by the tiny velocity across that line, which the next samples take
/// up. Counts those in `fallbacks`.
fn resolve<const N: usize>(
    w: &SVector<f64, N>,
    z: &SVector<f64, N>,
    rbar: f64,
    fallbacks: &mut usize,
) -> Result<crate::Solution<N>, SolveError> {
    match crate::solve(w, z, rbar) {
        Err(SolveError::NotConverged { .. }) if w.norm() > 0.0 => {
            *fallbacks += 1;
            let line = w.normalize();
            crate::solve(w, &(line * line.dot(z)), rbar)
        }
        other => other,
    }
}

/// The plan from `(w, z)` whose minimum time is `target` under the largest
/// bound `r <= rbar` that allows it; the plan at `rbar` when even `rbar`
/// needs longer. `T` decreases in `r` and `ln T` is nearly linear in `ln r`
/// (slope `-1/2` from rest, `-1` at `w = 0`), but not smooth: where a
/// smaller bound would put the state past its switching curve, `T` grows
/// like the square root of the excess. So the root is first bracketed by
/// secant steps on `(ln r, ln T)` from the previous sample's bound `guess`,
/// then refined by the Illinois method, and the plan returned is never
/// longer than `target` by more than [`tolerances::ALIGN_TIME`] unless
/// `rbar` itself is. Every solve's time is pushed to `times`.
fn plan_for<const N: usize>(
    w: &SVector<f64, N>,
    z: &SVector<f64, N>,
    rbar: f64,
    guess: f64,
    target: f64,
    times: &mut Vec<f64>,
    fallbacks: &mut usize,
) -> Result<crate::Solution<N>, SolveError> {
    let goal = target.ln();
    // f(x) = ln T(e^x) - ln target, decreasing in x.
    let mut at = |x: f64| -> Result<(f64, crate::Solution<N>), SolveError> {
        let start = Instant::now();
        let s = resolve(w, z, x.exp(), fallbacks);
        times.push(start.elapsed().as_nanos() as f64);
        let s = s?;
        Ok((s.t_final().ln() - goal, s))
    };
    let top = rbar.ln();
    let close = |f: f64| f.abs() <= tolerances::ALIGN_TIME;
    let (mut xa, (mut fa, mut sa)) = {
        let x = guess.min(rbar).ln();
        (x, at(x)?)
    };
    if close(fa) || sa.t_final() == 0.0 {
        return Ok(sa);
    }
    // Bracket: step along the secant (first slope -2) until f changes sign.
    let mut slope = -2.0;
    let (mut xb, mut fb, mut sb);
    let mut steps = 0;
    loop {
        steps += 1;
        let x = (xa - slope * fa).min(top);
        if x == xa {
            // At rbar and still slower than the target.
            return Ok(sa);
        }
        (xb, (fb, sb)) = (x, at(x)?);
        if close(fb) {
            return Ok(sb);
        }
        if (fa > 0.0) != (fb > 0.0) {
            break;
        }
        let secant = (xb - xa) / (fb - fa);
        // Keep going the same way, at least as far again.
        slope = if secant < 0.0 && secant.is_finite() {
            secant * 1.5
        } else {
            2.0 * slope
        };
        (xa, fa, sa) = (xb, fb, sb);
        if steps >= tolerances::ALIGN_ITERATIONS {
            return Ok(if fa <= 0.0 { sa } else { at(top)?.1 });
        }
    }
    // Illinois: regula falsi that halves the stale end's value.
    let (mut side, mut iterations) = (0i8, 0);
    while iterations < tolerances::ALIGN_ITERATIONS
        && (xb - xa).abs() > 4.0 * f64::EPSILON * xb.abs().max(1.0)
    {
        iterations += 1;
        let x = (xa * fb - xb * fa) / (fb - fa);
        let (fx, sx) = at(x)?;
        if close(fx) {
            return Ok(sx);
        }
        if (fx > 0.0) == (fb > 0.0) {
            (xb, fb, sb) = (x, fx, sx);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            (xa, fa, sa) = (x, fx, sx);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    // The end of the bracket that is no longer than the target.
    Ok(if fb <= 0.0 { sb } else { sa })
}

/// Samples before the committed arrival from which the loop tries to
/// finish on the sampled system itself ([`finishing_sequence`]): the
/// continuous plan's switches fall inside samples, where a held control
/// misses the plan's position by up to `rbar h^2 / 4`, so the last samples
/// are planned for the held controls they will be.
pub const FINISH_SAMPLES: usize = 32;

/// The finishing law: the `m` zero-order-hold controls of least peak norm
/// that bring the sampled double integrator exactly to rest at the goal at
/// the `m`-th sample, in units of the sample (position in `rbar h^2`,
/// velocity in `rbar h`, control in `rbar`), if that peak is at most 1 (to
/// [`tolerances::FINISH_PEAK`]; controls above 1 by that much are scaled
/// onto it).
///
/// In these units the sampled system is `w+ = w + z + u/2`, `z+ = z + u`
/// whatever `h` and `rbar`; arriving after `m` samples is, per axis,
/// `sum u_i = -z` and `sum (m - i - 1/2) u_i = -(w + m z)`. The least peak
/// is a small second-order cone program (Clarabel); its solution is then
/// projected exactly onto the arrival equations. The tail of a feasible
/// sequence is feasible for the tail problem, so a nominal finish stays
/// feasible to its end. For `m = 1` the single control that arrives, when
/// the state lies on the one-sample line (to
/// [`tolerances::FINISH_ONE_SAMPLE`]), as it does at the last sample of a
/// nominal finish.
pub fn finishing_sequence<const N: usize>(
    w: &SVector<f64, N>,
    z: &SVector<f64, N>,
    m: usize,
) -> Option<Vec<SVector<f64, N>>> {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SupportedConeT};
    if m == 0 || m > 64 {
        return None;
    }
    if m == 1 {
        // Minimise |z + u|^2 + |w + z + u/2|^2; it arrives only if both
        // vanish (to rounding).
        let u = -(z + (w + z) * 0.5) / 1.25;
        let miss = (z + u).norm() + (w + z + u * 0.5).norm();
        let scale = 1.0 + w.norm() + z.norm();
        return (miss <= tolerances::FINISH_ONE_SAMPLE * scale
            && u.norm() <= 1.0 + tolerances::FINISH_PEAK)
            .then(|| vec![onto_bound(u)]);
    }
    let mf = m as f64;
    let c = |i: usize| mf - i as f64 - 0.5;
    // Unknowns: u_i (N each), then the peak s. Rows of A x + slack = b.
    let n = m * N + 1;
    let (mut ri, mut ci, mut v, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for a in 0..N {
        // sum u_i = -z and sum c_i u_i = -(w + m z): the zero cone.
        for (row, rhs) in [(2 * a, -z[a]), (2 * a + 1, -(w[a] + mf * z[a]))] {
            for i in 0..m {
                ri.push(row);
                ci.push(i * N + a);
                v.push(if row % 2 == 0 { 1.0 } else { c(i) });
            }
            b.push(rhs);
        }
    }
    let mut cones = vec![SupportedConeT::ZeroConeT(2 * N)];
    for i in 0..m {
        // (s, u_i) in the second-order cone: slack = (s, u_i) = -A x.
        let row = b.len();
        ri.push(row);
        ci.push(n - 1);
        v.push(-1.0);
        b.push(0.0);
        for a in 0..N {
            ri.push(row + 1 + a);
            ci.push(i * N + a);
            v.push(-1.0);
            b.push(0.0);
        }
        cones.push(SupportedConeT::SecondOrderConeT(N + 1));
    }
    let amat = CscMatrix::new_from_triplets(b.len(), n, ri, ci, v);
    let p = CscMatrix::zeros((n, n));
    let mut q = vec![0.0; n];
    q[n - 1] = 1.0;
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &amat, &b, &cones, settings).ok()?;
    solver.solve();
    let x = &solver.solution.x;
    if !x.iter().all(|v| v.is_finite()) {
        return None;
    }
    // Project onto the arrival equations: per axis the minimum-norm
    // correction u += M'(MM')^-1 (b - M u), with
    // MM' = [[m, m^2/2], [m^2/2, m (4m^2 - 1)/12]].
    let (s0, s1, s2) = (mf, 0.5 * mf * mf, mf * (4.0 * mf * mf - 1.0) / 12.0);
    let det = s0 * s2 - s1 * s1;
    let mut u: Vec<SVector<f64, N>> = (0..m)
        .map(|i| SVector::from_fn(|a, _| x[i * N + a]))
        .collect();
    let r0 = -z - u.iter().fold(SVector::zeros(), |acc, ui| acc + ui);
    let r1 = -(w + z * mf) - (0..m).fold(SVector::<f64, N>::zeros(), |acc, i| acc + u[i] * c(i));
    let y1 = (r0 * s2 - r1 * s1) / det;
    let y2 = (r1 * s0 - r0 * s1) / det;
    for (i, ui) in u.iter_mut().enumerate() {
        *ui += y1 + y2 * c(i);
    }
    let peak = u.iter().map(|ui| ui.norm()).fold(0.0, f64::max);
    (peak <= 1.0 + tolerances::FINISH_PEAK).then(|| u.into_iter().map(onto_bound).collect())
}

/// `u` scaled onto the unit ball if it is (slightly) outside.
fn onto_bound<const N: usize>(u: SVector<f64, N>) -> SVector<f64, N> {
    let n = u.norm();
    if n > 1.0 {
        u / n
    } else {
        u
    }
}

/// The Euclidean norm without overflow (nalgebra's squares the entries):
/// the largest entry times the norm of the vector divided by it.
fn norm<const N: usize>(v: &SVector<f64, N>) -> f64 {
    let top = v.amax();
    if top > 0.0 && top.is_finite() {
        top * (v / top).norm()
    } else {
        top
    }
}

fn normal(g: &mut SplitMix64) -> f64 {
    // Box-Muller; u1 in (0, 1] so that ln is finite.
    let u1 = 1.0 - g.uniform(0.0, 1.0);
    let u2 = g.uniform(0.0, 1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

impl ReplanSpec {
    /// Checks every field's range and the vectors' lengths.
    pub fn validate(&self) -> Result<(), ReplanError> {
        let n = self.w0.len();
        if !(1..=crate::MAX_DYNAMIC_DIM).contains(&n) {
            return Err(ReplanError::Dimension {
                field: "w0",
                got: n,
                expected: format!("1 to {}", crate::MAX_DYNAMIC_DIM),
            });
        }
        let same = |field: &'static str, v: &[f64]| {
            if v.len() == n {
                Ok(())
            } else {
                Err(ReplanError::Dimension {
                    field,
                    got: v.len(),
                    expected: n.to_string(),
                })
            }
        };
        same("z0", &self.z0)?;
        let positive = |field: &'static str, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(ReplanError::InvalidField {
                    field,
                    value,
                    expected: "must be a positive finite number",
                })
            }
        };
        positive("rbar", self.rbar)?;
        positive("rate_hz", self.rate_hz)?;
        positive("tolerance.position", self.tolerance.position)?;
        positive("tolerance.velocity", self.tolerance.velocity)?;
        if let Some(t) = self.max_time {
            positive("max_time", t)?;
        }
        if !(self.actuator_gain > 0.0 && self.actuator_gain <= 10.0) {
            return Err(ReplanError::InvalidField {
                field: "actuator_gain",
                value: self.actuator_gain,
                expected: "must be in (0, 10]",
            });
        }
        for (field, v) in [("w0", &self.w0), ("z0", &self.z0)] {
            if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
                return Err(ReplanError::InvalidField {
                    field,
                    value,
                    expected: "components must be finite",
                });
            }
        }
        match &self.disturbance {
            None => {}
            Some(Disturbance::Pulse {
                t,
                duration,
                acceleration,
            }) => {
                if !(t.is_finite() && *t >= 0.0) {
                    return Err(ReplanError::InvalidField {
                        field: "disturbance.t",
                        value: *t,
                        expected: "must be a finite time >= 0",
                    });
                }
                positive("disturbance.duration", *duration)?;
                same("disturbance.acceleration", acceleration)?;
                if let Some(&value) = acceleration.iter().find(|x| !x.is_finite()) {
                    return Err(ReplanError::InvalidField {
                        field: "disturbance.acceleration",
                        value,
                        expected: "components must be finite",
                    });
                }
            }
            Some(Disturbance::Noise { sigma, .. }) if !(sigma.is_finite() && *sigma >= 0.0) => {
                return Err(ReplanError::InvalidField {
                    field: "disturbance.sigma",
                    value: *sigma,
                    expected: "must be a finite number >= 0",
                });
            }
            Some(Disturbance::Noise { .. }) => {}
        }
        Ok(())
    }
}

/// Runs the loop: validates the specification, then simulates the plant
/// exactly (piecewise-constant acceleration) sample by sample until it
/// arrives or `max_time` passes. Not arriving is `arrived: false`, not an
/// error.
///
/// ```
/// use tangent::servo::replan::{replan, ReplanSpec, Tolerance};
/// let report = replan(&ReplanSpec {
///     w0: vec![1.0, 0.5, 0.0],
///     z0: vec![0.0, 0.0, 0.3],
///     rbar: 2.0,
///     rate_hz: 1000.0,
///     disturbance: None,
///     actuator_gain: 1.0,
///     tolerance: Tolerance::default(),
///     max_time: None,
/// })
/// .unwrap();
/// assert!(report.arrived);
/// assert!((report.t_arrival.unwrap() - report.t_planned).abs() <= 1e-3);
/// assert!(report.max_control_norm <= 2.0);
/// ```
pub fn replan(spec: &ReplanSpec) -> Result<ReplanReport, ReplanError> {
    replan_observed(spec, |_| {})
}

/// Which law commanded a sample's control.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// The mean of a re-solved minimum-time plan over the sample.
    Replan,
    /// The finishing law: the last samples before the committed arrival.
    Finish,
    /// The terminal law inside its capture region.
    Terminal,
}

/// One sample of a run, as [`replan_observed`] reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample<'a> {
    /// Time of the sample (s).
    pub t: f64,
    /// Measured position relative to the goal.
    pub w: &'a [f64],
    /// Measured velocity.
    pub z: &'a [f64],
    /// The control commanded for the sample (before the actuator's gain).
    pub u: &'a [f64],
    /// The law that commanded it.
    pub mode: Mode,
    /// The sample the loop is committed to arrive at.
    pub arrive_at: usize,
}

/// [`replan`], calling `observe` with every sample's measured state and the
/// control commanded for it (for logging, plotting, or an independent
/// re-simulation).
pub fn replan_observed(
    spec: &ReplanSpec,
    observe: impl FnMut(Sample<'_>),
) -> Result<ReplanReport, ReplanError> {
    spec.validate()?;
    match spec.w0.len() {
        1 => run::<1>(spec, observe),
        2 => run::<2>(spec, observe),
        _ => run::<3>(spec, observe),
    }
}

fn run<const N: usize>(
    spec: &ReplanSpec,
    mut observe: impl FnMut(Sample<'_>),
) -> Result<ReplanReport, ReplanError> {
    let terminal = Terminal::get().map_err(ReplanError::Terminal)?;
    let v = |x: &[f64]| SVector::<f64, N>::from_column_slice(x);
    let (mut w, mut z) = (v(&spec.w0), v(&spec.z0));
    let rbar = spec.rbar;
    let h = 1.0 / spec.rate_hz;
    let t_planned = crate::solve(&w, &z, rbar)
        .map_err(ReplanError::Plan)?
        .t_final();
    let max_time = spec.max_time.unwrap_or(10.0 * t_planned + 100.0 * h);
    let samples = (max_time / h).ceil();
    if !(samples <= MAX_SAMPLES as f64) {
        return Err(ReplanError::TooLong {
            samples,
            t_planned,
            max_time,
        });
    }
    let max_samples = samples as usize;
    // The arrival sample committed to: the first at or after T, counting a
    // plan a rounding's width past a sample as ending on it.
    let commit = |k: usize, t: f64| k + (t / h - tolerances::ALIGN_SAMPLE).ceil().max(1.0) as usize;
    let mut arrive_at = commit(0, t_planned);
    // The bound of the last plan (the next sample's first guess).
    let mut bound = rbar;
    // Scaled units of the terminal law.
    let (unit_w, unit_z) = (rbar * h * h, rbar * h);
    let tol = spec.tolerance;
    let mut noise = match &spec.disturbance {
        Some(Disturbance::Noise { sigma, seed }) => Some((*sigma, SplitMix64::new(*seed))),
        _ => None,
    };
    let mut times = Vec::new();
    let mut max_control = 0.0f64;
    let (mut terminal_samples, mut t_terminal, mut finishing_samples) = (0, None, 0);
    let mut fallbacks = 0;
    // The finishing sequence in use: controls, the next one's index, and the
    // scaled state it expects.
    type Cached<const N: usize> = (
        Vec<SVector<f64, N>>,
        usize,
        SVector<f64, N>,
        SVector<f64, N>,
    );
    let mut cached: Option<Cached<N>> = None;
    let mut t_arrival = None;
    let mut k = 0usize;
    loop {
        let t = k as f64 * h;
        if norm(&w) <= tol.position && norm(&z) <= tol.velocity {
            t_arrival = Some(t);
            break;
        }
        if k >= max_samples {
            break;
        }
        let (ws, zs) = (w / unit_w, z / unit_z);
        let mut mode = Mode::Replan;
        // The finishing law, at the committed sample or the one after it:
        // the stored sequence while the plant is where it predicts, else a
        // new one.
        let mut finish = None;
        if let Some((seq, j, wp, zp)) = &cached {
            let scale = 1.0 + ws.norm() + zs.norm();
            let off = (ws - wp).norm() + (zs - zp).norm();
            if *j < seq.len()
                && k + seq.len() - j == arrive_at
                && off <= tolerances::FINISH_ONE_SAMPLE * scale
            {
                finish = Some((seq.len() - j, seq[*j]));
            }
        }
        // Within the finishing window the state is a few samples' motion
        // from rest (the guard keeps overflowed units out of the program).
        let near = norm(&ws) + norm(&zs) < 1e12;
        if finish.is_none() && near && k < arrive_at && arrive_at - k <= FINISH_SAMPLES {
            let m = arrive_at - k;
            cached = [m, m + 1]
                .into_iter()
                .find_map(|m| finishing_sequence(&ws, &zs, m))
                .map(|seq| (seq, 0, ws, zs));
            finish = cached.as_ref().map(|(seq, _, _, _)| (seq.len(), seq[0]));
        }
        if let (Some((_, c)), Some((_, j, wp, zp))) = (&finish, cached.as_mut()) {
            // The nominal state at the next sample.
            (*wp, *zp) = (ws + zs + c * 0.5, zs + c);
            *j += 1;
        } else {
            cached = None;
        }
        let u = if let Some((m, c)) = finish {
            arrive_at = k + m;
            mode = Mode::Finish;
            c * rbar
        } else if k >= arrive_at && terminal.lyapunov(&ws, &zs) <= terminal.capture {
            mode = Mode::Terminal;
            terminal.control(&ws, &zs) * rbar
        } else {
            if k >= arrive_at {
                // Past the committed sample and outside the capture region.
                let s = resolve(&w, &z, rbar, &mut fallbacks)
                    .map_err(|source| ReplanError::Resolve { t, source })?;
                arrive_at = commit(k, s.t_final());
            }
            let left = (arrive_at - k) as f64 * h;
            let sol = plan_for(&w, &z, rbar, bound, left, &mut times, &mut fallbacks)
                .map_err(|source| ReplanError::Resolve { t, source })?;
            bound = sol.rbar();
            if sol.t_final() > left + tolerances::ALIGN_SAMPLE * h {
                // The committed sample is out of reach at rbar: the next one
                // that is not.
                arrive_at = commit(k, sol.t_final());
            }
            // The optimal control's mean over the first sample.
            let end = sol.state(h.min(sol.t_final()));
            (end.velocity - sol.z0) / h
        };
        match mode {
            Mode::Terminal => {
                terminal_samples += 1;
                t_terminal.get_or_insert(t);
            }
            Mode::Finish => finishing_samples += 1,
            Mode::Replan => {}
        }
        // A mean of controls within the bound, or the terminal law inside
        // its region: within rbar up to rounding; clamp that rounding away.
        let norm = u.norm();
        let u = if norm > rbar {
            // Scaled a few ulps inside, so that the rounded norm is too.
            u * (rbar / norm * (1.0 - 4.0 * f64::EPSILON))
        } else {
            u
        };
        max_control = max_control.max(u.norm());
        observe(Sample {
            t,
            w: w.as_slice(),
            z: z.as_slice(),
            u: u.as_slice(),
            mode,
            arrive_at,
        });
        // The plant: the actuator's share of the control plus the
        // disturbance, piecewise constant within the sample.
        let applied = u * spec.actuator_gain;
        let mut pieces = [(h, applied), (0.0, applied), (0.0, applied)];
        match &spec.disturbance {
            Some(Disturbance::Pulse {
                t: t0,
                duration,
                acceleration,
            }) => {
                let (a, b) = ((t0 - t).clamp(0.0, h), (t0 + duration - t).clamp(0.0, h));
                let d = v(acceleration);
                pieces = [(a, applied), (b - a, applied + d), (h - b, applied)];
            }
            Some(Disturbance::Noise { .. }) => {
                if let Some((sigma, g)) = noise.as_mut() {
                    pieces[0].1 += SVector::<f64, N>::from_fn(|_, _| *sigma * normal(g));
                }
            }
            None => {}
        }
        for (dt, a) in pieces {
            if dt > 0.0 {
                w += z * dt + a * (0.5 * dt * dt);
                z += a * dt;
            }
        }
        k += 1;
        if !(w.iter().chain(z.iter()).all(|x| x.is_finite())) {
            return Err(ReplanError::Diverged { t: k as f64 * h });
        }
    }
    times.sort_by(f64::total_cmp);
    Ok(ReplanReport {
        arrived: t_arrival.is_some(),
        t_arrival,
        t_planned,
        final_error: FinalError {
            position: norm(&w),
            velocity: norm(&z),
        },
        resolves: times.len(),
        ns_per_resolve: ResolveTimes {
            median: quantile(&times, 0.5),
            p99: quantile(&times, 0.99),
        },
        max_control_norm: max_control,
        finishing_samples,
        colinear_fallbacks: fallbacks,
        terminal_samples,
        t_terminal,
        samples: k,
    })
}
