//! Open-loop-feedback re-planning (`tangent::servo::replan`): arrival,
//! timing, the bound on every control, the terminal law's capture region,
//! and rejected specifications. Every run is re-simulated here from the
//! commanded controls (RK4 substeps, exact for piecewise-constant
//! acceleration), independently of the loop's own plant.

use nalgebra::Vector3;
use tangent::rng::SplitMix64;
use tangent::servo::replan::{
    replan, replan_observed, Disturbance, Mode, ReplanError, ReplanReport, ReplanSpec, Terminal,
    Tolerance,
};

fn spec(w0: &[f64], z0: &[f64], rbar: f64, rate_hz: f64) -> ReplanSpec {
    ReplanSpec {
        w0: w0.to_vec(),
        z0: z0.to_vec(),
        rbar,
        rate_hz,
        disturbance: None,
        actuator_gain: 1.0,
        tolerance: Tolerance::default(),
        max_time: None,
    }
}

/// Runs `s`, re-simulates the commanded controls through the actuator gain
/// and a pulse (if any) by RK4, and checks the run's claims: every control
/// within the bound, each measured state the re-simulated one, and the
/// arrival within the tolerance.
fn run_checked(s: &ReplanSpec) -> ReplanReport {
    let n = s.w0.len();
    let h = 1.0 / s.rate_hz;
    let mut state: Vec<(f64, f64)> = (0..n).map(|i| (s.w0[i], s.z0[i])).collect();
    let mut worst_state = 0.0f64;
    let mut peak = 0.0f64;
    let report = replan_observed(s, |sample| {
        let scale = 1.0 + s.w0.iter().chain(&s.z0).fold(0.0f64, |m, x| m.max(x.abs()));
        for (i, (w, z)) in state.iter().enumerate() {
            worst_state = worst_state
                .max((sample.w[i] - w).abs() / scale)
                .max((sample.z[i] - z).abs() / scale);
        }
        let un = sample.u.iter().map(|x| x * x).sum::<f64>().sqrt();
        peak = peak.max(un);
        // RK4 on each piece of the sample between the pulse's edges (exact
        // for the constant acceleration of a piece).
        let mut edges = vec![sample.t, sample.t + h];
        let pulse = match &s.disturbance {
            Some(Disturbance::Pulse {
                t,
                duration,
                acceleration,
            }) => {
                for e in [*t, t + duration] {
                    if e > sample.t && e < sample.t + h {
                        edges.push(e);
                    }
                }
                Some((*t, t + duration, acceleration.clone()))
            }
            _ => None,
        };
        edges.sort_by(f64::total_cmp);
        for pair in edges.windows(2) {
            let (t0, dt) = (pair[0], pair[1] - pair[0]);
            let mid = t0 + 0.5 * dt;
            for (i, st) in state.iter_mut().enumerate() {
                let mut a = sample.u[i] * s.actuator_gain;
                if let Some((start, end, acc)) = &pulse {
                    if mid >= *start && mid < *end {
                        a += acc[i];
                    }
                }
                let f = |(_, z): (f64, f64)| (z, a);
                let k1 = f(*st);
                let k2 = f((st.0 + 0.5 * dt * k1.0, st.1 + 0.5 * dt * k1.1));
                let k3 = f((st.0 + 0.5 * dt * k2.0, st.1 + 0.5 * dt * k2.1));
                let k4 = f((st.0 + dt * k3.0, st.1 + dt * k3.1));
                st.0 += dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                st.1 += dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            }
        }
    })
    .unwrap();
    assert!(peak <= s.rbar, "a control of norm {peak} > rbar {}", s.rbar);
    assert!(report.max_control_norm <= s.rbar);
    assert!((report.max_control_norm - peak).abs() <= 1e-12 * s.rbar);
    // Noise is drawn inside the loop: its runs are checked for the bound only.
    if !matches!(s.disturbance, Some(Disturbance::Noise { .. })) {
        assert!(
            worst_state < 1e-12,
            "states off the re-simulation by {worst_state}"
        );
        if report.arrived {
            let (wn, zn) = state
                .iter()
                .fold((0.0, 0.0), |(a, b), (w, z)| (a + w * w, b + z * z));
            let scale = 1e-12 * (1.0 + s.rbar);
            assert!(wn.sqrt() <= s.tolerance.position + scale, "{}", wn.sqrt());
            assert!(zn.sqrt() <= s.tolerance.velocity + scale, "{}", zn.sqrt());
        }
    }
    report
}

fn random_specs(count: usize, seed: u64) -> Vec<ReplanSpec> {
    let mut g = SplitMix64::new(seed);
    (0..count)
        .map(|k| {
            let n = 1 + k % 3;
            let w: Vec<f64> = (0..n).map(|_| g.uniform(-1.0, 1.0)).collect();
            let z: Vec<f64> = (0..n).map(|_| g.uniform(-1.0, 1.0)).collect();
            let rbar = 10f64.powf(g.uniform(-0.5, 1.5));
            let rate = [100.0, 250.0, 1000.0][k % 3];
            spec(&w, &z, rbar, rate)
        })
        .collect()
}

/// Without disturbance the loop arrives at the first sample at or after
/// `T`, within one sample of the plan, except where `T` ends a hair before a
/// sample instant (the held controls need a little slack that the last
/// fraction of a sample does not give): there one sample later. 600 seeded
/// runs over 1 to 3 dimensions and 100 Hz to 1 kHz: 596 on the first
/// sample, 4 (each ending within 0.006 samples of an instant) on the next.
/// No run needs the terminal phase, and none the colinear fallback (one
/// sample of one run did, on the switching curve 4.2e-9 rad off colinear,
/// before the solver finished such data in double-double).
#[test]
fn without_disturbance_arrives_within_one_sample_of_the_plan() {
    let (mut on_time, mut next, mut fallbacks) = (0, 0, 0);
    for s in random_specs(600, 99) {
        let r = run_checked(&s);
        let h = 1.0 / s.rate_hz;
        let t = r.t_arrival.expect("arrives");
        let first = (r.t_planned / h).ceil() * h;
        assert_eq!(r.terminal_samples, 0, "{s:?}");
        fallbacks += r.colinear_fallbacks;
        if (t - first).abs() < 1e-9 {
            on_time += 1;
        } else {
            assert!(
                (t - first - h).abs() < 1e-9,
                "arrived at {t}, planned {}: {s:?}",
                r.t_planned
            );
            assert!(first - r.t_planned < 0.006 * h, "late with slack: {s:?}");
            next += 1;
        }
    }
    assert_eq!((on_time, next, fallbacks), (596, 4, 0));
}

#[test]
fn the_papers_example_arrives_on_its_sample() {
    let r = run_checked(&spec(&[15.0, 10.0], &[-1.0, 4.0], 1.0, 100.0));
    assert!((r.t_planned - 12.641).abs() < 5e-4);
    // T = 12.6413: the first sample at or after it is 12.65 s.
    assert!((r.t_arrival.unwrap() - 12.65).abs() < 1e-9);
}

#[test]
fn a_pulse_is_rejected() {
    for (k, mut s) in random_specs(30, 11).into_iter().enumerate() {
        let n = s.w0.len();
        let t_plan = replan(&s).unwrap().t_planned;
        // Up to half the bound, for a tenth of the move, a third of the way.
        let a: Vec<f64> = (0..n)
            .map(|i| 0.5 * s.rbar * if (i + k) % 2 == 0 { 1.0 } else { -0.6 } / (n as f64).sqrt())
            .collect();
        s.disturbance = Some(Disturbance::Pulse {
            t: t_plan / 3.0,
            duration: t_plan / 10.0,
            acceleration: a,
        });
        let r = run_checked(&s);
        assert!(r.arrived, "{s:?} {r:?}");
    }
}

#[test]
fn a_weaker_actuator_still_arrives() {
    for gain in [0.8, 0.9, 0.95] {
        for mut s in random_specs(30, 13) {
            s.actuator_gain = gain;
            let r = run_checked(&s);
            assert!(r.arrived, "gain {gain}: {s:?} {r:?}");
            assert!(r.t_arrival.unwrap() > r.t_planned);
        }
    }
}

#[test]
fn acceleration_noise_is_held_and_arrival_comes() {
    for (k, mut s) in random_specs(30, 17).into_iter().enumerate() {
        let h = 1.0 / s.rate_hz;
        // Noise whose effect over a sample is a tenth of the tolerance.
        s.disturbance = Some(Disturbance::Noise {
            sigma: 0.1 * s.tolerance.velocity / h,
            seed: k as u64,
        });
        let r = run_checked(&s);
        assert!(r.arrived, "{s:?} {r:?}");
    }
}

#[test]
fn noise_far_above_the_tolerance_does_not_arrive() {
    let mut s = spec(&[1.0, 0.0, 0.0], &[0.0, 0.5, 0.0], 2.0, 1000.0);
    s.disturbance = Some(Disturbance::Noise {
        sigma: 0.1,
        seed: 1,
    });
    s.max_time = Some(3.0);
    let r = run_checked(&s);
    assert!(!r.arrived);
    assert!(r.t_arrival.is_none());
    assert_eq!(r.samples, 3000);
}

#[test]
fn already_at_rest_arrives_at_once() {
    let r = run_checked(&spec(&[0.0, 0.0, 0.0], &[0.0, 0.0, 0.0], 1.0, 1000.0));
    assert_eq!(r.t_arrival, Some(0.0));
    assert_eq!((r.samples, r.resolves), (0, 0));
}

#[test]
fn the_terminal_law_keeps_its_region_and_its_bound() {
    let law = Terminal::get().unwrap();
    let p = law.p;
    let mut g = SplitMix64::new(5);
    let mut worst_ratio = 0.0f64;
    let mut worst_u = 0.0f64;
    for _ in 0..20_000 {
        // A random state on the region's boundary V = c.
        let w = Vector3::new(
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
        );
        let z = Vector3::new(
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
        );
        let k = (law.capture / law.lyapunov(&w, &z)).sqrt();
        let (w, z) = (w * k, z * k);
        let u = law.control(&w, &z);
        worst_u = worst_u.max(u.norm());
        // One sample of the scaled double integrator.
        let (w1, z1) = (w + z + u * 0.5, z + u);
        worst_ratio = worst_ratio.max(law.lyapunov(&w1, &z1) / law.lyapunov(&w, &z));
    }
    assert!(worst_u <= 1.0 + 1e-12, "control {worst_u} on the boundary");
    assert!(
        worst_ratio <= law.contraction * (1.0 + 1e-12),
        "V fell only by {worst_ratio}"
    );
    // The region is tight: the worst direction just outside breaks the bound.
    let pi = p.try_inverse().unwrap();
    let kv = nalgebra::Vector2::new(law.k[0], law.k[1]);
    let dir = pi * kv; // maximises K x on the ellipse
    let x = dir * (1.01 * law.capture / dir.dot(&(p * dir))).sqrt();
    let (w, z) = (Vector3::new(x[0], 0.0, 0.0), Vector3::new(x[1], 0.0, 0.0));
    assert!(law.control(&w, &z).norm() > 1.0);
    // Arrival within the proved number of samples, from the boundary.
    let (tw, tz) = (1e-6, 1e-6);
    let (mut w, mut z) = (
        Vector3::new(x[0], 0.0, 0.0) / 1.01f64.sqrt(),
        Vector3::zeros(),
    );
    z[0] = x[1] / 1.01f64.sqrt();
    let bound = law.steps_to(law.lyapunov(&w, &z), tw, tz);
    let mut steps = 0;
    while !(w.norm() <= tw && z.norm() <= tz) {
        let u = law.control(&w, &z);
        (w, z) = (w + z + u * 0.5, z + u);
        steps += 1;
        assert!(steps <= bound, "not within {bound} samples");
    }
}

#[test]
fn bad_specifications_are_rejected() {
    let good = spec(&[1.0, 0.0], &[0.0, 1.0], 2.0, 500.0);
    type Change = Box<dyn Fn(&mut ReplanSpec)>;
    let cases: Vec<(&str, Change)> = vec![
        ("rbar", Box::new(|s| s.rbar = 0.0)),
        ("rbar", Box::new(|s| s.rbar = f64::NAN)),
        ("rbar", Box::new(|s| s.rbar = -1.0)),
        ("rate_hz", Box::new(|s| s.rate_hz = f64::INFINITY)),
        ("rate_hz", Box::new(|s| s.rate_hz = 0.0)),
        ("w0", Box::new(|s| s.w0[1] = f64::NAN)),
        ("z0", Box::new(|s| s.z0 = vec![1.0])),
        ("w0", Box::new(|s| s.w0 = vec![])),
        ("w0", Box::new(|s| s.w0 = vec![0.0; 4])),
        ("actuator_gain", Box::new(|s| s.actuator_gain = 0.0)),
        (
            "tolerance.position",
            Box::new(|s| s.tolerance.position = -1.0),
        ),
        ("max_time", Box::new(|s| s.max_time = Some(0.0))),
        (
            "disturbance.acceleration",
            Box::new(|s| {
                s.disturbance = Some(Disturbance::Pulse {
                    t: 0.1,
                    duration: 0.1,
                    acceleration: vec![1.0],
                })
            }),
        ),
        (
            "disturbance.duration",
            Box::new(|s| {
                s.disturbance = Some(Disturbance::Pulse {
                    t: 0.1,
                    duration: 0.0,
                    acceleration: vec![1.0, 0.0],
                })
            }),
        ),
        (
            "disturbance.sigma",
            Box::new(|s| {
                s.disturbance = Some(Disturbance::Noise {
                    sigma: -1.0,
                    seed: 0,
                })
            }),
        ),
    ];
    assert!(replan(&good).unwrap().arrived);
    // A move of 63,000 s at 1 kHz: more samples than a run may take.
    let long = spec(&[1.0], &[0.0], 1e-9, 1000.0);
    assert!(matches!(replan(&long), Err(ReplanError::TooLong { .. })));
    let capped = ReplanSpec {
        max_time: Some(1.0),
        ..long
    };
    assert!(!replan(&capped).unwrap().arrived);
    // Disturbances of 1e300: a report with finite numbers (norms of states
    // near the top of f64 do not overflow), or an error once the state or
    // its minimum time leaves f64; never non-finite numbers in a report.
    let mut huge = good.clone();
    for sigma in [1e300, 1e150] {
        huge.disturbance = Some(Disturbance::Noise { sigma, seed: 1 });
        match replan(&huge) {
            Ok(r) => {
                assert!(!r.arrived);
                assert!(r.final_error.position.is_finite() && r.final_error.velocity.is_finite());
            }
            Err(e) => assert!(
                matches!(
                    e,
                    ReplanError::Diverged { .. } | ReplanError::Resolve { .. }
                ),
                "{e}"
            ),
        }
    }
    for (field, change) in cases {
        let mut s = good.clone();
        change(&mut s);
        match replan(&s) {
            Err(ReplanError::InvalidField { field: f, .. })
            | Err(ReplanError::Dimension { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
}

#[test]
fn the_terminal_law_takes_over_after_a_late_disturbance() {
    // A pulse in the last samples leaves a residual for the terminal law.
    let s0 = spec(&[0.5, 0.2, -0.1], &[0.0, 0.1, 0.0], 4.0, 1000.0);
    let t = replan(&s0).unwrap().t_planned;
    let mut s = s0.clone();
    // Inside the last sample before the committed arrival.
    let last = (t * 1000.0).ceil() / 1000.0 - 0.001;
    s.disturbance = Some(Disturbance::Pulse {
        t: last + 0.0002,
        duration: 0.0005,
        acceleration: vec![0.1, 0.0, 0.0],
    });
    let mut modes = Vec::new();
    let r = replan_observed(&s, |x| modes.push(x.mode)).unwrap();
    assert!(r.arrived);
    assert!(
        r.terminal_samples > 0 && modes.contains(&Mode::Terminal),
        "{r:?}"
    );
    run_checked(&s);
}

#[test]
fn a_plan_ending_exactly_on_a_sample_arrives_on_it() {
    // T = 2 s exactly from rest at 1 m, rbar 1, 100 Hz: a plan on the
    // switching curve for its whole second half, where rounding alone moves
    // the continuous minimum time by its square root.
    let r = run_checked(&spec(&[1.0], &[0.0], 1.0, 100.0));
    assert_eq!(r.t_planned, 2.0);
    assert!((r.t_arrival.unwrap() - 2.0).abs() < 1e-12, "{r:?}");
    let r = run_checked(&spec(&[0.5, 0.0, 0.0], &[0.0; 3], 2.0, 1000.0));
    assert!((r.t_arrival.unwrap() - 1.0).abs() < 1e-12, "{r:?}");
}
