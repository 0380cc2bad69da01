//! Self-collision on hand-made arms, SRDF files, scene files that must be
//! rejected (each error names the entry and the field), and meshes.

mod robots_common;

use nalgebra::{Isometry3, Vector3};
use std::path::Path;
use tangent::collision::srdf::{generate, SrdfOptions};
use tangent::collision::{
    check_path, configuration_clearance, CollisionModel, MeshMode, ModelOptions, Other,
    PathCheckOptions, Scene, Srdf,
};
use tangent::format::scene::read_scene;
use tangent::robot::motion::JointTrajectory;
use tangent::robot::{Chain, Robot};

/// Three unit links in a plane, revolute about z at each end: box links
/// 1 m long, 0.1 m wide, 0.1 m thick, centred on their segment.
fn folding_arm() -> Robot {
    let link = |name: &str| {
        format!(
            r#"<link name="{name}"><collision><origin xyz="0.5 0 0"/><geometry><box size="1.0 0.1 0.1"/></geometry></collision></link>"#
        )
    };
    let joint = |name: &str, parent: &str, child: &str, x: f64| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
               <origin xyz="{x} 0 0"/><axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" velocity="10" effort="1"/></joint>"#
        )
    };
    let text = format!(
        r#"<robot name="fold"><link name="base"/>{}{}{}<link name="tip"/>{}{}{}
           <joint name="tipj" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="1 0 0"/></joint></robot>"#,
        link("l1"),
        link("l2"),
        link("l3"),
        joint("j1", "base", "l1", 0.0),
        joint("j2", "l1", "l2", 1.0),
        joint("j3", "l2", "l3", 1.0),
    );
    Robot::from_urdf_str(&text, Path::new("."), &Default::default()).unwrap()
}

fn self_clearance(
    model: &CollisionModel,
    chain: &Chain,
    q: &[f64],
) -> Option<(f64, String, Other)> {
    let mut k = chain.kinematics();
    chain.kinematics_into(q, &mut k);
    configuration_clearance(model, &Scene::empty(), &k, true)
}

#[test]
fn only_pairs_two_joints_apart_are_checked_and_folding_is_a_contact() {
    let robot = folding_arm();
    let chain = robot.chain("base", "tip").unwrap();
    let model = CollisionModel::new(&robot, &chain, &ModelOptions::default()).unwrap();
    // l1-l2 and l2-l3 overlap at their joints in every configuration: adjacent, never checked.
    let names: Vec<(String, String)> = model
        .pairs()
        .iter()
        .map(|&(a, b)| {
            (
                model.bodies()[a].link.clone(),
                model.bodies()[b].link.clone(),
            )
        })
        .collect();
    assert_eq!(names, vec![("l1".to_string(), "l3".to_string())]);
    // Straight: l3 is 1 m from l1's end: clearance 2 - 1 = 1 m minus nothing.
    let (d, link, with) = self_clearance(&model, &chain, &[0.0, 0.0, 0.0]).unwrap();
    assert!((d - 1.0).abs() < 1e-12, "{d}");
    assert_eq!((link.as_str(), with), ("l3", Other::Link("l1".into())));
    // Folded back by 180 degrees twice (limits 3.1 rad): l3 lies on l1.
    let (d, _, _) = self_clearance(&model, &chain, &[0.0, 3.0, 3.0]).unwrap();
    assert_eq!(d, 0.0);
    // Folding at j2 only by 90 degrees, then j3 by 90: l3 points back along
    // -x at y = 1: the gap to l1 (top face at y = 0.05) is 1 - 0.05 - 0.05.
    let (d, _, _) = self_clearance(
        &model,
        &chain,
        &[
            0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
        ],
    )
    .unwrap();
    assert!((d - 0.9).abs() < 1e-9, "{d}");
}

/// A trajectory from `a` to `b` (linear in q, then cubic Hermite with the
/// rates of that line), `n` samples.
fn straight(chain: &Chain, a: &[f64], b: &[f64], duration: f64, n: usize) -> JointTrajectory {
    let dof = chain.dof();
    let mut t = JointTrajectory {
        joint_names: chain.joints().iter().map(|j| j.name.clone()).collect(),
        times: Vec::new(),
        q: Vec::new(),
        qd: Vec::new(),
        qdd: vec![0.0; n * dof],
        max_position_error: 0.0,
        max_orientation_error: 0.0,
        newton_steps: 0,
    };
    for i in 0..n {
        let s = i as f64 / (n - 1) as f64;
        t.times.push(s * duration);
        for j in 0..dof {
            t.q.push(a[j] + s * (b[j] - a[j]));
            t.qd.push((b[j] - a[j]) / duration);
        }
    }
    t
}

#[test]
fn a_path_that_folds_the_arm_reports_the_self_contact_and_an_srdf_can_disable_it() {
    let robot = folding_arm();
    let chain = robot.chain("base", "tip").unwrap();
    let mut model = CollisionModel::new(&robot, &chain, &ModelOptions::default()).unwrap();
    let traj = straight(&chain, &[0.0, 0.0, 0.0], &[0.0, 3.0, 3.0], 1.0, 3);
    let check = |model: &CollisionModel| {
        check_path(
            model,
            &Scene::empty(),
            &chain,
            &traj,
            &PathCheckOptions::default(),
        )
        .unwrap()
    };
    let report = check(&model);
    let c = report.first_contact.expect("the arm folds onto itself");
    assert_eq!(
        (c.link.as_str(), c.with.clone()),
        ("l3", Other::Link("l1".into()))
    );
    // The exact first touch on the straight joint path q2 = q3 = 3 s: l3's
    // end comes down onto l1. Dense bisection on the exact geometry.
    let touch = |s: f64| {
        self_clearance(&model, &chain, &[0.0, 3.0 * s, 3.0 * s])
            .unwrap()
            .0
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if touch(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    println!("fold: contact at {} s, exact {lo} s", c.t);
    assert!(c.t <= lo + 1e-12 && lo - c.t < 1e-5, "{} vs {lo}", c.t);
    let srdf = Srdf::parse(
        r#"<robot name="fold"><disable_collisions link1="l3" link2="l1" reason="Test"/></robot>"#,
        Path::new("<test>"),
    )
    .unwrap();
    model.disable_pairs(&srdf.pairs()).unwrap();
    assert!(model.pairs().is_empty());
    let report = check(&model);
    assert!(report.is_clear());
}

#[test]
fn generated_srdfs_follow_moveits_rules_and_read_back() {
    let robot = folding_arm();
    let chain = robot.chain("base", "tip").unwrap();
    let model = CollisionModel::new(&robot, &chain, &ModelOptions::default()).unwrap();
    let options = SrdfOptions {
        samples: 2000,
        ..SrdfOptions::default()
    };
    let srdf = generate("fold", &chain, &model, &options).unwrap();
    let reasons: Vec<(&str, &str, &str)> = srdf
        .disabled
        .iter()
        .map(|p| (p.link1.as_str(), p.link2.as_str(), p.reason.as_str()))
        .collect();
    // l1-l3 collides in some configurations but not most: kept.
    assert_eq!(
        reasons,
        vec![("l1", "l2", "Adjacent"), ("l2", "l3", "Adjacent")]
    );
    let text = srdf.to_xml(&options.describe());
    assert!(text.contains("N = 2000"));
    assert_eq!(Srdf::parse(&text, Path::new("<generated>")).unwrap(), srdf);
    // Every bundled SRDF reads back and names only links of its robot.
    for name in ["ur5e", "panda", "iiwa14", "planar3r"] {
        let robot = robots_common::robot(name);
        let srdf = Srdf::from_file(format!(
            "{}/robots/{name}/{name}.srdf",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        assert!(!srdf.disabled.is_empty());
        for p in &srdf.disabled {
            assert!(
                robot.link(&p.link1).is_some() && robot.link(&p.link2).is_some(),
                "{name}: {p:?}"
            );
        }
    }
}

#[test]
fn bad_srdfs_are_errors_that_say_why() {
    let bad = |text: &str, expect: &str| {
        let e = Srdf::parse(text, Path::new("x.srdf"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(expect) && e.contains("x.srdf"), "{e}");
    };
    bad("<robot", "x.srdf");
    bad("<model/>", "not <robot>");
    bad(
        r#"<robot>
<disable_collisions link1="a"/></robot>"#,
        "line 2 has no `link2`",
    );
    let robot = folding_arm();
    let chain = robot.chain("base", "tip").unwrap();
    let mut model = CollisionModel::new(&robot, &chain, &ModelOptions::default()).unwrap();
    let e = model
        .disable_pairs(&[("l1".into(), "nope".into())])
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown link `nope`"), "{e}");
    assert!(Srdf::from_file("/nonexistent.srdf")
        .unwrap_err()
        .to_string()
        .contains("/nonexistent.srdf"));
}

/// A scratch folder for the files a test writes, removed when the test
/// ends (also when it fails).
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("tangent-collision-{name}-"))
        .tempdir()
        .unwrap()
}

#[test]
fn bad_scenes_are_errors_naming_the_entry_and_the_field() {
    let tmp = scratch("scenes");
    let dir = tmp.path();
    let cases: &[(&str, &[&str])] = &[
        (
            r#"{"obstacles": [{"name": "a", "shape": "cone", "radius": 1}]}"#,
            &["obstacles[0] (`a`).shape", "unknown shape `cone`"],
        ),
        (
            r#"{"obstacles": [{"name": "b", "shape": "sphere"}]}"#,
            &["obstacles[0] (`b`).radius", "missing"],
        ),
        (
            r#"{"obstacles": [{"shape": "sphere", "radius": 0.1}, {"name": "c", "shape": "box", "size": [1, -2, 1]}]}"#,
            &["obstacles[1] (`c`).size", "positive"],
        ),
        (
            r#"{"obstacles": [{"name": "d", "shape": "sphere", "radius": 0.1, "orientation": [0, 0, 0, 2]}]}"#,
            &["(`d`).orientation", "unit quaternion"],
        ),
        (
            r#"{"obstacles": [{"name": "e", "shape": "sphere", "radius": 0.1, "orientation": [0, 0, 0, 0]}]}"#,
            &["(`e`).orientation", "norm 0"],
        ),
        (
            r#"{"obstacles": [{"name": "f", "shape": "mesh", "path": "missing.stl"}]}"#,
            &["(`f`).path", "missing.stl"],
        ),
        (
            r#"{"obstacles": [{"name": "g", "shape": "sphere", "radius": 0.1}, {"name": "g", "shape": "sphere", "radius": 0.2}]}"#,
            &["obstacles[1] (`g`).name", "duplicate"],
        ),
        (
            r#"{"obstacles": [{"name": "h", "shape": "cylinder", "radius": 0.1, "lenght": 0.2}]}"#,
            &["(`h`).lenght", "not a field"],
        ),
        (
            r#"{"obstacles": [{"name": "i", "shape": "halfspace", "normal": [0, 0, 0], "offset": 0}]}"#,
            &["(`i`).normal", "nonzero"],
        ),
        (
            r#"{"obstacles": [{"name": "j", "shape": "sphere", "radius": 0.1, "position": [0, "x", 0]}]}"#,
            &["(`j`).position", "element 1"],
        ),
        (
            r#"{"obstacles": [{"name": "k", "shape": "halfspace", "normal": [0, 0, 1], "offset": 0, "position": [1, 2, 3]}]}"#,
            &["(`k`).position", "not a field of a halfspace"],
        ),
        (
            r#"{"obstacles": {"name": "l"}}"#,
            &["obstacles", "expected an array"],
        ),
        (r#"{"obstacle": []}"#, &["obstacle", "unknown field"]),
        (
            r#"{"obstacles": [{"name": "m", "shape": "sphere", "radius": 1e999}]}"#,
            &["invalid JSON"],
        ),
        (
            r#"{"obstacles": [{"name": "n", "shape": "sphere", "radius": 0}]}"#,
            &["(`n`).radius", "positive"],
        ),
    ];
    for (i, (text, expect)) in cases.iter().enumerate() {
        let path = dir.join(format!("scene{i}.json"));
        std::fs::write(&path, text).unwrap();
        let e = read_scene(&path, MeshMode::ConvexHull)
            .unwrap_err()
            .to_string();
        for x in *expect {
            assert!(e.contains(x), "case {i}: `{e}` lacks `{x}`");
        }
        assert!(!e.contains('\n'), "case {i}: one line: {e}");
    }
    // A mesh that exists but is not one: the mesh loader's error, with the entry.
    std::fs::write(dir.join("junk.stl"), b"not a mesh at all").unwrap();
    let path = dir.join("junk.json");
    std::fs::write(
        &path,
        r#"{"obstacles": [{"name": "junk", "shape": "mesh", "path": "junk.stl"}]}"#,
    )
    .unwrap();
    let e = read_scene(&path, MeshMode::ConvexHull)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("obstacle 0 (`junk`)") && e.contains("junk.stl"),
        "{e}"
    );
}

/// Reads a binary STL's vertices by hand (80-byte header, a count, 50 bytes
/// a triangle).
fn stl_vertices(path: &Path) -> Vec<Vector3<f64>> {
    let bytes = std::fs::read(path).unwrap();
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    let mut out = Vec::with_capacity(3 * n);
    for t in 0..n {
        let tri = &bytes[84 + 50 * t..84 + 50 * (t + 1)];
        for v in 0..3 {
            let at = 12 + 12 * v;
            let f = |k: usize| {
                f32::from_le_bytes(tri[at + 4 * k..at + 4 * k + 4].try_into().unwrap()) as f64
            };
            out.push(Vector3::new(f(0), f(1), f(2)));
        }
    }
    out
}

#[test]
fn panda_meshes_become_hulls_that_hold_every_vertex_and_touch_the_extremes() {
    let robot = robots_common::robot("panda");
    let chain = robot.chain("panda_link0", "panda_hand_tcp").unwrap();
    for mode in [MeshMode::ConvexHull, MeshMode::TriMesh] {
        let model = CollisionModel::new(&robot, &chain, &ModelOptions { mesh_mode: mode }).unwrap();
        assert_eq!(model.bodies().len(), 9);
        for body in model.bodies() {
            let stl = format!(
                "{}/robots/panda/meshes/collision/{}.stl",
                env!("CARGO_MANIFEST_DIR"),
                body.link.trim_start_matches("panda_")
            );
            let vertices = stl_vertices(Path::new(&stl));
            let part = &body.parts[0];
            let aabb = part.shape.compute_local_aabb();
            for axis in 0..3 {
                let lo = vertices
                    .iter()
                    .map(|v| v[axis])
                    .fold(f64::INFINITY, f64::min);
                let hi = vertices
                    .iter()
                    .map(|v| v[axis])
                    .fold(f64::NEG_INFINITY, f64::max);
                let (a, b) = (
                    [aabb.mins.x, aabb.mins.y, aabb.mins.z][axis],
                    [aabb.maxs.x, aabb.maxs.y, aabb.maxs.z][axis],
                );
                assert!(
                    (a - lo).abs() < 1e-6 && (b - hi).abs() < 1e-6,
                    "{}: axis {axis}: [{a}, {b}] vs [{lo}, {hi}]",
                    body.link
                );
            }
            assert!(
                body.radius > 0.0 && body.radius < 0.5,
                "{}: {}",
                body.link,
                body.radius
            );
        }
    }
    // A scaled mesh as an obstacle: a point at the scaled extreme is on it.
    let tmp = scratch("mesh");
    let dir = tmp.path();
    let stl = format!(
        "{}/robots/panda/meshes/collision/hand.stl",
        env!("CARGO_MANIFEST_DIR")
    );
    let path = dir.join("scene.json");
    std::fs::write(&path, format!(r#"{{"obstacles": [{{"name": "hand", "shape": "mesh", "path": "{stl}", "scale": [2, 2, 2]}}]}}"#)).unwrap();
    let scene = read_scene(&path, MeshMode::ConvexHull).unwrap();
    // Directly above the highest vertex the nearest point of the hull is
    // that vertex.
    let top = stl_vertices(Path::new(&stl))
        .into_iter()
        .max_by(|a, b| a.z.total_cmp(&b.z))
        .unwrap()
        * 2.0;
    let probe = parry3d_f64::shape::SharedShape::ball(0.001);
    let at =
        tangent::collision::adapter::pose(&Isometry3::translation(top.x, top.y, top.z + 0.011));
    let d = scene.distance_to(0, &at, &probe);
    assert!((d - 0.01).abs() < 1e-9, "{d}");
}
#[test]
fn two_boxes_are_measured_right_where_parrys_cuboid_shortcut_is_wrong() {
    // The folding arm at q = (0, 1.1113, 1.1113): parry 0.31.1's
    // cuboid-cuboid distance says 1.0167 m; the true gap, by sampling both
    // surfaces on a fine grid, is 0.91037 m.
    let robot = folding_arm();
    let chain = robot.chain("base", "tip").unwrap();
    let model = CollisionModel::new(&robot, &chain, &ModelOptions::default()).unwrap();
    let q = 1.111267967227718;
    let (d, _, _) = self_clearance(&model, &chain, &[0.0, q, q]).unwrap();
    let mut k = chain.kinematics();
    chain.kinematics_into(&[0.0, q, q], &mut k);
    let (a, b) = (
        model.part_isometries(&k, 0)[0],
        model.part_isometries(&k, 2)[0],
    );
    let mut sampled = f64::INFINITY;
    let grid = |iso: &Isometry3<f64>, u: f64, v: f64, w: f64| {
        iso.transform_point(&nalgebra::Point3::new(0.5 * u, 0.05 * v, 0.05 * w))
    };
    let n = 200;
    for i in 0..=n {
        for j in [-1.0, 1.0] {
            let pa = grid(&a, -1.0 + 2.0 * i as f64 / n as f64, j, 0.0);
            for i2 in 0..=n {
                for j2 in [-1.0, 1.0] {
                    let pb = grid(&b, -1.0 + 2.0 * i2 as f64 / n as f64, j2, 0.0);
                    sampled = sampled.min((pa - pb).norm());
                }
            }
        }
    }
    println!("boxes: measured {d}, sampled {sampled}");
    assert!(
        d <= sampled + 1e-12 && sampled - d < 1e-3,
        "{d} vs {sampled}"
    );
}

#[test]
fn obj_and_collada_meshes_load_with_their_scale() {
    let tmp = scratch("formats");
    let dir = tmp.path();
    // A unit cube, corners at 0 and 1, as OBJ and as COLLADA.
    let corners: Vec<[f64; 3]> = (0..8)
        .map(|i| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64])
        .collect();
    let faces = [
        [0, 1, 3],
        [0, 3, 2],
        [4, 6, 7],
        [4, 7, 5],
        [0, 4, 5],
        [0, 5, 1],
        [2, 3, 7],
        [2, 7, 6],
        [0, 2, 6],
        [0, 6, 4],
        [1, 5, 7],
        [1, 7, 3],
    ];
    let mut obj = String::new();
    for c in &corners {
        obj += &format!("v {} {} {}\n", c[0], c[1], c[2]);
    }
    for f in &faces {
        obj += &format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    std::fs::write(dir.join("cube.obj"), obj).unwrap();
    let positions: Vec<String> = corners
        .iter()
        .map(|c| format!("{} {} {}", c[0], c[1], c[2]))
        .collect();
    let indices: Vec<String> = faces
        .iter()
        .map(|f| format!("{} {} {}", f[0], f[1], f[2]))
        .collect();
    let dae = format!(
        r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries><geometry id="cube" name="cube"><mesh>
    <source id="cube-pos"><float_array id="cube-pos-array" count="24">{}</float_array>
      <technique_common><accessor source="#cube-pos-array" count="8" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>
    <triangles count="12"><input semantic="VERTEX" source="#cube-vtx" offset="0"/><p>{}</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#cube"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##,
        positions.join(" "),
        indices.join(" ")
    );
    std::fs::write(dir.join("cube.dae"), dae).unwrap();
    for file in ["cube.obj", "cube.dae"] {
        for mode in ["convex_hull", "trimesh"] {
            let path = dir.join(format!("{file}-{mode}.json"));
            std::fs::write(&path, format!(r#"{{"obstacles": [{{"name": "cube", "shape": "mesh", "path": "{file}", "scale": [2, 3, 4]}}]}}"#)).unwrap();
            let scene = read_scene(
                &path,
                if mode == "trimesh" {
                    MeshMode::TriMesh
                } else {
                    MeshMode::ConvexHull
                },
            )
            .unwrap();
            // A small ball 0.5 m beyond each scaled face.
            let probe = parry3d_f64::shape::SharedShape::ball(0.01);
            for (at, expected) in [
                ([1.0, 1.5, 4.5], 0.49),
                ([2.5, 1.5, 2.0], 0.49),
                ([1.0, -0.5, 2.0], 0.49),
            ] {
                let pose =
                    tangent::collision::adapter::pose(&Isometry3::translation(at[0], at[1], at[2]));
                let d = scene.distance_to(0, &pose, &probe);
                assert!((d - expected).abs() < 1e-6, "{file} {mode}: {d} at {at:?}");
            }
        }
    }
}
