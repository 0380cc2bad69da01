//! The example of Feng & Krogh (Section V, Fig. 1): x0 = [15, 10],
//! v0 = [-1, 4], rbar = 1. Prints the trajectory and the control direction
//! every 0.5 s and checks T = 12.641.

use nalgebra::Vector2;

fn main() {
    let sol =
        tangent::solve(&Vector2::new(15.0, 10.0), &Vector2::new(-1.0, 4.0), 1.0).expect("solvable");
    let c = sol.costate_constants();
    println!(
        "T = {:.5} s, c = [{:.4}, {:.4}, {:.4}, {:.4}]",
        sol.t_final(),
        c[0],
        c[1],
        c[2],
        c[3]
    );
    println!(
        "{:>6} {:>9} {:>9} {:>9} {:>9} {:>8}",
        "t", "x1", "x2", "v1", "v2", "angle"
    );
    for s in sol.sample(2.0).expect("valid rate") {
        let a = s.acceleration;
        println!(
            "{:6.2} {:9.4} {:9.4} {:9.4} {:9.4} {:8.2}",
            s.t,
            s.position[0],
            s.position[1],
            s.velocity[0],
            s.velocity[1],
            a[1].atan2(a[0]).to_degrees()
        );
    }
    assert_eq!((sol.t_final() * 1000.0).round() / 1000.0, 12.641);
    assert!(tangent::verify::verify(&sol).check().is_ok());
    // An independent forward simulation: the optimal acceleration applied
    // from the initial state (midpoint rule, 2e5 steps) ends at rest at the
    // goal, to the rule's error of about h^2.
    let n = 200_000;
    let h = sol.t_final() / n as f64;
    let (mut w, mut z) = (sol.w0, sol.z0);
    for k in 0..n {
        let a = sol.acceleration((k as f64 + 0.5) * h);
        w += z * h + a * (0.5 * h * h);
        z += a * h;
    }
    println!(
        "forward simulation ends {:.1e} m, {:.1e} m/s from rest at the goal",
        w.norm(),
        z.norm()
    );
    assert!(w.norm() < 1e-6 && z.norm() < 1e-6);
}
