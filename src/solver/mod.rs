//! The minimum-time solver for `||a|| <= rbar` (Feng & Krogh), in n dimensions.
//!
//! [`solve`] reduces the data to the plane of `w0` and `z0` ([`crate::plane`]),
//! scales to `rbar = 1`, and dispatches on the span: rest, the 1-D bang-bang
//! case ([`one_d`]), or the planar case ([`planar`]: two unknowns, Newton from
//! a fitted or tabulated start). The result is a [`Solution`]: the minimum time, the
//! plane, the bilinear tangent law and a closed-form trajectory.
//!
//! [`paper`] holds the paper's own method (five equations, continuation),
//! kept as the reference path.

mod batch;
pub(crate) mod dd;
pub mod integrals;
pub mod one_d;
pub mod paper;
pub mod planar;
mod precise;
mod start_fit;
pub(crate) mod table;

use crate::error::{InputError, SolveError};
use crate::plane::{reduce, Plane, Span};
use crate::scale::{self, Scale};
use crate::tolerances;
pub use batch::{solve_batch, solve_batch_into, Problem, BATCH_TASK};
use integrals::Line;
use nalgebra::{Complex, SVector, Vector2};

/// The bilinear tangent law in plane coordinates:
/// `r(t) = rbar (e + p (T - t)) / |e + p (T - t)|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentLaw {
    /// Final control direction (unit vector, plane coordinates).
    pub e: Vector2<f64>,
    /// Costate slope (1/s, plane coordinates).
    pub p: Vector2<f64>,
    /// Minimum time `T` (s).
    pub t_final: f64,
    /// The acceleration bound.
    pub rbar: f64,
}

impl TangentLaw {
    /// The paper's constants `c1..c4` of eq. (11)-(12):
    /// `u(t) = (c1 t - c3, c2 t - c4) / |.|`, with the costate normalized by
    /// `H = 0`, so that `|(c3 - c1 T, c4 - c2 T)| = 1/rbar` (eq. (17)).
    /// `(c1, c2)` is the position costate `g` and `(c3, c4) = h(0)`.
    pub fn paper_constants(&self) -> [f64; 4] {
        let k = 1.0 / self.rbar;
        let h0 = (self.e + self.p * self.t_final) * k;
        [-self.p.x * k, -self.p.y * k, -h0.x, -h0.y]
    }

    /// Unit control direction at time `t` (plane coordinates); at a zero of
    /// the costate (the switch of a bang-bang law) the value after it.
    pub fn direction(&self, t: f64) -> Vector2<f64> {
        let v = self.e + self.p * (self.t_final - t);
        let n = v.norm();
        if n > 0.0 {
            v / n
        } else {
            self.e
        }
    }
}

/// Which case of the solution applies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Case {
    /// `w0 = z0 = 0`: `T = 0`.
    Rest,
    /// Colinear data: single-switch bang-bang along the line of the data.
    BangBang(one_d::BangBang),
    /// Independent data: the control turns by less than 180 degrees.
    Planar {
        /// Normalized costate slope `P = p T` in the frame where `e = (1, 0)`.
        p_normalized: [f64; 2],
        /// Newton iterations used.
        iterations: usize,
        /// Final shape residual.
        residual: f64,
    },
}

/// A solved minimum-time problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution<const N: usize> {
    /// Initial position relative to the goal.
    pub w0: SVector<f64, N>,
    /// Initial velocity.
    pub z0: SVector<f64, N>,
    /// The plane of the motion (`tau`, `Lambda = tau'`).
    pub plane: Plane<N>,
    /// The control law.
    pub law: TangentLaw,
    /// The case that produced it.
    pub case: Case,
    /// Rotation from the `e = (1, 0)` frame to plane coordinates.
    pub(crate) rot: Complex<f64>,
}

/// Position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const N: usize> {
    /// Time since the start (s).
    pub t: f64,
    /// Position relative to the goal.
    pub position: SVector<f64, N>,
    /// Velocity.
    pub velocity: SVector<f64, N>,
    /// Acceleration (the control, `|a| = rbar` for `0 <= t < T`).
    pub acceleration: SVector<f64, N>,
}

impl<const N: usize> Solution<N> {
    /// Minimum time `T` (s).
    #[inline]
    pub fn t_final(&self) -> f64 {
        self.law.t_final
    }

    /// The paper's constants `c1..c4` in the input's coordinates, for n = 2
    /// (eq. (12): `u(t) = (c1 t - c3, c2 t - c4) / |.|`); for other n, the
    /// position costate `g` and `h(0)` are [`Solution::costate`].
    pub fn costate_constants(&self) -> [f64; 4] {
        let (g, h0) = self.costate();
        [
            g[0],
            if N > 1 { g[1] } else { 0.0 },
            h0[0],
            if N > 1 { h0[1] } else { 0.0 },
        ]
    }

    /// The costate in the input's coordinates, normalized by `H = 0`: the
    /// position costate `g` (constant) and the velocity costate `h(0)`, with
    /// `h(t) = h(0) - g t` and `r = -rbar h / |h|`.
    pub fn costate(&self) -> (SVector<f64, N>, SVector<f64, N>) {
        let c = self.law.paper_constants();
        (
            self.plane.lift(&Vector2::new(c[0], c[1])),
            self.plane.lift(&Vector2::new(c[2], c[3])),
        )
    }

    /// The law in the input's coordinates, `r(t) = rbar (a + b t) / |a + b t|`:
    /// `(a, b)` with `a = Lambda (e + p T)` and `b = -Lambda p`, the form
    /// [`crate::verify::law::certify`] and `tangent verify` check.
    pub fn law_coefficients(&self) -> (SVector<f64, N>, SVector<f64, N>) {
        let l = &self.law;
        (
            self.plane.lift(&(l.e + l.p * l.t_final)),
            self.plane.lift(&(-l.p)),
        )
    }

    /// The acceleration bound the problem was solved for.
    #[inline]
    pub fn rbar(&self) -> f64 {
        self.law.rbar
    }

    /// Optimal acceleration at `t` (clamped to `[0, T]`), in R^n.
    pub fn acceleration(&self, t: f64) -> SVector<f64, N> {
        if self.law.t_final == 0.0 {
            return SVector::zeros();
        }
        let t = t.clamp(0.0, self.law.t_final);
        self.plane.lift(&(self.law.direction(t) * self.law.rbar))
    }

    /// The closed-form state at time `t` (clamped to `[0, T]`): position
    /// relative to the goal, velocity and acceleration. No integration: the
    /// state is the integral of the law from `t` to `T` backwards from rest
    /// at the goal, in closed form, so its rounding is relative to the
    /// move's scales `rbar T^2` and `rbar T`. It is finite wherever the
    /// position and velocity are representable, even where those scales or
    /// the plane coordinates (`|w0|`, `|z0|`) are not.
    pub fn state(&self, t: f64) -> State<N> {
        let tf = self.law.t_final;
        let t = t.clamp(0.0, tf);
        let rbar = self.law.rbar;
        // Where rbar and T are moderate, so are rbar T and rbar T^2, and the
        // state is evaluated as it is.
        let plain = scale::moderate(rbar, tf);
        if !(plain || tf == 0.0) {
            return self.state_rescaled(t);
        }
        let (w, z) = self.planar_state(tf - t, rbar, tf, 0);
        State {
            t,
            position: self.plane.lift(&w),
            velocity: self.plane.lift(&z),
            acceleration: self.acceleration(t),
        }
    }

    /// [`Solution::state`] evaluated with rbar and T in [1, 2) (exact
    /// powers of two, by which the state scales linearly) and scaled back
    /// after the lift, so that no intermediate overflows or underflows.
    #[cold]
    #[inline(never)]
    fn state_rescaled(&self, t: f64) -> State<N> {
        let (rbar, tf) = (self.law.rbar, self.law.t_final);
        let (b, e) = (scale::exponent(rbar), scale::exponent(tf));
        let (rs, ts) = (scale::ldexp(rbar, -b), scale::ldexp(tf, -e));
        let (w, z) = self.planar_state(scale::ldexp(tf - t, -e), rs, ts, e);
        let back = |v: SVector<f64, N>, n: i32| v.map(|x| scale::ldexp(x, n));
        State {
            t,
            position: back(self.plane.lift(&w), b + 2 * e),
            velocity: back(self.plane.lift(&z), b + e),
            acceleration: self.acceleration(t),
        }
    }

    /// Planar position and velocity with `s` seconds to go, for the bound
    /// `rbar` and the time `tf` given, and the bang-bang switch time
    /// divided by `2^e` (the solution's own with `e = 0`).
    fn planar_state(&self, s: f64, rbar: f64, tf: f64, e: i32) -> (Vector2<f64>, Vector2<f64>) {
        let (we, ze) = match self.case {
            Case::Rest => ([0.0; 2], [0.0; 2]),
            Case::BangBang(b) => {
                // In the e frame: u = +1 for the last s1 seconds, -1 before.
                let s1 = scale::ldexp(b.s1, -e);
                if s <= s1 {
                    ([0.5 * rbar * s * s, 0.0], [-rbar * s, 0.0])
                } else {
                    let d = s - s1;
                    (
                        [rbar * (s * s1 - 0.5 * s1 * s1 - 0.5 * d * d), 0.0],
                        [-rbar * (2.0 * s1 - s), 0.0],
                    )
                }
            }
            Case::Planar { p_normalized, .. } => {
                let sigma = s / tf;
                let m = Line::new(p_normalized).moments(sigma);
                let k = rbar * tf;
                (
                    [
                        k * (tf * (sigma * m.m0[0] - m.m1[0])),
                        k * (tf * (sigma * m.m0[1] - m.m1[1])),
                    ],
                    [-k * m.m0[0], -k * m.m0[1]],
                )
            }
        };
        let r = self.rot;
        let rotate =
            |v: [f64; 2]| Vector2::new(r.re * v[0] - r.im * v[1], r.im * v[0] + r.re * v[1]);
        (rotate(we), rotate(ze))
    }

    /// States sampled every `1/rate_hz` seconds from 0, with a last sample
    /// at `T` exactly when `T` is not on the grid. `None` if `rate_hz` is not
    /// a positive finite number or would give more than `1e12` samples.
    pub fn sample(&self, rate_hz: f64) -> Option<impl Iterator<Item = State<N>> + '_> {
        if !(rate_hz > 0.0 && rate_hz.is_finite()) {
            return None;
        }
        let tf = self.law.t_final;
        let n = (tf * rate_hz).floor();
        if !(n < 1e12) {
            return None;
        }
        let n = n as u64;
        let tail = (n as f64 / rate_hz < tf).then_some(tf);
        Some(
            (0..=n)
                .map(move |k| (k as f64 / rate_hz).min(tf))
                .chain(tail)
                .map(move |t| self.state(t)),
        )
    }
}

/// Touches the solver's start tables so that their pages are resident
/// before a time-critical first solve. Nothing is built: the tables are
/// compiled into the library, and solving without this call is as fast
/// apart from the page faults.
pub fn warm_up() {
    table::warm_up();
}

/// Validates the input of a solve.
fn check<const N: usize>(
    w0: &SVector<f64, N>,
    z0: &SVector<f64, N>,
    rbar: f64,
) -> Result<(), InputError> {
    if N == 0 {
        return Err(InputError::UnsupportedDimension(0));
    }
    if w0.iter().chain(z0.iter()).all(|x| x.is_finite()) && rbar > 0.0 && rbar.is_finite() {
        // The usual case in one pass; the error below names the value.
        return Ok(());
    }
    for (field, v) in [("w0", w0), ("z0", z0)] {
        if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(InputError::NonFinite {
                field,
                index,
                value,
            });
        }
    }
    if !(rbar > 0.0 && rbar.is_finite()) {
        return Err(InputError::InvalidBound(rbar));
    }
    Ok(())
}

/// Minimum-time solution from `(w0, z0)` to rest at the origin under
/// `||r|| <= rbar`. `w0` is the position relative to the goal.
///
/// On x86-64 CPUs with AVX2 and FMA this runs a build of the solver for
/// them ([`isa`]); elsewhere, [`solve_portable`]. The answers are the same.
///
/// ```
/// use nalgebra::Vector2;
/// let s = tangent::solve(&Vector2::new(15.0, 10.0), &Vector2::new(-1.0, 4.0), 1.0).unwrap();
/// assert!((s.t_final() - 12.641).abs() < 1e-3); // the paper's example
/// ```
pub fn solve<const N: usize>(
    w0: &SVector<f64, N>,
    z0: &SVector<f64, N>,
    rbar: f64,
) -> Result<Solution<N>, SolveError> {
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // SAFETY: the CPU has both features, checked just above.
        return unsafe { solve_avx2_fma(w0, z0, rbar) };
    }
    solve_portable(w0, z0, rbar)
}

/// Whether this CPU has AVX2 and FMA (std caches the detection: an
/// atomic load per feature).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

/// The instruction set [`solve`] runs on this CPU: `"avx2+fma"` where the
/// CPU has both (x86-64 only), else `"baseline"` (the target's default,
/// [`solve_portable`]). The answers are the same either way.
pub fn isa() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        return "avx2+fma";
    }
    "baseline"
}

/// [`solve`] compiled for AVX2 and FMA: the hot path is inlined into it
/// (`#[inline(always)]`), so its `mul_add`s are single instructions and
/// its vector code three-operand. Rust never contracts `a * b + c` and
/// every other operation is IEEE or the same libm call, so the results
/// are bit for bit those of [`solve_portable`] (`tests/random_families.rs`).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn solve_avx2_fma<const N: usize>(
    w0: &SVector<f64, N>,
    z0: &SVector<f64, N>,
    rbar: f64,
) -> Result<Solution<N>, SolveError> {
    solve_portable(w0, z0, rbar)
}

/// [`solve`] as compiled for the target's baseline instruction set (plain
/// x86-64: SSE2), whatever the CPU. [`solve`] runs an AVX2 and FMA build
/// of this same code where the CPU has them (5-10% faster on the bench's
/// data); the answers are the same bit for bit, so this is for checking
/// that, or for timing the baseline.
///
/// ```
/// use nalgebra::Vector3;
/// let (w, z) = (Vector3::new(1.0, 0.5, -0.2), Vector3::new(-0.3, 0.8, 0.4));
/// assert_eq!(tangent::solver::solve_portable(&w, &z, 2.0), tangent::solve(&w, &z, 2.0));
/// ```
#[inline(always)]
pub fn solve_portable<const N: usize>(
    w0: &SVector<f64, N>,
    z0: &SVector<f64, N>,
    rbar: f64,
) -> Result<Solution<N>, SolveError> {
    check(w0, z0, rbar)?;
    // Solved in units where rbar and the time scale are near 1 (exact
    // powers of two), so the whole f64 range solves alike.
    let (mw, mz) = (w0.amax(), z0.amax());
    let scale = Scale::of(mw, mz, rbar);
    let Scaled {
        plane,
        t_final,
        e,
        p,
        rot,
        mut case,
    } = solve_scaled(w0, z0, rbar, &scale, [mw, mz], true)?;
    let t = scale.time_back(t_final);
    let p = p.map(|x| scale.rate_back(x));
    if let Case::BangBang(b) = &mut case {
        b.t_final = scale.time_back(b.t_final);
        b.s1 = scale.time_back(b.s1);
    }
    let normal = t == 0.0 || (t.is_finite() && t >= f64::MIN_POSITIVE);
    if !(normal && p.iter().all(|x| x.is_finite())) {
        // T (or the law's rate) overflows or falls below the normal range,
        // or the scaled solve left a non-finite value.
        return Err(InputError::OutOfRange {
            field: if mw >= mz { "w0" } else { "z0" },
            magnitude: mw.max(mz),
        }
        .into());
    }
    // Built once, here: a copy of the whole solution between the scaled
    // solve and this one cost more than the rescaling itself.
    Ok(Solution {
        w0: *w0,
        z0: *z0,
        plane,
        law: TangentLaw {
            e,
            p,
            t_final: t,
            rbar,
        },
        case,
        rot,
    })
}

/// What [`solve_scaled`] finds, in scaled units.
struct Scaled<const N: usize> {
    plane: Plane<N>,
    t_final: f64,
    e: Vector2<f64>,
    p: Vector2<f64>,
    rot: Complex<f64>,
    case: Case,
}

/// The scaled planar data `(|w0|, (w0 . z0) / |w0|, z_perp)` over `rbar`,
/// the first two in double-double from the components (the reduction's
/// f64 rounding of them moves `T` by its condition next to the switching
/// surface), the perpendicular part `z_perp` as reduced (no cancellation).
fn precise_data<const N: usize>(
    w0: &SVector<f64, N>,
    z0: &SVector<f64, N>,
    rbar: f64,
    z_perp: f64,
) -> Option<precise::Data> {
    use dd::Dd;
    let (sq, dot) = (Dd::dot(w0.iter(), w0.iter()), Dd::dot(w0.iter(), z0.iter()));
    let norm = sq.sqrt();
    let r = Dd::from(rbar);
    let (wx, z1) = (norm / r, dot / norm / r);
    [wx, z1]
        .iter()
        .all(|x| x.hi.is_finite() && x.lo.is_finite())
        .then_some(precise::Data {
            wx,
            z: [z1, Dd::from(z_perp)],
        })
}

/// A start for the double-double finish of planar data next to colinear
/// (`|z_perp| <` [`tolerances::COLINEAR_START_BELOW`] `|z_along|`, scaled
/// units) from the 1-D law of its part along `w`, its side of the
/// switching curve formed from the components in double-double
/// ([`one_d::solve_colinear`] on the scaled `w0`, `z0`, as for colinear
/// data): `v = T1 u_final` and `Re P = -T1 / s1`, whose
/// line turns the control where the bang-bang law switches, and a second
/// choice of `Im P` beside the f64 solution's: `-z_perp / (u_final s1)`,
/// the perpendicular velocity spread over the switch's time-to-go. The f64
/// solution's is tried first: a few ulps from the curve only the estimate
/// converges, while at `1e-13` from it with `z_perp` near `1e-10 z_along`
/// the estimate leads a fifth of the time to a root that is not optimal
/// (`T` outside the bounds) and the f64 solution's does not.
///
/// Next to the 1-D switching curve the f64 solve misleads twice. Below
/// the curve the optimal turn is a sliver at the start of the move that
/// moves `T` by its length squared, so the state equations barely see it:
/// the f64 solve stops on a sliver some 1e5 times too long, `T` 5e-14 to
/// 7e-14 short. And within a few ulps of the curve, the f64 reduction
/// (`z_along^2/2 - w_x` from rounded components) can put the data on the
/// other side of the curve than the 3-D data given lie (checked in exact
/// rational arithmetic): the f64 solution then turns at the wrong end of
/// the move, `T` off by up to 3e-10, and neither its `P` nor its `Im P` is
/// a start from which the finish converges. The side taken here is that of
/// the components; a switch that falls within rounding of the
/// start (`s1` rounded above `T1`) is taken at the start. `None` for data
/// far from colinear, or a 1-D law without a switch.
fn colinear_start<const N: usize>(
    ws: &SVector<f64, N>,
    zs: &SVector<f64, N>,
    rbar: f64,
    [z1, zp]: [f64; 2],
) -> Option<(Complex<f64>, f64, f64)> {
    if !(zp.abs() < tolerances::COLINEAR_START_BELOW * z1.abs()) {
        return None;
    }
    let b = one_d::solve_colinear(ws.as_slice(), zs.as_slice(), rbar);
    let s1 = b.s1.min(b.t_final);
    let (p, im) = (-b.t_final / s1, -zp / (b.u_final * s1));
    (s1 > 0.0 && p.is_finite()).then(|| (Complex::new(b.t_final * b.u_final, 0.0), p, im))
}

/// Starts for the double-double finish of planar data within rounding of
/// the 1-D switching curve, from the solutions of planar data on the same
/// side of it. There the solution's shape is set by the velocity across,
/// `z_perp^2`, against the distance from the curve, `delta = z_along^2/2 -
/// w_x`, which the components give in double-double but the f64 data only
/// to an ulp of `w_x`: at `z_perp` near `sqrt|delta|` (1e-9 to 1e-8 of
/// `z_along`) the control's turn moves from a sliver at the end of the
/// move to a sliver before its start, and a start on the wrong side of
/// that move (the f64 data's, or the 1-D law's) converges to nothing.
/// The proxy is the f64 `w_x` nearest the components' `delta` on their
/// side of the curve, with `z_along` rounded and the velocity across
/// first scaled by `sqrt(delta_proxy / delta)` (so `z_perp^2 / delta`, the
/// shape, is the data's; the rotation and `Im P`, both proportional to
/// `z_perp` there, are scaled back), then as given. Each is solved in f64
/// and its own finish (without proxies). Nothing where the data lie on
/// the curve or are not next to colinear.
fn proxy_starts(
    data: precise::Data,
    [z1, zp]: [f64; 2],
) -> impl Iterator<Item = (Complex<f64>, integrals::V2)> {
    use dd::Dd;
    // 2 delta, in double-double.
    let twice_delta = |wx: Dd, z1: Dd| z1 * z1 - wx.scale(2.0);
    let delta = twice_delta(data.wx, data.z[0]);
    let near = zp.abs() < tolerances::COLINEAR_START_BELOW * z1.abs()
        && delta.hi != 0.0
        && delta.hi.is_finite();
    // The f64 w_x nearest the one at the components' delta, then stepped
    // an ulp onto their side of the curve if it rounded across (w_x > 0).
    let za = Dd::from(data.z[0].hi);
    let mut wx = (za * za - delta).scale(0.5).hi;
    if twice_delta(Dd::from(wx), za).hi * delta.hi <= 0.0 && wx > 0.0 {
        let bits = wx.to_bits();
        wx = f64::from_bits(if delta.hi < 0.0 { bits + 1 } else { bits - 1 });
    }
    let ratio = (twice_delta(Dd::from(wx), za).hi / delta.hi).sqrt();
    let usable = near && ratio > 0.0 && ratio.is_finite();
    let ratios = [ratio, 1.0].into_iter().take(if usable { 2 } else { 0 });
    ratios.filter_map(move |k| {
        let (w2, z2) = (Vector2::new(wx, 0.0), Vector2::new(za.hi, zp * k));
        let (mw, mz) = (w2.amax(), z2.amax());
        let scale = Scale::of(mw, mz, 1.0);
        let s = solve_scaled(&w2, &z2, 1.0, &scale, [mw, mz], false).ok()?;
        let Case::Planar { p_normalized, .. } = s.case else {
            return None;
        };
        let v = s.rot * scale.time_back(s.t_final);
        Some((
            Complex::new(v.re, v.im / k),
            [p_normalized[0], p_normalized[1] / k],
        ))
    })
}

/// [`solve`] in the units of `scale`, where `rbar` and the time scale are
/// near 1, given the data's largest components `[|w0|_max, |z0|_max]`
/// (which `scale` was formed from); `proxy` allows the double-double
/// finish to start from [`proxy_starts`] (not within one of them).
#[inline(always)]
fn solve_scaled<const N: usize>(
    w0: &SVector<f64, N>,
    z0: &SVector<f64, N>,
    rbar: f64,
    scale: &Scale,
    [mw, mz]: [f64; 2],
    proxy: bool,
) -> Result<Scaled<N>, SolveError> {
    let rbar_s = scale.bound(rbar);
    let inv_rbar = 1.0 / rbar_s;
    // The data's components in scaled units.
    let scaled = || (w0.map(|x| scale.position(x)), z0.map(|x| scale.velocity(x)));
    // Scaled planar data (rbar = 1). Usual data is reduced as given and
    // its planar coordinates scaled after: exact powers of two commute with
    // every operation that neither overflows nor underflows, which the
    // unscaled range guarantees, so this is the reduction of the scaled
    // data without the scaling on the chain before it.
    let usual = [mw, mz, rbar].iter().all(|&m| crate::plane::unscaled(m));
    let (red, kw, kz) = if usual {
        let red = reduce(w0, z0);
        (red, scale.position(inv_rbar), scale.velocity(inv_rbar))
    } else {
        let (ws, zs) = scaled();
        (reduce(&ws, &zs), inv_rbar, inv_rbar)
    };
    let rbar = rbar_s;
    let w = [red.w[0] * kw, 0.0];
    let z = [red.z[0] * kz, red.z[1] * kz];
    let one = Complex::new(1.0, 0.0);
    let (t_final, e, p, rot, case) = match red.span {
        Span::Point => (
            0.0,
            Vector2::new(1.0, 0.0),
            Vector2::zeros(),
            one,
            Case::Rest,
        ),
        Span::Line => {
            // From the data's components: the projection's rounding would
            // cancel in the radicand next to the switching curve.
            let (ws, zs) = scaled();
            let b = one_d::solve_colinear(ws.as_slice(), zs.as_slice(), rbar);
            let e = Vector2::new(b.u_final, 0.0);
            let p = if b.s1 < b.t_final {
                -e / b.s1
            } else {
                Vector2::zeros()
            };
            (
                b.t_final,
                e,
                p,
                Complex::new(b.u_final, 0.0),
                Case::BangBang(b),
            )
        }
        Span::Plane => {
            let g = planar::g_data(w[0], z);
            let mut c = planar::solve_shape(g);
            let zc = Complex::new(z[0], z[1]);
            let wc = Complex::new(w[0], 0.0);
            // Read T and the rotation from the better conditioned of the two
            // moments: |z| = T |A| and |w| = T^2 |B|. Also `rot / T`, which
            // maps `P` to the law's rate: from `A` it is `r / |z|^2`, so
            // the data's own reciprocals (formed while the shape is solved)
            // keep the divisions and square roots off the chain from `A`.
            let nrm = |c: Complex<f64>| c.norm_sqr().sqrt();
            let nz2 = zc.norm_sqr();
            let (nz, inv_nz2) = (nz2.sqrt(), 1.0 / nz2);
            let inv_nz = 1.0 / nz;
            let read = |a: Complex<f64>, b: Complex<f64>| {
                let (na2, nb2) = (a.norm_sqr(), b.norm_sqr());
                if na2 >= nb2 {
                    let r = -zc * a.conj();
                    let inv_na = 1.0 / na2.sqrt();
                    (nz * inv_na, r * (inv_na * inv_nz), r * inv_nz2)
                } else {
                    let r = wc * b.conj();
                    let t = (nrm(wc) / nb2.sqrt()).sqrt();
                    let rot = r / nrm(r);
                    (t, rot, rot / t)
                }
            };
            let (mut t_final, mut rot, mut rate) =
                read(Complex::new(c.a[0], c.a[1]), Complex::new(c.b[0], c.b[1]));
            // Near the switching surface the shape residual cancels, and near
            // bang-bang the shape is steep in the unknowns, so their rounding
            // leaves T off by up to 160 eps; anywhere the shape equations
            // failed, the state equations get a try too.
            let near_surface = g.norm_sqr()
                < tolerances::STATE_REFINEMENT_BELOW * tolerances::STATE_REFINEMENT_BELOW;
            let mut start = (rot * t_final, c.p);
            if (near_surface || !c.converged || planar::near_bang_bang(c.p)) && t_final.is_finite()
            {
                // More iterations when the shape equations did not converge.
                let iterations = if c.converged { 4 } else { 40 };
                let (v, p, a, b, r) = planar::refine_on_state(w, z, start.0, c.p, iterations);
                if r <= tolerances::STATE_REFINED {
                    (c.p, c.a, c.b, c.converged) = (p, a, b, true);
                    (t_final, rot) = (nrm(v), v / nrm(v));
                    rate = rot / t_final;
                }
                if v.re.is_finite() && v.im.is_finite() {
                    start = (v, p);
                }
            }
            if near_surface && start.0.norm_sqr().is_finite() {
                // T's condition there exceeds what f64 residuals resolve:
                // finish in double-double, on the reduced data formed from
                // the components (`precise`), from the f64 solution and,
                // next to colinear, from the 1-D law's.
                let (ws, zs) = scaled();
                if let Some(q) = precise_data(&ws, &zs, rbar, z[1]).and_then(|data| {
                    precise::polish(data, start.0, start.1)
                        .or_else(|| {
                            let (v, p, im) = colinear_start(&ws, &zs, rbar, z)?;
                            [start.1[1], im]
                                .into_iter()
                                .filter(|im| im.is_finite())
                                .find_map(|im| precise::polish(data, v, [p, im]))
                        })
                        .or_else(|| {
                            // Not within a proxy's own solve: it would recurse.
                            if !proxy {
                                return None;
                            }
                            proxy_starts(data, z).find_map(|(v, p)| precise::polish(data, v, p))
                        })
                }) {
                    if q.t.is_finite() && q.t > 0.0 {
                        (t_final, rot, c.p, c.converged) = (q.t, q.v / nrm(q.v), q.p, true);
                        rate = rot / t_final;
                    }
                }
            }
            if !c.converged {
                return Err(SolveError::NotConverged {
                    w,
                    z,
                    residual: c.residual,
                });
            }
            let pn = c.p;
            let e = Vector2::new(rot.re, rot.im);
            let pc = rate * Complex::new(pn[0], pn[1]);
            (
                t_final,
                e,
                Vector2::new(pc.re, pc.im),
                rot,
                Case::Planar {
                    p_normalized: pn,
                    iterations: c.iterations,
                    residual: c.residual,
                },
            )
        }
    };
    Ok(Scaled {
        plane: red.plane,
        t_final,
        e,
        p,
        rot,
        case,
    })
}
