//! `tangent robot info`, `tangent fk`, `tangent ik` and `tangent move`: the
//! robot commands. `fk` and `ik` stream JSON lines like `tangent solve`: a
//! bad line yields an error record and the rest goes on.

use super::{CliError, EXIT_OK, EXIT_RECORD_ERRORS};
use crate::collision::srdf::{generate, Srdf, SrdfOptions};
use crate::collision::{
    check_path, CollisionModel, MeshMode, ModelOptions, PathCheckOptions, PathReport,
};
use crate::format::{error_line, parse_fk, parse_ik, result_line, JointsRecord, PoseRecord};
use crate::robot::ik::{self, IkOptions, IkStatus, Target};
use crate::robot::motion::{follow, JointTrajectory, LimitReport, Orientation, Violation};
use crate::robot::rbar::{max_rbar, RbarOptions};
use crate::robot::workspace::WorkspaceOptions;
use crate::robot::{Chain, LoadOptions, Robot, Workspace};
use crate::timing::{
    retime, Constraint, RetimeOptions, Retimed, TimingLimits, TimingMode, TimingStatus,
};
use crate::tolerances;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::{json, Value};
use std::io::Write;
use std::path::Path;

/// Prints the model's load warnings on stderr, one line each.
pub fn warn_about(urdf: &Path, robot: &Robot) {
    for w in &robot.warnings {
        eprintln!("tangent: warning: {}: {w}", urdf.display());
    }
}

/// Warns when an automatic `rbar` is bound by velocity limits alone (no
/// joint of `chain` has an acceleration limit); `fix` names the options
/// that would bind it.
pub(super) fn warn_velocity_only(urdf: &Path, chain: &Chain, fix: &str) {
    if !chain.has_acceleration_limits() {
        eprintln!(
            "tangent: warning: {}: no joint from `{}` to `{}` has an acceleration limit: the automatic rbar is bound by velocity limits alone (up to {} m/s^2); give {fix}",
            urdf.display(),
            chain.base(),
            chain.tip(),
            RbarOptions::default().highest
        );
    }
}

/// Loads the model and the chain from `base` (default: the root) to `tip`
/// (default: the deepest leaf).
pub fn load_chain(
    urdf: &Path,
    base: Option<&str>,
    tip: Option<&str>,
    load: &LoadOptions,
) -> Result<(Robot, Chain), CliError> {
    let robot = Robot::from_file_with(urdf, load)?;
    warn_about(urdf, &robot);
    let base = base.unwrap_or(robot.root_name()).to_string();
    let tip = match tip {
        Some(t) => t.to_string(),
        None => robot.default_tip()?.to_string(),
    };
    let chain = robot.chain(&base, &tip)?;
    Ok((robot, chain))
}

fn limits_json(l: &crate::robot::Limits) -> Value {
    // Infinite limits (not given) are written as null.
    let f = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
    json!({
        "lower": f(l.lower), "upper": f(l.upper), "velocity": f(l.velocity),
        "acceleration": f(l.acceleration), "jerk": f(l.jerk), "effort": f(l.effort),
    })
}

/// Most joint updates (samples times joints) `robot info` spends on the
/// workspace estimate: about a minute on one core.
const MAX_WORKSPACE_WORK: f64 = 1e9;

/// `tangent robot info`: the model, its chain and a workspace estimate, as
/// one JSON object.
pub(super) fn info(
    urdf: &Path,
    base: Option<&str>,
    tip: Option<&str>,
    load: &LoadOptions,
    samples: usize,
) -> Result<u8, CliError> {
    let (robot, chain) = load_chain(urdf, base, tip, load)?;
    // The estimate costs one FK a sample (O(dof)) and 24 bytes a sample.
    let work = samples as f64 * chain.dof().max(1) as f64;
    if samples > crate::robot::workspace::MAX_SAMPLES || work > MAX_WORKSPACE_WORK {
        return Err(CliError::Argument(format!(
            "--samples {samples} on a {}-joint chain is {work:.1e} joint updates (limits: {} samples, {MAX_WORKSPACE_WORK:.0e} updates, about a minute); lower --samples",
            chain.dof(),
            crate::robot::workspace::MAX_SAMPLES
        )));
    }
    let ws = Workspace::estimate(
        &chain,
        &WorkspaceOptions {
            samples,
            ..WorkspaceOptions::default()
        },
    )?;
    let joints: Vec<Value> = robot
        .joints
        .iter()
        .map(|j| {
            json!({
                "name": j.name,
                "type": j.kind.name(),
                "parent": robot.links[j.parent].name,
                "child": robot.links[j.child].name,
                "axis": j.axis.as_slice(),
                "limits": limits_json(&j.limits),
            })
        })
        .collect();
    let links: Vec<Value> = robot
        .links
        .iter()
        .map(|l| json!({"name": l.name, "collision_shapes": l.collisions.len()}))
        .collect();
    let out = json!({
        "name": robot.name,
        "root": robot.root_name(),
        "links": links,
        "joints": joints,
        "chain": {
            "base": chain.base(),
            "tip": chain.tip(),
            "dof": chain.dof(),
            "joints": chain.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
        },
        "workspace": {
            "samples": ws.samples,
            "grid_cell": ws.cell,
            "min": ws.min.as_slice(),
            "max": ws.max.as_slice(),
            "max_reach": ws.max_reach,
            "voids": ws.voids.map(|v| json!({
                "first_axis": {"point": v.axis_point.as_slice(), "direction": v.axis_direction.as_slice(), "radius": v.axis_radius},
                "shell": {"center": v.shell_center.as_slice(), "inner_radius": v.inner_radius},
            })),
            "inner_ball": {
                "center": ws.center.as_slice(),
                "radius": ws.radius,
                "plane_normal": ws.normal.map(|n| n.as_slice().to_vec()),
                "coverage": ws.coverage,
                "certified": ws.certified_points > 0,
                "certified_points": ws.certified_points,
                "certification": {
                    "probes": ws.certification.probes,
                    "near_surface": ws.certification.near_surface,
                    "uniform": ws.certification.uniform,
                    "where": "IK reached every point: the ball's points nearest the voids (first axis, shell centre) and 26 on its surface; uniform in its outer tenth; uniform in the ball. The ball is kept clear of the voids.",
                },
            },
        },
    });
    let mut w = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut w, &out).map_err(std::io::Error::from)?;
    writeln!(w)?;
    Ok(EXIT_OK)
}

/// One `tangent fk` line (number `line`).
pub fn fk_line(chain: &Chain, line: usize, text: &str) -> (String, bool) {
    let rec = match parse_fk(text) {
        Ok(r) => r,
        Err((id, e)) => return (error_line(id, line, e.kind(), e.to_string()), true),
    };
    match chain.fk(&rec.q) {
        Ok(pose) => {
            let p = pose.translation.vector;
            let q = pose.rotation.coords; // (x, y, z, w)
            let record = PoseRecord {
                id: rec.id.clone(),
                line,
                position: [p.x, p.y, p.z],
                orientation: [q.x, q.y, q.z, q.w],
            };
            match result_line(&record, rec.id, line) {
                Ok(text) => (text, false),
                Err(error) => (error, true),
            }
        }
        Err(e) => (error_line(rec.id, line, e.kind(), e.to_string()), true),
    }
}

/// One `tangent ik` line (number `line`); a target that does not converge
/// is a result with status `not_converged` and counts as a failure for the
/// exit status.
pub fn ik_line(chain: &Chain, line: usize, text: &str) -> (String, bool) {
    let rec = match parse_ik(text) {
        Ok(r) => r,
        Err((id, e)) => return (error_line(id, line, e.kind(), e.to_string()), true),
    };
    let fail = |kind, message: String| (error_line(rec.id.clone(), line, kind, message), true);
    let [x, y, z] = match rec.position.as_slice() {
        [x, y, z] => [*x, *y, *z],
        other => {
            return fail(
                "invalid_field",
                format!(
                    "field \"position\": expected 3 numbers, got {}",
                    other.len()
                ),
            )
        }
    };
    let target = match &rec.orientation {
        None => Target::Position(Vector3::new(x, y, z)),
        Some(o) => match unit_quaternion(o) {
            Ok(q) => Target::Pose(Isometry3::from_parts(Translation3::new(x, y, z), q)),
            Err(m) => return fail("invalid_field", format!("field \"orientation\": {m}")),
        },
    };
    match ik::solve(chain, &target, rec.seed.as_deref(), &IkOptions::default()) {
        Ok(sol) => {
            let record = JointsRecord {
                id: rec.id.clone(),
                line,
                q: sol.q,
                status: sol.status.name(),
                position_error: sol.position_error,
                orientation_error: sol.orientation_error,
                iterations: sol.iterations,
            };
            match result_line(&record, rec.id.clone(), line) {
                Ok(text) => (text, sol.status != IkStatus::Converged),
                Err(error) => (error, true),
            }
        }
        Err(e) => fail(e.kind(), e.to_string()),
    }
}

/// A unit quaternion from `[x, y, z, w]` at any finite nonzero scale
/// (scaled by its largest component before normalising, so neither tiny
/// nor huge components under- or overflow); zero or non-finite is an error.
pub(crate) fn unit_quaternion(o: &[f64]) -> Result<UnitQuaternion<f64>, String> {
    match o {
        [x, y, z, w] => {
            let m = [x, y, z, w].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if !(m.is_finite() && m > 0.0) {
                return Err(format!("not a rotation: [{x}, {y}, {z}, {w}]"));
            }
            let q = Quaternion::new(w / m, x / m, y / m, z / m);
            Ok(UnitQuaternion::from_quaternion(q))
        }
        other => Err(format!(
            "expected 4 numbers [x, y, z, w], got {}",
            other.len()
        )),
    }
}

/// `tangent fk` and `tangent ik`: loads the chain, then streams `line_fn`
/// over the input.
pub(super) fn stream_chain(
    urdf: &Path,
    base: Option<&str>,
    tip: Option<&str>,
    load: &LoadOptions,
    file: Option<&Path>,
    threads: Option<usize>,
    line_fn: fn(&Chain, usize, &str) -> (String, bool),
) -> Result<u8, CliError> {
    let threads = super::lines::thread_count(threads)?;
    let (_, chain) = load_chain(urdf, base, tip, load)?;
    super::lines::run_lines(file, threads, |n, text| line_fn(&chain, n, text))
}

/// Arguments of `tangent move`.
#[derive(Debug, Clone)]
pub struct MoveArgs<'a> {
    /// The URDF.
    pub urdf: &'a Path,
    /// Base link.
    pub base: Option<&'a str>,
    /// Tip link.
    pub tip: Option<&'a str>,
    /// How the URDF is loaded.
    pub load: LoadOptions,
    /// Start configuration.
    pub q0: &'a [f64],
    /// Goal position of the tip (base frame).
    pub goal: &'a [f64],
    /// Start velocity of the tip.
    pub v0: Option<&'a [f64]>,
    /// Acceleration bound; `None` finds the largest within the joint limits.
    pub rbar: Option<f64>,
    /// Joint acceleration limits replacing the URDF's (one, or one per joint).
    pub joint_accel: Option<&'a [f64]>,
    /// The largest automatic bound (and the tip bound of an optimal timing
    /// with an automatic `rbar`).
    pub rbar_max: Option<f64>,
    /// The law's timing, or the fastest along its path.
    pub timing: TimingMode,
    /// Sample rate (Hz).
    pub rate: f64,
    /// Leave the orientation free.
    pub free: bool,
    /// Goal orientation (x, y, z, w); `None` holds the start orientation.
    pub orientation: Option<&'a [f64]>,
    /// CSV output for the joint trajectory.
    pub out: Option<&'a Path>,
    /// ROS `JointTrajectory` JSON output.
    pub ros_json: Option<&'a Path>,
    /// Scene file to check the move against.
    pub scene: Option<&'a Path>,
    /// Contact padding (m) for the scene check.
    pub padding: f64,
}

fn vec3(field: &str, v: &[f64]) -> Result<Vector3<f64>, CliError> {
    match v {
        [x, y, z] => match v.iter().position(|c| !c.is_finite()) {
            Some(i) => Err(CliError::Argument(format!(
                "--{field}: component {i} must be finite, got {}",
                v[i]
            ))),
            None => Ok(Vector3::new(*x, *y, *z)),
        },
        _ => Err(CliError::Argument(format!(
            "--{field} needs 3 comma-separated numbers, got {}",
            v.len()
        ))),
    }
}

pub(super) fn violation_json(v: &Violation) -> Value {
    json!({"t": v.t, "joint": v.name, "limit_kind": v.kind.name(), "value": v.value, "limit": v.limit})
}

pub(super) fn report_json(r: &LimitReport) -> Value {
    json!({
        "ok": r.ok(),
        "first_violation": r.first_violation.as_ref().map(violation_json),
        "peak": r.peak.as_ref().map(|(v, ratio)| {
            let mut j = violation_json(v);
            j["ratio"] = json!(ratio);
            j
        }),
    })
}

/// `tangent move`: plans a move of the tip, follows it in joint space and
/// checks the joint limits; prints a JSON summary and writes the joint
/// trajectory as CSV. Exit status 1 when a limit is violated.
pub(super) fn run_move(a: &MoveArgs) -> Result<u8, CliError> {
    if !(a.rate > 0.0 && a.rate.is_finite() && a.rate <= 1e6) {
        return Err(CliError::Argument(format!(
            "--rate must be in (0, 1e6] Hz, got {}",
            a.rate
        )));
    }
    for path in [a.out, a.ros_json].into_iter().flatten() {
        super::check_writable(path)?;
    }
    let (robot, mut chain) = load_chain(a.urdf, a.base, a.tip, &a.load)?;
    chain.check_joints("--q0", a.q0)?;
    if let Some(limits) = a.joint_accel {
        chain.set_acceleration_limits(limits).map_err(|e| {
            CliError::Argument(match e {
                crate::RobotError::JointCount { got, expected, .. } => format!(
                    "--joint-accel has {got} values but the chain has {expected} joints (give one for all, or one per joint)"
                ),
                crate::RobotError::InvalidValue { index, value, .. } => format!(
                    "--joint-accel: value {index} must be positive and finite, got {value}"
                ),
                other => format!("--joint-accel: {other}"),
            })
        })?;
    }
    // The search samples at a multiple of the output rate, so every sample
    // of the trajectory written is one it checked.
    let mut rbar_options = RbarOptions {
        output_rate_hz: Some(a.rate),
        ..RbarOptions::default()
    };
    match (a.rbar, a.rbar_max) {
        (Some(_), Some(_)) => {
            return Err(CliError::Argument(
                "--rbar-max caps --rbar auto; it cannot go with a fixed --rbar".into(),
            ))
        }
        (None, Some(m)) if !(m >= rbar_options.lowest && m.is_finite()) => {
            return Err(CliError::Argument(format!(
                "--rbar-max must be finite and at least {:e} m/s^2, got {m}",
                rbar_options.lowest
            )))
        }
        (None, Some(m)) => rbar_options.highest = m,
        (None, None) | (Some(_), None) => {}
    }
    if !(a.padding >= 0.0 && a.padding.is_finite()) {
        return Err(CliError::Argument(format!(
            "--padding must be non-negative and finite, got {}",
            a.padding
        )));
    }
    let scene = match a.scene {
        Some(path) => Some(crate::format::scene::read_scene(path, MeshMode::default())?),
        None => None,
    };
    let goal = vec3("goal", a.goal)?;
    let v0 = a.v0.map_or(Ok(Vector3::zeros()), |v| vec3("v0", v))?;
    let orientation = match (a.free, a.orientation) {
        (true, _) => Orientation::Free,
        (false, None) => Orientation::Hold,
        (false, Some(o)) => Orientation::Slerp(
            unit_quaternion(o).map_err(|m| CliError::Argument(format!("--orientation: {m}")))?,
        ),
    };
    let p0 = chain.fk(a.q0)?.translation.vector;
    if let Some(r) = a.rbar {
        if !(r > 0.0 && r.is_finite()) {
            return Err(CliError::Argument(format!(
                "--rbar must be positive and finite, got {r}"
            )));
        }
    }
    check_reachable(&chain, a.q0, &p0, &goal, orientation)?;
    let (rbar, binding, evaluations) = match a.rbar {
        Some(r) => (r, None, 1),
        None => {
            if a.rbar_max.is_none() {
                warn_velocity_only(a.urdf, &chain, "--joint-accel or --rbar-max");
            }
            let found = max_rbar(&chain, a.q0, &v0, &goal, orientation, &rbar_options)?;
            (found.rbar, found.binding, found.evaluations)
        }
    };
    let plan = crate::solve(&(p0 - goal), &v0, rbar).map_err(|e| match e {
        crate::SolveError::Input(crate::InputError::OutOfRange { .. }) => CliError::Argument(format!(
            "the move from the start to --goal (with --v0) takes a time out of f64's range at rbar {rbar}"
        )),
        crate::SolveError::Input(crate::InputError::NonFinite { .. }) => CliError::Argument(
            "--goal is too far from the start: their difference overflows".into(),
        ),
        other => CliError::Solve(other),
    })?;
    if plan.t_final() * a.rate > 1e8 {
        return Err(CliError::Argument(format!(
            "{} samples requested (T = {} s at {} Hz); lower --rate",
            short(plan.t_final() * a.rate),
            short(plan.t_final()),
            a.rate
        )));
    }
    let law: JointTrajectory = follow(&chain, &plan, &goal, a.q0, orientation, a.rate)?;
    let law_report = law.check_limits(&chain);
    let (traj, report, retiming) = match a.timing {
        TimingMode::Law => (law, law_report, None),
        TimingMode::Optimal => {
            let tip_bound = a.rbar.unwrap_or(rbar_options.highest);
            let timed = optimal_timing(&chain, &plan, &goal, a.q0, orientation, tip_bound, a.rate)?;
            // The law is the fastest timing of its path when it is within
            // the limits and no slower: then it is kept, exactly.
            let keep_law = law_report.ok()
                && timed
                    .retimed
                    .as_ref()
                    .is_none_or(|r| plan.t_final() <= r.t_final);
            match (keep_law, timed.sampled) {
                (false, Some((traj, report))) => (traj, report, Some(timed.summary)),
                (_, _) => {
                    let mut summary = timed.summary;
                    summary["kept_law"] = json!(true);
                    (law, law_report, Some(summary))
                }
            }
        }
    };
    let collision = match &scene {
        Some(scene) => {
            let model = collision_model(&robot, &chain, a.urdf)?;
            let options = PathCheckOptions {
                padding: a.padding,
                ..PathCheckOptions::default()
            };
            Some(check_path(&model, scene, &chain, &traj, &options)?)
        }
        None => None,
    };
    if let Some(path) = a.out {
        super::write_file(path, |w| traj.write_csv(w))?;
    }
    if let Some(path) = a.ros_json {
        super::write_ros_json(path, &traj, chain.base())?;
    }
    let last = traj.len() - 1;
    let summary = json!({
        "robot": a.urdf.display().to_string(),
        "chain": {"base": chain.base(), "tip": chain.tip()},
        "start": p0.as_slice(),
        "goal": goal.as_slice(),
        "rbar": rbar,
        "rbar_from_limits": a.rbar.is_none(),
        "binding_above_rbar": binding.as_ref().map(violation_json),
        "plans_evaluated": evaluations,
        "timing": a.timing.name(),
        "T": traj.times.last().copied().unwrap_or(0.0),
        "T_law": plan.t_final(),
        "retiming": retiming,
        "samples": traj.len(),
        "rate_hz": a.rate,
        "q_final": traj.q_at(last),
        "max_position_error": traj.max_position_error,
        "max_orientation_error": traj.max_orientation_error,
        "limits": report_json(&report),
        "collision": collision.as_ref().map(super::plan::collision_json),
        "trajectory_csv": a.out.map(|p| p.display().to_string()),
        "trajectory_ros_json": a.ros_json.map(|p| p.display().to_string()),
    });
    let mut w = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut w, &summary).map_err(std::io::Error::from)?;
    writeln!(w)?;
    Ok(
        if report.ok() && collision.as_ref().is_none_or(PathReport::is_clear) {
            EXIT_OK
        } else {
            EXIT_RECORD_ERRORS
        },
    )
}

/// An optimal timing of a move: the re-timed path (when the start can be
/// kept), its samples at the output rate with their limit report, and the
/// summary's `retiming` object.
struct Timed {
    retimed: Option<Retimed>,
    sampled: Option<(JointTrajectory, LimitReport)>,
    summary: Value,
}

/// Re-times the path of `plan` within the chain's limits and `tip_bound`,
/// sampled at `rate`.
fn optimal_timing(
    chain: &Chain,
    plan: &crate::Solution<3>,
    goal: &Vector3<f64>,
    q0: &[f64],
    orientation: Orientation,
    tip_bound: f64,
    rate: f64,
) -> Result<Timed, CliError> {
    let limits = TimingLimits::from_chain(chain, tip_bound);
    let options = RetimeOptions::default();
    let r = retime(chain, plan, goal, q0, orientation, &limits, &options)?;
    let mut summary = json!({
        "T": null,
        "tip_bound": tip_bound,
        "stages": r.stages(),
        "error_estimate": r.error_estimate,
        "margin": r.margin,
        "status": "ok",
        "kept_law": false,
    });
    if let TimingStatus::Infeasible {
        x0,
        limit,
        constraint,
    } = r.status
    {
        summary["status"] = json!("infeasible");
        summary["reason"] = json!(format!(
            "the start's speed along the path (s'^2 = {x0}) is above what {} allows there ({limit}): the law's timing is kept",
            constraint_name(chain, constraint)
        ));
        return Ok(Timed {
            retimed: None,
            sampled: None,
            summary,
        });
    }
    let check = r.check(Some(chain), &limits, tolerances::RETIME_CHECK_POINTS);
    summary["T"] = json!(r.t_final);
    summary["check"] = json!({
        "joint_velocity_ratio": check.joint_velocity.0,
        "joint_acceleration_ratio": check.joint_acceleration.0,
        "tip_acceleration_ratio": check.tip_acceleration.0,
        "path_error": check.path_error,
    });
    summary["binding"] = r
        .bindings()
        .iter()
        .map(|b| {
            json!({
                "constraint": b.constraint.kind(),
                "joint": b.constraint.joint().map(|j| chain.joints()[j].name.clone()),
                "s": b.s,
                "t": b.t,
            })
        })
        .collect();
    let sampled = r.sample(rate).map(|(traj, _)| {
        let report = traj.check_limits(chain);
        (traj, report)
    });
    Ok(Timed {
        retimed: Some(r),
        sampled,
        summary,
    })
}

/// A constraint in words, with its joint's name.
fn constraint_name(chain: &Chain, c: Constraint) -> String {
    match c.joint() {
        Some(j) => format!(
            "`{}`'s {}",
            chain.joints()[j].name,
            c.kind().replace('_', " ")
        ),
        None => c.kind().replace('_', " "),
    }
}

/// Four decimal places in [1e-3, 1e6), four significant digits in
/// scientific notation outside.
fn short(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{}", (x * 1e4).round() / 1e4)
    } else {
        format!("{x:.3e}")
    }
}

/// Fails with [`CliError::Infeasible`] when IK finds no configuration with
/// the tip at `goal` (with the orientation the move ends in, unless it is
/// free), reporting how near it came; the path check comes later.
fn check_reachable(
    chain: &Chain,
    q0: &[f64],
    p0: &Vector3<f64>,
    goal: &Vector3<f64>,
    orientation: Orientation,
) -> Result<(), CliError> {
    // IK's rounding grows with the robot's size, not with the goal's
    // distance (a goal far out of reach is still out of reach).
    let size = chain.length_scale().max(p0.norm());
    let options = IkOptions {
        position_tolerance: crate::tolerances::TRACKING_POSITION * size,
        ..IkOptions::default()
    };
    let g = format!(
        "--goal ({}, {}, {})",
        short(goal.x),
        short(goal.y),
        short(goal.z)
    );
    // The goal pose the move ends in (none when the orientation is free);
    // reaching it implies reaching the position, so the position alone is
    // solved only to say which failed.
    let end = match orientation {
        Orientation::Free => None,
        Orientation::Hold => Some(chain.fk(q0)?.rotation),
        Orientation::Slerp(q) => Some(q),
    };
    let posed = match end {
        Some(r) => {
            let pose = Isometry3::from_parts(Translation3::from(*goal), r);
            let s = ik::solve(chain, &Target::Pose(pose), Some(q0), &options)?;
            if s.status == IkStatus::Converged {
                return Ok(());
            }
            Some(s)
        }
        None => None,
    };
    let position = ik::solve(chain, &Target::Position(*goal), Some(q0), &options)?;
    if position.status != IkStatus::Converged {
        // Scaled, so that a goal near f64's largest does not overflow.
        let d = chain.fk(&position.q)?.translation.vector - goal;
        let m = d.amax();
        let distance = if m > 0.0 { m * (d / m).norm() } else { 0.0 };
        return Err(CliError::Infeasible(format!(
            "{g} is out of reach: the nearest tip position found is {} m away",
            short(distance)
        )));
    }
    match posed {
        None => Ok(()),
        Some(posed) => {
            let which = match orientation {
                Orientation::Hold => "the start orientation held",
                _ => "the --orientation asked for",
            };
            Err(CliError::Infeasible(format!(
                "{g} is within reach, but not with {which} (nearest: {} m, {} rad away); try --free-orientation",
                short(posed.position_error),
                short(posed.orientation_error)
            )))
        }
    }
}

/// The collision model of `chain`, with the pairs disabled by the SRDF
/// beside the URDF (same name, `.srdf`) when there is one.
fn collision_model(robot: &Robot, chain: &Chain, urdf: &Path) -> Result<CollisionModel, CliError> {
    let mut model = CollisionModel::new(robot, chain, &ModelOptions::default())?;
    let srdf = urdf.with_extension("srdf");
    if srdf.is_file() {
        model.disable_pairs(&Srdf::from_file(&srdf)?.pairs())?;
    }
    Ok(model)
}

/// `tangent robot srdf`: the disabled self-collision pairs by MoveIt's rules.
pub(super) fn srdf(
    urdf: &Path,
    base: Option<&str>,
    tip: Option<&str>,
    load: &LoadOptions,
    samples: usize,
    seed: u64,
    out: Option<&Path>,
) -> Result<u8, CliError> {
    if samples == 0 {
        return Err(CliError::Argument("--samples must be at least 1".into()));
    }
    let (robot, chain) = load_chain(urdf, base, tip, load)?;
    let model = CollisionModel::new(&robot, &chain, &ModelOptions::default())?;
    let options = SrdfOptions {
        samples,
        seed,
        ..SrdfOptions::default()
    };
    let srdf = generate(&robot.name, &chain, &model, &options)?;
    let mut comments = options.describe();
    comments.push(format!(
        "Chain {} -> {}; {} bodies with collision geometry, {} pairs disabled.",
        chain.base(),
        chain.tip(),
        model.bodies().len(),
        srdf.disabled.len()
    ));
    let text = srdf.to_xml(&comments);
    match out {
        Some(path) => std::fs::write(path, text).map_err(|source| CliError::WriteFile {
            path: path.display().to_string(),
            source,
        })?,
        None => std::io::stdout().lock().write_all(text.as_bytes())?,
    }
    Ok(EXIT_OK)
}
