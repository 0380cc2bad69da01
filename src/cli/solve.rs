//! `tangent solve`: JSON lines through the shared line contract
//! ([`super::lines`]): a chunk's lines are parsed on all cores, its
//! problems solved together by [`crate::dynamic::solve_slice_batch`], and
//! the answers written on all cores.

use super::CliError;
use crate::dynamic::{solve_slice_batch, AnySolution, SliceProblem};
use crate::error::SolveError;
use crate::format::{error_line, parse_problem, result_line, ProblemRecord, RecordError};
use crate::format::{Id, SolutionRecord};
use rayon::prelude::*;
use std::path::Path;

/// The output line of input line `line`, from its parse and, when it
/// parsed, its solve.
fn answer(
    line: usize,
    parsed: Result<ProblemRecord, (Option<Id>, RecordError)>,
    solved: Option<Result<AnySolution, SolveError>>,
) -> (String, bool) {
    match (parsed, solved) {
        (Err((id, e)), _) => (error_line(id, line, e.kind(), e.to_string()), true),
        (Ok(p), Some(Ok(s))) => {
            match result_line(&SolutionRecord::new(p.id.clone(), line, &p, &s), p.id, line) {
                Ok(text) => (text, false),
                Err(error) => (error, true),
            }
        }
        (Ok(p), Some(Err(e))) => (error_line(p.id, line, e.kind(), e.to_string()), true),
        (Ok(p), None) => {
            let message = format!("line {line} was parsed but not solved");
            (error_line(p.id, line, "internal", message), true)
        }
    }
}

/// Answers a chunk of lines: parsed in parallel, every problem solved in
/// one batch, the records written in parallel.
fn solve_chunk(lines: &[(usize, &str)], answers: &mut Vec<(String, bool)>) {
    let parsed: Vec<_> = lines
        .par_iter()
        .map(|&(_, text)| parse_problem(text))
        .collect();
    let problems: Vec<SliceProblem<'_>> = parsed
        .iter()
        .filter_map(|p| p.as_ref().ok())
        .map(|p| (&p.w0[..], &p.z0[..], p.rbar))
        .collect();
    let mut solved = solve_slice_batch(&problems).into_iter();
    let jobs: Vec<_> = lines
        .iter()
        .zip(parsed)
        .map(|(&(line, _), p)| {
            let s = if p.is_ok() { solved.next() } else { None };
            (line, p, s)
        })
        .collect();
    jobs.into_par_iter()
        .map(|(line, p, s)| answer(line, p, s))
        .collect_into_vec(answers);
}

pub(super) fn run(file: Option<&Path>, threads: Option<usize>) -> Result<u8, CliError> {
    let threads = super::lines::thread_count(threads)?;
    super::lines::run_chunks(file, threads, solve_chunk)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// One line alone: parsed, solved by `solve_slice`, answered.
    fn solve_line(line: usize, text: &str) -> (String, bool) {
        let parsed = parse_problem(text);
        let solved = parsed
            .as_ref()
            .ok()
            .map(|p| crate::solve_slice(&p.w0, &p.z0, p.rbar));
        answer(line, parsed, solved)
    }

    #[test]
    fn a_chunk_answers_each_line_as_it_would_be_alone() {
        let mut texts = vec![
            r#"{"w0":[1,0,0],"z0":[0,1,0],"rbar":2}"#.to_string(),
            r#"{"w0":[15,10],"z0":[-1,4],"rbar":1,"id":"two"}"#.to_string(),
            r#"{"w0":[1],"z0":[1,2],"rbar":1}"#.to_string(),
            r#"{"w0":[1,2,3,4],"z0":[1,2,3,4],"rbar":1}"#.to_string(),
            r#"{"w0":[1,0,0],"z0":[0,1,0],"rbar":-1}"#.to_string(),
            "not json".to_string(),
            r#"{"w0":[3],"z0":[-1],"rbar":0.5}"#.to_string(),
        ];
        let mut g = crate::rng::SplitMix64::new(7);
        texts.extend((0..3000).map(|k| {
            let v: Vec<f64> = (0..6).map(|_| g.uniform(-3.0, 3.0)).collect();
            format!(
                r#"{{"w0":[{},{},{}],"z0":[{},{},{}],"rbar":{},"id":{k}}}"#,
                v[0],
                v[1],
                v[2],
                v[3],
                v[4],
                v[5],
                0.5 + g.uniform(0.0, 2.0)
            )
        }));
        let lines: Vec<(usize, &str)> = texts
            .iter()
            .enumerate()
            .map(|(k, t)| (2 * k + 1, t.as_str()))
            .collect();
        let mut answers = Vec::new();
        solve_chunk(&lines, &mut answers);
        assert_eq!(answers.len(), lines.len());
        for (&(n, text), got) in lines.iter().zip(&answers) {
            assert_eq!(*got, solve_line(n, text), "line {n}: {text}");
        }
        let failed: Vec<usize> = answers
            .iter()
            .enumerate()
            .filter(|(_, a)| a.1)
            .map(|(k, _)| k)
            .collect();
        assert_eq!(failed, [2, 3, 4, 5], "the bad lines, and only they");
    }
}
