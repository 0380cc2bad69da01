//! The certificate can fail: true solutions of every family pass
//! `verify::law::certify`, and the same claims with `T`, the law's
//! direction or its slope perturbed by 1e-8 relative fail it.

mod common;

use common::{family, FAMILIES};
use nalgebra::{Unit, Vector3};
use tangent::verify::law::{certify, Claim};
use tangent::{solve, Case};

const N: usize = 2_000;
const PERTURBATION: f64 = 1e-8;

#[test]
fn true_solutions_pass_and_every_mutation_fails() {
    for (f, name) in FAMILIES.iter().enumerate() {
        let (mut checked, mut skipped) = (0, 0);
        for (k, (w0, z0, rbar)) in family(name, N, 7000 + f as u64).iter().enumerate() {
            let s = solve(w0, z0, *rbar).unwrap();
            let tf = s.t_final();
            if tf == 0.0 || matches!(s.case, Case::Rest) {
                skipped += 1;
                continue;
            }
            let (a, b) = s.law_coefficients();
            let claim = |t: f64, a: &Vector3<f64>, b: &Vector3<f64>| {
                let (a, b) = (*a, *b);
                move |f: &dyn Fn(&Claim<'_>) -> bool| {
                    f(&Claim {
                        w0: w0.as_slice(),
                        z0: z0.as_slice(),
                        rbar: *rbar,
                        t_final: t,
                        a: a.as_slice(),
                        b: b.as_slice(),
                    })
                }
            };
            let passes = |c: &Claim<'_>| certify(c).unwrap().ok();
            let truth = certify(&Claim {
                w0: w0.as_slice(),
                z0: z0.as_slice(),
                rbar: *rbar,
                t_final: tf,
                a: a.as_slice(),
                b: b.as_slice(),
            })
            .unwrap();
            assert!(truth.ok(), "{name} case {k}: the true solution fails: {:?}\nw0 = {:?} z0 = {:?} rbar = {rbar:e} T = {tf:e}", truth.checks, w0.as_slice(), z0.as_slice());
            // A direction in the plane of the motion, across a (or any
            // across a for colinear data).
            let plane_normal = w0.cross(z0);
            let axis = if plane_normal.norm() > 1e-12 * w0.norm() * z0.norm() {
                Unit::new_normalize(plane_normal)
            } else {
                Unit::new_normalize(
                    a.cross(&Vector3::x())
                        .try_normalize(1e-9)
                        .unwrap_or_else(|| a.cross(&Vector3::y())),
                )
            };
            // Both law mutations are 1e-8 of the law's scale |a| + |b| T,
            // across a in the plane of the motion.
            let across = axis.cross(&a).normalize();
            let scale = a.norm() + b.norm() * tf;
            let turned = a + across * (PERTURBATION * scale);
            let slope = b + across * (PERTURBATION * scale / tf);
            for (what, mutant) in [
                ("T up", claim(tf * (1.0 + PERTURBATION), &a, &b)),
                ("T down", claim(tf * (1.0 - PERTURBATION), &a, &b)),
                ("direction", claim(tf, &turned, &b)),
                ("slope", claim(tf, &a, &slope)),
            ] {
                assert!(
                    !mutant(&passes),
                    "{name} case {k}: the {what} mutation passes: {:?}\nw0 = {w0:?}, z0 = {z0:?}, a = {a:?}, b = {b:?}",
                    mutant(&|c: &Claim<'_>| { println!("{:?}", certify(c).unwrap().checks); true })
                );
            }
            checked += 1;
        }
        println!(
            "{name}: {checked} solutions certified, 4 mutations each rejected ({skipped} at rest)"
        );
        assert!(
            checked >= N * 9 / 10,
            "{name}: only {checked} of {N} checked"
        );
    }
}

#[test]
fn a_time_above_the_stop_then_go_bound_fails_even_at_the_switching_surface() {
    // Moving straight at the goal a little under the braking speed, slightly
    // off the line: T is within 1e-7 of the stop-then-go bound.
    let w0 = Vector3::new(1.0, 0.0, 0.0);
    let z0 = Vector3::new(-(2.0f64).sqrt() * (1.0 - 1e-9), 1e-9, 0.0);
    let s = solve(&w0, &z0, 1.0).unwrap();
    let (a, b) = s.law_coefficients();
    let tf = s.t_final();
    let check = |t: f64| {
        certify(&Claim {
            w0: w0.as_slice(),
            z0: z0.as_slice(),
            rbar: 1.0,
            t_final: t,
            a: a.as_slice(),
            b: b.as_slice(),
        })
        .unwrap()
    };
    assert!(check(tf).ok(), "{:?}", check(tf).checks);
    let late = check(tf * (1.0 + 3.5e-7));
    assert!(!late.ok());
    assert!(!late.get("upper_bound").unwrap().ok || !late.get("end_state").unwrap().ok);
}

#[test]
fn malformed_claims_are_errors() {
    let v = [1.0, 0.0];
    let bad = |c: Claim<'_>| certify(&c).unwrap_err().kind();
    let ok = Claim {
        w0: &v,
        z0: &v,
        rbar: 1.0,
        t_final: 1.0,
        a: &v,
        b: &v,
    };
    assert_eq!(bad(Claim { a: &[1.0], ..ok }), "dimension_mismatch");
    assert_eq!(bad(Claim { rbar: 0.0, ..ok }), "invalid_bound");
    assert_eq!(
        bad(Claim {
            t_final: -1.0,
            ..ok
        }),
        "invalid_time"
    );
    assert_eq!(
        bad(Claim {
            b: &[f64::NAN, 0.0],
            ..ok
        }),
        "non_finite"
    );
    // T = 0 certifies only data at rest at the goal.
    let at_time_zero = |w: f64| {
        certify(&Claim {
            w0: &[w],
            z0: &[0.0],
            rbar: 1.0,
            t_final: 0.0,
            a: &[1.0],
            b: &[0.0],
        })
        .unwrap()
        .ok()
    };
    assert!(at_time_zero(0.0));
    assert!(!at_time_zero(1e-300));
}

/// The same mutations through `verify::verify`: a solution whose `T`, law
/// direction or slope is changed by 1e-8 of its scale fails
/// `Verification::check`, and the solution itself passes.
#[test]
fn verify_rejects_the_mutated_solutions() {
    use nalgebra::Vector2;
    use tangent::verify::verify;
    for (f, name) in FAMILIES.iter().enumerate() {
        let mut checked = 0;
        for (k, (w0, z0, rbar)) in family(name, 500, 8000 + f as u64).iter().enumerate() {
            let s = solve(w0, z0, *rbar).unwrap();
            let tf = s.t_final();
            if !matches!(s.case, Case::Planar { .. }) {
                continue;
            }
            assert!(
                verify(&s).check().is_ok(),
                "{name} case {k}: {:?}",
                verify(&s)
            );
            let law = s.law;
            // In plane coordinates: a = e + p T, b = -p.
            let a = law.e + law.p * tf;
            let scale = a.norm() + law.p.norm() * tf;
            let across = Vector2::new(-a.y, a.x) / a.norm() * (PERTURBATION * scale);
            let mut mutants = Vec::new();
            let mut m = s;
            m.law.t_final = tf * (1.0 + PERTURBATION);
            mutants.push(("T up", m));
            let mut m = s;
            m.law.t_final = tf * (1.0 - PERTURBATION);
            mutants.push(("T down", m));
            let mut m = s;
            m.law.e += across;
            mutants.push(("direction", m));
            let mut m = s;
            m.law.p -= across / tf;
            m.law.e += across;
            mutants.push(("slope", m));
            for (what, m) in mutants {
                assert!(
                    verify(&m).check().is_err(),
                    "{name} case {k}: the {what} mutation passes verify: {:?}",
                    verify(&m)
                );
            }
            checked += 1;
        }
        println!("{name}: {checked} planar solutions verified, 4 mutations each rejected");
        if *name != "colinear" {
            assert!(checked >= 400, "{name}: only {checked} planar cases");
        }
    }
}

/// A small offset `d` beside a unit velocity: the optimal turn is `pi`
/// less `0.014 d` to `0.043 d`, which rounds to `pi` below `d` of about
/// 1e-14; such solutions verify down to `d = 1e-300`. The colinear law that
/// ignores the offset is rejected at `d = 1e-6` (it misses the goal by `d /
/// 5.8` of `rbar T^2`).
#[test]
fn a_tiny_offset_beside_the_velocity_verifies_and_the_colinear_law_does_not() {
    let z0 = Vector3::new(0.0, 1.0, 0.0);
    for k in (13..=300).step_by(7) {
        let w0 = Vector3::new(10f64.powi(-k), 0.0, 0.0);
        let sol = solve(&w0, &z0, 1.0).unwrap();
        let v = tangent::verify::verify(&sol);
        assert!(v.check().is_ok(), "d = 1e-{k}: {:?}", v.check());
    }
    let colinear = solve(&Vector3::zeros(), &z0, 1.0).unwrap();
    let (a, b) = colinear.law_coefficients();
    let w0 = Vector3::new(1e-6, 0.0, 0.0);
    let claim = Claim {
        w0: w0.as_slice(),
        z0: z0.as_slice(),
        rbar: 1.0,
        t_final: colinear.t_final(),
        a: a.as_slice(),
        b: b.as_slice(),
    };
    let c = certify(&claim).unwrap();
    assert!(!c.ok(), "{c:?}");
    assert!(!c.get("end_state").unwrap().ok, "{c:?}");
}

#[test]
fn next_to_the_switching_curve_in_3d_the_bounds_are_tight_and_hold() {
    // 3-D data moving straight at the goal at the switching speed
    // sqrt(2 rbar |w0|) as exactly as the components allow, with a velocity
    // across of about 1e-15 of |z0| (rbar = 1). There T is Hoelder-1/2 in
    // the data: the certificate's bounds, from an f64 plane reduction, had
    // a slack of ~1e-7 and still excluded these exact T (by 1e-8); from
    // the components in double-double, the projection bound is T itself.
    let cases = [
        (
            [-0.6388513452269629, 0.4089644398730285, -1.8331784522997454],
            [0.6414356224138372, -0.41061878008864094, 1.8405940135083758],
        ),
        (
            [0.9172565986770895, -0.2971188571104994, 1.3194080471838419],
            [
                -1.0147490117672913,
                0.32869871643893867,
                -1.4596439141768953,
            ],
        ),
        (
            [-0.05650627351943619, 0.6463914868657173, -0.685585816434796],
            [0.08225021101728075, -0.940883779500916, 0.9979348231629759],
        ),
    ];
    for (w, z) in cases {
        let (w0, z0) = (Vector3::from(w), Vector3::from(z));
        let s = solve(&w0, &z0, 1.0).unwrap();
        let t = s.t_final();
        // The 448-bit reference on the data reduced in 448 bits.
        let (tm, res) = common::mp::time_continued_exact(common::mp::reduce_exact(w, z))
            .expect("448-bit continuation");
        assert!(res < 1e-100, "448-bit residual {res:e}");
        let tm = common::mp::to_f64(&tm);
        assert!(
            ((t - tm) / tm).abs() <= 2.0 * f64::EPSILON,
            "T = {t} against {tm}"
        );
        let v = tangent::verify::verify(&s);
        assert!(
            v.check().is_ok(),
            "{:?}: {:?}",
            v.check(),
            v.certificate.checks
        );
        let (a, b) = s.law_coefficients();
        let claim = |t_final: f64| {
            certify(&Claim {
                w0: &w,
                z0: &z,
                rbar: 1.0,
                t_final,
                a: a.as_slice(),
                b: b.as_slice(),
            })
            .unwrap()
        };
        let lb = claim(t);
        let check = lb.get("lower_bound").unwrap();
        // The README's slack of 1.5e-14.
        assert!(check.ok && check.limit < 1.6e-14, "{check:?}");
        // A T 1e-13 short of the exact one fails the projection bound.
        let short = claim(t * (1.0 - 1e-13));
        assert!(!short.get("lower_bound").unwrap().ok, "{short:?}");
    }
}
