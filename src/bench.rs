//! The user-facing benchmark behind `tangent bench`: seeded random 3-D moves,
//! drawn exactly as documented so that other planners can be timed on
//! identical states.

use crate::rng::SplitMix64;
use crate::solver::solve;
use nalgebra::Vector3;
use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

/// The acceleration bound of the benchmark cases.
pub const BENCH_RBAR: f64 = 2.0;

/// `n` cases from `seed`: per case `w0` = 3 draws then `z0` = 3 draws,
/// uniform in `[-1, 1]`.
pub fn cases(n: usize, seed: u64) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let mut g = SplitMix64::new(seed);
    let mut draw = || {
        Vector3::new(
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
        )
    };
    (0..n)
        .map(|_| {
            let w = draw();
            (w, draw())
        })
        .collect()
}

/// Median and 99th percentile (ns).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Quantiles {
    /// Median.
    pub median: f64,
    /// 99th percentile.
    pub p99: f64,
}

/// Median only (ns).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Median {
    /// Median.
    pub median: f64,
}

/// The report printed by `tangent bench`.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// Number of cases.
    pub n: usize,
    /// Seed of the generator.
    pub seed: u64,
    /// Each solve timed on its own (includes the clock's overhead, about 20 ns).
    pub per_call_ns: Quantiles,
    /// Batches of 1000 solves timed together, per solve.
    pub batch1000_ns_per_call: Median,
    /// Mean minimum time over the cases (s).
    #[serde(rename = "mean_T")]
    pub mean_t: f64,
    /// Cases that returned an error.
    pub failures: usize,
    /// The build of the solver timed: [`crate::solver::isa`], or
    /// `"baseline"` for [`run_portable`].
    pub isa: &'static str,
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i]
}

/// Runs the benchmark: 10^4 warm-up solves, then every case timed alone,
/// then the cases in batches of 1000.
pub fn run(n: usize, seed: u64) -> BenchReport {
    run_with(n, seed, solve, crate::solver::isa())
}

/// [`run`] on the baseline build of the solver
/// ([`crate::solver::solve_portable`]), to time what the AVX2 and FMA
/// build gains on this CPU.
pub fn run_portable(n: usize, seed: u64) -> BenchReport {
    run_with(n, seed, crate::solver::solve_portable, "baseline")
}

type Solve3 =
    fn(&Vector3<f64>, &Vector3<f64>, f64) -> Result<crate::Solution<3>, crate::SolveError>;

fn run_with(n: usize, seed: u64, solve: Solve3, isa: &'static str) -> BenchReport {
    let cases = cases(n.max(1), seed);
    crate::warm_up();
    for k in 0..10_000 {
        let (w, z) = &cases[k % cases.len()];
        let _ = black_box(solve(black_box(w), black_box(z), BENCH_RBAR));
    }
    let mut per_call = Vec::with_capacity(n);
    let mut sum_t = 0.0;
    let mut failures = 0;
    for (w, z) in cases.iter().take(n) {
        let t0 = Instant::now();
        let r = solve(black_box(w), black_box(z), BENCH_RBAR);
        // Observed in place: `black_box(r)` by value would time a copy of the
        // whole result that no caller makes (Ruckig's harness writes its
        // trajectory in place too).
        black_box(&r);
        per_call.push(t0.elapsed().as_nanos() as f64);
        match r {
            Ok(s) => sum_t += s.t_final(),
            Err(_) => failures += 1,
        }
    }
    per_call.sort_by(f64::total_cmp);
    let mut batches = Vec::new();
    for chunk in cases.chunks(1000).take(n.div_ceil(1000)) {
        let t0 = Instant::now();
        for (w, z) in chunk {
            black_box(&solve(black_box(w), black_box(z), BENCH_RBAR));
        }
        batches.push(t0.elapsed().as_nanos() as f64 / chunk.len() as f64);
    }
    batches.sort_by(f64::total_cmp);
    let solved = n - failures;
    BenchReport {
        n,
        seed,
        per_call_ns: Quantiles {
            median: quantile(&per_call, 0.5),
            p99: quantile(&per_call, 0.99),
        },
        batch1000_ns_per_call: Median {
            median: quantile(&batches, 0.5),
        },
        mean_t: if solved > 0 {
            sum_t / solved as f64
        } else {
            f64::NAN
        },
        failures,
        isa,
    }
}
