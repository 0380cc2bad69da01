//! Invariances of the minimum time (proptest) and bad input without panics.

use nalgebra::{Rotation3, Vector2, Vector3};
use proptest::prelude::*;
use tangent::{solve, solve_slice, verify, InputError, SolveError};

fn v3() -> impl Strategy<Value = Vector3<f64>> {
    (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn t(w: &Vector3<f64>, z: &Vector3<f64>, rbar: f64) -> f64 {
    solve(w, z, rbar).unwrap().t_final()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-10 * a.abs().max(b.abs()).max(1e-300)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn rotation_and_reflection_invariance(w in v3(), z in v3(), axis in v3(), angle in -3.0..3.0f64, rbar in 0.1..5.0f64) {
        prop_assume!(axis.norm() > 1e-3);
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        prop_assert!(close(t(&w, &z, rbar), t(&(r * w), &(r * z), rbar)));
        let m = Vector3::new(-1.0, 1.0, 1.0);
        prop_assert!(close(t(&w, &z, rbar), t(&w.component_mul(&m), &z.component_mul(&m), rbar)));
    }

    #[test]
    fn time_scaling(w in v3(), z in v3(), k in 0.01..100.0f64) {
        // (k^2 w0, k z0) -> k T
        prop_assert!(close(k * t(&w, &z, 1.0), t(&(w * (k * k)), &(z * k), 1.0)));
    }

    #[test]
    fn rbar_scaling(w in v3(), z in v3(), rbar in 0.01..100.0f64) {
        // T(w, z; rbar) = T(w / rbar, z / rbar; 1)
        prop_assert!(close(t(&w, &z, rbar), t(&(w / rbar), &(z / rbar), 1.0)));
    }

    #[test]
    fn planar_problem_embedded_in_any_plane(w in (-2.0..2.0f64, -2.0..2.0f64), z in (-2.0..2.0f64, -2.0..2.0f64), axis in v3(), angle in -3.0..3.0f64) {
        prop_assume!(axis.norm() > 1e-3);
        let t2 = solve(&Vector2::new(w.0, w.1), &Vector2::new(z.0, z.1), 1.0).unwrap().t_final();
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let t3 = t(&(r * Vector3::new(w.0, w.1, 0.0)), &(r * Vector3::new(z.0, z.1, 0.0)), 1.0);
        prop_assert!(close(t2, t3));
    }

    #[test]
    fn continuous_in_the_data(w in v3(), z in v3(), dw in v3(), dz in v3()) {
        // A perturbation of 1e-9 moves T by at most a few times sqrt(1e-9)
        // (T is Hoelder-1/2 at the switching surface, Lipschitz elsewhere).
        let (a, b) = (t(&w, &z, 1.0), t(&(w + dw * 1e-9), &(z + dz * 1e-9), 1.0));
        prop_assert!((a - b).abs() <= 1e-3 * (1.0 + a), "{a} vs {b}");
    }

    #[test]
    fn arbitrary_f64_input_never_panics(w in prop::array::uniform3(any::<f64>()), z in prop::array::uniform3(any::<f64>()), rbar in any::<f64>()) {
        let _ = solve_slice(&w, &z, rbar);
        let _ = solve_slice(&w[..2], &z[..2], rbar);
        let _ = solve_slice(&w[..1], &z[..1], rbar);
    }

    #[test]
    fn extreme_but_finite_input_is_solved_or_rejected(e1 in -300i32..300, e2 in -300i32..300, er in -300i32..300, w in v3(), z in v3()) {
        let (w, z, rbar) = (w * 10f64.powi(e1), z * 10f64.powi(e2), 10f64.powi(er));
        if let Ok(s) = solve(&w, &z, rbar) {
            prop_assert!(s.t_final().is_finite() && s.t_final() >= 0.0);
        }
    }
}

#[test]
fn bad_input_gives_typed_errors() {
    let w = Vector3::new(1.0, 2.0, 3.0);
    assert!(matches!(
        solve(&Vector3::new(f64::NAN, 0.0, 0.0), &w, 1.0),
        Err(SolveError::Input(InputError::NonFinite {
            field: "w0",
            index: 0,
            ..
        }))
    ));
    assert!(matches!(
        solve(&w, &Vector3::new(0.0, f64::INFINITY, 0.0), 1.0),
        Err(SolveError::Input(InputError::NonFinite {
            field: "z0",
            index: 1,
            ..
        }))
    ));
    for rbar in [0.0, -1.0, f64::NAN, f64::INFINITY, -0.0] {
        assert!(
            matches!(
                solve(&w, &w, rbar),
                Err(SolveError::Input(InputError::InvalidBound(_)))
            ),
            "{rbar}"
        );
    }
    assert!(matches!(
        solve_slice(&[1.0, 2.0], &[1.0], 1.0),
        Err(SolveError::Input(InputError::DimensionMismatch {
            w0: 2,
            z0: 1
        }))
    ));
    assert!(matches!(
        solve_slice(&[], &[], 1.0),
        Err(SolveError::Input(InputError::UnsupportedDimension(0)))
    ));
    assert!(matches!(
        solve_slice(&[1.0; 4], &[1.0; 4], 1.0),
        Err(SolveError::Input(InputError::UnsupportedDimension(4)))
    ));
    // T = 2 sqrt(|w0| / rbar) ~ 1e310 does not fit in f64 (rbar subnormal).
    assert!(matches!(
        solve(&(w * 1e300), &w, 1e-320),
        Err(SolveError::Input(InputError::OutOfRange {
            field: "w0",
            ..
        }))
    ));
}

#[test]
fn rest_and_one_dimensional_cases() {
    let s = solve(&Vector3::zeros(), &Vector3::zeros(), 1.0).unwrap();
    assert_eq!(s.t_final(), 0.0);
    // 1-D along x: x = 1, v = 0, rbar = 1: T = 2.
    let s = solve_slice(&[1.0], &[0.0], 1.0).unwrap();
    assert!((s.t_final() - 2.0).abs() < 1e-15);
    // w0 = 0 with velocity: go out and come back, T = (1 + sqrt 2) v / rbar.
    let s = solve(&Vector3::zeros(), &Vector3::new(0.0, 2.0, 0.0), 1.0).unwrap();
    assert!((s.t_final() - 2.0 * (1.0 + 2f64.sqrt())).abs() < 1e-13);
    assert!(verify::verify(&s).check().is_ok());
}

#[test]
fn control_and_state_agree_with_the_papers_tau() {
    // Solve in the frame of eq. (8) (corrected) and map back with Lambda = tau'.
    let w0 = Vector3::new(0.3, -0.8, 0.5);
    let z0 = Vector3::new(0.6, 0.2, -0.4);
    let s3 = solve(&w0, &z0, 1.5).unwrap();
    let tau = tangent::plane::paper_tau(&w0, &z0).unwrap();
    let s2 = solve(&(tau * w0), &(tau * z0), 1.5).unwrap();
    assert!((s3.t_final() - s2.t_final()).abs() < 1e-13);
    for k in 0..=10 {
        let t = s3.t_final() * k as f64 / 10.0;
        let (a3, a2) = (s3.state(t), s2.state(t));
        assert!((a3.acceleration - tau.transpose() * a2.acceleration).norm() < 1e-12);
        assert!((a3.position - tau.transpose() * a2.position).norm() < 1e-12);
    }
}

#[test]
fn forward_simulation_reaches_the_goal() {
    // Independent of the closed forms: integrate the law forward with RK4.
    let w0 = Vector3::new(1.0, 0.5, -0.2);
    let z0 = Vector3::new(-0.3, 0.8, 0.4);
    let s = solve(&w0, &z0, 2.0).unwrap();
    let n = 200_000;
    let h = s.t_final() / n as f64;
    let (mut x, mut v) = (w0, z0);
    for k in 0..n {
        let t = k as f64 * h;
        let (a0, am, a1) = (
            s.acceleration(t),
            s.acceleration(t + 0.5 * h),
            s.acceleration(t + h),
        );
        x += h * v + h * h / 6.0 * (a0 + 2.0 * am);
        v += h / 6.0 * (a0 + 4.0 * am + a1);
    }
    assert!(x.norm() < 1e-9 && v.norm() < 1e-9, "{x:?} {v:?}");
}

#[test]
fn regression_underflowed_position_is_solved_not_hung() {
    // |w0| / rbar = 1e-372 underflowed to zero and sent NaN into an SVD that
    // never returned; the SVD is capped, and the data is now solved in
    // units scaled by powers of two, where nothing underflows (T ~ 1e-186).
    let w = Vector3::new(
        1.1908176562053385e-172,
        3.822422917058244e-173,
        -1.7560390455305113e-172,
    );
    let z = Vector3::new(17697787597903.96, 18283086970769.31, -13214233395346.842);
    let s = solve(&w, &z, 1.0000000000000005e200).unwrap();
    let v = verify::verify(&s);
    assert!(v.check().is_ok() && s.t_final() > 1e-190, "{v:?}");
}

/// Two states next to the switching surface that the 1e7-case run found
/// unsolved: the first just below the edge chart's range, the second where
/// the table's start is poor; both are solved by the kappa Newton and the
/// refinement on the state equations.
#[test]
fn regression_switching_surface_cases_of_the_ten_million_run() {
    let cases = [
        (
            [0.5317140387544926, 1.093841626459915, 0.3630437799857046],
            [
                -0.8175413713493164,
                -1.6816175290946698,
                -0.5581718114262304,
            ],
        ),
        (
            [0.7389586448520598, 0.9081683748474992, -0.8902625897880729],
            [-1.050563355652143, -1.308755824378917, 1.263229028325893],
        ),
    ];
    for (w, z) in cases {
        let s = solve(&Vector3::from(w), &Vector3::from(z), 1.5).unwrap();
        assert!(verify::verify(&s).check().is_ok());
    }
}

/// Third case of the 1e7-case run: the refinement on the state equations
/// stops at a relative residual of 6e-12, inside the verification contract.
#[test]
fn regression_switching_surface_refinement_floor() {
    let w = Vector3::new(0.4910251184063111, 0.4637525338210865, 1.148061418006064);
    let z = Vector3::new(
        -0.7369096480597281,
        -0.6959772901226692,
        -1.7229544424819372,
    );
    let s = solve(&w, &z, 1.5).unwrap();
    assert!(verify::verify(&s).check().is_ok());
}

/// Fourth case of the 1e7-case run: |P| ~ 1e7 (the control turns in the last
/// 1e-7 of the move), which the forward quadrature must resolve.
#[test]
fn regression_a_large_costate() {
    let w = Vector3::new(-1.6242425826792244, -0.5902311150253797, 0.6184116228769819);
    let z = Vector3::new(2.0765243569830436, 0.7545882579195208, -0.7906131376583005);
    let s = solve(&w, &z, 1.5).unwrap();
    assert!(verify::verify(&s).check().is_ok());
}

/// Fifth case of the 1e7-case run: the refinement was accepted on a residual
/// measured differently from the verification's; both now use one measure.
#[test]
fn regression_refinement_accepted_in_the_verification_measure() {
    let w = Vector3::new(
        -0.3752542404372665,
        -0.3469859902371589,
        -0.46588199001462177,
    );
    let z = Vector3::new(0.7825878782922868, 0.7234348887061416, 0.9689615789689257);
    let s = solve(&w, &z, 1.5).unwrap();
    assert!(
        verify::verify(&s).check().is_ok(),
        "{:?}",
        verify::verify(&s)
    );
}

/// Sixth case of the 1e7-case run: the state refinement stopped at 9e-12
/// while it dropped singular values below 1e-13 of the largest; it now
/// reaches rounding level.
#[test]
fn regression_refinement_uses_the_near_null_direction() {
    let w = Vector3::new(-1.292731195660577, -0.9942032956976216, 0.22195849750983582);
    let z = Vector3::new(1.7453070280969811, 1.3422696572978239, -0.29966600069287774);
    let s = solve(&w, &z, 1.5).unwrap();
    let v = verify::verify(&s);
    assert!(v.check().is_ok() && v.start_error < 1e-13, "{v:?}");
}

/// `solve_batch` returns, in input order, exactly what `solve` returns for
/// each problem, bad problems included (as their own errors), through every
/// path of the solver, for a length that is no multiple of a task.
#[test]
fn solve_batch_is_solve_in_parallel() {
    let mut problems: Vec<_> = tangent::bench::cases(20_003, 5)
        .into_iter()
        .map(|(w, z)| (w, z, 2.0))
        .collect();
    problems[17].2 = -1.0;
    problems[4000].0.x = f64::NAN;
    // At rest, colinear, next to the switching surface (zp = 1e-7), at the
    // ends of the f64 range, near bang-bang.
    problems[5] = (Vector3::zeros(), Vector3::zeros(), 2.0);
    problems[6] = (
        Vector3::new(1.0, 2.0, 3.0),
        Vector3::new(-2.0, -4.0, -6.0),
        1.0,
    );
    problems[7] = (
        Vector3::new(0.4608, 0.0, 0.0),
        Vector3::new(-0.96, 1e-7, 0.0),
        1.0,
    );
    problems[8] = (
        Vector3::new(1e-300, 0.0, 0.0),
        Vector3::new(0.0, 1e-300, 0.0),
        1e300,
    );
    problems[9] = (
        Vector3::new(1e300, 0.0, 0.0),
        Vector3::new(0.0, 1e150, 0.0),
        1e-10,
    );
    problems[10] = (
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(-1.0, 1e-9, 0.0),
        1.0,
    );
    let batch = tangent::solve_batch(&problems);
    assert_eq!(batch.len(), problems.len());
    // Into a reused vector with stale contents: the same results, nothing left over.
    let mut into = vec![solve(&problems[1].0, &problems[1].1, 2.0); 25_000];
    tangent::solve_batch_into(&problems, &mut into);
    assert_eq!(format!("{into:?}"), format!("{batch:?}"));
    for (k, ((w, z, r), got)) in problems.iter().zip(&batch).enumerate() {
        // (Compared as text: an error carrying NaN is not equal to itself.)
        assert_eq!(
            format!("{got:?}"),
            format!("{:?}", solve(w, z, *r)),
            "problem {k}"
        );
    }
    assert!(batch[17].is_err() && batch[4000].is_err());
    assert_eq!(batch.iter().filter(|r| r.is_err()).count(), 2);
}
