//! The robot's collision geometry, built once from a [`Robot`] and a
//! [`Chain`]: every link with collision elements becomes a [`Body`] of parry
//! shapes, rigidly attached to one of the chain's frames.
//!
//! Frames are numbered `0` (the chain's base link, and everything that no
//! chain joint moves) and `i + 1` (the moved frame of chain joint `i`, the
//! URDF child link of that joint). A link off the chain hangs from the chain
//! link it is attached to, with its own joints (a gripper's fingers, say)
//! held at zero clamped into their limits; links above the base hang from
//! frame 0.
//!
//! Self-collision is checked between every pair of bodies that at least two
//! moving joints separate: a pair in the same frame cannot move relative to
//! each other, and a pair one joint apart is "adjacent" (parent and child,
//! fixed joints folded), which MoveIt also never checks. Pairs that an SRDF
//! disables are removed with [`CollisionModel::disable_pairs`].

use super::adapter;
use super::error::CollisionError;
use super::shape::{to_parry, MeshMode};
use crate::robot::{Chain, JointKind, Kinematics, Robot};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::math::Pose;
use parry3d_f64::shape::SharedShape;

/// Options of [`CollisionModel::new`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModelOptions {
    /// How link meshes become shapes.
    pub mesh_mode: MeshMode,
}

/// One collision element of a body.
#[derive(Clone)]
pub struct Part {
    /// Pose of the parry shape in its body's chain frame.
    pub offset: Isometry3<f64>,
    /// The same, as parry's pose.
    pub(crate) offset_pose: Pose,
    /// The shape.
    pub shape: SharedShape,
}

impl std::fmt::Debug for Part {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Part")
            .field("offset", &self.offset)
            .field("shape", &self.shape.shape_type())
            .finish()
    }
}

/// A link's collision geometry, attached to one chain frame.
#[derive(Debug, Clone)]
pub struct Body {
    /// The URDF link.
    pub link: String,
    /// The chain frame it moves with (0: base, `i + 1`: after joint `i`).
    pub frame: usize,
    /// Its collision elements.
    pub parts: Vec<Part>,
    /// Radius about the frame's origin that holds every part (m).
    pub radius: f64,
}

/// The robot's collision geometry and the self-collision pairs to check.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    bodies: Vec<Body>,
    /// Per chain joint: length of its origin's translation (m).
    offsets: Vec<f64>,
    /// Per chain joint: largest `|q|` within its limits when prismatic
    /// (finite: the loader rejects non-finite limits), 0 when revolute.
    prismatic_reach: Vec<f64>,
    prismatic: Vec<bool>,
    pairs: Vec<(usize, usize)>,
    disabled: Vec<(String, String)>,
    links: Vec<String>,
}

/// The motion of a joint held at `q` (identity for fixed and multi-DOF
/// joints, which are held at zero).
fn joint_motion(
    kind: JointKind,
    axis: &nalgebra::Unit<nalgebra::Vector3<f64>>,
    q: f64,
) -> Isometry3<f64> {
    match kind {
        JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(axis, q),
        ),
        JointKind::Prismatic => Isometry3::from_parts(
            Translation3::from(axis.into_inner() * q),
            UnitQuaternion::identity(),
        ),
        _ => Isometry3::identity(),
    }
}

impl CollisionModel {
    /// Builds the geometry of every link of `robot` around `chain`.
    pub fn new(
        robot: &Robot,
        chain: &Chain,
        options: &ModelOptions,
    ) -> Result<CollisionModel, CollisionError> {
        let n_links = robot.links.len();
        // (frame, pose of the link in that frame) per link.
        let mut attach: Vec<Option<(usize, Isometry3<f64>)>> = vec![None; n_links];
        let base = robot.link(chain.base()).ok_or_else(|| {
            CollisionError::Trajectory(format!("chain base `{}` is not in the model", chain.base()))
        })?;
        let tip = robot.link(chain.tip()).ok_or_else(|| {
            CollisionError::Trajectory(format!("chain tip `{}` is not in the model", chain.tip()))
        })?;
        let mut path = Vec::new();
        let mut l = tip;
        while l != base {
            let Some(j) = robot.parent_joint[l] else {
                return Err(CollisionError::Trajectory(format!(
                    "`{}` is not below `{}`",
                    chain.tip(),
                    chain.base()
                )));
            };
            path.push(j);
            l = robot.joints[j].parent;
        }
        path.reverse();
        attach[base] = Some((0, Isometry3::identity()));
        let mut frame = 0;
        let mut offset = Isometry3::identity();
        for &j in &path {
            let joint = &robot.joints[j];
            if joint.kind == JointKind::Fixed {
                offset *= joint.origin;
            } else {
                frame += 1;
                offset = Isometry3::identity();
            }
            attach[joint.child] = Some((frame, offset));
        }
        // Everything else hangs from the link it is connected to.
        let default_q = |j: &crate::robot::Joint| 0.0f64.clamp(j.limits.lower, j.limits.upper);
        loop {
            let mut changed = false;
            for joint in &robot.joints {
                let m = joint.origin * joint_motion(joint.kind, &joint.axis, default_q(joint));
                match (attach[joint.parent], attach[joint.child]) {
                    (Some((f, p)), None) => {
                        attach[joint.child] = Some((f, p * m));
                        changed = true;
                    }
                    (None, Some((f, c))) => {
                        attach[joint.parent] = Some((f, c * m.inverse()));
                        changed = true;
                    }
                    _ => {}
                }
            }
            if !changed {
                break;
            }
        }
        let mut bodies = Vec::new();
        for (li, link) in robot.links.iter().enumerate() {
            if link.collisions.is_empty() {
                continue;
            }
            let Some((frame, at)) = attach[li] else {
                continue;
            };
            let mut parts = Vec::with_capacity(link.collisions.len());
            let mut radius: f64 = 0.0;
            for c in &link.collisions {
                let (shape, turn) = to_parry(&c.shape, options.mesh_mode)?;
                let offset = at * c.origin * turn;
                let sphere = shape.compute_local_bounding_sphere();
                let centre = offset.transform_point(&adapter::point3(sphere.center));
                radius = radius.max(centre.coords.norm() + sphere.radius);
                parts.push(Part {
                    offset,
                    offset_pose: adapter::pose(&offset),
                    shape,
                });
            }
            bodies.push(Body {
                link: link.name.clone(),
                frame,
                parts,
                radius,
            });
        }
        let joints = chain.joints();
        let mut model = CollisionModel {
            bodies,
            offsets: joints
                .iter()
                .map(|j| j.origin.translation.vector.norm())
                .collect(),
            prismatic_reach: joints
                .iter()
                .map(|j| {
                    if j.is_prismatic() {
                        j.limits.lower.abs().max(j.limits.upper.abs())
                    } else {
                        0.0
                    }
                })
                .collect(),
            prismatic: joints.iter().map(|j| j.is_prismatic()).collect(),
            pairs: Vec::new(),
            disabled: Vec::new(),
            links: robot.links.iter().map(|l| l.name.clone()).collect(),
        };
        model.pairs = model.candidate_pairs();
        Ok(model)
    }

    /// Every pair of bodies at least two moving joints apart, before any
    /// SRDF: the pairs self-collision can concern.
    pub fn candidate_pairs(&self) -> Vec<(usize, usize)> {
        let mut pairs = Vec::new();
        for a in 0..self.bodies.len() {
            for b in a + 1..self.bodies.len() {
                if self.bodies[a].frame.abs_diff(self.bodies[b].frame) >= 2 {
                    pairs.push((a, b));
                }
            }
        }
        pairs
    }

    /// Removes the pairs named (by link, either order) from the
    /// self-collision check. A link that the model does not have is an
    /// error; a link without geometry is accepted and has no effect.
    pub fn disable_pairs(&mut self, pairs: &[(String, String)]) -> Result<(), CollisionError> {
        for (a, b) in pairs {
            for l in [a, b] {
                if !self.links.iter().any(|n| n == l) {
                    return Err(CollisionError::Srdf {
                        path: "<pairs>".into(),
                        message: format!("unknown link `{l}` in a disabled pair"),
                    });
                }
            }
            self.disabled.push((a.clone(), b.clone()));
        }
        let bodies = &self.bodies;
        let disabled = &self.disabled;
        self.pairs.retain(|&(i, j)| {
            let (x, y) = (&bodies[i].link, &bodies[j].link);
            !disabled
                .iter()
                .any(|(a, b)| (a == x && b == y) || (a == y && b == x))
        });
        Ok(())
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The self-collision pairs that are checked (indices into
    /// [`CollisionModel::bodies`]).
    pub fn pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }

    /// The disabled pairs, by link name.
    pub fn disabled_pairs(&self) -> &[(String, String)] {
        &self.disabled
    }

    /// Index of the body of link `name`.
    pub fn body(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.link == name)
    }

    /// Pose of chain frame `f` in the base frame.
    #[inline]
    pub fn frame_pose(k: &Kinematics, f: usize) -> Pose {
        if f == 0 {
            Pose::IDENTITY
        } else {
            adapter::pose_from_matrix(&k.frames[f - 1])
        }
    }

    /// World poses of body `b`'s parts at the configuration in `k`, written
    /// into `out` (cleared first).
    pub fn part_poses(&self, k: &Kinematics, b: usize, out: &mut Vec<Pose>) {
        out.clear();
        let body = &self.bodies[b];
        let frame = Self::frame_pose(k, body.frame);
        out.extend(body.parts.iter().map(|p| frame * p.offset_pose));
    }

    /// The surface of body `b` in its chain frame, every part's
    /// [`triangulate`](super::triangulate)d shape at its offset (for drawing).
    pub fn body_triangles(&self, b: usize) -> super::Triangles {
        let mut out = super::Triangles::default();
        for part in &self.bodies[b].parts {
            if let Some(t) = super::triangulate(&part.shape) {
                out.append(t.transformed(&part.offset));
            }
        }
        out
    }

    /// The poses of a body's parts as nalgebra isometries (for callers
    /// outside the collision layer, e.g. tests against URDF transforms).
    pub fn part_isometries(&self, k: &Kinematics, b: usize) -> Vec<Isometry3<f64>> {
        let mut poses = Vec::new();
        self.part_poses(k, b, &mut poses);
        poses.iter().map(adapter::isometry).collect()
    }

    /// The world AABB of a body's parts at `poses`.
    pub(crate) fn aabb(&self, b: usize, poses: &[Pose]) -> Aabb {
        let mut parts = self.bodies[b].parts.iter().zip(poses);
        let (p, pose) = parts.next().expect("a body has at least one part");
        let mut aabb = p.shape.compute_aabb(pose);
        for (p, pose) in parts {
            aabb.merge(&p.shape.compute_aabb(pose));
        }
        aabb
    }

    /// Exact distance between bodies `a` and `b` at part poses `pa`, `pb`
    /// (0 when they touch or overlap).
    pub(crate) fn pair_distance(&self, a: usize, pa: &[Pose], b: usize, pb: &[Pose]) -> f64 {
        let mut best = f64::INFINITY;
        for (x, px) in self.bodies[a].parts.iter().zip(pa) {
            for (y, py) in self.bodies[b].parts.iter().zip(pb) {
                best = best.min(shape_distance(px, &x.shape, py, &y.shape));
            }
        }
        best
    }

    /// `true` when bodies `a` and `b` touch or overlap at part poses `pa`,
    /// `pb` (a pair parry cannot test counts as touching).
    pub(crate) fn pair_intersects(&self, a: usize, pa: &[Pose], b: usize, pb: &[Pose]) -> bool {
        self.bodies[a].parts.iter().zip(pa).any(|(x, px)| {
            self.bodies[b].parts.iter().zip(pb).any(|(y, py)| {
                parry3d_f64::query::intersection_test(px, &*x.shape, py, &*y.shape)
                    .map_or(true, |i| i.intersecting)
            })
        })
    }

    /// Deepest penetration between bodies `a` and `b` (0 when apart).
    pub(crate) fn pair_depth(&self, a: usize, pa: &[Pose], b: usize, pb: &[Pose]) -> f64 {
        let mut depth: f64 = 0.0;
        for (x, px) in self.bodies[a].parts.iter().zip(pa) {
            for (y, py) in self.bodies[b].parts.iter().zip(pb) {
                depth = depth.max(shape_depth(px, &x.shape, py, &y.shape));
            }
        }
        depth
    }

    /// Upper bound (m) on the distance from joint `j`'s axis to any point of
    /// a body in frame `f > j`: the joint offsets between them, prismatic
    /// travel within the limits included, plus the body's radius about its
    /// frame.
    pub(crate) fn lever(&self, j: usize, f: usize, radius: f64) -> f64 {
        let travel: f64 = (j + 1..f)
            .filter(|&i| self.prismatic[i])
            .map(|i| self.prismatic_reach[i])
            .sum();
        radius + self.offsets[j + 1..f].iter().sum::<f64>() + travel
    }

    /// `true` when chain joint `j` is prismatic.
    pub(crate) fn is_prismatic(&self, j: usize) -> bool {
        self.prismatic[j]
    }
}

/// Exact distance between two shapes (0 when they touch or overlap). A
/// shape pair that parry cannot measure counts as touching (conservative).
///
/// Two boxes are measured by GJK on their support maps, not by parry's
/// dedicated cuboid-cuboid closest points, which in parry 0.31.1 can
/// overestimate the separation (dimforge/parry#431; reproduced in
/// `tests/collision_inputs.rs`), and an overestimate would void the
/// path check's certificate.
pub(crate) fn shape_distance(p1: &Pose, s1: &SharedShape, p2: &Pose, s2: &SharedShape) -> f64 {
    if let (Some(c1), Some(c2)) = (s1.as_cuboid(), s2.as_cuboid()) {
        let pos12 = p1.inv_mul(p2);
        return parry3d_f64::query::details::distance_support_map_support_map(&pos12, c1, c2);
    }
    parry3d_f64::query::distance(p1, &**s1, p2, &**s2).map_or(0.0, |d| d.distance)
}

/// Penetration depth of two shapes (0 when apart, or when parry cannot
/// compute a contact for the pair).
pub(crate) fn shape_depth(p1: &Pose, s1: &SharedShape, p2: &Pose, s2: &SharedShape) -> f64 {
    match parry3d_f64::query::contact(p1, &**s1, p2, &**s2, 0.0) {
        Ok(Some(c)) => (-c.dist).max(0.0),
        _ => 0.0,
    }
}
