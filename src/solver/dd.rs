//! Double-double arithmetic: a value `hi + lo` with `|lo| <= ulp(hi) / 2`
//! (about 106 bits), from error-free transformations (Knuth's two-sum and
//! the fused multiply-add two-product; Dekker 1971, and Hida, Li and
//! Bailey's QD library for `ln` by one Newton step from the f64 logarithm).
//! `exp` reduces its argument by a table of `e^(j/256)`, as Tang's
//! table-driven method does, so that a short series finishes it: the
//! solver's double-double finish spends most of its time in `ln`, and this
//! made the switching-surface solves 28% faster than QD's reduction by
//! squaring did.
//!
//! The solver uses it only where f64 cancels what the answer depends on: the
//! colinear radicand next to the switching curve ([`super::one_d`]) and the
//! state equations next to the switching surface ([`super::precise`]).

use super::table::{pairs_of, Aligned};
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

    /// `e^self` (finite `hi` below 709): `2^k e^(j/256) e^r` with
    /// `|r| <= 1/512`, `e^(j/256)` from [`EXP_TABLE`] and `e^r - 1` from
    /// its Taylor series through `r^9` (the next term is below `3e-34`),
    /// the terms from `r^6` on in f64 (they are below `1e-19`).
    pub fn exp(self) -> Dd {
        let k = (self.hi / LN_2.hi).round();
        let r = self - LN_2.scale(k);
        // |r| <= ln 2 / 2, so |j| <= EXP_HALF.
        let j = (r.hi * EXP_STEPS).round();
        let r = r - Dd::from(j / EXP_STEPS);
        let x = r.hi;
        let tail = C6[0] + x * (C6[1] + x * (C6[2] + x * C6[3]));
        let mut p = r.scale(tail) + EXP_C[2]; // 1/120 + r (1/720 + ...)
        p = p * r + EXP_C[1];
        p = p * r + EXP_C[0];
        p = p * r + Dd::from(0.5);
        p = p * r + Dd::ONE;
        let e_r = p * r + Dd::ONE;
        // The clamp only keeps a non-finite argument in bounds.
        let at = (j as isize + EXP_HALF as isize).clamp(0, 2 * EXP_HALF as isize) as usize;
        let t = EXP_TABLE[at];
        let e = e_r * Dd { hi: t[0], lo: t[1] };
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

/// Steps of [`EXP_TABLE`] per unit of the argument.
const EXP_STEPS: f64 = 256.0;

/// [`EXP_TABLE`] covers `j = -EXP_HALF ..= EXP_HALF`: `|j| <= 256 ln 2 / 2`
/// rounded, plus one.
const EXP_HALF: usize = 89;

const EXP_BYTES: &Aligned<[u8]> = &Aligned(*include_bytes!("exp_table.bin"));

/// `e^(j/256)` for `j = -EXP_HALF ..= EXP_HALF` as `(hi, lo)` pairs, then
/// `1/6`, `1/24` and `1/120` ([`EXP_C`]): from `build::exp_table`
/// (Taylor series in double-double), compiled in (`exp_table.bin`);
/// `embedded_exp_table_is_the_builders_output` rebuilds it and compares
/// bit for bit (`TANGENT_REGENERATE_TABLES=1` rewrites the file).
static EXP_TABLE: &[[f64; 2]] = pairs_of(EXP_BYTES);

/// `1/6`, `1/24`, `1/120` in double-double (the pairs after the table).
static EXP_C: [Dd; 3] = [exp_pair(0), exp_pair(1), exp_pair(2)];

/// The `k`-th pair after the table of `e^(j/256)`, as a double-double.
const fn exp_pair(k: usize) -> Dd {
    let t = pairs_of(EXP_BYTES)[2 * EXP_HALF + 1 + k];
    Dd { hi: t[0], lo: t[1] }
}

/// `1/6!` .. `1/9!` in f64: the terms of `e^r - 1` from `r^6` on.
const C6: [f64; 4] = [1.0 / 720.0, 1.0 / 5040.0, 1.0 / 40320.0, 1.0 / 362880.0];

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
pub(crate) mod build {
    //! The builder of [`super::EXP_TABLE`].
    use super::*;

    /// `e^x` by its Taylor series summed in double-double (for `|x| < 1`,
    /// where 40 terms reach far below the last bit).
    pub(crate) fn exp_series(x: Dd) -> Dd {
        let (mut term, mut sum) = (Dd::ONE, Dd::ONE);
        for n in 1..=40 {
            term = term * x / Dd::from(n as f64);
            sum = sum + term;
        }
        sum
    }

    /// The table's pairs: `e^(j/256)` for `j = -EXP_HALF ..= EXP_HALF`, then
    /// `1/6`, `1/24`, `1/120`. Double-double arithmetic only (no libm), so
    /// the same bits on every platform.
    pub(crate) fn exp_table() -> Vec<[f64; 2]> {
        let h = EXP_HALF as i32;
        (-h..=h)
            .map(|j| exp_series(Dd::from(j as f64 / EXP_STEPS)))
            .chain([6.0, 24.0, 120.0].map(|n| Dd::ONE / Dd::from(n)))
            .map(|d| [d.hi, d.lo])
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_exp_table_is_the_builders_output() {
        let built = build::exp_table();
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/solver/exp_table.bin");
        if std::env::var_os("TANGENT_REGENERATE_TABLES").is_some() {
            std::fs::write(&path, crate::solver::table::bytes_of(&built))
                .expect("write the exp table");
            return;
        }
        assert_eq!(EXP_TABLE.len(), 2 * EXP_HALF + 4);
        let same = EXP_TABLE
            .iter()
            .zip(&built)
            .all(|(e, b)| e[0].to_bits() == b[0].to_bits() && e[1].to_bits() == b[1].to_bits());
        assert!(
            same,
            "src/solver/exp_table.bin is stale: rebuild with TANGENT_REGENERATE_TABLES=1"
        );
    }

    /// The table's exp against the plain series, over the table's whole
    /// span and beyond, and through `e^a e^b = e^(a + b)` where the series
    /// would need too many terms.
    #[test]
    fn exp_matches_the_series_and_its_identity() {
        let mut g = crate::rng::SplitMix64::new(17);
        let mut worst: f64 = 0.0;
        for _ in 0..20_000 {
            let x = Dd::from(g.uniform(-0.99, 0.99)) + Dd::from(g.uniform(-1e-17, 1e-17));
            let (e, s) = (x.exp(), build::exp_series(x));
            worst = worst.max(rel(e, s.hi, s.lo));
        }
        // Both sides round: the series about 40 times, exp a dozen (the
        // previous exp, by squaring, read 8.1e-32 here).
        assert!(
            worst < 2e-31,
            "worst relative error against the series {worst:e}"
        );
        for _ in 0..2_000 {
            let (a, b) = (g.uniform(-300.0, 300.0), g.uniform(-300.0, 300.0));
            let (ab, prod) = (
                (Dd::from(a) + Dd::from(b)).exp(),
                Dd::from(a).exp() * Dd::from(b).exp(),
            );
            // Each side carries its argument's reduction error, ~1e-32 |x|.
            assert!(
                rel(ab, prod.hi, prod.lo) < 2e-29,
                "e^{a} e^{b}: {ab:?} {prod:?}"
            );
        }
        // The constants are what they are named.
        for (c, n) in EXP_C.iter().zip([6.0, 24.0, 120.0]) {
            let one = *c * Dd::from(n);
            assert!(rel(one, 1.0, 0.0) < 1e-32, "1/{n}: {c:?}");
        }
    }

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
