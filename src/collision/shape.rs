//! URDF-convention shapes ([`crate::robot::Shape`]) as parry shapes.
//!
//! Conventions differ in two places, and both are handled here:
//! * a URDF cylinder lies along its local z axis with its full `length`;
//!   parry's [`Cylinder`](parry3d_f64::shape::Cylinder) lies along y with a
//!   half height. The parry cylinder is built with `length / 2` and turned by
//!   +90 degrees about x (y onto z) inside the element's pose;
//! * a capsule (urdf-rs's extension, SDF's convention) is the segment from
//!   `-length/2` to `+length/2` on z swept by a ball of `radius`: parry's
//!   `capsule_z` with the same half length, no turn needed.
//!
//! Meshes (STL, OBJ, COLLADA, read by `mesh-loader`) become their convex
//! hull by default ([`MeshMode::ConvexHull`], what MoveIt and most planners
//! use for robot links), or a triangle mesh on request
//! ([`MeshMode::TriMesh`]: exact surface, slower distance queries, and a
//! point inside a closed mesh is not "in contact" with it).

use super::adapter;
use super::error::CollisionError;
use crate::robot::Shape;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::math::Vector;
use parry3d_f64::shape::{SharedShape, TriMeshFlags};
use std::path::Path;

/// How mesh files become collision shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum MeshMode {
    /// The convex hull of the mesh's vertices (default).
    #[default]
    ConvexHull,
    /// The triangle mesh itself (duplicate vertices merged).
    TriMesh,
}

impl MeshMode {
    /// `"convex_hull"` or `"trimesh"`.
    pub fn name(self) -> &'static str {
        match self {
            MeshMode::ConvexHull => "convex_hull",
            MeshMode::TriMesh => "trimesh",
        }
    }
}

/// A parry shape and the pose correction that puts it in URDF conventions
/// (identity except for cylinders): the shape's pose in its element's frame.
pub fn to_parry(
    shape: &Shape,
    mode: MeshMode,
) -> Result<(SharedShape, Isometry3<f64>), CollisionError> {
    let identity = Isometry3::identity();
    Ok(match shape {
        Shape::Box { size } => (
            SharedShape::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0),
            identity,
        ),
        Shape::Sphere { radius } => (SharedShape::ball(*radius), identity),
        Shape::Cylinder { radius, length } => (
            SharedShape::cylinder(length / 2.0, *radius),
            cylinder_turn(),
        ),
        Shape::Capsule { radius, length } => {
            (SharedShape::capsule_z(length / 2.0, *radius), identity)
        }
        Shape::Mesh { path, scale } => (mesh(path, scale, mode)?, identity),
    })
}

/// The turn that lays parry's y-axis cylinder along z: +90 degrees about x.
pub fn cylinder_turn() -> Isometry3<f64> {
    Isometry3::from_parts(
        nalgebra::Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    )
}

/// Reads a mesh file, scales it per axis, and builds the shape.
pub fn mesh(
    path: &Path,
    scale: &Vector3<f64>,
    mode: MeshMode,
) -> Result<SharedShape, CollisionError> {
    let bad = |message: String| CollisionError::Mesh {
        path: path.to_path_buf(),
        message,
    };
    let scene = mesh_loader::Loader::default()
        .merge_meshes(true)
        .load(path)
        .map_err(|e| bad(e.to_string()))?;
    let mut vertices: Vec<Vector> = Vec::new();
    let mut indices: Vec<[u32; 3]> = Vec::new();
    // A mirroring scale (odd number of negative factors) turns the faces
    // inside out: keep them outward by reversing each triangle.
    let (second, third) = if scale.x * scale.y * scale.z < 0.0 {
        (2, 1)
    } else {
        (1, 2)
    };
    for m in &scene.meshes {
        let base = vertices.len() as u32;
        for v in &m.vertices {
            let p = Vector3::new(
                v[0] as f64 * scale.x,
                v[1] as f64 * scale.y,
                v[2] as f64 * scale.z,
            );
            if !p.iter().all(|c| c.is_finite()) {
                return Err(bad(format!("vertex {} is not finite", vertices.len())));
            }
            vertices.push(adapter::vector(&p));
        }
        for f in &m.faces {
            if f.iter().any(|&i| i as usize >= m.vertices.len()) {
                return Err(bad("a face names a vertex that does not exist".into()));
            }
            indices.push([base + f[0], base + f[second], base + f[third]]);
        }
    }
    if indices.is_empty() {
        return Err(bad("no triangles".into()));
    }
    match mode {
        MeshMode::ConvexHull => SharedShape::convex_hull(&vertices)
            .ok_or_else(|| bad("the vertices are flat: no convex hull with volume".into())),
        MeshMode::TriMesh => SharedShape::trimesh_with_flags(
            vertices,
            indices,
            TriMeshFlags::MERGE_DUPLICATE_VERTICES | TriMeshFlags::DELETE_DEGENERATE_TRIANGLES,
        )
        .map_err(|e| bad(format!("not a triangle mesh: {e:?}"))),
    }
}

/// A shape's surface as triangles (for drawing, not for queries).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Triangles {
    /// Vertices.
    pub vertices: Vec<nalgebra::Point3<f64>>,
    /// Vertex triples, in parry's winding.
    pub indices: Vec<[u32; 3]>,
}

impl Triangles {
    /// The same triangles moved by `pose`.
    pub fn transformed(mut self, pose: &Isometry3<f64>) -> Triangles {
        for v in &mut self.vertices {
            *v = pose * *v;
        }
        self
    }

    /// Appends `other`.
    pub fn append(&mut self, other: Triangles) {
        let base = self.vertices.len() as u32;
        self.vertices.extend(other.vertices);
        self.indices
            .extend(other.indices.into_iter().map(|t| t.map(|i| i + base)));
    }
}

/// Segments around a round shape's axis in [`triangulate`].
const ROUND_SUBDIVISIONS: u32 = 24;

/// The surface of a parry shape in its own frame, by parry's
/// discretisations (balls, cylinders and capsules with 24 segments around);
/// `None` for shapes without a bounded surface (half-spaces) and kinds the
/// collision layer never builds.
pub fn triangulate(shape: &SharedShape) -> Option<Triangles> {
    use parry3d_f64::shape::TypedShape;
    let n = ROUND_SUBDIVISIONS;
    let (vertices, indices) = match shape.as_typed_shape() {
        TypedShape::Ball(s) => s.to_trimesh(n, n / 2),
        TypedShape::Cuboid(s) => s.to_trimesh(),
        TypedShape::Cylinder(s) => s.to_trimesh(n),
        TypedShape::Capsule(s) => s.to_trimesh(n, n / 2),
        TypedShape::ConvexPolyhedron(s) => s.to_trimesh(),
        TypedShape::TriMesh(s) => (s.vertices().to_vec(), s.indices().to_vec()),
        _ => return None,
    };
    Some(Triangles {
        vertices: vertices.into_iter().map(adapter::point3).collect(),
        indices,
    })
}
