//! Criterion benchmarks of the robot side: FK, Jacobian, IK per call, and a
//! 5 s UR5e move sampled at 1 kHz turned into joints with the limit check.

#[path = "../robots_common/mod.rs"]
mod robots_common;
use robots_common::chain;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;
use tangent::robot::ik::{self, IkOptions, Target};
use tangent::robot::motion::{follow, Orientation};

fn bench_robot(c: &mut Criterion) {
    let ur = chain("ur5e", "base_link", "tool0");
    let panda = chain("panda", "panda_link0", "panda_hand_tcp");
    let q_ur = [0.3, -1.6, 1.8, -1.8, -1.57, 0.0];
    let q_panda = [0.0, -0.5, 0.0, -2.2, 0.0, 1.8, 0.8];
    for (name, ch, q) in [("ur5e", &ur, &q_ur[..]), ("panda", &panda, &q_panda[..])] {
        let mut k = ch.kinematics();
        c.bench_function(&format!("fk/{name}"), |b| {
            b.iter(|| {
                ch.kinematics_into(black_box(q), &mut k);
                black_box(k.position())
            })
        });
        let mut j = nalgebra::Matrix6xX::zeros(ch.dof());
        c.bench_function(&format!("fk_and_jacobian/{name}"), |b| {
            b.iter(|| {
                ch.kinematics_into(black_box(q), &mut k);
                k.jacobian_into(&mut j);
                black_box(j[(0, 0)])
            })
        });
        // IK from the middle of the joint ranges to a pose 10 cm and 0.2
        // rad away from q's, and from a seed near the answer (tracking).
        let pose = ch.fk(q).unwrap();
        let target = Target::Pose(pose);
        c.bench_function(&format!("ik_cold/{name}"), |b| {
            b.iter(|| ik::solve(ch, black_box(&target), None, &IkOptions::default()).unwrap())
        });
        let seed: Vec<f64> = q.iter().map(|v| v + 0.05).collect();
        c.bench_function(&format!("ik_warm/{name}"), |b| {
            b.iter(|| {
                ik::solve(ch, black_box(&target), Some(&seed), &IkOptions::default()).unwrap()
            })
        });
    }
    let arm = tangent::robot::ur::UrArm::from_chain(&ur, tangent::robot::ur::UrDh::UR5E).unwrap();
    let target = ur.fk(&q_ur).unwrap();
    c.bench_function("ik_closed_form_all_solutions/ur5e", |b| {
        b.iter(|| arm.solve(black_box(&target)))
    });
    // A rest-to-rest move of 0.3 m that takes 5 s: T = 2 sqrt(d / rbar).
    let p0 = ur.fk(&q_ur).unwrap().translation.vector;
    let offset = Vector3::new(-0.2, 0.2, -0.1) * (0.3 / 0.3f64.sqrt() / 0.3f64.sqrt());
    let goal = p0 + offset;
    let rbar = 4.0 * offset.norm() / 25.0;
    let plan = tangent::solve(&(p0 - goal), &Vector3::zeros(), rbar).unwrap();
    assert!((plan.t_final() - 5.0).abs() < 1e-9);
    let mut group = c.benchmark_group("move_5s_1khz");
    group.sample_size(30);
    group.bench_function("ur5e", |b| {
        b.iter(|| {
            let traj = follow(&ur, &plan, &goal, &q_ur, Orientation::Hold, 1000.0).unwrap();
            let report = traj.check_limits(&ur);
            black_box((traj.len(), report.ok()))
        })
    });
    group.finish();
}

criterion_group!(benches, bench_robot);
criterion_main!(benches);
