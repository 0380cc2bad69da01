//! The line contract under hostile input: every reproducer of the CLI
//! hardening issue as a regression test, and a seeded suite of 10^5 hostile
//! lines per line-oriented command.

mod cli_common;

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};
use tangent::rng::SplitMix64;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_tangent")
}

fn run(args: &[&str], input: &[u8]) -> (i32, String, String) {
    let mut child = Command::new(bin())
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn urdf(name: &str) -> String {
    format!("{}/robots/{name}/{name}.urdf", env!("CARGO_MANIFEST_DIR"))
}

fn records(out: &str) -> Vec<serde_json::Value> {
    out.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

const GOOD: &str = r#"{"w0":[1],"z0":[0],"rbar":1}"#;

#[test]
fn invalid_utf8_costs_only_its_own_line() {
    let input = b"{\"w0\":[1],\"z0\":[0],\"rbar\":1}\n{\"w0\":[1],\"z0\":[0],\"rbar\":1,\"id\":\"\xff\"}\n{\"w0\":[1],\"z0\":[0],\"rbar\":1}\n";
    let (code, out, _) = run(&["solve"], input);
    let r = records(&out);
    assert_eq!(code, 1);
    assert_eq!(r.len(), 3);
    assert_eq!(r[1]["error"]["kind"], "invalid_utf8");
    assert_eq!(r[1]["line"], 2);
    assert_eq!(
        (r[0]["T"].as_f64(), r[2]["T"].as_f64()),
        (Some(2.0), Some(2.0))
    );
    let fk = b"{\"q\":[0,0,0,0,0,0]}\n{\"q\":[0,0,0,0,0,0],\"id\":\"\xfe\"}\n";
    for cmd in ["fk", "ik"] {
        let (code, out, _) = run(&[cmd, "--robot", &urdf("ur5e")], fk);
        let r = records(&out);
        assert_eq!((code, r.len()), (1, 2), "{cmd}");
        assert_eq!(r[1]["error"]["kind"], "invalid_utf8", "{cmd}");
    }
}

#[test]
fn over_long_lines_get_a_record_and_the_rest_is_answered() {
    let mut input = Vec::new();
    for _ in 0..3 {
        input.extend_from_slice(GOOD.as_bytes());
        input.push(b'\n');
        input.extend(std::iter::repeat_n(b' ', 1 << 19));
        input.extend_from_slice(b"{\"id\":\"");
        input.extend(std::iter::repeat_n(b'x', 3 << 19));
        input.extend_from_slice(b"\"}\n");
    }
    let (code, out, _) = run(&["solve"], &input);
    let r = records(&out);
    assert_eq!((code, r.len()), (1, 6));
    for pair in r.chunks(2) {
        assert_eq!(pair[0]["T"], 2.0);
        assert_eq!(pair[1]["error"]["kind"], "line_too_long");
    }
    assert_eq!(r[5]["line"], 6);
}

#[test]
fn threads_are_validated_and_a_refused_thread_is_not_a_panic() {
    for bad in ["0", "100000"] {
        let (code, _, err) = run(&["solve", "--threads", bad], GOOD.as_bytes());
        assert_eq!(code, 2);
        assert!(err.contains("--threads"), "{err}");
    }
    // Under a 1 GB address-space limit, 1000 threads of 2 MB stacks cannot
    // all be had: the pool shrinks, every line is answered.
    let input = format!("{GOOD}\n").repeat(5000);
    let script = format!("ulimit -v 1000000 && exec {} solve --threads 1000", bin());
    let mut child = Command::new("sh")
        .args(["-c", &script])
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
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(String::from_utf8(out.stdout).unwrap().lines().count(), 5000);
}

#[test]
fn a_co_process_gets_each_answer_before_it_writes_the_next_line() {
    for (cmd, line) in [
        ("solve", GOOD.to_string()),
        ("fk", r#"{"q":[0,0,0,0,0,0]}"#.to_string()),
    ] {
        let mut args = vec![cmd];
        let robot = urdf("ur5e");
        if cmd == "fk" {
            args.extend(["--robot", &robot]);
        }
        let mut child = Command::new(bin())
            .args(&args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        let stdout = child.stdout.take().unwrap();
        std::thread::spawn(move || {
            for l in BufReader::new(stdout).lines() {
                if tx.send(l.unwrap()).is_err() {
                    break;
                }
            }
        });
        let mut latencies = Vec::new();
        for i in 0..20 {
            let clock = std::time::Instant::now();
            writeln!(
                stdin,
                "{}",
                line.replacen('{', &format!("{{\"id\":{i},"), 1)
            )
            .unwrap();
            stdin.flush().unwrap();
            let answer = rx
                .recv_timeout(std::time::Duration::from_secs(10))
                .expect("an answer while the pipe stays open");
            latencies.push(clock.elapsed().as_secs_f64() * 1e6);
            let v: serde_json::Value = serde_json::from_str(&answer).unwrap();
            assert_eq!(v["id"], i, "{cmd}");
        }
        drop(stdin);
        assert!(child.wait().unwrap().success());
        latencies.sort_by(f64::total_cmp);
        println!(
            "{cmd}: round trip of one line, median {:.0} us",
            latencies[10]
        );
    }
}

/// A move whose initial acceleration overflows: with `rbar = f64::MAX` a
/// control direction that rounds to a component of magnitude above 1 gives
/// infinity. Found among seeded candidates through the library, so that the
/// test does not hang on one rounding.
fn overflowing_solve_line() -> String {
    let mut g = SplitMix64::new(3);
    (0..20_000)
        .find_map(|_| {
            let w = nalgebra::Vector2::new(g.uniform(-1.0, 1.0), g.uniform(-1.0, 1.0)) * 1e200;
            let z = nalgebra::Vector2::new(g.uniform(-1.0, 1.0), g.uniform(-1.0, 1.0) * 1.7e308);
            let s = tangent::solve(&w, &z, f64::MAX).ok()?;
            (!s.acceleration(0.0).iter().all(|x| x.is_finite())).then(|| {
                format!(
                    r#"{{"w0":[{:?},{:?}],"z0":[{:?},{:?}],"rbar":{:?}}}"#,
                    w[0],
                    w[1],
                    z[0],
                    z[1],
                    f64::MAX
                )
            })
        })
        .expect("a candidate whose initial acceleration overflows")
}

#[test]
fn results_are_never_non_finite() {
    let line = overflowing_solve_line();
    let (code, out, _) = run(&["solve"], line.as_bytes());
    let r = records(&out);
    assert_eq!(code, 1);
    assert_eq!(r[0]["error"]["kind"], "non_finite_result");
    // Positions up to 5e399: the trajectory cannot be sampled in f64.
    let out = Command::new(bin())
        .args(["trajectory", "--w0", "1,0", "--z0=0,1e200", "--rbar", "1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).contains("not finite"));
    // rbar T near f64::MAX but positions up to 2.8e307: sampled, every
    // value finite (the state used to overflow in rbar T here).
    let out = Command::new(bin())
        .args([
            "trajectory",
            "--w0",
            "1e200,0",
            "--z0=0,-1e308",
            "--rbar",
            "1.7976931348623157e308",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let samples = records(&String::from_utf8_lossy(&out.stdout));
    assert!(samples.len() > 2);
    for s in &samples {
        for key in ["position", "velocity", "acceleration"] {
            assert!(
                s[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .all(|x| x.as_f64().is_some_and(f64::is_finite)),
                "{s}"
            );
        }
    }
    let (code, out, _) = run(
        &["ik", "--robot", &urdf("ur5e")],
        br#"{"position":[1e154,1e154,0]}"#,
    );
    assert_eq!(code, 1);
    assert!(!out.contains("null"), "{out}");
}

#[test]
fn ids_come_back_as_the_text_they_were_given() {
    let ids = [
        "1000000000000000000000000000123",
        "18446744073709551616",
        "1e400",
        "-0",
        "0.1000000000000000055511151231257827",
        r#"{"a":[1,2.50,"x"]}"#,
        r#""caf\u00e9""#,
        "null",
        "true",
    ];
    let input: String = ids
        .iter()
        .map(|id| format!("{{\"id\":{id},\"w0\":[1],\"z0\":[0],\"rbar\":1}}\n"))
        .collect();
    let (code, out, _) = run(&["solve"], input.as_bytes());
    assert_eq!(code, 0);
    for (line, id) in out.lines().zip(ids) {
        assert!(
            line.starts_with(&format!("{{\"id\":{id},\"line\":")),
            "{line}"
        );
    }
}

#[test]
fn blank_lines_are_skipped_everywhere_and_records_carry_line_numbers() {
    let input = format!("\n{GOOD}\r\n   \n\t\n{GOOD}");
    let (code, out, _) = run(&["solve"], input.as_bytes());
    let r = records(&out);
    assert_eq!(code, 0);
    assert_eq!(
        (r.len(), r[0]["line"].as_u64(), r[1]["line"].as_u64()),
        (2, Some(2), Some(5))
    );
    let fk = "\n{\"q\":[0,0,0,0,0,0]}\n\n{\"q\":[1]}\n";
    for cmd in ["fk", "ik"] {
        let (_, out, _) = run(&[cmd, "--robot", &urdf("ur5e")], fk.as_bytes());
        let r = records(&out);
        assert_eq!(r.len(), 2, "{cmd}");
        assert_eq!(
            (r[0]["line"].as_u64(), r[1]["line"].as_u64()),
            (Some(2), Some(4)),
            "{cmd}"
        );
    }
}

fn one_line_refusal(args: &[&str], expect: &str) {
    let out = Command::new(bin())
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(expect), "{args:?}: `{err}` lacks `{expect}`");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.len() < 1000, "{}", err.len());
}

/// A scratch file holding `text`, removed when the first value is dropped,
/// and its path.
fn scratch(name: &str, text: &str) -> (tempfile::TempPath, String) {
    cli_common::scratch_file("tangent-contract", name, text)
}

#[test]
fn loaders_and_arguments_refuse_what_would_crash_or_exhaust_the_machine() {
    let deep = format!(
        r#"<robot name="d"><link name="a"/>{}{}</robot>"#,
        "<x>".repeat(20_000),
        "</x>".repeat(20_000)
    );
    let (_deep, deep) = scratch("deep.urdf", &deep);
    for args in [vec!["robot", "info", &deep], vec!["fk", "--robot", &deep]] {
        one_line_refusal(&args, "nested more than 256");
    }
    let ur = urdf("ur5e");
    one_line_refusal(
        &["robot", "info", &ur, "--samples", "18446744073709551615"],
        "--samples",
    );
    one_line_refusal(
        &["robot", "info", &ur, "--samples", "1000000000"],
        "--samples",
    );
    let q0 = "0.3,-1.6,1.8,-1.8,-1.57,0";
    one_line_refusal(
        &[
            "move",
            "--robot",
            &ur,
            "--q0",
            q0,
            "--goal",
            "0.3,0.4,0.4",
            "--rbar",
            "1e-6",
            "--rate",
            "119000",
        ],
        "bytes, above the limit",
    );
    one_line_refusal(
        &["move", "--robot", &ur, "--q0", q0, "--goal", "nan,0.4,0.4"],
        "--goal: component 0 must be finite, got NaN",
    );
    one_line_refusal(
        &["move", "--robot", &ur, "--q0", q0, "--goal", "inf,0.4,0.4"],
        "--goal: component 0 must be finite, got inf",
    );
    let dir = std::env::temp_dir().display().to_string();
    one_line_refusal(
        &[
            "move",
            "--robot",
            &ur,
            "--q0",
            q0,
            "--goal",
            "0.3,0.4,0.4",
            "--out",
            &dir,
        ],
        "cannot write",
    );
    let lower = std::fs::read_to_string(urdf("planar3r")).unwrap().replacen(
        r#"lower=""#,
        r#"lower="-inf" old=""#,
        1,
    );
    let (_lower, lower) = scratch("lower.urdf", &lower);
    one_line_refusal(&["fk", "--robot", &lower], "lower limit -inf");
    // A star of 10^4 leaves: the message names a few and counts the rest.
    let mut star = String::from(r#"<robot name="star"><link name="hub"/>"#);
    for i in 0..10_000 {
        star += &format!(
            r#"<link name="leaf{i}"/><joint name="j{i}" type="fixed"><parent link="hub"/><child link="leaf{i}"/></joint>"#
        );
    }
    star += "</robot>";
    let (_star, star) = scratch("star.urdf", &star);
    one_line_refusal(&["fk", "--robot", &star], "and 9992 more");
    // A chain of 10^4 revolute links: the default workspace estimate would
    // run for minutes; it is refused at once with its cost.
    let mut chain = String::from(r#"<robot name="long"><link name="l0"/>"#);
    for i in 1..=10_000 {
        chain += &format!(
            r#"<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="l{}"/><child link="l{i}"/><origin xyz="0.01 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>"#,
            i - 1
        );
    }
    chain += "</robot>";
    let (_chain, chain) = scratch("chain.urdf", &chain);
    let clock = std::time::Instant::now();
    one_line_refusal(&["robot", "info", &chain], "1.0e10 joint updates");
    assert!(clock.elapsed().as_secs() < 30);
}

#[test]
fn quaternions_are_accepted_at_any_finite_nonzero_scale() {
    let input = r#"{"position":[0.3,0.3,0.3],"orientation":[0,0,0,1e-200]}
{"position":[0.3,0.3,0.3],"orientation":[0,0,0,1e200]}
{"position":[0.3,0.3,0.3],"orientation":[0,0,0,0]}
"#;
    let (code, out, _) = run(&["ik", "--robot", &urdf("ur5e")], input.as_bytes());
    let r = records(&out);
    assert_eq!(code, 1);
    assert_eq!(
        (r[0]["status"].as_str(), r[1]["status"].as_str()),
        (Some("converged"), Some("converged"))
    );
    assert_eq!(r[2]["error"]["kind"], "invalid_field");
}

/// One hostile line of the seeded mix.
fn hostile(rng: &mut SplitMix64, command: &str) -> Vec<u8> {
    let pick = |rng: &mut SplitMix64, n: u64| (rng.next_u64() % n) as usize;
    let number = |rng: &mut SplitMix64| -> String {
        match pick(rng, 12) {
            0 => "1e308".into(),
            1 => "-1.7976931348623157e308".into(),
            2 => "5e-324".into(),
            3 => "-0".into(),
            4 => "NaN".into(),
            5 => "Infinity".into(),
            6 => "1e400".into(),
            7 => "\"1\"".into(),
            8 => "null".into(),
            _ => format!("{}", rng.uniform(-2.0, 2.0)),
        }
    };
    let array = |rng: &mut SplitMix64, n: usize| -> String {
        let len = if pick(rng, 6) == 0 { pick(rng, 9) } else { n };
        let items: Vec<String> = (0..len).map(|_| number(rng)).collect();
        format!("[{}]", items.join(","))
    };
    let id = match pick(rng, 6) {
        0 => "\"id\":1000000000000000000000000000123,".to_string(),
        1 => "\"id\":{\"k\":[1,{}]},".to_string(),
        2 => "\"id\":1e400,".to_string(),
        _ => String::new(),
    };
    let body = match command {
        "solve" | "verify" => {
            let n = 1 + pick(rng, 3);
            format!(
                "{{{id}\"w0\":{},\"z0\":{},\"rbar\":{}}}",
                array(rng, n),
                array(rng, n),
                number(rng)
            )
        }
        "fk" => format!("{{{id}\"q\":{}}}", array(rng, 6)),
        _ => format!(
            "{{{id}\"position\":{},\"orientation\":{}}}",
            array(rng, 3),
            array(rng, 4)
        ),
    };
    let mut line = body.into_bytes();
    match pick(rng, 20) {
        0 => line.truncate(line.len() / 2),          // cut JSON
        1 => line.insert(3, 0xff),                   // invalid UTF-8
        2 => line = b"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[".to_vec(),
        3 => line = b"   \t ".to_vec(),                // blank
        4 => line.push(b'\r'),                       // CRLF
        5 => line = b"42".to_vec(),
        _ => {}
    }
    line
}

#[test]
fn a_hundred_thousand_hostile_lines_per_command_keep_the_contract() {
    for (command, count) in [
        ("solve", 100_000),
        ("verify", 100_000),
        ("fk", 100_000),
        ("ik", 100_000),
    ] {
        let mut rng = SplitMix64::new(99);
        let mut input = Vec::new();
        let mut numbers = Vec::new(); // line numbers of the non-blank lines
        for n in 1..=count {
            let mut line = hostile(&mut rng, command);
            if command == "ik" && line.starts_with(b"{") && rng.next_u64() % 10 != 0 {
                // Keep most IK targets cheap to refuse (a wrong-length seed);
                // one in ten is solved for real.
                line.truncate(line.len() - 1);
                line.extend_from_slice(b",\"seed\":[1]}");
            }
            if n == 7 {
                line = vec![b'{'; (1 << 20) + 5]; // an over-long line
            }
            if !line.iter().all(u8::is_ascii_whitespace) {
                numbers.push(n);
            }
            input.extend_from_slice(&line);
            if n < count {
                input.push(b'\n'); // no final newline
            }
        }
        let mut args = vec![command];
        let robot = urdf("ur5e");
        if command == "fk" || command == "ik" {
            args.extend(["--robot", &robot]);
        }
        let clock = std::time::Instant::now();
        let (code, out, err) = run(&args, &input);
        let seconds = clock.elapsed().as_secs_f64();
        assert!(!err.contains("panicked"), "{command}: {err}");
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(
            lines.len(),
            numbers.len(),
            "{command}: one record per non-blank line"
        );
        let mut errors = 0;
        for (text, n) in lines.iter().zip(&numbers) {
            // Every field but the echoed id (which may be 1e400, valid JSON
            // that f64 cannot hold) as a value.
            let raw: std::collections::HashMap<String, &serde_json::value::RawValue> =
                serde_json::from_str(text).unwrap_or_else(|e| panic!("{command}: {e}: {text}"));
            let v: serde_json::Value = raw
                .iter()
                .filter(|(k, _)| k.as_str() != "id")
                .map(|(k, r)| (k.clone(), serde_json::from_str(r.get()).unwrap()))
                .collect::<serde_json::Map<_, _>>()
                .into();
            assert_eq!(v["line"].as_u64(), Some(*n as u64), "{command}: {text}");
            if v.get("error").is_some() {
                errors += 1;
            } else {
                // A result has no null anywhere (the id is left out).
                assert!(!v.to_string().contains("null"), "{command}: {text}");
                if command == "ik" && v["status"] != "converged" {
                    errors += 1;
                }
            }
        }
        assert_eq!(code, if errors > 0 { 1 } else { 0 }, "{command}");
        println!(
            "{command}: {count} hostile lines, {errors} error records, {:.1} s",
            seconds
        );
    }
}

#[test]
fn solve_records_pipe_into_verify_and_a_wrong_time_fails() {
    let problems = "{\"id\":\"paper\",\"w0\":[15,10],\"z0\":[-1,4],\"rbar\":1}\n{\"w0\":[0.4,-0.2,0.1],\"z0\":[0,0.5,0],\"rbar\":2}\n{\"w0\":[1],\"z0\":[0.5],\"rbar\":3}\n";
    let (code, solved, _) = run(&["solve"], problems.as_bytes());
    assert_eq!(code, 0);
    let (code, out, _) = run(&["verify"], solved.as_bytes());
    assert_eq!(code, 0, "{out}");
    let r = records(&out);
    assert_eq!(r.len(), 3);
    assert_eq!(r[0]["id"], "paper");
    for rec in &r {
        assert_eq!(rec["ok"], true, "{rec}");
        for check in ["end_state", "lower_bound", "upper_bound", "turn"] {
            assert_eq!(rec["checks"][check]["ok"], true, "{rec}");
        }
    }
    // The paper's example with T one part in 1e8 too long, and a claim
    // without a law.
    let first: serde_json::Value = serde_json::from_str(solved.lines().next().unwrap()).unwrap();
    let mut late = first.clone();
    late["T"] = (first["T"].as_f64().unwrap() * (1.0 + 1e-8)).into();
    let input = format!("{late}\n{{\"w0\":[1],\"z0\":[0],\"rbar\":1,\"T\":2}}\n");
    let (code, out, _) = run(&["verify"], input.as_bytes());
    let r = records(&out);
    assert_eq!(code, 1);
    assert_eq!(r[0]["ok"], false);
    assert_eq!(r[0]["checks"]["end_state"]["ok"], false);
    assert_eq!(r[1]["error"]["kind"], "missing_field");
}
