//! The collision layer against independent computations: closed-form
//! distances (the cylinder convention), the URDF's own transforms (link
//! poses), a thin plate crossed between two samples (the gap), and a
//! brute-force dense check of random paths and scenes.

mod robots_common;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use robots_common::{random_q, robot};
use std::path::Path;
use tangent::collision::{
    check_path, configuration_clearance, CollisionModel, MeshMode, ModelOptions, Obstacle,
    ObstacleShape, PathCheckOptions, Scene,
};
use tangent::rng::SplitMix64;
use tangent::robot::motion::{follow, JointTrajectory, Orientation};
use tangent::robot::{Chain, Robot, Shape};
use tangent::tolerances::CONTACT_DISTANCE;

/// A probe: a ball of `radius` moved anywhere by three prismatic joints
/// (x, y, z), so `q` is the ball's centre.
fn probe(link_geometry: &str) -> Robot {
    let joint = |name: &str, parent: &str, child: &str, axis: &str| {
        format!(
            r#"<joint name="{name}" type="prismatic"><parent link="{parent}"/><child link="{child}"/>
               <axis xyz="{axis}"/><limit lower="-10" upper="10" velocity="100" effort="1"/></joint>"#
        )
    };
    let text = format!(
        r#"<robot name="probe"><link name="base"/><link name="sx"/><link name="sy"/>
           <link name="ball"><collision>{link_geometry}</collision></link>
           {}{}{}</robot>"#,
        joint("x", "base", "sx", "1 0 0"),
        joint("y", "sx", "sy", "0 1 0"),
        joint("z", "sy", "ball", "0 0 1"),
    );
    Robot::from_urdf_str(&text, Path::new("."), &Default::default()).unwrap()
}

fn obstacle(name: &str, shape: Shape, pose: Isometry3<f64>) -> Obstacle {
    Obstacle {
        name: name.into(),
        shape: ObstacleShape::Solid(shape),
        pose,
    }
}

/// Distance from point `p` to the solid cylinder of radius `r` and full
/// length `l` along z about the origin.
fn point_to_z_cylinder(p: Vector3<f64>, r: f64, l: f64) -> f64 {
    let radial = (p.x * p.x + p.y * p.y).sqrt() - r;
    let axial = p.z.abs() - l / 2.0;
    if radial <= 0.0 && axial <= 0.0 {
        return 0.0;
    }
    (radial.max(0.0).powi(2) + axial.max(0.0).powi(2)).sqrt()
}

fn clearance_at(robot: &Robot, chain: &Chain, scene: &Scene, q: &[f64]) -> f64 {
    let model = CollisionModel::new(robot, chain, &ModelOptions::default()).unwrap();
    let mut k = chain.kinematics();
    chain.kinematics_into(q, &mut k);
    configuration_clearance(&model, scene, &k, false).unwrap().0
}

#[test]
fn a_scene_cylinder_lies_along_z_with_its_full_length() {
    let robot = probe(r#"<geometry><sphere radius="0.01"/></geometry>"#);
    let chain = robot.chain("base", "ball").unwrap();
    // Turned and moved: its axis is the local z mapped by the pose.
    let pose = Isometry3::from_parts(
        Translation3::new(0.2, -0.1, 0.3),
        UnitQuaternion::from_euler_angles(0.4, -0.3, 0.2),
    );
    let cyl = obstacle(
        "post",
        Shape::Cylinder {
            radius: 0.05,
            length: 0.6,
        },
        pose,
    );
    let scene = Scene::new(vec![cyl], MeshMode::ConvexHull).unwrap();
    let mut rng = SplitMix64::new(7);
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        let local = Vector3::new(
            rng.uniform(-0.3, 0.3),
            rng.uniform(-0.3, 0.3),
            rng.uniform(-0.6, 0.6),
        );
        let exact = point_to_z_cylinder(local, 0.05, 0.6);
        if exact < 0.02 {
            continue; // inside or touching: distance is 0, not comparable
        }
        let world = pose.transform_point(&local.into()).coords;
        let d = clearance_at(&robot, &chain, &scene, world.as_slice());
        worst = worst.max((d - (exact - 0.01)).abs());
    }
    println!("scene cylinder: largest distance error {worst:e} m");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn a_link_cylinder_lies_along_z_with_its_full_length() {
    // The cylinder rides on the probe, turned by the collision origin; the
    // obstacle is a small ball.
    let robot = probe(
        r#"<origin xyz="0.01 0.02 0.03" rpy="0.5 0.2 -0.4"/><geometry><cylinder radius="0.04" length="0.5"/></geometry>"#,
    );
    let chain = robot.chain("base", "ball").unwrap();
    let element = Isometry3::from_parts(
        Translation3::new(0.01, 0.02, 0.03),
        UnitQuaternion::from_euler_angles(0.5, 0.2, -0.4),
    );
    let mut rng = SplitMix64::new(8);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        let q = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ];
        let ball = Vector3::new(
            rng.uniform(-1.5, 1.5),
            rng.uniform(-1.5, 1.5),
            rng.uniform(-1.5, 1.5),
        );
        let link = Isometry3::translation(q[0], q[1], q[2]) * element;
        let local = link.inverse_transform_point(&ball.into()).coords;
        let exact = point_to_z_cylinder(local, 0.04, 0.5) - 0.005;
        if exact < 0.01 {
            continue;
        }
        let scene = Scene::new(
            vec![obstacle(
                "ball",
                Shape::Sphere { radius: 0.005 },
                Isometry3::translation(ball.x, ball.y, ball.z),
            )],
            MeshMode::ConvexHull,
        )
        .unwrap();
        worst = worst.max((clearance_at(&robot, &chain, &scene, &q) - exact).abs());
    }
    println!("link cylinder: largest distance error {worst:e} m");
    assert!(worst < 1e-9, "{worst}");
}

/// The pose of every link from the URDF alone (urdf-rs, no tangent code):
/// the product of joint origins and motions from the base link.
fn urdf_link_poses(
    path: &str,
    base: &str,
    q_of: &dyn Fn(&str) -> f64,
) -> std::collections::HashMap<String, Isometry3<f64>> {
    let urdf = urdf_rs::read_file(path).unwrap();
    let iso = |p: &urdf_rs::Pose| {
        Isometry3::from_parts(
            Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
            UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
        )
    };
    let mut poses = std::collections::HashMap::new();
    poses.insert(base.to_string(), Isometry3::identity());
    loop {
        let mut changed = false;
        for j in &urdf.joints {
            if poses.contains_key(&j.child.link) {
                continue;
            }
            let Some(parent) = poses.get(&j.parent.link).copied() else {
                continue;
            };
            let axis = nalgebra::Unit::new_normalize(Vector3::from(j.axis.xyz.0));
            let motion = match j.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&axis, q_of(&j.name)),
                    )
                }
                _ => Isometry3::identity(),
            };
            poses.insert(j.child.link.clone(), parent * iso(&j.origin) * motion);
            changed = true;
        }
        if !changed {
            return poses;
        }
    }
}

#[test]
fn link_poses_match_the_urdf_transforms() {
    for (name, base, tip) in [
        ("ur5e", "base_link", "tool0"),
        ("panda", "panda_link0", "panda_hand_tcp"),
        ("iiwa14", "iiwa_link_0", "iiwa_link_ee"),
        ("planar3r", "base", "tip"),
    ] {
        let path = format!("{}/robots/{name}/{name}.urdf", env!("CARGO_MANIFEST_DIR"));
        let robot = robot(name);
        let chain = robot.chain(base, tip).unwrap();
        let model = CollisionModel::new(&robot, &chain, &ModelOptions::default()).unwrap();
        let urdf = urdf_rs::read_file(&path).unwrap();
        let mut rng = SplitMix64::new(11);
        let mut k = chain.kinematics();
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let q = random_q(&chain, &mut rng);
            let names: Vec<String> = chain.joints().iter().map(|j| j.name.clone()).collect();
            let q_of = |j: &str| names.iter().position(|n| n == j).map_or(0.0, |i| q[i]);
            let links = urdf_link_poses(&path, base, &q_of);
            chain.kinematics_into(&q, &mut k);
            for (b, body) in model.bodies().iter().enumerate() {
                if body.frame == 0 {
                    continue;
                }
                let link = urdf.links.iter().find(|l| l.name == body.link).unwrap();
                let got = model.part_isometries(&k, b);
                for (c, pose) in link.collision.iter().zip(&got) {
                    let o = &c.origin;
                    let mut expected = links[&body.link]
                        * Isometry3::from_parts(
                            Translation3::new(o.xyz[0], o.xyz[1], o.xyz[2]),
                            UnitQuaternion::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]),
                        );
                    if matches!(c.geometry, urdf_rs::Geometry::Cylinder { .. }) {
                        // parry's cylinder is along y: the part's y axis is the URDF's z.
                        let y = pose.rotation * Vector3::y();
                        let z = expected.rotation * Vector3::z();
                        worst = worst.max((y - z).norm());
                        expected.rotation = pose.rotation;
                    }
                    worst =
                        worst.max((pose.translation.vector - expected.translation.vector).norm());
                    worst = worst.max(pose.rotation.angle_to(&expected.rotation));
                }
            }
        }
        println!("{name}: largest link-pose difference {worst:e}");
        assert!(worst < 1e-12, "{name}: {worst}");
    }
}

/// A straight move of the probe from `a` to `b` at rbar, sampled at `rate`.
fn probe_move(
    chain: &Chain,
    a: Vector3<f64>,
    b: Vector3<f64>,
    rate: f64,
) -> (tangent::Solution<3>, JointTrajectory) {
    let plan = tangent::solve(&(a - b), &Vector3::zeros(), 4.0).unwrap();
    let traj = follow(chain, &plan, &b, a.as_slice(), Orientation::Free, rate).unwrap();
    (plan, traj)
}

#[test]
fn a_plate_thinner_than_the_travel_between_samples_is_found_at_the_right_time() {
    let robot = probe(r#"<geometry><sphere radius="0.005"/></geometry>"#);
    let chain = robot.chain("base", "ball").unwrap();
    let (a, b) = (Vector3::new(-0.5, 0.0, 0.0), Vector3::new(0.5, 0.0, 0.0));
    let (plan, traj) = probe_move(&chain, a, b, 10.0);
    // The plate at x = 0.09, half-way between the samples at x = 0 and
    // x = 0.18, 1 mm thick: the ball (1 cm across) travels 18 cm between
    // those samples.
    let plate_x = 0.09;
    let plate = obstacle(
        "plate",
        Shape::Box {
            size: Vector3::new(0.001, 0.4, 0.4),
        },
        Isometry3::translation(plate_x, 0.0, 0.0),
    );
    let scene = Scene::new(vec![plate], MeshMode::ConvexHull).unwrap();
    let model = CollisionModel::new(&robot, &chain, &ModelOptions::default()).unwrap();
    let mut k = chain.kinematics();
    let sampled_min = (0..traj.len())
        .map(|i| {
            chain.kinematics_into(traj.q_at(i), &mut k);
            configuration_clearance(&model, &scene, &k, false)
                .unwrap()
                .0
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        sampled_min > 0.02,
        "the samples must miss the plate: {sampled_min}"
    );
    let report = check_path(&model, &scene, &chain, &traj, &PathCheckOptions::default()).unwrap();
    let contact = report.first_contact.expect("the plate is crossed");
    assert_eq!(contact.with.name(), "plate");
    // The exact first touch of the plan: x(t) + 0.005 = plate_x - 0.0005.
    let touch = plate_x - 0.0005 - 0.005;
    let (mut lo, mut hi) = (0.0, plan.t_final());
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if b.x + plan.state(mid).position.x < touch {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let speed = plan.state(lo).velocity.norm();
    println!(
        "plate: samples miss it by {sampled_min:.3} m; contact at t = {} s, exact {lo} s (speed {speed:.2} m/s), {} queries",
        contact.t, report.queries
    );
    // Certified early, and within the contact distance's travel (plus the
    // Hermite interpolant's deviation from the plan, far below a micron).
    assert!(contact.t <= lo + 1e-6, "{} > {lo}", contact.t);
    assert!(
        lo - contact.t < (CONTACT_DISTANCE + 1e-5) / speed,
        "{} vs {lo}",
        contact.t
    );
}

#[test]
fn a_plate_between_ur5e_samples_is_found_between_them() {
    let robot = robot("ur5e");
    let chain = robot.chain("base_link", "tool0").unwrap();
    let model = CollisionModel::new(&robot, &chain, &ModelOptions::default()).unwrap();
    let q0 = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
    let start = chain.fk(&q0).unwrap().translation.vector;
    let goal = start + Vector3::new(-0.3, 0.3, 0.0);
    let plan = tangent::solve(&(start - goal), &Vector3::zeros(), 20.0).unwrap();
    let rate = 8.0;
    let traj = follow(&chain, &plan, &goal, &q0, Orientation::Hold, rate).unwrap();
    // A 1 mm plate across the path half-way between the two samples around
    // the middle of the move, normal along the move.
    let i = traj.len() / 2 - 1;
    let t_mid = 0.5 * (traj.times[i] + traj.times[i + 1]);
    let s = plan.state(t_mid);
    let p = goal + s.position;
    let dir = s.velocity.normalize();
    let rotation = UnitQuaternion::rotation_between(&Vector3::x(), &dir).unwrap();
    let plate = obstacle(
        "plate",
        Shape::Box {
            size: Vector3::new(0.001, 0.05, 0.05),
        },
        Isometry3::from_parts(Translation3::from(p), rotation),
    );
    let scene = Scene::new(vec![plate], MeshMode::ConvexHull).unwrap();
    let mut k = chain.kinematics();
    for j in 0..traj.len() {
        chain.kinematics_into(traj.q_at(j), &mut k);
        let d = configuration_clearance(&model, &scene, &k, false)
            .unwrap()
            .0;
        assert!(
            d > 0.0,
            "sample {j} touches the plate: the test needs a sampled miss"
        );
    }
    let report = check_path(&model, &scene, &chain, &traj, &PathCheckOptions::default()).unwrap();
    let contact = report.first_contact.expect("the wrist crosses the plate");
    println!(
        "ur5e plate: contact of {} at t = {} s between samples at {} and {} s",
        contact.link,
        contact.t,
        traj.times[i],
        traj.times[i + 1]
    );
    assert!(contact.t > traj.times[i] && contact.t < traj.times[i + 1]);
}

/// The cubic Hermite interpolant of `traj` at time `t`, written out here
/// (independent of the library's).
fn hermite(traj: &JointTrajectory, t: f64, out: &mut [f64]) {
    let i = traj
        .times
        .partition_point(|&x| x <= t)
        .clamp(1, traj.len() - 1)
        - 1;
    let h = traj.times[i + 1] - traj.times[i];
    let s = ((t - traj.times[i]) / h).clamp(0.0, 1.0);
    let (h00, h10, h01, h11) = (
        2.0 * s.powi(3) - 3.0 * s * s + 1.0,
        s.powi(3) - 2.0 * s * s + s,
        -2.0 * s.powi(3) + 3.0 * s * s,
        s.powi(3) - s * s,
    );
    for (j, o) in out.iter_mut().enumerate() {
        *o = h00 * traj.q_at(i)[j]
            + h10 * h * traj.qd_at(i)[j]
            + h01 * traj.q_at(i + 1)[j]
            + h11 * h * traj.qd_at(i + 1)[j];
    }
}

#[test]
fn the_path_check_agrees_with_a_dense_brute_force_check() {
    let robot = robot("ur5e");
    let chain = robot.chain("base_link", "tool0").unwrap();
    let mut model = CollisionModel::new(&robot, &chain, &ModelOptions::default()).unwrap();
    let srdf = tangent::collision::Srdf::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/robots/ur5e/ur5e.srdf"
    ))
    .unwrap();
    model.disable_pairs(&srdf.pairs()).unwrap();
    let mut rng = SplitMix64::new(2024);
    let (mut contacts, mut clear, mut cases) = (0, 0, 0);
    let padding = 0.005;
    let options = PathCheckOptions {
        padding,
        ..PathCheckOptions::default()
    };
    let mut k = chain.kinematics();
    let mut q = vec![0.0; 6];
    while cases < 40 {
        let q0 = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-2.2, -1.0),
            rng.uniform(0.8, 2.2),
            rng.uniform(-2.5, -1.0),
            -1.57,
            rng.uniform(-1.0, 1.0),
        ];
        let start = chain.fk(&q0).unwrap().translation.vector;
        let goal = start
            + Vector3::new(
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.2, 0.2),
            );
        let Ok(plan) = tangent::solve(&(start - goal), &Vector3::zeros(), 3.0) else {
            continue;
        };
        let Ok(traj) = follow(&chain, &plan, &goal, &q0, Orientation::Hold, 50.0) else {
            continue;
        };
        // Obstacles scattered around the straight segment.
        let obstacles = (0..4)
            .map(|i| {
                let at = start
                    + (goal - start) * rng.uniform(0.0, 1.0)
                    + Vector3::new(
                        rng.uniform(-0.2, 0.2),
                        rng.uniform(-0.2, 0.2),
                        rng.uniform(-0.2, 0.2),
                    );
                let shape = if i % 2 == 0 {
                    Shape::Sphere {
                        radius: rng.uniform(0.005, 0.03),
                    }
                } else {
                    Shape::Box {
                        size: Vector3::new(
                            rng.uniform(0.002, 0.05),
                            rng.uniform(0.002, 0.05),
                            rng.uniform(0.002, 0.05),
                        ),
                    }
                };
                let rot = UnitQuaternion::from_euler_angles(
                    rng.uniform(-3.0, 3.0),
                    rng.uniform(-1.5, 1.5),
                    rng.uniform(-3.0, 3.0),
                );
                obstacle(
                    &format!("o{i}"),
                    shape,
                    Isometry3::from_parts(Translation3::from(at), rot),
                )
            })
            .collect();
        let scene = Scene::new(obstacles, MeshMode::ConvexHull).unwrap();
        cases += 1;
        let report = check_path(&model, &scene, &chain, &traj, &options).unwrap();
        // Brute force: 200 instants per sample interval, exact distances.
        let t_end = *traj.times.last().unwrap();
        let steps = 200 * (traj.len() - 1);
        let dt = t_end / steps as f64;
        let mut brute_first = None;
        let mut brute_min = f64::INFINITY;
        for s in 0..=steps {
            let t = s as f64 * dt;
            hermite(&traj, t, &mut q);
            chain.kinematics_into(&q, &mut k);
            let d = configuration_clearance(&model, &scene, &k, true).unwrap().0;
            brute_min = brute_min.min(d);
            if d <= padding && brute_first.is_none() {
                brute_first = Some(t);
                break;
            }
        }
        match (brute_first, &report.first_contact) {
            (Some(tb), Some(c)) => {
                contacts += 1;
                // Never later than the first contact brute force sees.
                assert!(c.t <= tb + 1e-9, "case {cases}: {} > {tb}", c.t);
                // And a real contact: the clearance there is within the contract.
                hermite(&traj, c.t, &mut q);
                chain.kinematics_into(&q, &mut k);
                let d = configuration_clearance(&model, &scene, &k, true).unwrap().0;
                assert!(
                    d <= padding + CONTACT_DISTANCE + 1e-9,
                    "case {cases}: clearance {d} at the reported contact"
                );
            }
            (None, Some(c)) => {
                // A contact between brute force's instants, or a pass closer
                // than the contact distance: the clearance must be tiny there.
                hermite(&traj, c.t, &mut q);
                chain.kinematics_into(&q, &mut k);
                let d = configuration_clearance(&model, &scene, &k, true).unwrap().0;
                assert!(
                    d <= padding + CONTACT_DISTANCE + 1e-9,
                    "case {cases}: false contact, clearance {d}"
                );
                contacts += 1;
            }
            (Some(tb), None) => {
                panic!("case {cases}: brute force finds a contact at {tb} s that the check missed")
            }
            (None, None) => {
                clear += 1;
                let c = report.clearance.as_ref().unwrap();
                assert!(
                    brute_min >= c.lower_bound - 1e-12,
                    "case {cases}: {brute_min} below the bound {}",
                    c.lower_bound
                );
                assert!(
                    brute_min <= c.min + 1e-3,
                    "case {cases}: brute {brute_min} > reported {}",
                    c.min
                );
            }
        }
    }
    println!("brute force: {contacts} paths in contact, {clear} clear, all agree");
    assert!(
        contacts >= 5 && clear >= 5,
        "{contacts} contacts, {clear} clear: the cases must cover both"
    );
}
