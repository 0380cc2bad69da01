//! SVG figures: the paper's Fig. 1 read back from the SVG (the arrows point
//! along the solver's control, both axes at one scale), a plan's figure
//! against the planner's own numbers, and rejected input.

#![cfg(feature = "plot")]

mod robots_common;

use nalgebra::{Vector1, Vector2, Vector3};
use tangent::format::plan::PlanFile;
use tangent::plot::{plan_figure, plane_figure, planned_figure, Marks, PlanPlot, PlotError};

/// Red polylines of two points (the arrow shafts) as pixel pairs.
fn shafts(svg: &str) -> Vec<[(f64, f64); 2]> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some("#FF0000"))
        .filter_map(|n| {
            let p: Vec<(f64, f64)> = n
                .attribute("points")?
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            (p.len() == 2).then(|| [p[0], p[1]])
        })
        .collect()
}

fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

#[test]
fn figure_one_marks_the_control_every_half_second_along_the_law() {
    // The paper's example (Section V): x0 = [15, 10], v0 = [-1, 4], rbar = 1.
    let sol = tangent::solve(&Vector2::new(15.0, 10.0), &Vector2::new(-1.0, 4.0), 1.0).unwrap();
    let svg = plane_figure(&sol, Marks::Every(0.5)).unwrap();
    assert!(texts(&svg).iter().any(|t| t.contains("T = 12.6413 s")));
    // The legend's sample line is a red two-point polyline too.
    let arrows = shafts(&svg);
    let marked = (sol.t_final() / 0.5).floor() as usize + 1;
    assert_eq!(marked, 26);
    assert_eq!(arrows.len(), marked + 1);
    for (k, a) in arrows[..marked].iter().enumerate() {
        let t = 0.5 * k as f64;
        let u = sol.acceleration(t);
        // Pixel y grows downwards; at one scale the drawn angle is the
        // control's, to the pixel rounding of a 40-pixel arrow.
        let drawn = (-(a[1].1 - a[0].1)).atan2(a[1].0 - a[0].0);
        let want = u[1].atan2(u[0]);
        let diff = (drawn - want + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        assert!(
            diff.abs() < 2.5f64.to_radians(),
            "arrow {k} at t = {t}: drawn {:.2} deg, control {:.2} deg",
            drawn.to_degrees(),
            want.to_degrees()
        );
    }
    // The arrows start on the path: consecutive arrows' pixel distance over
    // the path's is one scale for x and y alike (same scale check, from the
    // positions this time).
    let p = |t: f64| sol.state(t).position;
    let (a, b) = (arrows[0][0], arrows[20][0]);
    let (pa, pb) = (p(0.0), p(10.0));
    let sx = (b.0 - a.0) / (pb[0] - pa[0]);
    let sy = -(b.1 - a.1) / (pb[1] - pa[1]);
    assert!((sx / sy - 1.0).abs() < 0.03, "x scale {sx}, y scale {sy}");
}

#[test]
fn marks_at_n_instants_include_both_ends() {
    let times = Marks::Count(5).times(2.0).unwrap();
    assert_eq!(times, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
    assert_eq!(Marks::Count(1).times(2.0).unwrap(), vec![0.0]);
    assert_eq!(Marks::Every(0.5).times(1.2).unwrap(), vec![0.0, 0.5, 1.0]);
    let sol = tangent::solve(
        &Vector3::new(1.0, 0.0, 0.0),
        &Vector3::new(0.0, 1.0, 0.0),
        2.0,
    )
    .unwrap();
    let svg = plane_figure(&sol, Marks::Count(7)).unwrap();
    assert_eq!(shafts(&svg).len(), 7 + 1);
}

#[test]
fn bad_marks_are_rejected_with_the_value() {
    for dt in [0.0, -0.5, f64::NAN, f64::INFINITY, 1e-9] {
        let e = Marks::Every(dt).times(10.0).unwrap_err();
        assert!(
            matches!(e, PlotError::InvalidOption { field: "every", .. }),
            "{dt}: {e}"
        );
    }
    for n in [0, 10_001] {
        let e = Marks::Count(n).times(1.0).unwrap_err();
        assert!(
            matches!(e, PlotError::InvalidOption { field: "marks", value, .. } if value == n as f64)
        );
    }
}

#[test]
fn every_dimension_and_the_extremes_of_f64_draw() {
    let one = tangent::solve(&Vector1::new(2.0), &Vector1::new(-0.5), 1.0).unwrap();
    roxmltree::Document::parse(&plane_figure(&one, Marks::Count(9)).unwrap()).unwrap();
    let rest = tangent::solve(&Vector2::zeros(), &Vector2::zeros(), 1.0).unwrap();
    let svg = plane_figure(&rest, Marks::Every(0.5)).unwrap();
    roxmltree::Document::parse(&svg).unwrap();
    for (w, z, r) in [
        (1e-300, 1e-300, 1e300),
        (1e150, -1e150, 1e-150),
        (1e300, 1e300, 1.0),
        (5e-324, 0.0, 1.0),
    ] {
        let sol =
            tangent::solve(&Vector3::new(w, 0.0, 0.0), &Vector3::new(0.0, z, 0.0), r).unwrap();
        let svg = plane_figure(&sol, Marks::Count(5)).unwrap();
        roxmltree::Document::parse(&svg).unwrap();
    }
}

/// The bundled UR5e plan, planned.
fn ur5e() -> (
    PlanFile,
    tangent::planner::Planner,
    tangent::planner::PlanResult,
) {
    robots_common::bundled_plan("ur5e_plan.json")
}

#[test]
fn the_plan_figure_shows_the_planners_numbers() {
    let (plan, planner, result) = ur5e();
    let path = result.path.as_ref().unwrap();
    let clearance = planner.clearance_profile(&path.trajectory, 600);
    assert_eq!(clearance.len(), path.trajectory.len()); // 528 samples <= 600
                                                        // The profile is the single-configuration measure at each sample.
    let mut k = planner.chain().kinematics();
    for &i in &[0, 100, 300, path.trajectory.len() - 1] {
        planner
            .chain()
            .kinematics_into(path.trajectory.q_at(i), &mut k);
        let d =
            tangent::collision::configuration_clearance(planner.model(), planner.scene(), &k, true)
                .unwrap()
                .0;
        assert_eq!(clearance[i], (path.trajectory.times[i], d));
    }
    // Samples never undercut the certified bound of the continuous check.
    let report = path.collision.clearance.as_ref().unwrap();
    let min = clearance.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    assert!(
        min >= report.lower_bound && min >= report.min - 1e-9,
        "{min} {report:?}"
    );
    // A sparser profile keeps the ends.
    let sparse = planner.clearance_profile(&path.trajectory, 50);
    assert!(sparse.len() <= 50 && sparse.len() >= 40);
    assert_eq!(sparse[0].0, 0.0);
    assert_eq!(sparse.last().unwrap().0, path.t_final());

    let figure = planned_figure(&planner, path, plan.request.padding, "ur5e").unwrap();
    assert_eq!(figure.clearance, clearance);
    let svg = figure.svg;
    let texts = texts(&svg);
    for caption in [
        "tip position (base frame)",
        "tip velocity",
        "tip acceleration and its bound",
        "joint position, share of range",
        "joint velocity, share of limit",
        "joint acceleration, share of limit",
        "clearance along the path (robot to scene and to itself)",
    ] {
        assert!(texts.iter().any(|t| t == caption), "no panel `{caption}`");
    }
    let (t_min, d_min) = clearance
        .iter()
        .copied()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let label = format!("closest {d_min:.4} m at t = {t_min:.4} s");
    assert!(texts.contains(&label), "{label}");
    assert_eq!(label, "closest 0.0162 m at t = 0.3712 s"); // the README's
    assert!(texts.iter().any(|t| t == "padding 0.01 m"));
    // The re-timed legs' tip bound is the automatic cap, far above the
    // samples: named, not drawn.
    assert!(path
        .legs
        .iter()
        .all(|l| l.retimed.is_some() && l.tip_bound() == 1000.0));
    // The README's peak of the re-timed tip's |a| (the joint limits bind).
    let peak = path
        .tip
        .iter()
        .map(|s| s.acceleration.norm())
        .fold(0.0, f64::max);
    assert_eq!((peak * 10.0).round() / 10.0, 29.4);
    assert!(texts
        .iter()
        .any(|t| t == "bound 1000 m/s^2 (off the scale)"));
}

#[test]
fn an_empty_plan_or_a_bad_padding_is_rejected() {
    let (_, planner, result) = ur5e();
    let path = result.path.as_ref().unwrap();
    let good = PlanPlot {
        title: "t",
        tip: &path.tip,
        rbar: &[],
        trajectory: &path.trajectory,
        joints: planner.chain().joints(),
        clearance: &[],
        padding: 0.0,
    };
    assert!(plan_figure(&good).is_ok());
    let empty = PlanPlot { tip: &[], ..good };
    assert!(matches!(plan_figure(&empty), Err(PlotError::Empty(_))));
    for padding in [-0.1, f64::NAN, f64::INFINITY] {
        let bad = PlanPlot { padding, ..good };
        assert!(matches!(
            plan_figure(&bad),
            Err(PlotError::InvalidOption {
                field: "padding",
                ..
            })
        ));
    }
}

/// Compares a figure with its checked-in copy; on a difference writes the
/// fresh one beside it (`.new`) to look at and copy over.
fn same_as_checked_in(name: &str, fresh: &str, exact: bool) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/figures")
        .join(name);
    let stored = std::fs::read_to_string(&path).unwrap();
    let same = if exact {
        stored == fresh
    } else {
        // The words and the number of curves: immune to a pixel's rounding.
        let count = |s: &str| s.matches("<polyline").count();
        texts(&stored) == texts(fresh) && count(&stored) == count(fresh)
    };
    if !same {
        let new = path.with_extension("svg.new");
        std::fs::write(&new, fresh).unwrap();
        panic!(
            "{} is out of date; the fresh figure is {} (README figures come from `tangent plot`)",
            path.display(),
            new.display()
        );
    }
}

#[test]
fn the_readme_figures_are_what_the_code_draws() {
    let sol = tangent::solve(&Vector2::new(15.0, 10.0), &Vector2::new(-1.0, 4.0), 1.0).unwrap();
    same_as_checked_in(
        "fig1.svg",
        &plane_figure(&sol, Marks::Every(0.5)).unwrap(),
        true,
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tangent"))
        .args(["plot", "plan"])
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/scenes/ur5e_plan.json"
        ))
        .output()
        .unwrap();
    assert!(out.status.success());
    same_as_checked_in(
        "ur5e_plan.svg",
        &String::from_utf8(out.stdout).unwrap(),
        false,
    );
}
