//! The 1-D (colinear) case: single-switch bang-bang control.

use super::dd::Dd;

/// Solution of the scalar problem `x' = v, v' = u, |u| <= 1` to `(0, 0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BangBang {
    /// Minimum time.
    pub t_final: f64,
    /// Time-to-go at the switch (`0 < s1 <= T`); the control is `u_final`
    /// for the last `s1` seconds and `-u_final` before. `s1 = T` means no switch.
    pub s1: f64,
    /// Sign of the control after the switch (the final control), `+-1`.
    pub u_final: f64,
}

/// Solves the scalar problem with `rbar = 1` for finite `x`, `v`.
///
/// After mirroring so that `x + v|v|/2 >= 0` the control is `-1` then `+1`,
/// `T = v + 2 S` and the time-to-go at the switch is `S = sqrt(v^2/2 + x)`;
/// `S^2` is formed with one rounding (fused multiply-add), so states on or
/// next to the switching surface keep full relative accuracy in `T`.
pub fn solve(x: f64, v: f64) -> BangBang {
    solve_bound(x, v, 1.0)
}

/// [`solve`] for `x' = v, v' = u, |u| <= rbar` from the unscaled data.
/// Dividing `x` and `v` by `rbar` first rounds both, and next to the
/// switching curve the radicand `v^2/2 + x` cancels what they carry (`T`
/// was off by up to 2.8e-8 relative); here `v^2 / 2 + rbar x` is formed
/// with an error-free product and one fused multiply-add, so `T` keeps full
/// relative accuracy for the data as given. Times are in seconds.
pub fn solve_bound(x: f64, v: f64, rbar: f64) -> BangBang {
    if x == 0.0 && v == 0.0 {
        return BangBang {
            t_final: 0.0,
            s1: 0.0,
            u_final: 1.0,
        };
    }
    // rbar x = ph + pl exactly.
    let ph = rbar * x;
    let pl = rbar.mul_add(x, -ph);
    let side = v.mul_add(0.5 * v.abs(), ph) + pl;
    let m = if side >= 0.0 { 1.0 } else { -1.0 };
    let (mv, ph, pl) = (m * v, m * ph, m * pl);
    let q = mv.mul_add(0.5 * mv, ph) + pl;
    finish(v, m, q, rbar)
}

/// The bang-bang law from the mirrored radicand `q = v^2/2 + m rbar x`
/// (`m` the side of the switching curve).
fn finish(v: f64, m: f64, q: f64, rbar: f64) -> BangBang {
    let q = q.max(0.0);
    let v = m * v;
    let s = q.sqrt() / rbar;
    let t_final = v / rbar + 2.0 * s;
    if s == 0.0 {
        // On the switching surface moving towards the origin: constant braking.
        return BangBang {
            t_final,
            s1: t_final,
            u_final: -m,
        };
    }
    BangBang {
        t_final,
        s1: s,
        u_final: m,
    }
}

/// Largest component of `w0` (scaled units) below which
/// [`solve_colinear`] lifts it by a power of two before squaring it
/// (`2^-400`: squares and their double-double low parts stay normal above
/// it).
const NEGLIGIBLE_POSITION: f64 = f64::from_bits((1023 - 400) << 52);

/// The colinear problem from the data's vectors (`z0` along `w0`), along
/// the line of `w0`: `x = |w0|`, `v = (w0 . z0) / |w0|` (along `z0`, with
/// `v = |z0|`, when `w0 = 0`).
/// Both carry a rounding, and next to the switching curve the radicand
/// `v^2/2 + m rbar x` cancels what they carry (T off by 2.2e-10 on data 1e5
/// from the goal); here it is formed in double-double from the components
/// as `(D^2 + 2 m rbar S^(3/2)) / (2 S)`, `D = w0 . z0`, `S = |w0|^2`, so `T`
/// keeps full relative accuracy for the data as given.
pub fn solve_colinear(w0: &[f64], z0: &[f64], rbar: f64) -> BangBang {
    if w0.iter().all(|x| x.abs() < NEGLIGIBLE_POSITION) {
        // A position this far below the move's scale (the caller scales it
        // near 1) would square to zero or lose digits to underflow, and the
        // line's sense, along w0, with it. Lifted by an exact power of two
        // first; beside a velocity near 1 there is no radicand to cancel.
        if let Some((lifted, k)) = crate::scale::lifted(w0) {
            let norm = Dd::dot(&lifted, &lifted).sqrt().value();
            let v = Dd::dot(&lifted, z0).value() / norm;
            return solve_bound(crate::scale::ldexp(norm, -k), v, rbar);
        }
    }
    let dot = Dd::dot(w0, z0);
    let sq = Dd::dot(w0, w0);
    if sq.hi == 0.0 {
        // At the goal: the line is the velocity's, with no radicand to cancel.
        let speed = Dd::dot(z0, z0).sqrt().value();
        return solve_bound(0.0, speed, rbar);
    }
    let norm = sq.sqrt();
    let (x, v) = (norm.value(), dot.value() / norm.value());
    // 2 rbar S^(3/2) and D^2 and D |D|.
    let cube = (sq * norm).scale(2.0 * rbar);
    let d2 = dot * dot;
    let side = if dot.hi >= 0.0 { d2 + cube } else { cube - d2 };
    let m = if side.hi >= 0.0 { 1.0 } else { -1.0 };
    let numerator = d2 + cube.scale(m);
    let q = numerator.value() / (2.0 * sq.value());
    if !(q.is_finite() && x.is_finite() && v.is_finite()) {
        // Squares beyond f64 (the caller scales the data near 1): the plain form.
        return solve_bound(x, v, rbar);
    }
    finish(v, m, q, rbar)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Forward simulation of the bang-bang law in closed form, piece by piece.
    fn simulate(x: f64, v: f64, b: BangBang) -> (f64, f64) {
        let t1 = b.t_final - b.s1;
        let u0 = -b.u_final;
        let (x1, v1) = (x + v * t1 + 0.5 * u0 * t1 * t1, v + u0 * t1);
        let s = b.s1;
        (x1 + v1 * s + 0.5 * b.u_final * s * s, v1 + b.u_final * s)
    }

    #[test]
    fn reaches_the_origin_from_every_quadrant() {
        for &(x, v) in &[
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, 1.0),
            (0.0, -1.0),
            (3.0, -1.0),
            (-2.0, 5.0),
            (0.5, -1.0),
            (-0.5, 1.0),
        ] {
            let b = solve(x, v);
            let (xf, vf) = simulate(x, v, b);
            assert!(
                xf.abs() < 1e-12 && vf.abs() < 1e-12,
                "({x}, {v}) -> ({xf}, {vf}) with {b:?}"
            );
        }
    }

    #[test]
    fn paper_row_alpha_zero() {
        // Table I, alpha = 0: x = sqrt(325), v = -sqrt(17), T = 6.1779, switch at 1.027.
        let b = solve(325f64.sqrt(), -(17f64.sqrt()));
        assert!((b.t_final - 6.1779).abs() < 5e-5);
        assert!((b.t_final - b.s1 - 1.027).abs() < 1e-3);
    }

    #[test]
    fn on_the_switching_surface_brakes_without_switching() {
        let b = solve(-0.5, 1.0);
        assert_eq!((b.t_final, b.s1, b.u_final), (1.0, 1.0, -1.0));
        let b = solve(0.5, -1.0);
        assert_eq!((b.t_final, b.s1, b.u_final), (1.0, 1.0, 1.0));
    }
}
