//! Cartesian plans followed in joint space: the tip stays on the plan (by
//! independent FK), the joint rates are the derivatives of the joint
//! positions (by finite differences), the limit check finds what a direct
//! scan finds, and the largest feasible `rbar` matches the scaling law of a
//! rest-to-rest move.

mod robots_common;
use robots_common::chain;

use nalgebra::{UnitQuaternion, Vector3};
use tangent::robot::motion::{follow, JointTrajectory, LimitKind, Orientation};
use tangent::robot::rbar::{max_rbar, RbarOptions};
use tangent::robot::Chain;

const UR_Q0: [f64; 6] = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
const PANDA_Q0: [f64; 7] = [0.0, -0.5, 0.0, -2.2, 0.0, 1.8, 0.8];

/// Checks the rates: `J q'` is the plan's velocity (the rate solve, which
/// `follow` does not check itself), and `q'`, `q''` agree with central
/// differences of `q`, `q'`; `skip` excludes times where the orientation
/// law's acceleration jumps. (The positions are checked against the
/// closed-form UR inverse kinematics below; `follow` itself stops with
/// `TrackingLost` when its own FK leaves the plan.)
fn check_consistency(
    c: &Chain,
    plan: &tangent::Solution<3>,
    traj: &JointTrajectory,
    skip: Option<f64>,
) {
    let n = c.dof();
    for i in 0..traj.len() {
        let t = traj.times[i];
        // J q' is the plan's velocity.
        let j = c.jacobian(traj.q_at(i)).unwrap();
        let v = j * nalgebra::DVector::from_column_slice(traj.qd_at(i));
        let vp = plan.state(t).velocity;
        assert!((v.fixed_rows::<3>(0) - vp).norm() < 1e-9, "t = {t}");
    }
    let scale_v = traj.qd.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-3);
    let scale_a = traj
        .qdd
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-3);
    let (mut ev, mut ea) = (0.0f64, 0.0f64);
    // Five-point central differences (error dt^4/30 times the fifth
    // derivative): smooth data only, so skip the plan's control switch (the
    // 1-D bang-bang case) and the orientation law's, and the last samples,
    // which are not evenly spaced.
    for i in 2..traj.len().saturating_sub(3) {
        let t = traj.times[i];
        let dt = traj.times[i + 1] - t;
        let even =
            (2..=2).all(|_| (traj.times[i + 2] - traj.times[i - 2] - 4.0 * dt).abs() < 1e-12);
        let jump = (plan.acceleration(t + 2.0 * dt) - plan.acceleration(t - 2.0 * dt)).norm();
        if !even || skip.is_some_and(|s| (t - s).abs() < 5e-3) || jump > 0.05 * plan.rbar() {
            continue;
        }
        let d5 = |f: &dyn Fn(usize) -> f64| {
            (8.0 * (f(i + 1) - f(i - 1)) - (f(i + 2) - f(i - 2))) / (12.0 * dt)
        };
        for k in 0..n {
            let fd_v = d5(&|j| traj.q_at(j)[k]);
            let fd_a = d5(&|j| traj.qd_at(j)[k]);
            ev = ev.max((fd_v - traj.qd_at(i)[k]).abs() / scale_v);
            ea = ea.max((fd_a - traj.qdd_at(i)[k]).abs() / scale_a);
        }
    }
    // Rounding: positions are solved to ~1e-10 m, so differences of q carry
    // ~1e-7 rad/s of noise at 1 kHz.
    assert!(ev < 1e-6, "q' vs differences of q: {ev:e} (relative)");
    assert!(ea < 1e-5, "q'' vs differences of q': {ea:e} (relative)");
}

#[test]
fn ur5e_follows_a_moving_start_plan_with_orientation_held() {
    let c = chain("ur5e", "base_link", "tool0");
    let start = c.fk(&UR_Q0).unwrap();
    let p0 = start.translation.vector;
    let goal = p0 + Vector3::new(0.15, -0.2, 0.1);
    let v0 = Vector3::new(0.1, 0.15, -0.05);
    let plan = tangent::solve(&(p0 - goal), &v0, 1.0).unwrap();
    let traj = follow(&c, &plan, &goal, &UR_Q0, Orientation::Hold, 1000.0).unwrap();
    assert_eq!(traj.len(), (plan.t_final() * 1000.0).floor() as usize + 2);
    check_consistency(&c, &plan, &traj, None);
    matches_the_closed_form_ik(&c, &plan, &goal, start.rotation, &traj);
    let last = traj.len() - 1;
    assert!(traj.qd_at(last).iter().all(|v| v.abs() < 1e-9));
}

/// Every sample of a UR5e move with orientation held is the closed-form
/// inverse kinematics (`robot::ur`, all solutions, the one nearest the
/// sample) of the plan's position at that time: an independent check of
/// the Newton tracking.
fn matches_the_closed_form_ik(
    c: &Chain,
    plan: &tangent::Solution<3>,
    goal: &Vector3<f64>,
    rotation: UnitQuaternion<f64>,
    traj: &JointTrajectory,
) {
    use tangent::robot::ur::{UrArm, UrDh};
    let arm = UrArm::from_chain(c, UrDh::UR5E).unwrap();
    let mut worst = 0.0f64;
    for i in 0..traj.len() {
        let p = goal + plan.state(traj.times[i]).position;
        let target = nalgebra::Isometry3::from_parts(p.into(), rotation);
        let q = arm
            .nearest(c, &target, traj.q_at(i))
            .unwrap_or_else(|| panic!("no closed-form solution at t = {}", traj.times[i]));
        let d = q
            .iter()
            .zip(traj.q_at(i))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        worst = worst.max(d);
    }
    println!(
        "{} samples within {worst:.1e} rad of the closed form",
        traj.len()
    );
    assert!(worst < 1e-7, "{worst:e} rad from the closed-form IK");
}

/// The README's 5 s UR5e move at 1 kHz: every sample agrees with the
/// closed-form IK, and Newton took one step over its 5001 samples (the
/// third-order prediction is within the tolerance everywhere else).
#[test]
fn the_five_second_ur5e_move_is_the_closed_form_ik_and_needs_one_newton_step() {
    let (c, plan, goal, traj) = robots_common::ur5e_five_second_move();
    assert_eq!(traj.len(), 5001);
    let rotation = c.fk(&robots_common::UR5E_Q0).unwrap().rotation;
    matches_the_closed_form_ik(&c, &plan, &goal, rotation, &traj);
    println!("{} Newton steps", traj.newton_steps);
    assert!(traj.newton_steps <= 1, "{} Newton steps", traj.newton_steps);
}

/// On the redundant Panda the rates are the minimum-norm ones: `q'` equals
/// the pseudo-inverse (by SVD, not the rate solve of `follow`) of the
/// Jacobian applied to the tip's twist, position only or with the
/// orientation held.
#[test]
fn panda_rates_are_minimum_norm() {
    let c = chain("panda", "panda_link0", "panda_hand_tcp");
    let p0 = c.fk(&PANDA_Q0).unwrap().translation.vector;
    let goal = p0 + Vector3::new(0.1, -0.2, 0.1);
    let plan = tangent::solve(&(p0 - goal), &Vector3::new(0.05, 0.0, 0.1), 2.0).unwrap();
    for (orientation, rows) in [(Orientation::Free, 3), (Orientation::Hold, 6)] {
        let traj = follow(&c, &plan, &goal, &PANDA_Q0, orientation, 200.0).unwrap();
        let mut worst = 0.0f64;
        for i in 0..traj.len() {
            let j = c.jacobian(traj.q_at(i)).unwrap();
            let j = j.rows(0, rows).into_owned();
            let mut twist = nalgebra::DVector::zeros(rows);
            twist
                .rows_mut(0, 3)
                .copy_from(&plan.state(traj.times[i]).velocity);
            let pinv = j.clone().pseudo_inverse(1e-12).unwrap();
            let want = pinv * twist;
            let scale = want.norm().max(1e-3);
            let got = nalgebra::DVector::from_column_slice(traj.qd_at(i));
            worst = worst.max((got - want).norm() / scale);
        }
        println!("{orientation:?}: q' within {worst:.1e} (relative) of J+ x'");
        assert!(worst < 1e-9, "{orientation:?}: {worst:e}");
    }
}

#[test]
fn panda_follows_a_plan_while_turning_to_a_goal_orientation() {
    let c = chain("panda", "panda_link0", "panda_hand_tcp");
    let start = c.fk(&PANDA_Q0).unwrap();
    let p0 = start.translation.vector;
    let goal = p0 + Vector3::new(-0.1, 0.25, -0.15);
    let turn = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5) * start.rotation;
    let plan = tangent::solve(&(p0 - goal), &Vector3::zeros(), 2.0).unwrap();
    let traj = follow(
        &c,
        &plan,
        &goal,
        &PANDA_Q0,
        Orientation::Slerp(turn),
        1000.0,
    )
    .unwrap();
    check_consistency(&c, &plan, &traj, Some(0.5 * plan.t_final()));
    let last = c.fk(traj.q_at(traj.len() - 1)).unwrap();
    assert!(last.rotation.angle_to(&turn) < 1e-7);
    // Orientation free: only the position is tracked.
    let free = follow(&c, &plan, &goal, &PANDA_Q0, Orientation::Free, 500.0).unwrap();
    check_consistency(&c, &plan, &free, None);
}

#[test]
fn the_limit_check_reports_what_a_direct_scan_finds() {
    let c = chain("planar3r", "base", "tip");
    let q0 = [0.2, 0.9, 0.6];
    let p0 = c.fk(&q0).unwrap().translation.vector;
    let goal = Vector3::new(-0.3, 0.5, 0.0);
    for rbar in [0.5, 3.0, 20.0] {
        let plan = tangent::solve(&(p0 - goal), &Vector3::zeros(), rbar).unwrap();
        let traj = follow(&c, &plan, &goal, &q0, Orientation::Free, 1000.0).unwrap();
        let report = traj.check_limits(&c);
        // Direct scan.
        let mut first = None;
        'scan: for i in 0..traj.len() {
            for (k, j) in c.joints().iter().enumerate() {
                let l = j.limits;
                let q = traj.q_at(i)[k];
                if q < l.lower || q > l.upper {
                    first = Some((i, k, LimitKind::Position));
                } else if traj.qd_at(i)[k].abs() > l.velocity {
                    first = Some((i, k, LimitKind::Velocity));
                } else if traj.qdd_at(i)[k].abs() > l.acceleration {
                    first = Some((i, k, LimitKind::Acceleration));
                }
                if first.is_some() {
                    break 'scan;
                }
            }
        }
        match (first, &report.first_violation) {
            (None, None) => {}
            (Some((i, k, kind)), Some(v)) => {
                assert_eq!((traj.times[i], k, kind), (v.t, v.joint, v.kind));
            }
            other => panic!("rbar {rbar}: {other:?}"),
        }
        if rbar == 0.5 {
            assert!(report.ok());
        }
        if rbar == 20.0 {
            assert!(!report.ok());
        }
    }
}

#[test]
fn bad_starts_and_unreachable_plans_are_typed_errors() {
    let c = chain("planar3r", "base", "tip");
    let q0 = [0.0, 0.5, 0.5];
    let p0 = c.fk(&q0).unwrap().translation.vector;
    // Plan from somewhere else.
    let goal = Vector3::new(0.5, 0.5, 0.0);
    let plan = tangent::solve(
        &(p0 - goal + Vector3::new(0.01, 0.0, 0.0)),
        &Vector3::zeros(),
        1.0,
    )
    .unwrap();
    let e = follow(&c, &plan, &goal, &q0, Orientation::Free, 100.0).unwrap_err();
    assert_eq!(e.kind(), "start_mismatch");
    // Out of reach: |goal| = 1.5 > 1.2 m. Tracking is lost when the plan
    // leaves the reachable disc.
    let far = Vector3::new(1.5, 0.0, 0.0);
    let plan = tangent::solve(&(p0 - far), &Vector3::zeros(), 1.0).unwrap();
    match follow(&c, &plan, &far, &q0, Orientation::Free, 1000.0).unwrap_err() {
        tangent::RobotError::TrackingLost { t, .. } => {
            let reach = (far + plan.state(t).position).norm();
            assert!(reach > 1.19, "lost at {t} s with the plan at {reach} m");
        }
        other => panic!("{other:?}"),
    }
    let e = follow(
        &c,
        &plan,
        &far,
        &[0.0, f64::NAN, 0.0],
        Orientation::Free,
        10.0,
    )
    .unwrap_err();
    assert_eq!(e.kind(), "invalid_value");
    let e = follow(&c, &plan, &far, &q0, Orientation::Free, -1.0).unwrap_err();
    assert!(e.to_string().contains("rate_hz"), "{e}");
}

/// Largest |value| / limit over the samples, for velocities and
/// accelerations separately.
fn ratios(c: &Chain, traj: &JointTrajectory) -> (f64, f64) {
    let (mut v, mut a) = (0.0f64, 0.0f64);
    for i in 0..traj.len() {
        for (k, j) in c.joints().iter().enumerate() {
            v = v.max(traj.qd_at(i)[k].abs() / j.limits.velocity);
            a = a.max(traj.qdd_at(i)[k].abs() / j.limits.acceleration);
        }
    }
    (v, a)
}

#[test]
fn max_rbar_matches_the_scaling_law_of_a_rest_to_rest_move() {
    // At rest the path is fixed and the time law scales: at rbar = r joint
    // speeds are sqrt(r) and accelerations r times those at rbar = 1, so the
    // threshold is min(1 / v1^2, 1 / a1).
    let cases = [
        (
            chain("ur5e", "base_link", "tool0"),
            UR_Q0.to_vec(),
            Vector3::new(0.3, -0.3, 0.2),
        ),
        (
            chain("panda", "panda_link0", "panda_hand_tcp"),
            PANDA_Q0.to_vec(),
            Vector3::new(0.2, 0.3, -0.2),
        ),
        (
            chain("iiwa14", "iiwa_link_0", "iiwa_link_ee"),
            vec![0.2, 0.6, 0.0, -1.2, 0.0, 0.9, 0.0],
            Vector3::new(-0.2, 0.2, 0.1),
        ),
    ];
    let options = RbarOptions::default();
    for (c, q0, offset) in cases {
        let p0 = c.fk(&q0).unwrap().translation.vector;
        let goal = p0 + offset;
        let plan = tangent::solve(&(p0 - goal), &Vector3::zeros(), 1.0).unwrap();
        let rate = options.samples as f64 / plan.t_final();
        let unit = follow(&c, &plan, &goal, &q0, Orientation::Hold, rate).unwrap();
        let (v1, a1) = ratios(&c, &unit);
        let predicted = (1.0 / (v1 * v1)).min(1.0 / a1);
        let found = max_rbar(
            &c,
            &q0,
            &Vector3::zeros(),
            &goal,
            Orientation::Hold,
            &options,
        )
        .unwrap();
        let rel = (found.rbar - predicted).abs() / predicted;
        println!(
            "{}: rbar {:.4} m/s^2 (predicted {predicted:.4}), T = {:.4} s, binding {:?}, {} plans",
            c.tip(),
            found.rbar,
            found.t_final,
            found.binding.as_ref().map(|b| (&b.name, b.kind, b.t)),
            found.evaluations
        );
        assert!(
            rel <= tangent::tolerances::RBAR_BRACKET,
            "{}: found {} predicted {predicted}",
            c.tip(),
            found.rbar
        );
        assert!(found.report.ok());
        let b = found.binding.expect("a limit binds");
        let kind = if 1.0 / (v1 * v1) < 1.0 / a1 {
            LimitKind::Velocity
        } else {
            LimitKind::Acceleration
        };
        assert_eq!(b.kind, kind);
    }
}

#[test]
fn max_rbar_reports_moves_that_no_bound_can_save() {
    // From rest the path is the same segment for every rbar; this one
    // takes the planar arm's joint 1 past its range whatever the speed.
    let c = chain("planar3r", "base", "tip");
    let q0 = [3.0, -0.3, -0.3];
    let p0 = c.fk(&q0).unwrap().translation.vector;
    let goal = Vector3::new(-0.9, -0.3, 0.0);
    let e = max_rbar(
        &c,
        &q0,
        &Vector3::zeros(),
        &goal,
        Orientation::Free,
        &RbarOptions::default(),
    );
    match e {
        Err(tangent::RobotError::NoFeasibleRbar { cause, .. }) => {
            assert!(cause.contains("position"), "{cause}");
            assert!(cause.contains("same for every rbar"), "{cause}");
        }
        Ok(r) => panic!("feasible at {} ({:?})", r.rbar, p0),
        Err(other) => panic!("{other}"),
    }
}

#[test]
fn max_rbar_checks_every_sample_of_the_output_rate() {
    // With the output rate given, the search samples at a multiple of it,
    // so the trajectory at that rate holds every limit at the found bound.
    // From this moving start the feasible bounds form an interval (too
    // small a bound overshoots out of reach): the search finds its top.
    let c = chain("panda", "panda_link0", "panda_hand_tcp");
    let p0 = c.fk(&PANDA_Q0).unwrap().translation.vector;
    let goal = p0 + Vector3::new(0.1, 0.05, -0.05);
    let v0 = Vector3::new(0.1, 0.05, 0.0);
    for rate in [97.0, 250.0, 1000.0] {
        let options = RbarOptions {
            output_rate_hz: Some(rate),
            ..RbarOptions::default()
        };
        let found = max_rbar(&c, &PANDA_Q0, &v0, &goal, Orientation::Hold, &options).unwrap();
        let plan = tangent::solve(&(p0 - goal), &v0, found.rbar).unwrap();
        let traj = follow(&c, &plan, &goal, &PANDA_Q0, Orientation::Hold, rate).unwrap();
        assert!(
            traj.check_limits(&c).ok(),
            "rate {rate}: rbar {}",
            found.rbar
        );
        assert!(found.rbar > 0.9 && found.rbar < 4.0, "{}", found.rbar);
        let above = tangent::solve(&(p0 - goal), &v0, found.rbar * 1.01).unwrap();
        let traj = follow(&c, &above, &goal, &PANDA_Q0, Orientation::Hold, rate * 4.0).unwrap();
        assert!(!traj.check_limits(&c).ok());
    }
}
