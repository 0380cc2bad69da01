//! The end-to-end planner: each status on inputs built to produce it, the
//! detour checked by an independent dense check, determinism, and rejected
//! input.

mod robots_common;

use nalgebra::{Isometry3, Vector3};
use robots_common::{robot, UR5E_Q0};
use tangent::collision::{configuration_clearance, MeshMode, Obstacle, ObstacleShape, Scene, Srdf};
use tangent::format::scene::read_scene;
use tangent::planner::{Method, MoveRequest, PlanStatus, Planner, PlannerError, Rbar};
use tangent::robot::Shape;

fn ur5e_planner(scene: Scene) -> Planner {
    let robot = robot("ur5e");
    let chain = robot.chain("base_link", "tool0").unwrap();
    let srdf = Srdf::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/robots/ur5e/ur5e.srdf"
    ))
    .unwrap();
    Planner::new(robot, chain, Some(&srdf), scene, &Default::default()).unwrap()
}

fn table_scene() -> Scene {
    read_scene(
        std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/scenes/ur5e_table.json"
        )),
        MeshMode::ConvexHull,
    )
    .unwrap()
}

/// The goal of the example scene's move, behind the post.
const GOAL: [f64; 3] = [0.414, -0.268, 0.413];

#[test]
fn an_open_move_is_direct_and_ends_at_the_goal() {
    let planner = ur5e_planner(Scene::empty());
    let start = planner.chain().fk(&UR5E_Q0).unwrap().translation.vector;
    let goal = start + Vector3::new(-0.25, 0.15, -0.1);
    let result = planner
        .plan(&MoveRequest::new(UR5E_Q0.to_vec(), goal))
        .unwrap();
    assert_eq!(
        (result.status, result.method),
        (PlanStatus::Ok, Method::Direct)
    );
    let path = result.path.unwrap();
    let last = path.tip.last().unwrap();
    assert!((last.position - goal).norm() < 1e-9);
    assert!(last.velocity.norm() < 1e-9);
    // The joints put the tip where the plan says, at every sample.
    let q_end = path.trajectory.q_at(path.trajectory.len() - 1);
    assert!((planner.chain().fk(q_end).unwrap().translation.vector - goal).norm() < 1e-9);
    assert!(path.limits.ok() && path.collision.is_clear());
    let binding = result.binding.expect("auto rbar names the binding limit");
    assert!(binding.limit > 0.0);
}

#[test]
fn a_move_through_the_post_is_planned_around_it_and_the_detour_is_clear() {
    let planner = ur5e_planner(table_scene());
    let goal = Vector3::from(GOAL);
    let mut request = MoveRequest::new(UR5E_Q0.to_vec(), goal);
    request.padding = 0.01;
    let result = planner.plan(&request).unwrap();
    assert_eq!(
        (result.status, result.method),
        (PlanStatus::Ok, Method::Via),
        "{:?}",
        result.reason
    );
    let direct = result
        .direct_collision
        .as_ref()
        .unwrap()
        .first_contact
        .as_ref()
        .unwrap();
    assert_eq!(direct.with.name(), "post");
    let path = result.path.as_ref().unwrap();
    assert!(!path.via().is_empty());
    assert!(path.limits.ok() && path.collision.is_clear());
    let search = result.search.as_ref().unwrap();
    assert!(search.stops_at_via && search.found_by.is_some());
    // Independent: exact clearance at 20 instants per output sample of the
    // joined path's Hermite interpolant, never below the padding.
    let traj = &path.trajectory;
    let chain = planner.chain();
    let mut k = chain.kinematics();
    let mut q = vec![0.0; 6];
    let mut least = f64::INFINITY;
    for i in 0..traj.len() - 1 {
        let h = traj.times[i + 1] - traj.times[i];
        for s in 0..20 {
            let s = s as f64 / 20.0;
            for (j, qj) in q.iter_mut().enumerate() {
                let (q0, q1, m0, m1) = (
                    traj.q_at(i)[j],
                    traj.q_at(i + 1)[j],
                    h * traj.qd_at(i)[j],
                    h * traj.qd_at(i + 1)[j],
                );
                *qj = (2.0 * s.powi(3) - 3.0 * s * s + 1.0) * q0
                    + (s.powi(3) - 2.0 * s * s + s) * m0
                    + (-2.0 * s.powi(3) + 3.0 * s * s) * q1
                    + (s.powi(3) - s * s) * m1;
            }
            chain.kinematics_into(&q, &mut k);
            least = least.min(
                configuration_clearance(planner.model(), planner.scene(), &k, true)
                    .unwrap()
                    .0,
            );
        }
    }
    let reported = path.collision.clearance.as_ref().unwrap();
    println!("detour: T = {:.4} s via {:?}, dense clearance {least:.4} m, reported min {:.4} (bound {:.4})", path.t_final(), path.via(), reported.min, reported.lower_bound);
    assert!(least > 0.01, "{least}");
    assert!(least >= reported.lower_bound - 1e-12);
    // The tip is at rest at every via point and ends at the goal.
    for (leg, via) in path.legs.iter().zip(path.via()) {
        assert!((leg.goal - via).norm() == 0.0);
        assert!(leg.plan.state(leg.plan.t_final()).velocity.norm() < 1e-9);
    }
    assert!((path.tip.last().unwrap().position - goal).norm() < 1e-9);
}

#[test]
fn the_search_is_deterministic_for_a_seed() {
    let planner = ur5e_planner(table_scene());
    let mut request = MoveRequest::new(UR5E_Q0.to_vec(), Vector3::from(GOAL));
    request.search.max_candidates = 60;
    request.search.budget_ms = 60_000.0;
    let a = planner.plan(&request).unwrap();
    let b = planner.plan(&request).unwrap();
    let (pa, pb) = (a.path.unwrap(), b.path.unwrap());
    assert_eq!(pa.via(), pb.via());
    assert_eq!(pa.t_final(), pb.t_final());
    assert_eq!(a.search.unwrap().candidates, 60);
}

#[test]
fn without_a_search_the_direct_collision_is_the_answer() {
    let planner = ur5e_planner(table_scene());
    let mut request = MoveRequest::new(UR5E_Q0.to_vec(), Vector3::from(GOAL));
    request.search.enabled = false;
    let result = planner.plan(&request).unwrap();
    assert_eq!(result.status, PlanStatus::Collision);
    let contact = result.collision.unwrap().first_contact.unwrap();
    assert_eq!(contact.with.name(), "post");
    assert!(contact.depth > 0.0);
    assert!(result.reason.unwrap().contains("post"));
}

#[test]
fn a_goal_out_of_reach_is_unreachable_and_a_huge_fixed_rbar_breaks_the_law_s_limits() {
    let planner = ur5e_planner(Scene::empty());
    let mut far = MoveRequest::new(UR5E_Q0.to_vec(), Vector3::new(2.0, 0.0, 0.4));
    far.search.max_candidates = 5;
    let result = planner.plan(&far).unwrap();
    assert_eq!(
        result.status,
        PlanStatus::Unreachable,
        "{:?}",
        result.reason
    );
    let start = planner.chain().fk(&UR5E_Q0).unwrap().translation.vector;
    let mut fast = MoveRequest::new(UR5E_Q0.to_vec(), start + Vector3::new(-0.25, 0.15, -0.1));
    fast.rbar = Rbar::Fixed(500.0);
    fast.timing = tangent::timing::TimingMode::Law;
    let result = planner.plan(&fast).unwrap();
    assert_eq!(result.status, PlanStatus::Limits);
    assert!(result.limits.unwrap().first_violation.is_some());
    // Re-timed along the same path, the move holds the limits.
    fast.timing = tangent::timing::TimingMode::Optimal;
    let result = planner.plan(&fast).unwrap();
    assert_eq!(result.status, PlanStatus::Ok, "{:?}", result.reason);
    let path = result.path.unwrap();
    assert!(path.limits.ok() && path.legs[0].retimed.is_some());
}

#[test]
fn a_start_inside_an_obstacle_is_a_contact_at_time_zero() {
    let start = ur5e_planner(Scene::empty())
        .chain()
        .fk(&UR5E_Q0)
        .unwrap()
        .translation
        .vector;
    let block = Obstacle {
        name: "block".into(),
        shape: ObstacleShape::Solid(Shape::Sphere { radius: 0.05 }),
        pose: Isometry3::translation(start.x, start.y, start.z + 0.02),
    };
    let planner = ur5e_planner(Scene::new(vec![block], MeshMode::ConvexHull).unwrap());
    let mut request = MoveRequest::new(UR5E_Q0.to_vec(), start + Vector3::new(0.0, 0.2, 0.0));
    request.search.max_candidates = 10;
    let result = planner.plan(&request).unwrap();
    assert_eq!(result.status, PlanStatus::Collision);
    assert_eq!(
        result.direct_collision.unwrap().first_contact.unwrap().t,
        0.0
    );
}

#[test]
fn bad_requests_are_rejected_with_the_field() {
    let planner = ur5e_planner(Scene::empty());
    let base = MoveRequest::new(UR5E_Q0.to_vec(), Vector3::new(0.3, 0.3, 0.3));
    let cases: Vec<(MoveRequest, &str)> = vec![
        (
            MoveRequest {
                goal: Vector3::new(f64::NAN, 0.0, 0.0),
                ..base.clone()
            },
            "goal",
        ),
        (
            MoveRequest {
                q0: vec![0.0; 5],
                ..base.clone()
            },
            "q0",
        ),
        (
            MoveRequest {
                q0: vec![0.0, 0.0, f64::INFINITY, 0.0, 0.0, 0.0],
                ..base.clone()
            },
            "q0",
        ),
        (
            MoveRequest {
                padding: -0.1,
                ..base.clone()
            },
            "padding",
        ),
        (
            MoveRequest {
                rate_hz: 0.0,
                ..base.clone()
            },
            "rate_hz",
        ),
        (
            MoveRequest {
                rbar: Rbar::Fixed(-1.0),
                ..base.clone()
            },
            "rbar",
        ),
        (
            MoveRequest {
                v0: Vector3::new(0.0, f64::NAN, 0.0),
                ..base.clone()
            },
            "v0",
        ),
    ];
    for (request, field) in cases {
        let e: PlannerError = planner.plan(&request).unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
}

#[test]
fn a_moving_start_and_a_goal_orientation_are_honoured() {
    let planner = ur5e_planner(Scene::empty());
    let chain = planner.chain();
    let pose0 = chain.fk(&UR5E_Q0).unwrap();
    let start = pose0.translation.vector;
    let goal = start + Vector3::new(-0.2, 0.1, -0.05);
    // Moving at 0.2 m/s across the move: rbar from the limits by bisection.
    let mut moving = MoveRequest::new(UR5E_Q0.to_vec(), goal);
    moving.v0 = Vector3::new(0.0, 0.0, 0.2);
    let result = planner.plan(&moving).unwrap();
    assert_eq!(result.status, PlanStatus::Ok, "{:?}", result.reason);
    let path = result.path.unwrap();
    assert!((path.tip[0].velocity - moving.v0).norm() < 1e-12);
    assert!((path.tip.last().unwrap().position - goal).norm() < 1e-9);
    // J q' at the first sample is the start velocity: the joints move too.
    let mut k = chain.kinematics();
    chain.kinematics_into(path.trajectory.q_at(0), &mut k);
    let twist = k.twist(path.trajectory.qd_at(0));
    assert!((twist.fixed_rows::<3>(0) - moving.v0).norm() < 1e-9);
    // Turned by 0.3 rad about z on the way: the last sample has the goal
    // orientation, from FK of the joints.
    let turn = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3) * pose0.rotation;
    let mut turning = MoveRequest::new(UR5E_Q0.to_vec(), goal);
    turning.orientation = tangent::robot::Orientation::Slerp(turn);
    let result = planner.plan(&turning).unwrap();
    assert_eq!(result.status, PlanStatus::Ok, "{:?}", result.reason);
    let path = result.path.unwrap();
    let end = chain
        .fk(path.trajectory.q_at(path.trajectory.len() - 1))
        .unwrap();
    assert!(
        end.rotation.angle_to(&turn) < 1e-8,
        "{}",
        end.rotation.angle_to(&turn)
    );
    assert!((end.translation.vector - goal).norm() < 1e-9);
}

/// A short move of a chain without acceleration limits: the automatic bound
/// is set by velocity limits alone and is huge; `Rbar::AtMost` caps it, and
/// joint acceleration limits (`Chain::set_acceleration_limits`) bind it with
/// the acceleration limit as the cause, every sample within it.
#[test]
fn joint_acceleration_limits_and_a_cap_bind_the_automatic_bound() {
    let robot = robot("ur5e");
    let mut chain = robot.chain("base_link", "tool0").unwrap();
    assert!(!chain.has_acceleration_limits());
    let start = chain.fk(&UR5E_Q0).unwrap().translation.vector;
    let goal = start + Vector3::new(0.0004, 0.0, 0.0);
    let plan = |chain: &tangent::robot::Chain, rbar: Rbar| {
        let planner = Planner::new(
            robot.clone(),
            chain.clone(),
            None,
            Scene::empty(),
            &Default::default(),
        )
        .unwrap();
        let mut request = MoveRequest::new(UR5E_Q0.to_vec(), goal);
        request.rbar = rbar;
        let result = planner.plan(&request).unwrap();
        assert_eq!(result.status, PlanStatus::Ok);
        result
    };
    let velocity_only = plan(&chain, Rbar::Auto);
    let leg = &velocity_only.path.as_ref().unwrap().legs[0];
    assert!(leg.rbar > 100.0, "rbar {}", leg.rbar);
    let capped = plan(&chain, Rbar::AtMost(3.0));
    assert_eq!(capped.path.as_ref().unwrap().legs[0].rbar, 3.0);
    // Joint acceleration limits: the bound falls, an acceleration limit binds.
    chain.set_acceleration_limits(&[2.0]).unwrap();
    assert!(chain.has_acceleration_limits());
    let limited = plan(&chain, Rbar::Auto);
    let path = limited.path.as_ref().unwrap();
    assert!(path.legs[0].rbar < leg.rbar);
    let binding = limited.binding.as_ref().expect("a limit binds");
    assert_eq!(binding.kind.name(), "acceleration");
    assert_eq!(binding.limit, 2.0);
    let traj = &path.trajectory;
    let peak = (0..traj.len())
        .flat_map(|i| traj.qdd_at(i).to_vec())
        .fold(0.0f64, |m, a| m.max(a.abs()));
    assert!(peak <= 2.0 && peak > 2.0 * 0.99, "peak {peak}");
    // Wrong counts and bad values are rejected with the field's name.
    for bad in [&[1.0, 2.0][..], &[0.0], &[f64::NAN], &[-1.0; 6], &[]] {
        let e = chain.set_acceleration_limits(bad).unwrap_err();
        assert!(e.to_string().contains("joint_accel"), "{e}");
    }
    let planner = Planner::new(robot, chain, None, Scene::empty(), &Default::default()).unwrap();
    let mut request = MoveRequest::new(UR5E_Q0.to_vec(), goal);
    for cap in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        request.rbar = Rbar::AtMost(cap);
        assert!(planner.plan(&request).is_err(), "{cap}");
    }
}

/// Re-timing keeps the path, so the collision result is the same: the
/// direct move through the post touches it with the same link at the same
/// point of the path under either timing, and a detour found by the search
/// stays clear with the same clearance when its legs are re-timed.
#[test]
fn re_timing_leaves_the_collision_result_unchanged() {
    use tangent::timing::TimingMode;
    let robot = robot("ur5e");
    let mut chain = robot.chain("base_link", "tool0").unwrap();
    chain.set_acceleration_limits(&[40.0]).unwrap();
    let srdf = Srdf::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/robots/ur5e/ur5e.srdf"
    ))
    .unwrap();
    let planner = Planner::new(
        robot,
        chain,
        Some(&srdf),
        table_scene(),
        &Default::default(),
    )
    .unwrap();
    let mut request = MoveRequest::new(UR5E_Q0.to_vec(), Vector3::from(GOAL));
    request.padding = 0.01;
    request.search.enabled = false;
    let run = |request: &MoveRequest, timing| {
        let mut r = request.clone();
        r.timing = timing;
        planner.plan(&r).unwrap()
    };
    let (law, optimal) = (
        run(&request, TimingMode::Law),
        run(&request, TimingMode::Optimal),
    );
    assert_eq!(law.status, PlanStatus::Collision);
    assert_eq!(optimal.status, PlanStatus::Collision);
    let (pl, po) = (law.path.unwrap(), optimal.path.unwrap());
    assert!(
        po.t_final() < 0.9 * pl.t_final(),
        "{} vs {}",
        po.t_final(),
        pl.t_final()
    );
    assert!(po.legs[0].retimed.is_some() && pl.legs[0].retimed.is_none());
    let (cl, co) = (
        pl.collision.first_contact.clone().unwrap(),
        po.collision.first_contact.clone().unwrap(),
    );
    assert_eq!((&cl.link, cl.with.name()), (&co.link, co.with.name()));
    // The same point of the path: s of each contact, within a sample's
    // travel along s.
    let s_law = cl.t / pl.t_final();
    let r = po.legs[0].retimed.as_ref().unwrap();
    let mut at = tangent::timing::TimedSample::new(6);
    r.at(co.t, &mut at);
    let ds = at.tip.sd.max(1.0 / pl.t_final()) / request.rate_hz;
    assert!(
        (at.tip.s - s_law).abs() <= 2.0 * ds,
        "s {} vs {s_law}",
        at.tip.s
    );
    // And the tip is at the same place there.
    assert!((at.tip.position - pl.legs[0].tip_at(cl.t)[0]).norm() < 0.02);
    // The detour: the search runs on the law's timing either way, so the
    // same via points; re-timed, the path is as clear, and the certified
    // clearance intervals [lower_bound, min] of the two overlap.
    request.search.enabled = true;
    let (law, optimal) = (
        run(&request, TimingMode::Law),
        run(&request, TimingMode::Optimal),
    );
    assert_eq!(
        (law.status, optimal.status),
        (PlanStatus::Ok, PlanStatus::Ok)
    );
    let (pl, po) = (law.path.unwrap(), optimal.path.unwrap());
    assert_eq!(pl.via(), po.via());
    assert!(po.legs.iter().all(|l| l.retimed.is_some()));
    assert!(po.t_final() < 0.8 * pl.t_final());
    let (a, b) = (
        pl.collision.clearance.unwrap(),
        po.collision.clearance.unwrap(),
    );
    assert_eq!((&a.link, a.with.name()), (&b.link, b.with.name()));
    assert!(
        a.lower_bound.max(b.lower_bound) <= a.min.min(b.min),
        "{a:?} {b:?}"
    );
}
