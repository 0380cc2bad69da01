//! The command-line contract: `tangent solve` records, error records, exit codes.

use std::io::Write;
use std::process::{Command, Stdio};

fn tangent(args: &[&str], input: &str) -> (i32, String, String) {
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

#[test]
fn solve_batch_with_bad_lines() {
    let input = "{\"w0\":[15,10],\"z0\":[-1,4],\"rbar\":1,\"id\":\"paper\"}\n\
                 not json\n\
                 {\"w0\":[1,2],\"z0\":[1],\"rbar\":1,\"id\":3}\n\
                 {\"w0\":[1],\"z0\":[1],\"rbar\":0}\n\
                 {\"z0\":[1],\"rbar\":1}\n\
                 {\"w0\":[0.1,0.2,0.3],\"z0\":[0,0,1],\"rbar\":2}\n";
    let (code, out, _) = tangent(&["solve"], input);
    assert_eq!(code, 1);
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 6);
    assert_eq!(lines[0]["id"], "paper");
    assert!((lines[0]["T"].as_f64().unwrap() - 12.64131).abs() < 1e-5);
    let r0: Vec<f64> = lines[0]["r0"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!((r0[0].hypot(r0[1]) - 1.0).abs() < 1e-12);
    assert_eq!(lines[1]["error"]["kind"], "invalid_json");
    assert_eq!(lines[2]["error"]["kind"], "dimension_mismatch");
    assert_eq!(lines[2]["id"], 3);
    assert_eq!(lines[3]["error"]["kind"], "invalid_bound");
    assert_eq!(lines[4]["error"]["kind"], "missing_field");
    assert_eq!(lines[5]["r0"].as_array().unwrap().len(), 3);
}

#[test]
fn all_good_exits_zero_and_keeps_order() {
    let input: String = (0..5000)
        .map(|k| {
            format!(
                "{{\"w0\":[{},0.5,0],\"z0\":[0,0,0.1],\"rbar\":1,\"id\":{k}}}\n",
                k as f64 * 1e-3
            )
        })
        .collect();
    let (code, out, _) = tangent(&["solve", "--threads", "3"], &input);
    assert_eq!(code, 0);
    for (k, l) in out.lines().enumerate() {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        assert_eq!(v["id"], k);
    }
}

#[test]
fn usage_errors_exit_two() {
    let (code, _, err) = tangent(&["solve", "/nonexistent/problems.jsonl"], "");
    assert_eq!(code, 2);
    assert!(
        err.contains("/nonexistent/problems.jsonl") && err.lines().count() == 1,
        "{err}"
    );
    assert_eq!(tangent(&["frobnicate"], "").0, 2);
    assert_eq!(
        tangent(
            &["trajectory", "--w0", "1", "--z0", "1", "--rbar", "-1"],
            ""
        )
        .0,
        2
    );
}

#[test]
fn trajectory_and_bench_print_json() {
    let (code, out, _) = tangent(
        &[
            "trajectory",
            "--w0",
            "15,10",
            "--z0",
            "-1,4",
            "--rbar",
            "1",
            "--rate",
            "2",
        ],
        "",
    );
    assert_eq!(code, 0);
    let last: serde_json::Value = serde_json::from_str(out.lines().last().unwrap()).unwrap();
    assert!((last["t"].as_f64().unwrap() - 12.64131).abs() < 1e-5);
    let (code, out, _) = tangent(&["bench", "--n", "2000", "--seed", "7"], "");
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["n"], 2000);
    assert_eq!(v["failures"], 0);
    assert!(v["per_call_ns"]["median"].as_f64().unwrap() > 0.0);
    assert!(v["mean_T"].as_f64().unwrap() > 0.5);
}
