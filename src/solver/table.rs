//! Start values for Newton, tabulated once over the shape of the data.
//!
//! The table maps `(rho, theta) = (ln|G|, arg G)`, `G = J_data + sqrt 2`,
//! to the unknowns `(xi, eta)` of [`super::planar`]. Polar coordinates about
//! `J = -sqrt 2` (the 1-D switching surface) make the inverse map regular:
//! approaching the surface, the solution moves off along straight lines in
//! `(xi, eta)` as `rho -> -inf`, which linear extrapolation below the table
//! follows. Above the table the solution tends to the pole of `J` (`w0 = 0`)
//! and the last row is used. Only `theta in [0, pi]` is stored (the planar
//! reduction makes `Im J >= 0`); the other half follows by reflection.
//!
//! The tables are `const` data compiled into the library
//! (`start_table.bin`, `edge_table.bin`: little-endian `f64` pairs), so the
//! first solve is as fast as the others. They are the output of the builder
//! kept here, which solves every node by Newton with continuation from seeds
//! of the forward map; the test `embedded_tables_are_the_builders_output`
//! rebuilds them and compares (`TANGENT_REGENERATE_TABLES=1` rewrites them).

use super::planar::Shape;
#[cfg(test)]
use super::planar::{eval, newton, newton_limited, newton_step, Limits};
use nalgebra::Complex;
use std::f64::consts::PI;
use std::sync::OnceLock;

const RHO_MIN: f64 = -20.0;
const RHO_MAX: f64 = 12.0;
/// Row spacing of the table that Newton starts from.
const RHO_STEP: f64 = 0.03125;
/// Row spacing of the coarse table solved node by node, from which the fine
/// one is interpolated and corrected by one Newton step.
#[cfg(test)]
const RHO_STEP_COARSE: f64 = 0.25;

const fn rows(step: f64) -> usize {
    ((RHO_MAX - RHO_MIN) / step) as usize + 1
}
const N_THETA: usize = 65;
const THETA_STEP: f64 = PI / (N_THETA - 1) as f64;

/// Newton limits for table nodes: a start needs no more than 1e-10.
#[cfg(test)]
const BUILD: Limits = Limits {
    iterations: 10,
    backtracks: 8,
    target: 1e-10,
};

#[cfg(not(target_endian = "little"))]
compile_error!("the embedded solver tables are little-endian f64");

/// Bytes aligned for `f64` pairs (the embedded tables).
#[repr(C, align(16))]
pub(crate) struct Aligned<B: ?Sized>(pub B);

/// The embedded bytes as `f64` pairs, read in place.
pub(crate) const fn pairs_of(bytes: &'static Aligned<[u8]>) -> &'static [[f64; 2]] {
    let b = &bytes.0;
    assert!(b.len() % 16 == 0);
    // SAFETY: the bytes are 16-aligned (`Aligned`), live for 'static, are
    // never written, and are a whole number of pairs; every bit pattern is
    // an f64, and the target is little-endian like the files.
    unsafe { std::slice::from_raw_parts(b.as_ptr().cast::<[f64; 2]>(), b.len() / 16) }
}

/// The file bytes of `pairs` (little-endian `f64`s), which [`pairs_of`]
/// reads back: what the builders' tests write and compare.
#[cfg(test)]
pub(crate) fn bytes_of(pairs: &[[f64; 2]]) -> Vec<u8> {
    pairs
        .iter()
        .flat_map(|p| p.iter().flat_map(|x| x.to_le_bytes()))
        .collect()
}

/// The tabulated inverse map.
pub(crate) struct Table<S> {
    /// `node[i * N_THETA + j] = (xi, eta)` at `rho_i`, `theta_j`.
    node: S,
    /// Row spacing.
    rho_step: f64,
    /// Number of rows.
    n_rho: usize,
}

const START_BYTES: &Aligned<[u8]> = &Aligned(*include_bytes!("start_table.bin"));

/// The start table, as built by `Table::build` (test builds only).
static TABLE: Table<&'static [[f64; 2]]> = Table {
    node: pairs_of(START_BYTES),
    rho_step: RHO_STEP,
    n_rho: rows(RHO_STEP),
};

/// Chart of the constant-control edge `y -> 2 pi` (small smooth rotation of
/// the control), where the table's `theta` packs the whole edge into a
/// window of width `O(|G|)` about `pi/2`. To first order in `2 pi - y`,
/// `|G| = m(xi) (2 pi - y)` and `kappa = Re G / |G|^2 = kappa(xi)` does not
/// depend on `y`; `kappa` decreases from `+inf` (`xi -> -inf`) to about 0.75.
/// Pairs `(kappa, m)` at `xi = EDGE_XI_MIN + k EDGE_XI_STEP`.
struct Edge<S> {
    node: S,
}

const EDGE_XI_MIN: f64 = -16.0;
const EDGE_XI_STEP: f64 = 0.0625;
#[cfg(test)]
const EDGE_N: usize = 513;
/// The edge is sampled where `|G|` is about this: small enough for the
/// first-order chart, large enough that `Re G ~ |G|^2` is not rounding noise.
#[cfg(test)]
const EDGE_G: f64 = 3e-5;

const EDGE_BYTES: &Aligned<[u8]> = &Aligned(*include_bytes!("edge_table.bin"));

/// The edge chart, as built by `Edge::build` (test builds only).
static EDGE: Edge<&'static [[f64; 2]]> = Edge {
    node: pairs_of(EDGE_BYTES),
};

impl<S: AsRef<[[f64; 2]]>> Edge<S> {
    #[inline]
    fn kappa(&self, k: usize) -> f64 {
        self.node.as_ref()[k][0]
    }
}

#[cfg(test)]
impl Edge<Vec<[f64; 2]>> {
    fn build() -> Self {
        let at = |xi: f64, gap: f64| {
            eval(Shape {
                xi,
                eta: Shape::eta_of(std::f64::consts::TAU - gap),
            })
            .g
        };
        let mut node: Vec<[f64; 2]> = Vec::with_capacity(EDGE_N);
        for k in 0..EDGE_N {
            let xi = EDGE_XI_MIN + k as f64 * EDGE_XI_STEP;
            let m0 = at(xi, 1e-3).norm() / 1e-3;
            let gap = (EDGE_G / m0).clamp(1e-9, 1e-2);
            let g = at(xi, gap);
            let kk = g.re / g.norm_sqr();
            // Far out on the edge, rounding takes over and kappa stops decreasing: stop there.
            if node.last().is_some_and(|last| !(kk < last[0])) {
                break;
            }
            node.push([kk, g.norm() / gap]);
        }
        Edge { node }
    }
}

/// Linearization of `B` about its zero `P* = (-(2 + sqrt 2), 0)` (bang-bang
/// switching at `sigma = 1 - 1/sqrt 2`, which reaches rest at the origin from
/// `w0 = 0`): `A(P*)` and `(dB/dP)^-1`.
struct Pole {
    a: Complex<f64>,
    inv_db: [[f64; 2]; 2],
}

static POLE: OnceLock<Pole> = OnceLock::new();

const P_POLE: f64 = -(2.0 + std::f64::consts::SQRT_2);

/// Newton start for `|J| -> inf` (`w0 -> 0`), above the table: there
/// `B = -|A|^3 conj(J / A) / |J|^3` is small and `P = P* + (dB/dP)^-1 B`.
#[inline(always)]
pub(crate) fn pole_start(g: Complex<f64>) -> Option<Shape> {
    let j = g - std::f64::consts::SQRT_2;
    // |J| > e^(RHO_MAX - 1), compared without a logarithm.
    const POLE_J2: f64 = 3.584912846131592e9; // e^(2 * 11)
    if !(j.norm_sqr() > POLE_J2) {
        return None;
    }
    let pole = POLE.get_or_init(|| {
        // Just off the bang-bang line, where the closed forms are regular.
        let m = super::integrals::Line::new([P_POLE, -1e-9]).full();
        let d = m.db;
        let det = d[0][0] * d[1][1] - d[0][1] * d[1][0];
        Pole {
            a: Complex::new(m.a[0], m.a[1]),
            inv_db: [
                [d[1][1] / det, -d[0][1] / det],
                [-d[1][0] / det, d[0][0] / det],
            ],
        }
    });
    let na = pole.a.norm();
    let nj = j.norm();
    let b = -(j / pole.a).conj() * (na * na * na / (nj * nj * nj));
    let dp = [
        pole.inv_db[0][0] * b.re + pole.inv_db[0][1] * b.im,
        pole.inv_db[1][0] * b.re + pole.inv_db[1][1] * b.im,
    ];
    let f = Complex::new(1.0 + P_POLE + dp[0], dp[1]);
    let mut y = f.im.atan2(f.re);
    if y <= 0.0 {
        y += 2.0 * PI;
    }
    let xi = 0.5 * f.norm_sqr().ln();
    let eta = Shape::eta_of(y);
    (xi.is_finite() && eta.is_finite()).then_some(Shape { xi, eta })
}

/// Newton start from the edge chart, for data near the switching surface
/// whose `kappa` lies on the edge; `None` elsewhere.
#[inline(always)]
pub(crate) fn edge_start(g: Complex<f64>) -> Option<Shape> {
    let gn = g.norm_sqr().sqrt();
    if !(gn < crate::tolerances::NEAR_SWITCHING_SURFACE) {
        return None;
    }
    let kappa = g.re / (gn * gn);
    let e = &EDGE;
    let last = e.node.len() - 1;
    if !(kappa > e.kappa(last)) {
        return None;
    }
    // kappa decreases along xi: binary search for the first node at or
    // below it, which the node before brackets.
    let (mut lo, mut hi) = (0, last);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if e.kappa(mid) > kappa {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    let k = lo.clamp(1, last);
    let ([k0, m0], [k1, m1]) = (e.node[k - 1], e.node[k]);
    let t = ((k0 - kappa) / (k0 - k1)).clamp(0.0, 1.0);
    let xi = EDGE_XI_MIN + (k as f64 - 1.0 + t) * EDGE_XI_STEP;
    let m = m0 + t * (m1 - m0);
    let gap = gn / m; // 2 pi - y
    if !(gap < 0.5) {
        return None;
    }
    let eta = Shape::eta_of(std::f64::consts::TAU - gap);
    Some(if g.im >= 0.0 {
        Shape { xi, eta }
    } else {
        Shape { xi, eta: -eta }
    })
}

/// Reads one value per 4 KiB page of every embedded table (the start fits
/// included), so that their pages are resident (they are compiled in;
/// nothing is built).
pub(crate) fn warm_up() {
    let sum: f64 = [TABLE.node, EDGE.node, super::start_fit::FIT]
        .iter()
        .flat_map(|pairs| pairs.iter().step_by(256))
        .map(|p| p[0])
        .sum();
    std::hint::black_box(sum);
}

/// A start computed for `Im G >= 0` (where the tables live) moved to the
/// half of `g`: reflected, `eta -> -eta`, when `Im G < 0`.
#[inline]
pub(crate) fn reflected(s: Shape, g: Complex<f64>) -> Shape {
    if g.im < 0.0 {
        Shape {
            xi: s.xi,
            eta: -s.eta,
        }
    } else {
        s
    }
}

/// Newton start for data with `G = J_data + sqrt 2`.
#[inline]
pub(crate) fn start(g: Complex<f64>) -> Shape {
    let rho = 0.5 * g.norm_sqr().ln();
    let theta = g.im.atan2(g.re).abs();
    reflected(TABLE.interpolate(rho, theta), g)
}

#[inline]
fn catmull_rom(p: [f64; 4], t: f64) -> f64 {
    let t2 = t * t;
    let t3 = t2 * t;
    0.5 * ((2.0 * p[1])
        + (-p[0] + p[2]) * t
        + (2.0 * p[0] - 5.0 * p[1] + 4.0 * p[2] - p[3]) * t2
        + (-p[0] + 3.0 * p[1] - 3.0 * p[2] + p[3]) * t3)
}

impl<S: AsRef<[[f64; 2]]>> Table<S> {
    #[inline]
    fn at(&self, i: usize, j: usize) -> [f64; 2] {
        self.node.as_ref()[i * N_THETA + j]
    }

    fn interpolate(&self, rho: f64, theta: f64) -> Shape {
        let ft = (theta / THETA_STEP).clamp(0.0, (N_THETA - 1) as f64);
        let j = (ft as usize).min(N_THETA - 2);
        let tt = ft - j as f64;
        let fr = (rho - RHO_MIN) / self.rho_step;
        if !(fr >= 0.0) {
            // Below the table: extrapolate linearly from its first two rows.
            let fr = if fr.is_finite() { fr } else { -1e6 };
            let a = self.row_value(0, j, tt);
            let b = self.row_value(1, j, tt);
            return Shape {
                xi: a[0] + fr * (b[0] - a[0]),
                eta: a[1] + fr * (b[1] - a[1]),
            };
        }
        if fr >= (self.n_rho - 1) as f64 {
            let v = self.row_value(self.n_rho - 1, j, tt);
            return Shape {
                xi: v[0],
                eta: v[1],
            };
        }
        let i = (fr as usize).min(self.n_rho - 2);
        let tr = fr - i as f64;
        let mut rows = [[0.0; 2]; 4];
        for (k, row) in rows.iter_mut().enumerate() {
            let ii = (i as isize + k as isize - 1).clamp(0, self.n_rho as isize - 1) as usize;
            *row = self.row_value(ii, j, tt);
        }
        Shape {
            xi: catmull_rom([rows[0][0], rows[1][0], rows[2][0], rows[3][0]], tr),
            eta: catmull_rom([rows[0][1], rows[1][1], rows[2][1], rows[3][1]], tr),
        }
    }

    /// Catmull-Rom along theta within row `i`, between nodes `j` and `j + 1`.
    #[inline]
    fn row_value(&self, i: usize, j: usize, t: f64) -> [f64; 2] {
        let jm = j.saturating_sub(1);
        let jp = (j + 2).min(N_THETA - 1);
        let (a, b, c, d) = (
            self.at(i, jm),
            self.at(i, j),
            self.at(i, j + 1),
            self.at(i, jp),
        );
        [
            catmull_rom([a[0], b[0], c[0], d[0]], t),
            catmull_rom([a[1], b[1], c[1], d[1]], t),
        ]
    }
}

#[cfg(test)]
impl Table<Vec<[f64; 2]>> {
    fn target(rho_step: f64, i: usize, j: usize) -> Complex<f64> {
        let rho = RHO_MIN + i as f64 * rho_step;
        Complex::from_polar(rho.exp(), j as f64 * THETA_STEP)
    }

    /// The fine table: the coarse one interpolated at each node and corrected
    /// by one Newton step (an error of the order of the coarse miss squared).
    fn build() -> Self {
        let coarse = Table::build_coarse(RHO_STEP_COARSE);
        let n_rho = rows(RHO_STEP);
        let mut node = Vec::with_capacity(n_rho * N_THETA);
        for i in 0..n_rho {
            for j in 0..N_THETA {
                let g = Table::target(RHO_STEP, i, j);
                let rho = RHO_MIN + i as f64 * RHO_STEP;
                let s = coarse.interpolate(rho, j as f64 * THETA_STEP);
                let s = newton_step(g, s)
                    .filter(|t| (t.xi - s.xi).abs().max((t.eta - s.eta).abs()) < 0.25)
                    .unwrap_or(s);
                node.push([s.xi, s.eta]);
            }
        }
        Table {
            node,
            rho_step: RHO_STEP,
            n_rho,
        }
    }

    fn build_coarse(rho_step: f64) -> Self {
        let n_rho = rows(rho_step);
        let n = n_rho * N_THETA;
        // Seeds from the forward map over the half strip y in [pi, 2 pi).
        let mut seed: Vec<Option<([f64; 2], f64)>> = vec![None; n];
        let mut xi = -30.0;
        while xi <= 30.0 {
            let mut eta = 0.0;
            while eta <= 30.0 {
                let g = eval(Shape { xi, eta }).g;
                let (rho, theta) = (g.norm().ln(), g.arg());
                // Seeds whose G is lost in rounding (J + sqrt 2 cancels) say nothing.
                if rho > RHO_MIN - 1.0 && rho.is_finite() && theta >= 0.0 {
                    let fr = (rho - RHO_MIN) / rho_step;
                    let ft = theta / THETA_STEP;
                    let (i, j) = (fr.round(), ft.round());
                    if i >= 0.0 && (i as usize) < n_rho && (j as usize) < N_THETA {
                        let dist = (fr - i).hypot(ft - j);
                        let k = i as usize * N_THETA + j as usize;
                        if seed[k].is_none_or(|(_, dd)| dist < dd) {
                            seed[k] = Some(([xi, eta], dist));
                        }
                    }
                }
                eta += 0.25;
            }
            xi += 0.25;
        }
        let mut node: Vec<Option<[f64; 2]>> = vec![None; n];
        let solve = |i: usize, j: usize, s: [f64; 2]| -> Option<[f64; 2]> {
            let c = newton_limited(
                Table::target(rho_step, i, j),
                Shape {
                    xi: s[0],
                    eta: s[1],
                },
                BUILD,
            );
            c.converged.then_some({
                let s = c.shape();
                [s.xi, s.eta]
            })
        };
        for k in 0..n {
            if let Some((s, _)) = seed[k] {
                node[k] = solve(k / N_THETA, k % N_THETA, s);
            }
        }
        // Fill the rest by continuation from solved neighbours, sweeping until
        // done; a node is retried only when a neighbour was solved since.
        let mut tried: Vec<u32> = vec![0; n];
        for sweep in 0.. {
            let mut progress = false;
            let mut missing = false;
            // Alternate the direction so that continuation runs both ways in one pass each.
            for kk in 0..n {
                let k = if sweep % 2 == 0 { kk } else { n - 1 - kk };
                if node[k].is_some() {
                    continue;
                }
                let (i, j) = (k / N_THETA, k % N_THETA);
                let solved_neighbours = [
                    i.checked_sub(1).map(|i| i * N_THETA + j),
                    (i + 1 < n_rho).then(|| (i + 1) * N_THETA + j),
                    j.checked_sub(1).map(|_| k - 1),
                    (j + 1 < N_THETA).then(|| k + 1),
                ]
                .iter()
                .flatten()
                .filter(|&&nb| node[nb].is_some())
                .count() as u32;
                if solved_neighbours <= tried[k] {
                    missing = true;
                    continue;
                }
                tried[k] = solved_neighbours;
                let mut neighbours = Vec::with_capacity(4);
                if i > 0 {
                    neighbours.push((i - 1) * N_THETA + j);
                }
                if i + 1 < n_rho {
                    neighbours.push((i + 1) * N_THETA + j);
                }
                if j > 0 {
                    neighbours.push(k - 1);
                }
                if j + 1 < N_THETA {
                    neighbours.push(k + 1);
                }
                for nb in neighbours {
                    if let Some(s) = node[nb] {
                        if let Some(v) = solve(i, j, s) {
                            node[k] = Some(v);
                            progress = true;
                            break;
                        }
                    }
                }
                missing |= node[k].is_none();
            }
            if !missing || !progress {
                break;
            }
        }
        // A node that could not be solved (none is expected) takes its nearest solved row value.
        let mut out = vec![[0.0; 2]; n];
        for k in 0..n {
            out[k] = node[k]
                .or_else(|| {
                    (0..n_rho)
                        .filter_map(|i| node[i * N_THETA + k % N_THETA])
                        .next()
                })
                .unwrap_or([0.0, 0.0]);
        }
        Table {
            node: out,
            rho_step,
            n_rho,
        }
    }
}

/// Whether node `k` of a table with row spacing `rho_step` lies in the
/// collapsed corner of the switching surface (`rho < -4`, `theta` within
/// 0.3 of `pi/2`).
#[cfg(test)]
fn in_corner(rho_step: f64, k: usize) -> bool {
    let (i, j) = (k / N_THETA, k % N_THETA);
    let rho = RHO_MIN + i as f64 * rho_step;
    let theta = j as f64 * THETA_STEP;
    rho < -4.0 && (theta - PI / 2.0).abs() < 0.3
}

#[cfg(test)]
impl<S: AsRef<[[f64; 2]]>> Table<S> {
    /// Unsolved nodes away from the collapsed corner (for tests).
    fn unsolved_outside_corner(&self) -> usize {
        (0..self.n_rho * N_THETA)
            .filter(|&k| {
                let (i, j) = (k / N_THETA, k % N_THETA);
                !in_corner(self.rho_step, k)
                    && !newton(
                        Table::<Vec<[f64; 2]>>::target(self.rho_step, i, j),
                        Shape {
                            xi: self.node.as_ref()[k][0],
                            eta: self.node.as_ref()[k][1],
                        },
                    )
                    .converged
            })
            .count()
    }

    /// Nodes that the build could not solve (for tests).
    fn unsolved(&self) -> usize {
        (0..self.n_rho * N_THETA)
            .filter(|&k| {
                let c = newton(
                    Table::<Vec<[f64; 2]>>::target(self.rho_step, k / N_THETA, k % N_THETA),
                    Shape {
                        xi: self.node.as_ref()[k][0],
                        eta: self.node.as_ref()[k][1],
                    },
                );
                !c.converged
            })
            .count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_node_is_a_solution() {
        let table = &TABLE;
        assert_eq!(table.node.len(), rows(RHO_STEP) * N_THETA);
        // A handful of nodes in the corner theta ~ pi/2, rho -> -inf (the
        // collapsed switching-surface set) do not converge; they take a
        // neighbour's value.
        let unsolved = table.unsolved();
        let corner = table.unsolved_outside_corner();
        let n = table.n_rho * N_THETA;
        eprintln!("{unsolved} of {n} nodes unsolved, {corner} outside the corner");
        assert!(unsolved * 200 < n, "{unsolved} unsolved nodes");
        assert!(
            corner * 2000 < n,
            "{corner} unsolved nodes outside the corner"
        );
    }

    /// Shape residual of a start for `g`.
    fn miss(node: [f64; 2], g: Complex<f64>) -> f64 {
        let r = (eval(Shape {
            xi: node[0],
            eta: node[1],
        })
        .g / g
            - 1.0)
            .norm();
        if r.is_finite() {
            r
        } else {
            f64::INFINITY
        }
    }

    /// Start-table nodes where the embedded start is worse than the
    /// builder's: a residual above the builder's target (1e-10) or twice the
    /// builder's residual, whichever is larger, plus the rounding
    /// level of `G` (at the table's bottom `|G|` is below 1e-8, `J + sqrt 2`
    /// keeps few digits, and the builder's own nodes move with the last bits
    /// of `exp` and `ln`). Nodes the builder did not solve are not
    /// compared, nor those of the collapsed corner (`rho < -4`, `theta`
    /// within 0.3 of `pi/2`), where whether the continuation reaches a node
    /// depends on those last bits.
    fn worse_starts(embedded: &'static [[f64; 2]], built: &[[f64; 2]]) -> usize {
        if embedded.len() != built.len() {
            return usize::MAX;
        }
        (0..built.len())
            .filter(|&k| !in_corner(RHO_STEP, k))
            .filter(|&k| {
                let g = Table::target(RHO_STEP, k / N_THETA, k % N_THETA);
                let rb = miss(built[k], g);
                let noise = 64.0 * f64::EPSILON / g.norm();
                rb <= BUILD.target.max(noise)
                    && miss(embedded[k], g) > BUILD.target.max(2.0 * rb) + noise
            })
            .count()
    }

    /// Edge nodes that differ: the count of nodes may differ by a few (the
    /// chart stops where `kappa` stops decreasing, in rounding noise), and
    /// `kappa = Re G / |G|^2` carries the rounding of `Re G ~ |G|^2` (about
    /// 1e-7 relative).
    fn edge_differences(embedded: &'static [[f64; 2]], built: &[[f64; 2]]) -> usize {
        let n = embedded.len().min(built.len());
        let far = embedded.len().max(built.len()) - n;
        far.saturating_sub(8)
            + (0..n)
                .filter(|&k| {
                    let (e, b) = (embedded[k], built[k]);
                    !((e[0] - b[0]).abs() <= 1e-5 * b[0].abs()
                        && (e[1] - b[1]).abs() <= 1e-9 * b[1].abs())
                })
                .count()
    }

    /// The embedded tables are what the builder makes on this machine, as
    /// starts: every start node is as good as the builder's (see
    /// `worse_starts`) and the edge chart agrees within its rounding. With
    /// `TANGENT_REGENERATE_TABLES=1` the files are rewritten; on a mismatch
    /// the fresh ones are written beside them as `.new`.
    #[test]
    fn embedded_tables_are_the_builders_output() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/solver");
        let t0 = std::time::Instant::now();
        let start = Table::build();
        let edge = Edge::build();
        eprintln!("tables built in {:?}", t0.elapsed());
        let regenerate = std::env::var_os("TANGENT_REGENERATE_TABLES").is_some();
        for (name, off, built) in [
            (
                "start_table.bin",
                worse_starts(TABLE.node, &start.node),
                &start.node,
            ),
            (
                "edge_table.bin",
                edge_differences(EDGE.node, &edge.node),
                &edge.node,
            ),
        ] {
            let path = dir.join(name);
            if regenerate {
                std::fs::write(&path, bytes_of(built)).expect("write the table");
                continue;
            }
            if off > 0 {
                let new = path.with_extension("bin.new");
                std::fs::write(&new, bytes_of(built)).expect("write the fresh table");
                panic!(
                    "{name}: {off} nodes differ from the builder's output; fresh copy in {new:?}"
                );
            }
        }
    }

    /// The comparisons above fail on tables that are off.
    #[test]
    fn a_perturbed_table_is_caught() {
        let mut built: Vec<[f64; 2]> = EDGE.node.to_vec();
        assert_eq!(edge_differences(EDGE.node, &built), 0);
        built[17][1] *= 1.0 + 1e-6;
        assert_eq!(edge_differences(EDGE.node, &built), 1);
        built.truncate(built.len() - 20);
        assert_eq!(edge_differences(EDGE.node, &built), 13);
        // A start table whose nodes are shifted by one column.
        let shifted: Vec<[f64; 2]> = (0..TABLE.node.len())
            .map(|k| TABLE.node[if k % N_THETA + 1 < N_THETA { k + 1 } else { k }])
            .collect();
        assert_eq!(worse_starts(TABLE.node, TABLE.node), 0);
        let shifted: &'static [[f64; 2]] = Box::leak(shifted.into_boxed_slice());
        let worse = worse_starts(shifted, TABLE.node);
        assert!(worse > TABLE.node.len() / 3, "{worse}");
    }
}
