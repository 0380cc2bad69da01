//! Closed-form integrals of the bilinear tangent control.
//!
//! In the frame where the final control direction is `e = (1, 0)`, the
//! normalized control at normalized time-to-go `sigma` is
//! `u(sigma) = (e + P sigma) / |e + P sigma|`. The state equations need the
//! moments `M0(s) = Int_0^s u` and `M1(s) = Int_0^s sigma u`, and Newton needs
//! their derivatives with respect to `P` over the whole interval.
//!
//! The costate line `e + P sigma` is written as `d n + X t`, with `t = P/|P|`,
//! `n` the unit normal, `d` the signed distance of the line from the origin
//! and `X = X0 + a sigma` the abscissa along it (`a = |P|`, `X0 = e.t`,
//! `d^2 + X0^2 = 1`). In these coordinates every integral is elementary
//! (`asinh` and square roots), and each is evaluated in a form that does not
//! cancel when the line passes close to the origin (`d -> 0`, the bang-bang
//! limit). For small `|P|` the closed forms divide by powers of `a`; there the
//! integrand is analytic far from `[0, 1]` and an 8-point Gauss-Legendre rule
//! is exact to rounding.

/// Below this `|P|` the moments are evaluated by Gauss-Legendre quadrature
/// (complex roots of `|e + P sigma|^2` lie at `|sigma| = 1/|P| >= 4`, so the
/// 8-point rule converges to about `1e-17`).
const SMALL_P: f64 = 0.25;

/// 8-point Gauss-Legendre nodes on `[-1, 1]` (positive half).
const GL_X: [f64; 4] = [
    0.183_434_642_495_649_804_939_476_142_360_18,
    0.525_532_409_916_328_985_817_739_049_189_25,
    0.796_666_477_413_626_739_591_553_936_475_83,
    0.960_289_856_497_536_231_683_560_868_569_47,
];
/// 8-point Gauss-Legendre weights matching [`GL_X`].
const GL_W: [f64; 4] = [
    0.362_683_783_378_361_982_965_150_449_277_2,
    0.313_706_645_877_887_287_337_962_201_986_6,
    0.222_381_034_453_374_470_544_355_994_426_24,
    0.101_228_536_290_376_259_152_531_354_309_97,
];

/// A 2-vector in the `e = (1, 0)` frame.
pub type V2 = [f64; 2];
/// A 2x2 matrix, row-major: `m[i][j] = d(out_i)/d(P_j)`.
pub type M2 = [[f64; 2]; 2];

/// The moments of `u` over `[0, s]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments {
    /// `Int_0^s u dsigma`.
    pub m0: V2,
    /// `Int_0^s sigma u dsigma`.
    pub m1: V2,
}

/// Moments over `[0, 1]` and their derivatives with respect to `P`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullMoments {
    /// `A = Int_0^1 u`.
    pub a: V2,
    /// `B = Int_0^1 (1 - sigma) u`.
    pub b: V2,
    /// `dA/dP`.
    pub da: M2,
    /// `dB/dP`.
    pub db: M2,
}

/// `asinh(t)` for `t >= 0` as `ln_1p(t + t^2 / (1 + sqrt(1 + t^2)))`: exact to
/// rounding for small `t`, and without the `hypot` of the library version.
#[inline]
fn asinh_nonneg(t: f64) -> f64 {
    if t < 1e150 {
        (t + t * t / (1.0 + (t * t + 1.0).sqrt())).ln_1p()
    } else {
        t.ln() + std::f64::consts::LN_2
    }
}

/// Closed-form moments with the intermediates the derivatives reuse.
struct Closed {
    moments: Moments,
    xe: f64,
    we: f64,
    delta: f64,
    d_delta: f64,
    dd_delta: f64,
}

/// Geometry of the costate line `e + P sigma` for one `P`.
#[derive(Debug, Clone, Copy)]
pub struct Line {
    p: V2,
    /// `|P|`.
    a: f64,
    /// `e . t`.
    x0: f64,
    /// Signed distance of the line from the origin (`n . e`).
    d: f64,
}

impl Line {
    /// Prepares the integrals for the given `P` (finite).
    #[inline]
    pub fn new(p: V2) -> Self {
        // |P| stays far below 1e150 for every P the solver forms (|log(1 + P)| < 350).
        // (Plain arithmetic: `mul_add` is a library call on targets without FMA.)
        let a = (p[0] * p[0] + p[1] * p[1]).sqrt();
        if a < SMALL_P {
            return Line {
                p,
                a,
                x0: 0.0,
                d: 0.0,
            };
        }
        let inv_a = 1.0 / a;
        Line {
            p,
            a,
            x0: p[0] * inv_a,
            d: p[1] * inv_a,
        }
    }

    /// The control direction `u(sigma)` (unit vector; at a zero of the
    /// costate, the limit from larger `sigma` is returned).
    #[inline]
    pub fn control(&self, sigma: f64) -> V2 {
        let v = [1.0 + self.p[0] * sigma, self.p[1] * sigma];
        let n = (v[0] * v[0] + v[1] * v[1]).sqrt();
        if n > 0.0 {
            [v[0] / n, v[1] / n]
        } else {
            let a = self.p[0].hypot(self.p[1]);
            [self.p[0] / a, self.p[1] / a]
        }
    }

    /// Moments over `[0, s]`, `0 <= s`.
    pub fn moments(&self, s: f64) -> Moments {
        if s <= 0.0 {
            return Moments {
                m0: [0.0; 2],
                m1: [0.0; 2],
            };
        }
        if self.a < SMALL_P {
            return self.moments_quadrature(s);
        }
        self.closed(s).moments
    }

    /// The closed forms over `[0, s]`, with the intermediate values that the
    /// derivatives reuse.
    #[inline(always)]
    fn closed(&self, s: f64) -> Closed {
        let (a, x0, d) = (self.a, self.x0, self.d);
        let xe = x0 + a * s;
        let we = (d * d + xe * xe).sqrt();
        let delta = self.delta(xe, we);
        // d * Delta and d^2 * Delta with the limit 0 at d = 0 (Delta ~ -2 ln|d|).
        let (d_delta, dd_delta) = if d == 0.0 {
            (0.0, 0.0)
        } else {
            (d * delta, d * d * delta)
        };
        let inv_a = 1.0 / a;
        let inv_a2 = inv_a * inv_a;
        // Int_0^s u, in (n, t) coordinates.
        let we_m1 = a * s * (xe + x0) / (we + 1.0); // We - 1 without cancellation
        let m0n = d_delta * inv_a;
        let m0t = we_m1 * inv_a;
        // Int_0^s sigma u = (1/a^2) Int (X - X0) u dX.
        let m1n = if d == 0.0 {
            0.0
        } else {
            d * (we_m1 - x0 * delta) * inv_a2
        };
        let m1t = (0.5 * (xe * we - x0 - dd_delta) - x0 * we_m1) * inv_a2;
        Closed {
            moments: Moments {
                m0: self.in_e_frame([m0n, m0t]),
                m1: self.in_e_frame([m1n, m1t]),
            },
            xe,
            we,
            delta,
            d_delta,
            dd_delta,
        }
    }

    /// `Int_X0^Xe dX / sqrt(d^2 + X^2)` evaluated without cancellation.
    #[inline]
    fn delta(&self, xe: f64, we: f64) -> f64 {
        let x0 = self.x0;
        if x0 * xe > 0.0 {
            // Same side of the foot point: asinh(x1) - asinh(x0) folded into one asinh.
            let s = xe - x0;
            asinh_nonneg(s * (x0 + xe) / (xe + x0 * we))
        } else {
            // The line passes its closest point to the origin inside the interval.
            let ad = self.d.abs();
            if ad == 0.0 {
                return f64::INFINITY;
            }
            let d2 = ad * ad;
            if d2 > 1e-290 {
                ((xe + we) * (1.0 - x0) / d2).ln()
            } else {
                ((xe + we) * (1.0 - x0)).ln() - 2.0 * ad.ln()
            }
        }
    }

    #[inline]
    fn in_e_frame(&self, v: V2) -> V2 {
        // n = (d, -X0), t = (X0, d) in the e frame.
        let (x0, d) = (self.x0, self.d);
        [v[0] * d + v[1] * x0, -v[0] * x0 + v[1] * d]
    }

    #[inline]
    fn mat_to_e_frame(&self, m: M2) -> M2 {
        // R M R^T with R = [n t] (columns).
        let (x0, d) = (self.x0, self.d);
        let r = [[d, x0], [-x0, d]];
        let mut rm = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                rm[i][j] = r[i][0] * m[0][j] + r[i][1] * m[1][j];
            }
        }
        let mut out = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                out[i][j] = rm[i][0] * r[j][0] + rm[i][1] * r[j][1];
            }
        }
        out
    }

    fn moments_quadrature(&self, s: f64) -> Moments {
        let mut m0 = [0.0; 2];
        let mut m1 = [0.0; 2];
        let h = 0.5 * s;
        for k in 0..4 {
            for sign in [-1.0, 1.0] {
                let sig = h * (1.0 + sign * GL_X[k]);
                let u = self.control(sig);
                let w = GL_W[k] * h;
                m0[0] += w * u[0];
                m0[1] += w * u[1];
                m1[0] += w * sig * u[0];
                m1[1] += w * sig * u[1];
            }
        }
        Moments { m0, m1 }
    }

    /// `A`, `B` and their derivatives with respect to `P` over `[0, 1]`.
    #[inline(always)]
    pub fn full(&self) -> FullMoments {
        if self.a < SMALL_P {
            return self.full_quadrature();
        }
        let c = self.closed(1.0);
        let m = c.moments;
        let (a, x0, d) = (self.a, self.x0, self.d);
        let (x1, w1, delta, d_delta, dd_delta) = (c.xe, c.we, c.delta, c.d_delta, c.dd_delta);
        // Antiderivative differences [F_k] over [X0, X1], F_k = Int X^k / W^3,
        // kept finite by folding the factor d^2 in where F0 would blow up.
        let inv_w1 = 1.0 / w1;
        let f1 = 1.0 - inv_w1; // [-1/W]
        let xw = x1 * inv_w1 - x0; // [X/W]
        let d2f0 = xw; // d^2 [F0]
        let d2f1 = d * d * f1;
        let f2 = delta - xw;
        let d2f2 = dd_delta - d * d * xw;
        let f3 = w1 + d * d * inv_w1 - 1.0 - d * d;
        let f4 = 0.5 * (x1 * w1 - x0) - 1.5 * dd_delta + d * d * xw;
        let inv_a = 1.0 / a;
        let inv_a2 = inv_a * inv_a;
        let inv_a3 = inv_a2 * inv_a;
        // tt_A = d^2 / (W1 (W1 + 1 + a X0)) in a cancellation-free form.
        let tt_a = if x0 * x1 < 0.0 {
            1.0 / (w1 * ((1.0 + x1 * x1) / (w1 - x0 * x1) + 1.0))
        } else {
            d * d / (w1 * (w1 + d * d + x0 * x1))
        };
        let nt_a = -(d_delta - d * a * inv_w1) * inv_a2;
        let nn_a = (w1 + (1.0 + a * x0) * inv_w1 - 2.0 - x0 * delta) * inv_a2;
        let nn_a = if d == 0.0 && !nn_a.is_finite() {
            0.0
        } else {
            nn_a
        };
        let tt_c = (d2f2 - 2.0 * x0 * d2f1 + x0 * x0 * d2f0) * inv_a3;
        let nt_c = -d * (f3 - 2.0 * x0 * f2 + x0 * x0 * f1) * inv_a3;
        let nt_c = if d == 0.0 { 0.0 } else { nt_c };
        let nn_c = (f4 - 2.0 * x0 * f3 + x0 * x0 * f2) * inv_a3;
        let nn_c = if d == 0.0 && !nn_c.is_finite() {
            0.0
        } else {
            nn_c
        };
        let da = self.mat_to_e_frame([[nn_a, nt_a], [nt_a, tt_a]]);
        let dc = self.mat_to_e_frame([[nn_c, nt_c], [nt_c, tt_c]]);
        FullMoments {
            a: m.m0,
            b: [m.m0[0] - m.m1[0], m.m0[1] - m.m1[1]],
            da,
            db: [
                [da[0][0] - dc[0][0], da[0][1] - dc[0][1]],
                [da[1][0] - dc[1][0], da[1][1] - dc[1][1]],
            ],
        }
    }

    fn full_quadrature(&self) -> FullMoments {
        let mut a = [0.0; 2];
        let mut b = [0.0; 2];
        let mut da = [[0.0; 2]; 2];
        let mut db = [[0.0; 2]; 2];
        for k in 0..4 {
            for sign in [-1.0, 1.0] {
                let sig = 0.5 * (1.0 + sign * GL_X[k]);
                let w = 0.5 * GL_W[k];
                let v = [1.0 + self.p[0] * sig, self.p[1] * sig];
                let n = (v[0] * v[0] + v[1] * v[1]).sqrt();
                let u = [v[0] / n, v[1] / n];
                let up = [-u[1], u[0]];
                let wb = w * (1.0 - sig);
                a[0] += w * u[0];
                a[1] += w * u[1];
                b[0] += wb * u[0];
                b[1] += wb * u[1];
                let g = sig / n;
                for i in 0..2 {
                    for j in 0..2 {
                        let m = g * up[i] * up[j];
                        da[i][j] += w * m;
                        db[i][j] += wb * m;
                    }
                }
            }
        }
        FullMoments { a, b, da, db }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_rule_is_exact_to_degree_15() {
        for deg in 0..16 {
            let mut s = 0.0;
            for k in 0..4 {
                for sign in [-1.0f64, 1.0] {
                    s += GL_W[k] * (sign * GL_X[k]).powi(deg);
                }
            }
            let exact = if deg % 2 == 0 {
                2.0 / (deg as f64 + 1.0)
            } else {
                0.0
            };
            assert!((s - exact).abs() < 4e-16, "degree {deg}: {s} vs {exact}");
        }
    }
}
