//! Criterion benchmarks of the solver: seeded random 3-D moves (the
//! `tangent bench` distribution) and each hard family of the test suite.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;
use tangent::rng::SplitMix64;

/// The `tangent bench` cases (uniform in [-1, 1]^3, rbar = 2), reshaped per family.
fn family(name: &str, n: usize) -> Vec<(Vector3<f64>, Vector3<f64>, f64)> {
    let mut g = SplitMix64::new(7);
    tangent::bench::cases(n, 42)
        .into_iter()
        .map(|(a, b)| match name {
            "near_colinear" => (a, a * g.uniform(-2.0, 2.0) + b * 1e-9, 1.0),
            "extreme_ratio" => (a * 1e-6, b * 1e3, 1.0),
            "colinear" => (a, a * g.uniform(-2.0, 2.0), 1.0),
            // On the 1-D switching curve along w0, with a velocity 1e-5
            // across it (|J + sqrt 2| ~ 1e-5: the double-double finish).
            "switching_surface" => {
                let u = a.normalize();
                let across = b - u * b.dot(&u);
                (a, -u * (2.0 * a.norm()).sqrt() + across * 1e-5, 1.0)
            }
            _ => (a, b, tangent::bench::BENCH_RBAR),
        })
        .collect()
}

fn bench_solve(c: &mut Criterion) {
    let _ = tangent::solve(
        &Vector3::new(1.0, 0.0, 0.0),
        &Vector3::new(0.0, 1.0, 0.0),
        1.0,
    ); // build the table
    for name in [
        "uniform",
        "near_colinear",
        "extreme_ratio",
        "colinear",
        "switching_surface",
    ] {
        let cases = family(name, 1000);
        let mut k = 0;
        c.bench_function(&format!("solve_3d/{name}"), |b| {
            b.iter(|| {
                k = (k + 1) % cases.len();
                let (w, z, r) = &cases[k];
                black_box(tangent::solve(black_box(w), black_box(z), *r))
            })
        });
    }
    let cases = family("uniform", 1000);
    c.bench_function("solve_3d/uniform_batch1000", |b| {
        b.iter_batched(
            || cases.clone(),
            |cs| {
                cs.iter()
                    .map(|(w, z, r)| tangent::solve(w, z, *r).map(|s| s.t_final()).unwrap_or(0.0))
                    .sum::<f64>()
            },
            BatchSize::SmallInput,
        )
    });
    // 10^5 problems: one after another, and solve_batch on every core.
    let many = family("uniform", 100_000);
    let mut group = c.benchmark_group("solve_3d_100000");
    group.sample_size(10);
    group.bench_function("sequential", |b| {
        b.iter(|| {
            many.iter()
                .map(|(w, z, r)| tangent::solve(w, z, *r).map(|s| s.t_final()).unwrap_or(0.0))
                .sum::<f64>()
        })
    });
    group.bench_function("sequential_into", |b| {
        let mut out = Vec::with_capacity(many.len());
        b.iter(|| {
            out.clear();
            out.extend(many.iter().map(|(w, z, r)| tangent::solve(w, z, *r)));
            black_box(out.len())
        })
    });
    group.bench_function("solve_batch", |b| {
        b.iter(|| black_box(tangent::solve_batch(black_box(&many))))
    });
    group.bench_function("solve_batch_into", |b| {
        let mut out = Vec::new();
        b.iter(|| {
            tangent::solve_batch_into(black_box(&many), &mut out);
            black_box(out.len())
        })
    });
    // On one thread: rayon's own cost against `sequential_into`.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    group.bench_function("solve_batch_into_one_thread", |b| {
        let mut out = Vec::new();
        b.iter(|| {
            one.install(|| tangent::solve_batch_into(black_box(&many), &mut out));
            black_box(out.len())
        })
    });
    group.finish();
    let s = tangent::solve(
        &Vector3::new(1.0, 0.5, -0.2),
        &Vector3::new(-0.3, 0.8, 0.4),
        2.0,
    )
    .unwrap();
    c.bench_function("trajectory/state_at", |b| {
        b.iter(|| black_box(s.state(black_box(0.37))))
    });
    c.bench_function("verify", |b| {
        b.iter(|| black_box(tangent::verify::verify(black_box(&s))))
    });
}

criterion_group!(benches, bench_solve);
criterion_main!(benches);
