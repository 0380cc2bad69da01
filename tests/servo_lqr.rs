//! Disk-pole discrete LQR (`tangent::servo::lqr`): the standard LQR
//! reproduced against Riccati iteration, every pole inside the disk on
//! random systems, and the rejected designs.

use nalgebra::DMatrix;
use tangent::rng::SplitMix64;
use tangent::servo::lqr::{gain_and_residual, DiskLqr, LqrError};

fn random(g: &mut SplitMix64, r: usize, c: usize, scale: f64) -> DMatrix<f64> {
    DMatrix::from_fn(r, c, |_, _| g.uniform(-scale, scale))
}

/// A random system (possibly unstable), positive definite weights.
fn system(g: &mut SplitMix64, n: usize, m: usize) -> DiskLqr {
    let l = random(g, n, n, 1.0);
    let lr = random(g, m, m, 1.0);
    DiskLqr {
        a: random(g, n, n, 0.8),
        b: random(g, n, m, 1.0),
        q: &l * l.transpose() + DMatrix::identity(n, n) * 0.1,
        r: &lr * lr.transpose() + DMatrix::identity(m, m) * 0.1,
        alpha: 1.0,
        beta: 0.0,
    }
}

/// The standard DLQR by value iteration `X <- Q + A'XA - A'XB (R + B'XB)^-1
/// B'XA` from `X = Q` until it stops changing: an independent computation
/// (linear convergence, no doubling).
fn riccati_iteration(d: &DiskLqr) -> DMatrix<f64> {
    let (a, b, q, r) = (&d.a, &d.b, &d.q, &d.r);
    let mut x = q.clone();
    for _ in 0..100_000 {
        let bx = b.transpose() * &x;
        let k = (r + &bx * b).lu().solve(&(&bx * a)).unwrap();
        let next = q + a.transpose() * &x * a - a.transpose() * &x * b * k;
        let next = (&next + next.transpose()) * 0.5;
        let change = (&next - &x).norm() / next.norm();
        x = next;
        if change < 1e-15 {
            return x;
        }
    }
    panic!("Riccati iteration did not converge");
}

#[test]
fn alpha_one_beta_zero_is_the_standard_discrete_lqr() {
    let mut g = SplitMix64::new(21);
    for trial in 0..60 {
        let (n, m) = (2 + trial % 4, 1 + trial % 2);
        let d = system(&mut g, n, m);
        let design = d.design().unwrap();
        let x = riccati_iteration(&d);
        let (k, residual) = gain_and_residual(&d.a, &d.b, &d.q, &d.r, &x).unwrap();
        assert!(residual < 1e-13);
        let dp = (&design.p - &x).norm() / x.norm();
        let dk = (&design.k - &k).norm() / k.norm().max(1e-300);
        assert!(
            dp < 1e-11 && dk < 1e-10,
            "trial {trial}: P off by {dp}, K by {dk}"
        );
        assert!(
            design.riccati_residual < 1e-12,
            "{}",
            design.riccati_residual
        );
        assert!(design.eigenvalues.iter().all(|z| z.norm() < 1.0));
    }
}

#[test]
fn every_pole_lies_inside_the_disk() {
    let mut g = SplitMix64::new(22);
    let disks = [
        (0.5, 0.0),
        (0.3, 0.6),
        (0.2, -0.5),
        (0.25, 0.7),
        (0.9, 0.1),
        (0.1, 0.0),
    ];
    let mut checked = 0;
    for trial in 0..120 {
        let (n, m) = (2 + trial % 5, 1 + trial % 3);
        let mut d = system(&mut g, n, m);
        (d.alpha, d.beta) = disks[trial % disks.len()];
        let design = d
            .design()
            .unwrap_or_else(|e| panic!("trial {trial} disk {:?}: {e}", (d.alpha, d.beta)));
        assert_eq!(design.eigenvalues.len(), n);
        for z in &design.eigenvalues {
            assert!(
                (z - d.beta).norm() < d.alpha,
                "trial {trial}: {z} outside |z - {}| < {}",
                d.beta,
                d.alpha
            );
        }
        // Independently: the eigenvalues of A - BK from the gain returned.
        let closed = &d.a - &d.b * &design.k;
        let eig = closed.complex_eigenvalues();
        assert!(eig.iter().all(|z| (z - d.beta).norm() < d.alpha));
        // The residual reported is the one of the P returned.
        let n_ = d.a.nrows();
        let at = (&d.a - DMatrix::<f64>::identity(n_, n_) * d.beta) / d.alpha;
        let bt = &d.b / d.alpha;
        let (_, res) = gain_and_residual(&at, &bt, &d.q, &d.r, &design.p).unwrap();
        assert_eq!(res, design.riccati_residual);
        // Rounding level while |P| is moderate; small disks far from A's
        // eigenvalues make the transformed problem badly scaled (|P| / |Q| up
        // to 1e12 here) and its Riccati equation ill-conditioned, with
        // residuals up to 4.5e-6 on these 120 systems.
        let limit = if design.p.norm() <= 1e3 * d.q.norm() {
            1e-13
        } else {
            1e-5
        };
        assert!(
            design.riccati_residual < limit,
            "trial {trial} disk {:?}: residual {} after {} steps, |P| {:.2e}",
            (d.alpha, d.beta),
            design.riccati_residual,
            design.iterations,
            design.p.norm()
        );
        checked += 1;
    }
    assert_eq!(checked, 120);
}

#[test]
fn extreme_disks_are_designed_or_refused_never_wrong() {
    // alpha = 0.05 at 0.9, random A with eigenvalues up to about 1.5 away:
    // the transformed system's eigenvalues reach 40, |P| up to 1e17.
    let mut g = SplitMix64::new(23);
    let (mut designed, mut refused) = (0, 0);
    for trial in 0..60 {
        let mut d = system(&mut g, 2 + trial % 5, 1 + trial % 3);
        (d.alpha, d.beta) = (0.05, 0.9);
        match d.design() {
            Ok(design) => {
                let closed = &d.a - &d.b * &design.k;
                assert!(closed
                    .complex_eigenvalues()
                    .iter()
                    .all(|z| (z - 0.9).norm() < 0.05));
                designed += 1;
            }
            Err(LqrError::IllConditioned { .. }) => refused += 1,
            Err(e) => panic!("trial {trial}: {e}"),
        }
    }
    assert!(designed > 40, "{designed} designed, {refused} refused");
}

#[test]
fn the_disk_moves_poles_the_standard_design_leaves_outside() {
    // A double integrator at 1 ms: the standard LQR leaves its poles near 1.
    let h = 1e-3;
    let mut d = DiskLqr {
        a: DMatrix::from_row_slice(2, 2, &[1.0, h, 0.0, 1.0]),
        b: DMatrix::from_row_slice(2, 1, &[0.5 * h * h, h]),
        q: DMatrix::identity(2, 2),
        r: DMatrix::identity(1, 1),
        alpha: 1.0,
        beta: 0.0,
    };
    let standard = d.design().unwrap();
    assert!(standard.eigenvalues.iter().all(|z| (z - 0.5).norm() > 0.3));
    (d.alpha, d.beta) = (0.3, 0.5);
    let disk = d.design().unwrap();
    assert!(disk.eigenvalues.iter().all(|z| (z - 0.5).norm() < 0.3));
}

#[test]
fn bad_designs_are_rejected() {
    let good = DiskLqr {
        a: DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]),
        b: DMatrix::from_row_slice(2, 1, &[0.005, 0.1]),
        q: DMatrix::identity(2, 2),
        r: DMatrix::identity(1, 1),
        alpha: 0.5,
        beta: 0.2,
    };
    assert!(good.design().is_ok());
    let kind = |change: &dyn Fn(&mut DiskLqr)| {
        let mut d = good.clone();
        change(&mut d);
        d.design().map(|_| ()).map_err(|e| e.kind())
    };
    assert_eq!(kind(&|d| d.alpha = 0.9), Err("invalid_disk"));
    assert_eq!(kind(&|d| d.alpha = 0.0), Err("invalid_disk"));
    assert_eq!(kind(&|d| d.alpha = f64::NAN), Err("invalid_disk"));
    assert_eq!(kind(&|d| d.beta = -0.6), Err("invalid_disk"));
    assert_eq!(kind(&|d| d.q[(0, 1)] = 0.5), Err("not_symmetric"));
    assert_eq!(kind(&|d| d.q[(1, 1)] = -0.5), Err("indefinite_weight"));
    assert_eq!(kind(&|d| d.r[(0, 0)] = 0.0), Err("indefinite_weight"));
    assert_eq!(kind(&|d| d.a[(1, 0)] = f64::INFINITY), Err("non_finite"));
    assert_eq!(kind(&|d| d.b = DMatrix::zeros(3, 1)), Err("invalid_shape"));
    assert_eq!(
        kind(&|d| d.r = DMatrix::identity(2, 2)),
        Err("invalid_shape")
    );
    assert_eq!(kind(&|d| d.a = DMatrix::zeros(0, 0)), Err("invalid_shape"));
    assert_eq!(
        kind(&|d| {
            d.a = DMatrix::identity(65, 65);
            d.q = DMatrix::identity(65, 65);
            d.b = DMatrix::identity(65, 1);
        }),
        Err("too_large")
    );
    // Uncontrollable: the input reaches neither state of a diagonal system's
    // second mode.
    let uncontrollable = |d: &mut DiskLqr| {
        d.a = DMatrix::from_row_slice(2, 2, &[0.9, 0.0, 0.0, 1.2]);
        d.b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
    };
    assert_eq!(kind(&uncontrollable), Err("uncontrollable"));
    let mut d = good.clone();
    uncontrollable(&mut d);
    match d.design() {
        Err(LqrError::Uncontrollable { re, im, .. }) => assert_eq!((re, im), (1.2, 0.0)),
        other => panic!("{other:?}"),
    }
    // The double integrator's Jordan block at 1 with the input on the
    // position only is uncontrollable, computed eigenvalue and all.
    assert_eq!(
        kind(&|d| d.b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0])),
        Err("uncontrollable")
    );
    // Q = 0 weights nothing: the optimal gain is zero and the unstable mode
    // of the transformed system stays outside the disk.
    assert_eq!(
        kind(&|d| d.q = DMatrix::zeros(2, 2)),
        Err("not_stabilizing")
    );
}
