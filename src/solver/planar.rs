//! The fast planar solver: two unknowns, Newton on a smooth parametrization.
//!
//! The data enter only through the shape invariant
//! `J = z conj(w) / |w|^(3/2)` (scaled problem, `rbar = 1`), a complex number
//! invariant under rotation and time scaling; the model value of the control
//! with final direction `e = 1` and costate slope `P` is
//! `J(P) = -A(P) conj(B(P)) / |B(P)|^(3/2)`.
//!
//! Unknowns: `L = log(1 + P) = xi + i y` with `y in (0, 2 pi)` written as
//! `y = 4 atan(exp(eta))`. In `(xi, eta)` every optimal control is a
//! finite point: the bang-bang controls (data colinear) are the line
//! `y = pi`, and the set that collapses onto the 1-D switching surface
//! `J = -sqrt 2` (constant control) is at infinity. The residual is
//! `R = log((J(P) + sqrt 2) / (J_data + sqrt 2))`, whose Jacobian stays
//! regular near the switching surface (polar coordinates about it) and near
//! `w = 0` or `z = 0` (where `J` has a pole or a zero).

use super::integrals::{FullMoments, Line, V2};
use super::start_fit::Fitted;
use super::table;
use crate::tolerances;
use nalgebra::Complex;
use std::f64::consts::SQRT_2;

type C64 = Complex<f64>;

/// Unknowns of the shape equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// `Re log(1 + P)`.
    pub xi: f64,
    /// `ln tan(y / 4)`, `y = Im log(1 + P)` (a logit-like map of `(0, 2 pi)` onto the line).
    pub eta: f64,
}

impl Shape {
    /// The costate slope `P` (normalized time, `e = 1` frame).
    #[inline]
    pub fn p(&self) -> V2 {
        self.geometry().p
    }

    /// `Im log(1 + P)` in `(0, 2 pi)`: `y = 4 atan(exp(eta))`.
    #[inline]
    pub fn y(&self) -> f64 {
        4.0 * self.eta.exp().atan()
    }

    /// The `eta` of a given `y` in `(0, 2 pi)`.
    #[inline]
    pub fn eta_of(y: f64) -> f64 {
        (0.25 * y).tan().ln()
    }

    /// The unknowns of a costate slope `P` with `Im P != 0` or `P > -1`
    /// (the inverse of [`Shape::p`]), for starts that come as `P`.
    pub fn of_p(p: V2) -> Shape {
        let f = C64::new(1.0 + p[0], p[1]);
        let y = f.im.atan2(f.re);
        let y = if y < 0.0 {
            y + 2.0 * std::f64::consts::PI
        } else {
            y
        };
        Shape {
            xi: 0.5 * f.norm_sqr().ln(),
            eta: Shape::eta_of(y),
        }
    }

    /// `P`, `f = 1 + P` and `dy/deta`, from one `exp` for each unknown and
    /// no trigonometry: with `t = tan(y/4) = exp(eta)`, `cos(y/2)` and
    /// `sin(y/2)` are rational in `t`.
    #[inline]
    fn geometry(&self) -> Geometry {
        let t = self.eta.exp();
        let (c2, s2) = if t <= 1.0 {
            let d = 1.0 / (1.0 + t * t);
            ((1.0 - t * t) * d, 2.0 * t * d)
        } else {
            // Same in 1/t, so that t -> inf (y -> 2 pi) keeps its precision.
            let u = 1.0 / t;
            let d = 1.0 / (1.0 + u * u);
            ((u * u - 1.0) * d, 2.0 * u * d)
        };
        let (c, s) = (c2 * c2 - s2 * s2, 2.0 * s2 * c2);
        // At eta = 0 exactly (y = pi) the rational form gives sin y = 0 and P
        // lands exactly on the bang-bang line, where the Jacobian is singular;
        // keep it one rounding off, as sin(pi) is in floating point.
        let s = if s == 0.0 && t.is_finite() && t > 0.0 {
            1.2246467991473532e-16
        } else {
            s
        };
        let r = self.xi.exp();
        // Everything downstream uses 1 + P sigma, so P needs absolute, not
        // relative, accuracy.
        let p = [r * c - 1.0, r * s];
        Geometry {
            p,
            f: C64::new(r * c, r * s),
            // dy/deta = 4 t / (1 + t^2) = 2 sin(y/2).
            dy_deta: 2.0 * s2,
        }
    }
}

struct Geometry {
    p: V2,
    f: C64,
    dy_deta: f64,
}

/// Shape invariant of the model and its derivatives in the unknowns.
pub(crate) struct Eval {
    /// `J(P) + sqrt 2`.
    pub g: C64,
    /// `dG/dxi`, `dG/deta`.
    pub dg: [C64; 2],
    /// The moments at this `P`.
    pub moments: FullMoments,
    /// `P` itself.
    pub p: V2,
    /// `dP/dxi`, `dP/deta` (as complex numbers).
    pub dp: [C64; 2],
}

#[inline]
fn cx(v: V2) -> C64 {
    C64::new(v[0], v[1])
}

/// `true` when the costate line `e + P sigma` passes close to the origin
/// ([`tolerances::NEAR_BANG_BANG`]).
#[inline]
pub(crate) fn near_bang_bang(p: V2) -> bool {
    p[1] * p[1] < tolerances::NEAR_BANG_BANG * (p[0] * p[0] + p[1] * p[1])
}

/// `G = J(P) + sqrt 2` with its derivatives in `P` (`dJ/dPx`, `dJ/dPy`) and
/// the moments, at one `P`.
#[inline(always)]
pub(crate) fn eval_p(p: V2) -> (C64, [C64; 2], FullMoments) {
    let m = Line::new(p).full();
    let a = cx(m.a);
    let b = cx(m.b);
    let nb2 = b.norm_sqr();
    let nb = nb2.sqrt();
    let k = 1.0 / (nb * nb.sqrt()); // |B|^(-3/2)
    let j = -a * b.conj() * k;
    // -1.5 / |B|^2 = -1.5 k^2 |B|
    let c = -1.5 * (k * k) * nb;
    let mut dj = [C64::new(0.0, 0.0); 2];
    for (col, djc) in dj.iter_mut().enumerate() {
        let da = C64::new(m.da[0][col], m.da[1][col]);
        let db = C64::new(m.db[0][col], m.db[1][col]);
        let bdb = b.re * db.re + b.im * db.im;
        *djc = -(da * b.conj() + a * db.conj()) * k + j * (c * bdb);
    }
    (j + SQRT_2, dj, m)
}

/// Evaluates `G = J(P) + sqrt 2` and its Jacobian in `(xi, eta)`.
pub(crate) fn eval(shape: Shape) -> Eval {
    let geo = shape.geometry();
    let (g, dj, m) = eval_p(geo.p);
    // dP/dxi = f, dP/dy = i f.
    let (f, dy_deta) = (geo.f, geo.dy_deta);
    let dxi = dj[0] * f.re + dj[1] * f.im;
    let dy = -dj[0] * f.im + dj[1] * f.re;
    Eval {
        g,
        dg: [dxi, dy * dy_deta],
        moments: m,
        p: geo.p,
        dp: [f, C64::new(-f.im, f.re) * dy_deta],
    }
}

/// Newton's last step is applied to first order (no re-evaluation) only
/// where `|G_data|` is above this: closer to the switching surface the
/// caller refines on the state equations anyway.
const LINEAR_STEP_MIN_GD: f64 = 1e-3;

/// ... and only for a step below this in the Newton unknowns (`xi` and
/// `eta`, or `log(1 + P)` for a step taken in `P`), so that the step's
/// second-order term stays below rounding.
const LINEAR_STEP_MAX: f64 = 1e-4;

/// Whether Newton's next step from residual `rn` at `P` may be taken to
/// first order: the residual after it is of the order `rn^2`, and `P` is
/// away from bang-bang (where the moments curve sharply) and `G_data` away
/// from zero. The step's own size is checked against [`LINEAR_STEP_MAX`].
#[inline]
fn linear_last_step(rn: f64, p: V2, gd_norm: f64) -> bool {
    rn < tolerances::NEWTON_FINAL_STEP && gd_norm > LINEAR_STEP_MIN_GD && !near_bang_bang(p)
}

/// `v + (dv/dP) dp`: a moment corrected to first order in a step of `P`.
#[inline]
fn first_order(v: V2, d: &super::integrals::M2, dp: C64) -> V2 {
    [
        v[0] + d[0][0] * dp.re + d[0][1] * dp.im,
        v[1] + d[1][0] * dp.re + d[1][1] * dp.im,
    ]
}

/// One Newton step in `P` itself from a start accurate to
/// [`tolerances::NEWTON_FINAL_STEP`] (the fitted starts), with `P`, `A`
/// and `B` corrected to first order instead of re-evaluated: the same step,
/// to first order, as [`newton`]'s last one in `(xi, eta)`, without the
/// exponentials that map those to `P`. `None` when the start is not close
/// enough for that (the caller runs [`newton`]).
#[inline(always)]
pub(crate) fn newton_from_p(g_d: C64, p: V2) -> Option<Converged> {
    let gd_norm = g_d.norm_sqr().sqrt();
    // Checked before the evaluation too, which is wasted where these fail.
    if !(gd_norm > LINEAR_STEP_MIN_GD) || near_bang_bang(p) {
        return None;
    }
    let inv_gd = 1.0 / g_d;
    let (g, dj, m) = eval_p(p);
    let r = g * inv_gd - 1.0;
    let rn = r.norm_sqr().sqrt();
    if !linear_last_step(rn, p, gd_norm) {
        return None;
    }
    let (sx, sy) = shape_step(dj[0] * inv_gd, dj[1] * inv_gd, r)?;
    let dp = C64::new(sx, sy);
    // The step in log(1 + P) = xi + i y: |dP| / |1 + P|.
    let f2 = (1.0 + p[0]) * (1.0 + p[0]) + p[1] * p[1];
    if !(dp.norm_sqr() < LINEAR_STEP_MAX * LINEAR_STEP_MAX * f2) {
        return None;
    }
    let p1 = [p[0] + sx, p[1] + sy];
    Some(Converged {
        shape: None,
        p: p1,
        a: first_order(m.a, &m.da, dp),
        b: first_order(m.b, &m.db, dp),
        residual: rn * rn,
        iterations: 1,
        converged: true,
    })
}

/// Result of the Newton iteration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Converged {
    /// The unknowns, where the iteration ran in them (`None` after
    /// [`newton_from_p`]; [`Converged::shape`] has them either way).
    shape: Option<Shape>,
    /// `P` at the solution.
    pub p: V2,
    /// `A(P)`.
    pub a: V2,
    /// `B(P)`.
    pub b: V2,
    pub residual: f64,
    pub iterations: usize,
    pub converged: bool,
}

impl Converged {
    /// The unknowns at the result.
    pub(crate) fn shape(&self) -> Shape {
        self.shape.unwrap_or_else(|| Shape::of_p(self.p))
    }
}

/// `J_data + sqrt 2` for the scaled planar data `w = (wx, 0)`, `wx > 0`,
/// `z = (z1, z2)`, computed without cancellation near the switching surface.
#[inline]
pub(crate) fn g_data(wx: f64, z: V2) -> C64 {
    // sw = sqrt(wx), s2w = sqrt(2 wx). wx is known before z: the
    // reciprocal root is formed meanwhile.
    let sw = wx.sqrt();
    let s2w = SQRT_2 * sw;
    let inv_sw = 1.0 / sw;
    let re = if z[0] < 0.0 {
        // z1 + sqrt(2 wx) = (z1^2 - 2 wx) / (z1 - sqrt(2 wx)), the
        // difference with one rounding where it cancels (Kahan's form).
        let num = crate::plane::diff_of_products(z[0], z[0], 2.0, wx);
        num / (z[0] - s2w)
    } else {
        z[0] + s2w
    };
    C64::new(re * inv_sw, z[1] * inv_sw)
}

/// Solves the shape equations `J(P) = J_data` by damped Newton from `start`.
pub(crate) fn newton(g_d: C64, start: Shape) -> Converged {
    newton_limited(g_d, start, Limits::SOLVE)
}

/// How far [`newton_limited`] may go.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Limits {
    /// Newton iterations.
    pub iterations: usize,
    /// Step halvings per iteration.
    pub backtracks: usize,
    /// Stop once the residual is below this.
    pub target: f64,
}

impl Limits {
    /// A solve: full accuracy.
    pub const SOLVE: Limits = Limits {
        iterations: tolerances::MAX_NEWTON_ITERATIONS,
        backtracks: 40,
        target: tolerances::SHAPE_RESIDUAL,
    };
}

/// [`newton`] with an explicit iteration limit.
pub(crate) fn newton_limited(g_d: C64, start: Shape, limits: Limits) -> Converged {
    let inv_gd = 1.0 / g_d;
    let gd_norm = g_d.norm_sqr().sqrt();
    // R = log(G / G_d), or G / G_d - 1 close to the root (same root, same
    // Newton steps to first order, no logarithm).
    let residual_of = |g: C64| -> (C64, bool) {
        let q = g * inv_gd;
        let lin = q - 1.0;
        if lin.norm_sqr() < 0.0625 {
            (lin, true)
        } else {
            (log_ratio(q), false)
        }
    };
    let norm = |r: C64| r.norm_sqr().sqrt();
    let mut shape = start;
    let mut ev = eval(shape);
    let (mut r, mut linear) = residual_of(ev.g);
    let mut rn = norm(r);
    let mut it = 0;
    while it < limits.iterations && rn > limits.target {
        it += 1;
        // dR = dG / G_d (linear form) or dG / G (logarithmic form).
        let scale = if linear { inv_gd } else { 1.0 / ev.g };
        let Some((sx, se)) = shape_step(ev.dg[0] * scale, ev.dg[1] * scale, r) else {
            break;
        };
        if linear_last_step(rn, ev.p, gd_norm) && sx.abs().max(se.abs()) < LINEAR_STEP_MAX {
            // Newton's error after this step is of the order rn^2: apply it
            // and correct P, A and B to first order instead of re-evaluating.
            let dp = ev.dp[0] * sx + ev.dp[1] * se;
            let m = &ev.moments;
            return Converged {
                shape: Some(Shape {
                    xi: shape.xi + sx,
                    eta: shape.eta + se,
                }),
                p: [ev.p[0] + dp.re, ev.p[1] + dp.im],
                a: first_order(m.a, &m.da, dp),
                b: first_order(m.b, &m.db, dp),
                residual: rn * rn,
                iterations: it,
                converged: true,
            };
        }
        let mut lambda = 1.0;
        let mut accepted = false;
        // At the rounding floor a step that does not help will not help when
        // halved either: give up after two tries instead of forty.
        let backtracks = if rn < tolerances::SHAPE_NOISE_FACTOR * noise(&ev, shape, gd_norm) {
            2
        } else {
            limits.backtracks
        };
        for _ in 0..backtracks {
            let trial = Shape {
                xi: shape.xi + lambda * sx,
                eta: shape.eta + lambda * se,
            };
            let ev_t = eval(trial);
            let (r_t, lin_t) = residual_of(ev_t.g);
            if norm(r_t) < rn {
                shape = trial;
                ev = ev_t;
                r = r_t;
                linear = lin_t;
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            break;
        }
        let previous = rn;
        rn = norm(r);
        // Quadratic convergence has ended once a full step gains less than a
        // factor 4 near the rounding floor: stop instead of chasing noise.
        if rn > 0.25 * previous && rn < tolerances::SHAPE_NOISE_FACTOR * noise(&ev, shape, gd_norm)
        {
            break;
        }
    }
    let floor = noise(&ev, shape, gd_norm);
    Converged {
        shape: Some(shape),
        p: ev.p,
        a: ev.moments.a,
        b: ev.moments.b,
        residual: rn,
        iterations: it,
        converged: rn <= limits.target.max(tolerances::SHAPE_NOISE_FACTOR * floor),
    }
}

/// Estimated rounding level of the residual at this evaluation: the moments
/// carry absolute errors of a few ulps, which `J = -A conj(B) / |B|^1.5`
/// amplifies by `1/|A|` and `1/|B|`, and `G = J + sqrt 2` by `1/|G|`
/// (taken at the data, `|G_data|`, which the converged model value equals).
/// The unknowns themselves are rounded too: near bang-bang `G` is steep in
/// them, and their last bit moves it by `|dG/dxi| eps |xi|` and likewise.
#[inline]
fn noise(ev: &Eval, shape: Shape, gd_norm: f64) -> f64 {
    let a = (ev.moments.a[0] * ev.moments.a[0] + ev.moments.a[1] * ev.moments.a[1]).sqrt();
    let b = (ev.moments.b[0] * ev.moments.b[0] + ev.moments.b[1] * ev.moments.b[1]).sqrt();
    let j = (ev.g - SQRT_2).norm_sqr().sqrt();
    let unknowns = ev.dg[0].norm_sqr().sqrt() * (1.0 + shape.xi.abs())
        + ev.dg[1].norm_sqr().sqrt() * (1.0 + shape.eta.abs());
    f64::EPSILON * (SQRT_2 + j * (1.0 / a + 1.5 / b) + unknowns) / gd_norm
}

/// One Newton step from `shape` (no line search), for building the table.
#[cfg(test)]
pub(crate) fn newton_step(g_d: C64, shape: Shape) -> Option<Shape> {
    let ev = eval(shape);
    let (sx, se) = shape_step(ev.dg[0] / ev.g, ev.dg[1] / ev.g, log_ratio(ev.g / g_d))?;
    (sx.is_finite() && se.is_finite()).then_some(Shape {
        xi: shape.xi + sx,
        eta: shape.eta + se,
    })
}

/// `log q` as `(ln|q|, arg q)`: the logarithmic shape residual for `q = G / G_d`.
#[inline]
fn log_ratio(q: C64) -> C64 {
    C64::new(0.5 * q.norm_sqr().ln(), q.im.atan2(q.re))
}

/// The Newton step `(d xi, d eta)` solving `c0 d xi + c1 d eta = -r` (complex
/// columns `c0`, `c1`: the residual's derivatives), or `None` when singular.
#[inline]
fn shape_step(c0: C64, c1: C64, r: C64) -> Option<(f64, f64)> {
    let det = c0.re * c1.im - c1.re * c0.im;
    if !(det.is_finite() && det != 0.0) {
        return None;
    }
    Some((
        -(c1.im * r.re - c1.re * r.im) / det,
        -(-c0.im * r.re + c0.re * r.im) / det,
    ))
}

/// Solves the shape equations from the fitted start where there is one
/// ([`super::start_fit`]), else from the table's.
#[inline(always)]
pub(crate) fn solve_shape(g_d: C64) -> Converged {
    solve_shape_with(g_d, true)
}

/// [`solve_shape`] from the table's start only (the fit's builder).
#[cfg(test)]
pub(crate) fn solve_shape_from_table(g_d: C64) -> Converged {
    solve_shape_with(g_d, false)
}

#[inline(always)]
fn solve_shape_with(g_d: C64, fitted: bool) -> Converged {
    let edge = table::edge_start(g_d);
    let mut start = match table::pole_start(g_d) {
        Some(pole) => pole,
        None => match fitted.then(|| super::start_fit::start(g_d)).flatten() {
            Some(Fitted::Slope(p)) => {
                if edge.is_none() {
                    if let Some(c) = newton_from_p(g_d, p) {
                        return c;
                    }
                }
                Shape::of_p(p)
            }
            Some(Fitted::Shape(shape)) => shape,
            None => table::start(g_d),
        },
    };
    if let Some(edge) = edge {
        // Near the switching surface both charts offer a start: take the one
        // with the smaller residual.
        let miss = |s: Shape| (eval(s).g / g_d - 1.0).norm_sqr();
        if miss(edge) < miss(start) {
            start = edge;
        }
    }
    let c = newton(g_d, start);
    if c.converged {
        return c;
    }
    // The failed attempts' best is what the caller refines on the state
    // equations: keep it whichever attempt it came from.
    let mut best = c;
    let mut keep = |k: Converged| {
        if k.residual < best.residual {
            best = k;
        }
    };
    let near = g_d.norm() < tolerances::NEAR_SWITCHING_SURFACE;
    if near {
        // Near the switching surface: Newton in (ln|G|, kappa) from the same
        // start, finished by the caller's refinement on the state equations.
        let k = newton_kappa(g_d, start);
        if k.residual < 1e-9 {
            return k;
        }
        keep(k);
    }
    // Fallback: continuation in |G| from a shape farther from the switching
    // surface (same direction about J = -sqrt 2), where the start is good.
    if !(g_d.norm() < 1.0) {
        // Far from the switching surface (the pole, w0 -> 0): the caller
        // refines on the state equations.
        return best;
    }
    let lift = (0.05 / g_d.norm()).clamp(1e4, 1e12).log10();
    let mut shape = table::start(g_d * 10f64.powf(lift));
    let steps = (lift * 4.0).ceil() as usize;
    for k in (0..=steps).rev() {
        let g = g_d * 10f64.powf(lift * k as f64 / steps.max(1) as f64);
        let last = newton(g, shape);
        shape = last.shape();
        if k == 0 {
            if last.converged {
                return last;
            }
            keep(last);
        }
    }
    if near {
        // Near the switching surface the direction of G about J = -sqrt 2 is
        // pi/2 to first order whatever the position along the collapsed set;
        // kappa = Re G / |G|^2 resolves that position. Newton in these
        // coordinates gets close enough for the refinement on the state.
        keep(newton_kappa(g_d, c.shape()));
    }
    best
}

/// Newton on `(ln|G| - ln|G_d|, kappa - kappa_d)`, `kappa = Re G / |G|^2`,
/// for data near the switching surface. Its result is not converged in the
/// shape sense (`kappa` carries the rounding of `Re G ~ |G|^2`); the caller
/// refines on the state equations.
fn newton_kappa(g_d: C64, start: Shape) -> Converged {
    let kd = g_d.re / g_d.norm_sqr();
    let ln_gd = 0.5 * g_d.norm_sqr().ln();
    let ks = 1.0 + kd.abs();
    let res = |g: C64| {
        [
            0.5 * g.norm_sqr().ln() - ln_gd,
            (g.re / g.norm_sqr() - kd) / ks,
        ]
    };
    let nrm = |r: [f64; 2]| r[0].hypot(r[1]);
    let mut shape = start;
    let mut ev = eval(shape);
    let mut r = res(ev.g);
    let mut it = 0;
    while it < tolerances::MAX_NEWTON_ITERATIONS && nrm(r) > 1e-13 {
        it += 1;
        let g = ev.g;
        let n2 = g.norm_sqr();
        let mut jac = [[0.0; 2]; 2];
        for (col, dg) in ev.dg.iter().enumerate() {
            jac[0][col] = (*dg / g).re;
            jac[1][col] = ((dg.re * n2 - g.re * 2.0 * (g.conj() * *dg).re) / (n2 * n2)) / ks;
        }
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        if !(det.is_finite() && det != 0.0) {
            break;
        }
        let sx = -(jac[1][1] * r[0] - jac[0][1] * r[1]) / det;
        let se = -(-jac[1][0] * r[0] + jac[0][0] * r[1]) / det;
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let trial = Shape {
                xi: shape.xi + lambda * sx,
                eta: shape.eta + lambda * se,
            };
            let ev_t = eval(trial);
            let r_t = res(ev_t.g);
            if nrm(r_t) < nrm(r) {
                (shape, ev, r, accepted) = (trial, ev_t, r_t, true);
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    // Report the residual in the usual (log) measure.
    let q = ev.g / g_d;
    Converged {
        shape: Some(shape),
        p: ev.p,
        a: ev.moments.a,
        b: ev.moments.b,
        residual: log_ratio(q).norm(),
        iterations: it,
        converged: false,
    }
}

/// Refinement on the state equations themselves, for data near the
/// switching surface, where the shape residual is limited by the cancellation
/// in `J + sqrt 2`. Unknowns `v = T R` (complex) and `P`; equations
/// `z + v A(P) = 0`, `w - |v| v B(P) = 0` (scaled problem), whose residuals
/// carry no cancellation. The Jacobian is nearly singular along the collapsed
/// set (moving `P` along it hardly changes the motion), so the steps are
/// minimum-norm least squares (SVD, singular values below 1e-16 of the
/// largest dropped) with a line search: the near-null direction is used only
/// as far as it lowers the residual. Returns `v`, `P`, `A`, `B` and the remaining error in
/// the measure of [`crate::verify::Verification::start_error`].
pub(crate) fn refine_on_state(
    w: V2,
    z: V2,
    v: C64,
    p: V2,
    max_iterations: usize,
) -> (C64, V2, V2, V2, f64) {
    use nalgebra::{Matrix4, Vector4};
    let (wc, zc) = (C64::new(w[0], w[1]), C64::new(z[0], z[1]));
    let scale = zc.norm().max(wc.norm());
    let residual = |v: C64, m: &FullMoments| -> Vector4<f64> {
        let f1 = zc + v * cx(m.a);
        let f2 = wc - v * v.norm() * cx(m.b);
        Vector4::new(f1.re, f1.im, f2.re, f2.im) / scale
    };
    let (mut v, mut p) = (v, p);
    let mut m = Line::new(p).full();
    let mut r = residual(v, &m);
    for _ in 0..max_iterations {
        let rn = r.norm();
        if rn < 2.0 * f64::EPSILON {
            break;
        }
        let (a, b) = (cx(m.a), cx(m.b));
        let nv = v.norm();
        let mut jac = Matrix4::<f64>::zeros();
        // d f1 / d v = A (complex product), d f1 / dP_j = v dA_j.
        // d f2 / d v = -(|v| dv + v (v . dv) / |v|) B, d f2 / dP_j = -|v| v dB_j.
        for (col, dv) in [C64::new(1.0, 0.0), C64::new(0.0, 1.0)]
            .into_iter()
            .enumerate()
        {
            let d1 = dv * a;
            let dvv = dv * nv + v * ((v.re * dv.re + v.im * dv.im) / nv);
            let d2 = -(dvv * b);
            jac.set_column(col, &(Vector4::new(d1.re, d1.im, d2.re, d2.im) / scale));
        }
        for j in 0..2 {
            let da = C64::new(m.da[0][j], m.da[1][j]);
            let db = C64::new(m.db[0][j], m.db[1][j]);
            let d1 = v * da;
            let d2 = -(v * nv * db);
            jac.set_column(2 + j, &(Vector4::new(d1.re, d1.im, d2.re, d2.im) / scale));
        }
        if !jac.iter().all(|x| x.is_finite()) {
            break;
        }
        // nalgebra's plain `svd` iterates without limit on some inputs: cap it.
        let Some(svd) = jac.try_svd(true, true, f64::EPSILON, 200) else {
            break;
        };
        let Ok(step) = svd.solve(&(-r), 1e-16 * svd.singular_values.max()) else {
            break;
        };
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..20 {
            let v_t = v + C64::new(step[0], step[1]) * lambda;
            let p_t = [p[0] + lambda * step[2], p[1] + lambda * step[3]];
            let m_t = Line::new(p_t).full();
            let r_t = residual(v_t, &m_t);
            if r_t.norm() < rn {
                (v, p, m, r) = (v_t, p_t, m_t, r_t);
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    // Report the error in the measure of the verification: |dw|/T^2 + |dz|/T.
    let t = v.norm();
    let (dz, dw) = (r[0].hypot(r[1]) * scale, r[2].hypot(r[3]) * scale);
    (v, p, m.a, m.b, dw / (t * t) + dz / t)
}
