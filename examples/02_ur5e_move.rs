//! Plans a minimum-time move of the UR5e's flange from a joint configuration
//! to a Cartesian goal with the orientation held, at the largest
//! acceleration bound the joint limits allow, and writes the joint
//! trajectory (1 kHz) as CSV; then re-times the same path within the joint
//! limits (`tangent::timing`).
//!
//! ```text
//! cargo run --release --example 02_ur5e_move [OUT.csv]
//! ```

use nalgebra::Vector3;
use tangent::robot::motion::{follow, Orientation};
use tangent::robot::rbar::{max_rbar, RbarOptions};
use tangent::robot::Robot;
use tangent::timing::{retime, RetimeOptions, TimingLimits};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/ur5e/ur5e.urdf");
    let robot = Robot::from_file(urdf)?;
    let chain = robot.chain("base_link", "tool0")?;

    // Start: a usual elbow-up configuration. Goal: 30 cm across, 10 cm down.
    let q0 = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
    let start = chain.fk(&q0)?;
    let goal = start.translation.vector + Vector3::new(-0.25, 0.15, -0.1);

    // The largest rbar for which every joint stays within its limits.
    let found = max_rbar(
        &chain,
        &q0,
        &Vector3::zeros(),
        &goal,
        Orientation::Hold,
        &RbarOptions::default(),
    )?;
    let binding = found.binding.as_ref().expect("some joint limit binds");
    println!(
        "rbar = {:.3} m/s^2 (binding just above: {}), T = {:.4} s, {} plans",
        found.rbar, binding, found.t_final, found.evaluations
    );

    // Plan at that bound and follow it at 1 kHz.
    let plan = tangent::solve(
        &(start.translation.vector - goal),
        &Vector3::zeros(),
        found.rbar,
    )?;
    let traj = follow(&chain, &plan, &goal, &q0, Orientation::Hold, 1000.0)?;
    let report = traj.check_limits(&chain);
    let (peak, ratio) = report.peak.clone().expect("finite velocity limits");
    println!(
        "{} samples; tracking error {:.1e} m, {:.1e} rad; closest limit: {} at {:.1}%",
        traj.len(),
        traj.max_position_error,
        traj.max_orientation_error,
        peak.name,
        100.0 * ratio
    );

    // Independent checks: the last sample is at the goal at rest with the
    // start orientation, and every joint limit holds.
    let last = traj.len() - 1;
    let end = chain.fk(traj.q_at(last))?;
    assert!((end.translation.vector - goal).norm() < 1e-9);
    assert!(end.rotation.angle_to(&start.rotation) < 1e-7);
    assert!(traj.qd_at(last).iter().all(|v| v.abs() < 1e-9));
    assert!(report.ok(), "{:?}", report.first_violation);
    assert!(ratio > 0.99, "the bound is not tight: {ratio}");

    // The same path re-timed within the joint limits (40 rad/s^2 assumed:
    // UR publishes no acceleration limits), no tip bound: slower only where
    // a joint's limit binds, so faster than the law that fits them all.
    let mut limited = chain.clone();
    limited.set_acceleration_limits(&[40.0])?;
    let limits = TimingLimits::from_chain(&limited, f64::INFINITY);
    let timed = retime(
        &limited,
        &plan,
        &goal,
        &q0,
        Orientation::Hold,
        &limits,
        &RetimeOptions::default(),
    )?;
    let (retimed, _) = timed
        .sample(1000.0)
        .expect("a start at rest is always feasible");
    println!(
        "re-timed under the joint limits: T = {:.4} s ({:.1}% less than the law's), {} stages",
        timed.t_final,
        100.0 * (1.0 - timed.t_final / plan.t_final()),
        timed.stages()
    );
    for b in timed.bindings() {
        let joint = b
            .constraint
            .joint()
            .map_or("-", |j| limited.joints()[j].name.as_str());
        println!(
            "  {} ({joint}) from t = {:.4} to {:.4} s",
            b.constraint.kind(),
            b.t[0],
            b.t[1]
        );
    }
    assert!(retimed.check_limits(&limited).ok());
    assert!(timed.t_final < plan.t_final());
    let end = chain.fk(retimed.q_at(retimed.len() - 1))?;
    assert!((end.translation.vector - goal).norm() < 1e-9);

    let out = std::env::args().nth(1).unwrap_or_else(|| {
        std::env::temp_dir()
            .join("ur5e_move.csv")
            .display()
            .to_string()
    });
    traj.write_csv(std::io::BufWriter::new(std::fs::File::create(&out)?))?;
    println!("joint trajectory written to {out}");
    Ok(())
}
