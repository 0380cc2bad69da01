//! Public URDF files from ROS description packages (`tests/data/urdf/`,
//! unmodified, with their licences; meshes not shipped): each loads with
//! `MissingMeshes::Skip`, its forward kinematics agree with an independent
//! composition of the file's transforms, IK round trips, and a short move
//! is followed to the goal.

mod robots_common;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use robots_common::random_q;
use std::path::PathBuf;
use tangent::rng::SplitMix64;
use tangent::robot::ik::{self, IkOptions, IkStatus, Target};
use tangent::robot::motion::{follow, Orientation};
use tangent::robot::{Chain, LoadOptions, LoadWarning, MissingMeshes, Robot};

/// (file under `tests/data/urdf/`, base link, tip link, degrees of freedom)
const CORPUS: &[(&str, &str, &str, usize)] = &[
    ("example-robot-data/ur5_robot.urdf", "base_link", "tool0", 6),
    (
        "example-robot-data/ur10_robot.urdf",
        "base_link",
        "tool0",
        6,
    ),
    (
        "example-robot-data/panda.urdf",
        "panda_link0",
        "panda_hand_tcp",
        7,
    ),
    (
        "example-robot-data/kinova.urdf",
        "base",
        "j2s6s200_end_effector",
        6,
    ),
    ("example-robot-data/baxter.urdf", "base", "left_gripper", 7),
    ("example-robot-data/z1.urdf", "world", "gripperMover", 7),
    (
        "bullet3/kuka_iiwa_model.urdf",
        "lbr_iiwa_link_0",
        "lbr_iiwa_link_7",
        7,
    ),
    (
        "bullet3/franka_panda.urdf",
        "panda_link0",
        "panda_grasptarget",
        7,
    ),
    (
        "ros_kortex/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf",
        "base_link",
        "end_effector_link",
        7,
    ),
    ("ros_kortex/GEN3-LITE.urdf", "BASE", "DUMMY", 6),
];

fn path(file: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/urdf")).join(file)
}

fn load(file: &str) -> Robot {
    let options = LoadOptions {
        missing_meshes: MissingMeshes::Skip,
        ..LoadOptions::default()
    };
    Robot::from_file_with(path(file), &options).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// `Rz(yaw) Ry(pitch) Rx(roll)`, written out (URDF's fixed-axis rpy).
fn rpy(r: f64, p: f64, y: f64) -> Matrix3<f64> {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

/// The tip's pose from urdf-rs's reading of the file, composed joint by
/// joint from the tip up to the base (none of tangent's chain code): each
/// joint is `origin * motion(axis, q)`.
fn independent_fk(urdf: &urdf_rs::Robot, base: &str, tip: &str, q: &[f64]) -> Isometry3<f64> {
    let mut path = Vec::new();
    let mut link = tip.to_string();
    while link != base {
        let j = urdf
            .joints
            .iter()
            .find(|j| j.child.link == link)
            .expect("the tip descends from the base");
        path.push(j);
        link = j.parent.link.clone();
    }
    path.reverse();
    let mut pose = Isometry3::identity();
    let mut k = 0;
    for j in path {
        let o = &j.origin;
        let r = rpy(o.rpy[0], o.rpy[1], o.rpy[2]);
        let origin = Isometry3::from_parts(
            Translation3::new(o.xyz[0], o.xyz[1], o.xyz[2]),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
        );
        let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]).normalize();
        let motion = match j.joint_type {
            urdf_rs::JointType::Fixed => Isometry3::identity(),
            urdf_rs::JointType::Prismatic => {
                k += 1;
                Isometry3::translation(0.0, 0.0, 0.0) * Translation3::from(axis * q[k - 1])
            }
            _ => {
                k += 1;
                Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_scaled_axis(axis * q[k - 1]),
                )
            }
        };
        pose = pose * origin * motion;
    }
    assert_eq!(k, q.len());
    pose
}

#[test]
fn every_public_file_loads_with_its_meshes_skipped() {
    for &(file, base, tip, dof) in CORPUS {
        let robot = load(file);
        let chain = robot
            .chain(base, tip)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(chain.dof(), dof, "{file}");
        // The meshes are not shipped: each collision mesh is one skip.
        let text = std::fs::read_to_string(path(file)).unwrap();
        let urdf = urdf_rs::read_from_string(&text).unwrap();
        let meshes = urdf
            .links
            .iter()
            .flat_map(|l| &l.collision)
            .filter(|c| matches!(c.geometry, urdf_rs::Geometry::Mesh { .. }))
            .count();
        let skipped = robot.warnings.iter().find_map(|w| match w {
            LoadWarning::MeshesSkipped { count, .. } => Some(*count),
            _ => None,
        });
        assert_eq!(skipped.unwrap_or(0), meshes, "{file}");
        // Without Skip a missing mesh is one error naming the file.
        if meshes > 0 {
            let e = Robot::from_file(path(file)).unwrap_err();
            assert_eq!(e.kind(), "missing_mesh", "{file}");
            assert_eq!(e.to_string().lines().count(), 1);
        }
    }
}

#[test]
fn forward_kinematics_agree_with_an_independent_composition() {
    let mut rng = SplitMix64::new(7);
    for &(file, base, tip, _) in CORPUS {
        let chain: Chain = load(file).chain(base, tip).unwrap();
        let urdf = urdf_rs::read_file(path(file)).unwrap();
        let mut worst = 0.0f64;
        for _ in 0..1000 {
            let q = random_q(&chain, &mut rng);
            let ours = chain.fk(&q).unwrap();
            let theirs = independent_fk(&urdf, base, tip, &q);
            let dp = (ours.translation.vector - theirs.translation.vector).norm();
            let dr = ours.rotation.angle_to(&theirs.rotation);
            worst = worst.max(dp / chain.length_scale()).max(dr);
        }
        println!("{file}: FK worst relative error {worst:.1e}");
        assert!(worst < 1e-14, "{file}: {worst:e}");
    }
}

#[test]
fn inverse_kinematics_round_trips_on_every_file() {
    let mut rng = SplitMix64::new(11);
    for &(file, base, tip, _) in CORPUS {
        let chain = load(file).chain(base, tip).unwrap();
        let n = 200;
        let mut converged = 0;
        for _ in 0..n {
            let q = random_q(&chain, &mut rng);
            let pose = chain.fk(&q).unwrap();
            let sol = ik::solve(&chain, &Target::Pose(pose), None, &IkOptions::default()).unwrap();
            if sol.status == IkStatus::Converged {
                converged += 1;
                let back = chain.fk(&sol.q).unwrap();
                assert!((back.translation.vector - pose.translation.vector).norm() < 1e-9);
                assert!(chain.within_position_limits(&sol.q), "{file}");
            }
        }
        println!("{file}: IK {converged}/{n} poses");
        assert!(converged >= n * 99 / 100, "{file}: {converged}/{n}");
    }
}

/// Smallest singular value of the Jacobian, its angular rows scaled by the
/// chain's length (m).
fn conditioning(chain: &Chain, q: &[f64]) -> f64 {
    let mut j = chain.jacobian(q).unwrap();
    for r in 3..6 {
        j.row_mut(r).scale_mut(chain.length_scale());
    }
    j.singular_values().min()
}

/// Joints at least a tenth of their range from either end.
fn inside_ranges(chain: &Chain, q: &[f64]) -> bool {
    chain.joints().iter().zip(q).all(|(j, &v)| {
        let (lo, hi) = (j.limits.lower.max(-3.2), j.limits.upper.min(3.2));
        let margin = 0.1 * (hi - lo);
        v >= lo + margin && v <= hi - margin
    })
}

#[test]
fn a_short_move_is_followed_to_the_goal_on_every_file() {
    let mut rng = SplitMix64::new(5);
    for &(file, base, tip, _) in CORPUS {
        let chain = load(file).chain(base, tip).unwrap();
        // A start away from singularities (the Jacobian's smallest singular
        // value at least a tenth of the reach) and from the joint ranges'
        // ends.
        let q0 = (0..10_000)
            .map(|_| random_q(&chain, &mut rng))
            .find(|q| {
                inside_ranges(&chain, q) && conditioning(&chain, q) > 0.1 * chain.length_scale()
            })
            .unwrap_or_else(|| panic!("{file}: no well-conditioned start"));
        let p0 = chain.fk(&q0).unwrap().translation.vector;
        let goal = p0 + Vector3::new(0.01, -0.01, 0.005);
        let plan = tangent::solve(&(p0 - goal), &Vector3::zeros(), 1.0).unwrap();
        let traj = follow(&chain, &plan, &goal, &q0, Orientation::Hold, 1000.0)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        let end = chain.fk(traj.q_at(traj.len() - 1)).unwrap();
        assert!((end.translation.vector - goal).norm() < 1e-9, "{file}");
        let r0 = chain.fk(&q0).unwrap().rotation;
        assert!(end.rotation.angle_to(&r0) < 1e-8, "{file}");
    }
}
