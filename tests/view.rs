//! The plan's HTML page: its embedded data against forward kinematics and
//! the planner's reports, the page's safety (nothing fetched, names that
//! look like markup), and, where Chromium is installed, screenshots of the
//! page at t = 0 and t = T and of the SVG figures.
//!
//! `.ci/run` installs Chromium and sets `TANGENT_REQUIRE_CHROMIUM=1`, so the
//! screenshots are taken there; elsewhere they run when `chromium` is found.

use nalgebra::{Matrix3, Vector3};
use serde_json::Value;
use std::path::{Path, PathBuf};
use tangent::format::plan::PlanFile;
use tangent::planner::{PlanResult, PlanStatus, Planner};
use tangent::view::{plan_html, view_data, ViewError, ViewOptions};

fn bundled(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/scenes")
        .join(name)
}

fn planned(plan: &PlanFile) -> (Planner, PlanResult) {
    let planner = plan.planner().unwrap();
    let result = planner.plan(&plan.request).unwrap();
    (planner, result)
}

/// The JSON inside the page's data element.
fn embedded(html: &str) -> Value {
    let open = "<script type=\"application/json\" id=\"tangent-data\">";
    let start = html.find(open).expect("data element") + open.len();
    let end = start + html[start..].find("</script>").expect("closed");
    serde_json::from_str(&html[start..end]).expect("the data is JSON")
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// A 12-number pose applied to a point.
fn apply(p: &[f64], x: Vector3<f64>) -> Vector3<f64> {
    let r = Matrix3::from_row_slice(&p[..9]);
    r * x + Vector3::new(p[9], p[10], p[11])
}

#[test]
fn the_frames_put_the_tip_on_the_planned_path() {
    let plan = PlanFile::read(&bundled("ur5e_plan.json")).unwrap();
    let (planner, result) = planned(&plan);
    let options = ViewOptions::default();
    let data = view_data(&planner, &plan.request, &result, &options).unwrap();
    let path = result.path.as_ref().unwrap();
    let times = numbers(&data["times"]);
    assert_eq!(times.len(), options.frames);
    assert_eq!(times[0], 0.0);
    assert_eq!(*times.last().unwrap(), path.t_final());
    assert!(times.windows(2).all(|w| w[1] > w[0]));
    let dof = planner.chain().dof();
    let offset = numbers(&data["tip_offset"]);
    // The chain's last frame from the joint positions (forward
    // kinematics), times the tip offset, is the planned tip (Cartesian,
    // from the law) to single precision.
    let mut worst: f64 = 0.0;
    for (k, frame) in data["frames"].as_array().unwrap().iter().enumerate() {
        let f = numbers(frame);
        assert_eq!(f.len(), 12 * dof);
        let last = &f[12 * (dof - 1)..];
        let r = Matrix3::from_row_slice(&last[..9]);
        let tip = apply(last, Vector3::new(offset[9], offset[10], offset[11]));
        let planned = Vector3::from_vec(numbers(&data["tip"][k]));
        worst = worst.max((tip - planned).norm());
        // Rotations stay rotations.
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-6);
    }
    assert!(worst < 2e-6, "FK tip off the planned tip by {worst} m");
    // Bodies: every link with collision geometry, valid triangles.
    let bodies = data["bodies"].as_array().unwrap();
    assert_eq!(bodies.len(), planner.model().bodies().len());
    for b in bodies {
        let n = b["positions"].as_array().unwrap().len();
        assert!(n > 0 && n % 3 == 0);
        let idx = b["indices"].as_array().unwrap();
        assert!(!idx.is_empty() && idx.len() % 3 == 0);
        assert!(idx.iter().all(|i| (i.as_u64().unwrap() as usize) < n / 3));
        assert!(b["frame"].as_u64().unwrap() as usize <= dof);
    }
    // Obstacles: the scene's, a half-space as one square.
    let obstacles = data["obstacles"].as_array().unwrap();
    assert_eq!(obstacles.len(), planner.scene().len());
    for o in obstacles {
        if o["kind"] == "half_space" {
            assert_eq!(o["positions"].as_array().unwrap().len(), 12);
            assert_eq!(o["indices"].as_array().unwrap().len(), 6);
        }
    }
    // The mark is the shown path's closest approach.
    let c = path.collision.clearance.as_ref().unwrap();
    assert_eq!(data["mark"]["kind"], "closest_approach");
    assert_eq!(data["mark"]["t"].as_f64().unwrap(), c.t);
    assert_eq!(data["mark"]["link"], c.link.as_str());
    assert_eq!(data["mark"]["with"]["name"], c.with.name());
    assert_eq!(data["mark"]["distance"].as_f64().unwrap(), c.min);
    assert_eq!(data["via"].as_array().unwrap().len(), path.via().len());
    assert_eq!(data["status"], "ok");
}

#[test]
fn the_page_carries_its_data_and_fetches_nothing() {
    let plan = PlanFile::read(&bundled("ur5e_plan.json")).unwrap();
    let (planner, result) = planned(&plan);
    let options = ViewOptions {
        frames: 30,
        ..ViewOptions::default()
    };
    let html = plan_html(&planner, &plan.request, &result, &options).unwrap();
    let data = view_data(&planner, &plan.request, &result, &options).unwrap();
    assert_eq!(embedded(&html), data);
    for fetch in [
        "src=",
        "href=",
        "import(",
        "fetch(",
        "XMLHttpRequest",
        "url(",
    ] {
        assert!(!html.contains(fetch), "the page contains `{fetch}`");
    }
    // The only external-looking text is SVG's namespace-free canvas code:
    // no scheme at all.
    assert!(!html.contains("http:") && !html.contains("https:"));
}

#[test]
fn names_that_look_like_markup_stay_data() {
    // An obstacle named to close the data element and run a script.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("view-markup");
    std::fs::create_dir_all(&dir).unwrap();
    let evil = "</script><script>alert(1)</script>{{DATA}}";
    let scene = serde_json::json!({"obstacles": [
        {"name": evil, "shape": "box", "size": [0.1, 0.1, 0.1], "position": [0.6, 0.6, 0.6]}
    ]});
    std::fs::write(dir.join("scene.json"), scene.to_string()).unwrap();
    let mut plan: Value =
        serde_json::from_str(&std::fs::read_to_string(bundled("ur5e_plan.json")).unwrap()).unwrap();
    plan["robot"] = bundled("../../robots/ur5e/ur5e.urdf")
        .display()
        .to_string()
        .into();
    plan["scene"] = "scene.json".into();
    plan["search"]["enabled"] = false.into();
    let plan = PlanFile::from_value(&plan, &dir.join("plan.json")).unwrap();
    let (planner, result) = planned(&plan);
    let options = ViewOptions {
        title: "<b>&title</b>".into(),
        frames: 3,
        ..ViewOptions::default()
    };
    let html = plan_html(&planner, &plan.request, &result, &options).unwrap();
    assert_eq!(
        html.matches("</script>").count(),
        2,
        "one for the data, one for the code"
    );
    assert!(html.contains("<title>&lt;b&gt;&amp;title&lt;/b&gt;</title>"));
    let data = embedded(&html);
    assert_eq!(data["obstacles"][0]["name"], evil);
    assert_eq!(data["title"], "<b>&title</b>");
}

#[test]
fn a_colliding_move_marks_its_first_contact() {
    let mut plan = PlanFile::read(&bundled("ur5e_plan.json")).unwrap();
    plan.request.search.enabled = false; // the direct move hits the post
    let (planner, result) = planned(&plan);
    assert_eq!(result.status, PlanStatus::Collision);
    let contact = result
        .path
        .as_ref()
        .unwrap()
        .collision
        .first_contact
        .clone()
        .unwrap();
    let data = view_data(&planner, &plan.request, &result, &ViewOptions::default()).unwrap();
    assert_eq!(data["mark"]["kind"], "first_contact");
    assert_eq!(data["mark"]["t"].as_f64().unwrap(), contact.t);
    assert_eq!(data["mark"]["link"], contact.link.as_str());
    assert_eq!(data["mark"]["with"]["name"], "post");
    assert_eq!(data["mark"]["depth"].as_f64().unwrap(), contact.depth);
    assert_eq!(data["status"], "collision");
}

#[test]
fn an_unreachable_goal_shows_the_start() {
    let mut plan = PlanFile::read(&bundled("ur5e_plan.json")).unwrap();
    plan.request.goal = Vector3::new(3.0, 0.0, 0.5); // beyond the arm's reach
    let (planner, result) = planned(&plan);
    assert_eq!(result.status, PlanStatus::Unreachable);
    assert!(result.path.is_none());
    let data = view_data(&planner, &plan.request, &result, &ViewOptions::default()).unwrap();
    assert_eq!(numbers(&data["times"]), vec![0.0]);
    let start = planner
        .chain()
        .fk(&plan.request.q0)
        .unwrap()
        .translation
        .vector;
    let tip = Vector3::from_vec(numbers(&data["tip"][0]));
    assert!((tip - start).norm() < 1e-12);
    assert!(data["mark"].is_null());
    assert_eq!(data["status"], "unreachable");
}

#[test]
fn bad_options_and_a_bad_start_are_rejected() {
    let plan = PlanFile::read(&bundled("ur5e_plan.json")).unwrap();
    let (planner, result) = planned(&plan);
    for frames in [0, 1, 10_001] {
        let o = ViewOptions {
            frames,
            ..ViewOptions::default()
        };
        let e = view_data(&planner, &plan.request, &result, &o).unwrap_err();
        assert!(
            matches!(e, ViewError::InvalidOption { field: "frames", value, .. } if value == frames as f64)
        );
    }
    let o = ViewOptions {
        path_points: 1,
        ..ViewOptions::default()
    };
    assert!(matches!(
        view_data(&planner, &plan.request, &result, &o),
        Err(ViewError::InvalidOption {
            field: "path_points",
            ..
        })
    ));
    let mut request = plan.request.clone();
    request.q0 = vec![0.0; 3];
    assert!(matches!(
        view_data(&planner, &request, &result, &ViewOptions::default()),
        Err(ViewError::Start(_))
    ));
}

#[test]
fn drawn_surfaces_lie_on_the_collision_shapes() {
    use parry3d_f64::math::Pose;
    use parry3d_f64::shape::SharedShape;
    use tangent::collision::adapter::{pose, vector};
    let plan = PlanFile::read(&bundled("ur5e_plan.json")).unwrap();
    let planner = plan.planner().unwrap();
    let probe = SharedShape::ball(1e-12);
    // Every obstacle's drawn vertex is on its shape (a cylinder's turn, a
    // box's half sizes and every pose included); a half-space's square is
    // on its boundary.
    let scene = planner.scene();
    for i in 0..scene.len() {
        let t = scene.triangles(i, &Vector3::zeros(), 1.0);
        assert!(!t.vertices.is_empty());
        for v in &t.vertices {
            let d = scene.distance_to(i, &Pose::from_translation(vector(&v.coords)), &probe);
            assert!(d < 1e-9, "obstacle {i}: vertex {v} is {d} m off its shape");
        }
    }
    // Every link's drawn vertex is on one of its parts (in the body frame).
    let model = planner.model();
    for (b, body) in model.bodies().iter().enumerate() {
        let t = model.body_triangles(b);
        assert!(!t.vertices.is_empty(), "{}", body.link);
        for v in &t.vertices {
            let at = Pose::from_translation(vector(&v.coords));
            let d = body
                .parts
                .iter()
                .map(|p| {
                    parry3d_f64::query::distance(&pose(&p.offset), &*p.shape, &at, &*probe)
                        .unwrap()
                        .distance
                })
                .fold(f64::INFINITY, f64::min);
            assert!(d < 1e-9, "{}: vertex {v} is {d} m off its parts", body.link);
        }
    }
}

// ---- headless Chromium --------------------------------------------------

/// Chromium, when installed; with `TANGENT_REQUIRE_CHROMIUM=1`, it must be.
fn chromium() -> Option<PathBuf> {
    let found = std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .flat_map(|d| ["chromium", "chromium-browser"].map(|n| d.join(n)))
            .find(|p| p.is_file())
    });
    if found.is_none() && std::env::var("TANGENT_REQUIRE_CHROMIUM").as_deref() == Ok("1") {
        panic!("TANGENT_REQUIRE_CHROMIUM=1 but no chromium on PATH");
    }
    if found.is_none() {
        eprintln!("chromium not found: screenshots skipped");
    }
    found
}

/// An RGB screenshot of `url` at `size`.
struct Shot {
    width: usize,
    rgb: Vec<[u8; 3]>,
}

fn screenshot(browser: &Path, url: &str, size: (u32, u32), name: &str) -> Shot {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("chromium");
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join(format!("{name}.png"));
    let _ = std::fs::remove_file(&png);
    let profile = dir.join(format!("profile-{name}"));
    let out = std::process::Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--virtual-time-budget=3000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--window-size={},{}", size.0, size.1))
        .arg(format!("--screenshot={}", png.display()))
        .arg(url)
        .output()
        .unwrap();
    let bytes = std::fs::read(&png).unwrap_or_else(|e| {
        panic!(
            "no screenshot of {url} ({e}): {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let rgb = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    Shot {
        width: info.width as usize,
        rgb,
    }
}

/// The arm's orange (any shade of it): red well above green above blue.
fn orange(p: &[u8; 3]) -> bool {
    let [r, g, b] = p.map(i32::from);
    r > 90 && r - g > 30 && g - b > 25
}

#[test]
fn chromium_draws_the_arm_moving_and_the_figures() {
    let Some(browser) = chromium() else {
        return;
    };
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("chromium");
    std::fs::create_dir_all(&dir).unwrap();
    let plan = PlanFile::read(&bundled("ur5e_plan.json")).unwrap();
    let (planner, result) = planned(&plan);
    let html = plan_html(&planner, &plan.request, &result, &ViewOptions::default()).unwrap();
    let page = dir.join("ur5e.html");
    std::fs::write(&page, html).unwrap();
    let url = format!("file://{}", page.display());
    let start = screenshot(&browser, &format!("{url}#t=0"), (900, 700), "t0");
    let end = screenshot(&browser, &format!("{url}#t=end"), (900, 700), "tT");
    assert_eq!(start.rgb.len(), end.rgb.len());
    let arm = |s: &Shot| s.rgb.iter().filter(|p| orange(p)).count();
    let (a0, a1) = (arm(&start), arm(&end));
    assert!(
        a0 > 3000 && a1 > 3000,
        "arm pixels: {a0} at t = 0, {a1} at T"
    );
    let changed = start
        .rgb
        .iter()
        .zip(&end.rgb)
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        changed > start.rgb.len() / 200,
        "only {changed} of {} pixels differ between t = 0 and T",
        start.rgb.len()
    );
    // The arm's pixels moved, not only the time label.
    let arm_moved = start
        .rgb
        .iter()
        .zip(&end.rgb)
        .filter(|(a, b)| orange(a) != orange(b))
        .count();
    assert!(arm_moved > 1000, "{arm_moved} arm pixels changed");
    eprintln!(
        "arm pixels {a0} at t = 0, {a1} at T; {changed} pixels differ, {arm_moved} of the arm"
    );

    // The figures render: the paper's Fig. 1 has its red arrows and blue
    // path, the plan figure its curves.
    let sol = tangent::solve(
        &nalgebra::Vector2::new(15.0, 10.0),
        &nalgebra::Vector2::new(-1.0, 4.0),
        1.0,
    )
    .unwrap();
    let fig1 = dir.join("fig1.svg");
    std::fs::write(
        &fig1,
        tangent::plot::plane_figure(&sol, tangent::plot::Marks::Every(0.5)).unwrap(),
    )
    .unwrap();
    let shot = screenshot(
        &browser,
        &format!("file://{}", fig1.display()),
        (720, 640),
        "fig1",
    );
    assert_eq!(shot.width, 720);
    let red = shot
        .rgb
        .iter()
        .filter(|p| p[0] > 200 && p[1] < 80 && p[2] < 80)
        .count();
    let blue = shot
        .rgb
        .iter()
        .filter(|p| p[2] > 200 && p[0] < 80 && p[1] < 80)
        .count();
    assert!(red > 1500 && blue > 800, "red {red}, blue {blue} pixels");
    eprintln!("Fig. 1: {red} red, {blue} blue pixels");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tangent"))
        .args(["plot", "plan"])
        .arg(bundled("ur5e_plan.json"))
        .arg("--out")
        .arg(dir.join("ur5e.svg"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let shot = screenshot(
        &browser,
        &format!("file://{}", dir.join("ur5e.svg").display()),
        (1320, 1320),
        "plan",
    );
    let ink = shot
        .rgb
        .iter()
        .filter(|p| p.iter().any(|&c| c < 200))
        .count();
    assert!(ink > shot.rgb.len() / 50, "{ink} drawn pixels");
    eprintln!("plan figure: {ink} of {} pixels drawn", shot.rgb.len());
}
