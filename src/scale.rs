//! Exact rescaling by powers of two, so that every finite problem is solved
//! and checked in units where `rbar` and the move's time scale are near 1.
//!
//! The problem is invariant under `(c w0, c z0, c rbar) -> T` and
//! `(k^2 w0, k z0, rbar) -> k T`. With `c = 2^bound` and `k = 2^time`
//! chosen from the data's binary exponents, `rbar / c` is in `[1, 2)` and
//! `max(|w0| / (c k^2), (|z0| / (c k))^2)` is of order 1; multiplying by a
//! power of two is exact wherever the result is a normal number, so the
//! scaled problem is the given one. Components far below the move's scale
//! may become subnormal or zero: their effect on `T` is below rounding.

/// The powers of two of a problem's rescaling.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Scale {
    /// `rbar` is divided by `2^bound`.
    bound: i32,
    /// Times are divided by `2^time`.
    time: i32,
}

/// `floor(log2 |x|)` for finite nonzero `x` (subnormals included): the
/// biased exponent field, or for subnormals the position of the top bit.
#[inline]
pub(crate) fn exponent(x: f64) -> i32 {
    let bits = x.to_bits() & !(1u64 << 63);
    let field = (bits >> 52) as i32;
    if field > 0 {
        field - 1023
    } else {
        // Subnormal: value = mantissa * 2^-1074.
        63 - bits.leading_zeros() as i32 - 1074
    }
}

/// `x * 2^n`, exact whenever the result is normal: applied in steps of at
/// most `2^1000` in one direction, so every intermediate lies between `x`
/// and the result.
#[inline]
pub(crate) fn ldexp(mut x: f64, mut n: i32) -> f64 {
    if n.unsigned_abs() <= 1000 {
        // One step: the usual case, without the loop.
        return x * f64::from_bits(((1023 + n) as u64) << 52);
    }
    while n != 0 {
        let step = n.clamp(-1000, 1000);
        x *= f64::from_bits(((1023 + step) as u64) << 52);
        n -= step;
    }
    x
}

/// `v` times `2^k` with `k = -floor(log2 max |v_i|)`, so that its largest
/// component is in `[1, 2)` (exact: only the exponents change), and `k`;
/// `None` for `v = 0`. A subnormal vector has too few digits to be
/// normalised or squared as it is.
pub(crate) fn lifted(v: &[f64]) -> Option<(Vec<f64>, i32)> {
    let top = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (top > 0.0).then(|| {
        let k = -exponent(top);
        (v.iter().map(|&x| ldexp(x, k)).collect(), k)
    })
}

/// Whether `x` is well inside the normal range (between `1e-290` and
/// `1e290`), where products and quotients of a few such factors neither
/// overflow nor underflow.
#[inline]
pub(crate) fn well_inside(x: f64) -> bool {
    const LIMIT: f64 = 1e290;
    x < LIMIT && x > 1.0 / LIMIT
}

/// Whether `rbar` is within `2^±400` and `t` within `2^±200` (both
/// positive): then `rbar`, `t^2`, `rbar t` and `rbar t^2` are all within
/// `2^±800`, far inside the normal range, and so are products of a few
/// such factors with numbers of order one. Two integer comparisons on the
/// exponent fields, so the usual case pays nothing for the test.
#[inline]
pub(crate) fn moderate(rbar: f64, t: f64) -> bool {
    let field = |x: f64| (x.to_bits() >> 52) as u32; // sign bit 0 for x > 0
    (field(rbar).wrapping_sub(1023 - 400) <= 800) & (field(t).wrapping_sub(1023 - 200) <= 400)
}

impl Scale {
    /// The scale of data whose largest position and velocity components
    /// are `w` and `z` (in absolute value) under the bound `rbar` (finite,
    /// positive): the time scale is the larger of `|z| / rbar` and
    /// `sqrt(|w| / rbar)`.
    pub(crate) fn of(w: f64, z: f64, rbar: f64) -> Scale {
        let bound = exponent(rbar);
        let from_w = (w > 0.0).then(|| (exponent(w) - bound).div_euclid(2));
        let from_z = (z > 0.0).then(|| exponent(z) - bound);
        let time = match (from_w, from_z) {
            (Some(a), Some(b)) => a.max(b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => 0,
        };
        Scale { bound, time }
    }

    /// A position in scaled units.
    pub(crate) fn position(&self, w: f64) -> f64 {
        ldexp(w, -(self.bound + 2 * self.time))
    }

    /// A velocity in scaled units.
    pub(crate) fn velocity(&self, z: f64) -> f64 {
        ldexp(z, -(self.bound + self.time))
    }

    /// The bound in scaled units.
    pub(crate) fn bound(&self, rbar: f64) -> f64 {
        ldexp(rbar, -self.bound)
    }

    /// A time in scaled units.
    pub(crate) fn time(&self, t: f64) -> f64 {
        ldexp(t, -self.time)
    }

    /// A scaled time back in seconds.
    pub(crate) fn time_back(&self, t: f64) -> f64 {
        ldexp(t, self.time)
    }

    /// A scaled rate (per unit time) back per second.
    pub(crate) fn rate_back(&self, p: f64) -> f64 {
        ldexp(p, -self.time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ldexp_is_exact_across_the_range() {
        assert_eq!(ldexp(1.5, 1023), 1.5 * 2f64.powi(1023));
        assert_eq!(
            ldexp(1e300, -2000),
            1e300 * 2f64.powi(-1000) * 2f64.powi(-1000)
        );
        assert_eq!(ldexp(1.0, -1074), f64::from_bits(1)); // the least subnormal
        assert_eq!(ldexp(1.0, 2000), f64::INFINITY);
        assert_eq!(ldexp(-7.25, 0), -7.25);
    }

    #[test]
    fn moderate_bounds_and_times_keep_the_state_scales_inside() {
        let two = |k: i32| 2f64.powi(k);
        for (rbar, t, inside) in [
            (1.0, 1.0, true),
            (two(400), two(200), true),
            (two(400) * 1.999, two(200) * 1.999, true),
            (two(-401) * 1.999, 1.0, false),
            (1.0, two(-201) * 1.999, false),
            (two(-400), two(-200), true),
            (two(401), 1.0, false),
            (1.0, two(201), false),
            (1.0, two(-201), false),
            (1.0, 0.0, false),
            (1.0, 5e-324, false),
            (f64::INFINITY, 1.0, false),
            (1.0, f64::NAN, false),
        ] {
            assert_eq!(moderate(rbar, t), inside, "{rbar:e} {t:e}");
            if inside {
                for x in [rbar, t * t, rbar * t, rbar * t * t] {
                    assert!(well_inside(x), "{rbar:e} {t:e}: {x:e}");
                }
            }
        }
    }

    #[test]
    fn exponents_of_normals_and_subnormals() {
        assert_eq!(exponent(f64::MAX), 1023); // log2 rounds it up to 1024
        for x in [
            1.0,
            1.5,
            2.0,
            0.75,
            1e300,
            1e-300,
            5e-324,
            1e-310,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(exponent(x), x.log2().floor() as i32, "{x:e}");
            assert_eq!(exponent(-x), exponent(x));
        }
    }

    #[test]
    fn the_scaled_problem_has_unit_bound_and_time_scale() {
        let s = Scale::of(1e-300, 1e-300, 1e300);
        let r = s.bound(1e300);
        assert!((1.0..2.0).contains(&r), "{r}");
        let w = s.position(1e-300);
        assert!((0.25..64.0).contains(&w), "{w}");
    }
}
