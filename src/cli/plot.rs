//! `tangent plot` (SVG figures) and `tangent view` (an HTML page of a plan).

use super::{CliError, EXIT_OK};
use crate::format::plan::PlanFile;
use crate::planner::{PlanResult, Planner};
use crate::plot::Marks;
use serde_json::json;
use std::io::Write;
use std::path::Path;

/// Writes `text` to `out`, or to standard output without one; with `out`,
/// prints `summary` (one JSON line).
fn emit(text: &str, out: Option<&Path>, summary: serde_json::Value) -> Result<u8, CliError> {
    match out {
        Some(path) => {
            super::write_file(path, |w| w.write_all(text.as_bytes()))?;
            let mut w = std::io::stdout().lock();
            serde_json::to_writer(&mut w, &summary).map_err(std::io::Error::from)?;
            writeln!(w)?;
        }
        None => std::io::stdout().lock().write_all(text.as_bytes())?,
    }
    Ok(EXIT_OK)
}

/// `tangent plot solve`: the paper's Fig. 1 for one problem.
pub(super) fn solve(
    w0: &[f64],
    z0: &[f64],
    rbar: f64,
    marks: Marks,
    out: Option<&Path>,
) -> Result<u8, CliError> {
    if let Some(path) = out {
        super::check_writable(path)?;
    }
    let sol = crate::solve_slice(w0, z0, rbar)?;
    let svg = crate::plot::plane_figure_any(&sol, marks)?;
    let summary = json!({"out": out.map(|p| p.display().to_string()), "T": sol.t_final(), "marks": marks.times(sol.t_final())?.len()});
    emit(&svg, out, summary)
}

/// Reads and plans a plan file.
fn planned(file: &Path) -> Result<(PlanFile, Planner, PlanResult), CliError> {
    let plan = PlanFile::read(file)?;
    let planner = plan.planner()?;
    super::robot::warn_about(&plan.robot, planner.robot());
    let result = planner.plan(&plan.request)?;
    Ok((plan, planner, result))
}

/// The figure's or page's title: the plan file's name and the outcome.
fn title(file: &Path, result: &PlanResult) -> String {
    let name = file
        .file_stem()
        .map_or("plan".into(), |s| s.to_string_lossy().into_owned());
    let t = result
        .path
        .as_ref()
        .map_or(String::new(), |p| format!(", T = {:.4} s", p.t_final()));
    format!(
        "{name}: {} ({}){t}",
        result.status.name(),
        result.method.name()
    )
}

/// `tangent plot plan`: the tip, the joints and the clearance of a plan.
pub(super) fn plan(file: &Path, out: Option<&Path>) -> Result<u8, CliError> {
    if let Some(path) = out {
        super::check_writable(path)?;
    }
    let (plan, planner, result) = planned(file)?;
    let Some(path) = result.path.as_ref() else {
        return Err(CliError::Infeasible(format!(
            "the plan is {} and has no path to plot: {}",
            result.status.name(),
            result.reason.as_deref().unwrap_or("no path")
        )));
    };
    let title = title(file, &result);
    let figure = crate::plot::planned_figure(&planner, path, plan.request.padding, &title)?;
    let (svg, clearance) = (figure.svg, figure.clearance);
    let min = clearance.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    let summary = json!({
        "out": out.map(|p| p.display().to_string()), "status": result.status.name(),
        "T": path.t_final(), "samples": path.tip.len(),
        "clearance_points": clearance.len(), "min_sampled_clearance": min.is_finite().then_some(min),
    });
    emit(&svg, out, summary)
}

/// `tangent view`: the plan as one self-contained HTML page.
pub(super) fn view(file: &Path, out: Option<&Path>, frames: usize) -> Result<u8, CliError> {
    if let Some(path) = out {
        super::check_writable(path)?;
    }
    let (plan, planner, result) = planned(file)?;
    let options = crate::view::ViewOptions {
        title: file
            .file_stem()
            .map_or("plan".into(), |s| s.to_string_lossy().into_owned()),
        frames,
        ..crate::view::ViewOptions::default()
    };
    let html = crate::view::plan_html(&planner, &plan.request, &result, &options)?;
    let summary = json!({
        "out": out.map(|p| p.display().to_string()), "status": result.status.name(),
        "T": result.path.as_ref().map(|p| p.t_final()), "frames": frames, "bytes": html.len(),
    });
    emit(&html, out, summary)
}
