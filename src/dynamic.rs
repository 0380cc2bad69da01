//! Entry point for data whose dimension is known only at run time (slices),
//! as read from files: n = 1, 2 or 3.

use crate::error::{InputError, SolveError};
use crate::solver::{solve, solve_batch, Case, Problem, Solution};
use nalgebra::SVector;

/// A solution of dimension 1, 2 or 3.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum AnySolution {
    /// n = 1.
    D1(Solution<1>),
    /// n = 2.
    D2(Solution<2>),
    /// n = 3.
    D3(Solution<3>),
}

macro_rules! each {
    ($s:expr, $x:ident => $body:expr) => {
        match $s {
            AnySolution::D1($x) => $body,
            AnySolution::D2($x) => $body,
            AnySolution::D3($x) => $body,
        }
    };
}

impl AnySolution {
    /// Minimum time `T`.
    pub fn t_final(&self) -> f64 {
        each!(self, s => s.t_final())
    }

    /// Optimal acceleration at `t`, in the input's coordinates.
    pub fn acceleration(&self, t: f64) -> Vec<f64> {
        each!(self, s => s.acceleration(t).as_slice().to_vec())
    }

    /// Position relative to the goal, velocity and acceleration at `t`.
    pub fn state(&self, t: f64) -> [Vec<f64>; 3] {
        each!(self, s => {
            let st = s.state(t);
            [st.position.as_slice().to_vec(), st.velocity.as_slice().to_vec(), st.acceleration.as_slice().to_vec()]
        })
    }

    /// [`AnySolution::state`] into `n`-long buffers (any of them shorter
    /// is left alone); allocates nothing.
    pub fn state_into(&self, t: f64, out: [&mut [f64]; 3]) {
        each!(self, s => {
            let st = s.state(t);
            for (dst, src) in out.into_iter().zip([st.position, st.velocity, st.acceleration]) {
                if let Some(d) = dst.get_mut(..src.len()) {
                    d.copy_from_slice(src.as_slice());
                }
            }
        })
    }

    /// The case that produced the solution.
    pub fn case(&self) -> Case {
        each!(self, s => s.case)
    }

    /// The paper's constants `c1..c4` in plane coordinates (see
    /// [`crate::TangentLaw::paper_constants`]).
    pub fn paper_constants(&self) -> [f64; 4] {
        each!(self, s => s.law.paper_constants())
    }

    /// The law's `(a, b)` in the input's coordinates (see
    /// [`crate::Solution::law_coefficients`]).
    pub fn law_coefficients(&self) -> (Vec<f64>, Vec<f64>) {
        each!(self, s => {
            let (a, b) = s.law_coefficients();
            (a.as_slice().to_vec(), b.as_slice().to_vec())
        })
    }

    /// Dimension n.
    pub fn dim(&self) -> usize {
        match self {
            AnySolution::D1(_) => 1,
            AnySolution::D2(_) => 2,
            AnySolution::D3(_) => 3,
        }
    }
}

fn fixed<const N: usize>(v: &[f64]) -> SVector<f64, N> {
    SVector::<f64, N>::from_column_slice(v)
}

/// Solves with `w0`, `z0` given as slices of equal length 1, 2 or 3.
///
/// ```
/// let s = tangent::solve_slice(&[15.0, 10.0], &[-1.0, 4.0], 1.0).unwrap();
/// assert!((s.t_final() - 12.6413).abs() < 1e-4);
/// assert!(tangent::solve_slice(&[1.0], &[1.0, 2.0], 1.0).is_err());
/// ```
pub fn solve_slice(w0: &[f64], z0: &[f64], rbar: f64) -> Result<AnySolution, SolveError> {
    if w0.len() != z0.len() {
        return Err(InputError::DimensionMismatch {
            w0: w0.len(),
            z0: z0.len(),
        }
        .into());
    }
    Ok(match w0.len() {
        1 => AnySolution::D1(solve(&fixed::<1>(w0), &fixed::<1>(z0), rbar)?),
        2 => AnySolution::D2(solve(&fixed::<2>(w0), &fixed::<2>(z0), rbar)?),
        3 => AnySolution::D3(solve(&fixed::<3>(w0), &fixed::<3>(z0), rbar)?),
        n => return Err(InputError::UnsupportedDimension(n).into()),
    })
}

/// One problem given as slices, as read from a file: `(w0, z0, rbar)`.
pub type SliceProblem<'a> = (&'a [f64], &'a [f64], f64);

/// Solves every problem and returns the results in input order, each
/// exactly what [`solve_slice`] returns for it. The problems of each
/// dimension go through [`solve_batch`] together (every core of rayon's
/// current pool); a problem whose dimensions are bad is its own `Err`.
///
/// ```
/// let (w, z) = (vec![vec![1.0, 0.0, 0.0], vec![15.0, 10.0], vec![1.0]], vec![vec![0.0, 1.0, 0.0], vec![-1.0, 4.0], vec![1.0, 2.0]]);
/// let problems: Vec<_> = w.iter().zip(&z).map(|(w, z)| (&w[..], &z[..], 1.0)).collect();
/// let solved = tangent::dynamic::solve_slice_batch(&problems);
/// assert_eq!(solved[0], tangent::solve_slice(&w[0], &z[0], 1.0));
/// assert!((solved[1].as_ref().unwrap().t_final() - 12.6413).abs() < 1e-4);
/// assert!(solved[2].is_err()); // lengths 1 and 2
/// ```
pub fn solve_slice_batch(problems: &[SliceProblem<'_>]) -> Vec<Result<AnySolution, SolveError>> {
    let mut out: Vec<Option<Result<AnySolution, SolveError>>> = std::iter::repeat_with(|| None)
        .take(problems.len())
        .collect();
    batch_of::<1>(problems, &mut out, AnySolution::D1);
    batch_of::<2>(problems, &mut out, AnySolution::D2);
    batch_of::<3>(problems, &mut out, AnySolution::D3);
    // What is left has bad dimensions: `solve_slice` says which.
    out.into_iter()
        .zip(problems)
        .map(|(r, &(w0, z0, rbar))| r.unwrap_or_else(|| solve_slice(w0, z0, rbar)))
        .collect()
}

/// The problems of dimension `N`, solved as one batch into their places.
fn batch_of<const N: usize>(
    problems: &[SliceProblem<'_>],
    out: &mut [Option<Result<AnySolution, SolveError>>],
    wrap: fn(Solution<N>) -> AnySolution,
) {
    let (at, batch): (Vec<usize>, Vec<Problem<N>>) = problems
        .iter()
        .enumerate()
        .filter(|(_, (w0, z0, _))| w0.len() == N && z0.len() == N)
        .map(|(k, &(w0, z0, rbar))| (k, (fixed::<N>(w0), fixed::<N>(z0), rbar)))
        .unzip();
    if batch.is_empty() {
        return;
    }
    for (k, r) in at.into_iter().zip(solve_batch(&batch)) {
        out[k] = Some(r.map(wrap));
    }
}
