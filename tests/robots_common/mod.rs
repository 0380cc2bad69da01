//! Shared helpers of the robot tests and benchmarks: the bundled models and
//! random configurations within their limits.
#![allow(dead_code)]

use std::f64::consts::PI;
use tangent::rng::SplitMix64;
use tangent::robot::{Chain, Robot};

/// The bundled model `robots/NAME/NAME.urdf`.
pub fn robot(name: &str) -> Robot {
    Robot::from_file(format!(
        "{}/robots/{name}/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The chain from `base` to `tip` of a bundled model.
pub fn chain(name: &str, base: &str, tip: &str) -> Chain {
    robot(name).chain(base, tip).unwrap()
}

/// A configuration uniform within the limits (cut to one turn).
pub fn random_q(chain: &Chain, rng: &mut SplitMix64) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| rng.uniform(j.limits.lower.max(-PI), j.limits.upper.min(PI)))
        .collect()
}

/// The benchmark move: the UR5e from `UR5E_Q0` by (-0.25, 0.15, -0.1) m at
/// the bound that makes it last 5 s, at 1 kHz, orientation held.
pub fn ur5e_five_second_move() -> (
    Chain,
    tangent::Solution<3>,
    nalgebra::Vector3<f64>,
    tangent::robot::JointTrajectory,
) {
    use nalgebra::Vector3;
    let chain = chain("ur5e", "base_link", "tool0");
    let start = chain.fk(&UR5E_Q0).unwrap().translation.vector;
    let goal = start + Vector3::new(-0.25, 0.15, -0.1);
    // Rest to rest, T = 2 sqrt(d / rbar): rbar = 4 d / T^2.
    let rbar = 4.0 * (goal - start).norm() / 25.0;
    let plan = tangent::solve(&(start - goal), &Vector3::zeros(), rbar).unwrap();
    let traj = tangent::robot::motion::follow(
        &chain,
        &plan,
        &goal,
        &UR5E_Q0,
        tangent::robot::Orientation::Hold,
        1000.0,
    )
    .unwrap();
    (chain, plan, goal, traj)
}

/// The README's UR5e start configuration.
pub const UR5E_Q0: [f64; 6] = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];

/// `n` obstacles (spheres, boxes, cylinders in turn, 2-8 cm) scattered in
/// the UR5e's reach, each at least 3 cm from every link at every 20th sample
/// of `traj`, so the path is clear but passes near many of them.
pub fn scattered_scene(
    robot: &Robot,
    chain: &Chain,
    traj: &tangent::robot::JointTrajectory,
    n: usize,
    seed: u64,
) -> tangent::collision::Scene {
    use nalgebra::{Isometry3, Vector3};
    use tangent::collision::{
        configuration_clearance, CollisionModel, MeshMode, Obstacle, ObstacleShape, Scene,
    };
    use tangent::robot::Shape;
    let model = CollisionModel::new(robot, chain, &Default::default()).unwrap();
    let mut rng = SplitMix64::new(seed);
    let mut k = chain.kinematics();
    let mut obstacles: Vec<Obstacle> = Vec::new();
    while obstacles.len() < n {
        let i = obstacles.len();
        let size = rng.uniform(0.02, 0.08);
        let shape = match i % 3 {
            0 => Shape::Sphere { radius: size / 2.0 },
            1 => Shape::Box {
                size: Vector3::new(size, size * 0.7, size * 1.3),
            },
            _ => Shape::Cylinder {
                radius: size / 2.0,
                length: size * 2.0,
            },
        };
        let at = Vector3::new(
            rng.uniform(-0.8, 0.8),
            rng.uniform(-0.8, 0.8),
            rng.uniform(0.0, 0.9),
        );
        let candidate = Obstacle {
            name: format!("o{i}"),
            shape: ObstacleShape::Solid(shape),
            pose: Isometry3::new(
                at,
                Vector3::new(
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                ),
            ),
        };
        let one = Scene::new(vec![candidate.clone()], MeshMode::ConvexHull).unwrap();
        let clear = (0..traj.len()).step_by(20).all(|s| {
            chain.kinematics_into(traj.q_at(s), &mut k);
            configuration_clearance(&model, &one, &k, false).is_none_or(|c| c.0 > 0.03)
        });
        if clear {
            obstacles.push(candidate);
        }
    }
    Scene::new(obstacles, MeshMode::ConvexHull).unwrap()
}

/// The bundled plan file `examples/scenes/NAME`, its planner and its plan.
pub fn bundled_plan(
    name: &str,
) -> (
    tangent::format::plan::PlanFile,
    tangent::planner::Planner,
    tangent::planner::PlanResult,
) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/scenes")
        .join(name);
    let plan = tangent::format::plan::PlanFile::read(&path).unwrap();
    let planner = plan.planner().unwrap();
    let result = planner.plan(&plan.request).unwrap();
    (plan, planner, result)
}
