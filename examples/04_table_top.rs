//! A table-top scene for each bundled arm (UR5e, Panda, iiwa 14): the
//! direct move would hit a post standing between start and goal, so the
//! planner goes around it through a via point. Asserts that every plan is
//! collision-free, within the joint limits, and ends at rest at the goal.
//!
//! `cargo run --release --example 04_table_top`

use tangent::format::plan::PlanFile;
use tangent::planner::{Method, PlanStatus};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for robot in ["ur5e", "panda", "iiwa14"] {
        let file = format!(
            "{}/examples/scenes/{robot}_plan.json",
            env!("CARGO_MANIFEST_DIR")
        );
        let plan = PlanFile::read(std::path::Path::new(&file))?;
        let planner = plan.planner()?;
        let clock = std::time::Instant::now();
        let result = planner.plan(&plan.request)?;
        let ms = clock.elapsed().as_secs_f64() * 1e3;
        assert_eq!(
            result.status,
            PlanStatus::Ok,
            "{robot}: {:?}",
            result.reason
        );
        assert_eq!(
            result.method,
            Method::Via,
            "{robot}: the post blocks the direct move"
        );
        let direct = result
            .direct_collision
            .as_ref()
            .and_then(|c| c.first_contact.as_ref())
            .expect("the direct move collides");
        assert_eq!(direct.with.name(), "post");
        let path = result.path.as_ref().expect("a plan");
        assert!(path.collision.is_clear() && path.limits.ok());
        let end = path.tip.last().expect("samples");
        assert!((end.position - plan.request.goal).norm() < 1e-9 && end.velocity.norm() < 1e-9);
        let clearance = path.collision.clearance.as_ref().expect("a scene");
        assert!(clearance.lower_bound >= plan.request.padding);
        let peak = path.limits.peak.as_ref().map_or(0.0, |p| p.1);
        println!(
            "{robot:7} direct move hits `{}` with {} at t = {:.3} s; detour via {} point(s): T = {:.3} s, \
             clearance >= {:.3} m ({} at {:.3} s), closest limit at {:.1}%, planned in {ms:.0} ms ({} candidates)",
            direct.with.name(),
            direct.link,
            direct.t,
            path.via().len(),
            path.t_final(),
            clearance.lower_bound,
            clearance.with.name(),
            clearance.t,
            100.0 * peak,
            result.search.as_ref().map_or(0, |s| s.candidates),
        );
    }
    Ok(())
}
