//! `tangent plot` and `tangent view` from the command line: the files they
//! write, their summaries, and bad input as one line with exit status 2.

mod cli_common;

use std::path::{Path, PathBuf};

fn tangent(args: &[&str]) -> (i32, String, String) {
    cli_common::tangent(args, "")
}

fn root(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(rel)
        .display()
        .to_string()
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-plot");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn plot_solve_writes_figure_one_and_a_summary() {
    let out = scratch("fig1.svg");
    let o = out.display().to_string();
    let (code, stdout, stderr) = tangent(&[
        "plot", "solve", "--w0", "15,10", "--z0", "-1,4", "--rbar", "1", "--out", &o,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let summary: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(summary["marks"], 26);
    assert_eq!(
        (summary["T"].as_f64().unwrap() * 1000.0).round() / 1000.0,
        12.641
    );
    let svg = std::fs::read_to_string(&out).unwrap();
    roxmltree::Document::parse(&svg).unwrap();
    // Without --out the SVG goes to standard output.
    let (code, stdout, _) = tangent(&[
        "plot", "solve", "--w0", "1,0,0", "--z0", "0,1,0", "--rbar", "2", "--marks", "4",
    ]);
    assert_eq!(code, 0);
    assert!(stdout.starts_with("<svg"));
    roxmltree::Document::parse(&stdout).unwrap();
}

#[test]
fn plot_plan_and_view_write_their_files() {
    let svg = scratch("ur5e.svg");
    let plan = root("examples/scenes/ur5e_plan.json");
    let (code, stdout, stderr) =
        tangent(&["plot", "plan", &plan, "--out", &svg.display().to_string()]);
    assert_eq!(code, 0, "{stderr}");
    let summary: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(summary["status"], "ok");
    assert_eq!(summary["samples"], 528);
    assert!(summary["min_sampled_clearance"].as_f64().unwrap() > 0.01);
    roxmltree::Document::parse(&std::fs::read_to_string(&svg).unwrap()).unwrap();
    let html = scratch("ur5e.html");
    let h = html.display().to_string();
    let view = |extra: &[&str]| -> serde_json::Value {
        let (code, stdout, stderr) = tangent(&[&["view", &plan, "--out", &h], extra].concat());
        assert_eq!(code, 0, "{stderr}");
        serde_json::from_str(stdout.trim()).unwrap()
    };
    // The README's "about 0.5 MB" is the default 240 frames.
    let default = view(&[]);
    assert_eq!(default["frames"], 240);
    let bytes = default["bytes"].as_f64().unwrap();
    assert!((0.4e6..0.6e6).contains(&bytes), "{bytes} bytes");
    let summary = view(&["--frames", "60"]);
    assert_eq!(summary["frames"], 60);
    let page = std::fs::read_to_string(&html).unwrap();
    assert_eq!(summary["bytes"].as_u64().unwrap() as usize, page.len());
    assert!(page.starts_with("<!DOCTYPE html>"));
}

#[test]
fn bad_input_is_one_line_and_exit_two() {
    let plan = root("examples/scenes/ur5e_plan.json");
    let dir = scratch("no-such-dir/x.svg").display().to_string();
    let cases: Vec<Vec<&str>> = vec![
        vec![
            "plot", "solve", "--w0", "nan,0", "--z0", "0,1", "--rbar", "1",
        ],
        vec![
            "plot", "solve", "--w0", "1,0", "--z0", "0,1", "--rbar", "-1",
        ],
        vec!["plot", "solve", "--w0", "1,0", "--z0", "0,1", "--rbar", "0"],
        vec![
            "plot", "solve", "--w0", "1,0", "--z0", "0,1", "--rbar", "1", "--every", "0",
        ],
        vec![
            "plot", "solve", "--w0", "1,0", "--z0", "0,1", "--rbar", "1", "--every", "inf",
        ],
        vec![
            "plot", "solve", "--w0", "1e6,0", "--z0", "0,1", "--rbar", "1", "--every", "1e-3",
        ],
        vec![
            "plot", "solve", "--w0", "1,0", "--z0", "0,1", "--rbar", "1", "--marks", "0",
        ],
        vec![
            "plot", "solve", "--w0", "1,0", "--z0", "0,1", "--rbar", "1", "--out", &dir,
        ],
        vec!["plot", "plan", "/no/such/plan.json"],
        vec!["plot", "plan", &plan, "--out", &dir],
        vec!["view", "/no/such/plan.json"],
        vec!["view", &plan, "--frames", "1"],
        vec!["view", &plan, "--out", &dir],
    ];
    for args in cases {
        let (code, stdout, stderr) = tangent(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}: {stdout}");
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
    }
}

#[test]
fn a_plan_without_a_path_cannot_be_plotted_but_can_be_viewed() {
    let dir = scratch("unreachable");
    std::fs::create_dir_all(&dir).unwrap();
    let mut plan: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root("examples/scenes/ur5e_plan.json")).unwrap(),
    )
    .unwrap();
    plan["robot"] = root("robots/ur5e/ur5e.urdf").into();
    plan["scene"] = root("examples/scenes/ur5e_table.json").into();
    plan["goal"]["position"] = serde_json::json!([3.0, 0.0, 0.5]);
    let file = dir.join("plan.json");
    std::fs::write(&file, plan.to_string()).unwrap();
    let f = file.display().to_string();
    let (code, stdout, stderr) = tangent(&["plot", "plan", &f]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stdout.is_empty());
    assert!(stderr.contains("unreachable"), "{stderr}");
    let html = dir.join("view.html").display().to_string();
    let (code, stdout, stderr) = tangent(&["view", &f, "--out", &html]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("\"status\":\"unreachable\""));
}
