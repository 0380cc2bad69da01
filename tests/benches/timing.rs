//! Criterion benchmarks of the re-timing (`tangent::timing`): the 5 s UR5e
//! move re-timed on a 1000-stage grid (path, reachability passes, samples
//! at 1 kHz) against following the law alone at 1 kHz, each part on its
//! own, the README move with a joint velocity and acceleration binding,
//! and one stage's largest `x` in closed form and by Clarabel.

#[path = "../robots_common/mod.rs"]
mod robots_common;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use robots_common::{chain, ur5e_five_second_move, UR5E_Q0};
use std::hint::black_box;
use tangent::robot::motion::{follow, Orientation};
use tangent::timing::stage::{Constraint, Stage};
use tangent::timing::{retime, retime_path, JointPath, RetimeOptions, TimingLimits};

fn bench_timing(c: &mut Criterion) {
    let (chain5, plan, goal, law) = ur5e_five_second_move();
    let limits = TimingLimits::from_chain(&chain5, plan.law.rbar);
    let fixed = RetimeOptions {
        stages: Some(1000),
        ..RetimeOptions::default()
    };
    let r = retime(
        &chain5,
        &plan,
        &goal,
        &UR5E_Q0,
        Orientation::Hold,
        &limits,
        &fixed,
    )
    .unwrap();
    eprintln!(
        "5 s move: law T {} s, re-timed T {} s on {} stages (estimate {:e} s)",
        plan.t_final(),
        r.t_final,
        r.stages(),
        r.error_estimate
    );
    c.bench_function("timing/law_follow_5s_1khz", |b| {
        b.iter(|| {
            follow(
                &chain5,
                black_box(&plan),
                &goal,
                &UR5E_Q0,
                Orientation::Hold,
                1000.0,
            )
            .unwrap()
        })
    });
    c.bench_function("timing/retime_5s_1000_stages_sampled_1khz", |b| {
        b.iter(|| {
            let r = retime(
                &chain5,
                black_box(&plan),
                &goal,
                &UR5E_Q0,
                Orientation::Hold,
                &limits,
                &fixed,
            )
            .unwrap();
            r.sample(1000.0).unwrap()
        })
    });
    c.bench_function("timing/path_5s_1000_stages", |b| {
        b.iter(|| {
            JointPath::from_plan(
                &chain5,
                black_box(&plan),
                &goal,
                &UR5E_Q0,
                Orientation::Hold,
                1000,
            )
            .unwrap()
        })
    });
    let path =
        JointPath::from_plan(&chain5, &plan, &goal, &UR5E_Q0, Orientation::Hold, 1000).unwrap();
    c.bench_function("timing/passes_1000_stages", |b| {
        b.iter(|| retime_path(black_box(path.clone()), &limits, &fixed).unwrap())
    });
    c.bench_function("timing/sample_5s_1khz", |b| {
        b.iter(|| black_box(&r).sample(1000.0).unwrap())
    });
    // One servo-rate sample, allocation-free: the law's tip state, the
    // re-timed motion (tip and joints), and the law's joint trajectory
    // between its samples (quintic Hermite).
    let mut k = 0u64;
    let mut next_t = move |tf: f64| {
        k = k.wrapping_add(7919);
        tf * ((k % 10_000) as f64 / 10_000.0)
    };
    c.bench_function("timing/tip_sample_law", |b| {
        b.iter(|| plan.state(next_t(5.0)).position.x)
    });
    let mut sample = tangent::timing::TimedSample::new(6);
    c.bench_function("timing/joint_sample_retimed", |b| {
        b.iter(|| {
            r.at(next_t(r.t_final), &mut sample);
            sample.q[0]
        })
    });
    let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    c.bench_function("timing/joint_sample_law_trajectory", |b| {
        b.iter(|| law.at(next_t(5.0), &mut q, &mut qd, &mut qdd))
    });

    // The README move: joint 0's velocity and acceleration bind.
    let mut ur5e = chain("ur5e", "base_link", "tool0");
    ur5e.set_acceleration_limits(&[40.0]).unwrap();
    let goal = Vector3::new(0.3, 0.4, 0.4);
    let start = ur5e.fk(&UR5E_Q0).unwrap().translation.vector;
    let plan = tangent::solve(&(start - goal), &Vector3::zeros(), 13.094612587605297).unwrap();
    let limits = TimingLimits::from_chain(&ur5e, f64::INFINITY);
    let auto = RetimeOptions::default();
    let r = retime(
        &ur5e,
        &plan,
        &goal,
        &UR5E_Q0,
        Orientation::Hold,
        &limits,
        &auto,
    )
    .unwrap();
    eprintln!(
        "README move: law T {} s, re-timed T {} s on {} stages",
        plan.t_final(),
        r.t_final,
        r.stages()
    );
    c.bench_function("timing/readme_move_auto_grid_sampled_1khz", |b| {
        b.iter(|| {
            let r = retime(
                &ur5e,
                black_box(&plan),
                &goal,
                &UR5E_Q0,
                Orientation::Hold,
                &limits,
                &auto,
            )
            .unwrap();
            r.sample(1000.0).unwrap()
        })
    });

    // One stage of a curved path: joint rows and two cones.
    let mut st = Stage::default();
    for j in 0..6 {
        let k = j as f64;
        st.strip(
            0.3 + 0.1 * k,
            -0.2 + 0.05 * k,
            40.0,
            Constraint::JointAcceleration(j),
        );
        st.strip(
            0.31 + 0.1 * k,
            -0.19 + 0.05 * k,
            40.0,
            Constraint::JointAcceleration(j),
        );
        st.row(0.0, 0.1 + 0.01 * k, 9.87, Constraint::JointVelocity(j));
    }
    st.cone(
        Vector3::new(0.2, 0.1, 0.0),
        Vector3::new(-0.1, 0.3, 0.05),
        10.0,
        Constraint::TipAcceleration,
    );
    st.cone(
        Vector3::new(0.21, 0.1, 0.0),
        Vector3::new(-0.1, 0.31, 0.05),
        10.0,
        Constraint::TipAcceleration,
    );
    st.row(0.002, 1.0, 30.0, Constraint::Ahead);
    st.row(-0.002, -1.0, 0.0, Constraint::Free);
    st.row(0.0, -1.0, 0.0, Constraint::Free);
    c.bench_function("timing/stage_closed_form_cones", |b| {
        b.iter(|| black_box(&st).max_x())
    });
    c.bench_function("timing/stage_clarabel_cones", |b| {
        b.iter(|| black_box(&st).max_x_conic())
    });
    let mut lin = st.clone();
    lin.cones.clear();
    c.bench_function("timing/stage_closed_form_linear", |b| {
        b.iter(|| black_box(&lin).max_x())
    });
}

criterion_group!(benches, bench_timing);
criterion_main!(benches);
