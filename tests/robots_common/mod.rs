//! Shared helpers of the robot tests and benchmarks: the bundled models and
//! random configurations within their limits.
#![allow(dead_code)]

use std::f64::consts::PI;
use tangent::rng::SplitMix64;
use tangent::robot::{Chain, Robot};

/// The bundled model `robots/NAME/NAME.urdf`.
pub fn robot(name: &str) -> Robot {
    Robot::from_file(format!(
        "{}/robots/{name}/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The chain from `base` to `tip` of a bundled model.
pub fn chain(name: &str, base: &str, tip: &str) -> Chain {
    robot(name).chain(base, tip).unwrap()
}

/// A configuration uniform within the limits (cut to one turn).
pub fn random_q(chain: &Chain, rng: &mut SplitMix64) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| rng.uniform(j.limits.lower.max(-PI), j.limits.upper.min(PI)))
        .collect()
}
