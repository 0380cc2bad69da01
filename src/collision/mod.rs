//! Collision checking with parry3d-f64: the robot's geometry
//! ([`CollisionModel`], built once from a [`Robot`](crate::robot::Robot) and
//! its [`Chain`](crate::robot::Chain)), the surroundings ([`Scene`]), the
//! self-collision pairs an SRDF disables ([`srdf`]), and a check along a
//! joint trajectory that cannot miss a contact between samples
//! ([`check_path`]).
//!
//! parry speaks glam; every conversion from and to nalgebra is in
//! [`adapter`] and nowhere else.
//!
//! The contract, in absolute metres: a contact is a clearance at or below
//! `padding +` [`CONTACT_DISTANCE`](crate::tolerances::CONTACT_DISTANCE)
//! anywhere on the cubic Hermite interpolant of the trajectory's samples;
//! a path reported clear has none, between samples included.
//!
//! ```
//! use nalgebra::{Isometry3, Vector3};
//! use tangent::collision::{check_path, CollisionModel, ModelOptions, MeshMode, Obstacle, ObstacleShape, PathCheckOptions, Scene};
//! use tangent::robot::{motion::{follow, Orientation}, Robot, Shape};
//! let robot = Robot::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/ur5e/ur5e.urdf"))?;
//! let chain = robot.chain("base_link", "tool0")?;
//! let model = CollisionModel::new(&robot, &chain, &ModelOptions::default())?;
//! let q0 = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
//! let start = chain.fk(&q0)?.translation.vector;
//! let goal = start + Vector3::new(-0.25, 0.15, -0.1);
//! let plan = tangent::solve(&(start - goal), &Vector3::zeros(), 2.0)?;
//! let traj = follow(&chain, &plan, &goal, &q0, Orientation::Hold, 100.0)?;
//! // A ball on the straight segment, half-way: the move must hit it.
//! let ball = Obstacle {
//!     name: "ball".into(),
//!     shape: ObstacleShape::Solid(Shape::Sphere { radius: 0.02 }),
//!     pose: Isometry3::translation(0.5 * (start.x + goal.x), 0.5 * (start.y + goal.y), 0.5 * (start.z + goal.z)),
//! };
//! let scene = Scene::new(vec![ball], MeshMode::ConvexHull)?;
//! let report = check_path(&model, &scene, &chain, &traj, &PathCheckOptions::default())?;
//! assert!(!report.is_clear());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod adapter;
pub mod error;
pub mod model;
pub mod path;
pub mod scene;
pub mod shape;
pub mod srdf;

pub use error::CollisionError;
pub use model::{Body, CollisionModel, ModelOptions, Part};
pub use path::{
    check_path, clearance_profile, configuration_clearance, Clearance, Contact, HermitePath, Other,
    PathCheckOptions, PathReport, PathStatus,
};
pub use scene::{Obstacle, ObstacleShape, Scene};
pub use shape::{mesh, triangulate, MeshMode, Triangles};
pub use srdf::{DisabledPair, Srdf, SrdfOptions};
