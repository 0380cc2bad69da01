//! The joint servo (`tangent::servo::joint`): gains in physical units put
//! the sampled loop's poles in the disk, the feedback holds a planned UR5e
//! move against a 20% inertia error and a pulse, the error after a pulse
//! decays as fast as the disk says, and bad references are rejected.

mod robots_common;

use nalgebra::{DMatrix, Vector3};
use tangent::robot::motion::{follow, JointTrajectory, Orientation};
use tangent::servo::joint::{track, JointServo, Plant, ServoError};

/// A smooth reference: each joint a quintic rest-to-rest move over 1 s,
/// sampled at `rate` (the exact derivatives).
fn quintic(dof: usize, rate: f64) -> JointTrajectory {
    let n = rate as usize;
    let mut t = JointTrajectory {
        joint_names: (0..dof).map(|j| format!("j{j}")).collect(),
        times: Vec::new(),
        q: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
        max_position_error: 0.0,
        max_orientation_error: 0.0,
        newton_steps: 0,
    };
    for i in 0..=n {
        let s = i as f64 / n as f64;
        t.times.push(s);
        for j in 0..dof {
            let d = 0.5 + 0.3 * j as f64;
            t.q.push(d * (10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5)));
            t.qd.push(d * (30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4)));
            t.qdd
                .push(d * (60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3)));
        }
    }
    t
}

#[test]
fn physical_gains_put_the_sampled_loop_in_the_disk() {
    for (rate, alpha, beta) in [(1000.0, 0.5, 0.3), (500.0, 0.2, 0.7), (250.0, 0.9, 0.0)] {
        let s = JointServo::design(rate, alpha, beta).unwrap();
        let (kp, kd) = s.gains();
        let h = 1.0 / rate;
        // The physical sampled double integrator under u = -kp e - kd e'.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, h, 0.0, 1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.5 * h * h, h]);
        let k = DMatrix::from_row_slice(1, 2, &[kp, kd]);
        let eig = (&a - &b * &k).complex_eigenvalues();
        assert!(eig.iter().all(|z| (z - beta).norm() < alpha), "{eig:?}");
        assert!(s.riccati_residual < 1e-13);
    }
}

#[test]
fn the_step_response_trades_speed_for_overshoot() {
    // Centred at 0 the poles reach the negative real axis: the error changes
    // sign (overshoot) and settles fastest; moved right they stay positive:
    // no overshoot, slower.
    let step = |alpha, beta| {
        JointServo::design(1000.0, alpha, beta)
            .unwrap()
            .step_response(1000)
    };
    let (standard, centred) = (step(1.0, 0.0), step(0.5, 0.0));
    let (right, far_right) = (step(0.45, 0.45), step(0.3, 0.6));
    assert!(
        standard.overshoot > 0.1 && centred.overshoot > 0.05,
        "{standard:?} {centred:?}"
    );
    assert!(right.overshoot < 1e-3 && far_right.overshoot < 1e-3);
    assert!(centred.settling_samples < right.settling_samples);
    assert!(right.settling_samples < far_right.settling_samples);
    let poles = JointServo::design(1000.0, 0.5, 0.0).unwrap().eigenvalues;
    assert!(poles.iter().any(|z| z.re < -0.1), "{poles:?}");
}

#[test]
fn feedback_holds_a_quintic_against_inertia_error_and_a_pulse() {
    let reference = quintic(3, 1000.0);
    let servo = JointServo::design(1000.0, 0.5, 0.3).unwrap();
    // The model exact: feed-forward alone tracks to rounding.
    let exact = track(&reference, None, &Plant::default(), 0).unwrap();
    assert!(exact.max.iter().all(|&e| e < 1e-6), "{exact:?}");
    let plant = Plant {
        inertia_error: 0.2,
        pulse: Some((0.4, 0.02, vec![5.0, -5.0, 2.0])),
    };
    let open = track(&reference, None, &plant, 200).unwrap();
    let closed = track(&reference, Some(&servo), &plant, 200).unwrap();
    for j in 0..3 {
        assert!(
            closed.max[j] * 50.0 < open.max[j],
            "joint {j}: {} vs {}",
            closed.max[j],
            open.max[j]
        );
        assert!(closed.rms[j] * 50.0 < open.rms[j]);
    }
    assert_eq!(closed.samples, 1201);
}

#[test]
fn the_error_after_a_pulse_decays_at_the_disk_rate() {
    // With the model exact, the error after the pulse obeys e(k+1) =
    // (A - BK) e(k): forty more samples shrink it by the spectral radius
    // to the 40th (inside the disk: below alpha + |beta| = 0.9), up to the
    // eigenvectors' conditioning. Without feedback it does not shrink.
    let reference = quintic(1, 1000.0);
    let servo = JointServo::design(1000.0, 0.3, 0.6).unwrap();
    let after = |servo: Option<&JointServo>, settle| {
        track(
            &reference,
            servo,
            &Plant {
                inertia_error: 0.0,
                pulse: Some((0.995, 0.002, vec![10.0])),
            },
            settle,
        )
        .unwrap()
        .final_error[0]
    };
    let rho = servo
        .eigenvalues
        .iter()
        .fold(0.0f64, |m, z| m.max(z.norm()));
    assert!(rho < 0.9 && rho > 0.5, "{rho}");
    let (e5, e45) = (after(Some(&servo), 5), after(Some(&servo), 45));
    assert!(e5 > 1e-7, "the pulse left {e5}");
    assert!(
        e45 <= 1e3 * rho.powi(40) * e5 + 1e-15,
        "{e5} -> {e45} (rho {rho})"
    );
    assert!(after(None, 45) > after(None, 5));
}

#[test]
fn feedback_holds_a_planned_ur5e_move() {
    let chain = robots_common::chain("ur5e", "base_link", "tool0");
    let q0 = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
    let start = chain.fk(&q0).unwrap().translation.vector;
    let goal = start + Vector3::new(-0.25, 0.15, -0.1);
    let plan = tangent::solve(&(start - goal), &Vector3::zeros(), 2.0).unwrap();
    let traj = follow(&chain, &plan, &goal, &q0, Orientation::Hold, 1000.0).unwrap();
    let servo = JointServo::design(1000.0, 0.5, 0.3).unwrap();
    let plant = Plant {
        inertia_error: 0.2,
        pulse: Some((0.3, 0.01, vec![2.0; 6])),
    };
    let open = track(&traj, None, &plant, 500).unwrap();
    let closed = track(&traj, Some(&servo), &plant, 500).unwrap();
    for j in 0..6 {
        assert!(closed.max[j] < 1e-3, "joint {j}: {}", closed.max[j]);
        assert!(closed.max[j] * 20.0 < open.max[j], "joint {j}");
    }
}

#[test]
fn bad_references_and_plants_are_rejected() {
    let reference = quintic(2, 100.0);
    let servo = JointServo::design(100.0, 0.5, 0.0).unwrap();
    let mut uneven = reference.clone();
    uneven.times[5] += 1e-4;
    assert!(matches!(
        track(&uneven, Some(&servo), &Plant::default(), 0),
        Err(ServoError::Sampling { index: 5, .. })
    ));
    let other_rate = JointServo::design(1000.0, 0.5, 0.0).unwrap();
    assert!(matches!(
        track(&reference, Some(&other_rate), &Plant::default(), 0),
        Err(ServoError::Sampling { .. })
    ));
    for plant in [
        Plant {
            inertia_error: -1.0,
            pulse: None,
        },
        Plant {
            inertia_error: f64::NAN,
            pulse: None,
        },
        Plant {
            inertia_error: 0.0,
            pulse: Some((0.1, 0.1, vec![1.0])),
        },
        Plant {
            inertia_error: 0.0,
            pulse: Some((f64::INFINITY, 0.1, vec![1.0, 1.0])),
        },
    ] {
        assert!(matches!(
            track(&reference, Some(&servo), &plant, 0),
            Err(ServoError::InvalidField { .. })
        ));
    }
    assert!(matches!(
        JointServo::design(0.0, 0.5, 0.0),
        Err(ServoError::InvalidField {
            field: "rate_hz",
            ..
        })
    ));
    assert!(matches!(
        JointServo::design(100.0, 0.8, 0.5),
        Err(ServoError::Design(_))
    ));
}
