//! Many problems at once, on every core of rayon's global pool.

use super::{planar, prepare, Solution};
use crate::error::SolveError;
use nalgebra::SVector;
use rayon::prelude::*;
use std::mem::MaybeUninit;

/// Fewest problems per rayon task: a solve takes about a quarter of a
/// microsecond, so a task of this many amortises rayon's per-task cost
/// (about a microsecond) to a fraction of a percent.
pub const BATCH_TASK: usize = 1024;

/// Problems taken through each stage of a solve together (see
/// [`solve_staged`]).
const STAGE: usize = 32;

/// One problem of a batch: position relative to the goal, velocity, bound.
pub type Problem<const N: usize> = (SVector<f64, N>, SVector<f64, N>, f64);

/// Solves every problem, in parallel on rayon's global pool, and returns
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
    out.clear();
    out.reserve(problems.len());
    out.spare_capacity_mut()[..problems.len()]
        .par_chunks_mut(STAGE)
        .zip(problems.par_chunks(STAGE))
        .with_min_len(BATCH_TASK / STAGE)
        .for_each(|(results, chunk)| solve_staged(chunk, results));
    // SAFETY: the chunks of `STAGE` cover the first `problems.len()` slots
    // of the spare capacity, and `solve_staged` writes every slot of its
    // chunk. (A panic would leave before this line: the written results
    // would leak, none would be read uninitialised.)
    unsafe { out.set_len(problems.len()) };
}

/// Solves up to [`STAGE`] problems into `out`, each stage of [`super::solve`]
/// over all of them before the next: a solve is one chain of dependent
/// operations too long for the processor to overlap with the next solve's,
/// while a stage over independent problems overlaps. Every result is what
/// `solve` returns for its problem (the same functions in the same order).
fn solve_staged<const N: usize>(
    problems: &[Problem<N>],
    out: &mut [MaybeUninit<Result<Solution<N>, SolveError>>],
) {
    let prepared: [_; STAGE] =
        std::array::from_fn(|k| problems.get(k).map(|(w0, z0, rbar)| prepare(w0, z0, *rbar)));
    let g = |k: usize| match &prepared[k] {
        Some(Ok(p)) => p.g,
        _ => None,
    };
    let slopes: [_; STAGE] = std::array::from_fn(|k| g(k).and_then(planar::fitted_slope));
    let shapes: [_; STAGE] = std::array::from_fn(|k| {
        g(k).map(|g| {
            slopes[k]
                .and_then(|p| planar::newton_from_p(g, p))
                .unwrap_or_else(|| planar::solve_shape(g))
        })
    });
    // `prepared` holds `Some` for exactly the chunk's problems, in order.
    for ((slot, p), shape) in out
        .iter_mut()
        .zip(prepared.into_iter().flatten())
        .zip(shapes)
    {
        slot.write(p.and_then(|p| p.finish(shape)));
    }
}
