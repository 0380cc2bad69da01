//! Loading URDF models: every malformed input is a typed error that names
//! what is wrong, and mesh paths resolve without ROS.

use std::path::{Path, PathBuf};
use tangent::robot::LoadError;
use tangent::robot::{LoadOptions, Robot, Shape};
use tangent::RobotError;

fn load(text: &str) -> Result<Robot, LoadError> {
    Robot::from_urdf_str(text, Path::new("/nonexistent"), &LoadOptions::default())
}

fn two_links(joint: &str) -> String {
    format!(r#"<robot name="t"><link name="a"/><link name="b"/>{joint}</robot>"#)
}

fn revolute(limit: &str) -> String {
    two_links(&format!(
        r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/>
           <axis xyz="0 0 1"/>{limit}</joint>"#
    ))
}

#[test]
fn the_bundled_models_load_with_their_published_limits() {
    let root = env!("CARGO_MANIFEST_DIR");
    let ur = Robot::from_file(format!("{root}/robots/ur5e/ur5e.urdf")).unwrap();
    let c = ur.chain(ur.root_name(), ur.default_tip().unwrap()).unwrap();
    assert_eq!(c.dof(), 6);
    assert_eq!(c.tip(), "tool0");
    let l = &c.joints()[2].limits; // elbow: +-pi
    assert_eq!(
        (l.lower, l.upper),
        (-std::f64::consts::PI, std::f64::consts::PI)
    );
    assert_eq!(c.joints()[3].limits.effort, 28.0);
    assert!(c
        .joints()
        .iter()
        .all(|j| j.limits.acceleration.is_infinite()));
    let panda = Robot::from_file(format!("{root}/robots/panda/panda.urdf")).unwrap();
    let c = panda.chain("panda_link0", "panda_hand_tcp").unwrap();
    let l = &c.joints()[3].limits;
    assert_eq!((l.lower, l.upper, l.velocity), (-3.0718, -0.0698, 2.175));
    assert_eq!((l.acceleration, l.jerk, l.effort), (12.5, 6250.0, 87.0));
    let iiwa = Robot::from_file(format!("{root}/robots/iiwa14/iiwa14.urdf")).unwrap();
    let c = iiwa.chain("iiwa_link_0", "iiwa_link_ee").unwrap();
    assert_eq!(c.joints()[6].limits.upper, 3.0543);
    assert_eq!(c.joints()[3].limits.acceleration, 11.36);
    for r in [&ur, &panda, &iiwa] {
        // Every moving link has collision geometry.
        for j in r
            .joints
            .iter()
            .filter(|j| j.kind != tangent::robot::JointKind::Fixed)
        {
            assert!(
                !r.links[j.child].collisions.is_empty(),
                "{}",
                r.links[j.child].name
            );
        }
    }
}

#[test]
fn malformed_xml_is_a_parse_error() {
    let e = load("<robot name='x'><link name='a'>").unwrap_err();
    assert_eq!(e.kind(), "parse");
    let e = load("not xml at all").unwrap_err();
    assert_eq!(e.kind(), "parse");
    let e = load(r#"<robot name="x"></robot>"#).unwrap_err();
    assert_eq!(e.kind(), "parse");
    // A revolute <limit> without the required velocity attribute.
    let e = load(&revolute(r#"<limit lower="-1" upper="1" effort="1"/>"#)).unwrap_err();
    assert_eq!(e.kind(), "parse", "{e}");
}

#[test]
fn a_missing_file_is_an_io_error_with_the_path() {
    let e = Robot::from_file("/no/such/robot.urdf").unwrap_err();
    assert_eq!(e.kind(), "io");
    assert!(e.to_string().contains("/no/such/robot.urdf"), "{e}");
}

#[test]
fn structural_errors_name_the_offending_link_or_joint() {
    let e = load(&two_links(
        r#"<joint name="j" type="fixed"><parent link="a"/><child link="c"/></joint>"#,
    ))
    .unwrap_err();
    assert!(
        matches!(&e, LoadError::UnknownLink { link, .. } if link == "c"),
        "{e}"
    );

    let cycle = r#"<robot name="t"><link name="r"/><link name="a"/>
      <joint name="j0" type="fixed"><parent link="a"/><child link="a"/></joint>
      </robot>"#;
    assert_eq!(load(cycle).unwrap_err().kind(), "cycle");
    let cycle2 = r#"<robot name="t"><link name="r"/><link name="a"/><link name="b"/>
      <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint>
      </robot>"#;
    assert_eq!(load(cycle2).unwrap_err().kind(), "cycle");

    let two = r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
      <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#;
    let e = load(two).unwrap_err();
    assert!(
        matches!(&e, LoadError::TwoParents { link, .. } if link == "c"),
        "{e}"
    );

    let roots = r#"<robot name="t"><link name="a"/><link name="b"/></robot>"#;
    assert_eq!(load(roots).unwrap_err().kind(), "multiple_roots");

    let dup = r#"<robot name="t"><link name="a"/><link name="a"/></robot>"#;
    assert_eq!(load(dup).unwrap_err().kind(), "duplicate_name");
}

#[test]
fn unsupported_joints_fail_when_they_are_on_the_chain() {
    let r = load(&two_links(
        r#"<joint name="f" type="floating"><parent link="a"/><child link="b"/></joint>"#,
    ))
    .unwrap();
    let e = r.chain("a", "b").unwrap_err();
    assert!(
        matches!(&e, RobotError::UnsupportedJoint { joint, kind } if joint == "f" && kind == "type floating"),
        "{e}"
    );
    let mimic = r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint></robot>"#;
    let e = load(mimic).unwrap().chain("a", "c").unwrap_err();
    assert_eq!(e.kind(), "unsupported_joint");
    // The message says that the mimic is what is unsupported.
    assert!(
        e.to_string().contains("mimic joints are not supported")
            && e.to_string().contains("mimics `j1`"),
        "{e}"
    );
    // Base below the tip is not a chain.
    let r = load(&revolute(
        r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#,
    ))
    .unwrap();
    assert_eq!(r.chain("b", "a").unwrap_err().kind(), "not_a_chain");
    assert_eq!(r.chain("a", "zz").unwrap_err().kind(), "unknown_link");
}

#[test]
fn invalid_numbers_are_rejected_with_the_value() {
    let cases = [
        (
            r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#,
            "range",
        ),
        (
            r#"<limit lower="-1" upper="1" effort="1" velocity="-2"/>"#,
            "velocity",
        ),
        (
            r#"<limit lower="nan" upper="1" effort="1" velocity="1"/>"#,
            "lower",
        ),
        (
            r#"<limit lower="-1" upper="1" effort="-1" velocity="1"/>"#,
            "effort",
        ),
    ];
    for (limit, what) in cases {
        let e = load(&revolute(limit)).unwrap_err();
        assert_eq!(e.kind(), "invalid_joint", "{limit}: {e}");
        assert!(e.to_string().contains(what), "{e}");
    }
    let zero_axis = two_links(
        r#"<joint name="j" type="continuous"><parent link="a"/><child link="b"/>
           <axis xyz="0 0 0"/></joint>"#,
    );
    assert!(load(&zero_axis).unwrap_err().to_string().contains("axis"));
    let nan_origin = two_links(
        r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/>
           <origin xyz="0 inf 0"/></joint>"#,
    );
    let e = load(&nan_origin).unwrap_err();
    assert!(e.to_string().contains("origin inf"), "{e}");
    let radius = r#"<robot name="t"><link name="a"><collision><geometry>
      <sphere radius="-0.1"/></geometry></collision></link></robot>"#;
    let e = load(radius).unwrap_err();
    assert!(
        matches!(&e, LoadError::InvalidGeometry { value, .. } if *value == -0.1),
        "{e}"
    );
    // A continuous joint without <limit> is unlimited.
    let cont = two_links(
        r#"<joint name="j" type="continuous"><parent link="a"/><child link="b"/>
           <axis xyz="0 0 1"/></joint>"#,
    );
    let r = load(&cont).unwrap();
    let l = r.chain("a", "b").unwrap().joints()[0].limits;
    assert!(l.lower.is_infinite() && l.upper.is_infinite() && l.velocity.is_infinite());
}

fn mesh_robot(filename: &str) -> String {
    format!(
        r#"<robot name="m"><link name="a"><collision><geometry>
        <mesh filename="{filename}" scale="0.001 0.001 0.001"/></geometry></collision></link></robot>"#
    )
}

fn temp_tree() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tangent-mesh-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("my_pkg/meshes")).unwrap();
    std::fs::create_dir_all(dir.join("my_pkg/urdf")).unwrap();
    std::fs::write(dir.join("my_pkg/meshes/link.stl"), b"solid x\nendsolid x\n").unwrap();
    dir
}

#[test]
fn mesh_paths_resolve_without_ros_and_missing_meshes_name_the_path() {
    let dir = temp_tree();
    let urdf_dir = dir.join("my_pkg/urdf");
    let want = dir.join("my_pkg/meshes/link.stl");
    let opts = LoadOptions::default();
    for name in [
        "package://my_pkg/meshes/link.stl",
        "../meshes/link.stl",
        &format!("file://{}", want.display()),
    ] {
        let r = Robot::from_urdf_str(&mesh_robot(name), &urdf_dir, &opts).unwrap();
        match &r.links[0].collisions[0].shape {
            Shape::Mesh { path, scale } => {
                assert_eq!(path.canonicalize().unwrap(), want.canonicalize().unwrap());
                assert_eq!(scale.x, 0.001);
            }
            other => panic!("{other:?}"),
        }
    }
    // A package mapped explicitly.
    let mapped = LoadOptions {
        packages: vec![("other".into(), dir.join("my_pkg"))],
        ..LoadOptions::default()
    };
    Robot::from_urdf_str(
        &mesh_robot("package://other/meshes/link.stl"),
        &urdf_dir,
        &mapped,
    )
    .unwrap();
    // Missing: the error carries the link, the name and the paths tried.
    let e = Robot::from_urdf_str(
        &mesh_robot("package://my_pkg/meshes/gone.stl"),
        &urdf_dir,
        &opts,
    )
    .unwrap_err();
    match &e {
        LoadError::MissingMesh {
            link,
            filename,
            tried,
        } => {
            assert_eq!(link, "a");
            assert_eq!(filename, "package://my_pkg/meshes/gone.stl");
            assert!(tried.iter().any(|p| p.ends_with("my_pkg/meshes/gone.stl")));
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("gone.stl"));
    // A ROS package name with a hyphen (urdf-rs's resolver skips those).
    let e = Robot::from_urdf_str(
        &mesh_robot("package://example-robot-data/x.stl"),
        &urdf_dir,
        &opts,
    )
    .unwrap_err();
    assert_eq!(e.kind(), "missing_mesh");
    let e = Robot::from_urdf_str(&mesh_robot("https://example.com/x.stl"), &urdf_dir, &opts)
        .unwrap_err();
    assert_eq!(e.kind(), "missing_mesh");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn joint_vectors_are_checked() {
    let root = env!("CARGO_MANIFEST_DIR");
    let ur = Robot::from_file(format!("{root}/robots/ur5e/ur5e.urdf")).unwrap();
    let c = ur.chain("base_link", "tool0").unwrap();
    assert_eq!(c.fk(&[0.0; 5]).unwrap_err().kind(), "joint_count");
    let e = c.fk(&[0.0, 0.0, 0.0, f64::NAN, 0.0, 0.0]).unwrap_err();
    assert!(e.to_string().contains("q[3]"), "{e}");
    assert_eq!(c.jacobian(&[0.0; 7]).unwrap_err().kind(), "joint_count");
}

/// Vertices of a binary STL file (checked for the binary layout).
fn stl_vertices(path: &Path) -> Vec<nalgebra::Vector3<f64>> {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.len() >= 84, "{}", path.display());
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(
        bytes.len(),
        84 + 50 * n,
        "{}: not a binary STL",
        path.display()
    );
    let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as f64;
    let mut out = Vec::with_capacity(3 * n);
    for t in 0..n {
        let base = 84 + 50 * t + 12; // skip the normal
        for v in 0..3 {
            let o = base + 12 * v;
            out.push(nalgebra::Vector3::new(f(o), f(o + 4), f(o + 8)));
        }
    }
    out
}

#[test]
fn panda_collision_meshes_resolve_and_sit_in_their_link_frames() {
    let root = env!("CARGO_MANIFEST_DIR");
    let panda = Robot::from_file(format!("{root}/robots/panda/panda.urdf")).unwrap();
    let chain = panda.chain("panda_link0", "panda_link8").unwrap();
    // Each link's mesh, in its own frame, must meet (within 2 cm) its own
    // joint's axis (the frame's z axis) and the next joint's axis: a mesh in
    // the wrong frame or at the wrong scale fails.
    for k in 0..8 {
        let link = &panda.links[panda.link(&format!("panda_link{k}")).unwrap()];
        let Shape::Mesh { path, scale } = &link.collisions[0].shape else {
            panic!("{}: not a mesh", link.name)
        };
        assert_eq!(*scale, nalgebra::Vector3::repeat(1.0));
        let v = stl_vertices(path);
        assert!(v.len() >= 3 && v.iter().all(|p| p.iter().all(|c| c.is_finite())));
        let lo = v
            .iter()
            .fold(nalgebra::Vector3::repeat(f64::INFINITY), |a, p| a.inf(p));
        let hi = v
            .iter()
            .fold(nalgebra::Vector3::repeat(f64::NEG_INFINITY), |a, p| {
                a.sup(p)
            });
        // Slab test: does the line p + s d meet the box grown by 2 cm?
        let meets = |p: nalgebra::Vector3<f64>, d: nalgebra::Vector3<f64>| {
            let (mut s0, mut s1) = (f64::NEG_INFINITY, f64::INFINITY);
            for i in 0..3 {
                let (a, b) = (lo[i] - 0.02 - p[i], hi[i] + 0.02 - p[i]);
                if d[i].abs() < 1e-12 {
                    if a > 0.0 || b < 0.0 {
                        return false;
                    }
                } else {
                    let (t0, t1) = (a / d[i], b / d[i]);
                    s0 = s0.max(t0.min(t1));
                    s1 = s1.min(t0.max(t1));
                }
            }
            s0 <= s1
        };
        let z = nalgebra::Vector3::z();
        assert!(
            meets(nalgebra::Vector3::zeros(), z),
            "{}: own axis misses {lo:?} {hi:?}",
            link.name
        );
        if k < 7 {
            let next = &chain.joints()[k].origin;
            let axis = next.rotation * z;
            let at = next.translation.vector;
            assert!(
                meets(at, axis),
                "{}: next axis {at:?} {axis:?} misses {lo:?} {hi:?}",
                link.name
            );
        }
    }
}

/// What real files contain: exporters' zero limits, missing ranges and
/// axes, xacro input, mirrored meshes.
#[test]
fn zero_limits_mean_not_given_and_warn() {
    use tangent::robot::LoadWarning;
    for kind in ["revolute", "prismatic", "continuous"] {
        let r = load(&two_links(&format!(
            r#"<joint name="j" type="{kind}"><parent link="a"/><child link="b"/>
               <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="0" velocity="0"/></joint>"#
        )))
        .unwrap();
        let l = r.chain("a", "b").unwrap().joints()[0].limits;
        assert!(
            l.velocity.is_infinite() && l.effort.is_infinite(),
            "{kind}: {l:?}"
        );
        assert_eq!(
            r.warnings,
            vec![
                LoadWarning::LimitNotGiven {
                    joint: "j".into(),
                    field: "velocity"
                },
                LoadWarning::LimitNotGiven {
                    joint: "j".into(),
                    field: "effort"
                },
            ],
            "{kind}"
        );
        assert!(r.warnings[0]
            .to_string()
            .contains(r#"velocity="0" read as not given"#));
    }
    // A revolute joint without lower/upper: URDF's [0, 0], with a warning.
    let r = load(&revolute(r#"<limit effort="1" velocity="1"/>"#)).unwrap();
    let l = r.chain("a", "b").unwrap().joints()[0].limits;
    assert_eq!((l.lower, l.upper), (0.0, 0.0));
    assert_eq!(
        r.warnings,
        vec![LoadWarning::RangeNotGiven { joint: "j".into() }]
    );
    // A limit that is given is not warned about.
    let r = load(&revolute(
        r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#,
    ))
    .unwrap();
    assert!(r.warnings.is_empty());
}

#[test]
fn a_missing_axis_is_x_and_a_zero_axis_is_an_error() {
    let r = load(&two_links(
        r#"<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>"#,
    ))
    .unwrap();
    let axis = r.chain("a", "b").unwrap().joints()[0].axis;
    assert_eq!(axis.into_inner(), nalgebra::Vector3::x());
    let e = load(&two_links(
        r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/>
           <axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
    ))
    .unwrap_err();
    assert!(
        matches!(&e, LoadError::InvalidJoint { joint, field, .. } if joint == "j" && *field == "axis length"),
        "{e}"
    );
}

#[test]
fn xacro_input_says_to_expand_it() {
    // Expanded URDF keeps xacro's namespace declaration: that alone loads.
    let expanded =
        r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="a"/></robot>"#;
    load(expanded).unwrap();
    for text in [
        r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="l" value="1"/><link name="a"/></robot>"#,
        r#"<robot name="r"><xacro:include filename="arm.xacro"/><link name="a"/></robot>"#,
        r#"<robot name="r"><link name="a"><visual><geometry><mesh filename="$(find pkg)/m.stl"/></geometry></visual></link></robot>"#,
    ] {
        let e = load(text).unwrap_err();
        assert_eq!(e.kind(), "xacro", "{text}");
        assert!(e.to_string().contains("xacro FILE > FILE.urdf"), "{e}");
    }
}

#[test]
fn negative_mesh_scale_mirrors_the_mesh() {
    use tangent::collision::{mesh, MeshMode};
    let root = env!("CARGO_MANIFEST_DIR");
    let stl = PathBuf::from(format!("{root}/robots/panda/meshes/collision/link1.stl"));
    let r = Robot::from_urdf_str(
        &format!(
            r#"<robot name="m"><link name="a"><collision><geometry>
            <mesh filename="{}" scale="-1 1 1"/></geometry></collision></link></robot>"#,
            stl.display()
        ),
        Path::new("/"),
        &LoadOptions::default(),
    )
    .unwrap();
    let Shape::Mesh { scale, .. } = &r.links[0].collisions[0].shape else {
        panic!("a mesh")
    };
    assert_eq!(scale.x, -1.0);
    // Mirrored in x: the bounding box's x range flips, for hulls and
    // triangle meshes alike, and the volume is the same. (The triangle
    // mesh's faces are also reversed so that they keep pointing outwards;
    // parry's mass properties do not depend on it, so this does not test
    // that.)
    for mode in [MeshMode::ConvexHull, MeshMode::TriMesh] {
        let plain = mesh(&stl, &nalgebra::Vector3::new(1.0, 1.0, 1.0), mode).unwrap();
        let mirror = mesh(&stl, &nalgebra::Vector3::new(-1.0, 1.0, 1.0), mode).unwrap();
        let (a, b) = (plain.compute_local_aabb(), mirror.compute_local_aabb());
        assert!((a.mins.x + b.maxs.x).abs() < 1e-6 && (a.maxs.x + b.mins.x).abs() < 1e-6);
        assert!((a.mins.y - b.mins.y).abs() < 1e-6 && (a.maxs.z - b.maxs.z).abs() < 1e-6);
        if mode == MeshMode::ConvexHull {
            assert!(
                (plain.mass_properties(1.0).mass() - mirror.mass_properties(1.0).mass()).abs()
                    < 1e-9
            );
        }
    }
}

#[test]
fn packages_resolve_however_the_urdf_path_is_spelled() {
    // target/<tmp>/desc/{package.xml naming `my_arm`, urdf/r.urdf, meshes/m.stl}
    let root = env!("CARGO_MANIFEST_DIR");
    let tmp = format!("target/tangent-pkg-{}", std::process::id());
    let base = PathBuf::from(root).join(&tmp);
    std::fs::create_dir_all(base.join("desc/urdf")).unwrap();
    std::fs::create_dir_all(base.join("desc/meshes")).unwrap();
    std::fs::write(
        base.join("desc/package.xml"),
        "<?xml version=\"1.0\"?><package format=\"2\"><name>my_arm</name></package>",
    )
    .unwrap();
    std::fs::copy(
        format!("{root}/robots/panda/meshes/collision/link1.stl"),
        base.join("desc/meshes/m.stl"),
    )
    .unwrap();
    std::fs::write(
        base.join("desc/urdf/r.urdf"),
        r#"<robot name="m"><link name="a"><collision><geometry>
           <mesh filename="package://my_arm/meshes/m.stl"/></geometry></collision></link></robot>"#,
    )
    .unwrap();
    let want = base.join("desc/meshes/m.stl").canonicalize().unwrap();
    for spelling in [
        base.join("desc/urdf/r.urdf"),
        PathBuf::from(root)
            .join(&tmp)
            .join("desc/urdf/../urdf/r.urdf"),
        PathBuf::from(format!("{tmp}/desc/urdf/r.urdf")),
        PathBuf::from(format!("./{tmp}/desc/urdf/r.urdf")),
    ] {
        // Relative spellings are relative to the test's working directory,
        // the crate root.
        let r =
            Robot::from_file(&spelling).unwrap_or_else(|e| panic!("{}: {e}", spelling.display()));
        let Shape::Mesh { path, .. } = &r.links[0].collisions[0].shape else {
            panic!("a mesh")
        };
        assert_eq!(path.canonicalize().unwrap(), want, "{}", spelling.display());
    }
    // A package that is nowhere: the error lists each candidate once.
    std::fs::write(
        base.join("desc/urdf/missing.urdf"),
        r#"<robot name="m"><link name="a"><collision><geometry>
           <mesh filename="package://nowhere/m.stl"/></geometry></collision></link></robot>"#,
    )
    .unwrap();
    let e = Robot::from_file(base.join("desc/urdf/missing.urdf")).unwrap_err();
    let LoadError::MissingMesh { tried, .. } = &e else {
        panic!("{e}")
    };
    let unique: std::collections::HashSet<_> = tried.iter().collect();
    assert_eq!(unique.len(), tried.len(), "{tried:?}");
    assert_eq!(e.to_string().lines().count(), 1, "{e}");
    std::fs::remove_dir_all(&base).unwrap();
}

/// `MissingMeshes::Skip` drops the collision elements whose mesh is not
/// found, keeps the others, and says how many in one warning.
#[test]
fn missing_meshes_can_be_skipped_with_a_warning() {
    use tangent::robot::{LoadWarning, MissingMeshes};
    let text = r#"<robot name="m"><link name="a"><collision><geometry>
        <mesh filename="package://gone/one.stl"/></geometry></collision>
        <collision><geometry><sphere radius="0.1"/></geometry></collision>
        <collision><geometry><mesh filename="two.stl"/></geometry></collision></link></robot>"#;
    let e = load(text).unwrap_err();
    assert_eq!(e.kind(), "missing_mesh");
    let skip = LoadOptions {
        missing_meshes: MissingMeshes::Skip,
        ..LoadOptions::default()
    };
    let r = Robot::from_urdf_str(text, Path::new("/nonexistent"), &skip).unwrap();
    assert_eq!(r.links[0].collisions.len(), 1);
    assert!(matches!(
        r.links[0].collisions[0].shape,
        Shape::Sphere { .. }
    ));
    assert_eq!(
        r.warnings,
        vec![LoadWarning::MeshesSkipped {
            count: 2,
            first: "package://gone/one.stl".into()
        }]
    );
    assert!(r.warnings[0]
        .to_string()
        .starts_with("2 collision element(s) skipped"));
}
