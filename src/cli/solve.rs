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
            Ok(s) => {
                match result_line(&SolutionRecord::new(p.id.clone(), line, &p, &s), p.id, line) {
                    Ok(text) => (text, false),
                    Err(error) => (error, true),
                }
            }
            Err(e) => (error_line(p.id, line, e.kind(), e.to_string()), true),
        },
    }
}

pub(super) fn run(file: Option<&Path>, threads: Option<usize>) -> Result<u8, CliError> {
    let threads = super::lines::thread_count(threads)?;
    super::lines::run_lines(file, threads, solve_line)
}

/// Checks one `tangent verify` line; a claim that fails a check is a
/// record with `"ok": false` and counts as a failure for the exit status.
pub fn verify_line(line: usize, text: &str) -> (String, bool) {
    let claim = match crate::format::parse_claim(text) {
        Ok(c) => c,
        Err((id, e)) => return (error_line(id, line, e.kind(), e.to_string()), true),
    };
    let certificate = crate::verify::law::certify(&crate::verify::law::Claim {
        w0: &claim.w0,
        z0: &claim.z0,
        rbar: claim.rbar,
        t_final: claim.t,
        a: &claim.a,
        b: &claim.b,
    });
    match certificate {
        Err(e) => (error_line(claim.id, line, e.kind(), e.to_string()), true),
        Ok(c) => {
            let number = |v: f64| {
                serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, Into::into)
            };
            let checks = c
                .checks
                .iter()
                .map(|k| {
                    (
                        k.name.to_string(),
                        serde_json::json!({"value": number(k.value), "limit": number(k.limit), "ok": k.ok}),
                    )
                })
                .collect();
            let record = crate::format::CertificateRecord {
                id: claim.id,
                line,
                ok: c.ok(),
                checks,
            };
            match serde_json::to_string(&record) {
                Ok(text) => (text, !c.ok()),
                Err(e) => (error_line(None, line, "internal", e.to_string()), true),
            }
        }
    }
}

pub(super) fn run_verify(file: Option<&Path>, threads: Option<usize>) -> Result<u8, CliError> {
    let threads = super::lines::thread_count(threads)?;
    super::lines::run_lines(file, threads, verify_line)
}
