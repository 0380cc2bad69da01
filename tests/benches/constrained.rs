//! Criterion benchmarks of the constrained transcription: one fixed-time
//! cone program and the whole minimum-time search, for a 3-D move with a
//! speed bound and a half-space, at 50 and 100 steps.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;
use tangent::constrained::{Constraints, Move, Region, Transcription, TranscriptionOptions};

fn bench_constrained(c: &mut Criterion) {
    let m = Move {
        start: Vector3::new(1.0, 0.0, 0.2),
        start_velocity: Vector3::new(0.0, 1.2, 0.0),
        goal: Vector3::zeros(),
        goal_velocity: Vector3::zeros(),
        rbar: 2.0,
    };
    let constraints = Constraints {
        speed: Some(1.3),
        regions: vec![Region::HalfSpace {
            normal: Vector3::new(0.0, 1.0, 0.0),
            offset: 0.4,
        }],
        ..Constraints::default()
    };
    for steps in [50, 100] {
        let options = TranscriptionOptions {
            steps,
            ..TranscriptionOptions::default()
        };
        let t = Transcription::new(m.clone(), constraints.clone(), options).unwrap();
        let found = t.minimum_time().unwrap();
        let best = found.best.as_ref().unwrap();
        eprintln!(
            "N = {steps}: T = {:.6} s after {} cone programs ({} rejected by the check)",
            best.t_final, found.solves, found.rejected
        );
        let at = best.t_final * 1.01;
        c.bench_function(&format!("transcription/fixed_time_n{steps}"), |b| {
            b.iter(|| t.solve_at(black_box(at)).unwrap())
        });
        c.bench_function(&format!("transcription/minimum_time_n{steps}"), |b| {
            b.iter(|| t.minimum_time().unwrap())
        });
    }
}

fn bench_terminal(c: &mut Criterion) {
    let (w0, z0, zf) = (
        Vector3::new(0.4, -0.2, 0.1),
        Vector3::new(0.0, 0.5, 0.0),
        Vector3::new(0.3, 0.3, -0.2),
    );
    let s = tangent::constrained::solve_terminal(&w0, &z0, &zf, 2.0).unwrap();
    eprintln!(
        "terminal velocity: T = {:.9} s after {} rest-to-rest solves",
        s.t_final, s.evaluations
    );
    c.bench_function("terminal/solve_3d", |b| {
        b.iter(|| tangent::constrained::solve_terminal(&w0, &z0, black_box(&zf), 2.0).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench_constrained, bench_terminal
}
criterion_main!(benches);
