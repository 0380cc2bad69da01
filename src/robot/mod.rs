//! The robot side: a URDF model ([`Robot`]), the serial chain from a base
//! link to the end effector ([`Chain`]: forward kinematics, the geometric
//! Jacobian and its rate), inverse kinematics ([`ik`]), the tip's Cartesian
//! workspace ([`workspace`]), Cartesian plans turned into joint trajectories
//! with limit checks ([`motion`]), and the largest acceleration bound that a
//! move can use within the joint limits ([`rbar`]).
//!
//! The model is read with `urdf-rs` and kept in nalgebra types. Mesh paths
//! (`package://`, `file://`, relative) are resolved here, never by calling
//! ROS; see [`load`].
//!
//! ```
//! use tangent::robot::Robot;
//! let robot = Robot::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/ur5e/ur5e.urdf")).unwrap();
//! let chain = robot.chain("base", "tool0").unwrap();
//! let pose = chain.fk(&[0.0; 6]).unwrap();
//! // UR's published anchor: the flange at q = 0 in the controller's base frame.
//! assert!((pose.translation.vector - nalgebra::Vector3::new(-0.8172, -0.2329, 0.0628)).norm() < 1e-12);
//! ```
//!
//! A move of the tip at the largest `rbar` the joint limits allow, followed
//! in joint space at 1 kHz:
//!
//! ```
//! use nalgebra::Vector3;
//! use tangent::robot::{motion::{follow, Orientation}, rbar::{max_rbar, RbarOptions}, Robot};
//! let robot = Robot::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/ur5e/ur5e.urdf"))?;
//! let chain = robot.chain("base_link", "tool0")?;
//! let q0 = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
//! let start = chain.fk(&q0)?.translation.vector;
//! let goal = start + Vector3::new(-0.25, 0.15, -0.1);
//! let options = RbarOptions { output_rate_hz: Some(1000.0), ..RbarOptions::default() };
//! let found = max_rbar(&chain, &q0, &Vector3::zeros(), &goal, Orientation::Hold, &options)?;
//! let plan = tangent::solve(&(start - goal), &Vector3::zeros(), found.rbar)?;
//! let traj = follow(&chain, &plan, &goal, &q0, Orientation::Hold, 1000.0)?;
//! assert!(traj.check_limits(&chain).ok());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod chain;
pub mod ik;
pub mod load;
pub mod motion;
pub mod rbar;
pub mod ur;
pub mod workspace;

pub use chain::{Chain, ChainJoint, Kinematics};
pub use ik::{IkOptions, IkSolution, IkStatus, Target};
pub use load::{LoadError, LoadOptions, LoadWarning, MissingMeshes};
pub use motion::{JointTrajectory, LimitKind, LimitReport, Orientation, Violation};
pub use workspace::Workspace;

use crate::error::RobotError;
use nalgebra::{Isometry3, Unit, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The type of a URDF joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum JointKind {
    /// Rotation about the axis within `[lower, upper]`.
    Revolute,
    /// Rotation about the axis without position limits.
    Continuous,
    /// Translation along the axis within `[lower, upper]`.
    Prismatic,
    /// No motion.
    Fixed,
    /// A 6-DOF joint (not supported on a chain).
    Floating,
    /// A 3-DOF planar joint (not supported on a chain).
    Planar,
    /// A 3-DOF spherical joint (not supported on a chain).
    Spherical,
}

impl JointKind {
    /// The URDF spelling of the type.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
            JointKind::Floating => "floating",
            JointKind::Planar => "planar",
            JointKind::Spherical => "spherical",
        }
    }
}

/// A joint's limits in SI units (rad or m; per second, per second squared).
/// A limit that the URDF does not give is infinite (`lower = -inf`,
/// `upper = +inf` for continuous joints).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lowest position.
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
    /// Largest speed `|dq/dt|`.
    pub velocity: f64,
    /// Largest `|d^2q/dt^2|` (URDF 1.2 `acceleration`; infinite when not given).
    pub acceleration: f64,
    /// Largest `|d^3q/dt^3|` (URDF 1.2 `jerk`; infinite when not given).
    pub jerk: f64,
    /// Largest effort (N m or N; 0 when the URDF leaves it out).
    pub effort: f64,
}

/// One joint of the model.
#[derive(Debug, Clone)]
pub struct Joint {
    /// Its name.
    pub name: String,
    /// Its type.
    pub kind: JointKind,
    /// Index of the parent link in [`Robot::links`].
    pub parent: usize,
    /// Index of the child link in [`Robot::links`].
    pub child: usize,
    /// Pose of the joint frame in the parent link's frame.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Limits (meaningful for revolute, continuous and prismatic joints).
    pub limits: Limits,
    /// Name of the joint this one mimics, if any.
    pub mimic: Option<String>,
}

/// A collision shape, in URDF conventions (cylinders and capsules along the
/// local z axis with their full length; boxes by full size).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Shape {
    /// A box with full edge lengths.
    Box {
        /// Edge lengths along x, y, z.
        size: Vector3<f64>,
    },
    /// A cylinder along z.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Full length.
        length: f64,
    },
    /// A capsule along z (urdf-rs extension).
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the cylindrical part.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A mesh file, resolved to a path that exists.
    Mesh {
        /// The resolved file.
        path: PathBuf,
        /// Scale per axis.
        scale: Vector3<f64>,
    },
}

/// A collision element of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// Pose of the shape in the link frame.
    pub origin: Isometry3<f64>,
    /// The shape.
    pub shape: Shape,
}

/// One link of the model.
#[derive(Debug, Clone)]
pub struct Link {
    /// Its name.
    pub name: String,
    /// Its collision geometry.
    pub collisions: Vec<Collision>,
}

/// A robot model: a tree of links joined by joints, read from URDF and
/// checked (one root, no cycles, valid limits, meshes that exist).
#[derive(Debug, Clone)]
pub struct Robot {
    /// The URDF's robot name.
    pub name: String,
    /// The links.
    pub links: Vec<Link>,
    /// The joints.
    pub joints: Vec<Joint>,
    /// Index of the root link.
    pub root: usize,
    /// For each link, the index of its parent joint (`None` for the root).
    pub parent_joint: Vec<Option<usize>>,
    /// The file the model was read from, if any.
    pub source: Option<PathBuf>,
    link_index: HashMap<String, usize>,
    /// What loaded but deserves a look (e.g. limits written as 0 for "not
    /// given"); the command line prints these on stderr.
    pub warnings: Vec<load::LoadWarning>,
}

impl Robot {
    /// Reads and checks a URDF file, resolving mesh paths next to it.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Robot, LoadError> {
        load::from_file(path.as_ref(), &LoadOptions::default())
    }

    /// Reads and checks a URDF file with explicit options (package roots).
    pub fn from_file_with(
        path: impl AsRef<Path>,
        options: &LoadOptions,
    ) -> Result<Robot, LoadError> {
        load::from_file(path.as_ref(), options)
    }

    /// Parses and checks URDF text; relative mesh paths are resolved against
    /// `base_dir`.
    pub fn from_urdf_str(
        text: &str,
        base_dir: &Path,
        options: &LoadOptions,
    ) -> Result<Robot, LoadError> {
        load::from_str(text, base_dir, None, options)
    }

    /// Index of the link called `name`.
    pub fn link(&self, name: &str) -> Option<usize> {
        self.link_index.get(name).copied()
    }

    /// The serial chain from link `base` to link `tip`.
    pub fn chain(&self, base: &str, tip: &str) -> Result<Chain, RobotError> {
        Chain::new(self, base, tip)
    }

    /// The default end effector: the deepest leaf link, if only one leaf is
    /// that deep.
    pub fn default_tip(&self) -> Result<&str, RobotError> {
        let depth = |mut l: usize| {
            let mut d = 0usize;
            while let Some(j) = self.parent_joint[l] {
                l = self.joints[j].parent;
                d += 1;
            }
            d
        };
        let has_child: Vec<bool> = {
            let mut v = vec![false; self.links.len()];
            for j in &self.joints {
                v[j.parent] = true;
            }
            v
        };
        let leaves: Vec<(usize, usize)> = (0..self.links.len())
            .filter(|&l| !has_child[l])
            .map(|l| (l, depth(l)))
            .collect();
        let deepest = leaves.iter().map(|&(_, d)| d).max().unwrap_or(0);
        let best: Vec<usize> = leaves
            .iter()
            .filter(|&&(_, d)| d == deepest)
            .map(|&(l, _)| l)
            .collect();
        match best.as_slice() {
            [l] => Ok(&self.links[*l].name),
            _ => Err(RobotError::AmbiguousTip {
                leaves: best.iter().map(|&l| self.links[l].name.clone()).collect(),
            }),
        }
    }

    /// Name of the root link.
    pub fn root_name(&self) -> &str {
        &self.links[self.root].name
    }
}
