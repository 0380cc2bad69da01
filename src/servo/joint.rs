//! A joint servo that tracks a planned joint trajectory: each joint a double
//! integrator sampled at the trajectory's rate (exact zero-order hold), the
//! planned acceleration fed forward and the disk-pole LQR of
//! [`super::lqr`] on the tracking error.
//!
//! The feedback is designed once in units of the sample (position in
//! `dt^2`, velocity in `dt` per unit acceleration), where the sampled
//! double integrator is `A = [[1, 1], [0, 1]]`, `B = [1/2, 1]'` for every
//! `dt`; weights `Q = diag(1, 0)` (the position error) and a cheap control,
//! `R =` [`EFFORT_WEIGHT`], so the disk shapes the loop. Centred at 0 it
//! lets the poles onto the negative real axis: the fastest settling, with
//! an error that changes sign every sample (overshoot of 8-14%). Moved
//! right (`beta > 0`), the poles stay positive: no overshoot, slower
//! settling. The physical gains are `kp = k_w / dt^2`, `kd = k_z / dt`.

use super::lqr::{DiskLqr, LqrError};
use crate::robot::motion::JointTrajectory;
use nalgebra::{Complex, DMatrix};

/// Why a tracking simulation was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ServoError {
    /// The feedback design was rejected.
    #[error("servo design: {0}")]
    Design(#[from] LqrError),
    /// The reference is not sampled at one rate.
    #[error("the reference must be sampled at one rate with at least two samples; sample {index} is {found} s after the previous one, not {expected} s")]
    Sampling {
        /// The offending sample.
        index: usize,
        /// Its spacing.
        found: f64,
        /// The first spacing.
        expected: f64,
    },
    /// A plant parameter is out of its range.
    #[error("{field} = {value}: {expected}")]
    InvalidField {
        /// The parameter.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

/// The weight of the control effort against the position error, in units
/// of the sample (`Q = diag(1, 0)`): cheap, so that the loop is as fast as
/// its disk allows and the disk shapes it.
pub const EFFORT_WEIGHT: f64 = 1e-2;

/// The feedback of one joint (the same for every joint).
#[derive(Debug, Clone, PartialEq)]
pub struct JointServo {
    /// Sample period (s).
    pub dt: f64,
    /// Gain in units of the sample, `[k_w, k_z]`.
    pub k: [f64; 2],
    /// Closed-loop eigenvalues (inside the disk).
    pub eigenvalues: Vec<Complex<f64>>,
    /// The design's Riccati residual.
    pub riccati_residual: f64,
    /// The disk `(alpha, beta)`.
    pub disk: (f64, f64),
}

/// The plant the servo drives: the real joint differs from the model.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plant {
    /// Relative inertia error: the joint accelerates by
    /// `u / (1 + inertia_error)` (0.2: 20% more inertia than modelled).
    pub inertia_error: f64,
    /// An acceleration pulse on every joint: start (s), duration (s), and
    /// the acceleration of each joint (rad/s^2).
    pub pulse: Option<(f64, f64, Vec<f64>)>,
}

/// Tracking errors of one simulation, per joint.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Tracking {
    /// Largest `|q - q_ref|` (rad).
    pub max: Vec<f64>,
    /// Root mean square of `q - q_ref` over the samples (rad).
    pub rms: Vec<f64>,
    /// Largest `|q' - q'_ref|` (rad/s).
    pub max_velocity: Vec<f64>,
    /// `|q - q_ref|` at the last sample (rad).
    pub final_error: Vec<f64>,
    /// Samples simulated (the reference's and the settling ones).
    pub samples: usize,
}

/// The step response of the sampled error dynamics from a unit position
/// error at rest: how much it overshoots and how long it takes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StepResponse {
    /// Largest excursion past zero, relative to the initial error.
    pub overshoot: f64,
    /// Samples until the error stays within 2% of the initial one.
    pub settling_samples: usize,
}

impl JointServo {
    /// The disk-pole LQR for a joint sampled at `rate_hz`, every pole of
    /// the sampled loop inside `|z - beta| < alpha`.
    pub fn design(rate_hz: f64, alpha: f64, beta: f64) -> Result<Self, ServoError> {
        if !(rate_hz > 0.0 && rate_hz.is_finite()) {
            return Err(ServoError::InvalidField {
                field: "rate_hz",
                value: rate_hz,
                expected: "must be a positive finite number",
            });
        }
        let d = DiskLqr {
            a: DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]),
            b: DMatrix::from_row_slice(2, 1, &[0.5, 1.0]),
            q: DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]),
            r: DMatrix::from_element(1, 1, EFFORT_WEIGHT),
            alpha,
            beta,
        }
        .design()?;
        Ok(JointServo {
            dt: 1.0 / rate_hz,
            k: [d.k[(0, 0)], d.k[(0, 1)]],
            eigenvalues: d.eigenvalues,
            riccati_residual: d.riccati_residual,
            disk: (alpha, beta),
        })
    }

    /// Physical gains `(kp, kd)`: `u = q''_ref - kp e - kd e'`.
    pub fn gains(&self) -> (f64, f64) {
        (self.k[0] / (self.dt * self.dt), self.k[1] / self.dt)
    }

    /// The step response of the sampled loop, over at most `samples`.
    pub fn step_response(&self, samples: usize) -> StepResponse {
        let (mut w, mut z) = (1.0f64, 0.0f64);
        let (mut overshoot, mut settled_at) = (0.0f64, 0usize);
        for k in 1..=samples {
            let u = -(self.k[0] * w + self.k[1] * z);
            (w, z) = (w + z + 0.5 * u, z + u);
            overshoot = overshoot.max(-w);
            if w.abs() > 0.02 {
                settled_at = k;
            }
        }
        StepResponse {
            overshoot,
            settling_samples: settled_at,
        }
    }
}

/// Simulates every joint of `reference` on `plant` at the reference's rate:
/// the planned acceleration (its mean over each sample, so that the model
/// lands on the planned velocity) fed forward, plus `servo`'s feedback on
/// the measured tracking error if given; then `settle` more samples holding
/// the final configuration. The plant is integrated exactly (piecewise
/// constant acceleration, split at the pulse's edges).
pub fn track(
    reference: &JointTrajectory,
    servo: Option<&JointServo>,
    plant: &Plant,
    settle: usize,
) -> Result<Tracking, ServoError> {
    let times = &reference.times;
    let n = reference.dof();
    if times.len() < 2 {
        return Err(ServoError::Sampling {
            index: times.len(),
            found: f64::NAN,
            expected: f64::NAN,
        });
    }
    let dt = times[1] - times[0];
    // Uniform spacing, except that the last sample may close early (at T).
    let last = times.len() - 1;
    for i in 2..times.len() {
        let step = times[i] - times[i - 1];
        let ok = (step - dt).abs() <= 1e-9 * dt || (i == last && step < dt);
        if !ok {
            return Err(ServoError::Sampling {
                index: i,
                found: step,
                expected: dt,
            });
        }
    }
    if let Some(s) = servo {
        if (s.dt - dt).abs() > 1e-9 * dt {
            return Err(ServoError::Sampling {
                index: 1,
                found: dt,
                expected: s.dt,
            });
        }
    }
    if !(plant.inertia_error > -1.0 && plant.inertia_error.is_finite()) {
        return Err(ServoError::InvalidField {
            field: "inertia_error",
            value: plant.inertia_error,
            expected: "must be finite and above -1",
        });
    }
    if let Some((t0, duration, a)) = &plant.pulse {
        if !(t0.is_finite() && duration.is_finite() && *duration >= 0.0)
            || a.len() != n
            || a.iter().any(|x| !x.is_finite())
        {
            return Err(ServoError::InvalidField {
                field: "pulse",
                value: *duration,
                expected: "a finite start, a duration >= 0 and one finite acceleration per joint",
            });
        }
    }
    let steps = last + settle;
    // The reference at step k (held after the end).
    let at = |k: usize| {
        let i = k.min(last);
        (
            reference.q_at(i),
            if k >= last {
                None
            } else {
                Some(reference.qd_at(i))
            },
        )
    };
    let gain = 1.0 / (1.0 + plant.inertia_error);
    let (mut max, mut sum2, mut max_v) = (vec![0.0f64; n], vec![0.0f64; n], vec![0.0f64; n]);
    let mut last_error = vec![0.0f64; n];
    for j in 0..n {
        let (mut q, mut v) = (reference.q_at(0)[j], reference.qd_at(0)[j]);
        for k in 0..=steps {
            let (q_ref, qd_ref) = at(k);
            let vr = qd_ref.map_or(0.0, |v| v[j]);
            let (e, ev) = (q - q_ref[j], v - vr);
            max[j] = max[j].max(e.abs());
            max_v[j] = max_v[j].max(ev.abs());
            sum2[j] += e * e;
            if k == steps {
                last_error[j] = e.abs();
                break;
            }
            // The planned acceleration's mean over this sample (the last
            // interval may be shorter than dt: its mean over its length).
            let h = if k < last {
                times[k + 1] - times[k]
            } else {
                dt
            };
            let ff = if k < last {
                (reference.qd_at(k + 1)[j] - vr) / h
            } else {
                0.0
            };
            let fb = servo.map_or(0.0, |s| -(s.k[0] * e / (dt * dt) + s.k[1] * ev / dt));
            // Exact integration over the sample, split where the
            // feed-forward ends (a last interval shorter than dt) and at the
            // pulse's edges.
            let t = k as f64 * dt;
            let mut edges = vec![0.0, h.min(dt), dt];
            let pulse = plant.pulse.as_ref().map(|(t0, duration, a)| {
                let (a0, a1) = ((t0 - t).clamp(0.0, dt), (t0 + duration - t).clamp(0.0, dt));
                edges.extend([a0, a1]);
                (a0, a1, a[j])
            });
            edges.sort_by(f64::total_cmp);
            for pair in edges.windows(2) {
                let span = pair[1] - pair[0];
                if span <= 0.0 {
                    continue;
                }
                let mid = 0.5 * (pair[0] + pair[1]);
                let mut acc = gain * (fb + if mid < h { ff } else { 0.0 });
                if let Some((a0, a1, a)) = pulse {
                    if mid >= a0 && mid < a1 {
                        acc += a;
                    }
                }
                q += v * span + 0.5 * acc * span * span;
                v += acc * span;
            }
        }
    }
    let count = (steps + 1) as f64;
    Ok(Tracking {
        max,
        rms: sum2.iter().map(|s| (s / count).sqrt()).collect(),
        max_velocity: max_v,
        final_error: last_error,
        samples: steps + 1,
    })
}
