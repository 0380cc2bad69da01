//! Closed-form UR inverse kinematics against forward kinematics and against
//! the numerical solver.

mod robots_common;
use robots_common::{chain, random_q};

use std::f64::consts::PI;
use tangent::rng::SplitMix64;
use tangent::robot::ik::{self, IkOptions, IkStatus, Target};
use tangent::robot::ur::{UrArm, UrDh};

fn wrapped_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y).rem_euclid(2.0 * PI);
            d.min(2.0 * PI - d)
        })
        .fold(0.0, f64::max)
}

#[test]
fn every_ur5e_pose_gives_solutions_that_include_the_configuration() {
    let c = chain("ur5e", "base_link", "tool0");
    let arm = UrArm::from_chain(&c, UrDh::UR5E).unwrap();
    let mut rng = SplitMix64::new(21);
    let mut total = 0;
    let n = 10_000;
    for _ in 0..n {
        let q = random_q(&c, &mut rng);
        let target = c.fk(&q).unwrap();
        let sols = arm.solve(&target);
        total += sols.len();
        assert!(!sols.is_empty(), "{q:?}");
        for s in &sols {
            // Independent check through the URDF chain.
            let got = c.fk(s).unwrap();
            assert!((got.translation.vector - target.translation.vector).norm() < 1e-9);
            assert!(got.rotation.angle_to(&target.rotation) < 1e-7);
        }
        let nearest = sols
            .iter()
            .map(|s| wrapped_distance(s, &q))
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-6, "{q:?}: nearest solution {nearest:e} away");
    }
    println!(
        "UR5e closed form: {:.2} solutions per pose on average",
        total as f64 / n as f64
    );
    // The README: 7.1 on average.
    assert!((total as f64 / n as f64 - 7.1).abs() < 0.05);
}

#[test]
fn nearest_solution_agrees_with_the_numerical_solver_from_a_close_seed() {
    let c = chain("ur5e", "base", "tool0");
    let arm = UrArm::from_chain(&c, UrDh::UR5E).unwrap();
    let mut rng = SplitMix64::new(22);
    let mut skipped = 0;
    for _ in 0..500 {
        let q = random_q(&c, &mut rng);
        let target = c.fk(&q).unwrap();
        let seed: Vec<f64> = q.iter().map(|v| v + rng.uniform(-0.05, 0.05)).collect();
        // Near a singularity two solutions can be closer than the seed's
        // noise; then "nearest" need not be q. Skip those poses.
        let sols = arm.solve(&target);
        let close = sols
            .iter()
            .filter(|s| wrapped_distance(&s[..], &q) < 0.15)
            .count();
        if close > 1 {
            skipped += 1;
            continue;
        }
        let closed = arm.nearest(&c, &target, &seed).unwrap();
        assert!(
            closed.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-6),
            "{q:?} {closed:?}"
        );
        let numeric = ik::solve(
            &c,
            &Target::Pose(target),
            Some(&seed),
            &IkOptions::default(),
        )
        .unwrap();
        assert_eq!(numeric.status, IkStatus::Converged);
        assert!(
            wrapped_distance(&closed, &numeric.q) < 1e-6,
            "{closed:?} {:?}",
            numeric.q
        );
    }
    assert!(skipped < 50, "{skipped} of 500 poses near a singularity");
}

#[test]
fn out_of_reach_and_mismatched_chains() {
    let c = chain("ur5e", "base_link", "tool0");
    let arm = UrArm::from_chain(&c, UrDh::UR5E).unwrap();
    let far = nalgebra::Isometry3::translation(2.0, 0.0, 0.2);
    assert!(arm.solve(&far).is_empty());
    // Other lengths do not match the URDF.
    let wrong = UrDh {
        a2: -0.6127,
        ..UrDh::UR5E
    };
    assert_eq!(
        UrArm::from_chain(&c, wrong).unwrap_err().kind(),
        "invalid_value"
    );
    let panda = chain("panda", "panda_link0", "panda_link8");
    assert_eq!(
        UrArm::from_chain(&panda, UrDh::UR5E).unwrap_err().kind(),
        "joint_count"
    );
}
