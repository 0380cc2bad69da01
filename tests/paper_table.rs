//! Table I of Feng & Krogh reproduced by the paper's own method (continuation)
#![allow(clippy::needless_range_loop)] // columns are indexed by their number in Table I
//! and by the fast solver, with each misprint named.

use nalgebra::Vector2;
use tangent::solver::paper::{self, equations, printed_equations};

struct Row {
    alpha: f64,
    printed: [f64; 9], // x1 x2 v1 v2 c1 c2 c3 c4 T
    t_exact: f64,
}

fn table() -> Vec<Row> {
    include_str!("data/table1.csv")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("alpha"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            Row {
                alpha: v[0],
                printed: v[1..10].try_into().unwrap(),
                t_exact: v[10],
            }
        })
        .collect()
}

/// The table truncates (not rounds) to 3 decimals: `printed` must equal the
/// exact value truncated, up to one unit in the last place for values that
/// sit on a boundary.
fn truncates_to(exact: f64, printed: f64) -> bool {
    let t = (exact * 1000.0).trunc() / 1000.0;
    (t - printed).abs() <= 1.0001e-3 && (exact - printed).abs() < 1.0001e-3 + 1e-9
}

const X0: [f64; 2] = [15.0, 10.0];
const V0: [f64; 2] = [-1.0, 4.0];

/// (row, column) entries that are misprinted in the paper.
fn misprint(alpha: f64, col: usize) -> Option<&'static str> {
    let a = (alpha * 10.0).round() as i32;
    match (a, col) {
        (0..=3, 8) => {
            Some("T printed with 8 for 6 (8.177 8.215 8.380 8.813; truly 6.177 6.215 6.380 6.813)")
        }
        (5, 8) => Some("T printed 8.831, truly 8.631"),
        (1, 2) => Some("v1 printed -4.097, truly -4.087 (|v0| must stay sqrt 17)"),
        // Found by this project (not in the errata of the notes): both the
        // continuation and the fast solver give these, and the printed
        // values violate eq. (17) by more than the truncation allows.
        (7, 7) => Some("c4 printed 1.892, truly 1.8821"),
        (9, 5) => Some("c2 printed 0.238, truly 0.2359"),
        _ => None,
    }
}

#[test]
fn continuation_reproduces_table_one() {
    let rows = table();
    assert_eq!(rows.len(), 11);
    let alphas: Vec<f64> = rows.iter().map(|r| r.alpha).filter(|&a| a > 0.0).collect();
    let solved = paper::solve_continuation(X0, V0, &alphas).expect("continuation");
    let mut misprints = 0;
    for row in &rows {
        let (state, u) = if row.alpha == 0.0 {
            let s = paper::path_state(X0, V0, 0.0);
            let c = paper::one_d_constants(s[0].hypot(s[1]), -(s[2].hypot(s[3])));
            (s, c)
        } else {
            let r = solved.iter().find(|r| r.alpha == row.alpha).unwrap();
            (r.state, r.unknowns)
        };
        let computed = [
            state[0], state[1], state[2], state[3], u[0], u[1], u[2], u[3], u[4],
        ];
        for col in 0..9 {
            let ok = truncates_to(computed[col], row.printed[col]);
            match misprint(row.alpha, col) {
                Some(why) => {
                    assert!(
                        !ok,
                        "alpha {}: column {col} was listed as a misprint ({why}) but matches",
                        row.alpha
                    );
                    misprints += 1;
                }
                None => assert!(
                    ok,
                    "alpha {}: column {col}: computed {} printed {}",
                    row.alpha, computed[col], row.printed[col]
                ),
            }
        }
        // The corrected T values of the data file.
        assert!(
            (u[4] - row.t_exact).abs() < 6e-5,
            "alpha {}: T {} vs {}",
            row.alpha,
            u[4],
            row.t_exact
        );
    }
    assert_eq!(misprints, 8);
}

#[test]
fn fast_solver_agrees_with_the_continuation_on_every_row() {
    let rows = table();
    let alphas: Vec<f64> = rows.iter().map(|r| r.alpha).filter(|&a| a > 0.0).collect();
    let solved = paper::solve_continuation(X0, V0, &alphas).unwrap();
    for r in &solved {
        let s = tangent::solve(
            &Vector2::new(r.state[0], r.state[1]),
            &Vector2::new(r.state[2], r.state[3]),
            1.0,
        )
        .unwrap();
        assert!(
            (s.t_final() - r.unknowns[4]).abs() < 1e-9 * r.unknowns[4],
            "alpha {}: {} vs {}",
            r.alpha,
            s.t_final(),
            r.unknowns[4]
        );
        let c = s.costate_constants();
        for k in 0..4 {
            assert!(
                (c[k] - r.unknowns[k]).abs() < 1e-7,
                "alpha {} c{}: {} vs {}",
                r.alpha,
                k + 1,
                c[k],
                r.unknowns[k]
            );
        }
    }
}

#[test]
fn table_satisfies_the_corrected_equations_not_the_printed_ones() {
    // Row alpha = 1.0 as printed (truncated to 3 decimals).
    let u = [0.039, 0.221, 0.276, 1.826, 12.641];
    let x = [15.0, 10.0, -1.0, 4.0];
    let corrected = equations(&u, x).unwrap();
    let worst = corrected.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Residuals are of the order of the truncation of the constants.
    assert!(worst < 0.2, "corrected residuals {corrected:?}");
    // Misprint 1: the printed signs of the integral terms.
    let printed = printed_equations(&u, x, false).unwrap();
    assert!(
        printed.iter().fold(0.0f64, |m, v| m.max(v.abs())) > 4.0,
        "{printed:?}"
    );
    // Misprint 2: the root sqrt(c^2 T^2 + bT + a).
    let neg = [-u[0], -u[1], -u[2], -u[3], u[4]];
    let literal = printed_equations(&neg, x, true).unwrap();
    // The literal root is imaginary here (NaN) or far off: either way not a solution.
    assert!(
        !(literal[0].abs() < 1.0 && literal[1].abs() < 1.0),
        "{literal:?}"
    );
}

#[test]
fn paper_example_time() {
    let s = tangent::solve(&Vector2::new(15.0, 10.0), &Vector2::new(-1.0, 4.0), 1.0).unwrap();
    // T = 12.64131 exactly (printed 12.641, truncated).
    assert!((s.t_final() - 12.64131).abs() < 5e-6, "{}", s.t_final());
}
