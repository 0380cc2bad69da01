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
pub(super) fn run(file: &Path, out: Option<&Path>) -> Result<u8, CliError> {
    let clock = Instant::now();
    let plan = PlanFile::read(file)?;
    if let Some(path) = out {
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
    let value = report(
        &result,
        plan.request.timing,
        written,
        clock.elapsed().as_secs_f64() * 1e3,
    );
    let mut w = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut w, &value).map_err(std::io::Error::from)?;
    writeln!(w)?;
    Ok(if result.status == PlanStatus::Ok {
        EXIT_OK
    } else {
        EXIT_RECORD_ERRORS
    })
}
