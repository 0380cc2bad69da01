//! A joint servo tracking a planned UR5e move: each joint a double
//! integrator sampled at 1 kHz, the planned acceleration fed forward and a
//! disk-pole LQR on the tracking error. The real arm has 20% more inertia
//! than the model and takes a 10 ms acceleration pulse mid-move. Prints the
//! tracking errors with and without feedback, and how the disk's radius and
//! centre trade settling speed for overshoot; checks the figures.
//!
//! ```text
//! cargo run --release --example 05_servo
//! ```

use nalgebra::Vector3;
use tangent::robot::motion::{follow, Orientation};
use tangent::robot::Robot;
use tangent::servo::joint::{track, JointServo, Plant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/ur5e/ur5e.urdf");
    let chain = Robot::from_file(urdf)?.chain("base_link", "tool0")?;
    let q0 = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
    let start = chain.fk(&q0)?.translation.vector;
    let goal = start + Vector3::new(-0.25, 0.15, -0.1);
    let plan = tangent::solve(&(start - goal), &Vector3::zeros(), 2.0)?;
    let reference = follow(&chain, &plan, &goal, &q0, Orientation::Hold, 1000.0)?;
    println!(
        "UR5e move: T = {:.4} s, {} samples at 1 kHz",
        plan.t_final(),
        reference.len()
    );

    let plant = Plant {
        inertia_error: 0.2,
        pulse: Some((0.3, 0.01, vec![2.0; 6])),
    };
    let settle = 500;
    let servo = JointServo::design(1000.0, 0.5, 0.3)?;
    let (kp, kd) = servo.gains();
    println!("disk |z - 0.3| < 0.5: kp = {kp:.0} 1/s^2, kd = {kd:.1} 1/s");
    let open = track(&reference, None, &plant, settle)?;
    let closed = track(&reference, Some(&servo), &plant, settle)?;
    println!(
        "{:>6} {:>14} {:>14} {:>14} {:>14}",
        "joint", "max ff (rad)", "max fb (rad)", "rms ff (rad)", "rms fb (rad)"
    );
    for j in 0..6 {
        println!(
            "{:>6} {:>14.3e} {:>14.3e} {:>14.3e} {:>14.3e}",
            j + 1,
            open.max[j],
            closed.max[j],
            open.rms[j],
            closed.rms[j]
        );
        // Feedback holds every joint within a milliradian, at least twenty
        // times better than feed-forward alone, and ends on the goal.
        assert!(closed.max[j] < 1e-3, "joint {j}: {}", closed.max[j]);
        assert!(closed.max[j] * 20.0 < open.max[j], "joint {j}");
        assert!(closed.rms[j] * 20.0 < open.rms[j], "joint {j}");
        assert!(
            closed.final_error[j] < 1e-9,
            "joint {j}: {}",
            closed.final_error[j]
        );
    }

    println!(
        "\n{:>6} {:>6} {:>10} {:>10} {:>14}",
        "alpha", "beta", "overshoot", "settle", "worst max fb"
    );
    // The README's figures: every joint within 4.5e-6 rad with feedback,
    // up to 9.0e-2 without.
    let worst = |t: &tangent::servo::joint::Tracking| t.max.iter().fold(0.0f64, |m, &e| m.max(e));
    println!(
        "worst: {:.1e} rad with feedback, {:.1e} rad without",
        worst(&closed),
        worst(&open)
    );
    assert_eq!(format!("{:.1e}", worst(&closed)), "4.5e-6");
    assert_eq!(format!("{:.1e}", worst(&open)), "9.0e-2");

    // The README's table: overshoot (%), settling (ms), worst error (rad).
    let readme = [
        (14.0, 4, 2.2e-6),
        (8.0, 2, 2.5e-6),
        (0.0, 6, 7.3e-6),
        (0.0, 10, 1.5e-5),
        (0.0, 35, 7.0e-5),
    ];
    let mut rows = Vec::new();
    for (alpha, beta) in [
        (1.0, 0.0),
        (0.5, 0.0),
        (0.45, 0.45),
        (0.3, 0.6),
        (0.1, 0.85),
    ] {
        let s = JointServo::design(1000.0, alpha, beta)?;
        let step = s.step_response(2000);
        let t = track(&reference, Some(&s), &plant, settle)?;
        let worst = t.max.iter().fold(0.0f64, |m, &e| m.max(e));
        println!(
            "{alpha:>6} {beta:>6} {:>9.1}% {:>7} ms {worst:>14.3e}",
            100.0 * step.overshoot,
            step.settling_samples
        );
        let (o, settle_ms, e) = readme[rows.len()];
        assert_eq!(format!("{:.1}", 100.0 * step.overshoot), format!("{o:.1}"));
        assert_eq!(step.settling_samples, settle_ms);
        assert_eq!(format!("{worst:.1e}"), format!("{e:.1e}"));
        rows.push((alpha, beta, step, worst));
    }
    // Centred at 0 the poles go negative: fastest, with overshoot. Moved
    // right they stay positive: no overshoot, slower settling.
    let by = |a: f64, b: f64| rows.iter().find(|r| r.0 == a && r.1 == b).unwrap();
    assert!(by(1.0, 0.0).2.overshoot > 0.1 && by(0.5, 0.0).2.overshoot > 0.05);
    for (a, b) in [(0.45, 0.45), (0.3, 0.6), (0.1, 0.85)] {
        assert!(by(a, b).2.overshoot < 1e-3, "({a}, {b})");
        assert!(by(a, b).2.settling_samples > by(0.5, 0.0).2.settling_samples);
    }
    assert!(by(0.1, 0.85).2.settling_samples > by(0.3, 0.6).2.settling_samples);
    Ok(())
}
