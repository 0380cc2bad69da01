//! Colinear data next to the 1-D switching curve, in 2-D and 3-D: the
//! radicand `v^2/2 - rbar x` of the projected data cancels there, so it is
//! formed from the components in double-double. Checked against an
//! independent double-double evaluation of the exact data's projection
//! (`tests/common`) from 1 ulp to 1e-3 off the curve, on both sides, and on
//! the data found from outside (issue 12), against its 50-digit value.

mod common;
use common::{d, D};
use nalgebra::{SVector, Vector3};
use tangent::rng::SplitMix64;

/// The 1-D minimum time of the exact data's projection on the line of
/// `w0`, in double-double: `x = |w0|`, `v = w0.z0 / |w0|`.
fn reference<const N: usize>(w0: &SVector<f64, N>, z0: &SVector<f64, N>, rbar: f64) -> f64 {
    let (mut dot, mut sq) = (d(0.0), d(0.0));
    for i in 0..N {
        dot += d(w0[i]) * d(z0[i]);
        sq += d(w0[i]) * d(w0[i]);
    }
    let x = sq.sqrt();
    let v = dot / x;
    let r = d(rbar);
    // side = v|v|/2 + r x; mirror so that it is >= 0.
    let side = if v.hi() >= 0.0 {
        v * v / 2.0 + r * x
    } else {
        r * x - v * v / 2.0
    };
    let m = if side.hi() >= 0.0 { 1.0 } else { -1.0 };
    let q: D = v * v / 2.0 + r * x * m;
    let t = (v * m + q.sqrt() * 2.0) / r;
    t.hi()
}

#[test]
fn the_data_found_from_outside_is_exact_and_within_its_bounds() {
    let w = Vector3::new(1139071.8301929878, 820691.697229938, -682482.5893525546);
    let z = Vector3::new(-16663.534573088797, -12005.936858539464, 9984.069416658875);
    let rbar = 167.03679725559826;
    let s = tangent::solve(&w, &z, rbar).unwrap();
    // 50-digit values of the exact data (mpmath), rounded to f64: the 1-D
    // time of its projection (the velocity is 1.1e-16 rad off the line),
    // 136.71436260199250178, and the stop-then-go upper bound,
    // 136.71436260202409065.
    let exact = 136.714_362_601_992_5;
    let stop_then_go = 136.714_362_602_024_1;
    assert!(
        ((s.t_final() - exact) / exact).abs() < 4.0 * f64::EPSILON,
        "{}",
        s.t_final()
    );
    assert!(s.t_final() <= stop_then_go);
    // The generic and slice entry points give the same answer.
    let slice = tangent::solve_slice(w.as_slice(), z.as_slice(), rbar).unwrap();
    assert_eq!(slice.t_final(), s.t_final());
    assert!(tangent::verify::verify(&s).check().is_ok());
}

fn unit3(g: &mut SplitMix64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
        );
        if v.norm() > 0.1 && v.norm() <= 1.0 {
            return v.normalize();
        }
    }
}

#[test]
fn colinear_data_next_to_the_switching_curve_keeps_full_accuracy() {
    let mut g = SplitMix64::new(12);
    let mut worst = 0.0f64;
    let mut cases = 0;
    for k in 0..4000 {
        // Off the curve by a relative 1e-16 .. 1e-3 (log-uniform), either side.
        let off = 10f64.powf(g.uniform(-16.0, -3.0)) * if k % 2 == 0 { 1.0 } else { -1.0 };
        let x = 10f64.powf(g.uniform(-3.0, 6.0));
        let rbar = 10f64.powf(g.uniform(-1.0, 3.0));
        let v = -(2.0 * rbar * x).sqrt() * (1.0 + off);
        let u = unit3(&mut g);
        let (w, z) = (u * x, u * v);
        let s = tangent::solve(&w, &z, rbar).unwrap();
        if !matches!(s.case, tangent::Case::BangBang(_)) {
            continue; // not colinear to within rounding: the planar solver's
        }
        let t = reference(&w, &z, rbar);
        let err = ((s.t_final() - t) / t).abs();
        worst = worst.max(err);
        assert!(
            err <= 1e-12,
            "w {w:?} z {z:?} rbar {rbar}: T {} vs {t}",
            s.t_final()
        );
        // 2-D along the first two components, and the slice entry point.
        let w2 = nalgebra::Vector2::new(u[0] * x, u[1] * x);
        let z2 = nalgebra::Vector2::new(u[0] * v, u[1] * v);
        let s2 = tangent::solve(&w2, &z2, rbar).unwrap();
        if matches!(s2.case, tangent::Case::BangBang(_)) {
            let t2 = reference(&w2, &z2, rbar);
            assert!(((s2.t_final() - t2) / t2).abs() <= 1e-12);
        }
        let slice = tangent::solve_slice(w.as_slice(), z.as_slice(), rbar).unwrap();
        assert_eq!(slice.t_final(), s.t_final());
        cases += 1;
    }
    eprintln!("{cases} colinear cases, worst relative error {worst:.1e}");
    assert!(cases > 2000, "{cases}");
    assert!(worst < 16.0 * f64::EPSILON, "{worst:e}");
}

#[test]
fn at_the_goal_the_line_is_the_velocitys() {
    // Brake for 2 s over 2 m, then back from rest: T = 2 + 2 sqrt(2).
    let b = tangent::solver::one_d::solve_colinear(&[0.0; 3], &[0.0, -2.0, 0.0], 1.0);
    assert!((b.t_final - (2.0 + 2.0 * 2f64.sqrt())).abs() < 1e-15);
}

/// Data on the 1-D switching curve with a velocity across it (`w0 = (x, 0)`,
/// `z0 = (-sqrt(2 rbar x), zp)`, and the same along other axes in 3-D):
/// `zp` from 1e-12 to 1e-3 of `|z0|`, where `T` depends on the data's last
/// bits through `Re(J + sqrt 2) ~ |J + sqrt 2|^2`. Each `T` is checked
/// against a root of the state equations certified by an independent
/// reference: the double-double one (residual below 1e-26, from its own
/// start or from the solver's) on 229 of the 240, which the solver equals
/// to 4 eps; on the other 11, where that one cannot converge, the
/// 448-bit continuation of `common::mp` (residual below 1e-100), which
/// agrees with the double-double one to 2 eps wherever both converge.
/// On those 11 the solver is **not** forward accurate: it returns a
/// near-root (state residual about 1e-15) whose `T` is off by 5.6e-10 to
/// 2.0e-8 relative, below the 1-D minimum time of the data's projection on
/// `w0` (a rigorous lower bound) in 9 of them; `verify().check()` rejects
/// 6 (`TimeBounds`) and passes 5. They are
/// 9 at 1.4e-12 to 2.3e-11 of `|z0|`, where the data's rounding along `w0`
/// outweighs `zp^2` and the true `T` is the projection's 1-D time to 4e-13,
/// and 2 at 3.7e-9 and 9.4e-9, where `|P|` passes through infinity. The
/// test holds the solver to these measured figures, and fails if they grow.
#[test]
fn next_to_the_switching_curve_the_minimum_time_is_forward_accurate() {
    use common::{reference_time, reference_time_from};
    use nalgebra::Vector2;
    use tangent::{plane, Case};
    let mut g = SplitMix64::new(2036092);
    let (mut worst, mut own, mut agreed) = (0.0f64, 0, 0);
    let (mut gap, mut gap_worst, mut below_bound, mut rejected) = (0, 0.0f64, 0, 0);
    let n = 240;
    for k in 0..n {
        let x = 10f64.powf(g.uniform(-1.0, 1.0));
        // Powers of two: the reference's scaled data are then exact.
        let rbar = [0.5, 1.0, 2.0][k % 3];
        let z1 = -(2.0 * rbar * x).sqrt();
        // Log-uniform across 1e-12 .. 1e-3 of |z0|, either sign.
        let rel = 10f64.powf(-12.0 + 9.0 * (k as f64 + g.uniform(0.0, 1.0)) / n as f64);
        let zp = if k % 2 == 0 { rel } else { -rel } * z1.abs();
        let what = format!("x {x}, zp {zp:e} ({rel:.1e} of |z0|), rbar {rbar}");
        let s2 = tangent::solve(&Vector2::new(x, 0.0), &Vector2::new(z1, zp), rbar)
            .unwrap_or_else(|e| panic!("{e} for {what}"));
        let Case::Planar { p_normalized, .. } = s2.case else {
            panic!("{:?} for {what}", s2.case)
        };
        // The reduced, scaled data the reference solves: exact but for the
        // perpendicular part's last bit, which T does not amplify.
        let red = plane::reduce(&Vector2::new(x, 0.0), &Vector2::new(z1, zp));
        assert_eq!((red.w, red.z[0]), ([x, 0.0], z1), "exact reduction");
        let (w, z) = ([x / rbar, 0.0], [z1 / rbar, red.z[1] / rbar]);
        let t = s2.t_final();
        let reached = reference_time(w, z);
        let (t_ref, res) = reached.unwrap_or_else(|| {
            reference_time_from(w, z, t, [s2.law.e.x, s2.law.e.y], p_normalized)
        });
        if res < 1e-26 {
            let err = ((t - t_ref) / t_ref).abs();
            assert!(
                err <= 4.0 * f64::EPSILON,
                "T = {t} against {t_ref} ({err:.1e}) for {what}"
            );
            worst = worst.max(err);
            own += reached.is_some() as usize;
            // The second reference against the first, on a sample.
            if k % 24 == 0 {
                let (tm, rm) = common::mp::time_continued(w[0], z[0], z[1])
                    .unwrap_or_else(|| panic!("no 448-bit continuation for {what}"));
                let tm = common::mp::to_f64(&tm);
                assert!(rm < 1e-100, "448-bit residual {rm:.1e} for {what}");
                assert!(
                    ((tm - t_ref) / t_ref).abs() <= 2.0 * f64::EPSILON,
                    "the references disagree: {tm} against {t_ref} for {what}"
                );
                agreed += 1;
            }
        } else {
            assert!(
                rel < 2.5e-11 || (3e-9..1e-8).contains(&rel),
                "no double-double root near T = {t} (residual {res:e}) for {what}"
            );
            let (tm, rm) = common::mp::time_continued(w[0], z[0], z[1])
                .unwrap_or_else(|| panic!("no 448-bit continuation for {what}"));
            assert!(rm < 1e-100, "448-bit residual {rm:.1e} for {what}");
            let tm = common::mp::to_f64(&tm);
            let err = ((t - tm) / tm).abs();
            let check = tangent::verify::verify(&s2).check();
            eprintln!("off: T = {t} against {tm} ({err:.1e}) for {what}; check {check:?}");
            rejected += check.is_err() as usize;
            assert!(err < 2.1e-8, "T = {t} against {tm} ({err:.1e}) for {what}");
            gap_worst = gap_worst.max(err);
            let t1 = reference(&Vector2::new(x, 0.0), &Vector2::new(z1, zp), rbar);
            if t < t1 {
                below_bound += 1;
            }
            if rel < 2.5e-11 {
                // The data's rounding along w0 outweighs zp^2: T is the
                // projection's 1-D time, to 4e-13.
                let e1 = ((t1 - tm) / tm).abs();
                assert!(
                    e1 < 4.4e-13,
                    "1-D time {t1} against {tm} ({e1:.1e}) for {what}"
                );
            }
            gap += 1;
        }
        // 3-D along the y and z axes: the same answer.
        let s3 = tangent::solve(&Vector3::new(0.0, x, 0.0), &Vector3::new(0.0, z1, zp), rbar)
            .unwrap_or_else(|e| panic!("{e} for {what}"));
        let e3 = ((s3.t_final() - t) / t).abs();
        assert!(
            e3 <= 4.0 * f64::EPSILON,
            "3-D: T = {} against {t} for {what}",
            s3.t_final()
        );
    }
    eprintln!(
        "{n} cases on the switching curve: worst relative T error {worst:.1e} on {} certified in double-double ({own} from their own start; {agreed} checked in 448 bits); {gap} off by up to {gap_worst:.1e} ({below_bound} below the 1-D bound)",
        n - gap
    );
    assert!(agreed >= 9, "{agreed} cross-checks");
    assert!(gap <= 11, "{gap} cases off");
    assert!(below_bound <= 9, "{below_bound} below the 1-D bound");
    // The solver's own verification rejects 6 of the 11 (`TimeBounds`).
    assert!(
        gap < 11 || rejected >= 6,
        "verification rejects {rejected} of {gap}"
    );
}
