//! The end-to-end planner: URDF robot + SRDF + scene in, collision-free,
//! limit-checked reference signals out.
//!
//! A [`Planner`] is built once (the collision geometry, the BVH over the
//! scene and the self-collision pairs are prepared then) and plans many
//! moves. [`Planner::plan`] runs the whole chain of the mission for one
//! [`MoveRequest`]: the exact minimum-time solve of the tip's move (at a
//! given `rbar` or the largest the joint limits allow), its joint
//! trajectory, the joint limit check, and the path check against the scene
//! and the robot itself. When the direct move collides it searches for a
//! detour through via points ([`search`]). The result carries every stage's
//! output and a [`PlanStatus`]; `Err` is kept for input that is rejected.
//!
//! ```
//! use nalgebra::Vector3;
//! use tangent::collision::Scene;
//! use tangent::planner::{MoveRequest, Planner, PlanStatus};
//! use tangent::robot::Robot;
//! let robot = Robot::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/ur5e/ur5e.urdf"))?;
//! let chain = robot.chain("base_link", "tool0")?;
//! let planner = Planner::new(robot, chain, None, Scene::empty(), &Default::default())?;
//! let q0 = vec![0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
//! let start = planner.chain().fk(&q0)?.translation.vector;
//! let request = MoveRequest::new(q0, start + Vector3::new(-0.25, 0.15, -0.1));
//! let result = planner.plan(&request)?;
//! assert_eq!(result.status, PlanStatus::Ok);
//! assert!(result.collision.as_ref().is_some_and(|c| c.is_clear()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod leg;
pub mod search;

pub use leg::{plan_leg, Leg, LegOutcome, Rbar};
pub use search::{SearchOptions, SearchProgress, SearchReport};

use crate::collision::{
    check_path, CollisionError, CollisionModel, ModelOptions, PathCheckOptions, PathReport, Scene,
    Srdf,
};
use crate::error::RobotError;
use crate::robot::motion::{JointTrajectory, LimitReport, Orientation, Violation};
use crate::robot::rbar::RbarOptions;
use crate::robot::{Chain, Robot};
pub use crate::timing::uniform_times;
use crate::timing::{TimedSample, TimingError, TimingMode};
use nalgebra::Vector3;
use thiserror::Error;

/// Why a plan request was rejected.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PlannerError {
    /// The robot model or its kinematics rejected the input.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// The collision layer rejected the input.
    #[error(transparent)]
    Collision(#[from] CollisionError),
    /// The re-timing rejected its input.
    #[error(transparent)]
    Timing(#[from] TimingError),
    /// A request field is out of range.
    #[error("{field} is invalid: {message}")]
    InvalidRequest {
        /// The field.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
}

impl PlannerError {
    /// A short machine-readable name of the error kind.
    pub fn kind(&self) -> &'static str {
        match self {
            PlannerError::Robot(e) => e.kind(),
            PlannerError::Collision(e) => e.kind(),
            PlannerError::Timing(_) => "invalid_timing",
            PlannerError::InvalidRequest { .. } => "invalid_request",
        }
    }
}

/// One move to plan.
#[derive(Debug, Clone)]
pub struct MoveRequest {
    /// Start joint configuration.
    pub q0: Vec<f64>,
    /// Start velocity of the tip (base frame, m/s).
    pub v0: Vector3<f64>,
    /// Goal position of the tip (base frame, m).
    pub goal: Vector3<f64>,
    /// How the tip's orientation moves.
    pub orientation: Orientation,
    /// The acceleration bound.
    pub rbar: Rbar,
    /// The law's timing, or the fastest along its path within the joint
    /// limits and the tip bound (the fixed `rbar`, or the automatic one's
    /// cap).
    pub timing: TimingMode,
    /// Output sample rate (Hz).
    pub rate_hz: f64,
    /// Clearance below which anything is a contact (m).
    pub padding: f64,
    /// The detour search.
    pub search: SearchOptions,
}

impl MoveRequest {
    /// A move from rest at `q0` to `goal`, orientation held, `rbar` from the
    /// joint limits, sampled at 1 kHz, no padding, search on.
    pub fn new(q0: Vec<f64>, goal: Vector3<f64>) -> MoveRequest {
        MoveRequest {
            q0,
            v0: Vector3::zeros(),
            goal,
            orientation: Orientation::Hold,
            rbar: Rbar::Auto,
            timing: TimingMode::Optimal,
            rate_hz: 1000.0,
            padding: 0.0,
            search: SearchOptions::default(),
        }
    }
}

/// The outcome of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PlanStatus {
    /// Collision-free and within every joint limit.
    Ok,
    /// Every path tried collides (the direct one and any detour).
    Collision,
    /// The move violates a joint limit at the requested bound, or no bound
    /// keeps it within the limits.
    Limits,
    /// The tip cannot follow the move (goal out of reach, or a singularity
    /// on the way) and no detour was found.
    Unreachable,
}

impl PlanStatus {
    /// `"ok"`, `"collision"`, `"limits"` or `"unreachable"`.
    pub fn name(self) -> &'static str {
        match self {
            PlanStatus::Ok => "ok",
            PlanStatus::Collision => "collision",
            PlanStatus::Limits => "limits",
            PlanStatus::Unreachable => "unreachable",
        }
    }
}

/// How the returned path was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Method {
    /// The direct minimum-time move.
    Direct,
    /// A detour through via points (rest at each).
    Via,
}

impl Method {
    /// `"direct"` or `"via"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Direct => "direct",
            Method::Via => "via",
        }
    }
}

/// A tip sample of the plan (base frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipSample {
    /// Time (s).
    pub t: f64,
    /// Position (m).
    pub position: Vector3<f64>,
    /// Velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Acceleration (m/s^2).
    pub acceleration: Vector3<f64>,
}

/// One instant of a [`PlannedPath`] ([`PlannedPath::at`]), in reusable
/// buffers.
#[derive(Debug, Clone, PartialEq)]
pub struct PathSample {
    /// Time (s).
    pub t: f64,
    /// The tip's position, velocity and acceleration (base frame).
    pub tip: [Vector3<f64>; 3],
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    timed: TimedSample,
}

impl PathSample {
    /// Buffers for `dof` joints.
    pub fn new(dof: usize) -> PathSample {
        PathSample {
            t: 0.0,
            tip: [Vector3::zeros(); 3],
            q: vec![0.0; dof],
            qd: vec![0.0; dof],
            qdd: vec![0.0; dof],
            timed: TimedSample::new(dof),
        }
    }
}

/// A planned path: its legs, joint trajectory and checks.
#[derive(Debug, Clone)]
pub struct PlannedPath {
    /// The legs, in order (one for a direct move).
    pub legs: Vec<Leg>,
    /// The whole joint trajectory (legs joined, times from 0).
    pub trajectory: JointTrajectory,
    /// The tip at every sample of `trajectory`.
    pub tip: Vec<TipSample>,
    /// The joint limit check of the whole trajectory.
    pub limits: LimitReport,
    /// The path check of the whole trajectory.
    pub collision: PathReport,
}

impl PlannedPath {
    /// Total duration (s).
    pub fn t_final(&self) -> f64 {
        self.trajectory.times.last().copied().unwrap_or(0.0)
    }

    /// The via points (the goals of every leg but the last).
    pub fn via(&self) -> Vec<Vector3<f64>> {
        let n = self.legs.len();
        self.legs[..n.saturating_sub(1)]
            .iter()
            .map(|l| l.goal)
            .collect()
    }

    /// The path at time `t` (clamped to `[0, T]`) into `out`: the tip
    /// exactly (the leg's law, or its re-timing), the joints exactly on a
    /// re-timed leg and by quintic Hermite interpolation of the samples'
    /// `q, q', q''` on a law leg. O(log n), allocates nothing; `out` must
    /// have been made for this path's joint count ([`PathSample::new`]).
    pub fn at(&self, t: f64, out: &mut PathSample) {
        let t = t.clamp(0.0, self.t_final());
        let mut start = 0.0;
        let last = self.legs.len() - 1;
        for (k, leg) in self.legs.iter().enumerate() {
            let d = leg.t_final();
            if t <= start + d || k == last {
                let local = (t - start).clamp(0.0, d);
                out.t = t;
                match &leg.retimed {
                    Some(r) => {
                        r.at(local, &mut out.timed);
                        let s = &out.timed;
                        out.q.copy_from_slice(&s.q);
                        out.qd.copy_from_slice(&s.qd);
                        out.qdd.copy_from_slice(&s.qdd);
                        out.tip = [s.tip.position, s.tip.velocity, s.tip.acceleration];
                    }
                    None => {
                        leg.trajectory
                            .at(local, &mut out.q, &mut out.qd, &mut out.qdd);
                        out.tip = leg.tip_at(local);
                    }
                }
                return;
            }
            start += d;
        }
    }

    /// `true` when collision-free and within every limit.
    pub fn ok(&self) -> bool {
        self.limits.ok() && self.collision.is_clear()
    }

    /// Writes the samples as CSV: `t`, the tip's `x, y, z, vx, vy, vz, ax,
    /// ay, az` (base frame), then `q:NAME`, `qd:NAME`, `qdd:NAME` per joint.
    pub fn write_csv(&self, mut w: impl std::io::Write) -> std::io::Result<()> {
        let traj = &self.trajectory;
        let mut header: Vec<String> = ["t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for prefix in ["q", "qd", "qdd"] {
            header.extend(traj.joint_names.iter().map(|n| format!("{prefix}:{n}")));
        }
        writeln!(w, "{}", header.join(","))?;
        for (i, tip) in self.tip.iter().enumerate() {
            write!(w, "{}", tip.t)?;
            for v in tip
                .position
                .iter()
                .chain(tip.velocity.iter())
                .chain(tip.acceleration.iter())
                .chain(traj.q_at(i))
                .chain(traj.qd_at(i))
                .chain(traj.qdd_at(i))
            {
                write!(w, ",{v}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    }
}

/// The result of [`Planner::plan`].
#[derive(Debug, Clone)]
pub struct PlanResult {
    /// The outcome.
    pub status: PlanStatus,
    /// How `path` was found.
    pub method: Method,
    /// The returned path: collision-free and within limits when `status` is
    /// `Ok`; otherwise the direct move, when it could be followed.
    pub path: Option<PlannedPath>,
    /// The direct move's path check, when a detour was needed (its
    /// `first_contact` says where the direct move collides).
    pub direct_collision: Option<PathReport>,
    /// The limit that binds just above the chosen bound (auto `rbar`,
    /// direct move).
    pub binding: Option<Violation>,
    /// The detour search, when it ran.
    pub search: Option<SearchReport>,
    /// Why the plan is not `Ok`, in words (`None` when it is).
    pub reason: Option<String>,
    /// Shortcut to the returned path's joint limit check.
    pub limits: Option<LimitReport>,
    /// Shortcut to the returned path's collision check.
    pub collision: Option<PathReport>,
}

/// The planner: a robot, its chain, its collision model and a scene.
#[derive(Debug, Clone)]
pub struct Planner {
    robot: Robot,
    chain: Chain,
    model: CollisionModel,
    scene: Scene,
}

impl Planner {
    /// Builds the planner: the collision geometry of `robot` around `chain`,
    /// with the pairs `srdf` disables, against `scene`.
    pub fn new(
        robot: Robot,
        chain: Chain,
        srdf: Option<&Srdf>,
        scene: Scene,
        options: &ModelOptions,
    ) -> Result<Planner, PlannerError> {
        let mut model = CollisionModel::new(&robot, &chain, options)?;
        if let Some(s) = srdf {
            model.disable_pairs(&s.pairs())?;
        }
        Ok(Planner {
            robot,
            chain,
            model,
            scene,
        })
    }

    /// The robot model.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The collision model.
    pub fn model(&self) -> &CollisionModel {
        &self.model
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Plans `request`; see the module documentation.
    pub fn plan(&self, request: &MoveRequest) -> Result<PlanResult, PlannerError> {
        self.plan_with_progress(request, &mut |_| {})
    }

    /// [`Planner::plan`] that reports the search's progress to `progress`
    /// (called after every candidate).
    pub fn plan_with_progress(
        &self,
        request: &MoveRequest,
        progress: &mut dyn FnMut(&SearchProgress),
    ) -> Result<PlanResult, PlannerError> {
        self.validate(request)?;
        let direct = plan_leg(
            &self.chain,
            &request.q0,
            &request.v0,
            &request.goal,
            request.orientation,
            request.rbar,
            request.rate_hz,
        )?;
        let mut result = PlanResult {
            status: PlanStatus::Ok,
            method: Method::Direct,
            path: None,
            direct_collision: None,
            binding: None,
            search: None,
            reason: None,
            limits: None,
            collision: None,
        };
        let mut law_direct = None;
        let direct_contact = match direct {
            LegOutcome::NoFeasibleRbar(why) => {
                result.status = PlanStatus::Limits;
                result.reason = Some(format!(
                    "no rbar keeps the direct move within the joint limits: {why}"
                ));
                return Ok(result);
            }
            LegOutcome::Unreachable(why) => {
                result.status = PlanStatus::Unreachable;
                result.reason = Some(format!("the direct move cannot be followed: {why}"));
                None
            }
            LegOutcome::Planned(leg) => {
                result.binding = leg.binding.clone();
                // The search starts from the law's direct path whatever the
                // timing, so that it finds the same detour.
                let mut timed = (*leg).clone();
                self.retime_leg(&mut timed, request)?;
                let path = if timed.retimed.is_some() {
                    if request.search.enabled {
                        law_direct = Some(self.join(vec![*leg], request.padding)?);
                    }
                    self.join(vec![timed], request.padding)?
                } else {
                    self.join(vec![*leg], request.padding)?
                };
                let ok = path.ok();
                let limits_ok = path.limits.ok();
                let collision = path.collision.clone();
                result.limits = Some(path.limits.clone());
                result.collision = Some(collision.clone());
                result.path = Some(path);
                if ok {
                    return Ok(result);
                }
                if !limits_ok {
                    result.status = PlanStatus::Limits;
                    result.reason = result
                        .limits
                        .as_ref()
                        .and_then(|l| l.first_violation.as_ref())
                        .map(|v| format!("the direct move violates a joint limit: {v}"));
                    if collision.is_clear() {
                        return Ok(result);
                    }
                }
                result.status = PlanStatus::Collision;
                if limits_ok {
                    result.reason = collision.first_contact.as_ref().map(|c| {
                        format!(
                            "the direct move touches {} `{}` with `{}` at t = {} s",
                            c.with.kind(),
                            c.with.name(),
                            c.link,
                            c.t
                        )
                    });
                }
                Some(collision)
            }
        };
        if !request.search.enabled {
            return Ok(result);
        }
        let (found, report) = search::search(
            self,
            request,
            law_direct
                .as_ref()
                .map(|p| &p.collision)
                .or(direct_contact.as_ref()),
            law_direct.as_ref().or(result.path.as_ref()),
            progress,
        )?;
        result.search = Some(report);
        result.direct_collision = direct_contact;
        // The search ranks candidates by the law's timing, which holds the
        // limits at the automatic bound; the found path is re-timed at the
        // end (re-timing keeps the path, and so the collision result).
        let found = match found {
            Some(path) if request.timing == TimingMode::Optimal => {
                let mut legs = path.legs;
                for leg in &mut legs {
                    self.retime_leg(leg, request)?;
                }
                Some(self.join(legs, request.padding)?)
            }
            other => other,
        };
        if let Some(path) = found {
            result.status = PlanStatus::Ok;
            result.method = Method::Via;
            result.reason = None;
            result.binding = None;
            result.limits = Some(path.limits.clone());
            result.collision = Some(path.collision.clone());
            result.path = Some(path);
        } else if let Some(r) = result.reason.as_mut() {
            r.push_str("; no collision-free detour found within the search budget");
        }
        Ok(result)
    }

    /// Re-times `leg` when the request asks for the optimal timing.
    fn retime_leg(&self, leg: &mut Leg, request: &MoveRequest) -> Result<(), PlannerError> {
        if request.timing == TimingMode::Optimal {
            let tip_bound = match request.rbar {
                Rbar::Fixed(r) => r,
                auto => auto.cap().unwrap_or(f64::INFINITY),
            };
            leg::retime_leg(&self.chain, leg, tip_bound, request.rate_hz)?;
        }
        Ok(())
    }

    /// Joins legs into one path (times from 0, the joints between legs at
    /// rest) and checks it.
    pub(crate) fn join(&self, legs: Vec<Leg>, padding: f64) -> Result<PlannedPath, PlannerError> {
        let first = &legs[0].trajectory;
        let n = first.dof();
        let samples = legs.iter().map(|l| l.trajectory.len()).sum();
        let mut trajectory = JointTrajectory::with_capacity(first.joint_names.clone(), samples);
        let mut tip = Vec::new();
        let mut offset = 0.0;
        for (k, leg) in legs.iter().enumerate() {
            let t = &leg.trajectory;
            let skip = usize::from(k > 0); // the join sample is the last one of the leg before
            for i in skip..t.len() {
                let local = t.times[i];
                let [position, velocity, acceleration] = leg.tip_at(local);
                tip.push(TipSample {
                    t: offset + local,
                    position,
                    velocity,
                    acceleration,
                });
                trajectory.times.push(offset + local);
            }
            trajectory.q.extend_from_slice(&t.q[skip * n..]);
            trajectory.qd.extend_from_slice(&t.qd[skip * n..]);
            trajectory.qdd.extend_from_slice(&t.qdd[skip * n..]);
            trajectory.max_position_error = trajectory.max_position_error.max(t.max_position_error);
            trajectory.max_orientation_error = trajectory
                .max_orientation_error
                .max(t.max_orientation_error);
            trajectory.newton_steps += t.newton_steps;
            offset += t.times.last().copied().unwrap_or(0.0);
        }
        let limits = trajectory.check_limits(&self.chain);
        let collision = self.check(&trajectory, padding)?;
        Ok(PlannedPath {
            legs,
            trajectory,
            tip,
            limits,
            collision,
        })
    }

    /// The path check of a joint trajectory against the scene and the robot.
    pub fn check(
        &self,
        trajectory: &JointTrajectory,
        padding: f64,
    ) -> Result<PathReport, PlannerError> {
        let options = PathCheckOptions {
            padding,
            ..PathCheckOptions::default()
        };
        Ok(check_path(
            &self.model,
            &self.scene,
            &self.chain,
            trajectory,
            &options,
        )?)
    }

    /// The smallest clearance (scene and self-collision pairs) at up to
    /// `max_points` samples of `trajectory`: `(t, distance)`, for plots
    /// ([`crate::collision::clearance_profile`]).
    pub fn clearance_profile(
        &self,
        trajectory: &JointTrajectory,
        max_points: usize,
    ) -> Vec<(f64, f64)> {
        crate::collision::clearance_profile(
            &self.model,
            &self.scene,
            &self.chain,
            trajectory,
            PathCheckOptions::default().self_collision,
            max_points,
        )
    }

    /// Checks a request without planning: what [`Planner::plan`] rejects
    /// with an `Err`, this rejects too.
    pub fn validate(&self, r: &MoveRequest) -> Result<(), PlannerError> {
        self.chain.check_joints("q0", &r.q0)?;
        let bad = |field, message: String| Err(PlannerError::InvalidRequest { field, message });
        if !r.goal.iter().all(|v| v.is_finite()) {
            return bad("goal", format!("not finite: {:?}", r.goal.as_slice()));
        }
        if !r.v0.iter().all(|v| v.is_finite()) {
            return bad("v0", format!("not finite: {:?}", r.v0.as_slice()));
        }
        if !(r.rate_hz > 0.0 && r.rate_hz <= 1e6) {
            return bad(
                "rate_hz",
                format!("must be in (0, 1e6] Hz, got {}", r.rate_hz),
            );
        }
        if !(r.padding >= 0.0 && r.padding.is_finite()) {
            return bad(
                "padding",
                format!("must be non-negative and finite, got {}", r.padding),
            );
        }
        match r.rbar {
            Rbar::Fixed(v) if !(v > 0.0 && v.is_finite()) => {
                return bad("rbar", format!("must be positive and finite, got {v}"));
            }
            Rbar::AtMost(v) if !(v >= RbarOptions::default().lowest && v.is_finite()) => {
                return bad(
                    "rbar_max",
                    format!(
                        "must be finite and at least {:e} m/s^2, got {v}",
                        RbarOptions::default().lowest
                    ),
                );
            }
            _ => {}
        }
        if !(r.search.budget_ms > 0.0 && r.search.budget_ms.is_finite()) {
            return bad(
                "search.budget_ms",
                format!("must be positive, got {}", r.search.budget_ms),
            );
        }
        Ok(())
    }
}
