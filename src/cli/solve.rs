//! `tangent solve`: JSON lines through the shared line contract
//! ([`super::lines`]), answered on all cores.

use super::CliError;
use crate::format::{error_line, parse_problem, result_line, SolutionRecord};
use std::path::Path;

/// Solves one input line (number `line`); returns its output line and
/// whether it is an error.
pub fn solve_line(line: usize, text: &str) -> (String, bool) {
    match parse_problem(text) {
        Err((id, e)) => (error_line(id, line, e.kind(), e.to_string()), true),
        Ok(p) => match crate::solve_slice(&p.w0, &p.z0, p.rbar) {
            Ok(s) => match result_line(&SolutionRecord::new(p.id.clone(), line, &s), p.id, line) {
                Ok(text) => (text, false),
                Err(error) => (error, true),
            },
            Err(e) => (error_line(p.id, line, e.kind(), e.to_string()), true),
        },
    }
}

pub(super) fn run(file: Option<&Path>, threads: Option<usize>) -> Result<u8, CliError> {
    let threads = super::lines::thread_count(threads)?;
    super::lines::run_lines(file, threads, solve_line)
}
