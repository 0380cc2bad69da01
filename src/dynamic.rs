//! Entry point for data whose dimension is known only at run time (slices),
//! as read from files: n = 1, 2 or 3.

use crate::error::{InputError, SolveError};
use crate::solver::{solve, Case, Solution};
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
