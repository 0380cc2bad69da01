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

/// Data at the edges of the f64 range, found by feeding the solver random
/// bit patterns and extreme magnitudes; each failed `verify` before its
/// fix. Every one verifies (the trajectory starts at the data, follows the
/// law, and the certificate holds), and where `w0` is negligible beside the
/// velocity, `T` is the closed form `(1 + sqrt 2) |z0| / rbar`.
#[test]
fn edges_of_the_range_verify() {
    type Case = ([f64; 3], [f64; 3], f64, &'static str, bool);
    let cases: [Case; 9] = [
        (
            [
                -1.7293472060690475e308,
                -2.0697826515441946,
                -6.273709312201229e307,
            ],
            [-1.6372551001948675e-308, 4.668628709372021, 0.0],
            6.638691596096621,
            "|w0| above f64::MAX: the plane coordinates overflowed",
            false,
        ),
        (
            [0.0, 1.0536164883811878, -1.5061924628137332e-276],
            [
                -1.4499304589218902e308,
                3.20284169772137,
                -4.114076144503298,
            ],
            6.886960957090972e307,
            "rbar T above f64::MAX: the state was NaN everywhere",
            true,
        ),
        (
            [1.710143729736171e-187, 0.0, -6.929442394889078],
            [
                1.72372849096858e-308,
                -1.940890146504783,
                -8.72156422736715e-34,
            ],
            8.020090477061595e-102,
            "an offset 1e-101 of the move beside the velocity: turn pi in f64",
            true,
        ),
        (
            [0.0, 9.504571173714684, 0.0],
            [
                -2.1859514712557977e-308,
                -4.462886161431547e39,
                -8.90210321409028e-24,
            ],
            3.7235984444877296e-180,
            "|w0|^2 underflowed in scaled units: the bang-bang law mirrored",
            true,
        ),
        (
            [-8.300095916361334, -7.950461829435533e-309, 0.0],
            [
                6.634403357955822e-36,
                -1.039347455459338e-308,
                1.321239659376919e-308,
            ],
            4.646302846662949e-305,
            "|w0|^2 underflowed in scaled units, the other sense",
            true,
        ),
        (
            [
                -5.694539540442694,
                1.1352920160880653e53,
                -6.615587269047742,
            ],
            [0.0, 8.46940450738407, 0.0],
            3.77179461395397e-273,
            "T^2 above f64::MAX in the bang-bang state",
            false,
        ),
        (
            [0.0, 1.870064292660342e-308, 0.0],
            [
                -1.1581046444410514,
                -3.6858750908271064e16,
                -4.011956737827431e-276,
            ],
            1.5484461432303454e308,
            "T^2 below the normal range in the bang-bang state",
            true,
        ),
        (
            [0.0, -1.8095277149523875e-308, -5.63380002017213e-309],
            [
                -1.5823346487502486e-308,
                1.6794621624742232e-75,
                -862443.5754045275,
            ],
            2.522924586230582,
            "subnormal w0: the certificate's unit vector was not one",
            true,
        ),
        (
            [0.0, -6.1198374427420665, -4.791173848767427],
            [
                1.7405425720887766e-284,
                -9.23059175891664e-310,
                1.345825762118653e-308,
            ],
            6.68593781352e-313,
            "subnormal rbar: the acceleration's components are rounded to 2^-1074",
            false,
        ),
    ];
    for (w0, z0, rbar, what, negligible_w0) in cases {
        let (w0, z0) = (Vector3::from(w0), Vector3::from(z0));
        let sol = solve(&w0, &z0, rbar).unwrap_or_else(|e| panic!("{what}: {e}"));
        let v = tangent::verify::verify(&sol);
        assert!(v.check().is_ok(), "{what}: {:?}, {v:?}", v.check());
        if negligible_w0 {
            // |z0| by its largest component: its square may leave f64.
            let m = z0.amax();
            let expected = (1.0 + 2f64.sqrt()) * ((z0 / m).norm() * (m / rbar));
            let off = (sol.t_final() - expected).abs() / expected;
            assert!(
                off < 4.0 * f64::EPSILON,
                "{what}: T {} against {expected}",
                sol.t_final()
            );
        }
    }
}

/// Where the move's positions themselves exceed f64 (`|z0|^2 / rbar` near
/// 1e394 here), `T` and the law are still certified, but the closed-form
/// state, whose rounding is relative to `rbar T^2`, cannot be represented:
/// it is not finite there, and `verify` says so.
#[test]
fn a_motion_beyond_f64_is_certified_but_not_representable() {
    let w0 = Vector3::new(9.06759562461762, -2.8530874205344523e156, 0.0);
    let z0 = Vector3::new(
        7.613932396558705e113,
        -7.837462866165216,
        1.1419563798830517,
    );
    let rbar = 1.8633062954164057e-167;
    let sol = solve(&w0, &z0, rbar).unwrap();
    let (a, b) = sol.law_coefficients();
    let claim = tangent::verify::law::Claim {
        w0: w0.as_slice(),
        z0: z0.as_slice(),
        rbar,
        t_final: sol.t_final(),
        a: a.as_slice(),
        b: b.as_slice(),
    };
    assert!(tangent::verify::law::certify(&claim).unwrap().ok());
    let half = sol.state(0.5 * sol.t_final());
    assert!(half.position.iter().any(|x| !x.is_finite()));
    assert_eq!(
        tangent::verify::verify(&sol).check(),
        Err(tangent::verify::Violation::Start)
    );
}
