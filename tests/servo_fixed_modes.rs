//! Decentralized fixed modes (`tangent::servo::fixed_modes`): the paper's
//! example (20), constructed fixed modes, and an independent check by
//! Davison's definition: a fixed mode stays a closed-loop root under every
//! decentralized feedback `u_i = K_i x_i`, the other open-loop modes move.

use nalgebra::Complex;
use tangent::rng::SplitMix64;
use tangent::servo::fixed_modes::{FixedModeError, PolyMatrix, TwoAgents};

type Rows = Vec<Vec<Vec<f64>>>;

fn system(a: &Rows, b1: &Rows, b2: &Rows) -> Result<TwoAgents, FixedModeError> {
    TwoAgents::new(
        PolyMatrix::from_rows("A", a)?,
        PolyMatrix::from_rows("B1", b1)?,
        PolyMatrix::from_rows("B2", b2)?,
    )
}

fn example_20() -> (Rows, Rows, Rows) {
    (
        vec![
            vec![vec![1.0, 0.0, -1.0], vec![2.0]],
            vec![vec![-3.0], vec![1.0, -4.0]],
        ],
        vec![vec![vec![1.0, 11.0]]],
        vec![vec![vec![1.0, -5.0]]],
    )
}

#[test]
fn example_20_has_no_fixed_modes() {
    let (a, b1, b2) = example_20();
    let r = system(&a, &b1, &b2).unwrap().fixed_modes().unwrap();
    assert!(r.conditions.subsystem_1 && r.conditions.subsystem_2 && r.conditions.whole);
    assert!(r.modes.is_empty());
    // det A = (s^2 - 1)(s - 4) + 6 = s^3 - 4 s^2 - s + 10.
    assert_eq!(r.open_loop.len(), 3);
    for s in &r.open_loop {
        let v = s.powi(3) - 4.0 * s.powi(2) - s + 10.0;
        assert!(v.norm() < 1e-9, "{s}: {v}");
    }
    // The same system with B1, B2 as the paper writes them (all rows).
    let full = system(
        &a,
        &vec![vec![vec![1.0, 11.0]], vec![vec![0.0]]],
        &vec![vec![vec![0.0]], vec![vec![1.0, -5.0]]],
    )
    .unwrap();
    assert_eq!(full, system(&a, &b1, &b2).unwrap());
}

// ---- Polynomials for the independent check (coefficients lowest first) ----

fn add(a: &[f64], b: &[f64], k: f64) -> Vec<f64> {
    let mut out = vec![0.0; a.len().max(b.len())];
    for (i, x) in a.iter().enumerate() {
        out[i] += x;
    }
    for (i, x) in b.iter().enumerate() {
        out[i] += k * x;
    }
    out
}

fn low_first(p: &[f64]) -> Vec<f64> {
    p.iter().rev().copied().collect()
}

fn high_first(p: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = p.iter().rev().copied().collect();
    if v.is_empty() {
        v.push(0.0);
    }
    v
}

/// The closed loop `A(s) - B1 K1 [I 0] - B2 K2 [0 I]` under the static
/// decentralized gains `k1` (m1 x n1) and `k2` (m2 x n2), and its modes.
fn closed_loop_modes(
    a: &Rows,
    b1: &Rows,
    b2: &Rows,
    k1: &[Vec<f64>],
    k2: &[Vec<f64>],
) -> Vec<Complex<f64>> {
    let (n1, n) = (b1.len(), a.len());
    let mut rows: Rows = a.clone();
    for i in 0..n {
        for j in 0..n {
            let mut e = low_first(&a[i][j]);
            if i < n1 && j < n1 {
                for (k, bk) in b1[i].iter().enumerate() {
                    e = add(&e, &low_first(bk), -k1[k][j]);
                }
            }
            if i >= n1 && j >= n1 {
                for (k, bk) in b2[i - n1].iter().enumerate() {
                    e = add(&e, &low_first(bk), -k2[k][j - n1]);
                }
            }
            rows[i][j] = high_first(&e);
        }
    }
    let m = PolyMatrix::from_rows("closed loop", &rows).unwrap();
    m.det().unwrap().roots().unwrap()
}

/// Davison's definition, checked with three random decentralized gains:
/// the open-loop modes that stay closed-loop modes under all three.
fn fixed_by_feedback(
    a: &Rows,
    b1: &Rows,
    b2: &Rows,
    open: &[Complex<f64>],
    g: &mut SplitMix64,
) -> Vec<Complex<f64>> {
    let (n1, n2) = (b1.len(), b2.len());
    let (m1, m2) = (b1[0].len(), b2[0].len());
    let mut stay: Vec<Complex<f64>> = open.to_vec();
    for _ in 0..3 {
        let k1: Vec<Vec<f64>> = (0..m1)
            .map(|_| (0..n1).map(|_| g.uniform(-2.0, 2.0)).collect())
            .collect();
        let k2: Vec<Vec<f64>> = (0..m2)
            .map(|_| (0..n2).map(|_| g.uniform(-2.0, 2.0)).collect())
            .collect();
        let closed = closed_loop_modes(a, b1, b2, &k1, &k2);
        stay.retain(|s| {
            closed
                .iter()
                .any(|c| (c - s).norm() < 1e-5 * (1.0 + s.norm()))
        });
    }
    stay
}

fn same_set(a: &[Complex<f64>], b: &[Complex<f64>]) -> bool {
    a.len() == b.len()
        && a.iter()
            .all(|x| b.iter().any(|y| (x - y).norm() < 1e-5 * (1.0 + x.norm())))
}

#[test]
fn a_mode_agent_one_cannot_reach_and_agent_two_cannot_see_is_fixed() {
    // x1 has the mode s = 1, u1 enters through (s - 1), x2 drives x1 but
    // agent 2 sees only x2: centrally controllable, decentrally fixed.
    let a = vec![
        vec![vec![1.0, -1.0], vec![1.0]],
        vec![vec![0.0], vec![1.0, 2.0]],
    ];
    let b1 = vec![vec![vec![1.0, -1.0]]];
    let b2 = vec![vec![vec![1.0]]];
    let r = system(&a, &b1, &b2).unwrap().fixed_modes().unwrap();
    assert!(!r.conditions.subsystem_1 && r.conditions.subsystem_2 && r.conditions.whole);
    assert_eq!(r.modes.len(), 1);
    assert!((r.modes[0] - Complex::new(1.0, 0.0)).norm() < 1e-12);
    let by_feedback = fixed_by_feedback(&a, &b1, &b2, &r.open_loop, &mut SplitMix64::new(1));
    assert!(
        same_set(&r.modes, &by_feedback),
        "{:?} vs {by_feedback:?}",
        r.modes
    );
}

#[test]
fn a_centrally_uncontrollable_mode_is_fixed() {
    // s = 3 in x1, no input reaches it, nothing couples into it.
    let a = vec![
        vec![vec![1.0, -3.0], vec![0.0]],
        vec![vec![1.0], vec![1.0, 1.0]],
    ];
    let b1 = vec![vec![vec![1.0, -3.0]]];
    let b2 = vec![vec![vec![1.0]]];
    let r = system(&a, &b1, &b2).unwrap().fixed_modes().unwrap();
    assert!(!r.conditions.whole && !r.conditions.subsystem_1);
    assert_eq!(r.modes.len(), 1);
    assert!((r.modes[0] - Complex::new(3.0, 0.0)).norm() < 1e-12);
    let by_feedback = fixed_by_feedback(&a, &b1, &b2, &r.open_loop, &mut SplitMix64::new(2));
    assert!(same_set(&r.modes, &by_feedback));
}

/// Random two-agent systems, half of them with a planted fixed mode (a
/// common factor `s - lambda` in agent 1's column block and input), checked
/// against Davison's definition; where Corollary 4.2's conditions hold there
/// is no fixed mode.
#[test]
fn fixed_modes_match_the_feedback_definition_on_random_systems() {
    let mut g = SplitMix64::new(31);
    let poly = |g: &mut SplitMix64, deg: usize| -> Vec<f64> {
        (0..=deg).map(|_| g.uniform(-2.0, 2.0)).collect()
    };
    let (mut planted, mut none, mut conditions_held) = (0, 0, 0);
    for trial in 0..80 {
        let (n1, n2) = (1 + trial % 2, 1 + (trial / 2) % 2);
        let n = n1 + n2;
        let mut a: Rows = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| poly(&mut g, if i == j { 2 } else { 1 }))
                    .collect()
            })
            .collect();
        let mut b1: Rows = (0..n1).map(|_| vec![poly(&mut g, 1)]).collect();
        let b2: Rows = (0..n2).map(|_| vec![poly(&mut g, 1)]).collect();
        let plant = trial % 2 == 0;
        let lambda = g.uniform(-3.0, 3.0);
        if plant {
            // Multiply agent 1's first state column and B1 by (s - lambda)
            // in agent 1's rows and that column in agent 2's rows.
            let factor = [-lambda, 1.0];
            let times = |p: &[f64]| {
                let lo = low_first(p);
                let mut out = vec![0.0; lo.len() + 1];
                for (i, c) in lo.iter().enumerate() {
                    out[i] += c * factor[0];
                    out[i + 1] += c * factor[1];
                }
                high_first(&out)
            };
            if n1 == 1 {
                for row in a.iter_mut() {
                    row[0] = times(&row[0]);
                }
                b1[0][0] = times(&b1[0][0]);
            } else {
                // Two states for agent 1: plant the factor on all of agent
                // 1's columns and inputs.
                for row in a.iter_mut() {
                    for e in row.iter_mut().take(n1) {
                        *e = times(e);
                    }
                }
                for row in b1.iter_mut() {
                    row[0] = times(&row[0]);
                }
            }
        }
        let r = system(&a, &b1, &b2).unwrap().fixed_modes().unwrap();
        let by_feedback = fixed_by_feedback(&a, &b1, &b2, &r.open_loop, &mut g);
        assert!(
            same_set(&r.modes, &by_feedback),
            "trial {trial}: {:?} vs {by_feedback:?}",
            r.modes
        );
        if plant {
            assert!(
                r.modes
                    .iter()
                    .any(|m| (m - Complex::new(lambda, 0.0)).norm() < 1e-6),
                "trial {trial}"
            );
            planted += 1;
        } else if r.modes.is_empty() {
            none += 1;
        }
        let c = r.conditions;
        if c.subsystem_1 && c.subsystem_2 && c.whole {
            assert!(r.modes.is_empty());
            conditions_held += 1;
        }
    }
    assert_eq!(planted, 40);
    assert!(
        none >= 35 && conditions_held >= 35,
        "{none} {conditions_held}"
    );
}

#[test]
fn bad_systems_are_rejected() {
    let (a, b1, b2) = example_20();
    let kind = |a: &Rows, b1: &Rows, b2: &Rows| {
        system(a, b1, b2)
            .and_then(|s| s.fixed_modes())
            .map(|_| ())
            .map_err(|e| e.kind())
    };
    assert_eq!(kind(&a, &b1, &b2), Ok(()));
    // Ragged A, empty B, not square, NaN coefficient.
    assert_eq!(
        kind(&vec![vec![vec![1.0], vec![2.0]], vec![vec![1.0]]], &b1, &b2),
        Err("invalid_shape")
    );
    assert_eq!(kind(&a, &vec![], &b2), Err("invalid_shape"));
    assert_eq!(
        kind(&vec![vec![vec![1.0], vec![2.0]]], &b1, &b2),
        Err("invalid_shape")
    );
    let mut nan = a.clone();
    nan[1][0] = vec![f64::NAN];
    assert_eq!(kind(&nan, &b1, &b2), Err("non_finite"));
    // Rows that neither add up nor split.
    assert_eq!(
        kind(&a, &vec![vec![vec![1.0]], vec![vec![1.0]]], &b2),
        Err("invalid_shape")
    );
    let both = vec![vec![vec![1.0]], vec![vec![1.0]]];
    assert_eq!(kind(&a, &both, &both), Err("invalid_shape"));
    // det A(s) = s * 1 - s * 1 = 0.
    let singular = vec![
        vec![vec![1.0, 0.0], vec![1.0, 0.0]],
        vec![vec![1.0], vec![1.0]],
    ];
    assert_eq!(kind(&singular, &b1, &b2), Err("singular"));
    // Too many states, too high a degree.
    let big: Rows = (0..11)
        .map(|i| {
            (0..11)
                .map(|j| vec![if i == j { 1.0 } else { 0.0 }])
                .collect()
        })
        .collect();
    assert_eq!(
        kind(&big, &vec![vec![vec![1.0]]; 5], &vec![vec![vec![1.0]]; 6]),
        Err("too_large")
    );
    let mut high = a.clone();
    high[0][0] = vec![1.0; 22];
    assert_eq!(kind(&high, &b1, &b2), Err("too_large"));
    match system(&nan, &b1, &b2) {
        Err(FixedModeError::NonFinite {
            matrix, row, col, ..
        }) => assert_eq!((matrix, row, col), ("A", 1, 0)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_ten_state_system_keeps_every_mode() {
    // A(s) = diag(s + 2i), i = 0..9: det A has degree 10 and roots 0, -2,
    // .., -18, with no cancellation to drop its leading coefficient.
    let a: Rows = (0..10)
        .map(|i| {
            (0..10)
                .map(|j| {
                    if i == j {
                        vec![1.0, 2.0 * i as f64]
                    } else {
                        vec![0.0]
                    }
                })
                .collect()
        })
        .collect();
    let b: Rows = vec![vec![vec![1.0]; 10]; 5];
    let r = system(&a, &b, &b).unwrap().fixed_modes().unwrap();
    let mut roots: Vec<f64> = r.open_loop.iter().map(|z| z.re).collect();
    roots.sort_by(f64::total_cmp);
    assert_eq!(roots.len(), 10);
    for (k, root) in roots.iter().rev().enumerate() {
        assert!((root + 2.0 * k as f64).abs() < 1e-8, "{roots:?}");
    }
    assert!(r.modes.is_empty());
}
