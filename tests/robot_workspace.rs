//! The workspace estimate: its conservative inner region must be reachable,
//! which inverse kinematics checks point by point.

mod robots_common;
use robots_common::chain;

use nalgebra::Vector3;
use tangent::rng::SplitMix64;
use tangent::robot::ik::{self, IkOptions, IkStatus, Target};
use tangent::robot::workspace::WorkspaceOptions;
use tangent::robot::{Chain, Workspace};

/// Uniform points in the inner ball (or disc), each solved by IK.
fn inner_points_are_reachable(c: &Chain, ws: &Workspace, n: usize) {
    let mut rng = SplitMix64::new(99);
    let mut solved = 0;
    let mut drawn = 0;
    while drawn < n {
        let mut d = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        if let Some(nrm) = ws.normal {
            d -= nrm * nrm.dot(&d);
        }
        if d.norm() >= 1.0 {
            continue;
        }
        let p = ws.center + d * ws.radius;
        assert!(ws.contains(&p));
        drawn += 1;
        let sol = ik::solve(c, &Target::Position(p), None, &IkOptions::default()).unwrap();
        if sol.status == IkStatus::Converged {
            solved += 1;
        } else {
            println!("unreached: {p:?} error {:e}", sol.position_error);
        }
    }
    println!(
        "{}: inner ball centre {:.3?} radius {:.3} m covers {:.1}% of samples; max reach {:.3} m; {solved}/{n} inner points reached",
        c.tip(),
        ws.center.as_slice(),
        ws.radius,
        100.0 * ws.coverage,
        ws.max_reach
    );
    assert_eq!(solved, n, "{}: inner points not reachable", c.tip());
}

#[test]
fn ur5e_inner_ball_is_reachable() {
    let c = chain("ur5e", "base_link", "tool0");
    let ws = Workspace::estimate(&c, &WorkspaceOptions::default()).unwrap();
    assert!(ws.normal.is_none());
    // Published reach 850 mm (to the flange, from the shoulder axis); the
    // samples cannot exceed the sum of the link offsets.
    assert!(ws.max_reach <= c.length_scale());
    assert!(ws.max_reach > 0.85, "{}", ws.max_reach);
    assert!(ws.radius > 0.3 && ws.radius < 0.95, "{}", ws.radius);
    assert!(ws.coverage > 0.03, "{}", ws.coverage);
    inner_points_are_reachable(&c, &ws, 2000);
    // Far points are neither in the ball nor sampled.
    let far = ws.center + Vector3::new(3.0, 0.0, 0.0);
    assert!(!ws.contains(&far) && !ws.sampled(&far));
}

#[test]
fn panda_and_iiwa_inner_balls_are_reachable() {
    for c in [
        chain("panda", "panda_link0", "panda_hand_tcp"),
        chain("iiwa14", "iiwa_link_0", "iiwa_link_ee"),
    ] {
        let ws = Workspace::estimate(&c, &WorkspaceOptions::default()).unwrap();
        assert!(ws.radius > 0.2, "{}: {}", c.tip(), ws.radius);
        inner_points_are_reachable(&c, &ws, 1000);
    }
}

#[test]
fn a_planar_arm_has_a_planar_workspace() {
    let c = chain("planar3r", "base", "tip");
    let ws = Workspace::estimate(&c, &WorkspaceOptions::default()).unwrap();
    let nrm = ws.normal.expect("planar");
    assert!((nrm.z.abs() - 1.0).abs() < 1e-9);
    assert!(ws.center.z.abs() < 1e-12);
    // Inside the reach 0.5 + 0.4 + 0.3 = 1.2 m.
    assert!(ws.center.norm() + ws.radius <= 1.2);
    assert!(ws.max_reach <= 1.2 + 1e-12 && ws.max_reach > 1.19);
    assert!(ws.radius > 0.3, "{}", ws.radius);
    inner_points_are_reachable(&c, &ws, 2000);
    // Off the plane is outside.
    assert!(!ws.contains(&(ws.center + Vector3::new(0.0, 0.0, 1e-6))));
}

#[test]
fn bad_options_are_typed_errors() {
    let c = chain("planar3r", "base", "tip");
    let zero = WorkspaceOptions {
        samples: 0,
        ..WorkspaceOptions::default()
    };
    assert_eq!(
        Workspace::estimate(&c, &zero).unwrap_err().kind(),
        "invalid_value"
    );
    let coarse = WorkspaceOptions {
        resolution: 1,
        ..WorkspaceOptions::default()
    };
    assert_eq!(
        Workspace::estimate(&c, &coarse).unwrap_err().kind(),
        "invalid_value"
    );
}
