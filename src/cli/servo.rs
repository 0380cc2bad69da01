//! The servo side's commands: `tangent replan` (one specification file,
//! one report), `tangent lqr` and `tangent fixed-modes` (JSON lines through
//! the shared line contract, [`super::lines`]).

use super::{CliError, EXIT_OK, EXIT_RECORD_ERRORS};
use crate::format::servo::{
    parse_fixed_modes, parse_lqr, read_replan, FixedModesRecord, LqrRecord,
};
use crate::format::{error_line, result_line};
use crate::servo::fixed_modes::TwoAgents;
use std::io::Write as _;
use std::path::Path;

/// `tangent replan SPEC`: the report on standard output; exit status 1 when
/// the run did not arrive.
pub(super) fn run_replan(spec: &Path) -> Result<u8, CliError> {
    let spec = read_replan(spec)?;
    let report = crate::servo::replan::replan(&spec)?;
    let mut out = std::io::stdout().lock();
    serde_json::to_writer(&mut out, &report).map_err(std::io::Error::other)?;
    writeln!(out)?;
    Ok(if report.arrived {
        EXIT_OK
    } else {
        EXIT_RECORD_ERRORS
    })
}

/// Runs a line command on all cores (or `threads`).
pub(super) fn run_lines(
    file: Option<&Path>,
    threads: Option<usize>,
    answer: fn(usize, &str) -> (String, bool),
) -> Result<u8, CliError> {
    let threads = super::lines::thread_count(threads)?;
    super::lines::run_lines(file, threads, answer)
}

/// One `tangent lqr` line.
pub fn lqr_line(line: usize, text: &str) -> (String, bool) {
    match parse_lqr(text) {
        Err((id, e)) => (error_line(id, line, e.kind(), e.to_string()), true),
        Ok((problem, id)) => match problem.design() {
            Err(e) => (error_line(id, line, e.kind(), e.to_string()), true),
            Ok(d) => match result_line(&LqrRecord::new(id.clone(), line, &d), id, line) {
                Ok(text) => (text, false),
                Err(error) => (error, true),
            },
        },
    }
}

/// One `tangent fixed-modes` line.
pub fn fixed_modes_line(line: usize, text: &str) -> (String, bool) {
    let (built, id) = match parse_fixed_modes(text) {
        Err((id, e)) => return (error_line(id, line, e.kind(), e.to_string()), true),
        Ok(v) => v,
    };
    let result = built
        .and_then(|(a, b1, b2)| TwoAgents::new(a, b1, b2))
        .and_then(|s| s.fixed_modes());
    match result {
        Err(e) => (error_line(id, line, e.kind(), e.to_string()), true),
        Ok(r) => match result_line(&FixedModesRecord::new(id.clone(), line, &r), id, line) {
            Ok(text) => (text, false),
            Err(error) => (error, true),
        },
    }
}
