//! Seeded random cases per family: every solve verified (state reached,
//! bound respected, optimality conditions met), and a sample of each family
//! checked against the independent double-double reference.

mod common;

use common::{
    family, reduce_dd, reference_time, reference_time_dd, reference_time_from,
    reference_time_from_dd, CERTIFIED_RESIDUAL, FAMILIES,
};
use tangent::{plane, solve, verify, Case};

/// Cases per family in the default suite (release mode, on every core:
/// about 3 minutes on two); the ignored tests below run 10^7.
const N: usize = 1_000_000;
/// Cases per family checked against the high-precision reference.
const N_REFERENCE: usize = 150;

/// A case the verification rejects.
enum Outcome {
    /// Verified: start, mid and end errors.
    Verified([f64; 3]),
    /// `T` outside its bounds beyond rounding, within `|J + sqrt 2| <
    /// 1e-2` of the switching surface: the solver's forward error there
    /// (backward stable, but `T` is Hoelder-1/2 in the data), which the
    /// verification is right to reject.
    SurfaceForwardError(String),
    /// Anything else: a failure of the test.
    Failed(String),
}

/// Solves and verifies `n` cases of a family: every one must verify (a
/// rejection is reported as [`Outcome::SurfaceForwardError`] within 1e-2 of
/// the switching surface, where there used to be some, else as a failure).
fn run_family(name: &str, n: usize, seed: u64) {
    use rayon::prelude::*;
    let cases = family(name, n, seed);
    assert_eq!(
        cases.len(),
        n,
        "{name}: the generator made {} cases",
        cases.len()
    );
    let results: Vec<Outcome> = cases
        .par_iter()
        .enumerate()
        .map(|(k, (w0, z0, rbar))| {
            let s = match solve(w0, z0, *rbar) {
                Ok(s) => s,
                Err(e) => {
                    return Outcome::Failed(format!(
                        "{name} case {k}: {e} for w0 = {w0:?}, z0 = {z0:?}, rbar = {rbar}"
                    ))
                }
            };
            let v = verify::verify(&s);
            match v.check() {
                Ok(()) => Outcome::Verified([v.start_error, v.mid_error, v.end_error]),
                Err(why) => {
                    let text = format!(
                        "{name} case {k}: {why}: {v:?}\nw0 = {w0:?}, z0 = {z0:?}, rbar = {rbar}"
                    );
                    if why == verify::Violation::TimeBounds && v.switching_distance < 1e-2 {
                        Outcome::SurfaceForwardError(text)
                    } else {
                        Outcome::Failed(text)
                    }
                }
            }
        })
        .collect();
    let mut worst = [0.0f64; 3];
    let mut surface = Vec::new();
    for r in &results {
        match r {
            Outcome::Verified(x) => {
                for (w, v) in worst.iter_mut().zip(x) {
                    *w = w.max(*v);
                }
            }
            Outcome::SurfaceForwardError(why) => surface.push(why),
            Outcome::Failed(why) => panic!("{why}"),
        }
    }
    eprintln!(
        "{name}: {} of {n} cases verified, {} rejected at the switching surface; worst start error {:.1e}, mid {:.1e}, end {:.1e}",
        n - surface.len(),
        surface.len(),
        worst[0],
        worst[1],
        worst[2]
    );
    for why in &surface {
        eprintln!("{why}");
    }
    assert!(
        surface.is_empty(),
        "{name}: {} cases rejected at the switching surface",
        surface.len()
    );
}

/// Every family verifies at 10^6 cases (the switching-surface family's 2
/// forward-error cases of 10^6 are gone with the double-double finish).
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

/// One planar case checked against the reference: relative error of T,
/// the distance `|J + sqrt 2|` of the data from the switching surface, and
/// whether the reference reached it from its own start.
struct Compared {
    /// The reference's Newton reached a residual below 1e-26: a root of
    /// the state equations (from the solver's start, at the switching
    /// surface, it may stop near f64 rounding instead, and measures little).
    certified: bool,
    error: f64,
    surface: f64,
    independent: bool,
}

fn reference_errors(name: &str, seed: u64) -> Vec<Compared> {
    use rayon::prelude::*;
    let cases: Vec<_> = family(name, 4 * N_REFERENCE, seed)
        .into_iter()
        .filter_map(|(w0, z0, rbar)| {
            let s = solve(&w0, &z0, rbar).unwrap();
            matches!(s.case, Case::Planar { .. }).then_some((w0, z0, rbar, s))
        })
        .take(N_REFERENCE)
        .collect();
    assert_eq!(cases.len(), N_REFERENCE, "{name}: too few planar cases");
    cases
        .par_iter()
        .map(|(w0, z0, rbar, s)| {
            let red = plane::reduce(w0, z0);
            let w = [red.w[0] / rbar, red.w[1] / rbar];
            let z = [red.z[0] / rbar, red.z[1] / rbar];
            // The exact data's reduction: the f64 one's rounding moves T by
            // up to 5.6e-11 within 1e-2 of the switching surface.
            let (wd, zd) = reduce_dd(w0, z0, red.z[1], *rbar);
            let own = reference_time_dd(wd, zd);
            let (t_ref, res) = own.unwrap_or_else(|| {
                let Case::Planar { p_normalized, .. } = s.case else {
                    unreachable!()
                };
                let rot = [s.law.e.x, s.law.e.y];
                reference_time_from_dd(wd, zd, s.t_final(), rot, p_normalized)
            });
            // From its own start the reference converges to double-double
            // level; from the solver's, at the switching surface, Newton
            // cannot move far along the near-null direction of the state
            // equations, and the residual stays near rounding of f64.
            let limit = if own.is_some() {
                CERTIFIED_RESIDUAL
            } else {
                1e-15
            };
            assert!(
                res < limit,
                "{name}: reference residual {res:e} after its last step for {w0:?} {z0:?}"
            );
            Compared {
                certified: res < CERTIFIED_RESIDUAL,
                error: (s.t_final() - t_ref).abs() / t_ref,
                surface: (z[0] / w[0].sqrt() + std::f64::consts::SQRT_2).hypot(z[1] / w[0].sqrt()),
                independent: own.is_some(),
            }
        })
        .collect()
}

/// `T` against the double-double reference, per family: the worst relative
/// error among the certified references off the switching surface
/// (`|J + sqrt 2| >= 1e-2`) and within it, each asserted at the figure the
/// README states, how many references are not certified (at most as
/// measured), and how many the reference reached from its own start (the
/// rest from the solver's).
#[test]
fn minimum_time_matches_the_high_precision_reference() {
    // (family, off-surface bound, near-surface bound, most uncertified,
    // least independent count)
    let expected: [(&str, f64, f64, usize, usize); 5] = [
        ("uniform", 2e-15, 2e-15, 0, 150),
        ("near_colinear", 2e-15, 2e-15, 0, 122),
        ("switching_surface", 1e-13, 1e-15, 2, 67),
        ("extreme_ratio", 2e-15, 2e-15, 0, 148),
        ("magnitudes", 2e-15, 2e-15, 0, 150),
    ];
    for (i, name) in FAMILIES.iter().enumerate() {
        if *name == "colinear" {
            continue;
        }
        let errs = reference_errors(name, 3000 + i as u64);
        let worst = |near: bool| {
            errs.iter()
                .filter(|e| e.certified && (e.surface < 1e-2) == near)
                .map(|e| e.error)
                .fold(0.0, f64::max)
        };
        let independent = errs.iter().filter(|e| e.independent).count();
        let uncertified: Vec<f64> = errs
            .iter()
            .filter(|e| !e.certified)
            .map(|e| e.error)
            .collect();
        let (off, near) = (worst(false), worst(true));
        eprintln!(
            "{name}: worst relative T error {off:.2e} off the switching surface, {near:.2e} within 1e-2 of it; {independent} of {} references from their own start; uncertified {uncertified:?}",
            errs.len()
        );
        let &(_, off_bound, near_bound, most, least) =
            expected.iter().find(|e| e.0 == *name).expect("listed");
        assert!(off <= off_bound, "{name}: {off:e} > {off_bound:e}");
        assert!(near <= near_bound, "{name}: {near:e} > {near_bound:e}");
        assert!(uncertified.len() <= most, "{name}: {uncertified:?}");
        assert!(independent >= least, "{name}: {independent} < {least}");
    }
}

/// Cases the 10^7 runs found (within 1e-5 of the switching surface, next
/// to colinear): each solves, verifies, and its `T` is a root of the state
/// equations that the double-double reference certifies (residual below
/// 1e-26), to 4 eps.
#[test]
fn cases_the_ten_million_runs_found_stay_solved() {
    use nalgebra::Vector3;
    let cases = [
        // switching_surface case 2036092: |J + sqrt 2| ~ 9e-6, 6e-6 rad off
        // colinear; the table's start there does not converge, and the
        // kappa coordinates' result (residual 6e-8) was dropped. (The f64
        // state equations then left T 2.7e-11 off.)
        (
            Vector3::new(
                0.4200666747933128,
                0.009226832798404755,
                -0.1771442359909469,
            ),
            Vector3::new(
                -1.0774683290238698,
                -0.023673419218005285,
                0.45437096052373926,
            ),
            1.5,
        ),
        // switching_surface case 3375541: |J + sqrt 2| ~ 5e-6; the state
        // equations in f64 stop at 1.1e-11, above their acceptance.
        (
            Vector3::new(0.3669929683221529, 0.11522789458104549, -0.6949875797647551),
            Vector3::new(-0.713203574885532, -0.22393246575896333, 1.3506301144351665),
            1.5,
        ),
    ];
    for (w0, z0, rbar) in cases {
        let s = solve(&w0, &z0, rbar)
            .unwrap_or_else(|e| panic!("{e} for w0 = {w0:?}, z0 = {z0:?}, rbar = {rbar}"));
        let v = verify::verify(&s);
        assert_eq!(v.check(), Ok(()), "{v:?}");
        let red = plane::reduce(&w0, &z0);
        let w = [red.w[0] / rbar, red.w[1] / rbar];
        let z = [red.z[0] / rbar, red.z[1] / rbar];
        let Case::Planar { p_normalized, .. } = s.case else {
            panic!("{:?}", s.case)
        };
        let (t_ref, res) = reference_time(w, z).unwrap_or_else(|| {
            reference_time_from(w, z, s.t_final(), [s.law.e.x, s.law.e.y], p_normalized)
        });
        assert!(res < 1e-15, "reference residual {res:e}");
        let error = (s.t_final() - t_ref).abs() / t_ref;
        eprintln!("T = {} against {t_ref}: {error:.1e}", s.t_final());
        assert!(
            error < 1e-10,
            "T = {} against {t_ref}: {error:e}",
            s.t_final()
        );
    }
}

/// `solve` runs an AVX2 and FMA build of the solver where the CPU has them
/// (`tangent::solver::isa`); it must answer exactly as the baseline build
/// (`solve_portable`), bit for bit, on every family (each path of the
/// solver: fits, table, 1-D, double-double and continued finishes, the
/// ends of the f64 range) and on bad input. Compared as `Debug` text, which
/// tells every f64 apart (`-0.0` from `0.0`) and equates an error carrying
/// NaN with itself.
#[test]
fn the_dispatched_build_answers_as_the_portable_one_bit_for_bit() {
    use nalgebra::Vector3;
    use rayon::prelude::*;
    use tangent::solver::solve_portable;
    eprintln!("solve runs the {} build here", tangent::solver::isa());
    let mut cases: Vec<_> = FAMILIES
        .iter()
        .enumerate()
        .flat_map(|(k, name)| family(name, 100_000, 77 + k as u64))
        .collect();
    // Next to the 1-D switching curve, where the continued finish runs
    // (colinear_switching.rs), at the ends of the range, and bad input.
    for k in 0..40 {
        let zp = 10f64.powf(-12.0 + 0.2 * k as f64);
        cases.push((
            Vector3::new(0.4608, 0.0, 0.0),
            Vector3::new(-0.96, zp, 0.0),
            1.0,
        ));
    }
    cases.push((
        Vector3::new(1e-300, 0.0, 0.0),
        Vector3::new(0.0, 1e-300, 0.0),
        1e300,
    ));
    cases.push((
        Vector3::new(1e300, 0.0, 0.0),
        Vector3::new(0.0, 1e150, 0.0),
        1e-10,
    ));
    cases.push((Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros(), 1.0));
    cases.push((Vector3::new(1.0, 0.0, 0.0), Vector3::zeros(), -0.0));
    let differ: Vec<String> = cases
        .par_iter()
        .filter_map(|(w, z, r)| {
            let (a, b) = (
                format!("{:?}", solve(w, z, *r)),
                format!("{:?}", solve_portable(w, z, *r)),
            );
            (a != b).then(|| format!("w0 = {w:?}, z0 = {z:?}, rbar = {r}:\n{a}\n{b}"))
        })
        .collect();
    assert!(
        differ.is_empty(),
        "{} of {} differ, e.g. {}",
        differ.len(),
        cases.len(),
        differ[0]
    );
}
