//! Colinear data next to the 1-D switching curve, in 2-D and 3-D: the
//! radicand `v^2/2 - rbar x` of the projected data cancels there, so it is
//! formed from the components in double-double. Checked against an
//! independent double-double evaluation of the exact data's projection
//! (`tests/common`) from 1 ulp to 1e-3 off the curve, on both sides, and on
//! the data found from outside (issue 12), against its 50-digit value.

mod common;
use common::{d, D};
use nalgebra::{SVector, Vector2, Vector3};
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
/// bits through `Re(J + sqrt 2) ~ |J + sqrt 2|^2`. Every `T` equals, to
/// 4 eps, a root of the state equations certified by the independent
/// double-double reference (residual below 1e-26, from its own start or
/// from the solver's). Where the solver used to be off (by 5.6e-10 to
/// 2.0e-8 on 11 of these 240, below the rigorous 1-D lower bound on 9, and
/// rejected by its own verification on 6: within 2.5e-11 of colinear,
/// where the data's rounding along `w0` outweighs `zp^2`, and at 3e-9 to
/// 1e-8, where `|P|` passes through infinity) and on a sample elsewhere,
/// `T` also equals to 4 eps the 448-bit continuation of `common::mp`
/// (residual below 1e-100), which equals the double-double reference to
/// 2 eps, and the solution verifies.
/// The cases of the scan below on which the solver used to be off.
const WAS_OFF: [usize; 11] = [3, 6, 10, 11, 15, 17, 24, 27, 36, 95, 105];

#[test]
fn next_to_the_switching_curve_the_minimum_time_is_forward_accurate() {
    use common::{reference_time, reference_time_from};
    use nalgebra::Vector2;
    use tangent::{plane, Case};
    let mut g = SplitMix64::new(2036092);
    let (mut worst, mut own, mut agreed, mut worst_mp) = (0.0f64, 0, 0, 0.0f64);
    let mut unfollowed = 0;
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
        assert!(
            res < common::CERTIFIED_RESIDUAL,
            "no double-double root near T = {t} (residual {res:e}) for {what}"
        );
        let err = ((t - t_ref) / t_ref).abs();
        assert!(
            err <= 4.0 * f64::EPSILON,
            "T = {t} against {t_ref} ({err:.1e}) for {what}"
        );
        worst = worst.max(err);
        own += reached.is_some() as usize;
        // The 448-bit reference where the solver used to be off, and on a
        // sample elsewhere (where its path can be followed).
        let was_off = WAS_OFF.contains(&k);
        if was_off || k % 24 == 0 {
            // Where the continuation's path cannot be followed, the
            // double-double certificate stands alone.
            match common::mp::time_continued(w[0], z[0], z[1]) {
                None if !was_off => unfollowed += 1,
                None => panic!("no 448-bit continuation for {what}"),
                Some((tm, rm)) => {
                    assert!(rm < 1e-100, "448-bit residual {rm:.1e} for {what}");
                    let tm = common::mp::to_f64(&tm);
                    let e = ((t - tm) / tm).abs();
                    assert!(
                        e <= 4.0 * f64::EPSILON,
                        "T = {t} against {tm} in 448 bits ({e:.1e}) for {what}"
                    );
                    assert!(
                        ((tm - t_ref) / t_ref).abs() <= 2.0 * f64::EPSILON,
                        "the references disagree: {tm} against {t_ref} for {what}"
                    );
                    worst_mp = worst_mp.max(e);
                    agreed += 1;
                    if rel < 2.5e-11 {
                        // The data's rounding along w0 outweighs zp^2: T is the
                        // projection's 1-D time (a lower bound), to 4e-13.
                        let t1 = reference(&Vector2::new(x, 0.0), &Vector2::new(z1, zp), rbar);
                        let e1 = (t1 - tm) / tm;
                        assert!(
                            (-4.4e-13..=2.0 * f64::EPSILON).contains(&e1),
                            "1-D time {t1} against {tm} ({e1:.1e}) for {what}"
                        );
                    }
                    assert!(
                        tangent::verify::verify(&s2).check().is_ok(),
                        "verification fails for {what}"
                    );
                }
            }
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
        "{n} cases on the switching curve: worst relative T error {worst:.1e} ({own} references from their own start); {agreed} checked in 448 bits, worst {worst_mp:.1e}; {unfollowed} not followed in 448 bits"
    );
    assert!(agreed >= 11 + 8, "{agreed} checked in 448 bits");
}

/// Exact 2-D data on the 1-D switching curve (`w0 = (0.4608, 0)`, `z0 =
/// (-0.96, zp)`, `rbar = 1`) and 1 and 3 ulps of `w0` off it, with `zp`
/// from 1e-17 to 1e-3 of `|z0|` at ten points a decade: all 705 verify.
/// Next to the curve `T` passes through a transition where one ulp of the
/// velocity along `w0` moves it by 3.5e-9 relative: both neighbours verify,
/// with `T` that far apart (the README's known limit for 3-D data, whose
/// reduction rounds that velocity).
#[test]
fn exact_planar_data_at_the_curve_verify_through_the_transition() {
    let mut n = 0;
    for k in -170..=-30 {
        let zp = 0.96 * 10f64.powf(k as f64 / 10.0);
        for off in [0i64, 1, -1, 3, -3] {
            let wx = f64::from_bits((0.4608f64.to_bits() as i64 + off) as u64);
            let sol =
                tangent::solve(&Vector2::new(wx, 0.0), &Vector2::new(-0.96, zp), 1.0).unwrap();
            let v = tangent::verify::verify(&sol);
            assert!(v.check().is_ok(), "wx {wx:e} zp {zp:e}: {:?}", v.check());
            n += 1;
        }
    }
    assert_eq!(n, 705);
    let (wx, zp) = (0.35693270817090456, 6.710069289186166e-13);
    let z1 = -0.8449055665231523f64;
    let times: Vec<f64> = [z1, f64::from_bits(z1.to_bits() + 1)]
        .iter()
        .map(|&z1| {
            let sol = tangent::solve(&Vector2::new(wx, 0.0), &Vector2::new(z1, zp), 1.0).unwrap();
            assert!(tangent::verify::verify(&sol).check().is_ok());
            sol.t_final()
        })
        .collect();
    let jump = (times[1] - times[0]) / times[0];
    assert!(jump > 3.5e-9 && jump < 4.5e-9, "{times:?}: {jump:e}");
}

/// 3-D data whose speed is 1e-13 below the switching speed, moving at the
/// goal with a velocity across of 1e-12 to 1e-10 of it: the optimal control
/// turns in a sliver at the start of the move, which the state equations
/// barely see. The f64 solve stopped on a sliver 1e5 times too long, `T`
/// 5e-14 to 7.2e-14 below the projection bound, on 30-48% of the cases
/// (measured before the fix); the double-double finish from the 1-D law's
/// turn finds the sliver, and every case verifies.
#[test]
fn below_the_switching_curve_the_starting_sliver_is_found() {
    let mut g = SplitMix64::new(3);
    let rbar = 1.5;
    for across in [1e-12, 1e-11, 1e-10] {
        for k in 0..300 {
            let d = unit3(&mut g);
            let p0 = unit3(&mut g);
            let p = (p0 - d * p0.dot(&d)).normalize();
            let l = g.uniform(0.1, 2.0);
            let speed = (2.0 * rbar * l).sqrt() * (1.0 - 1e-13 * g.uniform(0.5, 1.0));
            let (w0, z0) = (
                d * l,
                -d * speed + p * (speed * across * g.uniform(0.5, 1.0)),
            );
            let s = tangent::solve(&w0, &z0, rbar).unwrap();
            let v = tangent::verify::verify(&s);
            assert!(
                v.check().is_ok(),
                "across {across:e}, case {k}: {:?} {:?} for {w0:?} {z0:?}",
                v.check(),
                v.certificate.checks
            );
        }
    }
}

/// The minimum time of 3-D data is bracketed by its projection on the line
/// of `w0` and a feasible motion: the 1-D law of the projection (time `t1`,
/// the part across drifting at `zp`, `|zp| t1` away), then the 1-D law of
/// the part across alone. That second leg starts moving away at `zp` from
/// `x = |zp| t1`, so takes `zp/rbar + 2 sqrt(zp^2/(2 rbar^2) + x/rbar)`.
/// On the switching curve the first leg brakes at the full bound from the
/// start, so the part across gains nothing until it ends, and the minimum
/// time is `t1 + 2 sqrt(|zp| t1/rbar)` to first order: the square root of
/// the velocity across, not the velocity across.
fn bracket(w0: &Vector3<f64>, z0: &Vector3<f64>, rbar: f64) -> (f64, f64) {
    let t1 = reference(w0, z0, rbar);
    let zp = (z0 - w0 * (w0.dot(z0) / w0.norm_squared())).norm();
    let x = zp * t1;
    (
        t1,
        t1 + zp / rbar + 2.0 * (zp * zp / (2.0 * rbar * rbar) + x / rbar).sqrt(),
    )
}

/// Asserts `t` lies in [`bracket`] (with a margin of 1e-13 relative for
/// the rounding of `t` and of the bracket's f64 arithmetic), and returns
/// how far up it lies, 0 at the projection's time and 1 at the feasible
/// motion's.
fn in_bracket(w0: &Vector3<f64>, z0: &Vector3<f64>, rbar: f64, t: f64) -> f64 {
    let (lo, hi) = bracket(w0, z0, rbar);
    assert!(
        t >= lo * (1.0 - 1e-13) && t <= hi * (1.0 + 1e-13),
        "{t} not in [{lo}, {hi}] for {w0:?}, {z0:?}"
    );
    (t - lo) / (hi - lo)
}

/// 3-D data on the 1-D switching curve to within rounding, `1e-15` to
/// `1e-14` off colinear: the f64 reduction of such data (`z_along^2/2 -
/// w_x` from rounded components) can fall on the other side of the curve
/// than the data given, and a finish started there turned the control at
/// the wrong end of the move (the motion missing the initial state by up
/// to 2.7e-10 of the move's scale). Every solve verifies, and its `T` lies
/// in the bracket above.
#[test]
fn within_an_ulp_of_the_curve_the_side_is_the_data_s_own() {
    let mut g = SplitMix64::new(7);
    let (failed, worst_above) = solve_on_the_curve(&mut g, 1.5, &[1e-15, 3e-15, 1e-14], 1000);
    // Where Newton on the state equations crawls (a residual of 4e-17 that
    // shrinks by a tenth a step), its result is taken over the f64
    // solution, which misses the data by 3e-11 to 8e-11
    // (`tolerances::PRECISE_STATE_CRAWLED`). The README states both
    // figures.
    assert!(failed.is_empty(), "{failed:?}");
    assert!(worst_above <= 0.25, "{worst_above}");
}

/// The same with a velocity across of 1e-10 to 3e-8 of `|z0|`, where
/// `z_perp^2` meets the data's distance from the curve, `z_along^2/2 -
/// |w0|` (an ulp of `|w0|`, about 1e-16, and known exactly only from the
/// components): there the control's turn moves from a sliver at the end of
/// the move to before its start. The f64 solve of the reduced data lands
/// on that move at its own distance, not the data's, and 63 of 15000 such
/// cases (3000 per cell) returned `NotConverged`; the double-double finish
/// now also starts from planar data on the components' side of the curve
/// (`proxy_starts` in the solver), and finishes on the state equations in
/// coordinates that pass `|P| = infinity` (`polish_state_q`) and `P = 0`
/// (`polish_state_p`, a series for `|P| < 1/4`), with steps judged by
/// their Newton corrections. On 4ddcb16 23 of
/// these 5000 fail; every one converges now, verifies and lies in the
/// bracket.
#[test]
fn through_the_turn_s_move_every_solve_converges() {
    let mut g = SplitMix64::new(7);
    let (failed, worst_above) =
        solve_on_the_curve(&mut g, 1.5, &[1e-10, 1e-9, 3e-9, 1e-8, 3e-8], 1000);
    assert!(failed.is_empty(), "{} failed: {failed:?}", failed.len());
    assert!(worst_above <= 0.25, "{worst_above}");
}

/// 3-D data `(w0, z0)`.
type Data = (Vector3<f64>, Vector3<f64>);

/// Solves `n` cases of [`on_the_curve`] per velocity across: the cases
/// that return an error or fail verification, and how far up the bracket
/// the others' `T` reach at most ([`in_bracket`] asserts it holds). Every
/// tenth planar solution is also finished by the independent double-double
/// reference of `tests/common` (its own quadrature of the moments, its own
/// Newton on the exact data's reduction) from the solver's solution: where
/// the reference converges (residual below 1e-26) its `T` must be the
/// solver's to 4 eps, the accuracy of the root found (the bracket and
/// `verify` judge whether it is the right one). Elsewhere (residual near
/// 2e-16: its Newton cannot move along the near-null direction of the
/// state equations, as in `tests/random_families.rs`) it says nothing;
/// those must stay under a tenth of the sample.
fn solve_on_the_curve(
    g: &mut SplitMix64,
    rbar: f64,
    acrosses: &[f64],
    n: usize,
) -> (Vec<Data>, f64) {
    use common::{reduce_dd, reference_time_from_dd};
    use tangent::{plane, Case};
    let (mut failed, mut worst_above) = (Vec::new(), 0.0f64);
    let (mut agreed, mut inconclusive) = (0, 0);
    for &across in acrosses {
        for k in 0..n {
            let (w0, z0) = on_the_curve(g, rbar, across);
            match tangent::solve(&w0, &z0, rbar) {
                Ok(s) if tangent::verify::verify(&s).check().is_ok() => {
                    worst_above = worst_above.max(in_bracket(&w0, &z0, rbar, s.t_final()));
                    let Case::Planar { p_normalized, .. } = s.case else {
                        continue;
                    };
                    if k % 10 != 0 {
                        continue;
                    }
                    let red = plane::reduce(&w0, &z0);
                    let (wd, zd) = reduce_dd(&w0, &z0, red.z[1], rbar);
                    let rot = [s.law.e.x, s.law.e.y];
                    let (t_ref, res) =
                        reference_time_from_dd(wd, zd, s.t_final(), rot, p_normalized);
                    let t = s.t_final();
                    if res >= common::CERTIFIED_RESIDUAL {
                        inconclusive += 1;
                        continue;
                    }
                    assert!(
                        ((t - t_ref) / t_ref).abs() <= 4.0 * f64::EPSILON,
                        "T = {t} against {t_ref} (residual {res:e}) for {w0:?} {z0:?}"
                    );
                    agreed += 1;
                }
                _ => failed.push((w0, z0)),
            }
        }
    }
    eprintln!(
        "{} of {} fail; T reaches {worst_above:.2} of the way to the feasible bound; \
         the reference agrees on {agreed}, {inconclusive} inconclusive",
        failed.len(),
        n * acrosses.len()
    );
    assert!(inconclusive * 10 <= agreed + inconclusive && agreed > 0);
    (failed, worst_above)
}

/// Data with the velocity along `w0` at the switching speed and a velocity
/// across of `across` (a half to one times that) of it, in a random 3-D
/// direction.
fn on_the_curve(g: &mut SplitMix64, rbar: f64, across: f64) -> (Vector3<f64>, Vector3<f64>) {
    let d = unit3(g);
    let p0 = unit3(g);
    let p = (p0 - d * p0.dot(&d)).normalize();
    let x = 10f64.powf(g.uniform(-1.0, 1.0));
    let speed = (2.0 * rbar * x).sqrt();
    let side = if g.uniform(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
    (
        d * x,
        -d * speed + p * (side * speed * across * g.uniform(0.5, 1.0)),
    )
}

/// Two cases of that class that turned at the wrong end before the 1-D
/// start was taken from the double-double data: both verify now and lie in
/// the bracket. (The 448-bit continuation of `tests/common/mp` does not
/// follow the path on either, so there is no third reference.)
#[test]
fn the_wrong_side_cases_verify() {
    for (w0, z0) in [
        (
            [0.3598035815417007, -0.2553685838823571, 0.18642088522523426],
            [-0.900463620543044, 0.6390990290601211, -0.4665468435180074],
        ),
        (
            [0.14881102197651805, -0.1803679252705298, 0.4206666146317388],
            [
                -0.37152959248535666,
                0.45031625267492087,
                -1.0502588708179823,
            ],
        ),
    ] {
        let (w, z) = (Vector3::from(w0), Vector3::from(z0));
        let s = tangent::solve(&w, &z, 1.5).unwrap();
        let check = tangent::verify::verify(&s).check();
        assert!(check.is_ok(), "{w0:?}: {check:?}");
        in_bracket(&w, &z, 1.5, s.t_final());
    }
}
