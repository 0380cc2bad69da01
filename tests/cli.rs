//! The command-line contract: `tangent solve` records, error records, exit codes.

mod cli_common;
use cli_common::tangent;

use std::process::Command;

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
    assert_eq!(v["isa"], tangent::solver::isa());
    // The baseline build: the same cases, the same answers.
    let (code, out, _) = tangent(&["bench", "--n", "2000", "--seed", "7", "--portable"], "");
    assert_eq!(code, 0);
    let p: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(p["isa"], "baseline");
    assert_eq!(p["mean_T"], v["mean_T"]);
}

fn urdf(name: &str) -> String {
    format!("{}/robots/{name}/{name}.urdf", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn fk_then_ik_round_trips_through_the_cli() {
    let ur = urdf("ur5e");
    let q = [0.4, -1.3, 1.5, -0.9, 1.2, 0.3];
    let input = format!("{{\"q\":{q:?},\"id\":\"a\"}}\n{{\"q\":[1,2]}}\nnot json\n");
    let (code, out, _) = tangent(&["fk", "--robot", &ur, "--tip", "tool0"], &input);
    assert_eq!(code, 1);
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0]["id"], "a");
    assert_eq!(lines[1]["error"]["kind"], "joint_count");
    assert_eq!(lines[2]["error"]["kind"], "invalid_json");
    // The pose agrees with the library.
    let robot = tangent::robot::Robot::from_file(&ur).unwrap();
    let chain = robot.chain("base_link", "tool0").unwrap();
    let pose = chain.fk(&q).unwrap();
    let p: Vec<f64> = serde_json::from_value(lines[0]["position"].clone()).unwrap();
    let o: Vec<f64> = serde_json::from_value(lines[0]["orientation"].clone()).unwrap();
    assert!((nalgebra::Vector3::from_column_slice(&p) - pose.translation.vector).norm() < 1e-15);
    assert!((o[3] - pose.rotation.w).abs() < 1e-15 && (o[0] - pose.rotation.i).abs() < 1e-15);
    // Back through ik, pose target, then position-only with a seed.
    let ik_in = format!(
        "{{\"position\":{p:?},\"orientation\":{o:?}}}\n{{\"position\":{p:?},\"seed\":{q:?}}}\n\
         {{\"position\":[5,0,0]}}\n{{\"position\":[1,2]}}\n{{\"position\":[0.3,0.2,0.3],\"orientation\":[0,0,0,0]}}\n"
    );
    let (code, out, _) = tangent(&["ik", "--robot", &ur], &ik_in);
    assert_eq!(code, 1);
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 5);
    for l in &lines[..2] {
        assert_eq!(l["status"], "converged");
        let qs: Vec<f64> = serde_json::from_value(l["q"].clone()).unwrap();
        let got = chain.fk(&qs).unwrap().translation.vector;
        assert!((got - pose.translation.vector).norm() < 1e-9);
    }
    assert_eq!(lines[2]["status"], "not_converged");
    assert_eq!(lines[3]["error"]["kind"], "invalid_field");
    assert_eq!(lines[4]["error"]["kind"], "invalid_field");
}

#[test]
fn move_plans_within_the_limits_and_writes_the_joint_trajectory() {
    let csv = std::env::temp_dir().join(format!("tangent-move-{}.csv", std::process::id()));
    let args = [
        "move",
        "--robot",
        &urdf("ur5e"),
        "--q0",
        "0.3,-1.6,1.8,-1.8,-1.57,0",
        "--goal",
        "0.3,0.4,0.4",
        "--out",
        csv.to_str().unwrap(),
    ];
    let (code, out, err) = tangent(&args, "");
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(s["limits"]["ok"], true);
    assert_eq!(s["rbar_from_limits"], true);
    assert!(s["binding_above_rbar"]["joint"].is_string());
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows = text.lines().count() - 1;
    assert_eq!(rows as u64, s["samples"].as_u64().unwrap());
    assert_eq!(text.lines().next().unwrap().split(',').count(), 1 + 3 * 6);
    let _ = std::fs::remove_file(&csv);
    // Far above the found bound, with the law's timing: a violation, exit
    // status 1.
    let auto_t = s["T_law"].as_f64().unwrap();
    assert!(s["T"].as_f64().unwrap() < auto_t);
    let fast = format!("{}", 4.0 * s["rbar"].as_f64().unwrap());
    let ur5e = urdf("ur5e");
    let mut args = vec![
        "move",
        "--robot",
        &ur5e,
        "--q0",
        "0.3,-1.6,1.8,-1.8,-1.57,0",
        "--goal",
        "0.3,0.4,0.4",
        "--rbar",
        &fast,
        "--timing",
        "law",
    ];
    let (code, out, _) = tangent(&args, "");
    assert_eq!(code, 1);
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(s["limits"]["first_violation"]["limit_kind"], "velocity");
    assert_eq!(s["timing"], "law");
    assert!(s["retiming"].is_null());
    // The same path re-timed: within the limits, slowed only where a joint's
    // velocity binds, so faster than the law that fits the limits.
    args.truncate(args.len() - 2);
    let (code, out, err) = tangent(&args, "");
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(s["timing"], "optimal");
    assert_eq!(s["limits"]["ok"], true);
    let t = s["T"].as_f64().unwrap();
    assert!(t < auto_t && t > s["T_law"].as_f64().unwrap(), "{s}");
    let r = &s["retiming"];
    assert_eq!(r["T"].as_f64().unwrap(), t);
    assert_eq!(r["kept_law"], false);
    let binding = r["binding"].as_array().unwrap();
    assert!(binding
        .iter()
        .any(|b| b["constraint"] == "joint_velocity" && b["joint"] == "shoulder_pan_joint"));
    assert!(binding
        .iter()
        .any(|b| b["constraint"] == "tip_acceleration"));
    assert_eq!(binding.last().unwrap()["t"][1].as_f64().unwrap(), t);
    args.extend(["--timing", "fastest"]);
    let (code, _, err) = tangent(&args, "");
    assert_eq!(code, 2);
    assert!(err.contains("--timing"), "{err}");
}

#[test]
fn move_can_turn_the_tip_to_a_goal_orientation() {
    let args = [
        "move",
        "--robot",
        &urdf("panda"),
        "--q0",
        "0,-0.5,0,-2.2,0,1.8,0.8",
        "--goal",
        "0.4,0.1,0.4",
        "--orientation",
        "1,0,0,0",
        "--rbar",
        "1",
    ];
    let (code, out, err) = tangent(&args, "");
    assert!(code == 0 || code == 1, "{err}");
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    let q: Vec<f64> = serde_json::from_value(s["q_final"].clone()).unwrap();
    let robot = tangent::robot::Robot::from_file(urdf("panda")).unwrap();
    let chain = robot.chain("panda_link0", "panda_hand_tcp").unwrap();
    let end = chain.fk(&q).unwrap();
    let want =
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(0.0, 1.0, 0.0, 0.0));
    assert!(end.rotation.angle_to(&want) < 1e-7);
    assert!((end.translation.vector - nalgebra::Vector3::new(0.4, 0.1, 0.4)).norm() < 1e-9);
    let bad = [
        "move",
        "--robot",
        &urdf("panda"),
        "--q0",
        "0,-0.5,0,-2.2,0,1.8,0.8",
        "--goal",
        "0.4,0.1,0.4",
        "--orientation",
        "0,0,0,0",
    ];
    let (code, _, err) = tangent(&bad, "");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("orientation"), "{err}");
}

#[test]
fn robot_commands_fail_with_one_line_and_status_2() {
    let cases: Vec<Vec<String>> = vec![
        vec!["robot".into(), "info".into(), "/no/such.urdf".into()],
        vec![
            "fk".into(),
            "--robot".into(),
            urdf("ur5e"),
            "--tip".into(),
            "nowhere".into(),
        ],
        vec![
            "move".into(),
            "--robot".into(),
            urdf("ur5e"),
            "--q0".into(),
            "0,0".into(),
            "--goal".into(),
            "0.3,0.3,0.3".into(),
        ],
        vec![
            "move".into(),
            "--robot".into(),
            urdf("ur5e"),
            "--q0".into(),
            "0.3,-1.6,1.8,-1.8,-1.57,0".into(),
            "--goal".into(),
            "0.3,0.3".into(),
        ],
        vec![
            "move".into(),
            "--robot".into(),
            urdf("ur5e"),
            "--q0".into(),
            "0.3,-1.6,1.8,-1.8,-1.57,0".into(),
            "--goal".into(),
            "0.3,0.3,0.3".into(),
            "--rbar".into(),
            "-1".into(),
        ],
        vec![
            "move".into(),
            "--robot".into(),
            urdf("ur5e"),
            "--q0".into(),
            "0.3,-1.6,1.8,-1.8,-1.57,0".into(),
            "--goal".into(),
            "0.3,0.3,0.3".into(),
            "--rbar".into(),
            "fast".into(),
        ],
    ];
    for args in cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, out, err) = tangent(&a, "");
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with("tangent: "), "{err}");
    }
}

#[test]
fn robot_info_reports_the_chain_and_a_certified_workspace() {
    let (code, out, err) = tangent(
        &["robot", "info", &urdf("planar3r"), "--samples", "100000"],
        "",
    );
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["chain"]["dof"], 3);
    assert_eq!(v["chain"]["tip"], "tip");
    assert_eq!(v["joints"][0]["limits"]["velocity"], 2.0);
    let ball = &v["workspace"]["inner_ball"];
    assert!(ball["radius"].as_f64().unwrap() > 0.3);
    assert_eq!(ball["plane_normal"][2].as_f64().unwrap().abs(), 1.0);
    // The points nearest the first joint's axis and the shell's centre, the
    // 24 of the 26 surface probes that are not along the plane's normal,
    // 256 points in the outer tenth and 256 uniform points.
    assert_eq!(ball["certified"], true);
    let how = &ball["certification"];
    assert_eq!(how["probes"], 2 + 24);
    assert_eq!(how["near_surface"], 256);
    assert_eq!(how["uniform"], 256);
    assert_eq!(ball["certified_points"], 2 + 24 + 256 + 256);
    assert!(how["where"].as_str().unwrap().contains("voids"));
    let ws = &v["workspace"];
    assert!(ws["grid_cell"].as_f64().unwrap() > 0.0);
    // The planar arm's first axis is the plane's normal: the tip comes to
    // it (the void's radius is 0).
    assert!(ws["voids"]["first_axis"]["radius"].as_f64().unwrap() < 1e-9);
}

/// A model whose meshes live in a ROS package found through
/// `ROS_PACKAGE_PATH`, with exporter-style zero limits: it loads, each
/// warning is one line on stderr, and a xacro file is refused with the
/// command to expand it.
#[test]
fn ros_package_path_warnings_and_xacro_through_the_cli() {
    let root = env!("CARGO_MANIFEST_DIR");
    let dir = std::env::temp_dir().join(format!("tangent-cli-pkg-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("pkgs/arm_description/meshes")).unwrap();
    std::fs::create_dir_all(dir.join("elsewhere")).unwrap();
    std::fs::copy(
        format!("{root}/robots/panda/meshes/collision/link1.stl"),
        dir.join("pkgs/arm_description/meshes/m.stl"),
    )
    .unwrap();
    let urdf = dir.join("elsewhere/arm.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="arm"><link name="a"/>
          <link name="b"><collision><geometry><mesh filename="package://arm_description/meshes/m.stl"/></geometry></collision></link>
          <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
            <limit lower="-1" upper="1" effort="0" velocity="0"/></joint></robot>"#,
    )
    .unwrap();
    let run_with = |path: &std::path::Path, ros: Option<&std::path::Path>, extra: &[&str]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_tangent"));
        c.args([
            "robot",
            "info",
            &path.display().to_string(),
            "--samples",
            "1000",
        ]);
        c.args(extra);
        c.env_remove("ROS_PACKAGE_PATH");
        if let Some(r) = ros {
            c.env("ROS_PACKAGE_PATH", r);
        }
        let out = c.output().unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let run = |path: &std::path::Path, ros: Option<&std::path::Path>| run_with(path, ros, &[]);
    let (code, err) = run(&urdf, None);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("arm_description"), "{err}");
    // --package maps the name to a directory, whatever the URDF's place.
    let pkg = format!(
        "arm_description={}",
        dir.join("pkgs/arm_description").display()
    );
    let (code, err) = run_with(&urdf, None, &["--package", &pkg]);
    assert_eq!(code, 0, "{err}");
    // --missing-meshes skip: loads, one warning with the count and the name.
    let (code, err) = run_with(&urdf, None, &["--missing-meshes", "skip"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.lines().any(|l| l.starts_with("tangent: warning: ")
            && l.contains("1 collision element(s) skipped")
            && l.contains("package://arm_description/meshes/m.stl")),
        "{err}"
    );
    // Bad values are usage errors on one line.
    for extra in [
        &["--package", "arm_description"][..],
        &["--package", "=x"],
        &["--package", "arm_description=/no/such/dir"],
        &["--missing-meshes", "maybe"],
    ] {
        let (code, err) = run_with(&urdf, None, extra);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(err.contains("--package") || err.contains("maybe"), "{err}");
    }
    // A plan file says the same with "packages" and "missing_meshes".
    let plan = |extra: &str| {
        let file = dir.join("elsewhere/plan.json");
        std::fs::write(
            &file,
            format!(
                r#"{{"robot": "arm.urdf", "start": {{"q": [0]}}, "goal": {{"position": [0, 0, 0], "orientation": "free"}}{extra}}}"#
            ),
        )
        .unwrap();
        let mut c = Command::new(env!("CARGO_BIN_EXE_tangent"));
        c.args(["plan", &file.display().to_string()]);
        c.env_remove("ROS_PACKAGE_PATH");
        let out = c.output().unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let (code, err) = plan("");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("arm_description"), "{err}");
    let (code, err) = plan(r#", "packages": {"arm_description": "../pkgs/arm_description"}"#);
    assert_ne!(code, 2, "{err}");
    let (code, err) = plan(r#", "missing_meshes": "skip""#);
    assert_ne!(code, 2, "{err}");
    assert!(err.contains("1 collision element(s) skipped"), "{err}");
    let (code, err) = plan(r#", "missing_meshes": "sometimes""#);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("missing_meshes"), "{err}");
    let (code, err) = run(&urdf, Some(&dir.join("pkgs")));
    assert_eq!(code, 0, "{err}");
    let warnings: Vec<&str> = err.lines().collect();
    assert_eq!(warnings.len(), 2, "{err}");
    assert!(
        warnings.iter().all(|w| w.starts_with("tangent: warning: ")),
        "{err}"
    );
    assert!(
        warnings[0].contains(r#"velocity="0" read as not given"#),
        "{err}"
    );
    let xacro = dir.join("elsewhere/arm.urdf.xacro");
    std::fs::write(
        &xacro,
        r#"<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:arg name="prefix" default=""/><link name="a"/></robot>"#,
    )
    .unwrap();
    let (code, err) = run(&xacro, None);
    assert_eq!(code, 2);
    assert!(
        err.contains("this is a xacro file") && err.contains("xacro FILE > FILE.urdf"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `move --rbar auto` on a chain without acceleration limits warns that
/// only velocity limits bind; `--rbar-max` caps the bound, `--joint-accel`
/// replaces the limits (and silences the warning); bad values exit 2 naming
/// the option.
#[test]
fn move_takes_joint_acceleration_limits_and_an_rbar_cap() {
    let ur = urdf("ur5e");
    let base = [
        "move",
        "--robot",
        &ur,
        "--q0",
        "0.3,-1.6,1.8,-1.8,-1.57,0",
        "--goal",
        "0.3,0.4,0.4",
    ];
    let run = |extra: &[&str]| {
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        tangent(&args, "")
    };
    let (code, out, err) = run(&[]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("tangent: warning: ") && err.contains("--joint-accel or --rbar-max"),
        "{err}"
    );
    let free: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (code, out, err) = run(&["--rbar-max", "1.5"]);
    assert_eq!(code, 0, "{err}");
    let capped: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(capped["rbar"], 1.5);
    assert!(capped["T"].as_f64() > free["T"].as_f64());
    let (code, out, err) = run(&["--joint-accel", "0.5,0.5,0.5,1,1,1"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "{err}");
    let limited: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(limited["binding_above_rbar"]["limit_kind"], "acceleration");
    assert!(limited["rbar"].as_f64() < free["rbar"].as_f64());
    for (extra, needle) in [
        (&["--joint-accel", "1,2"][..], "--joint-accel"),
        (&["--joint-accel", "0"], "--joint-accel"),
        (&["--rbar-max", "0"], "--rbar-max"),
        (&["--rbar-max", "inf"], "--rbar-max"),
        (&["--rbar-max", "2", "--rbar", "1"], "--rbar-max"),
    ] {
        let (code, _, err) = run(extra);
        assert_eq!(code, 2, "{extra:?}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    // The bundled Panda carries Franka's acceleration limits: no warning.
    let (code, _, err) = tangent(
        &[
            "move",
            "--robot",
            &urdf("panda"),
            "--q0",
            "0,-0.785,0,-2.356,0,1.571,0.785",
            "--goal",
            "0.3074,0.0004,0.5902",
        ],
        "",
    );
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "{err}");
}

/// `move` exits by cause: 1 with one line saying why for a valid move that
/// cannot be made (goal out of reach, reachable only with another
/// orientation, a path through the void round the base axis, a start
/// velocity no bound can follow), 2 for bad input, naming the option.
#[test]
fn move_exits_one_for_moves_that_cannot_be_made_and_two_for_bad_input() {
    let ur = urdf("ur5e");
    let run = |extra: &[&str]| {
        let mut args = vec!["move", "--robot", &ur, "--q0", "0.3,-1.6,1.8,-1.8,-1.57,0"];
        args.extend_from_slice(extra);
        tangent(&args, "")
    };
    for (extra, needles) in [
        (
            &["--goal", "2,0,0.4", "--rbar", "1"][..],
            &[
                "--goal (2, 0, 0.4) is out of reach",
                "nearest tip position found is 1.04",
            ][..],
        ),
        (
            &["--goal", "1e308,0,0", "--rbar", "1"],
            &["out of reach", "1.000e308 m away"],
        ),
        (
            // Inside the void round the base axis (radius d4 - d6).
            &["--goal", "0,0,-0.2", "--rbar", "1"],
            &["out of reach", "0.0337 m away"],
        ),
        (
            &["--goal", "0.1,0.1,1.0", "--rbar", "1"],
            &[
                "within reach, but not with the start orientation held",
                "--free-orientation",
            ],
        ),
        (
            // Across the base axis: the straight path crosses the void.
            &[
                "--goal",
                "-0.414,-0.268,0.413",
                "--free-orientation",
                "--rbar",
                "1",
            ],
            &["tracking lost", "tip planned at (0.02"],
        ),
        (
            &[
                "--goal",
                "-0.414,-0.268,0.413",
                "--free-orientation",
                "--rbar-max",
                "100",
            ],
            &["no rbar in [1e-3, 1e2]", "same for every rbar"],
        ),
        (
            &[
                "--goal",
                "0.3,0.4,0.4",
                "--v0",
                "5,0,0",
                "--rbar-max",
                "100",
            ],
            &[
                "start velocity already needs joint `shoulder_lift_joint`",
                "whatever rbar",
            ],
        ),
    ] {
        let (code, out, err) = run(extra);
        assert_eq!(code, 1, "{extra:?}: {out} {err}");
        let last = err.lines().last().unwrap_or_default();
        assert_eq!(
            err.lines().filter(|l| !l.contains("warning")).count(),
            1,
            "{err}"
        );
        for n in needles {
            assert!(last.contains(n), "{extra:?}: `{last}` lacks `{n}`");
        }
    }
    for (extra, needle) in [
        (&["--goal", "0.3,0.4"][..], "--goal"),
        (&["--goal", "0.3,0.4,nan"], "--goal"),
        (&["--goal", "0.3,0.4,0.4", "--rbar", "-1"], "--rbar"),
        (&["--goal", "0.3,0.4,0.4", "--rbar", "0"], "--rbar"),
        (&["--goal", "0.3,0.4,0.4", "--rate", "0"], "--rate"),
    ] {
        let (code, _, err) = run(extra);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    let (code, _, err) = tangent(
        &[
            "move",
            "--robot",
            &ur,
            "--q0",
            "0,0,0",
            "--goal",
            "0.3,0.4,0.4",
        ],
        "",
    );
    assert_eq!(code, 2);
    assert!(err.contains("--q0 has 3 values"), "{err}");
}

/// The same move on a planar two-link arm at scales from 1 mm to 10^7 m:
/// every tolerance of the move is relative to the plan's size, so each
/// succeeds and ends at the goal to the same relative accuracy.
#[test]
fn move_tolerances_are_relative_to_the_plans_size() {
    let dir = std::env::temp_dir().join(format!("tangent-scale-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for scale in [1e-3, 1.0, 4e5, 1e7] {
        let urdf = dir.join(format!("arm-{scale}.urdf"));
        std::fs::write(
            &urdf,
            format!(
                r#"<robot name="arm"><link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
                <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
                  <limit lower="-3" upper="3" effort="1" velocity="1e9"/></joint>
                <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="{scale} 0 0"/><axis xyz="0 0 1"/>
                  <limit lower="-3" upper="3" effort="1" velocity="1e9"/></joint>
                <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="{scale} 0 0"/></joint></robot>"#
            ),
        )
        .unwrap();
        let (q1, q2) = (0.9f64, 1.2f64);
        let goal = [
            scale * (q1.cos() + (q1 + q2).cos()),
            scale * (q1.sin() + (q1 + q2).sin()),
            0.0,
        ];
        let goal = format!("{},{},{}", goal[0], goal[1], goal[2]);
        let rbar = format!("{}", scale);
        let (code, out, err) = tangent(
            &[
                "move",
                "--robot",
                urdf.to_str().unwrap(),
                "--q0",
                "0.3,0.5",
                "--goal",
                &goal,
                "--free-orientation",
                "--rbar",
                &rbar,
            ],
            "",
        );
        assert_eq!(code, 0, "scale {scale}: {err}");
        let s: serde_json::Value = serde_json::from_str(&out).unwrap();
        let error = s["max_position_error"].as_f64().unwrap();
        assert!(error <= 1e-9 * 2.0 * scale, "scale {scale}: error {error}");
        let q = s["q_final"].as_array().unwrap();
        assert!(
            (q[0].as_f64().unwrap() - q1).abs() < 1e-8,
            "scale {scale}: {q:?}"
        );
        assert!(
            (q[1].as_f64().unwrap() - q2).abs() < 1e-8,
            "scale {scale}: {q:?}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
