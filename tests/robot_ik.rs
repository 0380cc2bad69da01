//! Inverse kinematics round trips: targets are FK of random configurations
//! within the limits, so every one is reachable; the solver starts from the
//! middle of the joint ranges (not from the answer) and must return a
//! configuration whose FK is the target.

mod robots_common;
use robots_common::{chain, random_q};

use tangent::rng::SplitMix64;
use tangent::robot::ik::{self, IkOptions, IkStatus, Target};
use tangent::robot::Chain;

/// Runs `n` round trips and returns how many converged; checks every
/// answer independently with FK and against the limits.
fn round_trips(chain: &Chain, n: usize, pose: bool, seed: u64) -> usize {
    let mut rng = SplitMix64::new(seed);
    let options = IkOptions::default();
    let mut ok = 0;
    let mut iterations = 0;
    for _ in 0..n {
        let q = random_q(chain, &mut rng);
        let goal = chain.fk(&q).unwrap();
        let target = if pose {
            Target::Pose(goal)
        } else {
            Target::Position(goal.translation.vector)
        };
        let sol = ik::solve(chain, &target, None, &options).unwrap();
        iterations += sol.iterations;
        assert!(chain.within_position_limits(&sol.q));
        if sol.status == IkStatus::Converged {
            let got = chain.fk(&sol.q).unwrap();
            let dp = (got.translation.vector - goal.translation.vector).norm();
            assert!(dp <= options.position_tolerance * 1.000001, "{dp:e}");
            if pose {
                let d = got.rotation.inverse() * goal.rotation;
                let dr = 2.0 * d.imag().norm().atan2(d.w.abs());
                assert!(dr <= options.orientation_tolerance * 1.01, "{dr:e}");
            }
            ok += 1;
        }
    }
    let rate = ok as f64 / n as f64; // for the log line
    println!(
        "{} {}: {ok}/{n} converged ({:.2}%), {:.1} iterations per solve",
        chain.tip(),
        if pose { "pose" } else { "position" },
        100.0 * rate,
        iterations as f64 / n as f64
    );
    ok
}

/// Round trips per robot and target kind; the README states the rates
/// asserted below (100% everywhere but Panda poses, 99.95%).
const N: usize = 10_000;

#[test]
fn ur5e_round_trips() {
    let c = chain("ur5e", "base_link", "tool0");
    assert!(round_trips(&c, N, true, 1) == N);
    assert!(round_trips(&c, N, false, 2) == N);
}

#[test]
fn panda_round_trips() {
    let c = chain("panda", "panda_link0", "panda_hand_tcp");
    assert!(round_trips(&c, N, true, 3) >= N * 9995 / 10_000);
    assert!(round_trips(&c, N, false, 4) == N);
}

#[test]
fn iiwa14_round_trips() {
    let c = chain("iiwa14", "iiwa_link_0", "iiwa_link_ee");
    assert!(round_trips(&c, N, true, 5) == N);
    assert!(round_trips(&c, N, false, 6) == N);
}

#[test]
fn planar_round_trips_and_agrees_with_closed_form_reach() {
    let c = chain("planar3r", "base", "tip");
    assert!(round_trips(&c, N, false, 7) == N);
    // Out of reach (|p| > 1.2 m) or off the plane: reported, not converged.
    for p in [[1.3, 0.0, 0.0], [0.5, 0.2, 0.1]] {
        let target = Target::Position(nalgebra::Vector3::from(p));
        let sol = ik::solve(&c, &target, None, &IkOptions::default()).unwrap();
        assert_eq!(sol.status, IkStatus::NotConverged);
        assert!(sol.position_error > 0.09);
    }
}

#[test]
fn a_seed_at_the_answer_converges_without_iterating() {
    let c = chain("ur5e", "base_link", "tool0");
    let q = [0.3, -1.2, 1.4, -0.5, 1.1, 0.2];
    let target = Target::Pose(c.fk(&q).unwrap());
    let sol = ik::solve(&c, &target, Some(&q), &IkOptions::default()).unwrap();
    assert_eq!(sol.status, IkStatus::Converged);
    assert_eq!(sol.iterations, 0);
    assert_eq!(sol.q, q);
}

#[test]
fn bad_targets_and_seeds_are_typed_errors() {
    let c = chain("ur5e", "base_link", "tool0");
    let o = IkOptions::default();
    let nan = Target::Position(nalgebra::Vector3::new(0.1, f64::NAN, 0.0));
    let e = ik::solve(&c, &nan, None, &o).unwrap_err();
    assert_eq!(e.kind(), "invalid_value");
    assert!(e.to_string().contains("position[1]"), "{e}");
    let ok = Target::Position(nalgebra::Vector3::new(0.3, 0.2, 0.3));
    let e = ik::solve(&c, &ok, Some(&[0.0; 5]), &o).unwrap_err();
    assert_eq!(e.kind(), "joint_count");
    let e = ik::solve(&c, &ok, Some(&[0.0, 0.0, f64::INFINITY, 0.0, 0.0, 0.0]), &o).unwrap_err();
    assert!(e.to_string().contains("seed[2]"), "{e}");
    let bad = IkOptions {
        position_tolerance: -1.0,
        ..o
    };
    assert_eq!(
        ik::solve(&c, &ok, None, &bad).unwrap_err().kind(),
        "invalid_value"
    );
}
