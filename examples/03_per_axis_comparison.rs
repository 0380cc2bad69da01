//! How much faster the exact Euclidean solution is than any per-axis planner
//! that keeps `||a|| <= rbar` by limiting each axis to `rbar / sqrt 3`.
//!
//! A per-axis planner cannot finish before the slowest axis alone could (the
//! 1-D minimum time at `rbar / sqrt 3`), so that time is a lower bound on its
//! duration; the saving printed here is therefore a lower bound too. Cases
//! are the `tangent bench` distribution (seeded splitmix64, rbar = 2).

use tangent::solver::one_d;

fn main() {
    let rbar = tangent::bench::BENCH_RBAR;
    let per_axis = rbar / 3f64.sqrt();
    let cases = tangent::bench::cases(100_000, 1);
    let (mut sum, mut best) = (0.0, 0.0f64);
    for (w, z) in &cases {
        let t = tangent::solve(w, z, rbar).expect("finite data").t_final();
        let slowest = (0..3)
            .map(|i| one_d::solve(w[i] / per_axis, z[i] / per_axis).t_final)
            .fold(0.0, f64::max);
        assert!(
            t <= slowest * (1.0 + 1e-12),
            "the exact optimum cannot be slower"
        );
        let saved = (slowest - t) / slowest;
        sum += saved;
        best = best.max(saved);
    }
    let mean = sum / cases.len() as f64;
    println!("{} random 3-D moves: the exact solution saves {:.1}% of the time on average (up to {:.1}%)", cases.len(), 100.0 * mean, 100.0 * best);
    assert!(mean > 0.15 && mean < 0.25, "mean saving {mean}");
}
