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

/// The README's figures: inner ball radius (m, to 5 mm) and the share of
/// sampled tip positions it covers (percent, to half a point).
fn assert_figures(c: &Chain, ws: &Workspace, radius: f64, coverage_percent: f64) {
    assert!(
        (ws.radius - radius).abs() <= 0.005,
        "{}: radius {} m, the README says {radius}",
        c.tip(),
        ws.radius
    );
    assert!(
        (100.0 * ws.coverage - coverage_percent).abs() <= 0.5,
        "{}: coverage {}%, the README says {coverage_percent}%",
        c.tip(),
        100.0 * ws.coverage
    );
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
    assert_figures(&c, &ws, 0.43, 13.8);
    inner_points_are_reachable(&c, &ws, 10_000);
    // Far points are neither in the ball nor sampled.
    let far = ws.center + Vector3::new(3.0, 0.0, 0.0);
    assert!(!ws.contains(&far) && !ws.sampled(&far));
}

/// The iiwa's J4 stops at 120 degrees, so its flange never comes within
/// 0.284 m of the shoulder: the ball is kept out of that inner shell.
#[test]
fn panda_and_iiwa_inner_balls_are_reachable() {
    for (c, radius, coverage) in [
        (chain("panda", "panda_link0", "panda_hand_tcp"), 0.71, 65.7),
        (chain("iiwa14", "iiwa_link_0", "iiwa_link_ee"), 0.27, 4.7),
    ] {
        let ws = Workspace::estimate(&c, &WorkspaceOptions::default()).unwrap();
        assert_figures(&c, &ws, radius, coverage);
        // The shell's inner radius: no sample comes nearer the shoulder,
        // and the ball keeps out of it.
        let v = ws.voids.expect("a revolute first joint");
        let mut rng = SplitMix64::new(8);
        let nearest = (0..100_000)
            .map(|_| {
                let q = robots_common::random_q(&c, &mut rng);
                (c.fk(&q).unwrap().translation.vector - v.shell_center).norm()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            v.inner_radius <= nearest + 1e-12,
            "{} {nearest}",
            v.inner_radius
        );
        if v.inner_radius > 1e-6 {
            assert!((ws.center - v.shell_center).norm() - ws.radius >= v.inner_radius);
        }
        inner_points_are_reachable(&c, &ws, 10_000);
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
    assert_figures(&c, &ws, 1.13, 92.8);
    inner_points_are_reachable(&c, &ws, 10_000);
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

/// The README's UR void: the flange never comes within d4 - d6 = 3.4 cm of
/// the base axis (the wrist offsets d4 and d6 of UR's DH table, in the
/// controller frame `base`), in 10^5 random configurations and by IK aimed
/// at the axis; and the inner ball stays clear of it.
#[test]
fn the_ur5e_flange_never_reaches_the_base_axis() {
    let c = chain("ur5e", "base", "tool0");
    let (d4, d6) = (0.1333, 0.0996);
    let mut rng = SplitMix64::new(5);
    let mut closest = f64::INFINITY;
    for _ in 0..100_000 {
        let q = robots_common::random_q(&c, &mut rng);
        let p = c.fk(&q).unwrap().translation.vector;
        closest = closest.min(p.x.hypot(p.y));
    }
    println!("closest approach to the base axis: {closest:.4} m");
    assert!(closest >= d4 - d6 - 1e-12, "{closest}");
    // Sampling comes close to the bound (it is attained).
    assert!(closest < d4 - d6 + 0.01, "{closest}");
    for z in [0.2, 0.4, 0.6] {
        let target = Target::Position(Vector3::new(0.0, 0.0, z));
        let sol = ik::solve(&c, &target, None, &IkOptions::default()).unwrap();
        assert_eq!(sol.status, IkStatus::NotConverged, "z = {z}");
        assert!(
            sol.position_error >= d4 - d6 - 1e-9,
            "{}",
            sol.position_error
        );
    }
    let ws = Workspace::estimate(
        &chain("ur5e", "base_link", "tool0"),
        &WorkspaceOptions::default(),
    )
    .unwrap();
    // base_link and base share the z axis; the ball must not reach within
    // the void's radius of it.
    let axis_distance = ws.center.x.hypot(ws.center.y);
    assert!(
        axis_distance - ws.radius >= d4 - d6 - 1e-9,
        "{axis_distance} {}",
        ws.radius
    );
}

/// The classic UR5 (example-robot-data's `ur5_robot.urdf`; DH d1 0.089159,
/// a2 -0.425, a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823): the void
/// round the base axis has radius d4 - d6 = 26.85 mm, found by optimisation
/// to 1e-9 and never beaten by 10^5 random configurations; the ball keeps
/// clear of it at every sample count (with 4 * 10^6 samples it used to be
/// centred on the axis), its radius moves by less than a grid cell from
/// 10^6 to 4 * 10^6 samples, and 10^4 points in it are all reached.
#[test]
fn the_classic_ur5s_void_is_found_and_kept_out_of_the_ball() {
    use tangent::robot::{LoadOptions, MissingMeshes, Robot};
    let robot = Robot::from_file_with(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/urdf/example-robot-data/ur5_robot.urdf"
        ),
        &LoadOptions {
            missing_meshes: MissingMeshes::Skip,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    let c = robot.chain("base_link", "tool0").unwrap();
    let void_radius = 0.10915 - 0.0823;
    let mut rng = SplitMix64::new(3);
    let sampled = (0..100_000)
        .map(|_| {
            let p = c
                .fk(&robots_common::random_q(&c, &mut rng))
                .unwrap()
                .translation
                .vector;
            p.x.hypot(p.y)
        })
        .fold(f64::INFINITY, f64::min);
    let mut radii = Vec::new();
    for samples in [1_000_000, 4_000_000] {
        let options = WorkspaceOptions {
            samples,
            ..WorkspaceOptions::default()
        };
        let ws = Workspace::estimate(&c, &options).unwrap();
        let v = ws.voids.expect("a revolute first joint");
        assert!((v.axis_direction.z.abs() - 1.0).abs() < 1e-12);
        assert!(
            (v.axis_radius - void_radius).abs() < 1e-9,
            "{samples}: {}",
            v.axis_radius
        );
        assert!(v.axis_radius <= sampled + 1e-12, "{sampled}");
        assert!(v.inner_radius <= v.axis_radius + 1e-12);
        let axis_distance = ws.center.x.hypot(ws.center.y);
        assert!(
            axis_distance - ws.radius >= void_radius,
            "{samples}: the ball reaches {} m from the axis",
            axis_distance - ws.radius
        );
        assert!(ws.certified_points > 0);
        assert_eq!(ws.certification.probes, 28);
        assert_eq!(ws.certification.near_surface, options.certify_points);
        assert_eq!(ws.certification.uniform, options.certify_points);
        radii.push((ws.radius, ws.cell));
        if samples == 1_000_000 {
            inner_points_are_reachable(&c, &ws, 10_000);
        }
    }
    // The grid is finer with more samples: the radius moves by less than
    // the coarser grid's cell.
    let (r1, cell) = radii[0];
    let (r4, _) = radii[1];
    assert!((r1 - r4).abs() <= cell, "{r1} vs {r4} (cell {cell})");
}
