//! Seeded random cases per family: every solve verified (state reached,
//! bound respected, optimality conditions met), and a sample of each family
//! checked against the independent double-double reference.

mod common;

use common::{family, reference_time, FAMILIES};
use tangent::{plane, solve, verify, Case};

/// Cases per family in the default suite (release mode, on every core:
/// about 2.5 minutes on two); the ignored tests below run 10^7.
const N: usize = 1_000_000;
/// Cases per family checked against the high-precision reference.
const N_REFERENCE: usize = 150;

fn run_family(name: &str, n: usize, seed: u64) {
    use rayon::prelude::*;
    let cases = family(name, n, seed);
    assert_eq!(
        cases.len(),
        n,
        "{name}: the generator made {} cases",
        cases.len()
    );
    // (start error, |H(0)|, control norm error) per case, or the failure.
    let results: Vec<Result<[f64; 3], String>> = cases
        .par_iter()
        .enumerate()
        .map(|(k, (w0, z0, rbar))| {
            let s = solve(w0, z0, *rbar).map_err(|e| {
                format!("{name} case {k}: {e} for w0 = {w0:?}, z0 = {z0:?}, rbar = {rbar}")
            })?;
            let v = verify::verify(&s);
            v.check().map_err(|why| {
                format!("{name} case {k}: {why}: {v:?}\nw0 = {w0:?}, z0 = {z0:?}, rbar = {rbar}")
            })?;
            Ok([v.start_error, v.hamiltonian.abs(), v.control_norm_error])
        })
        .collect();
    let mut worst = [0.0f64; 3];
    for r in &results {
        match r {
            Ok(x) => {
                for (w, v) in worst.iter_mut().zip(x) {
                    *w = w.max(*v);
                }
            }
            Err(why) => panic!("{why}"),
        }
    }
    eprintln!(
        "{name}: {n} cases verified; worst start error {:.1e}, |H(0)| {:.1e}, control norm {:.1e}",
        worst[0], worst[1], worst[2]
    );
}

#[test]
fn every_family_verifies() {
    for (i, name) in FAMILIES.iter().enumerate() {
        run_family(name, N, 1000 + i as u64);
    }
}

macro_rules! ten_million {
    ($($name:ident: $family:literal, $seed:literal;)*) => {$(
        #[test]
        #[ignore = "10^7 cases: run with --ignored in release mode (a few minutes each)"]
        fn $name() {
            run_family($family, 10_000_000, $seed);
        }
    )*};
}

ten_million! {
    ten_million_uniform: "uniform", 2000;
    ten_million_near_colinear: "near_colinear", 2001;
    ten_million_switching_surface: "switching_surface", 2002;
    ten_million_extreme_ratio: "extreme_ratio", 2003;
    ten_million_magnitudes: "magnitudes", 2004;
    ten_million_colinear: "colinear", 2005;
}

/// Relative error of T against the reference, for the planar cases of a family.
fn reference_errors(name: &str, seed: u64) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    for (w0, z0, rbar) in family(name, 4 * N_REFERENCE, seed) {
        // Non-converged switching-surface cases are counted by their own test.
        let Ok(s) = solve(&w0, &z0, rbar) else {
            continue;
        };
        let Case::Planar { p_normalized, .. } = s.case else {
            continue;
        };
        let red = plane::reduce(&w0, &z0);
        let w = [red.w[0] / rbar, red.w[1] / rbar];
        let z = [red.z[0] / rbar, red.z[1] / rbar];
        let (t_ref, res) = reference_time(w, z, s.t_final(), [s.law.e.x, s.law.e.y], p_normalized);
        assert!(
            res < 1e-16,
            "{name}: reference did not converge ({res:e}) for {w0:?} {z0:?}"
        );
        // Distance of the data from the switching surface, |J + sqrt 2|.
        let g = (z[0] / w[0].sqrt() + std::f64::consts::SQRT_2).hypot(z[1] / w[0].sqrt());
        let v = verify::verify(&s);
        out.push((
            (s.t_final() - t_ref).abs() / t_ref,
            g,
            (v.start_error + f64::EPSILON) * v.conditioning,
        ));
        if out.len() == N_REFERENCE {
            break;
        }
    }
    out
}

#[test]
fn minimum_time_matches_the_high_precision_reference() {
    for (i, name) in FAMILIES.iter().enumerate() {
        if *name == "colinear" {
            continue;
        }
        let errs = reference_errors(name, 3000 + i as u64);
        let worst = errs.iter().map(|e| e.0).fold(0.0, f64::max);
        eprintln!(
            "{name}: worst relative T error {worst:.2e} over {} cases",
            errs.len()
        );
        for (e, g, forward) in &errs {
            // Near the switching surface T is only Hoelder-1/2 in the data:
            // the solution is exact for data perturbed by its backward error,
            // which moves T by that times the condition number.
            let allowed = 1e-12 + tangent::tolerances::CONDITIONING_FACTOR * forward;
            assert!(
                *e <= allowed,
                "{name}: relative T error {e:e} > {allowed:e} at |J + sqrt 2| = {g:e}"
            );
        }
    }
}
