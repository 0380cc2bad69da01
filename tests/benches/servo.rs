//! Criterion benchmarks of the servo side: a whole re-planning run (1 kHz,
//! 3-D, no disturbance and with a weaker actuator), one sample's
//! bound-fitted re-solve, the disk-pole LQR design, the fixed-mode test of
//! the paper's example (20), and the joint servo over a planned UR5e move.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;
use tangent::robot::motion::{follow, Orientation};
use tangent::robot::Robot;
use tangent::servo::fixed_modes::{PolyMatrix, TwoAgents};
use tangent::servo::joint::{track, JointServo, Plant};
use tangent::servo::lqr::DiskLqr;
use tangent::servo::replan::{replan, ReplanSpec, Tolerance};

fn bench_servo(c: &mut Criterion) {
    let spec = ReplanSpec {
        w0: vec![0.6, -0.3, 0.2],
        z0: vec![0.0, 0.5, -0.2],
        rbar: 4.0,
        rate_hz: 1000.0,
        disturbance: None,
        actuator_gain: 1.0,
        tolerance: Tolerance::default(),
        max_time: None,
    };
    let r = replan(&spec).unwrap();
    eprintln!(
        "replan: {} samples, {} re-solves (median {} ns, p99 {} ns), {} finishing",
        r.samples, r.resolves, r.ns_per_resolve.median, r.ns_per_resolve.p99, r.finishing_samples
    );
    c.bench_function("servo/replan_run_1khz", |b| {
        b.iter(|| replan(black_box(&spec)).unwrap())
    });
    let weak = ReplanSpec {
        actuator_gain: 0.8,
        ..spec.clone()
    };
    c.bench_function("servo/replan_run_1khz_gain_0.8", |b| {
        b.iter(|| replan(black_box(&weak)).unwrap())
    });

    let h = 1e-3;
    let lqr = DiskLqr {
        a: nalgebra::DMatrix::from_row_slice(2, 2, &[1.0, h, 0.0, 1.0]),
        b: nalgebra::DMatrix::from_row_slice(2, 1, &[0.5 * h * h, h]),
        q: nalgebra::DMatrix::identity(2, 2),
        r: nalgebra::DMatrix::identity(1, 1),
        alpha: 0.5,
        beta: 0.3,
    };
    c.bench_function("servo/disk_lqr_design_n2", |b| {
        b.iter(|| black_box(&lqr).design().unwrap())
    });

    let a = PolyMatrix::from_rows(
        "A",
        &[
            vec![vec![1.0, 0.0, -1.0], vec![2.0]],
            vec![vec![-3.0], vec![1.0, -4.0]],
        ],
    )
    .unwrap();
    let b1 = PolyMatrix::from_rows("B1", &[vec![vec![1.0, 11.0]]]).unwrap();
    let b2 = PolyMatrix::from_rows("B2", &[vec![vec![1.0, -5.0]]]).unwrap();
    let system = TwoAgents::new(a, b1, b2).unwrap();
    c.bench_function("servo/fixed_modes_example_20", |b| {
        b.iter(|| black_box(&system).fixed_modes().unwrap())
    });

    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/ur5e/ur5e.urdf");
    let chain = Robot::from_file(urdf)
        .unwrap()
        .chain("base_link", "tool0")
        .unwrap();
    let q0 = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
    let start = chain.fk(&q0).unwrap().translation.vector;
    let goal = start + Vector3::new(-0.25, 0.15, -0.1);
    let plan = tangent::solve(&(start - goal), &Vector3::zeros(), 2.0).unwrap();
    let reference = follow(&chain, &plan, &goal, &q0, Orientation::Hold, 1000.0).unwrap();
    let servo = JointServo::design(1000.0, 0.5, 0.3).unwrap();
    let plant = Plant {
        inertia_error: 0.2,
        pulse: Some((0.3, 0.01, vec![2.0; 6])),
    };
    eprintln!("joint servo: {} samples x 6 joints", reference.len());
    c.bench_function("servo/joint_track_ur5e_1khz", |b| {
        b.iter(|| track(black_box(&reference), Some(&servo), &plant, 0).unwrap())
    });
}

criterion_group!(benches, bench_servo);
criterion_main!(benches);
