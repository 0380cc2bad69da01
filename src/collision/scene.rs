//! The robot's surroundings: named obstacles in the chain's base frame,
//! prepared once as parry shapes in a bounding-volume hierarchy.
//!
//! Shapes follow URDF conventions (see [`super::shape`]); a half-space is
//! the set `normal . x <= offset` in the base frame (its `pose` is unused).
//! Bounded obstacles go into parry's [`Bvh`]; a body's distance to the scene
//! is a best-first search over it (AABB distances prune, exact distances
//! decide), and half-spaces, which have no bounding box, are measured
//! directly.

use super::adapter;
use super::error::CollisionError;
use super::model::{shape_depth, shape_distance, Part};
use super::shape::{to_parry, MeshMode, Triangles};
use crate::robot::Shape;
use nalgebra::{Isometry3, Unit, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Pose;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry3d_f64::shape::SharedShape;

/// An obstacle's geometry.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ObstacleShape {
    /// A box, sphere, cylinder, capsule or mesh, in URDF conventions.
    Solid(Shape),
    /// The half-space `normal . x <= offset` (base frame).
    HalfSpace {
        /// Outward unit normal.
        normal: Unit<Vector3<f64>>,
        /// Offset along the normal (m).
        offset: f64,
    },
}

/// A named obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its name, unique in the scene.
    pub name: String,
    /// Its geometry.
    pub shape: ObstacleShape,
    /// Its pose in the chain's base frame.
    pub pose: Isometry3<f64>,
}

/// Obstacles prepared for distance queries.
#[derive(Clone)]
pub struct Scene {
    obstacles: Vec<Obstacle>,
    shapes: Vec<(Pose, SharedShape)>,
    /// Indices of the bounded obstacles, in BVH leaf order.
    bounded: Vec<usize>,
    halfspaces: Vec<usize>,
    bvh: Bvh,
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene")
            .field("obstacles", &self.obstacles)
            .finish()
    }
}

impl Default for Scene {
    fn default() -> Self {
        Scene::empty()
    }
}

impl Scene {
    /// A scene without obstacles.
    pub fn empty() -> Scene {
        Scene {
            obstacles: Vec::new(),
            shapes: Vec::new(),
            bounded: Vec::new(),
            halfspaces: Vec::new(),
            bvh: Bvh::new(),
        }
    }

    /// Checks the obstacles (unique names, finite poses, positive sizes, a
    /// nonzero half-space normal, readable meshes) and prepares them.
    pub fn new(obstacles: Vec<Obstacle>, mesh_mode: MeshMode) -> Result<Scene, CollisionError> {
        let mut shapes = Vec::with_capacity(obstacles.len());
        let mut bounded = Vec::new();
        let mut halfspaces = Vec::new();
        let mut aabbs = Vec::new();
        for (index, o) in obstacles.iter().enumerate() {
            let bad = |field: &'static str, message: String| CollisionError::Obstacle {
                index,
                name: o.name.clone(),
                field,
                message,
            };
            if obstacles[..index].iter().any(|p| p.name == o.name) {
                return Err(bad("name", format!("duplicate name `{}`", o.name)));
            }
            let t = o.pose.translation.vector;
            if !t.iter().all(|v| v.is_finite()) {
                return Err(bad("position", format!("not finite: {:?}", t.as_slice())));
            }
            if !o.pose.rotation.coords.iter().all(|v| v.is_finite()) {
                return Err(bad("orientation", "not finite".into()));
            }
            match &o.shape {
                ObstacleShape::Solid(shape) => {
                    check_solid(shape).map_err(|(field, m)| bad(field, m))?;
                    let (s, turn) =
                        to_parry(shape, mesh_mode).map_err(|e| bad("path", e.to_string()))?;
                    let pose = adapter::pose(&(o.pose * turn));
                    aabbs.push(s.compute_aabb(&pose));
                    bounded.push(index);
                    shapes.push((pose, s));
                }
                ObstacleShape::HalfSpace { normal, offset } => {
                    if !offset.is_finite() {
                        return Err(bad("offset", format!("not finite: {offset}")));
                    }
                    if !normal.iter().all(|v| v.is_finite()) {
                        return Err(bad("normal", "not finite".into()));
                    }
                    let n = adapter::vector(&normal.into_inner());
                    let pose = Pose::from_translation(n * *offset);
                    halfspaces.push(index);
                    shapes.push((pose, SharedShape::halfspace(n)));
                }
            }
        }
        let bvh = Bvh::from_leaves(BvhBuildStrategy::default(), &aabbs);
        Ok(Scene {
            obstacles,
            shapes,
            bounded,
            halfspaces,
            bvh,
        })
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// `true` if the scene has no obstacles.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// The surface of obstacle `i` in the base frame (for drawing); a
    /// half-space is the square of half side `half_side` of its boundary
    /// centred on the point nearest `around`.
    pub fn triangles(&self, i: usize, around: &Vector3<f64>, half_side: f64) -> Triangles {
        let (pose, shape) = &self.shapes[i];
        if let ObstacleShape::HalfSpace { normal, offset } = &self.obstacles[i].shape {
            let n = normal.into_inner();
            let centre = around - n * (n.dot(around) - offset);
            let u = n.cross(&if n.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            });
            let u = u.normalize() * half_side;
            let v = n.cross(&u);
            let vertices = [-u - v, u - v, u + v, -u + v]
                .iter()
                .map(|d| nalgebra::Point3::from(centre + d))
                .collect();
            return Triangles {
                vertices,
                indices: vec![[0, 1, 2], [0, 2, 3]],
            };
        }
        super::triangulate(shape)
            .map(|t| t.transformed(&adapter::isometry(pose)))
            .unwrap_or_default()
    }

    /// Exact distance from `shape` at `pose` to obstacle `i`.
    pub fn distance_to(&self, i: usize, pose: &Pose, shape: &SharedShape) -> f64 {
        let (p, s) = &self.shapes[i];
        shape_distance(pose, shape, p, s)
    }

    /// Penetration depth of `shape` at `pose` into obstacle `i`.
    pub(crate) fn depth_in(&self, i: usize, pose: &Pose, shape: &SharedShape) -> f64 {
        let (p, s) = &self.shapes[i];
        shape_depth(pose, shape, p, s)
    }

    /// The nearest obstacle to a robot body (its `parts` at world `poses`,
    /// whose union has bounding box `aabb`) and its exact distance; `None`
    /// for an empty scene.
    pub fn closest(&self, parts: &[Part], poses: &[Pose], aabb: &Aabb) -> Option<(f64, usize)> {
        let exact = |i: usize| {
            parts
                .iter()
                .zip(poses)
                .map(|(p, pose)| self.distance_to(i, pose, &p.shape))
                .fold(f64::INFINITY, f64::min)
        };
        let mut best: Option<(f64, usize)> = None;
        for &i in &self.halfspaces {
            let d = exact(i);
            if best.is_none_or(|(b, _)| d < b) {
                best = Some((d, i));
            }
        }
        let max_cost = best.map_or(f64::MAX, |(d, _)| d);
        let found = self.bvh.find_best(
            max_cost,
            |node, _| aabb_distance(&node.aabb(), aabb),
            |leaf, _| Some(exact(self.bounded[leaf as usize])),
        );
        if let Some((leaf, d)) = found {
            if best.is_none_or(|(b, _)| d < b) {
                best = Some((d, self.bounded[leaf as usize]));
            }
        }
        best
    }
}

/// Distance between two boxes (0 when they overlap).
pub(crate) fn aabb_distance(a: &Aabb, b: &Aabb) -> f64 {
    let gap = (a.mins - b.maxs)
        .max(b.mins - a.maxs)
        .max(parry3d_f64::math::Vector::ZERO);
    gap.length()
}

/// Checks a solid's sizes: `Err((field, message))`.
fn check_solid(shape: &Shape) -> Result<(), (&'static str, String)> {
    let positive = |field: &'static str, v: f64| {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err((field, format!("must be positive and finite, got {v}")))
        }
    };
    match shape {
        Shape::Box { size } => size.iter().try_for_each(|&v| positive("size", v)),
        Shape::Sphere { radius } => positive("radius", *radius),
        Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
            positive("radius", *radius)?;
            positive("length", *length)
        }
        Shape::Mesh { scale, .. } => scale.iter().try_for_each(|&v| positive("scale", v)),
    }
}
