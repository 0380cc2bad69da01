//! Many problems at once, on every thread of rayon's current pool (the
//! global pool, unless called inside `rayon::ThreadPool::install`).

use super::{solve, Solution};
use crate::error::SolveError;
use nalgebra::SVector;
use rayon::prelude::*;

/// Fewest problems per rayon task: a solve takes about half a microsecond,
/// so a task of this many amortises rayon's per-task cost (about a
/// microsecond) to a fraction of a percent.
pub const BATCH_TASK: usize = 1024;

/// One problem of a batch: position relative to the goal, velocity, bound.
pub type Problem<const N: usize> = (SVector<f64, N>, SVector<f64, N>, f64);

/// Solves every problem, in parallel on rayon's current pool, and returns
/// the results in input order, each exactly what [`solve`] returns for it
/// (a bad problem is its own `Err`, the others are unaffected).
///
/// ```
/// use nalgebra::Vector3;
/// let problems: Vec<_> = (0..10_000)
///     .map(|k| (Vector3::new(1.0, 0.1 * k as f64, 0.0), Vector3::new(0.0, 0.0, 1.0), 2.0))
///     .collect();
/// let solved = tangent::solver::solve_batch(&problems);
/// assert_eq!(solved.len(), problems.len());
/// assert_eq!(solved[7], tangent::solve(&problems[7].0, &problems[7].1, 2.0));
/// ```
pub fn solve_batch<const N: usize>(
    problems: &[Problem<N>],
) -> Vec<Result<Solution<N>, SolveError>> {
    let mut out = Vec::new();
    solve_batch_into(problems, &mut out);
    out
}

/// [`solve_batch`] into `out` (cleared first), reusing its allocation: a
/// result is about 200 bytes for n = 3, so a fresh vector for 10^5
/// problems is 20 MB of new pages, which costs a seventh of the batch.
///
/// ```
/// use nalgebra::Vector3;
/// let problems = vec![(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0), 2.0); 5000];
/// let mut out = Vec::new();
/// for _ in 0..3 {
///     tangent::solver::solve_batch_into(&problems, &mut out); // allocates once
/// }
/// assert_eq!(out.len(), 5000);
/// ```
pub fn solve_batch_into<const N: usize>(
    problems: &[Problem<N>],
    out: &mut Vec<Result<Solution<N>, SolveError>>,
) {
    problems
        .par_iter()
        .with_min_len(BATCH_TASK)
        .map(|(w0, z0, rbar)| solve(w0, z0, *rbar))
        .collect_into_vec(out);
}
