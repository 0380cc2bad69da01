//! Criterion benchmarks of the figures and the plan page: the paper's
//! Fig. 1, the bundled UR5e plan's figure (with its clearance profile at
//! every sample) and its HTML page (240 frames of forward kinematics and
//! the shapes' triangles).

#[path = "../robots_common/mod.rs"]
mod robots_common;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector2;
use std::hint::black_box;
use tangent::plot::{plane_figure, planned_figure, Marks};
use tangent::view::{plan_html, ViewOptions};

fn bench_plot(c: &mut Criterion) {
    let sol = tangent::solve(&Vector2::new(15.0, 10.0), &Vector2::new(-1.0, 4.0), 1.0).unwrap();
    c.bench_function("plot/figure_one", |b| {
        b.iter(|| plane_figure(black_box(&sol), Marks::Every(0.5)).unwrap())
    });
    let (plan, planner, result) = robots_common::bundled_plan("ur5e_plan.json");
    let path = result.path.as_ref().unwrap();
    c.bench_function("plot/ur5e_plan_figure", |b| {
        b.iter(|| planned_figure(&planner, black_box(path), 0.01, "ur5e").unwrap())
    });
    c.bench_function("plot/ur5e_clearance_profile", |b| {
        b.iter(|| planner.clearance_profile(black_box(&path.trajectory), 600))
    });
    let options = ViewOptions::default();
    c.bench_function("view/ur5e_page", |b| {
        b.iter(|| plan_html(&planner, &plan.request, black_box(&result), &options).unwrap())
    });
}

criterion_group!(benches, bench_plot);
criterion_main!(benches);
