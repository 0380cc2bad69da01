//! LU factorization with partial pivoting of a 6x6 matrix, for the square
//! Jacobians of six-joint arms, which are factored once per trajectory
//! sample. nalgebra's generic LU works through matrix views and costs about
//! 1600 instructions for a 6x6 matrix; this fixed-size one about a fifth.

use nalgebra::{Matrix6, Vector6};

/// `P A = L U` of a 6x6 matrix (`L` unit lower, stored with `U` in one
/// array; `perm[i]` is the row of `A` in row `i`).
#[derive(Debug, Clone, Copy)]
pub struct Lu6 {
    lu: [[f64; 6]; 6],
    perm: [usize; 6],
}

impl Lu6 {
    /// Factors `a`; `None` when a pivot is zero or not finite (singular in
    /// floating point).
    pub fn new(a: &Matrix6<f64>) -> Option<Lu6> {
        let mut lu = [[0.0; 6]; 6];
        for (i, row) in lu.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = a[(i, j)];
            }
        }
        let mut perm = [0, 1, 2, 3, 4, 5];
        for k in 0..6 {
            let mut p = k;
            let mut best = lu[k][k].abs();
            for (i, row) in lu.iter().enumerate().skip(k + 1) {
                if row[k].abs() > best {
                    best = row[k].abs();
                    p = i;
                }
            }
            let pivot = lu[p][k];
            if !(pivot != 0.0 && pivot.is_finite()) {
                return None;
            }
            lu.swap(k, p);
            perm.swap(k, p);
            let inv = 1.0 / pivot;
            let (top, bottom) = lu.split_at_mut(k + 1);
            let pivot_row = &top[k];
            for row in bottom.iter_mut() {
                let f = row[k] * inv;
                row[k] = f;
                for (x, &pk) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                    *x -= f * pk;
                }
            }
        }
        Some(Lu6 { lu, perm })
    }

    /// Solves `A x = b`.
    pub fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let mut x = [0.0; 6];
        for i in 0..6 {
            let row = &self.lu[i];
            let dot: f64 = row[..i].iter().zip(&x[..i]).map(|(l, v)| l * v).sum();
            x[i] = b[self.perm[i]] - dot;
        }
        for i in (0..6).rev() {
            let row = &self.lu[i];
            let dot: f64 = row[i + 1..]
                .iter()
                .zip(&x[i + 1..])
                .map(|(u, v)| u * v)
                .sum();
            x[i] = (x[i] - dot) / row[i];
        }
        Vector6::from(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_like_nalgebra_and_detects_singular_matrices() {
        let mut g = crate::rng::SplitMix64::new(3);
        for _ in 0..200 {
            let a = Matrix6::from_fn(|_, _| g.uniform(-1.0, 1.0));
            let b = Vector6::from_fn(|_, _| g.uniform(-1.0, 1.0));
            let x = Lu6::new(&a).unwrap().solve(&b);
            let r = a * x - b;
            let want = a.lu().solve(&b).unwrap();
            assert!(r.norm() < 1e-12 * (1.0 + x.norm()), "{r}");
            assert!((x - want).norm() < 1e-10 * (1.0 + x.norm()));
        }
        let mut s = Matrix6::identity();
        s.set_row(3, &s.row(2).clone_owned());
        assert!(Lu6::new(&s).is_none());
        let mut n = Matrix6::identity();
        n[(0, 0)] = f64::NAN;
        assert!(Lu6::new(&n).is_none());
    }
}
