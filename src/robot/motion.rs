//! From a Cartesian plan of the tip to a joint trajectory, and the joint
//! limit check.
//!
//! [`follow`] samples the plan (a [`Solution`] of the point-mass problem,
//! positions relative to the goal) at a fixed rate and, at each sample,
//! solves for the joints by Newton's method started from a second-order
//! prediction of the previous sample (`q + q' dt + q'' dt^2 / 2`), which is
//! off by `O(dt^3)`, so one step nearly always reaches the tolerance. Joint
//! velocities and accelerations are exact derivatives of the resolved
//! motion, not finite differences:
//! `q' = J^T y` with `J J^T y = x'` (the minimum-norm rates, which for a
//! square Jacobian are `J^{-1} x'`), and
//! `q'' = J'^T y + J^T (J J^T)^{-1} (x'' - J' q' - J J'^T y)`, its time
//! derivative, with `J'` from [`Kinematics::jacobian_rate_into`].
//!
//! The orientation is held, free, or turned to a goal orientation about a
//! fixed axis by a rest-to-rest law `s(t)` over the plan's duration `T`
//! (`s = 2 (t/T)^2` to `T/2`, then `1 - 2 (1 - t/T)^2`): its angular
//! acceleration is bounded and it starts and ends at rest, like the plan.

use super::chain::{Chain, Kinematics, TaskRows};
use super::ik::{damped_factor, pose_errors, rotation_error};

use crate::error::RobotError;
use crate::solver::{Solution, State};
use crate::tolerances;
use nalgebra::{Cholesky, Matrix6, Rotation3, UnitQuaternion, Vector3, Vector6, LU, U6};

/// Largest joint trajectory [`follow`] builds (bytes: 8 per sample for
/// the time and 24 per joint for `q`, `q'`, `q''`): 1 GiB.
pub const MAX_TRAJECTORY_BYTES: u64 = 1 << 30;

/// How the tip's orientation moves along a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orientation {
    /// Held at the orientation of `q0`.
    Hold,
    /// Turned from the orientation of `q0` to this one (base frame).
    Slerp(UnitQuaternion<f64>),
    /// Not constrained: only the position is tracked.
    Free,
}

/// Sampled joint positions, velocities and accelerations (row-major: sample
/// `i`, joint `j` is at `i * dof + j`).
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    /// Joint names, base to tip.
    pub joint_names: Vec<String>,
    /// Sample times (s).
    pub times: Vec<f64>,
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Largest distance between the tip and the plan over the samples (m).
    pub max_position_error: f64,
    /// Largest orientation error over the samples (rad).
    pub max_orientation_error: f64,
    /// Newton steps taken over all samples (0 for a sample whose prediction
    /// was already within the tolerance).
    pub newton_steps: usize,
}

/// Which joint limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    /// Position range.
    Position,
    /// Speed.
    Velocity,
    /// Acceleration.
    Acceleration,
}

impl LimitKind {
    /// `"position"`, `"velocity"` or `"acceleration"`.
    pub fn name(self) -> &'static str {
        match self {
            LimitKind::Position => "position",
            LimitKind::Velocity => "velocity",
            LimitKind::Acceleration => "acceleration",
        }
    }
}

/// A joint value at or beyond its limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Time (s).
    pub t: f64,
    /// Joint index.
    pub joint: usize,
    /// Joint name.
    pub name: String,
    /// Which limit.
    pub kind: LimitKind,
    /// The value.
    pub value: f64,
    /// The limit it reached (the nearer bound for positions).
    pub limit: f64,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "joint {} {} {} beyond limit {} at t = {} s",
            self.name,
            self.kind.name(),
            self.value,
            self.limit,
            self.t
        )
    }
}

/// The result of [`JointTrajectory::check_limits`].
#[derive(Debug, Clone, PartialEq)]
pub struct LimitReport {
    /// The earliest violation (ties: the lowest joint, then position before
    /// velocity before acceleration), or `None` when every limit holds.
    pub first_violation: Option<Violation>,
    /// The sample where a velocity or acceleration came closest to its limit
    /// (largest `|value| / limit`), with that ratio; `None` if no such limit
    /// is finite.
    pub peak: Option<(Violation, f64)>,
}

impl LimitReport {
    /// `true` when every limit holds.
    pub fn ok(&self) -> bool {
        self.first_violation.is_none()
    }
}

impl JointTrajectory {
    /// An empty trajectory of the joints `joint_names` with room for
    /// `samples` samples, errors and Newton steps at zero.
    pub fn with_capacity(joint_names: Vec<String>, samples: usize) -> JointTrajectory {
        let n = joint_names.len();
        JointTrajectory {
            joint_names,
            times: Vec::with_capacity(samples),
            q: Vec::with_capacity(samples * n),
            qd: Vec::with_capacity(samples * n),
            qdd: Vec::with_capacity(samples * n),
            max_position_error: 0.0,
            max_orientation_error: 0.0,
            newton_steps: 0,
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// `true` if there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Joint positions of sample `i`.
    pub fn q_at(&self, i: usize) -> &[f64] {
        &self.q[i * self.dof()..(i + 1) * self.dof()]
    }

    /// Joint velocities of sample `i`.
    pub fn qd_at(&self, i: usize) -> &[f64] {
        &self.qd[i * self.dof()..(i + 1) * self.dof()]
    }

    /// Joint accelerations of sample `i`.
    pub fn qdd_at(&self, i: usize) -> &[f64] {
        &self.qdd[i * self.dof()..(i + 1) * self.dof()]
    }

    /// Checks every sample against the chain's position, velocity and
    /// acceleration limits (infinite limits never bind).
    pub fn check_limits(&self, chain: &Chain) -> LimitReport {
        let n = self.dof();
        // (sample, joint, kind, value, limit); names are filled in at the end.
        type Hit = (usize, usize, LimitKind, f64, f64);
        let mut first: Option<Hit> = None;
        let mut peak: Option<(Hit, f64)> = None;
        for i in 0..self.len() {
            for (j, joint) in chain.joints().iter().enumerate() {
                let l = &joint.limits;
                let at = i * n + j;
                let q = self.q[at];
                let mut found = if q < l.lower {
                    Some((i, j, LimitKind::Position, q, l.lower))
                } else if q > l.upper {
                    Some((i, j, LimitKind::Position, q, l.upper))
                } else {
                    None
                };
                let rates = [
                    (LimitKind::Velocity, self.qd[at], l.velocity),
                    (LimitKind::Acceleration, self.qdd[at], l.acceleration),
                ];
                for (kind, v, lim) in rates {
                    if lim.is_finite() {
                        let ratio = v.abs() / lim;
                        if peak.is_none_or(|(_, r)| ratio > r) {
                            peak = Some(((i, j, kind, v, lim), ratio));
                        }
                        if found.is_none() && v.abs() > lim {
                            found = Some((i, j, kind, v, lim));
                        }
                    }
                }
                if first.is_none() {
                    first = found;
                }
            }
        }
        let make = |(i, j, kind, value, limit): Hit| Violation {
            t: self.times[i],
            joint: j,
            name: chain.joints()[j].name.clone(),
            kind,
            value,
            limit,
        };
        LimitReport {
            first_violation: first.map(make),
            peak: peak.map(|(h, r)| (make(h), r)),
        }
    }

    /// The joints at time `t` (clamped to the samples' span) into `q`,
    /// `qd`, `qdd` (one value per joint each): quintic Hermite
    /// interpolation from the position, velocity and acceleration of the
    /// two samples around `t` (exact at the samples, error `O(h^6)` in `q`
    /// between them). O(log n), allocates nothing; `false` (buffers
    /// untouched) when a buffer is shorter than the joint count or there
    /// are no samples.
    pub fn at(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) -> bool {
        let n = self.dof();
        if self.times.is_empty() || q.len() < n || qd.len() < n || qdd.len() < n {
            return false;
        }
        let last = self.times.len() - 1;
        let k = (self.times.partition_point(|&v| v <= t).max(1) - 1).min(last.saturating_sub(1));
        if last == 0 {
            q[..n].copy_from_slice(self.q_at(0));
            qd[..n].copy_from_slice(self.qd_at(0));
            qdd[..n].copy_from_slice(self.qdd_at(0));
            return true;
        }
        let h = self.times[k + 1] - self.times[k];
        let tau = if h > 0.0 {
            ((t - self.times[k]) / h).clamp(0.0, 1.0)
        } else {
            0.0
        };
        for j in 0..n {
            let (a, b) = (k * n + j, (k + 1) * n + j);
            let ends = [
                [self.q[a], self.qd[a], self.qdd[a]],
                [self.q[b], self.qd[b], self.qdd[b]],
            ];
            [q[j], qd[j], qdd[j]] = quintic(ends, h, tau);
        }
        true
    }

    /// Writes the samples as CSV: `t,q_0..,qd_0..,qdd_0..` with a header.
    pub fn write_csv(&self, mut w: impl std::io::Write) -> std::io::Result<()> {
        let mut header = vec!["t".to_string()];
        for prefix in ["q", "qd", "qdd"] {
            header.extend(self.joint_names.iter().map(|n| format!("{prefix}:{n}")));
        }
        writeln!(w, "{}", header.join(","))?;
        for i in 0..self.len() {
            write!(w, "{}", self.times[i])?;
            for v in self
                .q_at(i)
                .iter()
                .chain(self.qd_at(i))
                .chain(self.qdd_at(i))
            {
                write!(w, ",{v}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    }
}

/// The orientation law: rotation, angular velocity and acceleration (base
/// frame) at `t` of a plan lasting `tf`.
#[derive(Debug, Clone, Copy)]
struct Turn {
    start: Rotation3<f64>,
    /// Rotation vector from the start to the goal orientation.
    total: Vector3<f64>,
}

impl Turn {
    fn at(&self, t: f64, tf: f64) -> (Rotation3<f64>, Vector3<f64>, Vector3<f64>) {
        if self.total == Vector3::zeros() {
            return (self.start, Vector3::zeros(), Vector3::zeros());
        }
        let (s, ds, dds) = if tf > 0.0 {
            let tau = (t / tf).clamp(0.0, 1.0);
            if tau <= 0.5 {
                (2.0 * tau * tau, 4.0 * tau / tf, 4.0 / (tf * tf))
            } else {
                let u = 1.0 - tau;
                (1.0 - 2.0 * u * u, 4.0 * u / tf, -4.0 / (tf * tf))
            }
        } else {
            (1.0, 0.0, 0.0)
        };
        (
            Rotation3::new(self.total * s) * self.start,
            self.total * ds,
            self.total * dds,
        )
    }
}

/// Scratch for one sample's resolved rates.
struct Resolver {
    k: Kinematics,
    rate_cols: Vec<(Vector3<f64>, Vector3<f64>)>,
    u: Vec<f64>,
    tmp: Vec<f64>,
}

impl Resolver {
    /// The Cholesky factor of `J J^T + mu I` with `mu = 0` unless `J J^T`
    /// is singular in floating point, then the smallest damping (in powers
    /// of ten from `1e-14` of its trace) that factors; `None` if none does
    /// (a non-finite Jacobian).
    fn factor(a: &Matrix6<f64>) -> Option<Cholesky<f64, U6>> {
        let scale = a.trace().max(f64::MIN_POSITIVE);
        std::iter::once(0.0)
            .chain((0..30).map(|k| 1e-14 * scale * 10f64.powi(k)))
            .find_map(|mu| damped_factor(a, mu))
    }

    /// The LU factors of the Jacobian when it is square (six joints, pose
    /// task) and regular in floating point.
    fn square_lu(&self, rows: TaskRows) -> Option<LU<f64, U6, U6>> {
        if rows != TaskRows::Pose || self.k.axes.len() != 6 {
            return None;
        }
        let mut j = Matrix6::zeros();
        self.k.jacobian_into(&mut j);
        let lu = j.lu();
        // Regular in floating point: every pivot nonzero and finite.
        let u = lu.u();
        (0..6)
            .all(|i| u[(i, i)] != 0.0 && u[(i, i)].is_finite())
            .then_some(lu)
    }

    /// `J' q'` (the task's rows).
    fn bias(&mut self, rows: TaskRows, qd: &[f64]) -> Vector6<f64> {
        mask(rows, self.k.bias_acceleration_into(qd, &mut self.rate_cols))
    }

    /// A Newton step `dq` for the pose error `e` at the configuration in
    /// `self.k` (minimum norm; exact inverse when the Jacobian is square).
    fn step(&self, rows: TaskRows, e: &Vector6<f64>, dq: &mut [f64]) -> Option<()> {
        if let Some(lu) = self.square_lu(rows) {
            if let Some(d) = lu.solve(e) {
                dq.copy_from_slice(d.as_slice());
                return Some(());
            }
        }
        let y = Self::factor(&self.k.jjt(rows))?.solve(&mask(rows, *e));
        self.k.jt_mul(rows, &y, dq);
        Some(())
    }

    /// Joint rates and accelerations for tip twist `xd` and its rate `xdd`
    /// at the configuration in `self.k`.
    fn rates(
        &mut self,
        rows: TaskRows,
        xd: &Vector6<f64>,
        xdd: &Vector6<f64>,
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Option<()> {
        if let Some(lu) = self.square_lu(rows) {
            // Square Jacobian: q' = J^{-1} x', q'' = J^{-1} (x'' - J' q').
            qd.copy_from_slice(lu.solve(xd)?.as_slice());
            let bias = self.bias(rows, qd);
            qdd.copy_from_slice(lu.solve(&(xdd - bias))?.as_slice());
            return Some(());
        }
        let a = Self::factor(&self.k.jjt(rows))?;
        let y = a.solve(&mask(rows, *xd));
        self.k.jt_mul(rows, &y, qd);
        let bias = self.bias(rows, qd);
        // u = J'^T y.
        let yv = y.fixed_rows::<3>(0);
        let yw = y.fixed_rows::<3>(3);
        for (u, (v, w)) in self.u.iter_mut().zip(&self.rate_cols) {
            *u = v.dot(&yv);
            if rows == TaskRows::Pose {
                *u += w.dot(&yw);
            }
        }
        let ju = self.k.twist(&self.u);
        let z = a.solve(&mask(rows, xdd - bias - ju));
        self.k.jt_mul(rows, &z, &mut self.tmp);
        for ((o, &u), &t) in qdd.iter_mut().zip(&self.u).zip(&self.tmp) {
            *o = u + t;
        }
        Some(())
    }
}

/// The quintic Hermite interpolant of `[value, first, second derivative]`
/// at the two ends of an interval of length `h`, at `tau` in `[0, 1]`:
/// value, first and second derivative there. `h = 0` gives the start.
#[inline]
pub(crate) fn quintic(ends: [[f64; 3]; 2], h: f64, tau: f64) -> [f64; 3] {
    let [[p0, v0, a0], [p1, v1, a1]] = ends;
    if !(h > 0.0) {
        return [p0, v0, a0];
    }
    let c0 = p0;
    let c1 = h * v0;
    let c2 = 0.5 * h * h * a0;
    let p = p1 - c0 - c1 - c2;
    let v = h * v1 - c1 - 2.0 * c2;
    let a = h * h * a1 - 2.0 * c2;
    let c3 = 10.0 * p - 4.0 * v + 0.5 * a;
    let c4 = -15.0 * p + 7.0 * v - a;
    let c5 = 6.0 * p - 3.0 * v + 0.5 * a;
    [
        c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5)))),
        (c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))) / h,
        (2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))) / (h * h),
    ]
}

/// Zeroes the rows a position task does not constrain.
fn mask(rows: TaskRows, mut v: Vector6<f64>) -> Vector6<f64> {
    if rows == TaskRows::Position {
        v.fixed_rows_mut::<3>(3).fill(0.0);
    }
    v
}

/// Follows `plan` (positions relative to `goal`, base frame of `chain`)
/// from joint configuration `q0`, sampled every `1 / rate_hz` s from 0 and at
/// the end, with the orientation moving as `orientation` says.
///
/// Fails with [`RobotError::StartMismatch`] if FK(q0) is not where the plan
/// starts, and with [`RobotError::TrackingLost`] if Newton cannot keep the
/// tip on the plan (a singularity, or the plan leaves the workspace).
/// Joint limits are not enforced here: check them with
/// [`JointTrajectory::check_limits`].
pub fn follow(
    chain: &Chain,
    plan: &Solution<3>,
    goal: &Vector3<f64>,
    q0: &[f64],
    orientation: Orientation,
    rate_hz: f64,
) -> Result<JointTrajectory, RobotError> {
    chain.check_joints("q0", q0)?;
    if let Some(i) = goal.iter().position(|v| !v.is_finite()) {
        return Err(RobotError::InvalidValue {
            field: "goal",
            index: i,
            value: goal[i],
        });
    }
    let samples = plan.sample(rate_hz).ok_or(RobotError::InvalidValue {
        field: "rate_hz",
        index: 0,
        value: rate_hz,
    })?;
    let tf = plan.t_final();
    let expected_f = (tf * rate_hz).ceil() + 2.0;
    follow_states(chain, goal, q0, orientation, tf, expected_f, samples, 1.0)
}

/// Follows the tip states `states` (positions relative to `goal`, times in
/// `[0, tf]`, non-decreasing; a time may repeat, with the acceleration of
/// the other side of a switch) from `q0`; `expected` is how many there are,
/// for the size check. The orientation's turn runs over `[0, tf]`. Newton
/// stops at `polish` times the IK tolerances (at least one, or until it
/// stops improving): a path whose knots are interpolated wants them to
/// rounding, since an error `e` in `q` is an error `e / h^2` in `q_ss`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn follow_states(
    chain: &Chain,
    goal: &Vector3<f64>,
    q0: &[f64],
    orientation: Orientation,
    tf: f64,
    expected_f: f64,
    samples: impl Iterator<Item = State<3>>,
    polish: f64,
) -> Result<JointTrajectory, RobotError> {
    let mut samples = samples.peekable();
    let Some(first) = samples.peek().copied() else {
        return Err(RobotError::InvalidValue {
            field: "states",
            index: 0,
            value: f64::NAN,
        });
    };
    let n = chain.dof();
    let mut res = Resolver {
        k: chain.kinematics(),
        rate_cols: vec![(Vector3::zeros(), Vector3::zeros()); n],
        u: vec![0.0; n],
        tmp: vec![0.0; n],
    };
    chain.kinematics_into(q0, &mut res.k);
    let start = goal + first.position;
    // Position tolerances are relative to the plan's size: rounding in FK
    // and in `goal + w` grows with the lengths involved.
    let size = chain
        .length_scale()
        .max(start.norm())
        .max(goal.norm())
        .max(f64::MIN_POSITIVE);
    let distance = (res.k.position() - start).norm();
    if !(distance <= tolerances::START_MATCH * size) {
        return Err(RobotError::StartMismatch { distance, size });
    }
    let (ik_position, tracking_position) = (
        tolerances::IK_POSITION * size,
        tolerances::TRACKING_POSITION * size,
    );
    let r0 = res.k.tip.rotation;
    let (rows, turn) = match orientation {
        Orientation::Hold => (TaskRows::Pose, Vector3::zeros()),
        Orientation::Free => (TaskRows::Position, Vector3::zeros()),
        Orientation::Slerp(goal_q) => (
            TaskRows::Pose,
            rotation_error(&goal_q.to_rotation_matrix(), &r0),
        ),
    };
    let turn = Turn {
        start: r0,
        total: turn,
    };

    let bytes = expected_f * (8.0 + 24.0 * n as f64);
    if !(bytes <= MAX_TRAJECTORY_BYTES as f64) {
        return Err(RobotError::TooLarge {
            what: "the joint trajectory",
            bytes: bytes.min(u64::MAX as f64) as u64,
            limit: MAX_TRAJECTORY_BYTES,
            advice: "lower the sample rate or raise rbar",
        });
    }
    let names = chain.joints().iter().map(|j| j.name.clone()).collect();
    let mut out = JointTrajectory::with_capacity(names, expected_f as usize);
    let mut q = q0.to_vec();
    let mut qd = vec![0.0; n];
    let mut qdd = vec![0.0; n];
    let mut dq = vec![0.0; n];
    let mut last_t = 0.0;
    let mut last_dt = 1.0;
    let mut qdd_prev = vec![0.0; n];
    for (index, s) in samples.enumerate() {
        let (rot, w, dw) = turn.at(s.t, tf);
        if index > 0 {
            // Third-order prediction: with the jerk from the last two
            // accelerations, the local error is O(dt^4). Newton removes the
            // task-space part of it; on a redundant chain the null-space
            // part stays, so the order matters there.
            let dt = s.t - last_t;
            // A repeated time (the two sides of a switch) has no jerk.
            let have_jerk = index > 1 && last_dt > 0.0;
            for (((v, &a), &b), &b0) in q.iter_mut().zip(&qd).zip(&qdd).zip(&qdd_prev) {
                let jerk = if have_jerk { (b - b0) / last_dt } else { 0.0 };
                *v += dt * (a + dt * (0.5 * b + dt * jerk / 6.0));
            }
            last_dt = dt;
        }
        last_t = s.t;
        qdd_prev.copy_from_slice(&qdd);
        let position = goal + s.position;
        let rotation = (rows == TaskRows::Pose).then_some(&rot);
        // Newton on the pose.
        let mut iteration = 0;
        let mut last = f64::INFINITY;
        let (ep, eo) = loop {
            chain.kinematics_into(&q, &mut res.k);
            let (ep, eo) = pose_errors(&position, rotation, &res.k);
            // The error in units of the IK tolerances.
            let size = (ep.norm() / ik_position).max(eo.norm() / tolerances::IK_ORIENTATION);
            // Polishing stops where rounding stops Newton improving.
            let stalled = size <= 1.0 && size > 0.5 * last;
            last = size;
            if size <= polish || stalled || iteration == tolerances::TRACKING_ITERATIONS {
                break (ep.norm(), eo.norm());
            }
            iteration += 1;
            let e = Vector6::new(ep.x, ep.y, ep.z, eo.x, eo.y, eo.z);
            if res.step(rows, &e, &mut dq).is_none() {
                break (ep.norm(), eo.norm());
            }
            for (v, d) in q.iter_mut().zip(&dq) {
                *v += d;
            }
        };
        if !(ep <= tracking_position && eo <= tolerances::TRACKING_ORIENTATION) {
            return Err(RobotError::TrackingLost {
                t: s.t,
                position: position.into(),
                position_error: ep,
                orientation_error: eo,
            });
        }
        out.newton_steps += iteration;
        out.max_position_error = out.max_position_error.max(ep);
        out.max_orientation_error = out.max_orientation_error.max(eo);
        let v = s.velocity;
        let a = s.acceleration;
        let xd = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
        let xdd = Vector6::new(a.x, a.y, a.z, dw.x, dw.y, dw.z);
        if res.rates(rows, &xd, &xdd, &mut qd, &mut qdd).is_none() {
            return Err(RobotError::TrackingLost {
                t: s.t,
                position: position.into(),
                position_error: ep,
                orientation_error: eo,
            });
        }
        out.times.push(s.t);
        out.q.extend_from_slice(&q);
        out.qd.extend_from_slice(&qd);
        out.qdd.extend_from_slice(&qdd);
    }
    Ok(out)
}
