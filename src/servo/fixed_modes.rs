//! Decentralized fixed modes of two-agent systems in differential operator
//! form, `A(s) x = B1(s) u1 + B2(s) u2`, where agent `i` measures its own
//! states `x_i` and drives its own inputs `u_i` (the setting of Corollary
//! 4.2 of the fixed-modes paper on the Feng & Krogh journal page).
//!
//! With `A = [[A11, A12], [A21, A22]]` partitioned by the agents' states:
//!
//! * **Corollary 4.2**: if `(A11, B1)` and `(A22, B2)` are controllable and
//!   `(A, diag(B1, B2))` is controllable, there are no decentralized fixed
//!   modes. A pair `(M(s), N(s))` is controllable when `[M(s) N(s)]` has full
//!   row rank at every complex `s` (left coprimeness), which only needs
//!   checking at the roots of a nonzero maximal minor.
//! * **The fixed modes themselves**, where a condition fails: `lambda` is a
//!   fixed mode when a partition of the agents loses rank there (the
//!   frequency-domain test of Anderson & Clements, carried to operator
//!   form): `[A B](lambda)` below `n` (no controller moves it), or
//!   `[[A11, B1], [A21, 0]](lambda)` below `n1` (agent 1's states cannot be
//!   reached from `u1` nor seen by agent 2), or `[[A12, 0], [A22, B2]]`
//!   below `n2`. Every fixed mode is a root of `det A(s)` that no
//!   decentralized feedback `u_i = K_i x_i` moves.

use crate::tolerances;
use nalgebra::{Complex, DMatrix};

/// Why a fixed-mode test was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FixedModeError {
    /// A matrix is empty, ragged, or does not fit the others.
    #[error("{matrix}: {message}")]
    Shape {
        /// Which matrix.
        matrix: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A coefficient is NaN or infinite.
    #[error("{matrix}[{row}][{col}] has a coefficient {value} that is not finite")]
    NonFinite {
        /// Which matrix.
        matrix: &'static str,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The coefficient.
        value: f64,
    },
    /// The system is larger than this test handles.
    #[error("{what} is {got}; at most {limit} are supported")]
    TooLarge {
        /// What is too large.
        what: &'static str,
        /// Its size.
        got: usize,
        /// The limit.
        limit: usize,
    },
    /// `det A(s)` is the zero polynomial: not a system in differential
    /// operator form (its motion is not determined by its inputs).
    #[error("det A(s) is identically zero: A(s) must be nonsingular")]
    SingularA,
    /// A root finding did not converge (badly scaled coefficients).
    #[error("the roots of a degree-{degree} polynomial could not be computed")]
    Roots {
        /// The polynomial's degree.
        degree: usize,
    },
}

impl FixedModeError {
    /// Machine-readable kind for error records.
    pub fn kind(&self) -> &'static str {
        match self {
            FixedModeError::Shape { .. } => "invalid_shape",
            FixedModeError::NonFinite { .. } => "non_finite",
            FixedModeError::TooLarge { .. } => "too_large",
            FixedModeError::SingularA => "singular",
            FixedModeError::Roots { .. } => "not_converged",
        }
    }
}

/// Most states, inputs per agent, and polynomial degree handled.
pub const MAX_STATES: usize = 10;
/// Most inputs per agent.
pub const MAX_INPUTS: usize = 10;
/// Highest degree of an entry.
pub const MAX_DEGREE: usize = 20;

/// A real polynomial, coefficients from the constant term up.
#[derive(Debug, Clone, PartialEq)]
pub struct Poly(pub Vec<f64>);

impl Poly {
    /// From coefficients highest degree first (the input format).
    pub fn from_highest_first(c: &[f64]) -> Poly {
        Poly(c.iter().rev().copied().collect()).trimmed()
    }

    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly(Vec::new())
    }

    /// Without exactly zero leading coefficients.
    fn trimmed(mut self) -> Poly {
        while self.0.last() == Some(&0.0) {
            self.0.pop();
        }
        self
    }

    /// `true` for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.0.is_empty()
    }

    /// Degree (0 for constants and for zero).
    pub fn degree(&self) -> usize {
        self.0.len().saturating_sub(1)
    }

    /// Value at a complex point (Horner).
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        self.0
            .iter()
            .rev()
            .fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
    }

    fn mul(&self, o: &Poly) -> Poly {
        if self.is_zero() || o.is_zero() {
            return Poly::zero();
        }
        let mut out = vec![0.0; self.0.len() + o.0.len() - 1];
        for (i, a) in self.0.iter().enumerate() {
            for (j, b) in o.0.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Poly(out).trimmed()
    }

    fn add_scaled(&mut self, o: &Poly, k: f64) {
        if self.0.len() < o.0.len() {
            self.0.resize(o.0.len(), 0.0);
        }
        for (a, b) in self.0.iter_mut().zip(&o.0) {
            *a += k * b;
        }
    }

    /// The polynomial of the coefficients' absolute values.
    fn abs(&self) -> Poly {
        Poly(self.0.iter().map(|c| c.abs()).collect())
    }

    /// The roots (companion matrix eigenvalues).
    pub fn roots(&self) -> Result<Vec<Complex<f64>>, FixedModeError> {
        let d = self.degree();
        if self.is_zero() || d == 0 {
            return Ok(Vec::new());
        }
        let lead = self.0[d];
        let mut c = DMatrix::<f64>::zeros(d, d);
        for i in 1..d {
            c[(i, i - 1)] = 1.0;
        }
        for i in 0..d {
            c[(i, d - 1)] = -self.0[i] / lead;
        }
        // Francis QR on the companion matrix can stall on roots of equal
        // modulus (s^4 + 0.1 s^2 + 0.916); the transposed companion, then
        // the Aberth-Ehrlich iteration on the polynomial itself, take over.
        super::lqr::eigenvalues(&c)
            .or_else(|| super::lqr::eigenvalues(&c.transpose()))
            .or_else(|| self.aberth())
            .ok_or(FixedModeError::Roots { degree: d })
    }

    /// The roots by the Aberth-Ehrlich iteration (simultaneous Newton with
    /// the other roots' repulsion), from points on a circle of the roots'
    /// Cauchy bound; `None` unless every root's Newton step has become
    /// negligible.
    fn aberth(&self) -> Option<Vec<Complex<f64>>> {
        let d = self.degree();
        let lead = self.0[d];
        let bound = 1.0
            + self.0[..d]
                .iter()
                .fold(0.0f64, |m, c| m.max((c / lead).abs()));
        if !bound.is_finite() {
            return None;
        }
        let deriv = Poly(
            self.0
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, c)| k as f64 * c)
                .collect(),
        );
        let mut z: Vec<Complex<f64>> = (0..d)
            .map(|k| {
                Complex::from_polar(bound, (k as f64 + 0.25) * std::f64::consts::TAU / d as f64)
            })
            .collect();
        for _ in 0..500 {
            let mut largest = 0.0f64;
            for k in 0..d {
                let ratio = self.eval(z[k]) / deriv.eval(z[k]);
                let repulsion: Complex<f64> = (0..d)
                    .filter(|&j| j != k)
                    .map(|j| Complex::new(1.0, 0.0) / (z[k] - z[j]))
                    .sum();
                let step = ratio / (Complex::new(1.0, 0.0) - ratio * repulsion);
                if step.re.is_finite() && step.im.is_finite() {
                    z[k] -= step;
                    largest = largest.max(step.norm() / (1.0 + z[k].norm()));
                }
            }
            if largest < 4.0 * f64::EPSILON {
                return Some(z);
            }
        }
        None
    }
}

/// A matrix of polynomials (row-major).
#[derive(Debug, Clone, PartialEq)]
pub struct PolyMatrix {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Entries, row-major.
    pub entries: Vec<Poly>,
}

impl PolyMatrix {
    /// A matrix from rows of coefficient lists (highest degree first).
    pub fn from_rows(matrix: &'static str, rows: &[Vec<Vec<f64>>]) -> Result<Self, FixedModeError> {
        let r = rows.len();
        let c = rows.first().map_or(0, Vec::len);
        if r == 0 || c == 0 {
            return Err(FixedModeError::Shape {
                matrix,
                message: "is empty".into(),
            });
        }
        let mut entries = Vec::with_capacity(r * c);
        for (i, row) in rows.iter().enumerate() {
            if row.len() != c {
                return Err(FixedModeError::Shape {
                    matrix,
                    message: format!("row {i} has {} entries, row 0 has {c}", row.len()),
                });
            }
            for (j, coef) in row.iter().enumerate() {
                if let Some(&value) = coef.iter().find(|x| !x.is_finite()) {
                    return Err(FixedModeError::NonFinite {
                        matrix,
                        row: i,
                        col: j,
                        value,
                    });
                }
                let p = Poly::from_highest_first(coef);
                if p.degree() > MAX_DEGREE {
                    return Err(FixedModeError::TooLarge {
                        what: "the degree of an entry",
                        got: p.degree(),
                        limit: MAX_DEGREE,
                    });
                }
                entries.push(p);
            }
        }
        Ok(PolyMatrix {
            rows: r,
            cols: c,
            entries,
        })
    }

    /// Entry `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> &Poly {
        &self.entries[i * self.cols + j]
    }

    /// A zero matrix.
    fn zeros(rows: usize, cols: usize) -> PolyMatrix {
        PolyMatrix {
            rows,
            cols,
            entries: vec![Poly::zero(); rows * cols],
        }
    }

    /// The block of rows `r0..r1`, columns `c0..c1`.
    fn block(&self, r0: usize, r1: usize, c0: usize, c1: usize) -> PolyMatrix {
        let mut out = PolyMatrix::zeros(r1 - r0, c1 - c0);
        for i in r0..r1 {
            for j in c0..c1 {
                out.entries[(i - r0) * (c1 - c0) + (j - c0)] = self.at(i, j).clone();
            }
        }
        out
    }

    /// `[[a, b], [c, d]]` from blocks of matching sizes.
    fn join(a: &PolyMatrix, b: &PolyMatrix, c: &PolyMatrix, d: &PolyMatrix) -> PolyMatrix {
        let (rows, cols) = (a.rows + c.rows, a.cols + b.cols);
        let mut out = PolyMatrix::zeros(rows, cols);
        for (m, r0, c0) in [
            (a, 0, 0),
            (b, 0, a.cols),
            (c, a.rows, 0),
            (d, a.rows, a.cols),
        ] {
            for i in 0..m.rows {
                for j in 0..m.cols {
                    out.entries[(r0 + i) * cols + c0 + j] = m.at(i, j).clone();
                }
            }
        }
        out
    }

    /// The complex matrix at `s`.
    pub fn eval(&self, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        DMatrix::from_fn(self.rows, self.cols, |i, j| self.at(i, j).eval(s))
    }

    /// The determinant of a square matrix (`None` if it is not square).
    pub fn det(&self) -> Option<Poly> {
        (self.rows == self.cols).then(|| self.minor(&(0..self.cols).collect::<Vec<_>>()))
    }

    /// Determinant of the square submatrix on `cols` (all rows), by
    /// expansion along the rows with the minors of each column subset
    /// computed once. Alongside, the same expansion in absolute values
    /// bounds each coefficient's terms: leading coefficients below
    /// [`tolerances::POLY_CANCELLATION`] of their terms are rounding left by
    /// cancellation, and dropped.
    fn minor(&self, cols: &[usize]) -> Poly {
        let n = cols.len();
        type Memo = std::collections::HashMap<usize, (Poly, Poly)>;
        // det of rows k.. on the column subset `mask` (bits index `cols`),
        // and the expansion's absolute terms.
        fn rec(
            m: &PolyMatrix,
            cols: &[usize],
            k: usize,
            mask: usize,
            memo: &mut Memo,
        ) -> (Poly, Poly) {
            if k == cols.len() {
                return (Poly(vec![1.0]), Poly(vec![1.0]));
            }
            if let Some(p) = memo.get(&mask) {
                return p.clone();
            }
            let (mut out, mut size) = (Poly::zero(), Poly::zero());
            let mut sign = 1.0;
            for (bit, &c) in cols.iter().enumerate() {
                if mask & (1 << bit) == 0 {
                    continue;
                }
                let e = m.at(k, c);
                if !e.is_zero() {
                    let (sub, sub_size) = rec(m, cols, k + 1, mask & !(1 << bit), memo);
                    out.add_scaled(&e.mul(&sub), sign);
                    size.add_scaled(&e.abs().mul(&sub_size), 1.0);
                }
                sign = -sign;
            }
            let result = (out, size);
            memo.insert(mask, result.clone());
            result
        }
        let mut memo = Memo::new();
        let (mut det, size) = rec(self, cols, 0, (1 << n) - 1, &mut memo);
        while let Some(&c) = det.0.last() {
            let terms = size.0.get(det.0.len() - 1).copied().unwrap_or(0.0);
            if c == 0.0 || c.abs() <= tolerances::POLY_CANCELLATION * terms {
                det.0.pop();
            } else {
                break;
            }
        }
        det
    }

    /// Numerical rank of the complex matrix at `s`: its singular values
    /// above [`tolerances::FIXED_MODE_RANK`] of the size its entries'
    /// terms have there (`max over entries of sum |c_k| |s|^k`; relative to
    /// the value's own largest singular value a matrix that vanishes at `s`
    /// would look full rank).
    fn rank_at(&self, s: Complex<f64>) -> usize {
        let r = s.norm();
        let size = self.entries.iter().fold(0.0f64, |m, p| {
            m.max(p.0.iter().rev().fold(0.0, |acc, c| acc * r + c.abs()))
        });
        super::lqr::relative_singular_values(&self.eval(s), size).map_or(0, |sv| {
            sv.iter()
                .filter(|&&x| x > tolerances::FIXED_MODE_RANK)
                .count()
        })
    }

    /// Full row rank at `s`.
    fn full_row_rank_at(&self, s: Complex<f64>) -> bool {
        self.rank_at(s) == self.rows
    }

    /// Whether this (wide) matrix has full row rank at every complex `s`:
    /// at a generic point, and at every root of its first nonzero maximal
    /// minor (the only points where the rank can drop).
    fn full_rank_everywhere(&self) -> Result<bool, FixedModeError> {
        let r = self.rows;
        // Generic rank, at a point no structured example sits on.
        if self.cols < r || !self.full_row_rank_at(Complex::new(0.618_034, 0.577_215)) {
            return Ok(false);
        }
        // The first nonzero maximal minor in column order (the leading
        // square block's determinant when it is nonzero).
        let mut cols: Vec<usize> = (0..r).collect();
        let mut tried = 0;
        let minor = loop {
            let m = self.minor(&cols);
            if !m.is_zero() {
                break m;
            }
            tried += 1;
            // Next combination of r columns.
            let mut i = r;
            while i > 0 && cols[i - 1] == self.cols - r + i - 1 {
                i -= 1;
            }
            if i == 0 || tried >= MAX_MINORS {
                return Err(FixedModeError::TooLarge {
                    what: "the maximal minors searched for a nonzero one",
                    got: tried,
                    limit: MAX_MINORS,
                });
            }
            cols[i - 1] += 1;
            for k in i..r {
                cols[k] = cols[k - 1] + 1;
            }
        };
        Ok(minor.roots()?.into_iter().all(|s| self.full_row_rank_at(s)))
    }
}

/// Most maximal minors [`PolyMatrix::full_rank_everywhere`] evaluates before giving up
/// (the matrix has full rank at a generic point, so some minor is nonzero;
/// structured zeros can hide it behind many).
const MAX_MINORS: usize = 4096;

/// A two-agent system `A(s) x = B1(s) u1 + B2(s) u2`, with `B1` the
/// `n1 x m1` block of agent 1 (its states first) and `B2` the `n2 x m2`
/// block of agent 2, `n1 + n2 = n`.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoAgents {
    /// `A(s)` (n x n).
    pub a: PolyMatrix,
    /// `B1(s)` (n1 x m1).
    pub b1: PolyMatrix,
    /// `B2(s)` (n2 x m2).
    pub b2: PolyMatrix,
}

/// Corollary 4.2's three conditions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Conditions {
    /// `(A11, B1)` controllable.
    pub subsystem_1: bool,
    /// `(A22, B2)` controllable.
    pub subsystem_2: bool,
    /// `(A, diag(B1, B2))` controllable.
    pub whole: bool,
}

/// The result of the test.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedModes {
    /// The decentralized fixed modes, sorted by real then imaginary part
    /// (empty when Corollary 4.2's conditions hold).
    pub modes: Vec<Complex<f64>>,
    /// Corollary 4.2's conditions.
    pub conditions: Conditions,
    /// The roots of `det A(s)`: the open-loop modes.
    pub open_loop: Vec<Complex<f64>>,
}

impl TwoAgents {
    /// The system from `A` and the agents' blocks; also accepts `B1` and
    /// `B2` given with all `n` rows (as in the paper's example (20)), where
    /// the rows of the other agent are zero, and splits them.
    pub fn new(a: PolyMatrix, b1: PolyMatrix, b2: PolyMatrix) -> Result<Self, FixedModeError> {
        let n = a.rows;
        if a.cols != n {
            return Err(FixedModeError::Shape {
                matrix: "A",
                message: format!("is {}x{}; it must be square", a.rows, a.cols),
            });
        }
        if n > MAX_STATES {
            return Err(FixedModeError::TooLarge {
                what: "the number of states",
                got: n,
                limit: MAX_STATES,
            });
        }
        for (name, b) in [("B1", &b1), ("B2", &b2)] {
            if b.cols > MAX_INPUTS {
                return Err(FixedModeError::TooLarge {
                    what: if name == "B1" {
                        "agent 1's inputs"
                    } else {
                        "agent 2's inputs"
                    },
                    got: b.cols,
                    limit: MAX_INPUTS,
                });
            }
        }
        if b1.rows + b2.rows == n && b1.rows > 0 && b2.rows > 0 {
            return Ok(TwoAgents { a, b1, b2 });
        }
        if b1.rows == n && b2.rows == n {
            // Full height: agent 1's states are the leading rows where B2 is
            // zero and B1 is zero after them.
            let zero_rows = |b: &PolyMatrix, r: std::ops::Range<usize>| {
                r.into_iter()
                    .all(|i| (0..b.cols).all(|j| b.at(i, j).is_zero()))
            };
            let splits: Vec<usize> = (1..n)
                .filter(|&n1| zero_rows(&b1, n1..n) && zero_rows(&b2, 0..n1))
                .collect();
            if let [n1] = splits[..] {
                return Ok(TwoAgents {
                    b1: b1.block(0, n1, 0, b1.cols),
                    b2: b2.block(n1, n, 0, b2.cols),
                    a,
                });
            }
            return Err(FixedModeError::Shape {
                matrix: "B1, B2",
                message: format!(
                    "given with all {n} rows, they must split the states in one way (B1 zero below agent 1's rows, B2 zero above agent 2's); {} ways fit",
                    splits.len()
                ),
            });
        }
        Err(FixedModeError::Shape {
            matrix: "B1, B2",
            message: format!(
                "have {} and {} rows; they must be the agents' blocks (rows adding up to A's {n}) or both have {n} rows",
                b1.rows, b2.rows
            ),
        })
    }

    /// Corollary 4.2's conditions and the fixed modes.
    ///
    /// ```
    /// use tangent::servo::fixed_modes::{PolyMatrix, TwoAgents};
    /// // The paper's example (20): no fixed modes.
    /// let a = PolyMatrix::from_rows("A", &[
    ///     vec![vec![1.0, 0.0, -1.0], vec![2.0]],
    ///     vec![vec![-3.0], vec![1.0, -4.0]],
    /// ]).unwrap();
    /// let b1 = PolyMatrix::from_rows("B1", &[vec![vec![1.0, 11.0]]]).unwrap();
    /// let b2 = PolyMatrix::from_rows("B2", &[vec![vec![1.0, -5.0]]]).unwrap();
    /// let r = TwoAgents::new(a, b1, b2).unwrap().fixed_modes().unwrap();
    /// assert!(r.conditions.subsystem_1 && r.conditions.subsystem_2 && r.conditions.whole);
    /// assert!(r.modes.is_empty());
    /// ```
    pub fn fixed_modes(&self) -> Result<FixedModes, FixedModeError> {
        let n = self.a.rows;
        let n1 = self.b1.rows;
        let all: Vec<usize> = (0..n).collect();
        let det = self.a.minor(&all);
        if det.is_zero() {
            return Err(FixedModeError::SingularA);
        }
        let open_loop = det.roots()?;
        let a11 = self.a.block(0, n1, 0, n1);
        let a12 = self.a.block(0, n1, n1, n);
        let a21 = self.a.block(n1, n, 0, n1);
        let a22 = self.a.block(n1, n, n1, n);
        let (m1, m2) = (self.b1.cols, self.b2.cols);
        let z = PolyMatrix::zeros;
        let sub1 = PolyMatrix::join(&a11, &self.b1, &z(0, n1), &z(0, m1));
        let sub2 = PolyMatrix::join(&a22, &self.b2, &z(0, n - n1), &z(0, m2));
        // [A, diag(B1, B2)].
        let b = PolyMatrix::join(&self.b1, &z(n1, m2), &z(n - n1, m1), &self.b2);
        let whole = PolyMatrix::join(&self.a, &b, &z(0, n), &z(0, m1 + m2));
        let controllable = |m: &PolyMatrix| m.full_rank_everywhere();
        let conditions = Conditions {
            subsystem_1: controllable(&sub1)?,
            subsystem_2: controllable(&sub2)?,
            whole: controllable(&whole)?,
        };
        let mut modes = Vec::new();
        if !(conditions.subsystem_1 && conditions.subsystem_2 && conditions.whole) {
            // The partitions' rank tests at every open-loop mode (a fixed
            // mode is one): S = {1, 2}: [A B] below n; S = {1}:
            // [[A11, B1], [A21, 0]] below n1; S = {2}: [[A12, 0], [A22, B2]]
            // below n2.
            let s1 = PolyMatrix::join(&a11, &self.b1, &a21, &z(n - n1, m1));
            let s2 = PolyMatrix::join(&a12, &z(n1, m2), &a22, &self.b2);
            for &lambda in &open_loop {
                let fixed = !whole.full_row_rank_at(lambda)
                    || s1.rank_at(lambda) < n1
                    || s2.rank_at(lambda) < n - n1;
                if fixed && !modes.iter().any(|m: &Complex<f64>| same_root(*m, lambda)) {
                    modes.push(lambda);
                }
            }
        }
        modes.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        Ok(FixedModes {
            modes,
            conditions,
            open_loop,
        })
    }
}

/// Two computed roots are the same mode (a multiple root splits under
/// rounding by about the square root of eps).
fn same_root(a: Complex<f64>, b: Complex<f64>) -> bool {
    (a - b).norm() <= 1e-6 * (1.0 + a.norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn residual(p: &Poly, roots: &[Complex<f64>]) -> f64 {
        roots.iter().map(|z| p.eval(*z).norm()).fold(0.0, f64::max)
    }

    #[test]
    fn roots_of_equal_modulus_are_found() {
        // Francis QR stalls on this companion matrix; the fallbacks find all four.
        let p = Poly::from_highest_first(&[2.5, 0.0, 0.25, 0.0, 2.29259409312046]);
        let r = p.roots().unwrap();
        assert_eq!(r.len(), 4);
        assert!(residual(&p, &r) < 1e-12, "{r:?}");
    }

    #[test]
    fn aberth_agrees_with_known_roots() {
        // (s - 1)(s + 2)(s - 3i)(s + 3i) = s^4 + s^3 + 7 s^2 + 9 s - 18.
        let p = Poly::from_highest_first(&[1.0, 1.0, 7.0, 9.0, -18.0]);
        let r = p.aberth().unwrap();
        let want = [
            Complex::new(-2.0, 0.0),
            Complex::new(0.0, -3.0),
            Complex::new(0.0, 3.0),
            Complex::new(1.0, 0.0),
        ];
        assert_eq!(r.len(), 4);
        for b in &want {
            assert!(r.iter().any(|a| (a - b).norm() < 1e-12), "{b} not in {r:?}");
        }
        let q = Poly::from_highest_first(&[2.5, 0.0, 0.25, 0.0, 2.29259409312046]);
        assert!(residual(&q, &q.aberth().unwrap()) < 1e-12);
    }
}
