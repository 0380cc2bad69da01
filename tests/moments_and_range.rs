//! The closed-form moments against the double-double reference over a grid
//! of P (through the small-|P| series, across |P| = 0.25, to near bang-bang
//! and large |P|), and the `OutOfRange` boundaries on both sides.

mod common;

use common::{d, reference_moments};
use nalgebra::Vector3;
use tangent::solver::integrals::Line;
use tangent::{solve, solve_slice, InputError, SolveError};

#[test]
fn closed_form_moments_match_the_reference_over_a_grid_of_p() {
    let mut worst: f64 = 0.0;
    let mut cases = 0;
    // |P| log-spaced from 1e-6 to 1e4, with extra points around 0.25; the
    // angle of P over a half-turn and next to pi (near bang-bang).
    let mut radii: Vec<f64> = (0..=50)
        .map(|k| 10f64.powf(-6.0 + 10.0 * k as f64 / 50.0))
        .collect();
    radii.extend([0.2, 0.24, 0.249, 0.2499, 0.25, 0.2501, 0.251, 0.26, 0.3]);
    use std::f64::consts::{FRAC_PI_2, PI};
    let angles = [
        0.0,
        0.3,
        1.0,
        FRAC_PI_2,
        2.0,
        2.8,
        PI - 4e-2,
        PI - 1.6e-3,
        PI - 9e-5,
        -0.7,
        -2.5,
    ];
    for &r in &radii {
        for &phi in &angles {
            let p = [r * f64::cos(phi), r * f64::sin(phi)];
            let full = Line::new(p).full();
            let (a, b) = reference_moments([d(p[0]), d(p[1])]);
            // Relative to the moments' size (|A|, |B| are at most 1 and 1/2).
            let scale = (full.a[0].hypot(full.a[1])).max(1e-300);
            let err_a = (full.a[0] - a[0].hi()).hypot(full.a[1] - a[1].hi()) / scale;
            let scale_b = (full.b[0].hypot(full.b[1])).max(1e-300);
            let err_b = (full.b[0] - b[0].hi()).hypot(full.b[1] - b[1].hi()) / scale_b;
            worst = worst.max(err_a).max(err_b);
            assert!(
                err_a < 1e-13 && err_b < 1e-13,
                "P = {p:?}: A error {err_a:e}, B error {err_b:e}"
            );
            cases += 1;
        }
    }
    println!("moments: {cases} values of P, largest relative error {worst:e}");
    assert_eq!(cases, radii.len() * angles.len());
}

#[test]
fn out_of_range_only_when_t_leaves_the_normal_range() {
    let is_range = |r: Result<tangent::Solution<3>, SolveError>| {
        matches!(r, Err(SolveError::Input(InputError::OutOfRange { .. })))
    };
    let x = |v: f64| Vector3::new(v, 0.0, 0.0);
    let zero = Vector3::zeros();
    // Rest to rest, T = 2 sqrt(|w0| / rbar): 2e307 is finite, 2e308 is not.
    let t = solve(&x(1e307), &zero, 1e-307).unwrap().t_final();
    assert!((t / 2e307 - 1.0).abs() < 1e-15, "{t}");
    assert!(is_range(solve(&x(1e308), &zero, 1e-308)));
    // 2e-300 is normal, 2e-308 is below f64::MIN_POSITIVE.
    let t = solve(&x(1e-300), &zero, 1e300).unwrap().t_final();
    assert!((t / 2e-300 - 1.0).abs() < 1e-15, "{t}");
    assert!(is_range(solve(&x(1e-308), &zero, 1e308)));
    // From the goal at speed v: brake, come back, T = (1 + sqrt 2) v / rbar:
    // 2.4e307 is finite, 2.4e308 is not.
    let y = |v: f64| Vector3::new(0.0, v, 0.0);
    let t = solve(&zero, &y(1e300), 1e-7).unwrap().t_final();
    assert!((t / (1.0 + 2f64.sqrt()) / 1e307 - 1.0).abs() < 1e-15, "{t}");
    assert!(is_range(solve(&zero, &y(1e300), 1e-8)));
    // Zero is not out of range, and tiny or huge data with a moderate T is
    // solved and verified (the example among them).
    assert_eq!(solve(&zero, &zero, 1e-300).unwrap().t_final(), 0.0);
    for (w0, z0, rbar) in [
        (x(1e-300), y(1e-300), 1e300),
        (x(1e300), y(1e145), 1e-10),
        (x(1e-310), y(0.0), 1e-310),
        (
            Vector3::new(3e200, -1e200, 2e200),
            Vector3::new(1e100, 1e100, -2e100),
            7.0,
        ),
    ] {
        let s = solve(&w0, &z0, rbar).unwrap();
        let v = tangent::verify::verify(&s);
        assert!(v.check().is_ok(), "{w0:?} {z0:?} {rbar}: {v:?}");
    }
}

/// The problem's invariances hold exactly in floating point: scaling
/// `(w0, z0)` by `(k^2, k)` with `k = 2^{+-500}` scales `T` by `k`, and
/// scaling `(w0, z0, rbar)` by `2^{+-700}` leaves it unchanged, bit for bit.
#[test]
fn power_of_two_scalings_scale_t_exactly() {
    use tangent::rng::SplitMix64;
    let mut g = SplitMix64::new(77);
    let two = |n: i32| 2f64.powi(n);
    for _ in 0..2000 {
        let v = |g: &mut SplitMix64| {
            Vector3::new(
                g.uniform(-1.0, 1.0),
                g.uniform(-1.0, 1.0),
                g.uniform(-1.0, 1.0),
            )
        };
        let (w0, z0, rbar) = (v(&mut g), v(&mut g), g.uniform(0.5, 3.0));
        let t = solve(&w0, &z0, rbar).unwrap().t_final();
        for n in [500, -500] {
            let k = two(n);
            let tk = solve(&(w0 * k * k), &(z0 * k), rbar).unwrap().t_final();
            assert_eq!(tk, t * k, "k = 2^{n}: {w0:?} {z0:?} {rbar}");
        }
        for n in [700, -700] {
            let c = two(n);
            let tc = solve(&(w0 * c), &(z0 * c), rbar * c).unwrap().t_final();
            assert_eq!(tc, t, "c = 2^{n}: {w0:?} {z0:?} {rbar}");
        }
    }
}

/// 1-D data on and next to the switching curve `w0 = -z0 |z0| / (2 rbar)`,
/// with `rbar` not a power of two: `T` against the same formula in
/// double-double from the exact f64 data, to 4 eps relative.
#[test]
fn one_d_time_is_forward_accurate_at_the_switching_curve() {
    use tangent::rng::SplitMix64;
    let mut g = SplitMix64::new(31);
    let mut worst = 0.0f64;
    for k in 0..20_000 {
        let rbar = g.uniform(0.3, 7.0);
        let z = g.uniform(-3.0, 3.0);
        let off = 10f64.powf(g.uniform(-16.0, -3.0)) * if k % 2 == 0 { 1.0 } else { -1.0 };
        let w = -z * z.abs() / (2.0 * rbar) * (1.0 + off);
        // Reference: mirror so that z|z|/2 + rbar w >= 0, then
        // T = (z + 2 sqrt(z^2/2 + rbar w)) / rbar, all in double-double.
        let side = d(z) * d(z.abs()) * 0.5 + d(rbar) * d(w);
        let m = if side.hi() >= 0.0 { 1.0 } else { -1.0 };
        let (wm, zm) = (d(m * w), d(m * z));
        let q = zm * zm * 0.5 + d(rbar) * wm;
        let t_ref = ((zm + q.sqrt() * 2.0) / d(rbar)).hi();
        let t = solve_slice(&[w], &[z], rbar).unwrap().t_final();
        worst = worst.max((t - t_ref).abs() / t_ref);
    }
    println!("1-D at the switching curve: worst relative T error {worst:e}");
    assert!(worst <= 4.0 * f64::EPSILON, "{worst:e}");
}
