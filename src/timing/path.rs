//! The geometric path of a plan, parameterised by `s` in `[0, 1]`: the
//! bilinear tangent law's tip path `x(s) = goal + w(s T)` (exact, from the
//! closed form) and its joint-space image `q(s)` from [`follow`]'s resolved
//! rates at knots, with `q_s = T q'` and `q_ss = T^2 q''` there, and quintic
//! Hermite interpolation between knots (which matches `q`, `q_s` and `q_ss`
//! at both ends of each interval; its error is `O(h^6)` in `q`).
//!
//! The law of a colinear move is bang-bang: its acceleration jumps at the
//! switch, and so do `x_ss` and `q_ss`. The switch is a knot, with the
//! second derivatives of both sides kept, so no interval straddles it.
//!
//! [`follow`]: crate::robot::motion::follow

use crate::error::RobotError;
use crate::robot::motion::{follow_states, quintic, Orientation};
use crate::robot::Chain;
use crate::solver::{Case, Solution, State};
use nalgebra::Vector3;

/// A joint path with its tip path.
#[derive(Debug, Clone)]
pub struct JointPath {
    plan: Solution<3>,
    goal: Vector3<f64>,
    dof: usize,
    joint_names: Vec<String>,
    /// Knots, `0 = s_0 < .. < s_N = 1`.
    s: Vec<f64>,
    q: Vec<f64>,
    qs: Vec<f64>,
    /// `q_ss` just after (`right`) and just before (`left`) each knot.
    qss_right: Vec<f64>,
    qss_left: Vec<f64>,
    xs: Vec<Vector3<f64>>,
    xss_right: Vec<Vector3<f64>>,
    xss_left: Vec<Vector3<f64>>,
    /// Largest tip error of the knots' joint positions (m).
    max_position_error: f64,
}

/// The joint path at one `s`, in caller-owned buffers.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoint {
    /// Joint positions.
    pub q: Vec<f64>,
    /// `dq/ds`.
    pub qs: Vec<f64>,
    /// `d^2q/ds^2`.
    pub qss: Vec<f64>,
}

impl PathPoint {
    /// Buffers for `dof` joints.
    pub fn new(dof: usize) -> PathPoint {
        PathPoint {
            q: vec![0.0; dof],
            qs: vec![0.0; dof],
            qss: vec![0.0; dof],
        }
    }
}

/// The tip at one `s` (base frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipPoint {
    /// Position.
    pub x: Vector3<f64>,
    /// `dx/ds`.
    pub xs: Vector3<f64>,
    /// `d^2x/ds^2`.
    pub xss: Vector3<f64>,
}

impl JointPath {
    /// The path of `plan` (positions relative to `goal`) followed from
    /// `q0` with `orientation`, with `stages` intervals of equal length in
    /// `s` (and one more knot at a switch of a bang-bang law).
    ///
    /// Fails as [`follow`](crate::robot::motion::follow) does (the start
    /// is not FK(q0), tracking lost), and with
    /// [`RobotError::InvalidValue`] for no stages or a plan of zero
    /// duration (a move that does not move has no path to time).
    pub fn from_plan(
        chain: &Chain,
        plan: &Solution<3>,
        goal: &Vector3<f64>,
        q0: &[f64],
        orientation: Orientation,
        stages: usize,
    ) -> Result<JointPath, RobotError> {
        let tf = plan.t_final();
        if !(tf > 0.0 && tf.is_finite()) {
            return Err(RobotError::InvalidValue {
                field: "plan duration",
                index: 0,
                value: tf,
            });
        }
        if stages == 0 || stages > crate::tolerances::RETIME_MAX_STAGES {
            return Err(RobotError::InvalidValue {
                field: "stages",
                index: 0,
                value: stages as f64,
            });
        }
        // Knot times: the uniform grid, with the switch put on the nearest
        // knot when it is close, else added.
        let mut times: Vec<f64> = (0..=stages)
            .map(|i| tf * (i as f64 / stages as f64))
            .collect();
        let switch = match plan.case {
            Case::BangBang(b) if b.s1 > 0.0 && b.s1 < tf => Some(tf - b.s1),
            _ => None,
        };
        let mut switch_knot = None;
        if let Some(ts) = switch {
            let h = tf / stages as f64;
            let k = (ts / h).round() as usize;
            if (ts - times[k]).abs() <= 0.25 * h && k > 0 && k < stages {
                times[k] = ts;
                switch_knot = Some(k);
            } else {
                let k = times.partition_point(|&t| t < ts);
                times.insert(k, ts);
                switch_knot = Some(k);
            }
        }
        // States: at the switch twice, with each side's acceleration (the
        // law is constant on each side, so its middle gives it exactly).
        let mut states: Vec<State<3>> = Vec::with_capacity(times.len() + 1);
        for (k, &t) in times.iter().enumerate() {
            let st = plan.state(t);
            if Some(k) == switch_knot {
                let left = plan.acceleration(0.5 * (times[k - 1] + t));
                let right = plan.acceleration(0.5 * (t + times[k + 1]));
                states.push(State {
                    acceleration: left,
                    ..st
                });
                states.push(State {
                    acceleration: right,
                    ..st
                });
            } else {
                states.push(st);
            }
        }
        let traj = follow_states(
            chain,
            goal,
            q0,
            orientation,
            tf,
            states.len() as f64,
            states.iter().copied(),
            crate::tolerances::PATH_POLISH,
        )?;
        let n = chain.dof();
        let knots = times.len();
        let mut path = JointPath {
            plan: *plan,
            goal: *goal,
            dof: n,
            joint_names: traj.joint_names.clone(),
            s: times.iter().map(|t| t / tf).collect(),
            q: Vec::with_capacity(knots * n),
            qs: Vec::with_capacity(knots * n),
            qss_right: Vec::with_capacity(knots * n),
            qss_left: Vec::with_capacity(knots * n),
            xs: Vec::with_capacity(knots),
            xss_right: Vec::with_capacity(knots),
            xss_left: Vec::with_capacity(knots),
            max_position_error: traj.max_position_error,
        };
        *path.s.last_mut().expect("knots") = 1.0;
        let mut row = 0;
        for k in 0..knots {
            let twice = Some(k) == switch_knot;
            let (l, r) = (row, row + usize::from(twice));
            path.q.extend_from_slice(traj.q_at(l));
            path.qs.extend(traj.qd_at(l).iter().map(|v| v * tf));
            path.qss_left
                .extend(traj.qdd_at(l).iter().map(|v| v * tf * tf));
            path.qss_right
                .extend(traj.qdd_at(r).iter().map(|v| v * tf * tf));
            path.xs.push(states[l].velocity * tf);
            path.xss_left.push(states[l].acceleration * (tf * tf));
            path.xss_right.push(states[r].acceleration * (tf * tf));
            row = r + 1;
        }
        Ok(path)
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Joint names, base to tip.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// The knots in `s`.
    pub fn knots(&self) -> &[f64] {
        &self.s
    }

    /// The plan whose path this is.
    pub fn plan(&self) -> &Solution<3> {
        &self.plan
    }

    /// The goal the plan's positions are relative to.
    pub fn goal(&self) -> Vector3<f64> {
        self.goal
    }

    /// Largest distance between FK at the knots and the tip path (m).
    pub fn max_position_error(&self) -> f64 {
        self.max_position_error
    }

    /// Joint data at knot `k`: `(q, q_s, q_ss after, q_ss before)`.
    pub fn knot(&self, k: usize) -> (&[f64], &[f64], &[f64], &[f64]) {
        let r = k * self.dof..(k + 1) * self.dof;
        (
            &self.q[r.clone()],
            &self.qs[r.clone()],
            &self.qss_right[r.clone()],
            &self.qss_left[r],
        )
    }

    /// Tip data at knot `k`: `(x_s, x_ss after, x_ss before)`.
    pub fn knot_tip(&self, k: usize) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        (self.xs[k], self.xss_right[k], self.xss_left[k])
    }

    /// The interval `[s_k, s_{k+1}]` holding `s` (clamped to `[0, 1]`).
    pub fn interval_of(&self, s: f64) -> usize {
        let k = self.s.partition_point(|&v| v <= s);
        k.clamp(1, self.s.len() - 1) - 1
    }

    /// The joint path at `s` (clamped to `[0, 1]`) into `out`, by quintic
    /// Hermite interpolation on the interval holding it; allocates nothing.
    pub fn eval(&self, s: f64, out: &mut PathPoint) {
        let s = s.clamp(0.0, 1.0);
        self.eval_in(self.interval_of(s), s, out);
    }

    /// [`JointPath::eval`] on interval `k`, for a caller that knows it.
    pub fn eval_in(&self, k: usize, s: f64, out: &mut PathPoint) {
        let h = self.s[k + 1] - self.s[k];
        let tau = ((s - self.s[k]) / h).clamp(0.0, 1.0);
        let (i0, i1) = (k * self.dof, (k + 1) * self.dof);
        for j in 0..self.dof {
            let ends = [
                [self.q[i0 + j], self.qs[i0 + j], self.qss_right[i0 + j]],
                [self.q[i1 + j], self.qs[i1 + j], self.qss_left[i1 + j]],
            ];
            [out.q[j], out.qs[j], out.qss[j]] = quintic(ends, h, tau);
        }
    }

    /// The tip at `s` (clamped to `[0, 1]`), exactly from the law.
    pub fn tip(&self, s: f64) -> TipPoint {
        let s = s.clamp(0.0, 1.0);
        self.tip_in(self.interval_of(s), s)
    }

    /// [`JointPath::tip`] on knot interval `k`: at a switch at its end or
    /// start, the acceleration of this interval's side.
    pub fn tip_in(&self, k: usize, s: f64) -> TipPoint {
        let tf = self.plan.t_final();
        let mut st = self.plan.state(s * tf);
        if matches!(self.plan.case, Case::BangBang(_)) {
            // Constant on each side of the switch, a knot: the middle of
            // the interval gives this side's.
            st.acceleration = self
                .plan
                .acceleration(0.5 * (self.s[k] + self.s[k + 1]) * tf);
        }
        TipPoint {
            x: self.goal + st.position,
            xs: st.velocity * tf,
            xss: st.acceleration * (tf * tf),
        }
    }
}
