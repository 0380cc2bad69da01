//! Closed-form inverse kinematics of Universal Robots arms (six revolute
//! joints, the middle three parallel, standard DH with
//! `alpha = (pi/2, 0, 0, pi/2, -pi/2, 0)`), after Hawkins, "Analytic Inverse
//! Kinematics for the Universal Robots UR-5/UR-10 Arms" (2013), re-derived
//! for this crate's conventions:
//!
//! * the flange z axis `Z` gives the wrist point `p5 = p - d6 Z`, which lies
//!   at `d4` from the shoulder plane: `p5 . z1 = d4` with
//!   `z1 = (sin q1, -cos q1, 0)` gives two `q1`;
//! * `cos q5 = Z . z1` gives two `q5`, and `(s5 cos q6, -s5 sin q6) =
//!   (X . z1, Y . z1)` gives `q6` (undetermined at `s5 = 0`, the wrist
//!   singularity, where `q6` is set to 0);
//! * the rest is a planar 2R arm in frame 1 (two `q3`), and `q4` closes the
//!   sum `q2 + q3 + q4`.
//!
//! Up to eight solutions, each verified by forward kinematics before it is
//! returned. [`UrArm::from_chain`] checks that a URDF chain has the given DH
//! parameters (up to a fixed base transform) before the formulas are used
//! on it.

use super::chain::Chain;
use crate::error::RobotError;
use crate::rng::SplitMix64;
use nalgebra::{Isometry3, IsometryMatrix3, Matrix4, Rotation3, Translation3, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// The six DH lengths of a UR arm (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UrDh {
    /// Shoulder height.
    pub d1: f64,
    /// Upper arm length (negative in UR's table).
    pub a2: f64,
    /// Forearm length (negative in UR's table).
    pub a3: f64,
    /// Wrist 1 offset.
    pub d4: f64,
    /// Wrist 2 offset.
    pub d5: f64,
    /// Wrist 3 offset (to the flange).
    pub d6: f64,
}

impl UrDh {
    /// UR5e, from Universal Robots' published DH table.
    pub const UR5E: UrDh = UrDh {
        d1: 0.1625,
        a2: -0.425,
        a3: -0.3922,
        d4: 0.1333,
        d5: 0.0997,
        d6: 0.0996,
    };

    const ALPHA: [f64; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];

    fn row(&self, i: usize) -> (f64, f64) {
        // (a_i, d_i)
        match i {
            0 => (0.0, self.d1),
            1 => (self.a2, 0.0),
            2 => (self.a3, 0.0),
            3 => (0.0, self.d4),
            4 => (0.0, self.d5),
            _ => (0.0, self.d6),
        }
    }

    /// `T_{i-1,i}(q)` of DH row `i` (0-based).
    fn link(&self, i: usize, q: f64) -> Matrix4<f64> {
        let (a, d) = self.row(i);
        let (st, ct) = q.sin_cos();
        let (sa, ca) = Self::ALPHA[i].sin_cos();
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

    /// Flange pose in DH frame 0.
    pub fn fk(&self, q: &[f64; 6]) -> Matrix4<f64> {
        (0..6).fold(Matrix4::identity(), |m, i| m * self.link(i, q[i]))
    }
}

/// A URDF chain recognised as a UR arm: its DH lengths and the fixed
/// transform from the chain's base to DH frame 0.
#[derive(Debug, Clone)]
pub struct UrArm {
    /// The DH lengths.
    pub dh: UrDh,
    /// Pose of DH frame 0 in the chain's base frame.
    pub base: IsometryMatrix3<f64>,
}

/// Re-exported from [`crate::tolerances`].
pub use crate::tolerances::UR_MATCH;

impl UrArm {
    /// Recognises `chain` (six joints, tip at the flange) as an arm with DH
    /// lengths `dh`: the base transform is read at `q = 0` and the match is
    /// checked at 32 random configurations; an error if they differ.
    pub fn from_chain(chain: &Chain, dh: UrDh) -> Result<UrArm, RobotError> {
        let mismatch = |value| RobotError::InvalidValue {
            field: "chain vs UR DH parameters",
            index: 0,
            value,
        };
        if chain.dof() != 6 {
            return Err(RobotError::JointCount {
                field: "UR chain",
                got: chain.dof(),
                expected: 6,
            });
        }
        let m0 = chain.fk(&[0.0; 6])?.to_homogeneous();
        let base = m0 * rigid_inverse(&dh.fk(&[0.0; 6]));
        let mut rng = SplitMix64::new(0xD4);
        let mut worst = 0.0f64;
        for _ in 0..32 {
            let q: [f64; 6] = std::array::from_fn(|_| rng.uniform(-PI, PI));
            let diff = chain.fk(&q)?.to_homogeneous() - base * dh.fk(&q);
            worst = worst.max(diff.abs().max());
        }
        if !(worst <= UR_MATCH) {
            return Err(mismatch(worst));
        }
        let rot = Rotation3::from_matrix(&base.fixed_view::<3, 3>(0, 0).into_owned());
        let base = IsometryMatrix3::from_parts(
            Translation3::from(base.fixed_view::<3, 1>(0, 3).into_owned()),
            rot,
        );
        Ok(UrArm { dh, base })
    }

    /// Every joint solution (angles in `(-pi, pi]`) that puts the flange at
    /// `target` (chain base frame), each checked by forward kinematics to
    /// [`UR_MATCH`]; empty when the pose is out of reach.
    pub fn solve(&self, target: &Isometry3<f64>) -> Vec<[f64; 6]> {
        let t = self.base.inverse().to_homogeneous() * target.to_homogeneous();
        let dh = &self.dh;
        let p = t.fixed_view::<3, 1>(0, 3).into_owned();
        let x = t.fixed_view::<3, 1>(0, 0).into_owned();
        let y = t.fixed_view::<3, 1>(0, 1).into_owned();
        let z = t.fixed_view::<3, 1>(0, 2).into_owned();
        let p5 = p - z * dh.d6;
        let r = p5.x.hypot(p5.y);
        let mut out = Vec::new();
        if !(r >= dh.d4.abs()) || !t.iter().all(|v| v.is_finite()) {
            return out;
        }
        let phi = p5.y.atan2(p5.x);
        let a = (dh.d4 / r).clamp(-1.0, 1.0).asin();
        for q1 in [phi + a, phi + PI - a] {
            let (s1, c1) = q1.sin_cos();
            let z1 = Vector3::new(s1, -c1, 0.0);
            let c5 = z.dot(&z1).clamp(-1.0, 1.0);
            for sign5 in [1.0, -1.0] {
                let q5 = sign5 * c5.acos();
                let s5 = q5.sin();
                let q6 = if s5.abs() < 1e-12 {
                    0.0
                } else {
                    (-y.dot(&z1) / s5).atan2(x.dot(&z1) / s5)
                };
                // T_14 = T_01^-1 T_06 T_56^-1 T_45^-1.
                let t14 = rigid_inverse(&dh.link(0, q1))
                    * t
                    * rigid_inverse(&dh.link(5, q6))
                    * rigid_inverse(&dh.link(4, q5));
                let (px, py) = (t14[(0, 3)], t14[(1, 3)]);
                let c3 =
                    (px * px + py * py - dh.a2 * dh.a2 - dh.a3 * dh.a3) / (2.0 * dh.a2 * dh.a3);
                if !(c3.abs() <= 1.0 + 1e-12) {
                    continue;
                }
                let c3 = c3.clamp(-1.0, 1.0);
                for sign3 in [1.0, -1.0] {
                    let q3 = sign3 * c3.acos();
                    let (s3, c3) = q3.sin_cos();
                    let q2 = py.atan2(px) - (dh.a3 * s3).atan2(dh.a2 + dh.a3 * c3);
                    let sum = t14[(1, 0)].atan2(t14[(0, 0)]);
                    let q4 = sum - q2 - q3;
                    let q = [q1, q2, q3, q4, q5, q6].map(wrap);
                    let err = (dh.fk(&q) - t).abs().max();
                    if err <= UR_MATCH && !out.iter().any(|s: &[f64; 6]| same(s, &q)) {
                        out.push(q);
                    }
                }
            }
        }
        out
    }

    /// The solution nearest `seed` (each angle shifted by whole turns to
    /// the one nearest the seed's, within the chain's limits), or `None`.
    pub fn nearest(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        seed: &[f64],
    ) -> Option<Vec<f64>> {
        let mut best: Option<(f64, Vec<f64>)> = None;
        for s in self.solve(target) {
            let mut q = Vec::with_capacity(6);
            for ((&v, &near), j) in s.iter().zip(seed).zip(chain.joints()) {
                let turns = ((near - v) / (2.0 * PI)).round();
                let mut c = v + 2.0 * PI * turns;
                for _ in 0..2 {
                    if c > j.limits.upper {
                        c -= 2.0 * PI;
                    } else if c < j.limits.lower {
                        c += 2.0 * PI;
                    }
                }
                if c < j.limits.lower || c > j.limits.upper {
                    break;
                }
                q.push(c);
            }
            if q.len() == 6 {
                let d: f64 = q.iter().zip(seed).map(|(a, b)| (a - b).powi(2)).sum();
                if best.as_ref().is_none_or(|(bd, _)| d < *bd) {
                    best = Some((d, q));
                }
            }
        }
        best.map(|(_, q)| q)
    }
}

/// The inverse of a rigid transform `[R t; 0 1]`: `[R^T -R^T t; 0 1]`.
fn rigid_inverse(m: &Matrix4<f64>) -> Matrix4<f64> {
    let rt = m.fixed_view::<3, 3>(0, 0).transpose();
    let t = -(rt * m.fixed_view::<3, 1>(0, 3));
    let mut out = Matrix4::identity();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
    out.fixed_view_mut::<3, 1>(0, 3).copy_from(&t);
    out
}

/// The angle in `(-pi, pi]`.
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

fn same(a: &[f64; 6], b: &[f64; 6]) -> bool {
    a.iter().zip(b).all(|(x, y)| (wrap(x - y)).abs() < 1e-9)
}
