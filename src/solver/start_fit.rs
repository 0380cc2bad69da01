//! Newton starts accurate to `1e-9`, from piecewise Chebyshev fits of the
//! inverse shape map, so that one evaluation and one Newton step finish a
//! solve.
//!
//! The coordinates are `rho = ln|G|` (as in [`super::table`]) and, instead
//! of `theta = |arg G|` (an `atan2`, a fifth of a solve), the half-angle
//! tangent `tau = tan(theta / 2) = |Im G| / (|G| + Re G)` for
//! `theta <= pi/2` and its inverse `cot(theta / 2) = (|G| - Re G) / |Im G|`
//! above, both in `[0, 1]` and both one division. Over
//! `rho in [FIT_RHO_MIN, FIT_RHO_MIN + FIT_ROWS FIT_RHO_STEP)` each half is
//! cut into `FIT_ROWS x FIT_COLS / 2` cells, and on each the costate slope
//! `P` itself (for `Im G >= 0`; the other half conjugates) is a Chebyshev
//! series in both coordinates: the interpolant of degree [`DEGREE`] in each
//! at the cell's Chebyshev points, truncated to total degree
//! [`TOTAL_DEGREE`] (the terms dropped are below the fit's accuracy on
//! nearly every cell, and the sum is a quarter shorter). Fitting `P` rather
//! than the Newton unknowns `(xi, eta)` saves the two exponentials that map
//! those to `P`: [`super::planar::newton_from_p`] takes its one step in `P`.
//! A cell keeps its fit of `P` when the fit's shape residual
//! `|G(fit) / G_data - 1|`, sampled at random points, is below
//! `FIT_RESIDUAL` (1140 cells), else the same fit of `(xi, eta)` when
//! that one is (10 cells about the fold), else none (the bang-bang edges
//! `theta -> 0, pi`, where the map is not smooth, and the fold about
//! `theta = pi/2` for `rho < 0`, where it is steep), and the caller then
//! uses the table. The fit only saves work: Newton checks its residual like
//! any other start's.
//!
//! The first column, where data are near colinear, is cut again in
//! `ln(column)` (see [`EDGE_SUB`]). On the `tangent bench` distribution 99.7%
//! of the solves start from a fit and finish after one evaluation.
//!
//! The coefficients are compiled in (`start_fit.bin`, 1.3 MB of
//! little-endian `f64`, cell by cell, [`CELL_STRIDE`] pairs each: the
//! header `[kind, 0]`, then the coefficients in the order of [`sum`]); the test
//! `embedded_fit_is_the_builders_output` rebuilds them and compares
//! (`TANGENT_REGENERATE_TABLES=1` rewrites the file).

use super::integrals::V2;
use super::planar::Shape;
use super::table::{pairs_of, Aligned};
use nalgebra::Complex;
#[cfg(test)]
use std::f64::consts::PI;

/// Degree of the Chebyshev series in each coordinate.
pub(crate) const DEGREE: usize = 8;
const TERMS: usize = DEGREE + 1;
/// Terms `T_p(x) T_q(y)` kept: `p + q <= TOTAL_DEGREE`.
pub(crate) const TOTAL_DEGREE: usize = 11;
/// Coefficient pairs per cell: for each `p`, `q` up to
/// `min(DEGREE, TOTAL_DEGREE - p)`.
pub(crate) const CELL_TERMS: usize = {
    let mut n = 0;
    let mut p = 0;
    while p < TERMS {
        n += row_terms(p);
        p += 1;
    }
    n
};

/// Terms kept in row `p` of a cell's series.
const fn row_terms(p: usize) -> usize {
    let q = TOTAL_DEGREE - p;
    (if q < DEGREE { q } else { DEGREE }) + 1
}
/// Lower end of the fitted `rho` range.
const FIT_RHO_MIN: f64 = -1.0;
/// Height of a cell in `rho`.
const FIT_RHO_STEP: f64 = 0.125;
/// Rows of cells in `rho`.
const FIT_ROWS: usize = 28;
/// Columns of cells: half of them in `tan(theta / 2)` over `[0, 1]`
/// (`theta <= pi/2`), then half in `cot(theta / 2)` from 1 down to 0.
const FIT_COLS: usize = 32;
const HALF: usize = FIT_COLS / 2;
/// The first column (`theta -> 0`, data near colinear) is not smooth in
/// `tan(theta / 2)`: there `eta ~ theta / (a + b ln(1 / theta))`. It is cut
/// again in `s = ln(column)` into `EDGE_SUB` cells of width `EDGE_S_STEP`
/// per row, down to `s = -EDGE_SUB EDGE_S_STEP`, on which `xi` and
/// `eta / tan(theta / 2)` are smooth in `(rho, s)`.
const EDGE_SUB: usize = 12;
const EDGE_S_STEP: f64 = 1.0;
const EDGE_S_MIN: f64 = -(EDGE_SUB as f64) * EDGE_S_STEP;
/// Cells: the main grid, then each row's edge cells.
const MAIN_CELLS: usize = FIT_ROWS * FIT_COLS;
#[cfg(test)]
const CELLS: usize = MAIN_CELLS + FIT_ROWS * EDGE_SUB;
/// A cell is kept when its sampled shape residual is below this.
#[cfg(test)]
const FIT_RESIDUAL: f64 = 5e-10;

const FIT_BYTES: &Aligned<[u8]> = &Aligned(*include_bytes!("start_fit.bin"));

pub(crate) static FIT: &[[f64; 2]] = pairs_of(FIT_BYTES);

/// `T_0(x) .. T_DEGREE(x)`, from the products `T_{m+n} = 2 T_m T_n -
/// T_{|m-n|}` with `m, n` about halves: the chain of dependent operations
/// is 3 products deep instead of the three-term recurrence's 7 steps (the
/// fit is on the solve's critical path, and the identities are as accurate
/// as the recurrence on `[-1, 1]`).
#[inline]
fn chebyshev(x: f64) -> [f64; TERMS] {
    const _: () = assert!(
        TERMS == 9,
        "the products below are written out for degree 8"
    );
    let x2 = 2.0 * x;
    let t2 = x2 * x - 1.0;
    let d2 = 2.0 * t2;
    let t3 = x2 * t2 - x;
    let t4 = d2 * t2 - 1.0;
    let d3 = 2.0 * t3;
    [
        1.0,
        x,
        t2,
        t3,
        t4,
        d2 * t3 - x,
        d3 * t3 - 1.0,
        d3 * t4 - x,
        2.0 * t4 * t4 - 1.0,
    ]
}

/// The fit's angular coordinate of `G` (with `Im G >= 0` by reflection):
/// the column position in `[0, FIT_COLS]`, increasing with `theta`.
#[inline]
fn column(g: Complex<f64>, norm: f64) -> f64 {
    let im = g.im.abs();
    if g.re >= 0.0 {
        // tan(theta / 2), theta in [0, pi/2].
        im / (norm + g.re) * HALF as f64
    } else {
        // cot(theta / 2), theta in (pi/2, pi]: 1 at pi/2, 0 at pi.
        let cot = if im > 0.0 {
            (norm - g.re) / im
        } else {
            f64::INFINITY
        };
        (2.0 - 1.0 / cot) * HALF as f64
    }
}

/// The `theta` of a column position (for building and testing).
#[cfg(test)]
fn theta_of_column(c: f64) -> f64 {
    let h = HALF as f64;
    if c <= h {
        2.0 * (c / h).atan()
    } else {
        // cot(theta / 2) = 1 / (2 - c / h).
        PI - 2.0 * (2.0 - c / h).atan()
    }
}

/// The cell of `(rho, column)` and the local coordinates in `[-1, 1]^2`,
/// or `None` outside the fitted range.
#[inline]
fn locate(rho: f64, col: f64) -> Option<(usize, f64, f64)> {
    let fr = (rho - FIT_RHO_MIN) / FIT_RHO_STEP;
    if !(fr >= 0.0 && fr < FIT_ROWS as f64 && (0.0..=FIT_COLS as f64).contains(&col)) {
        return None;
    }
    let i = fr as usize;
    let x = 2.0 * (fr - i as f64) - 1.0;
    if col < 1.0 {
        let fs = (col.ln() - EDGE_S_MIN) / EDGE_S_STEP;
        if !(fs >= 0.0) {
            return None;
        }
        let m = (fs as usize).min(EDGE_SUB - 1);
        return Some((
            MAIN_CELLS + i * EDGE_SUB + m,
            x,
            2.0 * (fs - m as f64) - 1.0,
        ));
    }
    let j = (col as usize).min(FIT_COLS - 1);
    Some((i * FIT_COLS + j, x, 2.0 * (col - j as f64) - 1.0))
}

/// Pairs per cell: a header `[kind, 0]` (see [`Kind`]), then the
/// [`CELL_TERMS`] coefficient pairs.
pub(crate) const CELL_STRIDE: usize = CELL_TERMS + 1;

/// What a cell's series gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// No fit met the bound: the table's start is used.
    None = 0,
    /// The costate slope `P` (edge cells: `Im P / tan(theta / 2)`).
    Slope = 1,
    /// The Newton unknowns `(xi, eta)` (edge cells: `eta / tan(theta / 2)`),
    /// where `P` fits less well (about the fold).
    Shape = 2,
}

impl Kind {
    #[inline]
    fn of(header: f64) -> Kind {
        if header == 1.0 {
            Kind::Slope
        } else if header == 2.0 {
            Kind::Shape
        } else {
            Kind::None
        }
    }
}

/// A fitted start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Fitted {
    /// The costate slope `P`.
    Slope(V2),
    /// The Newton unknowns.
    Shape(Shape),
}

impl Fitted {
    /// The start of `kind` whose components are `v`, `None` for no fit.
    #[inline]
    fn of(kind: Kind, v: [f64; 2]) -> Option<Fitted> {
        match kind {
            Kind::None => None,
            Kind::Slope => Some(Fitted::Slope(v)),
            Kind::Shape => Some(Fitted::Shape(Shape {
                xi: v[0],
                eta: v[1],
            })),
        }
    }

    /// Moved to the half of `g` (the fits live on `Im G >= 0`): `P`
    /// conjugated, or the shape [`super::table::reflected`], when `Im G < 0`.
    #[inline]
    fn reflected(self, g: Complex<f64>) -> Fitted {
        match self {
            Fitted::Slope(p) if g.im < 0.0 => Fitted::Slope([p[0], -p[1]]),
            Fitted::Slope(p) => Fitted::Slope(p),
            Fitted::Shape(s) => Fitted::Shape(super::table::reflected(s, g)),
        }
    }
}

/// A cell's series value `v` at column `col` as its quantity: in edge
/// cells the second component is held divided by `tan(theta / 2)`.
#[inline]
fn value(cell: usize, v: [f64; 2], col: f64) -> [f64; 2] {
    [
        v[0],
        if cell >= MAIN_CELLS {
            v[1] * (col / HALF as f64)
        } else {
            v[1]
        },
    ]
}

/// Sums the series of one cell: `coef` holds, row by row, the
/// coefficients of `T_p(x) T_q(y)` for `q < row_terms(p)`.
#[inline]
fn sum(coef: &[[f64; 2]; CELL_TERMS], x: f64, y: f64) -> [f64; 2] {
    let (tx, ty) = (chebyshev(x), chebyshev(y));
    // Even and odd rows in two sums, halving the chain of additions after
    // the last row (the pairs stay in one register each).
    let mut v = [[0.0; 2]; 2];
    let mut k = 0;
    for (p, txp) in tx.iter().enumerate() {
        let mut row = [0.0; 2];
        for tyq in &ty[..row_terms(p)] {
            let c = coef[k];
            row[0] += c[0] * tyq;
            row[1] += c[1] * tyq;
            k += 1;
        }
        let acc = &mut v[p % 2];
        acc[0] += row[0] * txp;
        acc[1] += row[1] * txp;
    }
    [v[0][0] + v[1][0], v[0][1] + v[1][1]]
}

/// The fitted start for `G` (reflected for `Im G < 0`: `P` conjugated,
/// `eta` negated), or `None` outside the fitted range or in a cell without
/// a fit.
#[inline(always)]
pub(crate) fn start(g: Complex<f64>) -> Option<Fitted> {
    let n2 = g.norm_sqr();
    let (norm, rho) = (n2.sqrt(), 0.5 * n2.ln());
    let col = column(g, norm);
    let (cell, x, y) = locate(rho, col)?;
    let base = cell * CELL_STRIDE;
    let cell_pairs = FIT.get(base..base + CELL_STRIDE)?;
    let kind = Kind::of(cell_pairs[0][0]);
    if kind == Kind::None {
        return None;
    }
    let coef: &[[f64; 2]; CELL_TERMS] = cell_pairs[1..].try_into().ok()?;
    Fitted::of(kind, value(cell, sum(coef, x, y), col)).map(|f| f.reflected(g))
}

#[cfg(test)]
pub(crate) mod build {
    //! The builder of the embedded fits.
    use super::*;
    use crate::rng::SplitMix64;
    use crate::solver::planar::{eval, eval_p, solve_shape_from_table};

    /// `(rho, column)` at local coordinates `(x, y)` of cell `k`.
    fn point(k: usize, x: f64, y: f64) -> (f64, f64) {
        let (i, col) = if k < MAIN_CELLS {
            (k / FIT_COLS, (k % FIT_COLS) as f64 + 0.5 * (y + 1.0))
        } else {
            let (i, m) = ((k - MAIN_CELLS) / EDGE_SUB, (k - MAIN_CELLS) % EDGE_SUB);
            let s = EDGE_S_MIN + (m as f64 + 0.5 * (y + 1.0)) * EDGE_S_STEP;
            (i, s.exp())
        };
        (
            FIT_RHO_MIN + (i as f64 + 0.5 * (x + 1.0)) * FIT_RHO_STEP,
            col,
        )
    }

    /// `G` at `(rho, column)`.
    fn target((rho, col): (f64, f64)) -> Complex<f64> {
        Complex::from_polar(rho.exp(), theta_of_column(col))
    }

    /// The largest sampled shape residual of `coef`, a series of `kind`,
    /// on cell `k`.
    pub(crate) fn sampled_residual(
        k: usize,
        kind: Kind,
        coef: &[[f64; 2]; CELL_TERMS],
        samples: usize,
        seed: u64,
    ) -> f64 {
        let mut g = SplitMix64::new(seed ^ k as u64);
        let mut worst: f64 = 0.0;
        for _ in 0..samples {
            let (x, y) = (g.uniform(-1.0, 1.0), g.uniform(-1.0, 1.0));
            let at = point(k, x, y);
            let g_fit = match Fitted::of(kind, value(k, sum(coef, x, y), at.1)) {
                Some(Fitted::Slope(p)) => eval_p(p).0,
                Some(Fitted::Shape(shape)) => eval(shape).g,
                None => f64::NAN.into(),
            };
            let r = (g_fit / target(at) - 1.0).norm();
            worst = worst.max(if r.is_finite() { r } else { f64::INFINITY });
        }
        worst
    }

    /// The kept coefficients (total degree at most [`TOTAL_DEGREE`], in the
    /// order of [`sum`]) of the interpolant of `values` at the Chebyshev
    /// points (a 2-D discrete cosine transform).
    fn interpolant(values: &[[f64; 2]; TERMS * TERMS]) -> [[f64; 2]; CELL_TERMS] {
        let mut kept = [[0.0; 2]; CELL_TERMS];
        let mut n = 0;
        for p in 0..TERMS {
            for q in 0..row_terms(p) {
                let mut s = [0.0; 2];
                for i in 0..TERMS {
                    let ci = (PI * p as f64 * (i as f64 + 0.5) / TERMS as f64).cos();
                    for j in 0..TERMS {
                        let cj = (PI * q as f64 * (j as f64 + 0.5) / TERMS as f64).cos();
                        s[0] += values[i * TERMS + j][0] * ci * cj;
                        s[1] += values[i * TERMS + j][1] * ci * cj;
                    }
                }
                let f = (if p == 0 { 1.0 } else { 2.0 }) * (if q == 0 { 1.0 } else { 2.0 })
                    / (TERMS * TERMS) as f64;
                kept[n] = [s[0] * f, s[1] * f];
                n += 1;
            }
        }
        kept
    }

    /// Every cell: its header and coefficients. A cell takes the fit of `P`
    /// where that meets [`FIT_RESIDUAL`], else the fit of `(xi, eta)`,
    /// else none (header kind 0, coefficients zero).
    pub(crate) fn build() -> Vec<[f64; 2]> {
        let nodes: Vec<f64> = (0..TERMS)
            .map(|k| (PI * (k as f64 + 0.5) / TERMS as f64).cos())
            .collect();
        let mut out = Vec::with_capacity(CELLS * CELL_STRIDE);
        for k in 0..CELLS {
            let mut slopes = [[0.0; 2]; TERMS * TERMS];
            let mut shapes = [[0.0; 2]; TERMS * TERMS];
            let mut solved = true;
            for (i, xi) in nodes.iter().enumerate() {
                for (j, yj) in nodes.iter().enumerate() {
                    let at = point(k, *xi, *yj);
                    let c = solve_shape_from_table(target(at));
                    solved &= c.converged;
                    let shape = c.shape();
                    // Edge cells hold the second component over tan(theta / 2).
                    let t = if k < MAIN_CELLS {
                        1.0
                    } else {
                        at.1 / HALF as f64
                    };
                    slopes[i * TERMS + j] = [c.p[0], c.p[1] / t];
                    shapes[i * TERMS + j] = [shape.xi, shape.eta / t];
                }
            }
            let chosen = [(Kind::Slope, &slopes), (Kind::Shape, &shapes)]
                .into_iter()
                .map(|(kind, values)| (kind, interpolant(values)))
                .find(|(kind, coef)| {
                    solved && sampled_residual(k, *kind, coef, 64, 1) < FIT_RESIDUAL
                });
            let (kind, coef) = chosen.unwrap_or((Kind::None, [[0.0; 2]; CELL_TERMS]));
            out.push([kind as u8 as f64, 0.0]);
            out.extend_from_slice(&coef);
        }
        out
    }

    /// Cells with a fit of each kind: `(slope, shape)`.
    pub(crate) fn kept(fit: &[[f64; 2]]) -> (usize, usize) {
        let count = |kind: Kind| {
            (0..CELLS)
                .filter(|k| Kind::of(fit[k * CELL_STRIDE][0]) == kind)
                .count()
        };
        (count(Kind::Slope), count(Kind::Shape))
    }
}

#[cfg(test)]
mod tests {
    use super::build::{build, kept, sampled_residual};
    use super::*;

    #[test]
    fn embedded_fit_is_the_builders_output() {
        let t0 = std::time::Instant::now();
        let built = build();
        let (slopes, shapes) = kept(&built);
        eprintln!(
            "fit built in {:?}: of {CELLS} cells {slopes} fit P and {shapes} (xi, eta)",
            t0.elapsed(),
        );
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/solver/start_fit.bin");
        let bytes = crate::solver::table::bytes_of(&built);
        if std::env::var_os("TANGENT_REGENERATE_TABLES").is_some() {
            std::fs::write(&path, bytes).expect("write the fit");
            return;
        }
        // Coefficients agree to 1e-9 (the platform's exp and ln may round
        // differently), and every cell has the same kind of fit.
        let same = FIT.len() == built.len()
            && built.iter().enumerate().all(|(k, b)| {
                let e = FIT[k];
                (e[0] - b[0]).abs() <= 1e-9 && (e[1] - b[1]).abs() <= 1e-9
            });
        if !same {
            let new = path.with_extension("bin.new");
            std::fs::write(&new, bytes).expect("write the fresh fit");
            panic!("start_fit.bin differs from the builder's output; fresh copy in {new:?}");
        }
    }

    /// The coefficients of cell `k` and its kind.
    fn cell(k: usize) -> (Kind, [[f64; 2]; CELL_TERMS]) {
        let base = k * CELL_STRIDE;
        (
            Kind::of(FIT[base][0]),
            FIT[base + 1..base + CELL_STRIDE].try_into().unwrap(),
        )
    }

    /// Every kept cell meets its bound at points the builder did not sample.
    #[test]
    fn kept_cells_are_accurate_at_fresh_points() {
        let mut worst: f64 = 0.0;
        let mut cells = [0; 3];
        for k in 0..CELLS {
            let (kind, coef) = cell(k);
            cells[kind as usize] += 1;
            if kind != Kind::None {
                worst = worst.max(sampled_residual(k, kind, &coef, 32, 99));
            }
        }
        eprintln!("kept cells (none, P, (xi, eta)): {cells:?}, worst fresh residual {worst:e}");
        // The README's figures.
        assert_eq!(cells, [CELLS - 1150, 1140, 10], "cells of each kind");
        assert!(worst < 2e-9, "{worst:e}");
    }

    /// A cell whose coefficients are disturbed fails the residual check, for
    /// either kind of fit.
    #[test]
    fn a_disturbed_fit_is_caught() {
        for kind in [Kind::Slope, Kind::Shape] {
            let k = (0..CELLS)
                .find(|&k| cell(k).0 == kind)
                .expect("a cell of each kind");
            let mut coef = cell(k).1;
            assert!(sampled_residual(k, kind, &coef, 16, 5) < FIT_RESIDUAL);
            // The coefficient of T_1(x) T_1(y) (row 0 holds TERMS of them).
            coef[TERMS + 1][0] += 1e-6;
            assert!(sampled_residual(k, kind, &coef, 16, 5) > 1e-8);
        }
    }

    #[test]
    fn cells_cover_their_range_and_nothing_else() {
        assert!(locate(FIT_RHO_MIN - 1e-12, 1.0).is_none());
        assert!(locate(FIT_RHO_MIN + FIT_ROWS as f64 * FIT_RHO_STEP, 1.0).is_none());
        assert!(locate(0.0, f64::NAN).is_none());
        let (k, x, y) = locate(FIT_RHO_MIN, FIT_COLS as f64).expect("the corner is inside");
        assert_eq!(k, FIT_COLS - 1);
        assert_eq!((x, y), (-1.0, 1.0));
    }

    /// The column of `G` is the inverse of the builder's `theta`, on both
    /// halves and in both half-planes, and spans `[0, FIT_COLS]`.
    #[test]
    fn columns_invert_the_builders_angles() {
        for k in 0..=400 {
            let c = FIT_COLS as f64 * k as f64 / 400.0;
            let theta = theta_of_column(c);
            for sign in [1.0, -1.0] {
                let g = Complex::from_polar(2.5, sign * theta);
                assert!((column(g, 2.5) - c).abs() < 1e-13, "{c} {theta}");
            }
        }
        assert_eq!(column(Complex::new(1.0, 0.0), 1.0), 0.0);
        assert_eq!(column(Complex::new(-1.0, 0.0), 1.0), FIT_COLS as f64);
        assert_eq!(column(Complex::new(0.0, 1.0), 1.0), HALF as f64);
    }

    /// The bench distribution (`tangent bench`) is nearly all inside kept
    /// cells; the rest (the fold, `rho < -1`) start from the table.
    #[test]
    fn kept_cells_cover_the_bench_distribution() {
        use crate::plane::reduce;
        let cases = crate::bench::cases(20000, 42);
        let inside = cases
            .iter()
            .filter(|(w0, z0)| {
                let red = reduce(w0, z0);
                let r = crate::bench::BENCH_RBAR;
                let g = crate::solver::planar::g_data(red.w[0] / r, [red.z[0] / r, red.z[1] / r]);
                start(g).is_some()
            })
            .count();
        eprintln!("{inside} of {} bench cases start from the fit", cases.len());
        assert!(inside * 1000 >= cases.len() * 997, "{inside}");
        // And nearly all of them finish after that one evaluation.
        let one = cases
            .iter()
            .filter(|(w0, z0)| {
                matches!(
                    crate::solve(w0, z0, crate::bench::BENCH_RBAR).map(|s| s.case),
                    Ok(crate::solver::Case::Planar { iterations: 1, .. })
                )
            })
            .count();
        eprintln!("{one} finish after one evaluation");
        assert!(one * 1000 >= cases.len() * 996, "{one}");
    }
}
