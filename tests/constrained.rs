//! The constrained transcription against independent answers: the exact
//! solver (unconstrained, from above as N grows), closed forms along a line
//! (speed-limited trapezoid, a terminal velocity), constraints that must
//! hold between knots (dense forward evaluation), statuses and bad input.

use nalgebra::Vector3;
use tangent::constrained::{
    plan, ConicStatus, Constraints, Method, Move, Region, TimeSearch, Transcription,
    TranscriptionOptions,
};

fn with_steps(steps: usize) -> TranscriptionOptions {
    TranscriptionOptions {
        steps,
        ..TranscriptionOptions::default()
    }
}

fn rest_to_rest(start: Vector3<f64>, v0: Vector3<f64>, goal: Vector3<f64>, rbar: f64) -> Move<3> {
    Move {
        start,
        start_velocity: v0,
        goal,
        goal_velocity: Vector3::zeros(),
        rbar,
    }
}

/// A move from `(w0, z0)` to the origin, arriving with velocity `zf`.
fn to_origin(w0: Vector3<f64>, z0: Vector3<f64>, zf: Vector3<f64>, rbar: f64) -> Move<3> {
    Move {
        start: w0,
        start_velocity: z0,
        goal: Vector3::zeros(),
        goal_velocity: zf,
        rbar,
    }
}

/// The transcription's minimum time with `steps` steps, checked by forward
/// evaluation.
fn minimum(m: &Move<3>, c: &Constraints<3>, steps: usize) -> f64 {
    let t = Transcription::new(m.clone(), c.clone(), with_steps(steps)).unwrap();
    let found = t.minimum_time().unwrap();
    assert_eq!(found.status, TimeSearch::Converged);
    let best = found.best.expect("a feasible time");
    assert!(best.status.is_solved());
    let check = t.check(&best, 20).unwrap();
    assert!(check.holds(1e-6), "{check:?}");
    best.t_final
}

/// Without extra constraints the transcription's minimum time is above the
/// exact one and converges to it as N grows, like 1/N^2 (measured: the gap
/// falls by about 4 each time N doubles, 2.7e-4 at 25 steps to 4.9e-6 at
/// 200).
#[test]
fn unconstrained_transcription_converges_to_the_exact_time_from_above() {
    let cases = [
        (
            Vector3::new(0.4, -0.2, 0.1),
            Vector3::new(0.0, 0.5, 0.0),
            2.0,
        ),
        (
            Vector3::new(-1.0, 0.3, 0.6),
            Vector3::new(0.8, 0.8, -0.4),
            5.0,
        ),
    ];
    let mut all = Vec::new();
    for (w0, z0, rbar) in cases {
        let m = rest_to_rest(w0, z0, Vector3::zeros(), rbar);
        let exact = tangent::solve(&w0, &z0, rbar).unwrap().t_final();
        let mut last = f64::INFINITY;
        let mut gaps = Vec::new();
        for steps in [25, 50, 100, 200] {
            let t = minimum(&m, &Constraints::default(), steps);
            let gap = (t - exact) / exact;
            println!("N = {steps}: T = {t:.9} (exact {exact:.9}), relative gap {gap:.3e}");
            assert!(gap > -2e-6, "below the exact time: {gap:e}");
            assert!(t <= last * (1.0 + 2e-6), "not decreasing at N = {steps}");
            last = t;
            gaps.push(gap.max(1e-9));
        }
        // Converges like 1/N^2: 25 -> 200 steps divides the gap by about
        // 64 (the bisection's 1e-6 blurs the last one).
        assert!(gaps[3] < 1e-5, "{gaps:?}");
        assert!(gaps[0] / gaps[3] > 40.0, "{gaps:?}");
        all.push(gaps);
    }
    // The README's figures (the first case), to 10%.
    for (gap, readme) in all[0].iter().zip([2.7e-4, 6.8e-5, 1.8e-5, 4.9e-6]) {
        assert!((gap / readme - 1.0).abs() < 0.1, "{gap:e} vs {readme:e}");
    }
}

/// The README's example: a speed bound and a wall across the exact path.
#[test]
fn the_readme_example_plans_by_transcription() {
    let m = Move {
        start: Vector3::new(1.0, 0.0, 0.0),
        start_velocity: Vector3::new(0.0, 1.2, 0.0),
        goal: Vector3::zeros(),
        goal_velocity: Vector3::zeros(),
        rbar: 2.0,
    };
    let c = Constraints {
        speed: Some(1.3),
        regions: vec![Region::HalfSpace {
            normal: Vector3::y(),
            offset: 0.4,
        }],
        ..Constraints::default()
    };
    let planned = plan(&m, &c, &TranscriptionOptions::default()).unwrap();
    assert_eq!(planned.method(), Method::Transcription);
    let t = planned.t_final().unwrap();
    assert!((t - 1.8036).abs() < 1e-4, "{t}");
}

/// Along a line from rest to rest with `||v|| <= zbar < sqrt(d rbar)` the
/// minimum time is the trapezoid's `d / zbar + zbar / rbar`.
#[test]
fn a_speed_bound_gives_the_trapezoid_along_a_line() {
    let goal = Vector3::new(1.2, -0.6, 0.4);
    let (rbar, zbar) = (2.0, 0.5);
    let d = goal.norm();
    assert!(zbar * zbar < d * rbar);
    let trapezoid = d / zbar + zbar / rbar;
    let m = rest_to_rest(Vector3::zeros(), Vector3::zeros(), goal, rbar);
    let c = Constraints {
        speed: Some(zbar),
        ..Constraints::default()
    };
    let mut gaps = Vec::new();
    for steps in [50, 200] {
        let t = minimum(&m, &c, steps);
        let gap = (t - trapezoid) / trapezoid;
        println!("N = {steps}: T = {t:.9}, trapezoid {trapezoid:.9}, gap {gap:.3e}");
        assert!(gap > -2e-6, "{gap}");
        gaps.push(gap);
    }
    assert!(gaps[1] < 2e-3 && gaps[1] < gaps[0], "{gaps:?}");
    assert!(
        (gaps[1] / 7.3e-5 - 1.0).abs() < 0.1,
        "README: {:e}",
        gaps[1]
    );
    // The exact unconstrained solution breaks the bound, so `plan` uses the
    // transcription and says so.
    let planned = plan(&m, &c, &with_steps(100)).unwrap();
    assert_eq!(planned.method(), Method::Transcription);
    assert!(planned.t_final().unwrap() > trapezoid);
}

/// Along a line from rest, the least time to arrive at distance d with
/// speed vf (bang-bang: up to vp, then down to vf, vp^2 = rbar d + vf^2/2).
#[test]
fn a_terminal_velocity_along_a_line_matches_the_closed_form() {
    let dir = Vector3::new(0.6, 0.0, 0.8);
    let (d, vf, rbar): (f64, f64, f64) = (1.5, 0.7, 3.0);
    let vp = (rbar * d + 0.5 * vf * vf).sqrt();
    let closed = vp / rbar + (vp - vf) / rbar;
    let m = Move {
        start: Vector3::zeros(),
        start_velocity: Vector3::zeros(),
        goal: dir * d,
        goal_velocity: dir * vf,
        rbar,
    };
    let t = minimum(&m, &Constraints::default(), 200);
    let gap = (t - closed) / closed;
    println!("terminal velocity: T = {t:.9}, closed form {closed:.9}, gap {gap:.3e}");
    assert!(gap > -2e-6 && gap < 5e-3, "{gap}");
    assert!((gap / 5.3e-6 - 1.0).abs() < 0.2, "README: {gap:e}");
    // Without constraints `plan` takes the exact terminal-velocity solution.
    let planned = plan(&m, &Constraints::default(), &with_steps(50)).unwrap();
    assert_eq!(planned.method(), Method::Exact);
    assert!((planned.t_final().unwrap() / closed - 1.0).abs() < 1e-12);
    // With a speed bound below its peak speed, the transcription.
    let slow = Constraints {
        speed: Some(0.9 * vp),
        ..Constraints::default()
    };
    let planned = plan(&m, &slow, &with_steps(50)).unwrap();
    assert_eq!(planned.method(), Method::Transcription);
    assert!(planned.t_final().unwrap() > closed);
}

/// Constraints that the exact solution keeps: `plan` returns it, and the
/// transcription with and without them agrees.
#[test]
fn inactive_constraints_change_nothing() {
    let (w0, z0, rbar) = (
        Vector3::new(0.4, -0.2, 0.1),
        Vector3::new(0.0, 0.5, 0.0),
        2.0,
    );
    let goal = Vector3::new(0.1, 0.2, 0.3);
    let m = rest_to_rest(goal + w0, z0, goal, rbar);
    let exact = tangent::solve(&w0, &z0, rbar).unwrap();
    let peak = (0..=1000)
        .map(|i| {
            exact
                .state(exact.t_final() * i as f64 / 1000.0)
                .velocity
                .norm()
        })
        .fold(0.0, f64::max);
    let loose = Constraints {
        speed: Some(2.0 * peak),
        velocity_box: Some(Vector3::repeat(2.0 * peak)),
        acceleration_box: Some(Vector3::repeat(2.0 * rbar)),
        regions: vec![
            Region::Ball {
                center: goal,
                radius: 5.0,
            },
            Region::Box {
                min: goal - Vector3::repeat(3.0),
                max: goal + Vector3::repeat(3.0),
            },
            Region::HalfSpace {
                normal: Vector3::new(0.0, 0.0, 1.0),
                offset: 10.0,
            },
        ],
    };
    let planned = plan(&m, &loose, &with_steps(100)).unwrap();
    assert_eq!(planned.method(), Method::Exact);
    assert_eq!(planned.t_final(), Some(exact.t_final()));
    // Near the least feasible time the cone program's feasible set has
    // almost no interior, and Clarabel reports numerical trouble on some
    // feasible times (counted as not feasible): the searches agree to about
    // 1e-5, below the discretisation error at 60 steps (5e-5).
    let free = minimum(&m, &Constraints::default(), 60);
    let constrained = minimum(&m, &loose, 60);
    assert!(
        ((free - constrained) / free).abs() <= 2e-5,
        "{free} {constrained}"
    );
}

/// A half-space cutting the exact path's bulge: the transcription keeps the
/// path inside between knots too (dense forward evaluation), and pays for
/// it in time.
#[test]
fn a_region_holds_between_knots() {
    let (w0, z0, rbar) = (
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.0, 1.2, 0.0),
        2.0,
    );
    let m = rest_to_rest(w0, z0, Vector3::zeros(), rbar);
    let exact = tangent::solve(&w0, &z0, rbar).unwrap();
    let bulge = (0..=1000)
        .map(|i| exact.state(exact.t_final() * i as f64 / 1000.0).position.y)
        .fold(0.0, f64::max);
    // Any path rises at least the stopping distance z0y^2 / (2 rbar); the
    // exact one rises more. A wall between the two binds and is feasible.
    let stop = z0.y * z0.y / (2.0 * rbar);
    assert!(bulge > 1.1 * stop, "{bulge} {stop}");
    let wall = 0.5 * (stop + bulge);
    let c = Constraints {
        regions: vec![Region::HalfSpace {
            normal: Vector3::new(0.0, 1.0, 0.0),
            offset: wall,
        }],
        ..Constraints::default()
    };
    let t = Transcription::new(m.clone(), c.clone(), with_steps(80)).unwrap();
    let found = t.minimum_time().unwrap();
    let best = found.best.unwrap();
    let check = t.check(&best, 250).unwrap();
    assert!(check.constraint_excess <= 0.0, "{check:?}");
    assert!(check.holds(1e-6), "{check:?}");
    assert!(best.t_final > exact.t_final() * 1.01);
    // The check fails what it must: a 1% larger control breaks the bound
    // and misses the goal; a shifted wall is crossed.
    let mut louder = best.clone();
    for r in louder.accelerations.iter_mut() {
        *r *= 1.01;
    }
    let bad = t.check(&louder, 250).unwrap();
    assert!(bad.bound_excess > 5e-3 && bad.end_error > 1e-4, "{bad:?}");
    assert!(!bad.holds(1e-6));
    let lower_wall = Constraints {
        regions: vec![Region::HalfSpace {
            normal: Vector3::new(0.0, 1.0, 0.0),
            offset: wall - 1e-3,
        }],
        ..Constraints::default()
    };
    let shifted = Transcription::new(m.clone(), lower_wall, with_steps(80)).unwrap();
    assert!(shifted.check(&best, 250).unwrap().constraint_excess > 1e-4);
    let peak = (0..=20_000)
        .map(|i| {
            best.state(best.t_final * i as f64 / 20_000.0)
                .unwrap()
                .position
                .y
        })
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(peak <= wall, "{peak} > {wall}");
    // A wall below the stopping distance cannot be kept by any path; the
    // knots alone would miss the first step's rise (with few long steps a
    // wall-crossing first step has both knots inside), the sub-knots of
    // the first and last steps see it.
    let c = Constraints {
        regions: vec![Region::HalfSpace {
            normal: Vector3::new(0.0, 1.0, 0.0),
            offset: 0.6 * stop,
        }],
        ..Constraints::default()
    };
    let t = Transcription::new(m, c, with_steps(80)).unwrap();
    let found = t.minimum_time().unwrap();
    assert_eq!(
        found.status,
        TimeSearch::Infeasible,
        "{:?}",
        found.best.map(|b| b.t_final)
    );
}

/// Valid input that cannot be planned is a status, not an error.
#[test]
fn infeasible_moves_are_statuses() {
    let m = rest_to_rest(
        Vector3::zeros(),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(1.0, 1.0, 0.0),
        2.0,
    );
    for c in [
        Constraints {
            speed: Some(0.5),
            ..Constraints::default()
        },
        Constraints {
            regions: vec![Region::Ball {
                center: Vector3::new(1.0, 1.0, 0.0),
                radius: 0.5,
            }],
            ..Constraints::default()
        },
    ] {
        let t = Transcription::new(m.clone(), c, with_steps(20)).unwrap();
        let fixed = t.solve_at(3.0).unwrap();
        assert_eq!(fixed.status, ConicStatus::Infeasible);
        assert!(fixed.accelerations.is_empty() && fixed.state(1.0).is_none());
        let found = t.minimum_time().unwrap();
        assert_eq!(found.status, TimeSearch::Infeasible);
        assert!(found.best.is_none());
    }
    // Too short a time for the move: Clarabel's certificate of infeasibility.
    let t = Transcription::new(m.clone(), Constraints::default(), with_steps(20)).unwrap();
    let fixed = t.solve_at(0.1).unwrap();
    assert_eq!(
        fixed.status,
        ConicStatus::Infeasible,
        "{}",
        fixed.solver_status
    );
    assert_eq!(fixed.status.name(), "infeasible");
}

#[test]
fn bad_input_is_rejected_with_the_field() {
    let good = rest_to_rest(
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::new(1.0, 0.0, 0.0),
        2.0,
    );
    let bad_moves = [
        (
            Move {
                rbar: 0.0,
                ..good.clone()
            },
            "rbar",
        ),
        (
            Move {
                start: Vector3::new(f64::NAN, 0.0, 0.0),
                ..good.clone()
            },
            "start[0]",
        ),
        (
            Move {
                goal_velocity: Vector3::new(0.0, f64::INFINITY, 0.0),
                ..good.clone()
            },
            "goal_velocity[1]",
        ),
    ];
    for (m, field) in bad_moves {
        let e = Transcription::new(m, Constraints::default(), TranscriptionOptions::default())
            .unwrap_err();
        assert!(e.to_string().starts_with(field), "{e}");
    }
    let bad_constraints = [
        (
            Constraints {
                speed: Some(-1.0),
                ..Constraints::default()
            },
            "speed",
        ),
        (
            Constraints {
                velocity_box: Some(Vector3::new(1.0, 0.0, 1.0)),
                ..Constraints::default()
            },
            "velocity_box[1]",
        ),
        (
            Constraints {
                regions: vec![Region::Box {
                    min: Vector3::repeat(1.0),
                    max: Vector3::repeat(0.0),
                }],
                ..Constraints::default()
            },
            "regions[0].max",
        ),
        (
            Constraints {
                regions: vec![Region::HalfSpace {
                    normal: Vector3::zeros(),
                    offset: 1.0,
                }],
                ..Constraints::default()
            },
            "regions[0].normal",
        ),
        (
            Constraints {
                regions: vec![Region::Ball {
                    center: Vector3::zeros(),
                    radius: f64::NAN,
                }],
                ..Constraints::default()
            },
            "regions[0].radius",
        ),
    ];
    for (c, field) in bad_constraints {
        let e = Transcription::new(good.clone(), c, TranscriptionOptions::default()).unwrap_err();
        assert!(e.to_string().starts_with(field), "{e}");
    }
    for steps in [0, 100_001] {
        let e = Transcription::new(good.clone(), Constraints::default(), with_steps(steps))
            .unwrap_err();
        assert!(e.to_string().starts_with("steps"), "{e}");
    }
    let t = Transcription::new(
        good,
        Constraints::default(),
        TranscriptionOptions::default(),
    )
    .unwrap();
    for bad_t in [0.0, -1.0, f64::NAN] {
        assert!(t.solve_at(bad_t).is_err());
    }
}

/// Along a line from rest the exact least time to arrive at distance d
/// with speed vf is `(2 vp - vf) / rbar`, `vp^2 = rbar d + vf^2 / 2`; the
/// terminal solver reaches it to 1e-12, and its trajectory starts at the
/// data and arrives at the goal with velocity vf.
#[test]
fn the_exact_terminal_velocity_time_along_a_line() {
    use tangent::constrained::{solve_terminal, TerminalStatus};
    let dir = Vector3::new(0.6, 0.0, 0.8);
    for (d, vf, rbar) in [(1.5f64, 0.7f64, 3.0f64), (0.2, 0.5, 1.0), (10.0, 0.01, 0.5)] {
        assert!(vf * vf <= 2.0 * rbar * d); // vp >= vf: up, then down
        let vp = (rbar * d + 0.5 * vf * vf).sqrt();
        let closed = (2.0 * vp - vf) / rbar;
        let w0 = -dir * d;
        let s = solve_terminal(&w0, &Vector3::zeros(), &(dir * vf), rbar).unwrap();
        assert_eq!(s.status, TerminalStatus::Converged);
        assert!(
            ((s.t_final - closed) / closed).abs() < 1e-12,
            "{} vs {closed}",
            s.t_final
        );
        let (a, b) = (s.state(0.0), s.state(s.t_final));
        assert!((a.position - w0).norm() < 1e-12 * d && a.velocity.norm() < 1e-12 * vp);
        assert!(b.position.norm() < 1e-9 * d, "{:?}", b.position);
        assert!((b.velocity - dir * vf).norm() < 1e-9 * vp);
    }
}

/// Random 3-D data to random goal velocities: the trajectory starts at the
/// data, ends at the goal with the goal velocity, uses the full bound while
/// the moving-frame law runs (which `verify` certifies), and no earlier
/// time on a fine grid is feasible (h(T) > T there); the transcription is
/// above it and close.
#[test]
fn exact_terminal_velocity_solutions_verify_and_are_least() {
    use tangent::constrained::solve_terminal;
    use tangent::rng::SplitMix64;
    let mut rng = SplitMix64::new(21);
    let mut u = |lo: f64, hi: f64| rng.uniform(lo, hi);
    for case in 0..200 {
        let w0 = Vector3::new(u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0));
        let z0 = Vector3::new(u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0));
        let zf = Vector3::new(u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0));
        let rbar = u(0.5, 3.0);
        let s = solve_terminal(&w0, &z0, &zf, rbar).unwrap();
        let t = s.t_final;
        let size = w0.norm() + t * (z0.norm() + zf.norm()) + rbar * t * t;
        let (a, b) = (s.state(0.0), s.state(t));
        assert!((a.position - w0).norm() <= 1e-12 * size, "{case}");
        assert!((a.velocity - z0).norm() * t <= 1e-12 * size, "{case}");
        assert!(b.position.norm() <= 1e-9 * size, "{case}: {:?}", b.position);
        assert!((b.velocity - zf).norm() * t <= 1e-9 * size, "{case}");
        assert!(tangent::verify::verify(&s.moving).check().is_ok(), "{case}");
        let h_end = s.moving.t_final();
        assert!(h_end <= t * (1.0 + 1e-14), "{case}: {h_end} > {t}");
        let r = s.state(0.5 * h_end).acceleration.norm();
        assert!((r / rbar - 1.0).abs() < 1e-12, "{case}: {r}");
        // Leastness on a grid: below T, every grid time is infeasible.
        let z = z0 - zf;
        for k in 0..2000 {
            let tk = t * k as f64 / 2000.0;
            let hk = tangent::solve(&(w0 + zf * tk), &z, rbar).unwrap().t_final();
            assert!(hk > tk, "{case}: {tk} feasible before {t}");
        }
        if case < 5 {
            let m = to_origin(w0, z0, zf, rbar);
            let tn = minimum(&m, &Constraints::default(), 200);
            assert!(
                tn >= t * (1.0 - 2e-6) && tn <= t * (1.0 + 1e-3),
                "{case}: {tn} vs {t}"
            );
        }
    }
}

/// A start next to the goal, moving at about the goal velocity: feasible
/// early, then not, then for every later time. The grid scan of h(T) <= T
/// sees the intervals; the solver returns the first one's start.
#[test]
fn a_feasible_set_of_several_intervals_gives_its_first_time() {
    use tangent::constrained::solve_terminal;
    // 0.3 s behind a point moving at zf, 1 mm to the side, about as fast:
    // feasible near T = 0.3; after it h grows like 2 sqrt(T - 0.3), above T
    // until about T = 3.7 (|zf| / rbar = 1 > 0.3), then below for good.
    let zf = Vector3::new(1.0, 0.0, 0.0);
    let w0 = Vector3::new(-0.3, 0.001, 0.0);
    let z0 = Vector3::new(1.001, 0.0, 0.0005);
    let rbar = 1.0;
    let z = z0 - zf;
    let feasible = |t: f64| tangent::solve(&(w0 + zf * t), &z, rbar).unwrap().t_final() <= t;
    let grid: Vec<f64> = (0..=20_000).map(|k| 10.0 * k as f64 / 20_000.0).collect();
    let mut intervals = Vec::new();
    let mut inside = false;
    for &t in &grid {
        if feasible(t) != inside {
            inside = !inside;
            intervals.push(t);
        }
    }
    assert!(
        intervals.len() >= 3,
        "expected feasible, infeasible, feasible: {intervals:?}"
    );
    println!("feasible set changes at {intervals:?}");
    // The README's [0.28, 0.33] U [3.7, inf).
    assert_eq!(intervals.len(), 3, "{intervals:?}");
    for (got, readme) in intervals.iter().zip([0.28, 0.33, 3.7]) {
        assert!((got - readme).abs() < 0.03, "{intervals:?}");
    }
    let s = solve_terminal(&w0, &z0, &zf, rbar).unwrap();
    assert!(
        (s.t_final - intervals[0]).abs() <= 1e-3,
        "{} vs the grid's first feasible time {}",
        s.t_final,
        intervals[0]
    );
    assert!(s.t_final < intervals[1]);
    // `plan` takes the exact solution.
    let m = to_origin(w0, z0, zf, rbar);
    let planned = plan(&m, &Constraints::default(), &with_steps(50)).unwrap();
    assert_eq!(planned.method(), Method::Exact);
    assert_eq!(planned.t_final(), Some(s.t_final));
}

/// Via points: the legs chain (each ends where the next starts, at the
/// passing velocity), every leg verifies, passing is faster than stopping,
/// prescribed velocities are kept, and with the passing times fixed the
/// transcription (a convex problem then, over all velocities) cannot do
/// better: infeasible at 0.999 of the times, feasible at 1.01.
#[test]
fn via_points_chain_exact_legs_and_the_convex_check_agrees() {
    use tangent::constrained::{plan_via, Via, ViaOptions};
    let m = Move {
        start: Vector3::new(0.0, 0.0, 0.0),
        start_velocity: Vector3::zeros(),
        goal: Vector3::new(1.0, 0.0, 0.0),
        goal_velocity: Vector3::zeros(),
        rbar: 2.0,
    };
    let vias = [
        Via {
            position: Vector3::new(0.3, 0.4, 0.0),
            velocity: None,
        },
        Via {
            position: Vector3::new(0.7, 0.4, 0.2),
            velocity: None,
        },
    ];
    let plan = plan_via(&m, &vias, &ViaOptions::default()).unwrap();
    println!(
        "via: T = {:.9} s passing, {:.9} s stopping, velocities {:?}, {} evaluations",
        plan.t_final, plan.t_stopping, plan.velocities, plan.evaluations
    );
    assert!(plan.converged);
    assert!(plan.t_final < 0.9 * plan.t_stopping);
    // The README's figures.
    assert!((plan.t_final - 2.1708).abs() < 1e-4 && (plan.t_stopping - 2.9835).abs() < 1e-4);
    let points = [m.start, vias[0].position, vias[1].position, m.goal];
    let speeds = [
        m.start_velocity,
        plan.velocities[0],
        plan.velocities[1],
        m.goal_velocity,
    ];
    for (k, leg) in plan.legs.iter().enumerate() {
        let (a, b) = (leg.state(0.0), leg.state(leg.t_final));
        assert!((a.position - (points[k] - points[k + 1])).norm() < 1e-12);
        assert!((a.velocity - speeds[k]).norm() < 1e-12);
        assert!(b.position.norm() < 1e-9 && (b.velocity - speeds[k + 1]).norm() < 1e-9);
        assert!(tangent::verify::verify(&leg.moving).check().is_ok());
    }
    // The convex check at the passing times found.
    let steps = 60;
    let check_at = |scale: f64| {
        let durations: Vec<f64> = plan
            .legs
            .iter()
            .flat_map(|l| std::iter::repeat_n(scale * l.t_final / steps as f64, steps))
            .collect();
        let pins = [
            tangent::constrained::Pin {
                knot: steps,
                position: vias[0].position,
                velocity: None,
            },
            tangent::constrained::Pin {
                knot: 2 * steps,
                position: vias[1].position,
                velocity: None,
            },
        ];
        let t =
            Transcription::new(m.clone(), Constraints::default(), with_steps(3 * steps)).unwrap();
        t.solve_steps(&durations, &pins).unwrap().status
    };
    assert_eq!(check_at(0.999), ConicStatus::Infeasible);
    assert!(check_at(1.01).is_solved());
    // A prescribed passing velocity is kept, and costs time.
    let fixed = [
        Via {
            velocity: Some(Vector3::zeros()),
            ..vias[0]
        },
        vias[1],
    ];
    let stopped = plan_via(&m, &fixed, &ViaOptions::default()).unwrap();
    assert_eq!(stopped.velocities[0], Vector3::zeros());
    assert!(stopped.t_final > plan.t_final && stopped.t_final < plan.t_stopping);
    // Bad via points are rejected with the field.
    let bad = [Via {
        position: Vector3::new(f64::NAN, 0.0, 0.0),
        velocity: None,
    }];
    let e = plan_via(&m, &bad, &ViaOptions::default()).unwrap_err();
    assert!(e.to_string().starts_with("vias[0].position"), "{e}");
}
