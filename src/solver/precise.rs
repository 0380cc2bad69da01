//! Planar solutions next to the switching surface, finished in
//! double-double.
//!
//! There `T` depends on `Re(J + sqrt 2)`, about `|J + sqrt 2|^2`, which is
//! below the rounding of `J` in f64: the f64 solver leaves `T` off by up to
//! 1e-8 relative on the 1-D switching curve a little off colinear (and by
//! 8e-11 at `|J + sqrt 2| = 1e-6`), with every f64 residual at rounding
//! level. Here the reduced data (from the components), the moments and
//! their derivatives (the closed forms of [`super::integrals`]) and Newton's
//! residual, Jacobian and step are all in double-double:
//!
//! * on the shape equation `J(P) = J_data` (`v = T R` eliminated), in the
//!   surface's coordinates `(ln|G|, Re G / |G|^2)`, `G = J + sqrt 2`, from
//!   the f64 `P` and from `-P`: next to colinear the solution can sit on
//!   either side of `|P| = infinity` (the control's turn a sliver at the end
//!   of the move, or none), and the f64 solve may land on the wrong one;
//! * then, where that leaves a state residual above rounding, on the four
//!   state equations `z + v A(P) = 0`, `w - |v| v B(P) = 0` in `(v, 1/P)`;
//! * then on the same equations in `(v P/|P|, 1/P)` with the moments in
//!   closed form in `1/P` ([`full_q`]), which passes `|P| = infinity`, and
//!   in `(v, P)` with a power series for the moments at `|P| < 1/4`
//!   ([`full_small`]), which passes `P = 0`, both by Newton steps judged by
//!   their corrections rather than the residual ([`newton_natural`]);
//! * where neither converges a little off colinear, by continuation in the
//!   perpendicular velocity from data where they do ([`continued`]), on the
//!   state equations with the moments in closed form in `1/P`
//!   ([`full_q`]).
//!
//! A result is taken only when it solves the state equations to far below
//! f64's resolution of them; otherwise the caller keeps its f64 solution.

use super::dd::Dd;
use super::integrals::V2;
use nalgebra::Complex;

/// A complex number in double-double.
#[derive(Debug, Clone, Copy)]
struct Cd {
    re: Dd,
    im: Dd,
}

impl Cd {
    fn mul(self, o: Cd) -> Cd {
        Cd {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }

    fn norm(self) -> Dd {
        (self.re * self.re + self.im * self.im).sqrt()
    }

    /// `self / |self|`.
    fn unit(self) -> Cd {
        let n = self.norm();
        Cd {
            re: self.re / n,
            im: self.im / n,
        }
    }

    fn value(self) -> Complex<f64> {
        Complex::new(self.re.value(), self.im.value())
    }
}

impl From<Complex<f64>> for Cd {
    fn from(c: Complex<f64>) -> Cd {
        Cd {
            re: Dd::from(c.re),
            im: Dd::from(c.im),
        }
    }
}

/// `(v, P)` in the coordinates `(v P/|P|, 1/P)` of [`full_q`].
fn to_q(v: Cd, p: [Dd; 2]) -> (Cd, [Dd; 2]) {
    (v.mul(Cd { re: p[0], im: p[1] }.unit()), inverse(p))
}

/// The solution at `(v', q)`, the coordinates of [`full_q`]: `v = v' Q/|Q|`,
/// `P = 1/Q`.
fn finish_q((v, q): (Cd, [Dd; 2])) -> Polished {
    finish(v.mul(Cd { re: q[0], im: q[1] }.unit()), inverse(q))
}

/// Below this `|P|` the moments are not evaluated here (the f64 closed
/// forms divide by powers of `|P|`; [`Line`](super::integrals::Line) uses quadrature there).
const SMALL_P: f64 = 0.25;

/// `A`, `B` and their derivatives in double-double.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Full {
    /// `A = Int_0^1 u`.
    pub a: [Dd; 2],
    /// `B = Int_0^1 (1 - s) u`.
    pub b: [Dd; 2],
    /// `dA/dP` (`[i][j] = d A_i / d P_j`).
    pub da: [[Dd; 2]; 2],
    /// `dB/dP`.
    pub db: [[Dd; 2]; 2],
}

/// `A`, `B`, `u = (1 + P s) / |1 + P s|`, and their derivatives in `P`, in
/// double-double from the closed forms of [`super::integrals::Line::full`] (the same
/// coordinates along and across the costate line, the same
/// cancellation-free arrangements), for `|P| >= 1/4` and a line not
/// through the origin; `None` otherwise.
pub(crate) fn full(p: [Dd; 2]) -> Option<Full> {
    let one = Dd::ONE;
    let a = (p[0] * p[0] + p[1] * p[1]).sqrt();
    if !(a.hi >= SMALL_P && a.hi.is_finite()) {
        return None;
    }
    let (x0, d) = (p[0] / a, p[1] / a);
    let d2 = d * d;
    if !(d2.hi > 1e-290) {
        return None;
    }
    let x1 = x0 + a;
    let w1 = (d2 + x1 * x1).sqrt();
    let delta = if x0.hi * x1.hi > 0.0 {
        // asinh(t), t = a (x0 + x1) / (x1 + x0 W1) >= 0: no cancellation.
        let t = a * (x0 + x1) / (x1 + x0 * w1);
        (t + (t * t + one).sqrt()).ln()
    } else {
        ((x1 + w1) * (one - x0) / d2).ln()
    };
    let (d_delta, dd_delta) = (d * delta, d2 * delta);
    let inv_a = one / a;
    let inv_a2 = inv_a * inv_a;
    let inv_a3 = inv_a2 * inv_a;
    // W1 - 1 without cancellation.
    let w_m1 = a * (x1 + x0) / (w1 + one);
    let m0 = [d_delta * inv_a, w_m1 * inv_a];
    let m1 = [
        d * (w_m1 - x0 * delta) * inv_a2,
        ((x1 * w1 - x0 - dd_delta).scale(0.5) - x0 * w_m1) * inv_a2,
    ];
    let inv_w1 = one / w1;
    let f1 = one - inv_w1;
    let xw = x1 * inv_w1 - x0;
    let d2f1 = d2 * f1;
    let f2 = delta - xw;
    let d2f2 = dd_delta - d2 * xw;
    let f3 = w1 + d2 * inv_w1 - one - d2;
    let f4 = (x1 * w1 - x0).scale(0.5) - dd_delta.scale(1.5) + d2 * xw;
    let tt_a = if x0.hi * x1.hi < 0.0 {
        one / (w1 * ((one + x1 * x1) / (w1 - x0 * x1) + one))
    } else {
        d2 / (w1 * (w1 + d2 + x0 * x1))
    };
    let nt_a = -(d_delta - d * a * inv_w1) * inv_a2;
    let nn_a = (w1 + (one + a * x0) * inv_w1 - Dd::from(2.0) - x0 * delta) * inv_a2;
    let x0_2 = x0.scale(2.0);
    let x0x0 = x0 * x0;
    let tt_c = (d2f2 - x0_2 * d2f1 + x0x0 * xw) * inv_a3;
    let nt_c = -(d * (f3 - x0_2 * f2 + x0x0 * f1) * inv_a3);
    let nn_c = (f4 - x0_2 * f3 + x0x0 * f2) * inv_a3;
    // From the line's (normal, tangent) frame to e = (1, 0): v -> R v and
    // m -> R m R^T, R = [[d, x0], [-x0, d]].
    let r = [[d, x0], [-x0, d]];
    let frame = |v: [Dd; 2]| {
        [
            r[0][0] * v[0] + r[0][1] * v[1],
            r[1][0] * v[0] + r[1][1] * v[1],
        ]
    };
    let frame_m = |m: [[Dd; 2]; 2]| {
        let mut out = [[Dd::ZERO; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                for k in 0..2 {
                    for l in 0..2 {
                        out[i][j] = out[i][j] + r[i][k] * m[k][l] * r[j][l];
                    }
                }
            }
        }
        out
    };
    let (m0, m1) = (frame(m0), frame(m1));
    let da = frame_m([[nn_a, nt_a], [nt_a, tt_a]]);
    let dc = frame_m([[nn_c, nt_c], [nt_c, tt_c]]);
    let sub = |x: [[Dd; 2]; 2], y: [[Dd; 2]; 2]| {
        [
            [x[0][0] - y[0][0], x[0][1] - y[0][1]],
            [x[1][0] - y[1][0], x[1][1] - y[1][1]],
        ]
    };
    Some(Full {
        a: m0,
        b: [m0[0] - m1[0], m0[1] - m1[1]],
        da,
        db: sub(da, dc),
    })
}

/// `asinh t` in double-double, to about 1e-32 absolute (what the moments
/// of [`full_q`] need: it enters them multiplied by `Im Q`).
fn asinh(t: Dd) -> Dd {
    if t.hi < 0.0 {
        return -asinh(-t);
    }
    if t.hi > 1e30 {
        // asinh t = ln(2 t) + 1/(4 t^2) - ...
        return t.scale(2.0).ln();
    }
    (t + (t * t + Dd::ONE).sqrt()).ln()
}

/// `A'`, `B'` of the control `u = (Q + s)/|Q + s|` and their derivatives in
/// `Q = a + i b` (`[i][j] = d A'_i / d Q_j`), in double-double from the
/// closed forms (`rho = |Q + s|`, `L = asinh((a + s)/|b|)`, each bracket
/// taken from `s = 0` to `1`): `A' = [rho] + i b [L]`,
/// `Int s u = [((a + s) rho - b^2 L)/2 - a rho] + i b [rho - a L]`,
/// `B' = A' - Int s u`. Smooth through `Q = 0` (`|P| = infinity`) off the
/// real axis; `None` on it (`b = 0`) or for non-finite `Q`. With
/// `P = 1/Q`, `A(P) = (P/|P|) A'(Q)` and `B(P) = (P/|P|) B'(Q)`.
fn full_q(q: [Dd; 2]) -> Option<Full> {
    let (a, b) = (q[0], q[1]);
    if b.hi == 0.0 || !(a.hi.is_finite() && b.hi.is_finite()) {
        return None;
    }
    let beta = if b.hi < 0.0 { -b } else { b };
    let b2 = b * b;
    let mut out = Full {
        a: [Dd::ZERO; 2],
        b: [Dd::ZERO; 2],
        da: [[Dd::ZERO; 2]; 2],
        db: [[Dd::ZERO; 2]; 2],
    };
    for (s, sign) in [(0.0, -1.0), (1.0, 1.0)] {
        let y = a + Dd::from(s);
        let rho = (y * y + b2).sqrt();
        let l = asinh(y / beta);
        let inv_rho = Dd::ONE / rho;
        let y_rho = y * inv_rho;
        // A' and Int s u at this end, and their derivatives in (a, b).
        let ar = rho;
        let ai = b * l;
        let sr = (y * rho - b2 * l).scale(0.5) - a * rho;
        let si = b * (rho - a * l);
        let dar = [y_rho, b * inv_rho];
        let dai = [b * inv_rho, l - y_rho];
        let s_rho = inv_rho.scale(s);
        let dsr = [-(b2 + a * y) * inv_rho, b * (s_rho - l)];
        let dsi = [b * (s_rho - l), rho - a * l + (b2 + a * y) * inv_rho];
        let acc = |x: &mut Dd, v: Dd| *x = *x + v.scale(sign);
        acc(&mut out.a[0], ar);
        acc(&mut out.a[1], ai);
        acc(&mut out.b[0], ar - sr);
        acc(&mut out.b[1], ai - si);
        for j in 0..2 {
            acc(&mut out.da[0][j], dar[j]);
            acc(&mut out.da[1][j], dai[j]);
            acc(&mut out.db[0][j], dar[j] - dsr[j]);
            acc(&mut out.db[1][j], dai[j] - dsi[j]);
        }
    }
    Some(out)
}

/// The polished solution.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Polished {
    /// `v = T R` (the time times the rotation), as f64.
    pub v: Complex<f64>,
    /// `T = |v|`, rounded once from double-double.
    pub t: f64,
    /// The costate slope `P`, as f64.
    pub p: V2,
}

/// Newton steps at most per formulation. Where Newton converges it takes
/// 3 to 13 steps on the corner scan in the tests (damped at first where the
/// f64 start is far along the near-null direction).
const MAX_STEPS: usize = 30;

/// Step halvings at most per Newton step.
const MAX_HALVINGS: usize = 16;

/// Consecutive steps that fail to halve the residual before Newton gives up
/// (the converging runs of the corner scan need at most 2 in a row).
const MAX_SLOW_STEPS: usize = 4;

/// The shape residual (in the coordinates of [`polish_shape`]) at which the
/// shape formulation has converged: this many double-double roundings
/// (`2^-104`) of `J`, or of `kappa`, whose rounding is that of `J` over
/// `|G|^2` (1.6e-22 measured at `|G| = 1.2e-5`). `P` is then fixed far below
/// what moves `T` in f64.
const SHAPE_CONVERGED_ROUNDINGS: f64 = 256.0;

use crate::tolerances::{
    PRECISE_STATE_ACCEPTED as STATE_ACCEPTED, PRECISE_STATE_CLOSE as STATE_CLOSE,
    PRECISE_STATE_CONVERGED as STATE_CONVERGED, PRECISE_STATE_CRAWLED as STATE_CRAWLED,
};

/// A Newton iteration in double-double on unknowns `x`: `eval(x)` returns
/// the residual's size and the step (or `None` where the closed forms do
/// not apply), `apply(x, step, lambda)` the trial point. Stops at `target`
/// or when no halving of the step lowers the residual.
fn newton<X: Copy, S>(
    mut x: X,
    eval: impl Fn(X) -> Option<(f64, Option<S>)>,
    apply: impl Fn(X, &S, f64) -> X,
    target: f64,
) -> Option<(X, f64)> {
    let (mut rn, mut step) = eval(x)?;
    let mut slow = 0;
    for _ in 0..MAX_STEPS {
        let Some(s) = step.as_ref().filter(|_| rn > target) else {
            break;
        };
        let mut lambda = 1.0;
        let mut next = None;
        for _ in 0..MAX_HALVINGS {
            let trial = apply(x, s, lambda);
            if let Some((rt, st)) = eval(trial) {
                if rt < rn {
                    next = Some((trial, rt, st));
                    break;
                }
            }
            lambda *= 0.5;
        }
        let Some((xt, rt, st)) = next else {
            break;
        };
        // Converging runs halve the residual at least every few steps;
        // one that crawls is in the wrong valley.
        slow = if rt > 0.5 * rn { slow + 1 } else { 0 };
        (x, rn, step) = (xt, rt, st);
        if slow >= MAX_SLOW_STEPS {
            break;
        }
    }
    Some((x, rn))
}

/// The scaled planar data (`rbar = 1`): `w = (wx, 0)` and `z`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Data {
    /// `|w|`.
    pub wx: Dd,
    /// `z` in the plane's frame.
    pub z: [Dd; 2],
}

/// Finishes a planar solution `(v, P)` on data next to the switching
/// surface in double-double: Newton on the shape equation `J(P) = J_data`
/// (`v` eliminated) from `P` and from `-P`, each result finished on the
/// four state equations in `(v, 1/P)` where its state residual is above
/// [`crate::tolerances::PRECISE_STATE_ACCEPTED`]; if none is finished, the
/// state equations from `(v, P)` in `(v, 1/P)`, then in `(v P/|P|, 1/P)`
/// ([`polish_state_q`]) and in `(v, P)` itself ([`polish_state_p`]), then
/// [`continued`], then the first shape
/// solution within [`crate::tolerances::PRECISE_STATE_CLOSE`], then the
/// lowest residual the state equations reached without converging, within
/// [`crate::tolerances::PRECISE_STATE_CRAWLED`]. `None` when
/// nothing reaches its acceptance (or the closed forms do not apply: the
/// costate line through the origin); the caller keeps its f64 solution
/// then.
pub(crate) fn polish(data: Data, v: Complex<f64>, p: V2) -> Option<Polished> {
    let mut close = None;
    // The lowest residual the state equations reached without converging.
    let mut crawled: Option<(Polished, f64)> = None;
    let mut keep = |(r, rn): (Polished, f64)| {
        if rn <= STATE_CONVERGED {
            return Some(r);
        }
        if crawled.is_none_or(|(_, best)| rn < best) {
            crawled = Some((r, rn));
        }
        None
    };
    for start in [p, [-p[0], -p[1]]] {
        if let Some((q, residual)) = polish_shape(data, start) {
            if residual <= STATE_ACCEPTED {
                return Some(q);
            }
            if let Some(r) = polish_state(data, q.v, q.p).and_then(&mut keep) {
                return Some(r);
            }
            if residual <= STATE_CLOSE && close.is_none() {
                close = Some(q);
            }
        }
    }
    polish_state(data, v, p)
        .and_then(&mut keep)
        .or_else(|| polish_state_q(data, v, p).and_then(&mut keep))
        .or_else(|| polish_state_p(data, v, p).and_then(&mut keep))
        .or_else(|| continued(data))
        .or(close)
        .or_else(|| {
            crawled
                .filter(|&(_, rn)| rn <= STATE_CRAWLED)
                .map(|(r, _)| r)
        })
}

fn finish(v: Cd, p: [Dd; 2]) -> Polished {
    Polished {
        v: v.value(),
        t: v.norm().value(),
        p: [p[0].value(), p[1].value()],
    }
}

/// `J(P) = -A conj(B) / |B|^(3/2)` in double-double and its derivatives in
/// `P` (one complex column per component of `P`).
fn shape(m: &Full) -> (Cd, [Cd; 2]) {
    let a = Cd {
        re: m.a[0],
        im: m.a[1],
    };
    let bc = Cd {
        re: m.b[0],
        im: -m.b[1],
    };
    let nb2 = m.b[0] * m.b[0] + m.b[1] * m.b[1];
    let nb = nb2.sqrt();
    let k = Dd::ONE / (nb * nb.sqrt());
    let ab = a.mul(bc);
    let j = Cd {
        re: -(ab.re * k),
        im: -(ab.im * k),
    };
    let dj = [0, 1].map(|col| {
        let da = Cd {
            re: m.da[0][col],
            im: m.da[1][col],
        };
        let dbc = Cd {
            re: m.db[0][col],
            im: -m.db[1][col],
        };
        // d|B|^(-3/2) / |B|^(-3/2) = -1.5 Re(conj(B) dB) / |B|^2.
        let c = ((m.b[0] * m.db[0][col] + m.b[1] * m.db[1][col]) / nb2).scale(1.5);
        let (t1, t2) = (da.mul(bc), a.mul(dbc));
        Cd {
            re: -((t1.re + t2.re) * k) - j.re * c,
            im: -((t1.im + t2.im) * k) - j.im * c,
        }
    });
    (j, dj)
}

/// Newton on `J(P) = J_data`, `J_data = z / sqrt(wx)`, then `v = -z / A`.
/// The residual is taken in the switching surface's coordinates
/// `(ln|G|, kappa)`, `G = J + sqrt 2`, `kappa = Re G / |G|^2`: next to the
/// surface `G` is `i |G|` to first order wherever it lies along the
/// collapsed set, and `kappa` says where, so the map from `P` is far closer
/// to linear in these than in `G` itself (in `G`, Newton crawls).
fn polish_shape(data: Data, p: V2) -> Option<(Polished, f64)> {
    let Data { wx, z } = data;
    let sw = wx.sqrt();
    let sqrt2 = Dd::from(2.0).sqrt();
    // G of the data (the cancellation is exact in double-double).
    let gd = Cd {
        re: z[0] / sw + sqrt2,
        im: z[1] / sw,
    };
    let gd2 = gd.re * gd.re + gd.im * gd.im;
    if !(gd2.hi > 0.0 && gd2.hi.is_finite()) {
        return None;
    }
    let kd = gd.re / gd2;
    let ks = 1.0 + kd.hi.abs();
    let converged = SHAPE_CONVERGED_ROUNDINGS
        * 2f64.powi(-104)
        * (1.0 + (z[0].hi.hypot(z[1].hi) / sw.hi))
        * (1.0 + 1.0 / (gd2.hi * ks));
    let eval = |p: [Dd; 2]| {
        let m = full(p)?;
        let (j, dj) = shape(&m);
        let g = Cd {
            re: j.re + sqrt2,
            im: j.im,
        };
        let g2 = g.re * g.re + g.im * g.im;
        if !(g2.hi > 0.0) {
            return None;
        }
        let r = [(g2 / gd2).ln().scale(0.5), (g.re / g2 - kd).scale(1.0 / ks)];
        let rn = r[0].hi.hypot(r[1].hi);
        // Rows: d ln|G| = Re(conj(G) dG) / |G|^2, and
        // d kappa = (Re dG |G|^2 - 2 Re G Re(conj(G) dG)) / |G|^4.
        let mut jac = [[Dd::ZERO; 2]; 2];
        for (col, d) in dj.iter().enumerate() {
            let gdg = g.re * d.re + g.im * d.im;
            jac[0][col] = gdg / g2;
            jac[1][col] = ((d.re * g2 - (g.re * gdg).scale(2.0)) / (g2 * g2)).scale(1.0 / ks);
        }
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        let step = (det.hi != 0.0 && det.hi.is_finite()).then(|| {
            [
                -(jac[1][1] * r[0] - jac[0][1] * r[1]) / det,
                -(jac[0][0] * r[1] - jac[1][0] * r[0]) / det,
            ]
        });
        Some((rn, step))
    };
    let apply = |p: [Dd; 2], s: &[Dd; 2], l: f64| [p[0] + s[0].scale(l), p[1] + s[1].scale(l)];
    let start = [Dd::from(p[0]), Dd::from(p[1])];
    let (p, rn) = newton(start, eval, apply, converged)?;
    if !(rn <= converged) {
        return None;
    }
    // v = -z / A = -z conj(A) / |A|^2.
    let m = full(p)?;
    let a = m.a;
    let na2 = a[0] * a[0] + a[1] * a[1];
    let v = Cd {
        re: -(z[0] * a[0] + z[1] * a[1]) / na2,
        im: -(z[1] * a[0] - z[0] * a[1]) / na2,
    };
    // The shape residual's floor grows as 1/|G|^2: the caller judges the
    // result by the state equations themselves.
    Some((finish(v, p), state_residual(data, v, &m)?))
}

/// The size of the state residual of [`state`] (relative to the data's
/// size), or `None` for data of zero or non-finite size.
fn state_residual(data: Data, v: Cd, m: &Full) -> Option<f64> {
    let scale = data_scale(data)?;
    let (r, _) = state(data, v, m, 1.0 / scale);
    Some(r.iter().map(|x| x.hi * x.hi).sum::<f64>().sqrt())
}

/// The data's size, `max(|z|, |w|)`, when positive and finite.
fn data_scale(data: Data) -> Option<f64> {
    let scale = data.z[0].hi.hypot(data.z[1].hi).max(data.wx.hi.abs());
    (scale > 0.0 && scale.is_finite()).then_some(scale)
}

/// Residual `[z + v A, w - |v| v B] / scale` and its Jacobian in
/// `(Re v, Im v, P_0, P_1)`, all in double-double.
fn state(data: Data, v: Cd, m: &Full, inv_scale: f64) -> ([Dd; 4], [[Dd; 4]; 4]) {
    let Data { wx, z } = data;
    let (a, b) = (
        Cd {
            re: m.a[0],
            im: m.a[1],
        },
        Cd {
            re: m.b[0],
            im: m.b[1],
        },
    );
    let nv = v.norm();
    let va = v.mul(a);
    let vvb = v.mul(b);
    let r = [
        (z[0] + va.re).scale(inv_scale),
        (z[1] + va.im).scale(inv_scale),
        (wx - nv * vvb.re).scale(inv_scale),
        (-(nv * vvb.im)).scale(inv_scale),
    ];
    let mut jac = [[Dd::ZERO; 4]; 4];
    for (col, dv) in [(Dd::ONE, Dd::ZERO), (Dd::ZERO, Dd::ONE)]
        .into_iter()
        .enumerate()
    {
        let dv = Cd { re: dv.0, im: dv.1 };
        let d1 = dv.mul(a);
        // d(|v| v) = |v| dv + v (v . dv) / |v|.
        let dot = (v.re * dv.re + v.im * dv.im) / nv;
        let dvv = Cd {
            re: nv * dv.re + v.re * dot,
            im: nv * dv.im + v.im * dot,
        };
        let d2 = dvv.mul(b);
        for (i, x) in [d1.re, d1.im, -d2.re, -d2.im].into_iter().enumerate() {
            jac[i][col] = x.scale(inv_scale);
        }
    }
    for j in 0..2 {
        let da = Cd {
            re: m.da[0][j],
            im: m.da[1][j],
        };
        let db = Cd {
            re: m.db[0][j],
            im: m.db[1][j],
        };
        let d1 = v.mul(da);
        let d2 = v.mul(db);
        for (i, x) in [d1.re, d1.im, -(nv * d2.re), -(nv * d2.im)]
            .into_iter()
            .enumerate()
        {
            jac[i][2 + j] = x.scale(inv_scale);
        }
    }
    (r, jac)
}

/// `1 / c` for a complex double-double.
fn inverse(c: [Dd; 2]) -> [Dd; 2] {
    let n2 = c[0] * c[0] + c[1] * c[1];
    [c[0] / n2, -(c[1] / n2)]
}

/// Newton on the four state equations in `(v, q)`, `q = 1 / P` (complex):
/// the solutions that trouble the shape equations have the control's turn
/// at `sigma ~ 1/|P|`, a sliver at the end of the move, and the moments are
/// smooth in `q` there, but not in `P`.
fn polish_state(data: Data, v: Complex<f64>, p: V2) -> Option<(Polished, f64)> {
    let inv_scale = 1.0 / data_scale(data)?;
    let eval = |(v, q): (Cd, [Dd; 2])| {
        let p = inverse(q);
        let (r, mut jac) = state(data, v, &full(p)?, inv_scale);
        // dP = -dq / q^2 = w dq: the P columns to q columns.
        let w = inverse([q[0] * q[0] - q[1] * q[1], (q[0] * q[1]).scale(2.0)]);
        let w = [-w[0], -w[1]];
        for row in jac.iter_mut() {
            let (c0, c1) = (row[2], row[3]);
            row[2] = c0 * w[0] + c1 * w[1];
            row[3] = c1 * w[0] - c0 * w[1];
        }
        Some(newton_step(r, jac))
    };
    let start = (Cd::from(v), inverse([Dd::from(p[0]), Dd::from(p[1])]));
    let ((v, q), rn) = newton(start, eval, step_vq, STATE_CONVERGED)?;
    Some((finish(v, inverse(q)), rn))
}

/// Newton on the four state equations in `(v P/|P|, 1/P)` with the
/// moments of [`full_q`], smooth through `|P| = infinity`, steps damped as
/// in [`newton_natural`]: next to the 1-D switching curve the solution's
/// turn can move from a sliver at the end of the move to none, `Re(1/P)`
/// through 0, which [`polish_state`]'s coordinates (the moments in `P`)
/// cannot follow. The result and its residual.
fn polish_state_q(data: Data, v: Complex<f64>, p: V2) -> Option<(Polished, f64)> {
    let inv_scale = 1.0 / data_scale(data)?;
    let start = to_q(Cd::from(v), [Dd::from(p[0]), Dd::from(p[1])]);
    let (x, rn) = newton_natural(start, |(v, q)| Some(state(data, v, &full_q(q)?, inv_scale)))?;
    Some((finish_q(x), rn))
}

/// Newton on four equations in `(v, x)` (`x` complex), `eval` giving the
/// residual and its Jacobian, with a step taken when it passes the natural
/// monotonicity test (Deuflhard): the next Newton correction, formed with
/// this step's Jacobian, shorter than this one by `1 - lambda/4`. The
/// residual's own norm mixes equations of very different sensitivity
/// there: below the 1-D switching curve, where the turn lies before the
/// start, `Re P` moves the velocity and position along `w` only through
/// the square of the tilt, about `z_perp^2`, while a step in it changes
/// those across by `z_perp` times its own square. Residual-decrease
/// damping then halves the steps to nothing and crawls at 1e-16; the
/// Newton corrections themselves are affine invariant and shrink as they
/// should. The last point and its residual's size.
fn newton_natural(
    start: (Cd, [Dd; 2]),
    eval: impl Fn((Cd, [Dd; 2])) -> Option<([Dd; 4], [[Dd; 4]; 4])>,
) -> Option<((Cd, [Dd; 2]), f64)> {
    let mut x = start;
    let (mut r, mut jac) = eval(x)?;
    for _ in 0..MAX_STEPS {
        if norm4(&r) <= STATE_CONVERGED {
            break;
        }
        let Some(dx) = correction(&r, jac) else {
            break;
        };
        let size = norm4(&dx);
        let mut lambda = 1.0;
        let mut next = None;
        for _ in 0..MAX_HALVINGS {
            let trial = step_vq(x, &dx, lambda);
            if let Some((rt, jt)) = eval(trial) {
                let shorter = correction(&rt, jac).map(|d| norm4(&d));
                if shorter.is_some_and(|n| n < (1.0 - lambda / 4.0) * size) {
                    next = Some((trial, rt, jt));
                    break;
                }
            }
            lambda *= 0.5;
        }
        let Some(n) = next else {
            break;
        };
        (x, r, jac) = n;
    }
    Some((x, norm4(&r)))
}

/// Newton on the four state equations in `(v, P)` itself, with the moments
/// of [`full_small`] for `|P| < 1/4` and of [`full`] beyond, steps damped
/// as in [`newton_natural`]: next to the 1-D switching curve, below
/// it, the solution's `P` can lie at or across `P = 0` (no turn, the
/// control's tilt spread over the move), which `1/P` cannot pass. The
/// result and its residual.
fn polish_state_p(data: Data, v: Complex<f64>, p: V2) -> Option<(Polished, f64)> {
    let inv_scale = 1.0 / data_scale(data)?;
    // The series below |P| = 1/4 (None at and beyond it), the closed forms there.
    let moments = |p: [Dd; 2]| full_small(p).or_else(|| full(p));
    let start = (Cd::from(v), [Dd::from(p[0]), Dd::from(p[1])]);
    let ((v, p), rn) = newton_natural(start, |(v, p)| {
        Some(state(data, v, &moments(p)?, inv_scale))
    })?;
    Some((finish(v, p), rn))
}

/// Terms at most of the series of [`full_small`]: at `|P| < 1/4` they
/// fall by 4 each, below double-double's rounding of the sum after 56.
const SMALL_P_TERMS: usize = 64;

/// `A`, `B` and their derivatives in `P` for `|P| < 1/4`, in double-double
/// from the power series in `s` of `u = (1 + P s) g^(-1/2)`, where
/// `g = 1 + 2 a s + m s^2` (`a = Re P`, `m = |P|^2`), whose radius `1/|P|`
/// exceeds 4: `g^(-1/2) = sum f_k s^k` with `f_0 = 1` and
/// `f_(n+1) = -((2n + 1) a f_n + n m f_(n-1)) / (n + 1)` (from
/// `2 g f' = -g' f`), differentiated in `a` and `m` term by term, then
/// `A = sum u_k / (k + 1)` and `B = sum u_k / ((k + 1)(k + 2))`. `None`
/// for `|P| >= 1/4` or non-finite `P`.
#[allow(clippy::needless_range_loop)] // indices of A, B and P, as written
fn full_small(p: [Dd; 2]) -> Option<Full> {
    let (a, b) = (p[0], p[1]);
    let m = a * a + b * b;
    if !(m.hi < SMALL_P * SMALL_P) {
        return None;
    }
    let mut out = Full {
        a: [Dd::ZERO; 2],
        b: [Dd::ZERO; 2],
        da: [[Dd::ZERO; 2]; 2],
        db: [[Dd::ZERO; 2]; 2],
    };
    // f_k, df_k/da, df_k/dm, and the same for k - 1.
    let (mut f, mut fa, mut fm) = (Dd::ONE, Dd::ZERO, Dd::ZERO);
    let (mut f1, mut fa1, mut fm1) = (Dd::ZERO, Dd::ZERO, Dd::ZERO);
    for k in 0..SMALL_P_TERMS {
        // u_k = f_k + P f_(k-1); its derivatives in (Re P, Im P), with
        // d/dRe P = d/da + 2a d/dm and d/dIm P = 2b d/dm.
        let (dr, dr1) = (fa + (a * fm).scale(2.0), fa1 + (a * fm1).scale(2.0));
        let (di, di1) = ((b * fm).scale(2.0), (b * fm1).scale(2.0));
        let u = [f + a * f1, b * f1];
        let du = [[dr + f1 + a * dr1, di + a * di1], [b * dr1, f1 + b * di1]];
        let k1 = (k + 1) as f64;
        let (wa, wb) = (Dd::ONE / Dd::from(k1), Dd::ONE / Dd::from(k1 * (k1 + 1.0)));
        for i in 0..2 {
            out.a[i] = out.a[i] + u[i] * wa;
            out.b[i] = out.b[i] + u[i] * wb;
            for j in 0..2 {
                out.da[i][j] = out.da[i][j] + du[i][j] * wa;
                out.db[i][j] = out.db[i][j] + du[i][j] * wb;
            }
        }
        if f.hi.abs() + f1.hi.abs() < 1e-34 && k > 2 {
            break;
        }
        let n = k as f64;
        let c = Dd::from(2.0 * n + 1.0);
        let (nd, n1) = (Dd::from(n), Dd::from(n + 1.0));
        let next = -((c * a * f + nd * m * f1) / n1);
        let next_a = -((c * (f + a * fa) + nd * m * fa1) / n1);
        let next_m = -((c * a * fm + nd * (f1 + m * fm1)) / n1);
        (f1, fa1, fm1) = (f, fa, fm);
        (f, fa, fm) = (next, next_a, next_m);
    }
    Some(out)
}

/// Data whose perpendicular velocity is below this fraction of the velocity
/// along `w` are finished by [`continued`] when nothing else converges.
const CONTINUE_BELOW: f64 = 1e-4;

/// [`continued`] starts from the data with this perpendicular velocity
/// (relative to the velocity along `w`), where the f64 solve and its
/// finish converge.
const CONTINUE_FROM: f64 = 1e-3;

/// Continuation steps at most, taken or halved.
const CONTINUE_STEPS: usize = 200;

/// Data next to the 1-D switching curve and a little off colinear
/// (`|z_perp| < 1e-4 |z_along|`), where the shape and state Newton do not
/// converge: there the rounding of the data along `w` (`z_along^2/2 - w`, a
/// few ulps) can outweigh `z_perp^2`, and the f64 solve lands on a
/// near-root of the state equations (residual about 1e-15) whose `T` is off
/// by up to 2e-8. Continued instead from the same data with
/// `z_perp = 1e-3 |z_along|` (solved in f64 and finished on the state
/// equations) down to the data's own `z_perp`, in geometric steps, each
/// finished on the state equations in `(v P/|P|, 1/P)` with the moments of
/// [`full_q`], smooth through `|P| = infinity`; a step that does not
/// converge is halved, one that does lengthens. `None` if the start does
/// not converge, or the steps shrink below a thousandth of a decade or run
/// out ([`CONTINUE_STEPS`]). The start's own solve cannot continue in turn:
/// its `z_perp` is above [`CONTINUE_BELOW`].
fn continued(data: Data) -> Option<Polished> {
    use nalgebra::Vector2;
    let (wx, z1, zp) = (data.wx, data.z[0], data.z[1]);
    if !(zp.hi.abs() < CONTINUE_BELOW * z1.hi.abs()) || zp.hi == 0.0 {
        return None;
    }
    let zp0 = (CONTINUE_FROM * z1.hi.abs()).copysign(zp.hi);
    let s = super::solve(&Vector2::new(wx.hi, 0.0), &Vector2::new(z1.hi, zp0), 1.0).ok()?;
    let super::Case::Planar { p_normalized, .. } = s.case else {
        return None;
    };
    // v = T e.
    let (t, e) = (s.t_final(), s.law.e);
    let v = Cd::from(Complex::new(t * e.x, t * e.y));
    let pd = [Dd::from(p_normalized[0]), Dd::from(p_normalized[1])];
    let at_zp = |zp: Dd| Data { wx, z: [z1, zp] };
    let (mut x, rn) = state_newton_q(at_zp(Dd::from(zp0)), to_q(v, pd))?;
    if rn > STATE_CONVERGED {
        return None;
    }
    // log10(|zp| / |zp0|), walked from 0 down to `goal`.
    let goal = (zp.hi / zp0).log10();
    let (mut at, mut step) = (0.0f64, -0.25f64);
    for _ in 0..CONTINUE_STEPS {
        if at <= goal {
            return Some(finish_q(x));
        }
        let next = (at + step).max(goal);
        let zn = if next == goal {
            zp
        } else {
            Dd::from(zp0 * 10f64.powf(next))
        };
        match state_newton_q(at_zp(zn), x) {
            Some((xn, rn)) if rn <= STATE_CONVERGED => {
                (x, at) = (xn, next);
                step = (step * 1.5).max(-1.0);
            }
            _ => {
                step *= 0.5;
                if step > -1e-3 {
                    return None;
                }
            }
        }
    }
    None
}

/// Newton on the state equations in `(v', q)`, `v' = v P/|P|`, `q = 1/P`,
/// with the moments of [`full_q`]: the last point and its residual.
fn state_newton_q(data: Data, start: (Cd, [Dd; 2])) -> Option<((Cd, [Dd; 2]), f64)> {
    let inv_scale = 1.0 / data_scale(data)?;
    let eval = |(v, q): (Cd, [Dd; 2])| {
        let (r, jac) = state(data, v, &full_q(q)?, inv_scale);
        Some(newton_step(r, jac))
    };
    newton(start, eval, step_vq, STATE_CONVERGED)
}

/// The residual's size and the Newton step `-jac^-1 r`.
fn newton_step(r: [Dd; 4], jac: [[Dd; 4]; 4]) -> (f64, Option<[Dd; 4]>) {
    (norm4(&r), correction(&r, jac))
}

/// The Euclidean norm of a residual or step, from the leading parts.
fn norm4(x: &[Dd; 4]) -> f64 {
    x.iter().map(|x| x.hi * x.hi).sum::<f64>().sqrt()
}

/// The Newton correction `-jac^-1 r`; `None` when `jac` is singular.
fn correction(r: &[Dd; 4], jac: [[Dd; 4]; 4]) -> Option<[Dd; 4]> {
    solve4(jac, [-r[0], -r[1], -r[2], -r[3]])
}

/// `(v, q) + l s`, for Newton in `(v, q)`.
fn step_vq((v, q): (Cd, [Dd; 2]), s: &[Dd; 4], l: f64) -> (Cd, [Dd; 2]) {
    (
        Cd {
            re: v.re + s[0].scale(l),
            im: v.im + s[1].scale(l),
        },
        [q[0] + s[2].scale(l), q[1] + s[3].scale(l)],
    )
}

/// `m x = r` by Gaussian elimination with partial pivoting in
/// double-double; `None` when a pivot vanishes.
#[allow(clippy::needless_range_loop)] // row and column indices, as written
fn solve4(mut m: [[Dd; 4]; 4], mut r: [Dd; 4]) -> Option<[Dd; 4]> {
    for col in 0..4 {
        let piv = (col..4).max_by(|&i, &j| m[i][col].hi.abs().total_cmp(&m[j][col].hi.abs()))?;
        m.swap(col, piv);
        r.swap(col, piv);
        if m[col][col].hi == 0.0 {
            return None;
        }
        for row in col + 1..4 {
            let f = m[row][col] / m[col][col];
            for k in col..4 {
                let t = m[col][k];
                m[row][k] = m[row][k] - f * t;
            }
            let t = r[col];
            r[row] = r[row] - f * t;
        }
    }
    let mut x = [Dd::ZERO; 4];
    for row in (0..4).rev() {
        let mut s = r[row];
        for k in row + 1..4 {
            s = s - m[row][k] * x[k];
        }
        x[row] = s / m[row][row];
    }
    x.iter().all(|v| v.hi.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::integrals::Line;

    /// Gauss-Legendre nodes and weights on `[-1, 1]` in double-double
    /// (Newton on the Legendre recurrence).
    fn gauss_legendre(n: usize) -> Vec<(Dd, Dd)> {
        (0..n)
            .map(|i| {
                let mut x =
                    Dd::from((std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos());
                let mut dp = Dd::ONE;
                for _ in 0..6 {
                    let (mut p0, mut p1) = (Dd::ONE, x);
                    for k in 2..=n {
                        let kf = k as f64;
                        let p2 = (x * p1).scale(2.0 * kf - 1.0) - p0.scale(kf - 1.0);
                        (p0, p1) = (p1, p2 / Dd::from(kf));
                    }
                    dp = (x * p1 - p0).scale(n as f64) / (x * x - Dd::ONE);
                    x = x - p1 / dp;
                }
                (x, Dd::from(2.0) / ((Dd::ONE - x * x) * dp * dp))
            })
            .collect()
    }

    /// The moments by composite quadrature in double-double (smooth
    /// integrand: the costate line far from the origin).
    fn quadrature(p: [Dd; 2]) -> ([Dd; 2], [Dd; 2]) {
        let rule = gauss_legendre(24);
        let panels = 16;
        let (mut a, mut b) = ([Dd::ZERO; 2], [Dd::ZERO; 2]);
        for k in 0..panels {
            let (lo, hi) = (k as f64 / panels as f64, (k + 1) as f64 / panels as f64);
            let (mid, half) = (Dd::from(0.5 * (lo + hi)), Dd::from(0.5 * (hi - lo)));
            for (x, w) in &rule {
                let s = mid + half * *x;
                let v = [Dd::ONE + p[0] * s, p[1] * s];
                let n = (v[0] * v[0] + v[1] * v[1]).sqrt();
                let ww = half * *w / n;
                for i in 0..2 {
                    a[i] = a[i] + ww * v[i];
                    b[i] = b[i] + ww * (Dd::ONE - s) * v[i];
                }
            }
        }
        (a, b)
    }

    #[test]
    fn the_moments_in_one_over_p_are_the_moments_in_p_turned() {
        // A(P) = (P/|P|) A'(1/P), B likewise, on both sides of |P| = 1 and
        // with the turn inside and outside the move.
        for p in [
            [0.5, 0.3],
            [-0.6, 0.8],
            [2.0, -1.5],
            [-1.2, 0.4],
            [-40.0, 3.0],
            [1e6, -2e3],
        ] {
            let pd = [Dd::from(p[0]), Dd::from(p[1])];
            let m = full(pd).expect("|P| >= 1/4");
            let ph = Cd {
                re: pd[0],
                im: pd[1],
            }
            .unit();
            let mq = full_q(inverse(pd)).expect("off the real axis");
            for (x, y) in [(m.a, mq.a), (m.b, mq.b)] {
                let turned = ph.mul(Cd { re: y[0], im: y[1] });
                for (u, v) in [(x[0], turned.re), (x[1], turned.im)] {
                    let e = (u - v).value().abs();
                    assert!(e < 1e-28, "P = {p:?}: {u:?} against {v:?} ({e:e})");
                }
            }
        }
    }

    #[test]
    fn the_derivatives_in_one_over_p_match_differences() {
        // Central differences of step h in double-double: error h^2 (1e-18)
        // over the scale of the turn, which these Q keep near 1.
        for q in [[0.3, 0.2], [-0.5, 0.4], [-1.2, -0.3], [0.05, -0.6]] {
            let qd = [Dd::from(q[0]), Dd::from(q[1])];
            let m = full_q(qd).expect("off the real axis");
            let h = 2f64.powi(-30);
            for j in 0..2 {
                let mut up = qd;
                let mut dn = qd;
                up[j] = up[j] + Dd::from(h);
                dn[j] = dn[j] - Dd::from(h);
                let (mu, md) = (full_q(up).unwrap(), full_q(dn).unwrap());
                for i in 0..2 {
                    let fa = ((mu.a[i] - md.a[i]).scale(0.5 / h)).value();
                    let fb = ((mu.b[i] - md.b[i]).scale(0.5 / h)).value();
                    let (ea, eb) = (
                        (fa - m.da[i][j].value()).abs(),
                        (fb - m.db[i][j].value()).abs(),
                    );
                    assert!(
                        ea < 1e-14 && eb < 1e-14,
                        "Q = {q:?}, [{i}][{j}]: {ea:e}, {eb:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn closed_forms_match_quadrature_in_double_double() {
        // Lines at distance 0.3 to 1 from the origin, both branches of the
        // closed form (the line crossing the normal through the origin
        // within [0, 1] or not).
        for p in [
            [0.5, 0.3],
            [-0.6, 0.8],
            [2.0, -1.5],
            [-1.2, 0.4],
            [0.3, -2.5],
        ] {
            let pd = [Dd::from(p[0]), Dd::from(p[1])];
            let m = full(pd).expect("|P| >= 1/4");
            let (a, b) = (m.a, m.b);
            let (qa, qb) = quadrature(pd);
            for i in 0..2 {
                for (x, y) in [(a[i], qa[i]), (b[i], qb[i])] {
                    let e = (x - y).value().abs();
                    assert!(e < 1e-28, "P = {p:?}: {x:?} against {y:?} ({e:e})");
                }
            }
            // And the f64 closed forms agree to their own rounding (B's
            // across the line cancels: 4.9e-16 at P = (0.5, 0.3)).
            let m = Line::new(p).full();
            for i in 0..2 {
                assert!((a[i].value() - m.a[i]).abs() < 1e-15, "{p:?}");
                assert!((b[i].value() - m.b[i]).abs() < 1e-15, "{p:?}");
            }
        }
    }

    /// Sixth-order central differences of `moments`' A and B at step 2^-17
    /// (exact multiples; error near 1e-29 where the moments vary on a
    /// scale of 0.1 or more) against its derivatives, to 1e-26.
    #[allow(clippy::needless_range_loop)]
    fn assert_derivatives(moments: fn([Dd; 2]) -> Option<Full>, p: [f64; 2]) {
        let pd = [Dd::from(p[0]), Dd::from(p[1])];
        let m = moments(pd).unwrap();
        let h = 2f64.powi(-17);
        for j in 0..2 {
            let mut acc = [[Dd::ZERO; 2]; 2];
            for (k, weight) in [(1.0, 45.0), (2.0, -9.0), (3.0, 1.0)] {
                let (mut up, mut down) = (pd, pd);
                up[j] = up[j] + Dd::from(k * h);
                down[j] = down[j] - Dd::from(k * h);
                let (u, d) = (moments(up).unwrap(), moments(down).unwrap());
                for i in 0..2 {
                    acc[0][i] = acc[0][i] + (u.a[i] - d.a[i]).scale(weight);
                    acc[1][i] = acc[1][i] + (u.b[i] - d.b[i]).scale(weight);
                }
            }
            for i in 0..2 {
                for (which, exact) in [(0, m.da[i][j]), (1, m.db[i][j])] {
                    let fd = acc[which][i] / Dd::from(60.0 * h);
                    let e = (fd - exact).value().abs();
                    let name = ["A", "B"][which];
                    assert!(
                        e < 1e-26,
                        "P = {p:?}, d{name}_{i}/dP_{j}: {exact:?} against {fd:?} ({e:e})"
                    );
                }
            }
        }
    }

    #[test]
    fn derivatives_match_differences_in_double_double() {
        for p in [
            [0.5, 0.3],
            [-0.6, 0.8],
            [2.0, -1.5],
            [-1.2, 0.4],
            [30.0, -7.0],
            [-40.0, 3.0],
        ] {
            assert_derivatives(full, p);
        }
    }

    /// The series for `|P| < 1/4` against quadrature (to 1e-29) and its
    /// derivatives against differences, from `P = 0` to the edge of its
    /// domain; and at the edge against the closed forms just beyond it.
    #[test]
    fn the_small_p_series_matches_quadrature_and_differences() {
        for p in [
            [0.0, 0.0],
            [1e-3, -1e-9],
            [-0.0049, -5.8e-8],
            [0.1, 0.05],
            [-0.2, 0.1],
            [0.0, -0.2],
            [-0.249, 1e-6],
        ] {
            let pd = [Dd::from(p[0]), Dd::from(p[1])];
            let m = full_small(pd).expect("|P| < 1/4");
            let (qa, qb) = quadrature(pd);
            for i in 0..2 {
                for (x, y) in [(m.a[i], qa[i]), (m.b[i], qb[i])] {
                    let e = (x - y).value().abs();
                    assert!(e < 1e-29, "P = {p:?}: {x:?} against {y:?} ({e:e})");
                }
            }
            assert_derivatives(full_small, p);
        }
        // Across the edge |P| = 1/4 the series, stepped to first order in
        // its derivatives, meets the closed forms (to the step's square).
        let (inside, outside) = ([-0.2499, 0.001], [-0.2501, 0.001]);
        let (si, fo) = (
            full_small([Dd::from(inside[0]), Dd::from(inside[1])]).unwrap(),
            full([Dd::from(outside[0]), Dd::from(outside[1])]).unwrap(),
        );
        let dp = outside[0] - inside[0];
        for i in 0..2 {
            let a = si.a[i].value() + si.da[i][0].value() * dp;
            let b = si.b[i].value() + si.db[i][0].value() * dp;
            assert!((a - fo.a[i].value()).abs() < 1e-7, "A_{i}");
            assert!((b - fo.b[i].value()).abs() < 1e-7, "B_{i}");
        }
        assert!(full_small([Dd::from(0.25), Dd::ZERO]).is_none());
        assert!(full_small([Dd::from(f64::NAN), Dd::ZERO]).is_none());
    }

    #[test]
    fn outside_the_closed_forms_there_is_no_answer() {
        assert!(full([Dd::from(0.1), Dd::from(0.1)]).is_none());
        assert!(full([Dd::from(f64::NAN), Dd::ZERO]).is_none());
        // The line through the origin (true bang-bang) within [0, 1].
        assert!(full([Dd::from(-2.0), Dd::ZERO]).is_none());
    }
}
