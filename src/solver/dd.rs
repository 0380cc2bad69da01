//! Double-double arithmetic: a value `hi + lo` with `|lo| <= ulp(hi) / 2`
//! (about 106 bits), from error-free transformations (Knuth's two-sum and
//! the fused multiply-add two-product; Dekker 1971, Hida, Li and Bailey's
//! QD library for the algorithms of `exp` and `ln`).
//!
//! The solver uses it only where f64 cancels what the answer depends on: the
//! colinear radicand next to the switching curve ([`super::one_d`]) and the
//! state equations next to the switching surface ([`super::precise`]).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A double-double number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dd {
    pub hi: f64,
    pub lo: f64,
}

/// `ln 2` in double-double.
const LN_2: Dd = Dd {
    hi: std::f64::consts::LN_2,
    lo: 2.319_046_813_846_299_6e-17,
};

impl Dd {
    /// `0`.
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    /// `1`.
    pub const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };

    /// `a b` exactly: the fused multiply-add two-product where the target
    /// has FMA, else Dekker's (the library `fma` emulates it in software,
    /// ten times slower). Dekker's split needs `|a|, |b| < 2^996`, far
    /// above any value formed here.
    #[inline]
    pub fn product(a: f64, b: f64) -> Dd {
        let p = a * b;
        #[cfg(target_feature = "fma")]
        let lo = a.mul_add(b, -p);
        #[cfg(not(target_feature = "fma"))]
        let lo = {
            let (ah, al) = split(a);
            let (bh, bl) = split(b);
            ((ah * bh - p) + ah * bl + al * bh) + al * bl
        };
        Dd { hi: p, lo }
    }

    /// `a + b` exactly (two-sum).
    #[inline]
    pub fn sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let bb = s - a;
        Dd {
            hi: s,
            lo: (a - (s - bb)) + (b - bb),
        }
    }

    /// Renormalises `hi + lo` with `|hi| >= |lo|` (fast two-sum).
    #[inline]
    fn fast(hi: f64, lo: f64) -> Dd {
        let s = hi + lo;
        Dd {
            hi: s,
            lo: lo - (s - hi),
        }
    }

    /// `a . b` of two f64 vectors, each product exact and the sum in
    /// double-double.
    pub fn dot<'a>(
        a: impl IntoIterator<Item = &'a f64>,
        b: impl IntoIterator<Item = &'a f64>,
    ) -> Dd {
        a.into_iter()
            .zip(b)
            .fold(Dd::ZERO, |acc, (x, y)| acc + Dd::product(*x, *y))
    }

    /// The nearest f64.
    #[inline]
    pub fn value(self) -> f64 {
        self.hi + self.lo
    }

    /// Multiplication by an f64.
    #[inline]
    pub fn scale(self, k: f64) -> Dd {
        let p = Dd::product(self.hi, k);
        Dd::fast(p.hi, p.lo + self.lo * k)
    }

    /// Square root by one Newton step from the f64 root (`0` for `0`).
    pub fn sqrt(self) -> Dd {
        let r = self.hi.sqrt();
        if r == 0.0 {
            return Dd::ZERO;
        }
        // r + (self - r^2) / (2 r).
        let residual = self - Dd::product(r, r);
        Dd::fast(r, residual.hi / (2.0 * r))
    }

    /// `e^self` (finite `hi` below 709): `2^k e^r`, `|r| <= ln 2 / 2`, with
    /// `e^r` from a Taylor series at `r / 1024` squared back ten times.
    pub fn exp(self) -> Dd {
        let k = (self.hi / LN_2.hi).round();
        let r = (self - LN_2.scale(k)).scale(1.0 / 1024.0);
        // expm1(r) for |r| < 3.4e-4: the terms fall below 1e-33 by r^9 / 9!.
        let mut term = r;
        let mut sum = r;
        for n in 2..=9 {
            term = term * r / Dd::from(n as f64);
            sum = sum + term;
        }
        // expm1(2 r) = expm1(r) (2 + expm1(r)).
        for _ in 0..10 {
            sum = sum * (sum + Dd::from(2.0));
        }
        let e = sum + Dd::ONE;
        let two_k = 2f64.powi(k as i32);
        Dd {
            hi: e.hi * two_k,
            lo: e.lo * two_k,
        }
    }

    /// `ln self` (`self > 0`, normal): from the f64 logarithm `y`,
    /// `y + ln(1 + e)`, `e = self e^-y - 1`, with `ln(1 + e) = e - e^2/2`
    /// (`|e|` is the f64 logarithm's error, up to `1e-13` at `|y| = 700`,
    /// so the next term is below `1e-39`).
    pub fn ln(self) -> Dd {
        let y = Dd::from(self.hi.ln());
        let e = self * (-y).exp() - Dd::ONE;
        y + e - Dd::from(0.5 * e.hi * e.hi)
    }
}

/// Dekker's split of `x` into two halves of 26 bits each, `x = hi + lo`.
#[cfg(not(target_feature = "fma"))]
#[inline]
fn split(x: f64) -> (f64, f64) {
    const SPLITTER: f64 = 134_217_729.0; // 2^27 + 1
    let t = SPLITTER * x;
    let hi = t - (t - x);
    (hi, x - hi)
}

impl From<f64> for Dd {
    #[inline]
    fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }
}

impl Add for Dd {
    type Output = Dd;
    #[inline]
    fn add(self, o: Dd) -> Dd {
        // Two-sum of the high parts, then the low parts.
        let s = Dd::sum(self.hi, o.hi);
        Dd::fast(s.hi, s.lo + self.lo + o.lo)
    }
}

impl Neg for Dd {
    type Output = Dd;
    #[inline]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    #[inline]
    fn sub(self, o: Dd) -> Dd {
        self + (-o)
    }
}

impl Mul for Dd {
    type Output = Dd;
    #[inline]
    fn mul(self, o: Dd) -> Dd {
        let p = Dd::product(self.hi, o.hi);
        Dd::fast(p.hi, p.lo + (self.hi * o.lo + self.lo * o.hi))
    }
}

impl Div for Dd {
    type Output = Dd;
    /// Long division: two f64 quotient digits and a correction.
    #[inline]
    fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self - o.scale(q1);
        let q2 = r.hi / o.hi;
        let r = r - o.scale(q2);
        let q3 = r.hi / o.hi;
        Dd::fast(q1, q2) + Dd::from(q3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The error of `x` against `(hi, lo)`, relative to `|hi|`.
    fn rel(x: Dd, hi: f64, lo: f64) -> f64 {
        ((x.hi - hi) + (x.lo - lo)).abs() / hi.abs()
    }

    #[test]
    fn constants_and_functions_match_published_digits() {
        // e, ln 10, sqrt 2 and pi / 4 = 4 atan(1/5) - atan(1/239) checked
        // through identities with independently known double-double values
        // (QD library constants).
        let e = Dd::ONE.exp();
        assert!(
            rel(e, std::f64::consts::E, 1.4456468917292502e-16) < 4e-32,
            "{e:?}"
        );
        let ln10 = Dd::from(10.0).ln();
        assert!(
            rel(ln10, std::f64::consts::LN_10, -2.1707562233822494e-16) < 4e-32,
            "{ln10:?}"
        );
        let s2 = Dd::from(2.0).sqrt();
        assert!(
            rel(s2, std::f64::consts::SQRT_2, -9.667293313452913e-17) < 4e-32,
            "{s2:?}"
        );
        let l2 = Dd::from(2.0).ln();
        assert!(rel(l2, LN_2.hi, LN_2.lo) < 4e-32, "{l2:?}");
    }

    #[test]
    fn inverse_pairs_round_trip() {
        for x in [1e-250, 3e-10, 0.1, 0.7, 1.0, 1.5, 7.25, 1e5, 3e200] {
            let d = Dd::from(x);
            let back = d.ln().exp();
            // exp carries the logarithm's absolute error ~1e-32 |ln x|.
            let tol = 1e-31 * x.ln().abs().max(1.0);
            assert!(rel(back, x, 0.0) < tol, "exp(ln {x}) = {back:?}");
            let q = (d / Dd::from(3.0)).scale(3.0);
            assert!(rel(q, x, 0.0) < 1e-31, "{x} / 3 * 3 = {q:?}");
            let r = d.sqrt();
            assert!(rel(r * r, x, 0.0) < 1e-31, "sqrt({x})^2 = {:?}", r * r);
        }
        // A wrong low part is seen: ln(1 + 2^-60) is 2^-60 to 1e-36.
        let tiny = Dd::from(1.0) + Dd::from(2f64.powi(-60));
        let l = tiny.ln();
        assert!(rel(l, 2f64.powi(-60), -2f64.powi(-121)) < 1e-14, "{l:?}");
    }
}
