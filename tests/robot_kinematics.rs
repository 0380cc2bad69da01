//! Kinematics of the bundled robots against independent data: the
//! manufacturers' published DH tables, closed-form planar kinematics, and
//! finite differences.

mod robots_common;
use robots_common::{random_q, robot};

use nalgebra::{Isometry3, Matrix4, Rotation3, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};
use tangent::rng::SplitMix64;
use tangent::robot::{Chain, Robot};

/// Standard DH: Rz(theta) Tz(d) Tx(a) Rx(alpha).
fn dh(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct,
        st,
        ct * ca,
        -ct * sa,
        a * st,
        0.0,
        sa,
        ca,
        d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// Modified DH (Craig): Tx(a) Rx(alpha) Tz(d) Rz(theta).
fn mdh(a: f64, alpha: f64, d: f64, theta: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st,
        0.0,
        a,
        st * ca,
        ct * ca,
        -sa,
        -d * sa,
        st * sa,
        ct * sa,
        ca,
        d * ca,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

fn max_diff(iso: &Isometry3<f64>, m: &Matrix4<f64>) -> f64 {
    (iso.to_homogeneous() - m).abs().max()
}

#[test]
fn ur5e_forward_kinematics_equals_the_published_dh_product() {
    let r = robot("ur5e");
    let chain = r.chain("base", "tool0").unwrap();
    assert_eq!(chain.dof(), 6);
    // UR's table: d1, a2, a3, d4, d5, d6 and alpha.
    let d = [0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996];
    let a = [0.0, -0.425, -0.3922, 0.0, 0.0, 0.0];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let mut rng = SplitMix64::new(11);
    let mut worst = 0.0f64;
    for _ in 0..10_000 {
        let q = random_q(&chain, &mut rng);
        let mut m = Matrix4::identity();
        for i in 0..6 {
            m *= dh(q[i], d[i], a[i], alpha[i]);
        }
        worst = worst.max(max_diff(&chain.fk(&q).unwrap(), &m));
    }
    println!("UR5e FK vs DH: {worst:e}");
    assert!(worst < 1e-9, "UR5e FK differs from DH by {worst:e}");
    // The published anchor at q = 0: x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
    let p = chain.fk(&[0.0; 6]).unwrap().translation.vector;
    assert!((p - Vector3::new(-0.8172, -0.2329, 0.0628)).norm() < 1e-12);
    // base_link is Rz(pi) from the DH base.
    let ros = r
        .chain("base_link", "tool0")
        .unwrap()
        .fk(&[0.0; 6])
        .unwrap();
    assert!((ros.translation.vector - Vector3::new(0.8172, 0.2329, 0.0628)).norm() < 1e-12);
}

#[test]
fn panda_forward_kinematics_equals_frankas_modified_dh_product() {
    let r = robot("panda");
    let chain = r.chain("panda_link0", "panda_link8").unwrap();
    assert_eq!(chain.dof(), 7);
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let alpha = [
        0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2,
    ];
    let mut rng = SplitMix64::new(12);
    let mut worst = 0.0f64;
    for _ in 0..10_000 {
        let q = random_q(&chain, &mut rng);
        let mut m = Matrix4::identity();
        for i in 0..7 {
            m *= mdh(a[i], alpha[i], d[i], q[i]);
        }
        m *= mdh(0.0, 0.0, 0.107, 0.0); // flange
        worst = worst.max(max_diff(&chain.fk(&q).unwrap(), &m));
    }
    println!("Panda FK vs MDH: {worst:e}");
    assert!(worst < 1e-9, "Panda FK differs from MDH by {worst:e}");
    // The default tip is the hand's TCP, 0.1034 m past the flange.
    assert_eq!(r.default_tip().unwrap(), "panda_hand_tcp");
}

#[test]
fn iiwa14_forward_kinematics_equals_the_dh_product() {
    let r = robot("iiwa14");
    let chain = r.chain("iiwa_link_0", "iiwa_link_ee").unwrap();
    let d = [0.36, 0.0, 0.42, 0.0, 0.40, 0.0, 0.126];
    let alpha = [
        -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, 0.0,
    ];
    let mut rng = SplitMix64::new(13);
    let mut worst = 0.0f64;
    for _ in 0..10_000 {
        let q = random_q(&chain, &mut rng);
        let mut m = Matrix4::identity();
        for i in 0..7 {
            m *= dh(q[i], d[i], 0.0, alpha[i]);
        }
        worst = worst.max(max_diff(&chain.fk(&q).unwrap(), &m));
    }
    println!("iiwa FK vs DH: {worst:e}");
    assert!(worst < 1e-9, "iiwa FK differs from DH by {worst:e}");
    let p = chain.fk(&[0.0; 7]).unwrap().translation.vector;
    assert!((p - Vector3::new(0.0, 0.0, 1.306)).norm() < 1e-12);
}

#[test]
fn planar_arm_matches_closed_form_kinematics() {
    let r = robot("planar3r");
    let chain = r.chain("base", "tip").unwrap();
    let mut rng = SplitMix64::new(14);
    for _ in 0..1000 {
        let q = random_q(&chain, &mut rng);
        let (a, b, c) = (q[0], q[0] + q[1], q[0] + q[1] + q[2]);
        let x = 0.5 * a.cos() + 0.4 * b.cos() + 0.3 * c.cos();
        let y = 0.5 * a.sin() + 0.4 * b.sin() + 0.3 * c.sin();
        let pose = chain.fk(&q).unwrap();
        assert!((pose.translation.vector - Vector3::new(x, y, 0.0)).norm() < 1e-14);
        let yaw = pose.rotation.euler_angles().2;
        assert!(((yaw - c).rem_euclid(2.0 * PI) + 1e-12) % (2.0 * PI) < 1e-11);
        // Jacobian, in closed form.
        let j = chain.jacobian(&q).unwrap();
        let jx = [-y, -(0.4 * b.sin() + 0.3 * c.sin()), -0.3 * c.sin()];
        let jy = [x, 0.4 * b.cos() + 0.3 * c.cos(), 0.3 * c.cos()];
        for i in 0..3 {
            assert!((j[(0, i)] - jx[i]).abs() < 1e-14 && (j[(1, i)] - jy[i]).abs() < 1e-14);
            assert_eq!(j[(5, i)], 1.0);
        }
    }
}

fn all_chains() -> Vec<(&'static str, Chain)> {
    let mk = |n: &'static str, b: &str, t: &str| (n, robot(n).chain(b, t).unwrap());
    vec![
        mk("ur5e", "base_link", "tool0"),
        mk("panda", "panda_link0", "panda_hand_tcp"),
        mk("iiwa14", "iiwa_link_0", "iiwa_link_ee"),
        mk("planar3r", "base", "tip"),
    ]
}

#[test]
fn jacobian_matches_finite_differences_of_fk() {
    let h = 1e-6;
    let mut rng = SplitMix64::new(15);
    for (name, chain) in all_chains() {
        let mut worst = 0.0f64;
        for _ in 0..200 {
            let q = random_q(&chain, &mut rng);
            let j = chain.jacobian(&q).unwrap();
            for i in 0..chain.dof() {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[i] += h;
                qm[i] -= h;
                let (fp, fm) = (chain.fk(&qp).unwrap(), chain.fk(&qm).unwrap());
                let dv = (fp.translation.vector - fm.translation.vector) / (2.0 * h);
                let dr = (fp.rotation * fm.rotation.inverse()).scaled_axis() / (2.0 * h);
                for r in 0..3 {
                    worst = worst.max((j[(r, i)] - dv[r]).abs());
                    worst = worst.max((j[(r + 3, i)] - dr[r]).abs());
                }
            }
        }
        assert!(
            worst < 1e-8,
            "{name}: Jacobian vs finite differences {worst:e}"
        );
    }
}

#[test]
fn jacobian_rate_matches_finite_differences_along_the_motion() {
    let h = 1e-6;
    let mut rng = SplitMix64::new(16);
    for (name, chain) in all_chains() {
        let mut worst = 0.0f64;
        let mut k = chain.kinematics();
        for _ in 0..200 {
            let q = random_q(&chain, &mut rng);
            let qd: Vec<f64> = (0..chain.dof()).map(|_| rng.uniform(-2.0, 2.0)).collect();
            chain.kinematics_into(&q, &mut k);
            let bias = k.bias_acceleration(&qd);
            let shift =
                |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * b).collect() };
            let jp = chain.jacobian(&shift(h)).unwrap();
            let jm = chain.jacobian(&shift(-h)).unwrap();
            let qdv = nalgebra::DVector::from_column_slice(&qd);
            let fd = (jp - jm) * qdv / (2.0 * h);
            worst = worst.max((fd - bias).abs().max());
        }
        println!("{name}: J'q' vs finite differences {worst:e}");
        assert!(worst < 1e-7, "{name}: J'q' vs finite differences {worst:e}");
    }
}

#[test]
fn rotations_use_urdf_fixed_axis_roll_pitch_yaw() {
    // A one-joint model with an origin rpy: the frame must be Rz(y) Ry(p) Rx(r).
    let urdf = r#"<robot name="t">
      <link name="a"/><link name="b"/>
      <joint name="j" type="fixed"><parent link="a"/><child link="b"/>
        <origin xyz="1 2 3" rpy="0.3 -0.4 1.1"/></joint></robot>"#;
    let r = Robot::from_urdf_str(urdf, std::path::Path::new("."), &Default::default()).unwrap();
    let chain = r.chain("a", "b").unwrap();
    let pose = chain.fk(&[]).unwrap();
    let expect = Rotation3::from_axis_angle(&Vector3::z_axis(), 1.1)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), -0.4)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3);
    let got = pose.rotation.to_rotation_matrix();
    assert!((got.matrix() - expect.matrix()).abs().max() < 1e-15);
    assert_eq!(pose.translation.vector, Vector3::new(1.0, 2.0, 3.0));
}
