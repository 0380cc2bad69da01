//! A serial kinematic chain from a base link to a tip link: forward
//! kinematics, the geometric Jacobian and the Jacobian's rate `J' q'`.
//!
//! Fixed joints are folded into the next moving joint's origin, so a chain
//! stores one rigid transform and one axis per degree of freedom. Frames are
//! kept as rotation matrices (`IsometryMatrix3`), which compose faster than
//! quaternions. The Jacobian maps joint rates to the tip's linear velocity
//! (rows 0..3, of the tip point, in the base frame) and angular velocity
//! (rows 3..6, base frame).

use super::{JointKind, Limits, Robot};
use crate::error::RobotError;
use nalgebra::{
    Dim, Isometry3, IsometryMatrix3, Matrix, Matrix3, Matrix6, Matrix6xX, Rotation3, StorageMut,
    Translation3, Unit, UnitQuaternion, Vector3, Vector6, U6,
};

/// One degree of freedom of a [`Chain`].
#[derive(Debug, Clone)]
pub struct ChainJoint {
    /// The URDF joint's name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// Pose of this joint's frame in the previous joint's moved frame (or in
    /// the base link for the first joint), fixed joints included.
    pub origin: IsometryMatrix3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Limits from the URDF.
    pub limits: Limits,
}

impl ChainJoint {
    /// `true` for prismatic joints.
    #[inline]
    pub fn is_prismatic(&self) -> bool {
        self.kind == JointKind::Prismatic
    }
}

/// The serial chain from a base link to a tip link of a [`Robot`].
#[derive(Debug, Clone)]
pub struct Chain {
    base: String,
    tip: String,
    joints: Vec<ChainJoint>,
    tip_offset: IsometryMatrix3<f64>,
    length_scale: f64,
    /// Per joint: the origin's rotation is exactly the identity (skipped).
    unrotated: Vec<bool>,
    /// Per joint: `Some(sign)` when the axis is `sign * z` (the usual URDF
    /// and DH choice), which makes the rotation and the base-frame axis
    /// cheaper.
    z_axis: Vec<Option<f64>>,
}

/// Frames of a chain at one configuration: the data that the pose, the
/// Jacobian and `J' q'` are read from. Reuse one per thread to avoid
/// allocation ([`Chain::kinematics_into`]).
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// Joint axis `z_i` in the base frame, per joint.
    pub axes: Vec<Vector3<f64>>,
    /// A point on joint axis `i` (the joint frame's origin), base frame.
    pub origins: Vec<Vector3<f64>>,
    /// `true` where the joint is prismatic.
    pub prismatic: Vec<bool>,
    /// Pose of joint `i`'s moved frame (the frame of the URDF joint's child
    /// link) in the base frame, per joint.
    pub frames: Vec<IsometryMatrix3<f64>>,
    /// Pose of the tip in the base frame.
    pub tip: IsometryMatrix3<f64>,
}

impl Chain {
    /// The chain from link `base` to link `tip`; `base` must be an ancestor
    /// of `tip` in the model's tree.
    pub fn new(robot: &Robot, base: &str, tip: &str) -> Result<Chain, RobotError> {
        let find = |name: &str, role: &str| {
            robot.link(name).ok_or_else(|| RobotError::UnknownLink {
                link: name.to_string(),
                context: format!("requested as the chain's {role}"),
            })
        };
        let b = find(base, "base")?;
        let t = find(tip, "tip")?;
        // Walk up from the tip to the base.
        let mut path = Vec::new();
        let mut l = t;
        while l != b {
            match robot.parent_joint[l] {
                Some(j) => {
                    path.push(j);
                    l = robot.joints[j].parent;
                }
                None => {
                    return Err(RobotError::NotAChain {
                        base: base.to_string(),
                        tip: tip.to_string(),
                    })
                }
            }
        }
        path.reverse();
        let mut joints = Vec::new();
        let mut pending = IsometryMatrix3::identity();
        for &j in &path {
            let joint = &robot.joints[j];
            let origin = pending * to_matrix(&joint.origin);
            match joint.kind {
                JointKind::Fixed => pending = origin,
                JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => {
                    if let Some(m) = &joint.mimic {
                        return Err(RobotError::UnsupportedJoint {
                            joint: joint.name.clone(),
                            kind: format!(
                                "mimic joints are not supported (this {} joint mimics `{m}`)",
                                joint.kind.name()
                            ),
                        });
                    }
                    joints.push(ChainJoint {
                        name: joint.name.clone(),
                        kind: joint.kind,
                        origin,
                        axis: joint.axis,
                        limits: joint.limits,
                    });
                    pending = IsometryMatrix3::identity();
                }
                other => {
                    return Err(RobotError::UnsupportedJoint {
                        joint: joint.name.clone(),
                        kind: format!("type {}", other.name()),
                    })
                }
            }
        }
        let length_scale = joints
            .iter()
            .map(|j| j.origin.translation.vector.norm())
            .sum::<f64>()
            + pending.translation.vector.norm();
        let unrotated = joints
            .iter()
            .map(|j| *j.origin.rotation.matrix() == Matrix3::identity())
            .collect();
        let z_axis = joints
            .iter()
            .map(|j| (j.axis.x == 0.0 && j.axis.y == 0.0).then_some(j.axis.z.signum()))
            .collect();
        Ok(Chain {
            base: base.to_string(),
            tip: tip.to_string(),
            joints,
            tip_offset: pending,
            length_scale,
            unrotated,
            z_axis,
        })
    }

    /// Number of degrees of freedom.
    #[inline]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joints, base to tip.
    pub fn joints(&self) -> &[ChainJoint] {
        &self.joints
    }

    /// Name of the base link.
    pub fn base(&self) -> &str {
        &self.base
    }

    /// Name of the tip link.
    pub fn tip(&self) -> &str {
        &self.tip
    }

    /// Sum of the chain's link offsets (m): an upper bound on the tip's
    /// distance from the first joint, used to weigh orientation against
    /// position in inverse kinematics.
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }

    /// The fixed transform from the last joint's frame to the tip.
    pub fn tip_offset(&self) -> &IsometryMatrix3<f64> {
        &self.tip_offset
    }

    /// `true` when some joint of the chain has a finite acceleration limit
    /// (URDF 1.2 `acceleration`, or [`Chain::set_acceleration_limits`]);
    /// otherwise only velocity limits bind an automatic `rbar`.
    pub fn has_acceleration_limits(&self) -> bool {
        self.joints
            .iter()
            .any(|j| j.limits.acceleration.is_finite())
    }

    /// Replaces the joints' acceleration limits (rad/s^2, m/s^2 for
    /// prismatic joints): one value for every joint, or one per joint. Each
    /// must be positive and finite.
    pub fn set_acceleration_limits(&mut self, limits: &[f64]) -> Result<(), RobotError> {
        const FIELD: &str = "joint_accel";
        if limits.len() != 1 && limits.len() != self.dof() {
            return Err(RobotError::JointCount {
                field: FIELD,
                got: limits.len(),
                expected: self.dof(),
            });
        }
        if let Some(index) = limits.iter().position(|a| !(*a > 0.0 && a.is_finite())) {
            return Err(RobotError::InvalidValue {
                field: FIELD,
                index,
                value: limits[index],
            });
        }
        for (i, j) in self.joints.iter_mut().enumerate() {
            j.limits.acceleration = limits[if limits.len() == 1 { 0 } else { i }];
        }
        Ok(())
    }

    /// Checks that `q` has one finite value per joint.
    pub fn check_joints(&self, field: &'static str, q: &[f64]) -> Result<(), RobotError> {
        if q.len() != self.dof() {
            return Err(RobotError::JointCount {
                field,
                got: q.len(),
                expected: self.dof(),
            });
        }
        match q.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(RobotError::InvalidValue {
                field,
                index,
                value: q[index],
            }),
            None => Ok(()),
        }
    }

    /// Fresh storage for [`Chain::kinematics_into`].
    pub fn kinematics(&self) -> Kinematics {
        let n = self.dof();
        Kinematics {
            axes: vec![Vector3::zeros(); n],
            origins: vec![Vector3::zeros(); n],
            prismatic: self.joints.iter().map(ChainJoint::is_prismatic).collect(),
            frames: vec![IsometryMatrix3::identity(); n],
            tip: IsometryMatrix3::identity(),
        }
    }

    /// Computes every frame at `q` into `k`. `q` must have [`Chain::dof`]
    /// values (checked only in debug builds; use [`Chain::check_joints`]).
    pub fn kinematics_into(&self, q: &[f64], k: &mut Kinematics) {
        debug_assert_eq!(q.len(), self.dof());
        let mut rot = Matrix3::identity();
        let mut pos = Vector3::zeros();
        for (i, (joint, &qi)) in self.joints.iter().zip(q).enumerate() {
            pos += rot * joint.origin.translation.vector;
            if !self.unrotated[i] {
                rot *= joint.origin.rotation.matrix();
            }
            let z = self.z_axis[i];
            let axis = match z {
                Some(sign) => rot.column(2) * sign,
                None => rot * joint.axis.into_inner(),
            };
            k.axes[i] = axis;
            k.origins[i] = pos;
            if joint.is_prismatic() {
                pos += axis * qi;
            } else if let Some(sign) = z {
                rotate_about_z(&mut rot, sign * qi);
            } else {
                rot *= Rotation3::from_axis_angle(&joint.axis, qi).matrix();
            }
            k.frames[i] = IsometryMatrix3::from_parts(
                Translation3::from(pos),
                Rotation3::from_matrix_unchecked(rot),
            );
        }
        pos += rot * self.tip_offset.translation.vector;
        rot *= self.tip_offset.rotation.matrix();
        k.tip = IsometryMatrix3::from_parts(
            Translation3::from(pos),
            Rotation3::from_matrix_unchecked(rot),
        );
    }

    /// The tip's pose in the base frame at `q`.
    pub fn fk(&self, q: &[f64]) -> Result<Isometry3<f64>, RobotError> {
        self.check_joints("q", q)?;
        let mut k = self.kinematics();
        self.kinematics_into(q, &mut k);
        Ok(k.pose())
    }

    /// The geometric Jacobian at `q` (6 x dof: linear velocity of the tip
    /// point, then angular velocity, both in the base frame).
    pub fn jacobian(&self, q: &[f64]) -> Result<Matrix6xX<f64>, RobotError> {
        self.check_joints("q", q)?;
        let mut k = self.kinematics();
        self.kinematics_into(q, &mut k);
        let mut j = Matrix6xX::zeros(self.dof());
        k.jacobian_into(&mut j);
        Ok(j)
    }

    /// `true` if `q[i]` is within joint `i`'s position limits (inclusive).
    pub fn within_position_limits(&self, q: &[f64]) -> bool {
        self.joints
            .iter()
            .zip(q)
            .all(|(j, &v)| v >= j.limits.lower && v <= j.limits.upper)
    }

    /// Clamps each value into its joint's position range.
    pub fn clamp_to_limits(&self, q: &mut [f64]) {
        for (j, v) in self.joints.iter().zip(q.iter_mut()) {
            *v = v.clamp(j.limits.lower, j.limits.upper);
        }
    }
}

/// `rot <- rot * Rz(angle)`: only the first two columns change.
#[inline]
fn rotate_about_z(rot: &mut Matrix3<f64>, angle: f64) {
    let (s, c) = angle.sin_cos();
    let c0 = rot.column(0).into_owned();
    let c1 = rot.column(1).into_owned();
    rot.set_column(0, &(c0 * c + c1 * s));
    rot.set_column(1, &(c1 * c - c0 * s));
}

fn to_matrix(iso: &Isometry3<f64>) -> IsometryMatrix3<f64> {
    IsometryMatrix3::from_parts(iso.translation, iso.rotation.to_rotation_matrix())
}

impl Kinematics {
    /// The tip pose as a unit-quaternion isometry.
    pub fn pose(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            self.tip.translation,
            UnitQuaternion::from_rotation_matrix(&self.tip.rotation),
        )
    }

    /// The tip position.
    #[inline]
    pub fn position(&self) -> Vector3<f64> {
        self.tip.translation.vector
    }

    /// Column `i` of the Jacobian as (linear, angular) parts.
    #[inline]
    pub fn column(&self, i: usize) -> (Vector3<f64>, Vector3<f64>) {
        let z = self.axes[i];
        if self.prismatic[i] {
            (z, Vector3::zeros())
        } else {
            (z.cross(&(self.position() - self.origins[i])), z)
        }
    }

    /// Writes the Jacobian into `j` (6 x dof, dynamic or fixed columns).
    pub fn jacobian_into<C: Dim, S: StorageMut<f64, U6, C>>(&self, j: &mut Matrix<f64, U6, C, S>) {
        for i in 0..self.axes.len() {
            let (v, w) = self.column(i);
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&w);
        }
    }

    /// `J q'`: the tip's linear and angular velocity for joint rates `qd`.
    pub fn twist(&self, qd: &[f64]) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        for (i, &r) in qd.iter().enumerate() {
            let (v, w) = self.column(i);
            out.fixed_rows_mut::<3>(0).axpy(r, &v, 1.0);
            out.fixed_rows_mut::<3>(3).axpy(r, &w, 1.0);
        }
        out
    }

    /// The Jacobian's rate `J'` along a motion with joint rates `qd`, one
    /// (linear, angular) column per joint, written into `out`; computed
    /// recursively in O(dof) from the axes' rates `omega_{<i} x z_i` and the
    /// velocities of the tip and of each joint origin.
    pub fn jacobian_rate_into(&self, qd: &[f64], out: &mut [(Vector3<f64>, Vector3<f64>)]) {
        let p = self.position();
        let vp = self.twist(qd).fixed_rows::<3>(0).into_owned();
        // Running sums over the joints before i: angular velocity, and the
        // terms that give the velocity of joint i's origin,
        // v_o = omega x o_i - m + s.
        let mut omega = Vector3::zeros();
        let mut m = Vector3::zeros();
        let mut s = Vector3::zeros();
        for i in 0..self.axes.len() {
            let z = self.axes[i];
            let o = self.origins[i];
            let zdot = omega.cross(&z);
            let r = qd[i];
            if self.prismatic[i] {
                out[i] = (zdot, Vector3::zeros());
                s += z * r;
            } else {
                let vo = omega.cross(&o) - m + s;
                out[i] = (zdot.cross(&(p - o)) + z.cross(&(vp - vo)), zdot);
                omega += z * r;
                m += z.cross(&o) * r;
            }
        }
    }

    /// `J' q'`: the tip's linear and angular acceleration when the joints
    /// move at rates `qd` with zero joint acceleration.
    pub fn bias_acceleration(&self, qd: &[f64]) -> Vector6<f64> {
        let mut cols = vec![(Vector3::zeros(), Vector3::zeros()); self.axes.len()];
        self.bias_acceleration_into(qd, &mut cols)
    }

    /// [`Kinematics::bias_acceleration`] that also leaves the columns of
    /// `J'` in `cols` (see [`Kinematics::jacobian_rate_into`]).
    pub fn bias_acceleration_into(
        &self,
        qd: &[f64],
        cols: &mut [(Vector3<f64>, Vector3<f64>)],
    ) -> Vector6<f64> {
        self.jacobian_rate_into(qd, cols);
        let mut out = Vector6::zeros();
        for ((v, w), &r) in cols.iter().zip(qd) {
            out.fixed_rows_mut::<3>(0).axpy(r, v, 1.0);
            out.fixed_rows_mut::<3>(3).axpy(r, w, 1.0);
        }
        out
    }

    /// `J J^T` for the task rows selected by `rows` (the others are set to
    /// the identity so that the 6x6 system stays decoupled).
    pub fn jjt(&self, rows: TaskRows) -> Matrix6<f64> {
        self.jjt_active(rows, None)
    }

    /// `J J^T` over the joints marked `true` in `active` (all if `None`).
    pub fn jjt_active(&self, rows: TaskRows, active: Option<&[bool]>) -> Matrix6<f64> {
        let mut a = Matrix6::zeros();
        for i in 0..self.axes.len() {
            if active.is_some_and(|m| !m[i]) {
                continue;
            }
            let (v, om) = self.column(i);
            let c = Vector6::new(v.x, v.y, v.z, om.x, om.y, om.z);
            a.ger(1.0, &c, &c, 1.0);
        }
        if rows == TaskRows::Position {
            a.fixed_view_mut::<3, 3>(0, 3).fill(0.0);
            a.fixed_view_mut::<3, 3>(3, 0).fill(0.0);
            a.fixed_view_mut::<3, 3>(3, 3).fill_with_identity();
        }
        a
    }

    /// `J^T y` into `out` (joint space), for the selected task rows.
    pub fn jt_mul(&self, rows: TaskRows, y: &Vector6<f64>, out: &mut [f64]) {
        self.jt_mul_active(rows, y, None, out)
    }

    /// `J^T y` with the rows of inactive joints (`false` in `active`) zero.
    pub fn jt_mul_active(
        &self,
        rows: TaskRows,
        y: &Vector6<f64>,
        active: Option<&[bool]>,
        out: &mut [f64],
    ) {
        let yv = y.fixed_rows::<3>(0);
        let yw = y.fixed_rows::<3>(3);
        for (i, o) in out.iter_mut().enumerate() {
            if active.is_some_and(|m| !m[i]) {
                *o = 0.0;
                continue;
            }
            let (v, om) = self.column(i);
            let mut d = v.dot(&yv);
            if rows == TaskRows::Pose {
                d += om.dot(&yw);
            }
            *o = d;
        }
    }
}

/// Which rows of the tip's twist a task constrains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskRows {
    /// Position only (orientation free): rows 0..3.
    Position,
    /// Position and orientation: all six rows.
    Pose,
}
