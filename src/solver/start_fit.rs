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
//! cut into `FIT_ROWS x FIT_COLS / 2` cells, and on each the unknowns
//! `(xi, eta)` (for `Im G >= 0`; the other half reflects) are a tensor
//! Chebyshev series of degree [`DEGREE`] in both coordinates,
//! interpolating the exact solutions at the cell's Chebyshev points. A cell
//! is kept only when its fit's shape residual `|G(fit) / G_data - 1|`,
//! sampled at random points, is below [`FIT_RESIDUAL`]; the others (the bang-bang
//! edges `theta -> 0, pi`, where the map is not smooth, and the fold about
//! `theta = pi/2` for `rho < 0`, where it is steep) are marked by a NaN
//! first coefficient and the caller uses the table. The fit only saves work:
//! Newton checks its residual like any other start's.
//!
//! The first column, where data are near colinear, is cut again in
//! `ln(column)` (see [`EDGE_SUB`]). On the `tangent bench` distribution 99.7%
//! of the solves start from a fit and finish after one evaluation.
//!
//! The coefficients are compiled in (`start_fit.bin`, 1.6 MB of
//! little-endian `f64`, cell by cell, `(DEGREE + 1)^2` pairs each); the test
//! `embedded_fit_is_the_builders_output` rebuilds them and compares
//! (`TANGENT_REGENERATE_TABLES=1` rewrites the file).

use super::planar::Shape;
use super::table::{pairs_of, Aligned};
use nalgebra::Complex;
#[cfg(test)]
use std::f64::consts::PI;

/// Degree of the Chebyshev series in each coordinate.
pub(crate) const DEGREE: usize = 8;
const TERMS: usize = DEGREE + 1;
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

/// `T_0(x) .. T_DEGREE(x)`.
#[inline]
fn chebyshev(x: f64) -> [f64; TERMS] {
    let mut t = [0.0; TERMS];
    t[0] = 1.0;
    t[1] = x;
    for k in 2..TERMS {
        t[k] = 2.0 * x * t[k - 1] - t[k - 2];
    }
    t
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

/// The unknowns from a cell's series value `v` at column `col`: edge cells
/// hold `eta / tan(theta / 2)`.
#[inline]
fn unknowns(cell: usize, v: [f64; 2], col: f64) -> Shape {
    Shape {
        xi: v[0],
        eta: if cell >= MAIN_CELLS {
            v[1] * (col / HALF as f64)
        } else {
            v[1]
        },
    }
}

/// Sums the series of one cell (`pair(k)` gives coefficient `k = p TERMS + q`
/// of `T_p(x) T_q(y)`).
#[inline]
fn sum(pair: impl Fn(usize) -> [f64; 2], x: f64, y: f64) -> [f64; 2] {
    let (tx, ty) = (chebyshev(x), chebyshev(y));
    let mut v = [0.0; 2];
    for (p, txp) in tx.iter().enumerate() {
        let mut row = [0.0; 2];
        for (q, tyq) in ty.iter().enumerate() {
            let c = pair(p * TERMS + q);
            row[0] += c[0] * tyq;
            row[1] += c[1] * tyq;
        }
        v[0] += row[0] * txp;
        v[1] += row[1] * txp;
    }
    v
}

/// The fitted start for `G` with `norm = |G|` and `rho = ln|G|` (reflected
/// for `Im G < 0`), or `None` outside the fitted range or in a cell without
/// a fit.
#[inline]
pub(crate) fn start(g: Complex<f64>, norm: f64, rho: f64) -> Option<Shape> {
    let col = column(g, norm);
    let (cell, x, y) = locate(rho, col)?;
    let base = cell * TERMS * TERMS;
    let coef: &[[f64; 2]; TERMS * TERMS] = FIT.get(base..base + TERMS * TERMS)?.try_into().ok()?;
    if coef[0][0].is_nan() {
        return None;
    }
    Some(super::table::reflected(
        unknowns(cell, sum(|k| coef[k], x, y), col),
        g,
    ))
}

#[cfg(test)]
pub(crate) mod build {
    //! The builder of the embedded fits.
    use super::*;
    use crate::rng::SplitMix64;
    use crate::solver::planar::{eval, solve_shape_from_table};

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

    /// The largest sampled shape residual of `coef` on cell `k`.
    pub(crate) fn sampled_residual(k: usize, coef: &[[f64; 2]], samples: usize, seed: u64) -> f64 {
        let mut g = SplitMix64::new(seed ^ k as u64);
        let mut worst: f64 = 0.0;
        for _ in 0..samples {
            let (x, y) = (g.uniform(-1.0, 1.0), g.uniform(-1.0, 1.0));
            let at = point(k, x, y);
            let shape = unknowns(k, sum(|c| coef[c], x, y), at.1);
            let r = (eval(shape).g / target(at) - 1.0).norm();
            worst = worst.max(if r.is_finite() { r } else { f64::INFINITY });
        }
        worst
    }

    /// Every cell's coefficients, NaN-marked where the fit is not kept.
    pub(crate) fn build() -> Vec<[f64; 2]> {
        let nodes: Vec<f64> = (0..TERMS)
            .map(|k| (PI * (k as f64 + 0.5) / TERMS as f64).cos())
            .collect();
        let mut out = Vec::with_capacity(CELLS * TERMS * TERMS);
        for k in 0..CELLS {
            let mut values = [[0.0; 2]; TERMS * TERMS];
            let mut solved = true;
            for (i, xi) in nodes.iter().enumerate() {
                for (j, yj) in nodes.iter().enumerate() {
                    let at = point(k, *xi, *yj);
                    let c = solve_shape_from_table(target(at));
                    solved &= c.converged;
                    values[i * TERMS + j] = if k < MAIN_CELLS {
                        [c.shape.xi, c.shape.eta]
                    } else {
                        [c.shape.xi, c.shape.eta / (at.1 / HALF as f64)]
                    };
                }
            }
            // Coefficients of the interpolant (a 2-D discrete cosine transform).
            let mut coef = vec![[0.0; 2]; TERMS * TERMS];
            for p in 0..TERMS {
                for q in 0..TERMS {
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
                    coef[p * TERMS + q] = [s[0] * f, s[1] * f];
                }
            }
            if !(solved && sampled_residual(k, &coef, 64, 1) < FIT_RESIDUAL) {
                coef[0] = [f64::NAN, f64::NAN];
            }
            out.extend_from_slice(&coef);
        }
        out
    }

    /// Cells with a fit.
    pub(crate) fn kept(fit: &[[f64; 2]]) -> usize {
        (0..CELLS)
            .filter(|k| !fit[k * TERMS * TERMS][0].is_nan())
            .count()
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
        eprintln!(
            "fit built in {:?}: {} of {} cells kept",
            t0.elapsed(),
            kept(&built),
            CELLS
        );
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/solver/start_fit.bin");
        let bytes: Vec<u8> = built
            .iter()
            .flat_map(|p| p.iter().flat_map(|x| x.to_le_bytes()))
            .collect();
        if std::env::var_os("TANGENT_REGENERATE_TABLES").is_some() {
            std::fs::write(&path, bytes).expect("write the fit");
            return;
        }
        // Kept cells agree to 1e-9 (the platform's exp and ln may round
        // differently), and the same cells are kept.
        let same = FIT.len() == built.len()
            && built.iter().enumerate().all(|(k, b)| {
                let e = FIT[k];
                (e[0].is_nan() && b[0].is_nan())
                    || ((e[0] - b[0]).abs() <= 1e-9 && (e[1] - b[1]).abs() <= 1e-9)
            });
        if !same {
            let new = path.with_extension("bin.new");
            std::fs::write(&new, bytes).expect("write the fresh fit");
            panic!("start_fit.bin differs from the builder's output; fresh copy in {new:?}");
        }
    }

    /// Every kept cell meets its bound at points the builder did not sample.
    #[test]
    fn kept_cells_are_accurate_at_fresh_points() {
        let n = CELLS;
        let mut worst: f64 = 0.0;
        let mut cells = 0;
        for k in 0..n {
            let base = k * TERMS * TERMS;
            if FIT[base][0].is_nan() {
                continue;
            }
            cells += 1;
            let coef: Vec<[f64; 2]> = (0..TERMS * TERMS).map(|c| FIT[base + c]).collect();
            worst = worst.max(sampled_residual(k, &coef, 32, 99));
        }
        eprintln!("{cells} kept cells, worst fresh residual {worst:e}");
        // The README's figure.
        assert_eq!(cells, 1150, "kept cells of {n}");
        assert!(worst < 2e-9, "{worst:e}");
    }

    /// A cell whose coefficients are disturbed fails the residual check.
    #[test]
    fn a_disturbed_fit_is_caught() {
        let k = (0..CELLS)
            .find(|k| !FIT[k * TERMS * TERMS][0].is_nan())
            .expect("a kept cell");
        let mut coef: Vec<[f64; 2]> = (0..TERMS * TERMS)
            .map(|c| FIT[k * TERMS * TERMS + c])
            .collect();
        assert!(sampled_residual(k, &coef, 16, 5) < FIT_RESIDUAL);
        coef[TERMS + 1][0] += 1e-6;
        assert!(sampled_residual(k, &coef, 16, 5) > 1e-8);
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
                start(g, g.norm(), g.norm().ln()).is_some()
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
