//! Re-timing along the planned path (`tangent::timing`): the closed-form
//! stage solver against Clarabel, the law reproduced where no joint limit
//! binds, TOPP-RA's figures where the tip bound is inactive, and samples
//! that hold every limit, checked by finite differences and FK.

mod robots_common;

use nalgebra::Vector3;
use robots_common::{chain, UR5E_Q0};
use tangent::rng::SplitMix64;
use tangent::robot::{Chain, Orientation};
use tangent::timing::stage::{Constraint, Stage};
use tangent::timing::{
    retime, JointPath, PathPoint, RetimeOptions, Retimed, StageMethod, TimedSample, TimingError,
    TimingLimits, TimingStatus,
};

const GOAL: [f64; 3] = [0.3, 0.4, 0.4];

/// The README's UR5e move: chain (joint accelerations `accel`), the law
/// from `v0` at `rbar`, its goal.
fn ur5e_move(
    accel: f64,
    v0: Vector3<f64>,
    rbar: f64,
) -> (Chain, tangent::Solution<3>, Vector3<f64>) {
    let mut chain = chain("ur5e", "base_link", "tool0");
    chain.set_acceleration_limits(&[accel]).unwrap();
    let goal = Vector3::from(GOAL);
    let start = chain.fk(&UR5E_Q0).unwrap().translation.vector;
    let plan = tangent::solve(&(start - goal), &v0, rbar).unwrap();
    (chain, plan, goal)
}

fn retimed(
    chain: &Chain,
    plan: &tangent::Solution<3>,
    goal: &Vector3<f64>,
    limits: &TimingLimits,
    options: &RetimeOptions,
) -> Retimed {
    retime(
        chain,
        plan,
        goal,
        &UR5E_Q0,
        Orientation::Hold,
        limits,
        options,
    )
    .unwrap()
}

fn random_stage(rng: &mut SplitMix64, cones: usize) -> Stage {
    let v3 = |rng: &mut SplitMix64| {
        Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        )
    };
    let mut st = Stage::default();
    for _ in 0..cones {
        let (a, b) = (v3(rng), v3(rng));
        st.cone(a, b, rng.uniform(0.5, 2.0), Constraint::TipAcceleration);
    }
    for j in 0..4 {
        let (a, b) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        st.strip(
            a,
            b,
            rng.uniform(0.5, 2.0),
            Constraint::JointAcceleration(j),
        );
        st.row(
            0.0,
            rng.uniform(0.0, 1.0),
            rng.uniform(0.5, 4.0),
            Constraint::JointVelocity(j),
        );
    }
    let d2 = rng.uniform(1e-3, 0.1);
    st.row(d2, 1.0, rng.uniform(0.0, 5.0), Constraint::Ahead);
    st.row(-d2, -1.0, 0.0, Constraint::Free);
    st.row(0.0, -1.0, 0.0, Constraint::Free);
    st
}

#[test]
fn the_closed_form_stage_solver_agrees_with_clarabel() {
    let mut rng = SplitMix64::new(7);
    let mut worst = 0.0f64;
    for trial in 0..3000 {
        let st = random_stage(&mut rng, trial % 3);
        let (closed, _) = st.max_x().expect("bounded");
        let conic = st.max_x_conic().expect("solved");
        let e = (closed - conic).abs() / conic.abs().max(1e-3);
        worst = worst.max(e);
        assert!(e < 1e-8, "trial {trial}: closed {closed} conic {conic}");
        // The answer is in the set, and a bit above it is not.
        assert!(st.interval(closed).is_nonempty(), "trial {trial}");
        assert!(
            !st.interval(closed * (1.0 + 1e-6) + 1e-9).is_nonempty(),
            "trial {trial}"
        );
    }
    assert!(worst < 1e-8);
}

#[test]
fn an_interval_shut_by_a_cone_or_a_row_is_empty() {
    // |u| <= 1 and |x| <= 1 from a cone whose B is across A: at x = 2 the
    // cone holds no u (lo = +inf), which must not read as non-empty.
    let mut st = Stage::default();
    st.cone(Vector3::x(), Vector3::y(), 1.0, Constraint::TipAcceleration);
    assert!(st.interval(0.5).is_nonempty());
    assert!(!st.interval(2.0).is_nonempty());
    assert_eq!(st.max_x().unwrap().0, 1.0);
    // A constraint on x alone: 2 x <= 1.
    let mut st = Stage::default();
    st.row(0.0, 2.0, 1.0, Constraint::JointVelocity(0));
    st.strip(1.0, 0.0, 1.0, Constraint::JointAcceleration(0));
    assert!(!st.interval(0.6).is_nonempty());
    assert_eq!(st.max_x().unwrap(), (0.5, Constraint::JointVelocity(0)));
    // Nothing bounds x.
    let mut st = Stage::default();
    st.strip(1.0, 0.0, 1.0, Constraint::JointAcceleration(0));
    assert!(st.max_x().is_none());
}

#[test]
fn where_no_joint_limit_binds_the_law_is_reproduced() {
    // From rest: a straight path; with 1e4 rad/s^2 and rbar = 2 no joint
    // limit comes near.
    for (v0, rbar) in [
        (Vector3::zeros(), 2.0),
        (Vector3::new(0.3, 0.0, 0.1), 2.0),
        (Vector3::new(-0.2, 0.25, 0.0), 5.0),
    ] {
        let (chain, plan, goal) = ur5e_move(1e4, v0, rbar);
        let limits = TimingLimits::from_chain(&chain, rbar);
        // Without the margin: the law's T to the grid's error estimate.
        let exact = RetimeOptions {
            margin: 0.0,
            ..RetimeOptions::default()
        };
        let r = retimed(&chain, &plan, &goal, &limits, &exact);
        assert_eq!(r.status, TimingStatus::Ok);
        let t = plan.t_final();
        assert!(
            (r.t_final - t).abs() <= r.error_estimate + 1e-12 * t,
            "{v0:?}: {} vs {t} (estimate {:e})",
            r.t_final,
            r.error_estimate
        );
        assert!(r.error_estimate <= 1e-4 * t);
        // The tip bound binds everywhere, and nothing else.
        let b = r.bindings();
        assert_eq!(b.len(), 1, "{b:?}");
        assert_eq!(b[0].constraint, Constraint::TipAcceleration);
        // With the default margin: slower by at most the margin's share.
        let r = retimed(&chain, &plan, &goal, &limits, &RetimeOptions::default());
        assert!(
            r.t_final >= t * (1.0 - 1e-12) && r.t_final <= t * (1.0 + 1e-4) + r.error_estimate,
            "{v0:?}: {} vs {t}",
            r.t_final
        );
    }
}

#[test]
fn with_the_tip_bound_inactive_it_matches_toppra() {
    let data: serde_json::Value =
        serde_json::from_str(include_str!("data/toppra_ur5e.json")).unwrap();
    assert_eq!(data["versions"]["toppra"], "0.6.10");
    let (chain, plan, goal) = ur5e_move(40.0, Vector3::zeros(), 13.094612587605297);
    // The very path TOPP-RA was given.
    let path =
        JointPath::from_plan(&chain, &plan, &goal, &UR5E_Q0, Orientation::Hold, 1000).unwrap();
    let mut p = PathPoint::new(6);
    for (s, q) in data["path_knots"].as_object().unwrap() {
        path.eval(s.parse().unwrap(), &mut p);
        for (a, b) in p.q.iter().zip(q.as_array().unwrap()) {
            assert!((a - b.as_f64().unwrap()).abs() < 1e-14, "s = {s}");
        }
    }
    let limits = TimingLimits::from_chain(&chain, f64::INFINITY);
    let r = retimed(&chain, &plan, &goal, &limits, &RetimeOptions::default());
    let runs = data["runs"].as_array().unwrap();
    let finest = runs
        .iter()
        .filter(|r| r["gridpoints"] == 16001)
        .map(|r| r["duration"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    for run in runs {
        let t = run["duration"].as_f64().unwrap();
        let ratio = r.t_final / t;
        assert!(
            (0.99..=1.01).contains(&ratio),
            "{run}: {} / {t} = {ratio}",
            r.t_final
        );
    }
    // TOPP-RA converges from above as its grid grows; ours is within 0.1%
    // of its finest grid.
    assert!(
        (r.t_final / finest - 1.0).abs() < 1e-3,
        "{} vs {finest}",
        r.t_final
    );
    // The joint velocity binds in the middle, the acceleration of the same
    // joint before and after.
    let kinds: Vec<Constraint> = r.bindings().iter().map(|b| b.constraint).collect();
    assert_eq!(
        kinds,
        [
            Constraint::JointAcceleration(0),
            Constraint::JointVelocity(0),
            Constraint::JointAcceleration(0)
        ]
    );
    // The README's figures: the law at its largest feasible bound takes
    // 0.2313 s, the re-timed path 0.1930 s (16.6% less), on the automatic
    // grid of 500 stages.
    assert!((plan.t_final() - 0.2313).abs() < 5e-5);
    assert!((r.t_final - 0.1930).abs() < 5e-5, "{}", r.t_final);
    assert!((1.0 - r.t_final / plan.t_final() - 0.166).abs() < 5e-4);
    assert_eq!(r.stages(), 500);
    assert!(r.error_estimate < 3e-6);
    let b = r.bindings();
    assert!(
        (b[0].s[1] - 0.42).abs() < 5e-3 && (b[1].s[1] - 0.59).abs() < 5e-3,
        "{b:?}"
    );
    for (i, run) in runs.iter().enumerate() {
        let t = run["duration"].as_f64().unwrap();
        let want = [0.004, 0.001, 0.0003][i % 3];
        assert!((1.0 - r.t_final / t).abs() < want, "{run}");
    }
}

/// Samples at `rate`: every limit held, consistent derivatives, the tip on
/// its path and at the goal at rest.
fn assert_samples_hold(chain: &Chain, r: &Retimed, limits: &TimingLimits, rate: f64) {
    let (traj, tips) = r.sample(rate).unwrap();
    let report = traj.check_limits(chain);
    assert!(report.ok(), "{:?}", report.first_violation);
    let n = traj.dof();
    for (i, tip) in tips.iter().enumerate() {
        let fk = chain.fk(traj.q_at(i)).unwrap().translation.vector;
        assert!((fk - tip.position).norm() < 1e-9, "sample {i}");
        // On the law's path: the tip's position is the law's at s.
        let law = r.path.tip(tip.s);
        assert!((law.x - tip.position).norm() < 1e-12);
        assert!(tip.acceleration.norm() <= limits.rbar * (1.0 + 1e-9));
    }
    // Differences of q and q' between consecutive samples equal the
    // integrals of q' and q'' over the interval (5-point Gauss-Legendre on
    // each stage's piece, where the motion is smooth).
    let nodes = [
        (-0.906179845938664, 0.236926885056189),
        (-0.538469310105683, 0.478628670499366),
        (0.0, 0.568888888888889),
        (0.538469310105683, 0.478628670499366),
        (0.906179845938664, 0.236926885056189),
    ];
    let mut at = TimedSample::new(n);
    for i in 0..traj.len() - 1 {
        let (ta, tb) = (traj.times[i], traj.times[i + 1]);
        let mut cuts = vec![ta];
        cuts.extend(r.t.iter().copied().filter(|&t| t > ta && t < tb));
        cuts.push(tb);
        let (mut dq, mut dqd) = (vec![0.0; n], vec![0.0; n]);
        for w in cuts.windows(2) {
            let (mid, half) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            for (x, weight) in nodes {
                r.at(mid + half * x, &mut at);
                for j in 0..n {
                    dq[j] += half * weight * at.qd[j];
                    dqd[j] += half * weight * at.qdd[j];
                }
            }
        }
        let h = tb - ta;
        for j in 0..n {
            let e = (traj.q_at(i + 1)[j] - traj.q_at(i)[j] - dq[j]).abs();
            assert!(
                e <= 1e-9 * limits.velocity[j] * h,
                "sample {i} joint {j}: q error {e:e}"
            );
            let e = (traj.qd_at(i + 1)[j] - traj.qd_at(i)[j] - dqd[j]).abs();
            let scale = limits.acceleration[j].min(1e3);
            assert!(
                e <= 1e-7 * scale * h,
                "sample {i} joint {j}: q' error {e:e}"
            );
        }
    }
    let last = traj.len() - 1;
    assert!(traj.qd_at(last).iter().all(|v| v.abs() < 1e-9));
    assert!((tips[last].position - r.path.goal()).norm() < 1e-12);
    assert_eq!(traj.times[last], r.t_final);
}

#[test]
fn samples_hold_every_limit_with_consistent_derivatives() {
    // Velocity and acceleration bind (from rest); a moving start at a
    // bound the law breaks.
    let cases = [
        (40.0, Vector3::zeros(), 13.09, f64::INFINITY),
        (40.0, Vector3::zeros(), 50.0, 50.0),
        (100.0, Vector3::new(0.2, -0.1, 0.0), 30.0, 30.0),
    ];
    for (accel, v0, rbar, tip) in cases {
        let (chain, plan, goal) = ur5e_move(accel, v0, rbar);
        let limits = TimingLimits::from_chain(&chain, tip);
        let r = retimed(&chain, &plan, &goal, &limits, &RetimeOptions::default());
        assert_eq!(r.status, TimingStatus::Ok, "{accel} {v0:?} {rbar}");
        let check = r.check(Some(&chain), &limits, 16);
        assert!(check.holds(1e-12, 1e-10), "{check:?}");
        for rate in [1000.0, 10_000.0] {
            assert_samples_hold(&chain, &r, &limits, rate);
        }
        // Faster than the law where the law breaks a limit is allowed only
        // within them: the law itself is not.
        let law = tangent::robot::motion::follow(
            &chain,
            &plan,
            &goal,
            &UR5E_Q0,
            Orientation::Hold,
            1000.0,
        )
        .unwrap();
        if !law.check_limits(&chain).ok() {
            assert!(r.t_final > plan.t_final());
        }
    }
}

#[test]
fn the_check_sees_a_timing_beyond_the_limits() {
    let (chain, plan, goal) = ur5e_move(40.0, Vector3::zeros(), 13.09);
    let limits = TimingLimits::from_chain(&chain, f64::INFINITY);
    let r = retimed(&chain, &plan, &goal, &limits, &RetimeOptions::default());
    assert!(r.check(Some(&chain), &limits, 8).holds(0.0, 1e-10));
    // The same timing against limits 1% lower fails on both kinds.
    let lower = TimingLimits {
        velocity: limits.velocity.iter().map(|v| v * 0.99).collect(),
        acceleration: limits.acceleration.iter().map(|v| v * 0.99).collect(),
        rbar: f64::INFINITY,
    };
    let c = r.check(Some(&chain), &lower, 8);
    assert!(!c.holds(0.0, 1e-10));
    assert!(
        c.joint_velocity.0 > 1.005 && c.joint_acceleration.0 > 1.005,
        "{c:?}"
    );
    // Without the margin, between grid points the limits are exceeded, a
    // little: the margin is what holds them.
    let bare = RetimeOptions {
        margin: 0.0,
        stages: Some(1000),
        ..RetimeOptions::default()
    };
    let r = retimed(&chain, &plan, &goal, &limits, &bare);
    let c = r.check(Some(&chain), &limits, 16);
    // The README's figure: 2.4e-6 on 1000 stages.
    let over = c.joint_velocity.0 - 1.0;
    assert!((2.3e-6..2.5e-6).contains(&over), "{c:?}");
}

#[test]
fn the_conic_stage_method_gives_the_same_timing() {
    let (chain, plan, goal) = ur5e_move(40.0, Vector3::new(0.2, 0.0, 0.1), 20.0);
    let limits = TimingLimits::from_chain(&chain, 20.0);
    let options = RetimeOptions {
        stages: Some(200),
        // Without the margin, so that both take the same branch at the start.
        margin: 0.0,
        ..RetimeOptions::default()
    };
    let a = retimed(&chain, &plan, &goal, &limits, &options);
    let b = retimed(
        &chain,
        &plan,
        &goal,
        &limits,
        &RetimeOptions {
            method: StageMethod::Conic,
            ..options
        },
    );
    assert_eq!(a.status, TimingStatus::Ok);
    assert!(
        (a.t_final - b.t_final).abs() < 1e-9 * a.t_final,
        "{} vs {}",
        a.t_final,
        b.t_final
    );
}

#[test]
fn bad_limits_are_errors_and_an_unkeepable_start_is_a_status() {
    let (chain, plan, goal) = ur5e_move(40.0, Vector3::zeros(), 13.09);
    let good = TimingLimits::from_chain(&chain, 10.0);
    let opts = RetimeOptions::default();
    let run = |l: &TimingLimits, o: &RetimeOptions| {
        retime(&chain, &plan, &goal, &UR5E_Q0, Orientation::Hold, l, o)
    };
    for bad in [0.0, -1.0, f64::NAN] {
        let mut l = good.clone();
        l.acceleration[2] = bad;
        assert!(matches!(
            run(&l, &opts),
            Err(TimingError::InvalidLimit { index: 2, .. })
        ));
        let mut l = good.clone();
        l.rbar = bad;
        assert!(matches!(
            run(&l, &opts),
            Err(TimingError::InvalidLimit { field: "rbar", .. })
        ));
    }
    let mut l = good.clone();
    l.velocity.pop();
    assert!(matches!(
        run(&l, &opts),
        Err(TimingError::LimitCount {
            got: 5,
            expected: 6,
            ..
        })
    ));
    for bad in [
        RetimeOptions {
            margin: -0.1,
            ..opts
        },
        RetimeOptions {
            margin: f64::NAN,
            ..opts
        },
        RetimeOptions {
            stages: Some(1),
            ..opts
        },
        RetimeOptions {
            tolerance: 0.0,
            ..opts
        },
    ] {
        assert!(
            matches!(run(&good, &bad), Err(TimingError::InvalidOption { .. })),
            "{bad:?}"
        );
    }
    // Nothing bounds the acceleration: no tip bound, no joint limit.
    let free = TimingLimits {
        velocity: good.velocity.clone(),
        acceleration: vec![f64::INFINITY; 6],
        rbar: f64::INFINITY,
    };
    assert!(matches!(
        run(&free, &opts),
        Err(TimingError::Unbounded { .. })
    ));
    // A start at the wrong place is the path's error.
    assert!(matches!(
        retime(
            &chain,
            &plan,
            &goal,
            &[0.0; 6],
            Orientation::Hold,
            &good,
            &opts
        ),
        Err(TimingError::Robot(
            tangent::RobotError::StartMismatch { .. }
        ))
    ));
    // A moving start whose speed the joints cannot keep on this path.
    let (chain, plan, goal) = ur5e_move(40.0, Vector3::new(0.3, 0.0, 0.0), 40.0);
    let l = TimingLimits::from_chain(&chain, 40.0);
    let r = retime(&chain, &plan, &goal, &UR5E_Q0, Orientation::Hold, &l, &opts).unwrap();
    match r.status {
        TimingStatus::Infeasible {
            x0,
            limit,
            constraint,
        } => {
            assert!(x0 > limit);
            assert_eq!(constraint, Constraint::JointAcceleration(0));
        }
        other => panic!("{other:?}"),
    }
    assert!(r.sample(1000.0).is_none());
}
