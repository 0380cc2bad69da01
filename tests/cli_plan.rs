//! `tangent plan`, `tangent robot srdf` and `tangent move --scene`: the
//! report, the CSV, exit codes 0 / 1 / 2 and one-line errors.

use std::process::Command;

mod cli_common;

/// `tangent ARGS` with nothing on standard input.
fn tangent(args: &[&str]) -> (i32, String, String) {
    cli_common::tangent(args, "")
}

fn root(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// A scratch folder for the files a test writes, removed when the test
/// ends (also when it fails).
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("tangent-cli-plan-{name}-"))
        .tempdir()
        .unwrap()
}

#[test]
fn plan_finds_the_detour_and_writes_tip_and_joint_columns() {
    let tmp = scratch("detour");
    let dir = tmp.path();
    let csv = dir.join("plan.csv");
    let (code, out, err) = tangent(&[
        "plan",
        &root("examples/scenes/ur5e_plan.json"),
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(report["status"], "ok");
    assert_eq!(report["collision_free"], true);
    assert_eq!(report["method"], "via");
    assert_eq!(report["first_contact"]["with"], "post");
    assert!(!report["via"].as_array().unwrap().is_empty());
    assert!(report["clearance"]["min"].as_f64().unwrap() > 0.01);
    assert_eq!(report["limits"]["ok"], true);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &header[..10],
        &["t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"]
    );
    assert_eq!(header[10], "q:shoulder_pan_joint");
    assert_eq!(header.len(), 10 + 18);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len() as u64, report["samples"].as_u64().unwrap());
    let last = rows.last().unwrap();
    for (i, g) in [0.414, -0.268, 0.413].iter().enumerate() {
        assert!((last[1 + i] - g).abs() < 1e-9);
    }
    assert!((last[0] - report["T"].as_f64().unwrap()).abs() < 1e-12);
    // Re-timed within the joint limits: every leg faster than its law,
    // joint velocities and accelerations binding where the report says.
    assert_eq!(report["timing"], "optimal");
    let (t, t_law) = (
        report["T"].as_f64().unwrap(),
        report["T_law"].as_f64().unwrap(),
    );
    assert!(t < 0.8 * t_law, "{t} vs {t_law}");
    // The README's figures.
    assert!(
        (t - 0.5256).abs() < 5e-5 && (t_law - 0.7513).abs() < 5e-5,
        "{t} {t_law}"
    );
    assert_eq!(report["samples"], 528);
    for leg in report["legs"].as_array().unwrap() {
        assert_eq!(leg["retimed"], true);
        // Re-timed under the automatic cap, not the law's bound.
        assert_eq!(leg["tip_bound"], 1000.0);
        assert!(leg["rbar"].as_f64().unwrap() < 12.0);
        assert!(leg["T"].as_f64().unwrap() < leg["T_law"].as_f64().unwrap());
        let binding = leg["binding"].as_array().unwrap();
        if leg == &report["legs"][0] {
            // The README's figures: shoulder_pan's acceleration to s = 0.388.
            assert_eq!(binding[0]["joint"], "shoulder_pan_joint");
            assert_eq!(binding[0]["s"][1].as_f64().unwrap(), 0.388);
            assert!((binding[0]["t"][1].as_f64().unwrap() - 0.0785).abs() < 5e-5);
        }
        assert!(binding.iter().any(|b| b["constraint"] == "joint_velocity"));
        assert!(binding
            .iter()
            .any(|b| b["constraint"] == "joint_acceleration"));
    }
    // The tip's columns are the re-timed motion's: its velocity is the
    // derivative of its position.
    for w in rows.windows(3).step_by(7) {
        let h = w[2][0] - w[0][0];
        if (w[1][0] - w[0][0] - 0.5 * h).abs() < 1e-12 {
            for k in 0..3 {
                let v = (w[2][1 + k] - w[0][1 + k]) / h;
                assert!((v - w[1][4 + k]).abs() < 2e-3, "{v} vs {}", w[1][4 + k]);
            }
        }
    }
    // With the law's timing: the law's T, legs not re-timed.
    let law = dir.join("law.json");
    let text = std::fs::read_to_string(root("examples/scenes/ur5e_plan.json"))
        .unwrap()
        .replace(
            "\"rbar\": \"auto\",",
            "\"rbar\": \"auto\", \"timing\": \"law\",",
        )
        .replace("../../robots", &root("robots"))
        .replace(
            "\"ur5e_table.json\"",
            &format!("\"{}\"", root("examples/scenes/ur5e_table.json")),
        );
    std::fs::write(&law, text).unwrap();
    let (code, out, err) = tangent(&["plan", law.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(report["timing"], "law");
    assert_eq!(report["T"], report["T_law"]);
    assert!(report["legs"]
        .as_array()
        .unwrap()
        .iter()
        .all(|l| l["retimed"] == false));
    assert!((report["T"].as_f64().unwrap() - t_law).abs() < 1e-3 * t_law);
    // A timing that is neither is an error naming the field.
    std::fs::write(
        &law,
        std::fs::read_to_string(&law)
            .unwrap()
            .replace("\"law\"", "\"fast\""),
    )
    .unwrap();
    let (code, _, err) = tangent(&["plan", law.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("timing"), "{err}");
}

/// `"rbar_max"` caps the automatic bound and `"joint_accel"` replaces the
/// URDF's acceleration limits (the UR5e has none: without either, a
/// warning says that only velocity limits bind).
#[test]
fn plan_files_take_an_rbar_cap_and_joint_acceleration_limits() {
    let tmp = scratch("accel");
    let dir = tmp.path();
    let run = |extra: &str| {
        let plan = dir.join("plan.json");
        std::fs::write(
            &plan,
            format!(
                r#"{{"robot": "{}", "start": {{"q": [0.3, -1.6, 1.8, -1.8, -1.57, 0.0]}}, "goal": {{"position": [0.3, 0.4, 0.4]}}{extra}}}"#,
                root("robots/ur5e/ur5e.urdf")
            ),
        )
        .unwrap();
        let (code, out, err) = tangent(&["plan", plan.to_str().unwrap()]);
        assert_eq!(code, 0, "{extra}: {err}");
        (
            serde_json::from_str::<serde_json::Value>(&out).unwrap(),
            err,
        )
    };
    let (free, err) = run("");
    assert!(err.contains("\"joint_accel\" or \"rbar_max\""), "{err}");
    let (capped, err) = run(r#", "rbar_max": 1.25"#);
    assert!(err.is_empty(), "{err}");
    assert_eq!(capped["rbar"], 1.25);
    let (limited, err) = run(r#", "joint_accel": 0.5"#);
    assert!(err.is_empty(), "{err}");
    assert_eq!(limited["binding_above_rbar"]["limit_kind"], "acceleration");
    assert_eq!(limited["binding_above_rbar"]["limit"], 0.5);
    assert!(limited["rbar"].as_f64() < free["rbar"].as_f64());
}

#[test]
fn plan_without_search_exits_one_and_says_why() {
    let tmp = scratch("nosearch");
    let dir = tmp.path();
    let plan = dir.join("plan.json");
    let scene = root("examples/scenes/ur5e_table.json");
    std::fs::write(
        &plan,
        format!(
            r#"{{"robot": "{}", "scene": "{scene}", "start": {{"q": [0.3, -1.6, 1.8, -1.8, -1.57, 0.0]}},
               "goal": {{"position": [0.414, -0.268, 0.413]}}, "search": {{"enabled": false}}}}"#,
            root("robots/ur5e/ur5e.urdf")
        ),
    )
    .unwrap();
    let (code, out, _) = tangent(&["plan", plan.to_str().unwrap()]);
    assert_eq!(code, 1);
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(report["status"], "collision");
    assert_eq!(report["collision_free"], false);
    assert_eq!(report["first_contact"]["with"], "post");
    assert!(report["reason"].as_str().unwrap().contains("post"));
}

#[test]
fn bad_plan_files_exit_two_with_one_line() {
    let tmp = scratch("bad");
    let dir = tmp.path();
    let urdf = root("robots/ur5e/ur5e.urdf");
    let cases = [
        ("{", "invalid JSON"),
        (
            r#"{"start": {"q": [0]}, "goal": {"position": [0, 0, 0]}}"#,
            "robot: missing",
        ),
        (
            &format!(r#"{{"robot": "{urdf}", "goal": {{"position": [0, 0, 0]}}}}"#),
            "start: missing",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0, 0, 0, 0]}}, "goal": {{"position": [0, 0]}}}}"#
            ),
            "goal.position",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0]}}, "goal": {{"position": [0.3, 0.3, 0.3]}}}}"#
            ),
            "q0 has 3 values",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0, 0, 0, 0]}}, "goal": {{"position": [0.3, 0.3, 0.3]}}, "rbar": -2}}"#
            ),
            "rbar",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0, 0, 0, 0]}}, "goal": {{"position": [0.3, 0.3, 0.3]}}, "scene": {{"obstacles": [{{"shape": "box"}}]}}}}"#
            ),
            "obstacles[0] (`obstacle[0]`).size",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0, 0, 0, 0]}}, "goal": {{"position": [0.3, 0.3, 0.3]}}, "srdf": "none.srdf"}}"#
            ),
            "none.srdf",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0, 0, 0, 0]}}, "goal": {{"position": [0.3, 0.3, 0.3]}}, "speed": 1}}"#
            ),
            "speed: unknown field",
        ),
        (
            r#"{"robot": "nope.urdf", "start": {"q": [0]}, "goal": {"position": [0, 0, 0]}}"#,
            "nope.urdf",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0, 0, 0, 0]}}, "goal": {{"position": [0.3, 0.3, 0.3]}}, "rbar": 2, "rbar_max": 1}}"#
            ),
            "rbar_max: caps",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0, 0, 0, 0]}}, "goal": {{"position": [0.3, 0.3, 0.3]}}, "rbar_max": 0}}"#
            ),
            "rbar_max: must be positive",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0, 0, 0, 0]}}, "goal": {{"position": [0.3, 0.3, 0.3]}}, "joint_accel": [1, 2]}}"#
            ),
            "joint_accel has 2 values but the chain has 6 joints",
        ),
        (
            &format!(
                r#"{{"robot": "{urdf}", "start": {{"q": [0, 0, 0, 0, 0, 0]}}, "goal": {{"position": [0.3, 0.3, 0.3]}}, "joint_accel": -1}}"#
            ),
            "joint_accel: must be positive",
        ),
    ];
    for (i, (text, expect)) in cases.iter().enumerate() {
        let plan = dir.join(format!("plan{i}.json"));
        std::fs::write(&plan, text).unwrap();
        let (code, out, err) = tangent(&["plan", plan.to_str().unwrap()]);
        assert_eq!(code, 2, "case {i}: {out} {err}");
        assert!(err.contains(expect), "case {i}: `{err}` lacks `{expect}`");
        assert_eq!(err.trim_end().lines().count(), 1, "case {i}: {err}");
    }
}

#[test]
fn robot_srdf_writes_moveits_rules_and_move_checks_a_scene() {
    let (code, out, _) = tangent(&[
        "robot",
        "srdf",
        &root("robots/ur5e/ur5e.urdf"),
        "--samples",
        "500",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("N = 500") && out.contains(r#"reason="Adjacent""#));
    let srdf = tangent::collision::Srdf::parse(&out, std::path::Path::new("<stdout>")).unwrap();
    assert!(srdf.disabled.iter().any(|p| p.reason == "Never"));
    let (code, _, err) = tangent(&[
        "robot",
        "srdf",
        &root("robots/ur5e/ur5e.urdf"),
        "--samples",
        "0",
    ]);
    assert_eq!((code, err.lines().count()), (2, 1));
    // The README's move passes the post; the scene check reports it.
    let args = [
        "move",
        "--robot",
        &root("robots/ur5e/ur5e.urdf"),
        "--base",
        "base_link",
        "--q0",
        "0.3,-1.6,1.8,-1.8,-1.57,0",
        "--goal",
        "0.414,-0.268,0.413",
        "--scene",
        &root("examples/scenes/ur5e_table.json"),
    ];
    let (code, out, _) = tangent(&args);
    assert_eq!(code, 1);
    let summary: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(summary["collision"]["status"], "contact");
    assert_eq!(summary["collision"]["first_contact"]["with"], "post");
    let mut open = args.to_vec();
    open[8] = "0.3,0.4,0.4";
    let (code, out, err) = tangent(&open);
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(summary["collision"]["collision_free"], true);
    let (code, _, err) = tangent(&[&args[..], &["--padding", "-1"]].concat());
    assert_eq!(code, 2);
    assert!(err.contains("--padding"), "{err}");
}

/// `--ros-json`: the same samples as the CSV, in the layout of ROS's
/// trajectory_msgs/JointTrajectory.
#[test]
fn plan_writes_the_trajectory_as_a_ros_joint_trajectory() {
    use tangent::format::ros::duration;
    assert_eq!(duration(0.0), (0, 0));
    assert_eq!(duration(0.001), (0, 1_000_000));
    assert_eq!(duration(1.5), (1, 500_000_000));
    assert_eq!(duration(2.9999999999), (3, 0));
    let tmp = scratch("ros");
    let dir = tmp.path();
    let (csv, ros) = (dir.join("plan.csv"), dir.join("plan.json"));
    let (code, out, err) = tangent(&[
        "plan",
        &root("examples/scenes/ur5e_plan.json"),
        "--out",
        csv.to_str().unwrap(),
        "--ros-json",
        ros.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(report["trajectory_ros_json"], ros.to_str().unwrap());
    let msg: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&ros).unwrap()).unwrap();
    assert_eq!(msg["header"]["frame_id"], "base_link");
    let names: Vec<&str> = msg["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for (k, n) in names.iter().enumerate() {
        assert_eq!(header[10 + k], format!("q:{n}"));
    }
    let points = msg["points"].as_array().unwrap();
    assert_eq!(points.len() as u64, report["samples"].as_u64().unwrap());
    let mut last_ns = -1i64;
    for (p, line) in points.iter().zip(lines) {
        let row: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let tf = &p["time_from_start"];
        let ns = tf["sec"].as_i64().unwrap() * 1_000_000_000 + tf["nanosec"].as_i64().unwrap();
        assert!((ns as f64 - row[0] * 1e9).abs() <= 0.5 + 1e-6 * row[0] * 1e9 * 1e-9);
        assert!(ns > last_ns, "times must increase");
        last_ns = ns;
        for (k, key) in ["positions", "velocities", "accelerations"]
            .iter()
            .enumerate()
        {
            let v: Vec<f64> = serde_json::from_value(p[*key].clone()).unwrap();
            assert_eq!(&v[..], &row[10 + 6 * k..16 + 6 * k], "{key}");
        }
        assert_eq!(p["effort"].as_array().unwrap().len(), 0);
    }
}

/// `tangent stream`: one JSON line per sample at uniform times, at the
/// plan's own states, paced with `--realtime`; nothing streamed for a plan
/// that is not ok; a reader that closes the pipe ends it with status 0.
#[test]
fn stream_writes_samples_as_json_lines() {
    let plan = root("examples/scenes/ur5e_plan.json");
    let (code, out, err) = tangent(&["stream", &plan, "--rate", "250"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let file = tangent::format::plan::PlanFile::read(plan.as_ref()).unwrap();
    let planner = file.planner().unwrap();
    let path = planner.plan(&file.request).unwrap().path.unwrap();
    let tf = path.t_final();
    assert_eq!(lines.len(), (tf * 250.0).floor() as usize + 2);
    let mut s = tangent::planner::PathSample::new(6);
    for (k, l) in lines.iter().enumerate() {
        let t = l["t"].as_f64().unwrap();
        assert_eq!(
            t,
            if k + 1 == lines.len() {
                tf
            } else {
                k as f64 / 250.0
            }
        );
        path.at(t, &mut s);
        let q: Vec<f64> = serde_json::from_value(l["q"].clone()).unwrap();
        let x: Vec<f64> = serde_json::from_value(l["position"].clone()).unwrap();
        assert_eq!(q, s.q);
        assert_eq!(x, s.tip[0].as_slice());
    }
    let last = lines.last().unwrap();
    let v: Vec<f64> = serde_json::from_value(last["velocity"].clone()).unwrap();
    assert!(v.iter().all(|c| c.abs() < 1e-9));
    // Paced: the last line comes no sooner than T after the first.
    let clock = std::time::Instant::now();
    let (code, out, _) = tangent(&["stream", &plan, "--rate", "50", "--realtime"]);
    assert_eq!(code, 0);
    assert!(clock.elapsed().as_secs_f64() >= tf);
    assert_eq!(out.lines().count(), (tf * 50.0).floor() as usize + 2);
    // Not ok: exit 1, one line, nothing on stdout.
    let tmp = scratch("stream");
    let dir = tmp.path();
    let blocked = dir.join("blocked.json");
    let text = std::fs::read_to_string(&plan)
        .unwrap()
        .replace("\"enabled\": true", "\"enabled\": false")
        .replace("../../robots", &root("robots"))
        .replace(
            "\"ur5e_table.json\"",
            &format!("\"{}\"", root("examples/scenes/ur5e_table.json")),
        );
    std::fs::write(&blocked, text).unwrap();
    let (code, out, err) = tangent(&["stream", blocked.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(out.is_empty());
    assert!(err.contains("collision"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let (code, _, err) = tangent(&["stream", &plan, "--rate", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("--rate"), "{err}");
    // A reader that stops after one line.
    let mut child = Command::new(env!("CARGO_BIN_EXE_tangent"))
        .args(["stream", &plan, "--rate", "100000"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    {
        use std::io::BufRead;
        let mut reader = std::io::BufReader::new(child.stdout.take().unwrap());
        let mut first = String::new();
        reader.read_line(&mut first).unwrap();
        assert!(first.starts_with("{\"t\":0.0"));
    }
    assert_eq!(child.wait().unwrap().code(), Some(0));
}

/// `tangent plan --batch`: one report line per record, in order, ids
/// echoed as given, a bad record an error record while the rest go on, the
/// same answers on one worker as on all.
#[test]
fn plan_batch_answers_every_record_in_order() {
    let tmp = scratch("batch");
    let dir = tmp.path();
    let batch = dir.join("batch.jsonl");
    let mut text = std::fs::read_to_string(root("examples/scenes/batch.jsonl"))
        .unwrap()
        .replace("../../robots", &root("robots"));
    for name in ["ur5e", "panda", "iiwa14"] {
        let scene = format!("\"{name}_table.json\"");
        text = text.replace(
            &scene,
            &format!(
                "\"{}\"",
                root(&format!("examples/scenes/{name}_table.json"))
            ),
        );
    }
    text.push_str("\n{\"id\": 1000000000000000000000000000123, \"robot\": 3}\nnot json\n");
    std::fs::write(&batch, &text).unwrap();
    let run = |threads: &str| {
        let (code, out, err) = tangent(&[
            "plan",
            "--batch",
            batch.to_str().unwrap(),
            "--threads",
            threads,
        ]);
        assert_eq!(code, 1, "{err}");
        out
    };
    let out = run("2");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 9);
    let ids: Vec<String> = lines.iter().map(|l| l["id"].to_string()).collect();
    assert_eq!(
        ids[..4],
        [
            "\"ur5e-0\"",
            "\"ur5e-1\"",
            "\"ur5e-2\"",
            "\"missing-robot\""
        ]
    );
    for (k, l) in lines.iter().enumerate() {
        let n = l["line"].as_u64().unwrap() as usize;
        assert_eq!(n, if k < 7 { k + 1 } else { k + 2 }, "{l}");
    }
    assert_eq!(lines[0]["status"], "ok");
    assert!((lines[0]["T"].as_f64().unwrap() - 0.5256).abs() < 5e-5);
    assert_eq!(lines[3]["error"]["kind"], "invalid_plan");
    assert!(lines[3]["error"]["message"]
        .as_str()
        .unwrap()
        .contains("none.urdf"));
    assert_eq!(lines[4]["status"], "collision");
    assert_eq!(lines[7]["error"]["kind"], "invalid_plan");
    assert!(out
        .lines()
        .nth(7)
        .unwrap()
        .starts_with("{\"id\":1000000000000000000000000000123,"));
    assert_eq!(lines[8]["error"]["kind"], "invalid_json");
    // One worker: the same answers (but the planning time).
    let strip = |s: &str| -> Vec<serde_json::Value> {
        s.lines()
            .map(|l| {
                let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
                if let Some(o) = v.as_object_mut() {
                    o.remove("planning_ms");
                    if let Some(s) = o.get_mut("search").and_then(|s| s.as_object_mut()) {
                        s.remove("elapsed_ms");
                    }
                }
                v
            })
            .collect()
    };
    assert_eq!(strip(&run("1")), strip(&out));
    let (code, _, err) = tangent(&["plan", "--batch", batch.to_str().unwrap(), "--out", "x.csv"]);
    assert_eq!(code, 2, "{err}");
}
