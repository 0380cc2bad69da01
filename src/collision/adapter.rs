//! The one place where nalgebra (the crate's API) meets parry's math types
//! (glam, through `parry3d_f64::math`). Every conversion between the two is
//! here; no other module builds a parry vector or pose from nalgebra data.
//!
//! The conversions are a few lines each, so they are written out rather
//! than taken from `glamx`'s `nalgebra` feature: that keeps a second copy of
//! glam's conversion traits out of the dependency tree.

use nalgebra::{Isometry3, IsometryMatrix3, Point3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};

/// A parry vector from a nalgebra vector.
#[inline]
pub fn vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// A nalgebra vector from a parry vector.
#[inline]
pub fn vector3(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A nalgebra point from a parry vector.
#[inline]
pub fn point3(v: Vector) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

/// A parry pose from a unit-quaternion isometry.
#[inline]
pub fn pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        vector(&iso.translation.vector),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// A parry pose from a rotation-matrix isometry (the chain's frames).
#[inline]
pub fn pose_from_matrix(m: &IsometryMatrix3<f64>) -> Pose {
    let q = UnitQuaternion::from_rotation_matrix(&m.rotation);
    pose(&Isometry3::from_parts(m.translation, q))
}

/// A unit-quaternion isometry from a parry pose.
#[inline]
pub fn isometry(p: &Pose) -> Isometry3<f64> {
    let r = p.rotation;
    Isometry3::from_parts(
        vector3(p.translation).into(),
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(r.w, r.x, r.y, r.z)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_the_pose() {
        let iso = Isometry3::new(Vector3::new(0.1, -2.0, 3.5), Vector3::new(0.3, -0.7, 1.1));
        let back = isometry(&pose(&iso));
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-15);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-12);
        // The same point maps to the same place on both sides.
        let p = Vector3::new(0.4, 0.5, -0.6);
        let a = iso.transform_point(&p.into()).coords;
        let b = vector3(pose(&iso).transform_point(vector(&p)));
        assert!((a - b).norm() < 1e-14);
        let m = IsometryMatrix3::from_parts(iso.translation, iso.rotation.to_rotation_matrix());
        let c = vector3(pose_from_matrix(&m).transform_point(vector(&p)));
        assert!((a - c).norm() < 1e-14);
    }
}
