//! Shared helpers of the command-line tests: run the built `tangent` with
//! arguments and standard input, and write scratch files.
#![allow(dead_code)]

use std::io::Write;
use std::process::{Command, Stdio};

/// Runs `tangent ARGS` with `input` on standard input: exit status,
/// standard output, standard error.
pub fn tangent(args: &[&str], input: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_tangent"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// A scratch file holding `text`, named `{prefix}-...-{name}`, removed when
/// the first value is dropped (also when the test fails), and its path.
pub fn scratch_file(prefix: &str, name: &str, text: &str) -> (tempfile::TempPath, String) {
    let file = tempfile::Builder::new()
        .prefix(&format!("{prefix}-"))
        .suffix(&format!("-{name}"))
        .tempfile()
        .unwrap();
    std::fs::write(file.path(), text).unwrap();
    let path = file.into_temp_path();
    let shown = path.display().to_string();
    (path, shown)
}
