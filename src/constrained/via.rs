//! Via points: positions the path passes in order, each with an optional
//! prescribed passing velocity, in least total time under `||a|| <= rbar`.
//!
//! Each leg between consecutive points is an exact minimum-time move to a
//! goal velocity ([`solve_terminal`]), so the total time is a function of
//! the free passing velocities alone, a problem of low dimension (`D` per
//! free via point). It is minimised by Nelder-Mead, which needs no
//! derivatives (the leg time is only piecewise smooth in the velocities),
//! from two starts: stopping at every free via point, and passing each at
//! a speed suited to its neighbours. The result is a local minimum, never
//! slower than stopping at every via point; a global one is not
//! guaranteed. With the passing times fixed, the problem becomes convex,
//! so [`Transcription::solve_steps`](super::Transcription::solve_steps)
//! checks it: no velocities do better at those times (`tests/constrained.rs`).

use super::terminal::{solve_terminal, TerminalSolution};
use super::{ConstrainedError, Move};
use nalgebra::{DVector, SVector};

/// A point the path passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Via<const D: usize> {
    /// The position (m).
    pub position: SVector<f64, D>,
    /// The passing velocity, if prescribed (m/s); free otherwise.
    pub velocity: Option<SVector<f64, D>>,
}

/// Options of [`plan_via`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViaOptions {
    /// Nelder-Mead iterations per start.
    pub max_iterations: usize,
    /// The simplex is converged when its total times differ by this,
    /// relative.
    pub tolerance: f64,
}

impl Default for ViaOptions {
    fn default() -> Self {
        ViaOptions {
            max_iterations: 2000,
            tolerance: 1e-12,
        }
    }
}

/// The result of [`plan_via`].
#[derive(Debug, Clone)]
pub struct ViaPlan<const D: usize> {
    /// The legs, in order (each in its own goal's frame: positions relative
    /// to the leg's end point).
    pub legs: Vec<TerminalSolution<D>>,
    /// The velocity at each via point (prescribed or found).
    pub velocities: Vec<SVector<f64, D>>,
    /// Total time (s).
    pub t_final: f64,
    /// Total time when stopping at every free via point (s).
    pub t_stopping: f64,
    /// `true` when the simplex converged within the iteration limit.
    pub converged: bool,
    /// Total-time evaluations.
    pub evaluations: usize,
}

/// Plans the move through `vias` in order (start and goal as in `m`).
pub fn plan_via<const D: usize>(
    m: &Move<D>,
    vias: &[Via<D>],
    options: &ViaOptions,
) -> Result<ViaPlan<D>, ConstrainedError> {
    for (k, v) in vias.iter().enumerate() {
        let bad = |what: &str| ConstrainedError::Invalid {
            field: format!("vias[{k}].{what}"),
            message: "not finite".into(),
        };
        if !v.position.iter().all(|x| x.is_finite()) {
            return Err(bad("position"));
        }
        if v.velocity.is_some_and(|u| !u.iter().all(|x| x.is_finite())) {
            return Err(bad("velocity"));
        }
    }
    let points: Vec<SVector<f64, D>> = std::iter::once(m.start)
        .chain(vias.iter().map(|v| v.position))
        .chain(std::iter::once(m.goal))
        .collect();
    let free: Vec<usize> = (0..vias.len())
        .filter(|&k| vias[k].velocity.is_none())
        .collect();
    // The velocities at every point for a vector of the free ones.
    let velocities = |x: &DVector<f64>| -> Vec<SVector<f64, D>> {
        let mut out = Vec::with_capacity(points.len());
        out.push(m.start_velocity);
        let mut f = 0;
        for v in vias {
            out.push(v.velocity.unwrap_or_else(|| {
                let u = SVector::from_fn(|i, _| x[f * D + i]);
                f += 1;
                u
            }));
        }
        out.push(m.goal_velocity);
        out
    };
    let legs = |vel: &[SVector<f64, D>]| -> Result<Vec<TerminalSolution<D>>, ConstrainedError> {
        (0..points.len() - 1)
            .map(|k| solve_terminal(&(points[k] - points[k + 1]), &vel[k], &vel[k + 1], m.rbar))
            .collect()
    };
    let mut evaluations = 0;
    let mut total = |x: &DVector<f64>| -> Result<f64, ConstrainedError> {
        evaluations += 1;
        // A leg whose least time is only bracketed (TerminalStatus::
        // NotConverged) counts at its feasible upper end.
        Ok(legs(&velocities(x))?.iter().map(|l| l.t_final).sum())
    };
    let n = free.len() * D;
    let stop = DVector::zeros(n);
    let t_stopping = total(&stop)?;
    let mut best = (stop.clone(), t_stopping);
    let mut converged = true;
    if n > 0 {
        // A second start: pass each free point along the chord of its
        // neighbours at the speed reached from rest over half the shorter
        // neighbouring leg.
        let mut glide = DVector::zeros(n);
        for (f, &k) in free.iter().enumerate() {
            let (a, p, b) = (points[k], points[k + 1], points[k + 2]);
            let chord = b - a;
            let d = (p - a).norm().min((b - p).norm());
            if chord.norm() > 0.0 {
                let u = chord.normalize() * (m.rbar * d).sqrt();
                for i in 0..D {
                    glide[f * D + i] = u[i];
                }
            }
        }
        let scale = (m.rbar
            * points
                .windows(2)
                .map(|w| (w[1] - w[0]).norm())
                .fold(0.0, f64::max))
        .sqrt()
        .max(f64::MIN_POSITIVE);
        for x0 in [stop, glide] {
            let (x, t, ok) = nelder_mead(&mut total, x0, 0.25 * scale, options)?;
            converged &= ok;
            if t < best.1 {
                best = (x, t);
            }
        }
    }
    let vel = velocities(&best.0);
    let legs = legs(&vel)?;
    Ok(ViaPlan {
        t_final: legs.iter().map(|l| l.t_final).sum(),
        legs,
        velocities: vel[1..vel.len() - 1].to_vec(),
        t_stopping,
        converged,
        evaluations,
    })
}

/// Nelder-Mead with the standard coefficients from `x0` with an initial
/// simplex of size `step`; returns the best point, its value and whether
/// the values converged.
fn nelder_mead(
    f: &mut impl FnMut(&DVector<f64>) -> Result<f64, ConstrainedError>,
    x0: DVector<f64>,
    step: f64,
    options: &ViaOptions,
) -> Result<(DVector<f64>, f64, bool), ConstrainedError> {
    let n = x0.len();
    let mut simplex: Vec<(DVector<f64>, f64)> = Vec::with_capacity(n + 1);
    let f0 = f(&x0)?;
    simplex.push((x0.clone(), f0));
    for i in 0..n {
        let mut x = x0.clone();
        x[i] += step;
        let fx = f(&x)?;
        simplex.push((x, fx));
    }
    for _ in 0..options.max_iterations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (lo, hi) = (simplex[0].1, simplex[n].1);
        if hi - lo <= options.tolerance * lo.abs().max(f64::MIN_POSITIVE) {
            let (x, v) = simplex.swap_remove(0);
            return Ok((x, v, true));
        }
        let centroid = simplex[..n]
            .iter()
            .fold(DVector::zeros(n), |c, (x, _)| c + x)
            / n as f64;
        let worst = simplex[n].0.clone();
        let reflected = &centroid + (&centroid - &worst);
        let fr = f(&reflected)?;
        if fr < simplex[0].1 {
            let expanded = &centroid + (&centroid - &worst) * 2.0;
            let fe = f(&expanded)?;
            simplex[n] = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (reflected, fr);
        } else {
            let contracted = &centroid + (&worst - &centroid) * 0.5;
            let fc = f(&contracted)?;
            if fc < simplex[n].1 {
                simplex[n] = (contracted, fc);
            } else {
                let best = simplex[0].0.clone();
                for entry in simplex.iter_mut().skip(1) {
                    let x = &best + (&entry.0 - &best) * 0.5;
                    let fx = f(&x)?;
                    *entry = (x, fx);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (x, v) = simplex.swap_remove(0);
    Ok((x, v, false))
}
