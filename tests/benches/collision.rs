//! Criterion benchmarks of the collision side: the path check of a 5 s
//! UR5e move sampled at 1 kHz against 50 obstacles, and the whole
//! `Planner::plan` for it (solve, follow, limits, collision).

#[path = "../robots_common/mod.rs"]
mod robots_common;
use robots_common::{robot, scattered_scene, ur5e_five_second_move, UR5E_Q0};

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tangent::collision::{check_path, CollisionModel, PathCheckOptions, Srdf};
use tangent::planner::{MoveRequest, Planner, Rbar};

fn bench_collision(c: &mut Criterion) {
    let robot = robot("ur5e");
    let (chain, plan, goal, traj) = ur5e_five_second_move();
    let scene = scattered_scene(&robot, &chain, &traj, 50, 3);
    let srdf = Srdf::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/robots/ur5e/ur5e.srdf"
    ))
    .unwrap();
    let mut model = CollisionModel::new(&robot, &chain, &Default::default()).unwrap();
    model.disable_pairs(&srdf.pairs()).unwrap();
    let options = PathCheckOptions::default();
    let report = check_path(&model, &scene, &chain, &traj, &options).unwrap();
    assert!(report.is_clear());
    eprintln!(
        "path check: {} samples, {} obstacles, {} distance queries, min clearance {:.4} m",
        traj.len(),
        scene.len(),
        report.queries,
        report.clearance.as_ref().unwrap().min
    );
    c.bench_function("path_check/ur5e_5s_1khz_50_obstacles", |b| {
        b.iter(|| check_path(&model, &scene, &chain, black_box(&traj), &options).unwrap())
    });
    let planner = Planner::new(robot, chain, Some(&srdf), scene, &Default::default()).unwrap();
    let mut request = MoveRequest::new(UR5E_Q0.to_vec(), goal);
    request.rbar = Rbar::Fixed(plan.rbar());
    let result = planner.plan(&request).unwrap();
    assert_eq!(result.status, tangent::planner::PlanStatus::Ok);
    c.bench_function("plan/ur5e_5s_1khz_50_obstacles", |b| {
        b.iter(|| planner.plan(black_box(&request)).unwrap())
    });
}

criterion_group!(benches, bench_collision);
criterion_main!(benches);
