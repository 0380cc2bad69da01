#![warn(missing_docs)]
#![allow(clippy::excessive_precision)] // rounding-correct constants, written out in full
#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x <= tol)` is deliberate: it rejects NaN
//! `tangent`: exact minimum-time trajectories for a point mass (a robot's end
//! effector) under a Euclidean acceleration bound `||a|| <= rbar`.
//!
//! The method is Feng & Krogh, "Acceleration-Constrained Time-Optimal Control
//! in n Dimensions" (IEEE TAC): the motion stays in the plane of the initial
//! position and velocity ([`plane`]), where the optimal control follows the
//! bilinear tangent law; its constants solve two equations in two unknowns,
//! which [`solver`] solves by Newton from a tabulated start. The result is a
//! [`Solution`] with a closed-form trajectory, and [`verify`] checks it.
//!
//! [`robot`] is the manipulator side: URDF models, kinematics, inverse
//! kinematics, the tip's workspace, Cartesian plans turned into joint
//! trajectories with limit checks, and the largest `rbar` within the joint
//! limits. [`timing`] re-times a plan's path within the joint limits
//! (reachability analysis, the tip bound as a cone).
//!
//! ```
//! use nalgebra::Vector3;
//! tangent::warm_up(); // optional: page the compiled-in start tables in before the first solve
//! let w0 = Vector3::new(0.4, -0.2, 0.1); // position relative to the goal (m)
//! let z0 = Vector3::new(0.0, 0.5, 0.0); // velocity (m/s)
//! let sol = tangent::solve(&w0, &z0, 2.0).unwrap(); // |a| <= 2 m/s^2
//! // The closed-form trajectory, integrated back from rest at the goal,
//! // starts at the data.
//! let start = sol.state(0.0);
//! assert!((start.position - w0).norm() < 1e-12 && (start.velocity - z0).norm() < 1e-12);
//! // Independent of the solver: the law integrated forward reaches the goal,
//! // T is within its bounds, and the control turns by less than 180 degrees.
//! assert!(tangent::verify::verify(&sol).check().is_ok());
//! ```

pub mod bench;
#[cfg(feature = "cli")]
pub mod cli;
pub mod collision;
pub mod constrained;
pub mod dynamic;
pub mod error;
#[cfg(feature = "ffi")]
pub mod ffi;
pub mod format;
pub mod plane;
pub mod planner;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "python")]
pub mod python;
pub mod rng;
pub mod robot;
pub(crate) mod scale;
pub mod servo;
pub mod solver;
pub mod timing;
pub mod tolerances;
pub mod verify;
pub mod view;

pub use dynamic::{solve_slice, AnySolution};
pub use error::{CollisionError, InputError, RobotError, SolveError};
pub use solver::{
    solve, solve_batch, solve_batch_into, warm_up, Case, Solution, State, TangentLaw,
};

/// Largest dimension accepted by the slice entry point [`solve_slice`].
pub const MAX_DYNAMIC_DIM: usize = 3;
