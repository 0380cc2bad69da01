//! `tangent plan PLAN.json`: the whole chain from one plan file, and the
//! JSON of collision reports shared with `tangent move --scene`.

use super::robot::{report_json, violation_json};
use super::{CliError, EXIT_OK, EXIT_RECORD_ERRORS};
use crate::collision::{Clearance, Contact, PathReport};
use crate::format::plan::PlanFile;
use crate::planner::{PlanResult, PlanStatus};
use crate::timing::TimingMode;
use serde_json::{json, Value};
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// A contact as JSON.
pub(super) fn contact_json(c: &Contact) -> Value {
    json!({"t": c.t, "link": c.link, "with": c.with.name(), "with_kind": c.with.kind(), "depth": c.depth})
}

/// A clearance as JSON.
pub(super) fn clearance_json(c: &Clearance) -> Value {
    json!({"min": c.min, "t": c.t, "link": c.link, "with": c.with.name(), "with_kind": c.with.kind(), "lower_bound": c.lower_bound})
}

/// A path check as JSON.
pub(super) fn collision_json(r: &PathReport) -> Value {
    json!({
        "status": r.status.name(),
        "collision_free": r.is_clear(),
        "first_contact": r.first_contact.as_ref().map(contact_json),
        "clearance": r.clearance.as_ref().map(clearance_json),
        "distance_queries": r.queries,
    })
}

/// The report of a plan.
fn report(result: &PlanResult, timing: TimingMode, csv: Option<&Path>, elapsed_ms: f64) -> Value {
    let path = result.path.as_ref();
    let names: Vec<String> = path.map_or(Vec::new(), |p| p.trajectory.joint_names.clone());
    let collision = result.collision.as_ref();
    let first_contact = result
        .direct_collision
        .as_ref()
        .or(collision)
        .and_then(|c| c.first_contact.as_ref())
        .map(contact_json);
    json!({
        "status": result.status.name(),
        "collision_free": collision.is_some_and(PathReport::is_clear),
        "T": path.map(|p| p.t_final()),
        "rbar": path.map(|p| p.legs.iter().map(|l| l.rbar).fold(0.0, f64::max)),
        "method": result.method.name(),
        "via": path.map_or(Vec::new(), |p| p.via().iter().map(|v| v.as_slice().to_vec()).collect::<Vec<_>>()),
        "timing": timing.name(),
        "T_law": path.map(|p| p.legs.iter().map(|l| l.plan.t_final()).sum::<f64>()),
        "legs": path.map_or(Vec::new(), |p| p.legs.iter().map(|l| json!({
            "goal": l.goal.as_slice(), "T": l.t_final(), "T_law": l.plan.t_final(), "rbar": l.rbar,
            "tip_bound": l.tip_bound(),
            "retimed": l.retimed.is_some(),
            "binding": l.retimed.as_ref().map(|r| r.bindings().iter().map(|b| json!({
                "constraint": b.constraint.kind(), "joint": b.constraint.joint().map(|j| names[j].clone()),
                "s": b.s, "t": b.t,
            })).collect::<Vec<_>>()),
        })).collect::<Vec<_>>()),
        "clearance": collision.and_then(|c| c.clearance.as_ref()).map(clearance_json),
        "first_contact": first_contact,
        "limits": result.limits.as_ref().map(report_json),
        "binding_above_rbar": result.binding.as_ref().map(violation_json),
        "samples": path.map(|p| p.trajectory.len()),
        "max_position_error": path.map(|p| p.trajectory.max_position_error),
        "search": result.search.as_ref().map(|s| json!({
            "candidates": s.candidates, "feasible": s.feasible, "elapsed_ms": s.elapsed_ms,
            "found_by": s.found_by, "budget_exhausted": s.budget_exhausted, "stops_at_via": s.stops_at_via,
        })),
        "reason": result.reason,
        "planning_ms": elapsed_ms,
        "trajectory_csv": csv.map(|p| p.display().to_string()),
    })
}

/// `tangent plan`: reads the plan file, plans, writes the CSV and prints
/// the report. Exit status 0 for a collision-free plan within the limits,
/// 1 when none was found.
pub(super) fn run(file: &Path, out: Option<&Path>, ros: Option<&Path>) -> Result<u8, CliError> {
    let clock = Instant::now();
    let plan = PlanFile::read(file)?;
    for path in [out, ros].into_iter().flatten() {
        super::check_writable(path)?;
    }
    let planner = plan.planner()?;
    super::robot::warn_about(&plan.robot, planner.robot());
    planner.validate(&plan.request)?;
    if plan.request.rbar == crate::planner::Rbar::Auto {
        super::robot::warn_velocity_only(
            &plan.robot,
            planner.chain(),
            "\"joint_accel\" or \"rbar_max\"",
        );
    }
    let mut last = Instant::now();
    let mut progress = |p: &crate::planner::SearchProgress| {
        if last.elapsed().as_millis() >= 500 {
            last = Instant::now();
            eprintln!(
                "tangent: searching for a detour: {} candidates in {:.0} ms, best T = {}",
                p.candidates,
                p.elapsed_ms,
                p.best_t
                    .map_or("none yet".to_string(), |t| format!("{t:.4} s"))
            );
        }
    };
    let result = planner.plan_with_progress(&plan.request, &mut progress)?;
    let written = match (out, result.path.as_ref()) {
        (Some(path), Some(p)) => {
            super::write_file(path, |w| p.write_csv(w))?;
            Some(path)
        }
        _ => None,
    };
    let ros_written = match (ros, result.path.as_ref()) {
        (Some(path), Some(p)) => {
            super::write_ros_json(path, &p.trajectory, planner.chain().base())?;
            Some(path)
        }
        _ => None,
    };
    let mut value = report(
        &result,
        plan.request.timing,
        written,
        clock.elapsed().as_secs_f64() * 1e3,
    );
    value["trajectory_ros_json"] = json!(ros_written.map(|p| p.display().to_string()));
    let mut w = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut w, &value).map_err(std::io::Error::from)?;
    writeln!(w)?;
    Ok(if result.status == PlanStatus::Ok {
        EXIT_OK
    } else {
        EXIT_RECORD_ERRORS
    })
}

/// `tangent stream`: plans the file's move and writes one JSON line per
/// sample as it is computed (O(1) a sample, [`PlannedPath::at`]), paced
/// to the wall clock with `realtime`. Exit status 1, with nothing written,
/// when the plan is not ok; a reader that closes the stream ends it.
///
/// [`PlannedPath::at`]: crate::planner::PlannedPath::at
pub(super) fn stream(file: &Path, rate: Option<f64>, realtime: bool) -> Result<u8, CliError> {
    let plan = PlanFile::read(file)?;
    let rate = rate.unwrap_or(plan.request.rate_hz);
    if !(rate > 0.0 && rate.is_finite() && rate <= 1e6) {
        return Err(CliError::Argument(format!(
            "--rate must be in (0, 1e6] Hz, got {rate}"
        )));
    }
    let planner = plan.planner()?;
    super::robot::warn_about(&plan.robot, planner.robot());
    let result = planner.plan(&plan.request)?;
    let path = match (&result.path, result.status) {
        (Some(p), PlanStatus::Ok) => p,
        _ => {
            return Err(CliError::Infeasible(format!(
                "the plan is {}: {}",
                result.status.name(),
                result.reason.as_deref().unwrap_or("no path")
            )))
        }
    };
    let times = crate::planner::uniform_times(path.t_final(), rate).ok_or_else(|| {
        CliError::Argument(format!(
            "more than 1e9 samples at {rate} Hz over {} s: lower --rate",
            path.t_final()
        ))
    })?;
    let mut sample = crate::planner::PathSample::new(planner.chain().dof());
    let stdout = std::io::stdout();
    let mut w = std::io::BufWriter::new(stdout.lock());
    let start = Instant::now();
    let mut line = String::with_capacity(512);
    for &t in &times {
        path.at(t, &mut sample);
        line.clear();
        sample_json(&sample, &mut line);
        if realtime {
            let due = std::time::Duration::from_secs_f64(t);
            if let Some(wait) = due.checked_sub(start.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        let wrote =
            w.write_all(line.as_bytes())
                .and_then(|_| if realtime { w.flush() } else { Ok(()) });
        match wrote {
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => return Ok(EXIT_OK),
            other => other?,
        }
    }
    match w.flush() {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(EXIT_OK),
        other => other.map(|_| EXIT_OK).map_err(CliError::from),
    }
}

/// One sample as a JSON line (shortest round-trip numbers).
fn sample_json(s: &crate::planner::PathSample, out: &mut String) {
    use std::fmt::Write as _;
    let list = |out: &mut String, key: &str, v: &mut dyn Iterator<Item = f64>| {
        let _ = write!(out, ",\"{key}\":[");
        for (i, x) in v.enumerate() {
            let _ = write!(out, "{}{x:?}", if i > 0 { "," } else { "" });
        }
        out.push(']');
    };
    let _ = write!(out, "{{\"t\":{:?}", s.t);
    list(out, "position", &mut s.tip[0].iter().copied());
    list(out, "velocity", &mut s.tip[1].iter().copied());
    list(out, "acceleration", &mut s.tip[2].iter().copied());
    list(out, "q", &mut s.q.iter().copied());
    list(out, "qd", &mut s.qd.iter().copied());
    list(out, "qdd", &mut s.qdd.iter().copied());
    out.push_str("}\n");
}

/// `tangent plan --batch`: every non-blank line of `file` is a plan file
/// (paths relative to `file`'s folder, an optional `"id"` echoed), planned
/// on `threads` workers; one report line each, in input order, with
/// `"line"` and `"id"`; a bad line is an error record. Lines are read in
/// chunks, so memory stays bounded however long the file. A progress bar
/// goes to stderr when it is a terminal. Exit status 1 when a line is an
/// error or its plan is not ok.
pub(super) fn batch(file: &Path, threads: Option<usize>) -> Result<u8, CliError> {
    let threads = super::lines::thread_count(threads)?;
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "tangent: {spinner} {pos} plans, {per_sec}, {elapsed}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
    );
    let code = super::lines::run_lines(Some(file), threads, |line, text| {
        let answer = batch_line(file, line, text);
        bar.inc(1);
        answer
    });
    bar.finish_and_clear();
    code
}

/// One line of a batch: its report, or an error record.
fn batch_line(file: &Path, line: usize, text: &str) -> (String, bool) {
    use crate::format::{error_line, Id};
    #[derive(serde::Deserialize)]
    struct WithId {
        id: Option<Id>,
    }
    let id = serde_json::from_str::<WithId>(text).ok().and_then(|w| w.id);
    let mut value: Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(e) => return (error_line(id, line, "invalid_json", e.to_string()), true),
    };
    if let Some(obj) = value.as_object_mut() {
        obj.remove("id");
    }
    let clock = Instant::now();
    let planned = PlanFile::from_value(&value, file).and_then(|p| {
        let planner = p.planner()?;
        let result = planner
            .plan(&p.request)
            .map_err(|e| crate::format::FileError::Planner {
                path: file.to_path_buf(),
                source: e,
            })?;
        Ok((p.request.timing, result))
    });
    match planned {
        Err(e) => (error_line(id, line, "invalid_plan", e.to_string()), true),
        Ok((timing, result)) => {
            let mut report = report(&result, timing, None, clock.elapsed().as_secs_f64() * 1e3);
            if let Some(obj) = report.as_object_mut() {
                obj.remove("trajectory_csv");
            }
            let ok = result.status == PlanStatus::Ok;
            // The id as the very text it was given, then the line number.
            match serde_json::to_string(&report) {
                Ok(body) => {
                    let id = id.as_ref().map_or("null", |i| i.get());
                    (format!("{{\"id\":{id},\"line\":{line},{}", &body[1..]), !ok)
                }
                Err(e) => (
                    error_line(id, line, "non_finite_result", e.to_string()),
                    true,
                ),
            }
        }
    }
}
