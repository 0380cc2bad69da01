//! The line contract of every line-oriented command (`solve`, `fk`, `ik`):
//! one JSON record a line in, one record a line out, in order.
//!
//! * Input is read as bytes. A line ends at `\n` (a `\r` before it is
//!   dropped; the last line needs no newline). A line of only white space
//!   is skipped and answered by nothing; every other line is answered by
//!   exactly one record carrying its number (`"line": N`, 1-based, blank
//!   lines counted), so outputs join to inputs without counting.
//! * A line that is not UTF-8 gets an `invalid_utf8` error record; a line
//!   longer than [`MAX_LINE_BYTES`] gets a `line_too_long` record and is
//!   never held in memory whole. Neither costs the other lines.
//! * Lines are answered in chunks that close at [`CHUNK_LINES`] lines or
//!   [`CHUNK_BYTES`] bytes, whichever comes first, so memory is bounded by
//!   bytes, not by line count; a chunk is answered on a fixed thread pool
//!   (rayon; `--threads`, capped at the number of cores since the work is
//!   CPU-bound), which falls back to fewer threads, and finally to the
//!   calling thread, when threads cannot be had.
//! * When the input is not a regular file (a pipe, a terminal, a socket),
//!   a chunk also closes as soon as no further input is waiting, and its
//!   answers are flushed: a co-process that writes one line and waits for
//!   the answer gets it.

use super::{CliError, EXIT_OK, EXIT_RECORD_ERRORS};
use crate::format::error_line;
use rayon::prelude::*;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;

/// Longest line answered (bytes, without the newline): 1 MiB.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// A chunk closes after this many lines...
pub const CHUNK_LINES: usize = 16_384;

/// ... or once it holds this many bytes (16 MiB).
pub const CHUNK_BYTES: usize = 16 << 20;

/// Most worker threads `--threads` accepts.
pub const MAX_THREADS: usize = 1024;

/// Capacity of the input buffer.
const READ_BUFFER: usize = 1 << 20;

/// One input line as read.
enum Item {
    /// A UTF-8 line to answer.
    Text(usize, String),
    /// A line answered by an error record without being parsed.
    Bad(usize, &'static str, String),
}

/// Reads the next line into `buf` (cleared first), holding at most
/// [`MAX_LINE_BYTES`] of it. `None` at the end of the input; otherwise
/// `Some(full_length)` (larger than the limit for an over-long line, whose
/// bytes past the limit are skipped).
fn read_line(reader: &mut impl BufRead, buf: &mut Vec<u8>) -> std::io::Result<Option<usize>> {
    buf.clear();
    let mut length = 0usize;
    let mut any = false;
    loop {
        let available = match reader.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if available.is_empty() {
            return Ok(any.then_some(length));
        }
        any = true;
        let (take, done) = match available.iter().position(|&b| b == b'\n') {
            Some(i) => (i, true),
            None => (available.len(), false),
        };
        let room = MAX_LINE_BYTES.saturating_sub(buf.len());
        buf.extend_from_slice(&available[..take.min(room)]);
        length += take;
        reader.consume(take + usize::from(done));
        if done {
            return Ok(Some(length));
        }
    }
}

/// `true` when `file` (or standard input) is a regular file, which never
/// makes a reader wait.
fn is_regular_file(file: Option<&Path>) -> bool {
    match file {
        Some(p) => std::fs::metadata(p).is_ok_and(|m| m.is_file()),
        None => stdin_is_regular_file(),
    }
}

#[cfg(unix)]
fn stdin_is_regular_file() -> bool {
    use std::os::fd::AsFd;
    std::io::stdin()
        .as_fd()
        .try_clone_to_owned()
        .ok()
        .and_then(|fd| std::fs::File::from(fd).metadata().ok())
        .is_some_and(|m| m.is_file())
}

#[cfg(not(unix))]
fn stdin_is_regular_file() -> bool {
    false
}

/// Stack of a pool thread (the line work recurses little: JSON nesting is
/// capped at 128 levels by the parser).
const WORKER_STACK: usize = 512 << 10;

/// A pool of up to `threads` workers, and never more than the cores (the
/// work is CPU-bound: more threads only cost memory), the calling thread
/// being one of them: a chunk of one line (a co-process's) is then answered
/// on it without waking another. Fewer workers when the system refuses
/// threads; the calling thread alone when it refuses every one; `None` only
/// if even that pool cannot be made.
fn pool(threads: usize) -> Option<rayon::ThreadPool> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut n = threads.clamp(1, cores);
    loop {
        let built = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .use_current_thread()
            .stack_size(WORKER_STACK)
            .build();
        match built {
            Ok(p) => return Some(p),
            Err(_) if n > 1 => n /= 2,
            Err(_) => return None,
        }
    }
}

/// The worker count from `--threads` (default: every core).
pub fn thread_count(threads: Option<usize>) -> Result<usize, CliError> {
    match threads {
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
        Some(n) if (1..=MAX_THREADS).contains(&n) => Ok(n),
        Some(n) => Err(CliError::Argument(format!(
            "--threads must be between 1 and {MAX_THREADS}, got {n}"
        ))),
    }
}

/// Answers every non-blank line of `file` (or standard input) with
/// `answer(line_number, text)`, which returns the output line and whether
/// it is an error; writes the answers in input order. Exit status 1 when
/// any line is an error.
pub fn run_lines<F>(file: Option<&Path>, threads: usize, answer: F) -> Result<u8, CliError>
where
    F: Fn(usize, &str) -> (String, bool) + Sync,
{
    run_chunks(file, threads, |lines, answers| {
        lines
            .par_iter()
            .map(|&(n, text)| answer(n, text))
            .collect_into_vec(answers)
    })
}

/// [`run_lines`] with the answers made a chunk at a time:
/// `answer(lines, answers)` gets the chunk's lines to answer as
/// `(line_number, text)`, in order, and fills `answers` (cleared) with one
/// answer each, in the same order. It runs inside the worker pool, so
/// rayon's parallel iterators in it use the pool's threads; this is how a
/// command hands a whole chunk to a batch solver.
pub fn run_chunks<F>(file: Option<&Path>, threads: usize, answer: F) -> Result<u8, CliError>
where
    F: Fn(&[(usize, &str)], &mut Vec<(String, bool)>) + Sync,
{
    let name = file.map_or_else(|| "<stdin>".to_string(), |p| p.display().to_string());
    let source: Box<dyn Read> = match file {
        Some(p) => Box::new(std::fs::File::open(p).map_err(|source| CliError::Read {
            path: name.clone(),
            source,
        })?),
        None => Box::new(std::io::stdin().lock()),
    };
    let interactive = !is_regular_file(file);
    let mut reader = BufReader::with_capacity(READ_BUFFER, source);
    let workers = pool(threads);
    let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    let mut any_error = false;
    let mut buf = Vec::new();
    let mut chunk: Vec<Item> = Vec::new();
    let mut answers: Vec<(String, bool)> = Vec::new();
    let mut number = 0usize;
    let mut at_end = false;
    while !at_end {
        chunk.clear();
        let mut bytes = 0usize;
        loop {
            let Some(length) =
                read_line(&mut reader, &mut buf).map_err(|source| CliError::Read {
                    path: name.clone(),
                    source,
                })?
            else {
                at_end = true;
                break;
            };
            number += 1;
            if buf.last() == Some(&b'\r') && length <= MAX_LINE_BYTES {
                buf.pop();
            }
            if length > MAX_LINE_BYTES {
                chunk.push(Item::Bad(
                    number,
                    "line_too_long",
                    format!("line {number} has {length} bytes; the limit is {MAX_LINE_BYTES}"),
                ));
            } else if buf.iter().all(u8::is_ascii_whitespace) {
                // Blank: skipped, no record.
            } else {
                match String::from_utf8(std::mem::take(&mut buf)) {
                    Ok(text) => {
                        bytes += text.len();
                        chunk.push(Item::Text(number, text));
                    }
                    Err(e) => {
                        let at = e.utf8_error().valid_up_to();
                        buf = e.into_bytes();
                        chunk.push(Item::Bad(
                            number,
                            "invalid_utf8",
                            format!("line {number} is not UTF-8 (invalid byte at offset {at})"),
                        ));
                    }
                }
            }
            if chunk.len() >= CHUNK_LINES || bytes >= CHUNK_BYTES {
                break;
            }
            if interactive && reader.buffer().is_empty() && !chunk.is_empty() {
                break;
            }
        }
        let texts: Vec<(usize, &str)> = chunk
            .iter()
            .filter_map(|item| match item {
                Item::Text(n, text) => Some((*n, text.as_str())),
                Item::Bad(..) => None,
            })
            .collect();
        answers.clear();
        match &workers {
            Some(p) => p.install(|| answer(&texts, &mut answers)),
            None => answer(&texts, &mut answers),
        }
        let mut answered = answers.drain(..);
        for item in &chunk {
            let (text, failed) = match item {
                // A chunk answer that came up short is a bug; its lines
                // still get a record each.
                Item::Text(n, _) => answered.next().unwrap_or_else(|| {
                    let message = format!("line {n} got no answer");
                    (error_line(None, *n, "internal", message), true)
                }),
                Item::Bad(n, kind, message) => (error_line(None, *n, kind, message.clone()), true),
            };
            any_error |= failed;
            out.write_all(text.as_bytes())?;
            out.write_all(b"\n")?;
        }
        if interactive {
            out.flush()?;
        }
    }
    out.flush()?;
    Ok(if any_error {
        EXIT_RECORD_ERRORS
    } else {
        EXIT_OK
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_cut_at_the_limit_and_counted_whole() {
        let long = vec![b'x'; MAX_LINE_BYTES + 10];
        let mut input = long.clone();
        input.extend_from_slice(b"\nshort\nlast");
        let mut r = BufReader::with_capacity(4096, &input[..]);
        let mut buf = Vec::new();
        assert_eq!(
            read_line(&mut r, &mut buf).unwrap(),
            Some(MAX_LINE_BYTES + 10)
        );
        assert_eq!(buf.len(), MAX_LINE_BYTES);
        assert_eq!(read_line(&mut r, &mut buf).unwrap(), Some(5));
        assert_eq!(buf, b"short");
        assert_eq!(read_line(&mut r, &mut buf).unwrap(), Some(4));
        assert_eq!(buf, b"last");
        assert_eq!(read_line(&mut r, &mut buf).unwrap(), None);
    }
}
