//! `tangent solve`: streams JSON lines through all cores in fixed-size
//! chunks (constant memory), writing results in input order.

use super::{CliError, EXIT_OK, EXIT_RECORD_ERRORS};
use crate::format::{error_line, parse_problem, record_line, SolutionRecord};
use std::io::{BufRead, BufWriter, Write};
use std::path::Path;

/// Lines read, solved in parallel and written per round.
const CHUNK_LINES: usize = 16_384;

/// Solves one input line; returns its output line and whether it was an error.
pub fn solve_line(line: &str) -> (String, bool) {
    match parse_problem(line) {
        Err((id, e)) => (error_line(id, e.kind(), e.to_string()), true),
        Ok(p) => match crate::solve_slice(&p.w0, &p.z0, p.rbar) {
            Ok(s) => (record_line(&SolutionRecord::new(p.id, &s)), false),
            Err(e) => (error_line(p.id, e.kind(), e.to_string()), true),
        },
    }
}

pub(super) fn run(file: Option<&Path>, threads: Option<usize>) -> Result<u8, CliError> {
    let (name, input) = super::open_input(file)?;
    let read_err = |source| CliError::Read {
        path: name.clone(),
        source,
    };
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    let mut out = BufWriter::new(std::io::stdout().lock());
    let mut any_error = false;
    let mut lines = input.lines();
    let mut chunk: Vec<String> = Vec::with_capacity(CHUNK_LINES);
    let mut results: Vec<(String, bool)> = Vec::with_capacity(CHUNK_LINES);
    loop {
        chunk.clear();
        for line in lines.by_ref().take(CHUNK_LINES) {
            chunk.push(line.map_err(read_err)?);
        }
        if chunk.is_empty() {
            break;
        }
        results.clear();
        results.resize(chunk.len(), (String::new(), false));
        let per = chunk.len().div_ceil(threads);
        std::thread::scope(|scope| {
            for (ins, outs) in chunk.chunks(per).zip(results.chunks_mut(per)) {
                scope.spawn(move || {
                    for (line, slot) in ins.iter().zip(outs.iter_mut()) {
                        *slot = solve_line(line);
                    }
                });
            }
        });
        for (text, failed) in &results {
            any_error |= failed;
            out.write_all(text.as_bytes())?;
            out.write_all(b"\n")?;
        }
    }
    out.flush()?;
    Ok(if any_error {
        EXIT_RECORD_ERRORS
    } else {
        EXIT_OK
    })
}
