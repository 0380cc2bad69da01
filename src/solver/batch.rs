//! Many problems at once, on every thread of rayon's current pool (the
//! global pool, unless called inside `rayon::ThreadPool::install`).

use super::{solve_portable, Solution};
use crate::error::SolveError;
use nalgebra::SVector;
use rayon::prelude::*;
use std::mem::MaybeUninit;

/// Problems per rayon task: a solve takes about 0.3 us, so a task of this
/// many (about 80 us) amortises rayon's per-task cost (under a
/// microsecond) to about a percent, and the last task, which one thread
/// may finish alone, leaves the others idle for at most that long.
pub const BATCH_TASK: usize = 256;

/// What a batch holds for each problem.
type Answer<const N: usize> = Result<Solution<N>, SolveError>;

/// One problem of a batch: position relative to the goal, velocity, bound.
pub type Problem<const N: usize> = (SVector<f64, N>, SVector<f64, N>, f64);

/// Solves every problem, in parallel on rayon's current pool, and returns
/// the results in input order, each exactly what [`super::solve`] returns for it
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
    let slots = &mut out.spare_capacity_mut()[..problems.len()];
    slots
        .par_chunks_mut(BATCH_TASK)
        .zip(problems.par_chunks(BATCH_TASK))
        .for_each(|(slots, problems)| solve_run(problems, slots));
    // SAFETY: the chunks of `slots` and of `problems` pair up one to one
    // and have equal lengths, and `solve_run` writes every slot of its
    // chunk, so the first `problems.len()` elements are initialised. (A
    // panic would leave `out` empty and the results written so far
    // leaked, never dropped twice or read uninitialised.)
    unsafe { out.set_len(problems.len()) };
}

/// Solves `problems[k]` into `slots[k]` (equal lengths), checking the CPU
/// once for the whole run rather than once per problem ([`super::solve`]).
fn solve_run<const N: usize>(problems: &[Problem<N>], slots: &mut [MaybeUninit<Answer<N>>]) {
    #[cfg(target_arch = "x86_64")]
    if super::avx2_fma() {
        // SAFETY: the CPU has both features, checked just above.
        return unsafe { solve_run_avx2_fma(problems, slots) };
    }
    solve_run_portable(problems, slots)
}

/// [`solve_run`] with [`solve_portable`] inlined into the loop, so that
/// each result is built in its slot.
#[inline(always)]
fn solve_run_portable<const N: usize>(
    problems: &[Problem<N>],
    slots: &mut [MaybeUninit<Answer<N>>],
) {
    debug_assert_eq!(problems.len(), slots.len());
    for ((w0, z0, rbar), slot) in problems.iter().zip(slots) {
        slot.write(solve_portable(w0, z0, *rbar));
    }
}

/// [`solve_run`] compiled for AVX2 and FMA, as `solve_avx2_fma` is for
/// one problem (the same answers bit for bit).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn solve_run_avx2_fma<const N: usize>(
    problems: &[Problem<N>],
    slots: &mut [MaybeUninit<Answer<N>>],
) {
    solve_run_portable(problems, slots)
}
