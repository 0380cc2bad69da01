//! Criterion benchmarks of the C ABI's overhead: a bare solve through
//! `tangent_solve` (with its handle registry, panic guard and free)
//! against `tangent::solve_slice`, and one instant of a planned UR5e move
//! through `tangent_plan_at` against `PlannedPath::at`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tangent::ffi::*;

fn bench_ffi(c: &mut Criterion) {
    let (w, z) = ([0.4, -0.2, 0.1], [0.0, 0.5, 0.0]);
    c.bench_function("ffi/solve_rust", |b| {
        b.iter(|| tangent::solve_slice(black_box(&w), black_box(&z), 2.0).unwrap())
    });
    c.bench_function("ffi/solve_c_abi", |b| {
        b.iter(|| unsafe {
            let mut sol = std::ptr::null_mut();
            let s = tangent_solve(black_box(w.as_ptr()), z.as_ptr(), 3, 2.0, &mut sol);
            assert_eq!(s, TangentStatus::Ok);
            tangent_solution_free(sol)
        })
    });
    let plan_file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/scenes/ur5e_plan.json"
    );
    let path = std::ffi::CString::new(plan_file).unwrap();
    unsafe {
        let mut planner = std::ptr::null_mut();
        assert_eq!(
            tangent_planner_from_plan_file(path.as_ptr(), &mut planner),
            TangentStatus::Ok
        );
        let mut plan = std::ptr::null_mut();
        assert_eq!(
            tangent_plan_json(planner, std::ptr::null(), &mut plan),
            TangentStatus::Ok
        );
        let mut tf = 0.0;
        tangent_plan_duration(plan, &mut tf);
        let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        let mut tip = TangentTip::default();
        let mut k = 0u64;
        c.bench_function("ffi/plan_at_c_abi", |b| {
            b.iter(|| {
                k = k.wrapping_add(7919);
                let t = tf * ((k % 1000) as f64 / 1000.0);
                tangent_plan_at(
                    plan,
                    t,
                    &mut tip,
                    q.as_mut_ptr(),
                    qd.as_mut_ptr(),
                    qdd.as_mut_ptr(),
                )
            })
        });
        let file = tangent::format::plan::PlanFile::read(plan_file.as_ref()).unwrap();
        let rust = file
            .planner()
            .unwrap()
            .plan(&file.request)
            .unwrap()
            .path
            .unwrap();
        let mut s = tangent::planner::PathSample::new(6);
        c.bench_function("ffi/plan_at_rust", |b| {
            b.iter(|| {
                k = k.wrapping_add(7919);
                rust.at(tf * ((k % 1000) as f64 / 1000.0), &mut s);
                s.q[0]
            })
        });
        tangent_plan_free(plan);
        tangent_planner_free(planner);
    }
}

criterion_group!(benches, bench_ffi);
criterion_main!(benches);
