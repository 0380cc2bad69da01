//! Discrete LQR with every closed-loop pole inside a disk (Lee & Lee,
//! "Discrete Optimal Control with Eigenvalue Assigned Inside a Circular
//! Region").
//!
//! For `x(k+1) = A x(k) + B u(k)` and the disk `|z - beta| < alpha`
//! (`alpha > 0`, `alpha + |beta| <= 1`), the gain is the standard discrete
//! LQR gain of the transformed pair `((A - beta I) / alpha, B / alpha)`
//! under the same weights: that gain makes `(A - beta I - B K) / alpha`
//! Schur stable, so every eigenvalue of `A - B K` is `beta + alpha mu` with
//! `|mu| < 1`. `alpha = 1, beta = 0` is the ordinary discrete LQR.
//!
//! The discrete algebraic Riccati equation
//! `X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q` is solved by the
//! structure-preserving doubling algorithm (Chu, Fan & Lin 2005), which
//! converges quadratically to the stabilizing solution; the result carries
//! its own Riccati residual. No kept Rust crate solves the DARE on nalgebra,
//! so it is written here (about forty lines).

use crate::tolerances;
use nalgebra::{Complex, DMatrix, Schur};

/// Why a disk-pole LQR design was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LqrError {
    /// A matrix is empty or its shape does not fit the others.
    #[error("{matrix} is {rows}x{cols}; expected {expected}")]
    Shape {
        /// Which matrix.
        matrix: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
        /// The shape it must have.
        expected: String,
    },
    /// The system is larger than the design handles.
    #[error("{what} is {got}; at most {limit} are supported")]
    TooLarge {
        /// What is too large.
        what: &'static str,
        /// Its size.
        got: usize,
        /// The limit.
        limit: usize,
    },
    /// An entry is NaN or infinite.
    #[error("{matrix}[{row}][{col}] = {value} is not finite")]
    NonFinite {
        /// Which matrix.
        matrix: &'static str,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The entry.
        value: f64,
    },
    /// The disk is not inside the unit disk, or has no interior.
    #[error("the disk |z - beta| < alpha must have alpha > 0 and alpha + |beta| <= 1; got alpha = {alpha}, beta = {beta}")]
    InvalidDisk {
        /// Radius.
        alpha: f64,
        /// Centre (on the real axis).
        beta: f64,
    },
    /// A weight is not symmetric.
    #[error("{matrix} is not symmetric: entries [{row}][{col}] and [{col}][{row}] differ by {difference}")]
    NotSymmetric {
        /// Which weight.
        matrix: &'static str,
        /// Row of the first entry.
        row: usize,
        /// Column of the first entry.
        col: usize,
        /// Their difference.
        difference: f64,
    },
    /// `Q` has a negative eigenvalue or `R` a non-positive one.
    #[error("{matrix} must be {required}; its smallest eigenvalue is {eigenvalue}")]
    Indefinite {
        /// Which weight.
        matrix: &'static str,
        /// What it must be ("positive semidefinite" or "positive definite").
        required: &'static str,
        /// Its smallest eigenvalue.
        eigenvalue: f64,
    },
    /// `(A, B)` is not controllable: `[A - lambda I, B]` loses rank at an
    /// eigenvalue of `A`.
    #[error("(A, B) is not controllable: the mode {re} + {im}i of A cannot be moved (relative smallest singular value of [A - lambda I, B]: {sigma:.1e})")]
    Uncontrollable {
        /// Real part of the mode.
        re: f64,
        /// Imaginary part of the mode.
        im: f64,
        /// `sigma_min([A - lambda I, B])` relative to the pair's norm.
        sigma: f64,
    },
    /// The weights do not observe a mode of the transformed system on or
    /// outside the unit circle, so no optimal gain places it in the disk
    /// (the Riccati equation has no stabilizing solution).
    #[error("no stabilizing solution: Q does not weight a mode that lies outside the disk (closed-loop eigenvalue {re} + {im}i)")]
    NotStabilizing {
        /// Real part of the offending closed-loop eigenvalue.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// Every mode is weighted (`Q` positive definite), yet the computed gain
    /// leaves a pole outside the disk: the transformed system is too badly
    /// scaled for f64 (a small disk far from `A`'s eigenvalues).
    #[error("the design is too ill-conditioned for f64 (||P|| = {p_norm:.1e}): a closed-loop eigenvalue {re} + {im}i is outside the disk; a larger disk or one nearer A's eigenvalues is needed")]
    IllConditioned {
        /// Real part of the offending closed-loop eigenvalue.
        re: f64,
        /// Imaginary part.
        im: f64,
        /// Norm of the Riccati solution found.
        p_norm: f64,
    },
    /// The doubling iteration did not converge or met a singular matrix
    /// (badly scaled data).
    #[error(
        "the Riccati iteration failed after {iterations} steps (relative change {change:.1e})"
    )]
    NotConverged {
        /// Doubling steps taken.
        iterations: usize,
        /// Last relative change of the iterate.
        change: f64,
    },
}

impl LqrError {
    /// Machine-readable kind for error records.
    pub fn kind(&self) -> &'static str {
        match self {
            LqrError::Shape { .. } => "invalid_shape",
            LqrError::TooLarge { .. } => "too_large",
            LqrError::NonFinite { .. } => "non_finite",
            LqrError::InvalidDisk { .. } => "invalid_disk",
            LqrError::NotSymmetric { .. } => "not_symmetric",
            LqrError::Indefinite { .. } => "indefinite_weight",
            LqrError::Uncontrollable { .. } => "uncontrollable",
            LqrError::NotStabilizing { .. } => "not_stabilizing",
            LqrError::IllConditioned { .. } => "ill_conditioned",
            LqrError::NotConverged { .. } => "not_converged",
        }
    }
}

/// A disk-pole LQR design problem.
#[derive(Debug, Clone, PartialEq)]
pub struct DiskLqr {
    /// State matrix (n x n).
    pub a: DMatrix<f64>,
    /// Input matrix (n x m).
    pub b: DMatrix<f64>,
    /// State weight (n x n, symmetric, positive semidefinite).
    pub q: DMatrix<f64>,
    /// Input weight (m x m, symmetric, positive definite).
    pub r: DMatrix<f64>,
    /// Radius of the disk.
    pub alpha: f64,
    /// Centre of the disk on the real axis.
    pub beta: f64,
}

/// A designed gain.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// The gain (m x n): `u = -K x`.
    pub k: DMatrix<f64>,
    /// The stabilizing solution of the transformed system's Riccati equation
    /// (n x n, symmetric): the cost-to-go is `x' P x` in the transformed
    /// problem.
    pub p: DMatrix<f64>,
    /// The eigenvalues of `A - B K`, each inside the disk.
    pub eigenvalues: Vec<Complex<f64>>,
    /// The Riccati residual of the transformed system at `P`
    /// ([`gain_and_residual`]). At rounding level (below `1e-13`) while
    /// `||P|| <= 1e3 ||Q||`; a small disk far from `A`'s eigenvalues makes
    /// the transformed system badly scaled and its Riccati equation
    /// ill-conditioned (`||P||` up to `1e12 ||Q||` on random systems with
    /// `alpha = 0.05 .. 0.3`), with residuals up to about `1e-5`. The
    /// eigenvalues are checked either way.
    pub riccati_residual: f64,
    /// Doubling steps taken.
    pub iterations: usize,
}

/// Most states and most inputs of a design (the controllability test
/// decomposes an `n x (n + m)` matrix at each of `n` eigenvalues).
pub const MAX_DIMENSION: usize = 64;

/// Most doubling steps (the iteration converges quadratically: a few tens
/// at most on well-posed data).
const MAX_DOUBLING: usize = 100;

fn check_finite(matrix: &'static str, m: &DMatrix<f64>) -> Result<(), LqrError> {
    for c in 0..m.ncols() {
        for r in 0..m.nrows() {
            let value = m[(r, c)];
            if !value.is_finite() {
                return Err(LqrError::NonFinite {
                    matrix,
                    row: r,
                    col: c,
                    value,
                });
            }
        }
    }
    Ok(())
}

fn check_shape(
    matrix: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), LqrError> {
    if m.nrows() == rows && m.ncols() == cols && rows > 0 && cols > 0 {
        Ok(())
    } else {
        Err(LqrError::Shape {
            matrix,
            rows: m.nrows(),
            cols: m.ncols(),
            expected: format!("{rows}x{cols}"),
        })
    }
}

/// Checks a weight for symmetry and definiteness (`strict`: positive
/// definite, else semidefinite), relative to its largest entry.
fn check_weight(matrix: &'static str, m: &DMatrix<f64>, strict: bool) -> Result<(), LqrError> {
    let scale = m.amax();
    for r in 0..m.nrows() {
        for c in r + 1..m.ncols() {
            let difference = m[(r, c)] - m[(c, r)];
            if difference.abs() > tolerances::WEIGHT_SYMMETRY * scale {
                return Err(LqrError::NotSymmetric {
                    matrix,
                    row: r,
                    col: c,
                    difference,
                });
            }
        }
    }
    // Scaled to entries of at most 1, so that the decomposition cannot
    // overflow; a zero weight has eigenvalue 0.
    let unit = if scale > 0.0 { scale } else { 1.0 };
    let sym = (m + m.transpose()) * (0.5 / unit);
    let eigenvalue = sym.symmetric_eigenvalues().min() * unit;
    let floor = tolerances::WEIGHT_DEFINITENESS * scale;
    let ok = if strict {
        eigenvalue > floor
    } else {
        eigenvalue >= -floor
    };
    if ok {
        Ok(())
    } else {
        Err(LqrError::Indefinite {
            matrix,
            required: if strict {
                "positive definite"
            } else {
                "positive semidefinite"
            },
            eigenvalue,
        })
    }
}

/// Eigenvalues of a square matrix (Schur form, with an iteration cap: the
/// unlimited form can loop on some inputs).
/// Computed on the matrix scaled to entries of at most 1, so that the
/// decomposition cannot overflow; `None` for non-finite entries or
/// eigenvalues that overflow when scaled back.
pub(crate) fn eigenvalues(m: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let scale = m.amax();
    if scale == 0.0 {
        return Some(vec![Complex::new(0.0, 0.0); m.nrows()]);
    }
    let schur = Schur::try_new(m / scale, f64::EPSILON, 10_000)?;
    let eig: Vec<Complex<f64>> = schur
        .complex_eigenvalues()
        .iter()
        .map(|z| z * scale)
        .collect();
    eig.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(eig)
}

/// Singular values of a complex matrix, computed on it scaled to entries of
/// at most 1 (the SVD of nalgebra panics on a NaN it makes by overflow) and
/// relative to `scale`; `None` for non-finite entries or no convergence.
pub(crate) fn relative_singular_values(m: &DMatrix<Complex<f64>>, scale: f64) -> Option<Vec<f64>> {
    let finite = m.iter().all(|z| z.re.is_finite() && z.im.is_finite());
    if !(scale > 0.0 && scale.is_finite() && finite) {
        return None;
    }
    let top = m
        .iter()
        .fold(0.0f64, |a, z| a.max(z.re.abs()).max(z.im.abs()));
    if top == 0.0 {
        return Some(vec![0.0; m.nrows().min(m.ncols())]);
    }
    // Complex division by a complex top would square it: divide the parts.
    let svd = m
        .map(|z| z.unscale(top))
        .try_svd(false, false, f64::EPSILON, 10_000)?;
    Some(
        svd.singular_values
            .iter()
            .map(|s| s * (top / scale))
            .collect(),
    )
}

/// The PBH test: at every eigenvalue `lambda` of `A`, `[A - lambda I, B]`
/// has full rank (its smallest singular value above
/// [`tolerances::UNCONTROLLABLE`] relative to the pair's norm).
fn check_controllable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<(), LqrError> {
    let n = a.nrows();
    let scale = a.norm().max(b.norm()).max(f64::MIN_POSITIVE);
    let eig = eigenvalues(a).ok_or(LqrError::NotConverged {
        iterations: 0,
        change: f64::NAN,
    })?;
    for lambda in eig {
        let mut m = DMatrix::<Complex<f64>>::zeros(n, n + b.ncols());
        for r in 0..n {
            for c in 0..n {
                m[(r, c)] = Complex::new(a[(r, c)], 0.0);
            }
            m[(r, r)] -= lambda;
            for c in 0..b.ncols() {
                m[(r, n + c)] = Complex::new(b[(r, c)], 0.0);
            }
        }
        let sigma = relative_singular_values(&m, scale)
            .map_or(0.0, |v| v.into_iter().fold(f64::INFINITY, f64::min));
        if !(sigma > tolerances::UNCONTROLLABLE) {
            return Err(LqrError::Uncontrollable {
                re: lambda.re,
                im: lambda.im,
                sigma,
            });
        }
    }
    Ok(())
}

/// The stabilizing solution of `X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q` by
/// the structure-preserving doubling algorithm, and the steps taken.
pub fn solve_dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, usize), LqrError> {
    let n = a.nrows();
    let identity = DMatrix::<f64>::identity(n, n);
    let r_inv = r.clone().try_inverse().ok_or(LqrError::NotConverged {
        iterations: 0,
        change: f64::NAN,
    })?;
    let mut ak = a.clone();
    let mut gk = b * r_inv * b.transpose();
    let mut hk = q.clone();
    let mut change = f64::INFINITY;
    for k in 1..=MAX_DOUBLING {
        let w = &identity + &gk * &hk;
        let lu = w.lu();
        // W^-1 A_k and W^-1 G_k.
        let (Some(wa), Some(wg)) = (lu.solve(&ak), lu.solve(&gk)) else {
            return Err(LqrError::NotConverged {
                iterations: k,
                change,
            });
        };
        let h_next = &hk + ak.transpose() * &hk * &wa;
        let g_next = &gk + &ak * &wg * ak.transpose();
        let a_next = &ak * &wa;
        change = (&h_next - &hk).norm() / h_next.norm().max(f64::MIN_POSITIVE);
        // Keep the iterates symmetric against rounding.
        hk = (&h_next + h_next.transpose()) * 0.5;
        gk = (&g_next + g_next.transpose()) * 0.5;
        ak = a_next;
        if !(hk.iter().all(|x| x.is_finite()) && gk.iter().all(|x| x.is_finite())) {
            return Err(LqrError::NotConverged {
                iterations: k,
                change,
            });
        }
        if change <= tolerances::RICCATI_CHANGE {
            return Ok((hk, k));
        }
    }
    Err(LqrError::NotConverged {
        iterations: MAX_DOUBLING,
        change,
    })
}

/// The LQR gain `K = (R + B'PB)^-1 B'PA` and the relative Riccati residual
/// for a solution `P`: `||A'PA - P - A'PBK + Q||_F` relative to
/// `||Q||_F + ||P||_F + ||A'PA||_F`.
pub fn gain_and_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> Option<(DMatrix<f64>, f64)> {
    let bp = b.transpose() * p;
    let k = (r + &bp * b).lu().solve(&(&bp * a))?;
    let apa = a.transpose() * p * a;
    let res = &apa - p - a.transpose() * p * b * &k + q;
    let scale = q.norm() + p.norm() + apa.norm();
    Some((k, res.norm() / scale.max(f64::MIN_POSITIVE)))
}

impl DiskLqr {
    /// Checks the problem: shapes, finite entries, the disk, the weights and
    /// the controllability of `(A, B)`.
    pub fn validate(&self) -> Result<(), LqrError> {
        let n = self.a.nrows();
        let m = self.b.ncols();
        for (what, got) in [("the number of states", n), ("the number of inputs", m)] {
            if got > MAX_DIMENSION {
                return Err(LqrError::TooLarge {
                    what,
                    got,
                    limit: MAX_DIMENSION,
                });
            }
        }
        check_shape("A", &self.a, n, n)?;
        check_shape("B", &self.b, n, m)?;
        check_shape("Q", &self.q, n, n)?;
        check_shape("R", &self.r, m, m)?;
        for (name, x) in [
            ("A", &self.a),
            ("B", &self.b),
            ("Q", &self.q),
            ("R", &self.r),
        ] {
            check_finite(name, x)?;
        }
        let (alpha, beta) = (self.alpha, self.beta);
        if !(alpha > 0.0 && beta.is_finite() && alpha + beta.abs() <= 1.0) {
            return Err(LqrError::InvalidDisk { alpha, beta });
        }
        check_weight("Q", &self.q, false)?;
        check_weight("R", &self.r, true)?;
        check_controllable(&self.a, &self.b)
    }

    /// Designs the gain: the standard discrete LQR of the transformed pair,
    /// every closed-loop eigenvalue checked to lie inside the disk.
    ///
    /// ```
    /// use nalgebra::DMatrix;
    /// use tangent::servo::lqr::DiskLqr;
    /// // A double integrator sampled at 1 ms, poles inside |z - 0.5| < 0.4.
    /// let h = 1e-3;
    /// let design = DiskLqr {
    ///     a: DMatrix::from_row_slice(2, 2, &[1.0, h, 0.0, 1.0]),
    ///     b: DMatrix::from_row_slice(2, 1, &[0.5 * h * h, h]),
    ///     q: DMatrix::identity(2, 2),
    ///     r: DMatrix::identity(1, 1),
    ///     alpha: 0.4,
    ///     beta: 0.5,
    /// }
    /// .design()
    /// .unwrap();
    /// assert!(design.eigenvalues.iter().all(|z| (z - 0.5).norm() < 0.4));
    /// assert!(design.riccati_residual < 1e-12);
    /// ```
    pub fn design(&self) -> Result<Design, LqrError> {
        self.validate()?;
        let n = self.a.nrows();
        let identity = DMatrix::<f64>::identity(n, n);
        let at = (&self.a - &identity * self.beta) / self.alpha;
        let bt = &self.b / self.alpha;
        let (p, iterations) = solve_dare(&at, &bt, &self.q, &self.r)?;
        let (k, riccati_residual) =
            gain_and_residual(&at, &bt, &self.q, &self.r, &p).ok_or(LqrError::NotConverged {
                iterations,
                change: f64::NAN,
            })?;
        let closed = &self.a - &self.b * &k;
        let eigenvalues = eigenvalues(&closed).ok_or(LqrError::NotConverged {
            iterations,
            change: f64::NAN,
        })?;
        if let Some(z) = eigenvalues
            .iter()
            .find(|z| !((*z - self.beta).norm() < self.alpha))
        {
            let q_definite = check_weight("Q", &self.q, true).is_ok();
            return Err(if q_definite {
                LqrError::IllConditioned {
                    re: z.re,
                    im: z.im,
                    p_norm: p.norm(),
                }
            } else {
                LqrError::NotStabilizing { re: z.re, im: z.im }
            });
        }
        Ok(Design {
            k,
            p,
            eigenvalues,
            riccati_residual,
            iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_riccati_has_its_closed_form() {
        // x+ = 2x + u, Q = R = 1: X = 4X - 4X^2/(1 + X) + 1, X^2 - 4X - 1 = 0.
        let one = DMatrix::from_element(1, 1, 1.0);
        let a = DMatrix::from_element(1, 1, 2.0);
        let (x, _) = solve_dare(&a, &one, &one, &one).unwrap();
        assert!((x[(0, 0)] - (2.0 + 5f64.sqrt())).abs() < 1e-13);
    }
}
