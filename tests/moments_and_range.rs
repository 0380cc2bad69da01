//! The closed-form moments against the double-double reference over a grid
//! of P (through the small-|P| series, across |P| = 0.25, to near bang-bang
//! and large |P|), and the `OutOfRange` boundaries on both sides.

mod common;

use common::{d, reference_moments};
use nalgebra::Vector3;
use tangent::solver::integrals::Line;
use tangent::solver::{MAX_SCALED, MIN_SCALED};
use tangent::{solve, InputError, SolveError};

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
fn out_of_range_boundaries_hold_on_both_sides() {
    let z = Vector3::new(0.0, 1.0, 0.0);
    let is_range = |r: Result<tangent::Solution<3>, SolveError>| {
        matches!(r, Err(SolveError::Input(InputError::OutOfRange { .. })))
    };
    for rbar in [1.0, 1e-3, 1e3] {
        // |w0| / rbar just inside and just outside [MIN_SCALED, MAX_SCALED].
        let inside_hi = Vector3::new(MAX_SCALED * rbar * 0.999, 0.0, 0.0);
        let outside_hi = Vector3::new(MAX_SCALED * rbar * 1.001, 0.0, 0.0);
        let inside_lo = Vector3::new(MIN_SCALED * rbar * 1.001, 0.0, 0.0);
        let outside_lo = Vector3::new(MIN_SCALED * rbar * 0.999, 0.0, 0.0);
        let zs = z * rbar; // a velocity well inside the range
        assert!(
            solve(&inside_hi, &zs, rbar).is_ok(),
            "rbar {rbar}: |w0| just below the top"
        );
        assert!(
            is_range(solve(&outside_hi, &zs, rbar)),
            "rbar {rbar}: |w0| just above the top"
        );
        assert!(
            solve(&inside_lo, &zs, rbar).is_ok(),
            "rbar {rbar}: |w0| just above the bottom"
        );
        assert!(
            is_range(solve(&outside_lo, &zs, rbar)),
            "rbar {rbar}: |w0| just below the bottom"
        );
        // The same for z0, with w0 well inside.
        let w = Vector3::new(rbar, 0.0, 0.0);
        assert!(solve(&w, &(z * (MAX_SCALED * rbar * 0.999)), rbar).is_ok());
        assert!(is_range(solve(
            &w,
            &(z * (MAX_SCALED * rbar * 1.001)),
            rbar
        )));
        assert!(solve(&w, &(z * (MIN_SCALED * rbar * 1.001)), rbar).is_ok());
        assert!(is_range(solve(
            &w,
            &(z * (MIN_SCALED * rbar * 0.999)),
            rbar
        )));
        // Zero is not out of range.
        assert!(solve(&Vector3::zeros(), &zs, rbar).is_ok());
    }
}
