//! Shared test helpers: the case families and an independent high-precision
//! reference solver (double-double arithmetic, adaptive Gauss-Legendre
//! quadrature, Newton on the raw state equations).
#![allow(dead_code, clippy::needless_range_loop)]

pub mod mp;

use nalgebra::Vector3;
use tangent::rng::SplitMix64;

/// A seeded case: 3-D data and the bound.
pub type Case3 = (Vector3<f64>, Vector3<f64>, f64);

fn unit(g: &mut SplitMix64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn perpendicular(g: &mut SplitMix64, d: &Vector3<f64>) -> Vector3<f64> {
    let v = unit(g);
    let p = v - d * d.dot(&v);
    p / p.norm()
}

fn log_uniform(g: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
    10f64.powf(g.uniform(lo.log10(), hi.log10()))
}

/// The case families of the issue, each drawn from its own seed.
pub fn family(name: &str, n: usize, seed: u64) -> Vec<Case3> {
    let mut g = SplitMix64::new(seed);
    (0..n)
        .map(|_| match name {
            // The bench distribution.
            "uniform" => {
                let w = Vector3::new(
                    g.uniform(-1.0, 1.0),
                    g.uniform(-1.0, 1.0),
                    g.uniform(-1.0, 1.0),
                );
                (
                    w,
                    Vector3::new(
                        g.uniform(-1.0, 1.0),
                        g.uniform(-1.0, 1.0),
                        g.uniform(-1.0, 1.0),
                    ),
                    2.0,
                )
            }
            // Velocity at an angle 1e-15..1e-3 to the position line, either way
            // along it: near bang-bang controls.
            "near_colinear" => {
                let d = unit(&mut g);
                let p = perpendicular(&mut g, &d);
                let angle = log_uniform(&mut g, 1e-15, 1e-3);
                let speed =
                    g.uniform(0.05, 2.0) * if g.uniform(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
                let w = d * g.uniform(0.1, 2.0);
                (w, (d * angle.cos() + p * angle.sin()) * speed, 1.0)
            }
            // Moving towards the goal at about the braking speed |z|^2 = 2 rbar |w|,
            // off by a relative 1e-12..1e-2 along and 1e-12..1e-2 across.
            "switching_surface" => {
                let d = unit(&mut g);
                let p = perpendicular(&mut g, &d);
                let rbar = 1.5;
                let l = g.uniform(0.1, 2.0);
                let along = log_uniform(&mut g, 1e-12, 1e-2)
                    * if g.uniform(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
                let across = log_uniform(&mut g, 1e-12, 1e-2);
                let speed = (2.0 * rbar * l).sqrt() * (1.0 + along);
                (d * l, -d * speed + p * (speed * across), rbar)
            }
            // |z0|^2 / (rbar |w0|) from 1e-10 to 1e10, random directions.
            "extreme_ratio" => {
                let (dw, dz) = (unit(&mut g), unit(&mut g));
                let ratio = log_uniform(&mut g, 1e-10, 1e10);
                let w = g.uniform(0.1, 2.0);
                (dw * w, dz * (ratio * w).sqrt(), 1.0)
            }
            // |w0| from 1e-9 to 1e9, rbar from 1e-3 to 1e3, |z0| of the matching
            // scale sqrt(rbar |w0|) times 0.1..3 (the shape stays moderate;
            // extreme shapes are the family above).
            "magnitudes" => {
                let (dw, dz) = (unit(&mut g), unit(&mut g));
                let (w, rbar) = (
                    log_uniform(&mut g, 1e-9, 1e9),
                    log_uniform(&mut g, 1e-3, 1e3),
                );
                (dw * w, dz * ((rbar * w).sqrt() * g.uniform(0.1, 3.0)), rbar)
            }
            // Colinear data and zero position or velocity (the 1-D cases).
            "colinear" => {
                let d = unit(&mut g);
                let k = g.uniform(-3.0, 3.0);
                let w = d * g.uniform(-2.0, 2.0);
                match (g.next_u64() % 3) as u8 {
                    0 => (w, w * k, 1.0),
                    1 => (w, Vector3::zeros(), 1.0),
                    _ => (Vector3::zeros(), d * k, 1.0),
                }
            }
            other => panic!("unknown family {other}"),
        })
        .collect()
}

/// Every family, for loops.
pub const FAMILIES: [&str; 6] = [
    "uniform",
    "near_colinear",
    "switching_surface",
    "extreme_ratio",
    "magnitudes",
    "colinear",
];

// ---------------------------------------------------------------- reference

/// Double-double number `hi + lo` (about 106 bits), from error-free
/// transformations (Knuth's two-sum, fused multiply-add two-product).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct D {
    hi: f64,
    lo: f64,
}

impl D {
    /// The leading part.
    pub fn hi(self) -> f64 {
        self.hi
    }
    fn two_sum(a: f64, b: f64) -> D {
        let s = a + b;
        let bb = s - a;
        D {
            hi: s,
            lo: (a - (s - bb)) + (b - bb),
        }
    }
    fn renorm(hi: f64, lo: f64) -> D {
        let s = hi + lo;
        D {
            hi: s,
            lo: lo - (s - hi),
        }
    }
    /// Square root (one Newton correction of the f64 root).
    pub fn sqrt(self) -> D {
        if self.hi <= 0.0 {
            return D { hi: 0.0, lo: 0.0 };
        }
        let r = self.hi.sqrt();
        let rr = D::from(r) * r;
        let e = (self - rr).hi / (2.0 * r);
        D::renorm(r, e)
    }
}

impl From<f64> for D {
    fn from(x: f64) -> D {
        D { hi: x, lo: 0.0 }
    }
}

impl std::ops::Add for D {
    type Output = D;
    fn add(self, o: D) -> D {
        let s = D::two_sum(self.hi, o.hi);
        let t = D::two_sum(self.lo, o.lo);
        let s = D::renorm(s.hi, s.lo + t.hi);
        D::renorm(s.hi, s.lo + t.lo)
    }
}
impl std::ops::Neg for D {
    type Output = D;
    fn neg(self) -> D {
        D {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}
impl std::ops::Sub for D {
    type Output = D;
    fn sub(self, o: D) -> D {
        self + (-o)
    }
}
impl std::ops::Mul for D {
    type Output = D;
    fn mul(self, o: D) -> D {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p);
        D::renorm(p, e + (self.hi * o.lo + self.lo * o.hi))
    }
}
impl std::ops::Div for D {
    type Output = D;
    fn div(self, o: D) -> D {
        let q1 = self.hi / o.hi;
        let r = self - o * D::from(q1);
        let q2 = r.hi / o.hi;
        let r = r - o * D::from(q2);
        let q3 = r.hi / o.hi;
        D::renorm(q1, q2) + D::from(q3)
    }
}
impl std::ops::Mul<f64> for D {
    type Output = D;
    fn mul(self, o: f64) -> D {
        self * D::from(o)
    }
}
impl std::ops::Div<f64> for D {
    type Output = D;
    fn div(self, o: f64) -> D {
        self / D::from(o)
    }
}
impl std::ops::AddAssign for D {
    fn add_assign(&mut self, o: D) {
        *self = *self + o;
    }
}
impl std::ops::SubAssign for D {
    fn sub_assign(&mut self, o: D) {
        *self = *self - o;
    }
}

/// A double-double number from an f64.
pub fn d(x: f64) -> D {
    D::from(x)
}

/// Gauss-Legendre rule on [-1, 1] with nodes by Newton in double-double.
pub fn gauss_legendre(n: usize) -> Vec<(D, D)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = d((std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos());
        let mut dp = d(0.0);
        for _ in 0..8 {
            let (mut p0, mut p1) = (d(1.0), x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = (x * p1 * (2.0 * kf - 1.0) - p0 * (kf - 1.0)) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = (x * p1 - p0) * (n as f64) / (x * x - d(1.0));
            x -= p1 / dp;
        }
        let w = d(2.0) / ((d(1.0) - x * x) * dp * dp);
        out.push((x, w));
    }
    out
}

thread_local! {
    static RULE: Vec<(D, D)> = gauss_legendre(32);
}

/// The moments and their derivatives, in double-double, on panels graded
/// geometrically about the point where the control turns fastest.
fn moments_with_derivatives(p: [D; 2]) -> Moments {
    let c = p[0] * p[0] + p[1] * p[1];
    let mut cuts: Vec<D> = [0.0, 0.25, 0.5, 0.75, 1.0].map(d).to_vec();
    if c.hi() > 0.0 {
        // The turn's centre in double-double: near bang-bang its half-width
        // |p2| / c is far below the rounding of an f64 centre.
        let sc = -p[0] / c;
        let hw = (p[1].hi().abs() / c.hi()).max(1e-300);
        cuts.push(sc);
        for k in 0..1100 {
            let h = hw * 2f64.powi(k);
            if h > 2.0 {
                break;
            }
            cuts.push(sc + d(h));
            cuts.push(sc - d(h));
        }
    }
    let mut cuts: Vec<D> = cuts
        .into_iter()
        .filter(|s| (s.hi(), s.lo) >= (0.0, 0.0) && (s.hi(), s.lo) <= (1.0, 0.0))
        .collect();
    cuts.sort_by(|x, y| x.hi().total_cmp(&y.hi()).then(x.lo.total_cmp(&y.lo)));
    cuts.dedup();
    let mut a = [d(0.0), d(0.0)];
    let mut b = [d(0.0), d(0.0)];
    let mut da = [[d(0.0); 2]; 2];
    let mut db = [[d(0.0); 2]; 2];
    RULE.with(|rule| {
        for win in cuts.windows(2) {
            let (lo, hi) = (win[0], win[1]);
            let half = (hi - lo) / 2.0;
            let mid = (hi + lo) / 2.0;
            for (x, w) in rule {
                let s = mid + half * *x;
                let v0 = d(1.0) + p[0] * s;
                let v1 = p[1] * s;
                let n = (v0 * v0 + v1 * v1).sqrt();
                let ww = half * *w / n;
                a[0] += ww * v0;
                a[1] += ww * v1;
                let wb = ww * (d(1.0) - s);
                b[0] += wb * v0;
                b[1] += wb * v1;
                // du/dP_j = s (I - u u^T) e_j / n, and I - u u^T = u' u'^T
                // with u' = (-v1, v0) / n.
                let up = [-v1 / n, v0 / n];
                for i in 0..2 {
                    for j in 0..2 {
                        let m = ww * s * up[i] * up[j];
                        da[i][j] += m;
                        db[i][j] += m * (d(1.0) - s);
                    }
                }
            }
        }
    });
    Moments { a, b, da, db }
}

/// `A`, `B` and their derivatives `dA/dP`, `dB/dP` (`[i][j] = d out_i / d P_j`).
struct Moments {
    a: [D; 2],
    b: [D; 2],
    da: [[D; 2]; 2],
    db: [[D; 2]; 2],
}

/// `A = Int_0^1 u`, `B = Int_0^1 (1 - s) u`, `u = (1 + P s) / |1 + P s|`, in
/// double-double, on panels graded geometrically about the point where the
/// control turns fastest.
pub fn reference_moments(p: [D; 2]) -> ([D; 2], [D; 2]) {
    let m = moments_with_derivatives(p);
    (m.a, m.b)
}

/// Residual of the state equations in unknowns `(v, P)`, `v = T R` (complex):
/// `z + v A(P) = 0`, `w - |v| v B(P) = 0` (scaled problem, rbar = 1), and
/// its Jacobian in closed form from the moments' derivatives (differences
/// could not resolve the near-null direction at the switching surface).
fn state_residual_and_jacobian(u: &[D; 4], w: [D; 2], z: [D; 2]) -> ([D; 4], [[D; 4]; 4]) {
    let m = moments_with_derivatives([u[2], u[3]]);
    let (a, b) = (m.a, m.b);
    let (v0, v1) = (u[0], u[1]);
    let t = (v0 * v0 + v1 * v1).sqrt();
    let vb = [v0 * b[0] - v1 * b[1], v0 * b[1] + v1 * b[0]];
    let r = [
        z[0] + v0 * a[0] - v1 * a[1],
        z[1] + v0 * a[1] + v1 * a[0],
        w[0] - t * vb[0],
        w[1] - t * vb[1],
    ];
    let mut jac = [[d(0.0); 4]; 4];
    // d/dv0, d/dv1: f1 = v A (complex product); f2 = -|v| v B.
    jac[0][0] = a[0];
    jac[1][0] = a[1];
    jac[0][1] = -a[1];
    jac[1][1] = a[0];
    for (k, (dv0, dv1)) in [(d(1.0), d(0.0)), (d(0.0), d(1.0))].into_iter().enumerate() {
        let dt = (v0 * dv0 + v1 * dv1) / t;
        let dvb = [dv0 * b[0] - dv1 * b[1], dv0 * b[1] + dv1 * b[0]];
        jac[2][k] = -(dt * vb[0] + t * dvb[0]);
        jac[3][k] = -(dt * vb[1] + t * dvb[1]);
    }
    for j in 0..2 {
        let (dax, day) = (m.da[0][j], m.da[1][j]);
        let (dbx, dby) = (m.db[0][j], m.db[1][j]);
        jac[0][2 + j] = v0 * dax - v1 * day;
        jac[1][2 + j] = v0 * day + v1 * dax;
        jac[2][2 + j] = -(t * (v0 * dbx - v1 * dby));
        jac[3][2 + j] = -(t * (v0 * dby + v1 * dbx));
    }
    (r, jac)
}

fn solve4(mut m: [[D; 4]; 4], mut r: [D; 4]) -> [D; 4] {
    for col in 0..4 {
        let piv = (col..4)
            .max_by(|&i, &j| m[i][col].hi().abs().total_cmp(&m[j][col].hi().abs()))
            .unwrap();
        m.swap(col, piv);
        r.swap(col, piv);
        for row in col + 1..4 {
            let f = m[row][col] / m[col][col];
            for k in col..4 {
                let t = m[col][k];
                m[row][k] -= f * t;
            }
            let t = r[col];
            r[row] -= f * t;
        }
    }
    let mut x = [d(0.0); 4];
    for row in (0..4).rev() {
        let mut s = r[row];
        for k in row + 1..4 {
            s -= m[row][k] * x[k];
        }
        x[row] = s / m[row][row];
    }
    x
}

/// `P` from the grid's unknowns `(xi, eta)`: `log(1 + P) = xi + i y`,
/// `y = 4 atan(exp(eta))` (eta = 0 is bang-bang, large eta the set that
/// collapses onto the switching surface).
fn p_of(x: [f64; 2]) -> [f64; 2] {
    let y = 4.0 * x[1].exp().atan();
    let r = x[0].exp();
    [r * y.cos() - 1.0, r * y.sin()]
}

/// A point of the coarse grid: the exact solution of the unit problem
/// `w = (1, 0)`, `z = J` whose control has slope `P`: unknowns `(v, P)`
/// (`v = T R`), its `J`, and `(ln|G|, kappa)` of `G = J + sqrt 2`.
type GridPoint = ([D; 4], [f64; 2], [f64; 2]);

/// `sqrt 2` in double-double.
fn sqrt2() -> D {
    D {
        hi: std::f64::consts::SQRT_2,
        lo: -9.667_293_313_452_913e-17,
    }
}

/// `(ln|G|, kappa = Re G / |G|^2)` of `G = J + sqrt 2`, `J` in double-double.
/// Near the switching surface (`G -> 0`) `arg G` tends to `pi/2` wherever
/// along the set that collapses there the control lies; `kappa` tells where.
fn surface_coordinates(j: [D; 2]) -> [f64; 2] {
    let g = [j[0] + sqrt2(), j[1]];
    let n2 = g[0] * g[0] + g[1] * g[1];
    [0.5 * n2.hi().ln(), (g[0] / n2).hi()]
}

/// `J` in double-double with the given `(ln|G|, kappa)` and `Im G >= 0`.
fn from_surface_coordinates(c: [f64; 2]) -> [D; 2] {
    let ng = d(c[0].exp());
    let re = d(c[1]) * ng * ng;
    let im = (ng * ng - re * re).sqrt();
    [re - sqrt2(), im]
}

/// Data closer than this to the switching surface (`|G|`) are reached
/// along a line in `(ln|G|, kappa)`, farther data along a line in `J`.
const NEAR_SURFACE: f64 = 1e-2;

/// The coarse grid over `xi in [-30, 15]`, `eta in [0, 35]`, steps of 1/2
/// (the region of the optimal controls of every family), computed once.
/// From the model's data at `T = 1`, `R = 1` (`w = B`, `z = -A`), scaled
/// by `k = |B|^(-1/2)` and turned by `conj(B) / |B|` onto `w = (1, 0)`.
fn grid() -> &'static [GridPoint] {
    use rayon::prelude::*;
    static GRID: std::sync::OnceLock<Vec<GridPoint>> = std::sync::OnceLock::new();
    GRID.get_or_init(|| {
        let points: Vec<[f64; 2]> = (0..=90)
            .flat_map(|i| (0..=70).map(move |j| [-30.0 + 0.5 * i as f64, 0.5 * j as f64]))
            .collect();
        points
            .par_iter()
            .filter_map(|&x| {
                let p = p_of(x);
                let (a, b) = reference_moments([d(p[0]), d(p[1])]);
                let nb = (b[0] * b[0] + b[1] * b[1]).sqrt();
                let k = d(1.0) / nb.sqrt();
                // R = conj(B) / |B|, v = k R; z = -k R A.
                let r = [b[0] / nb, -b[1] / nb];
                let zd = [
                    -(k * (r[0] * a[0] - r[1] * a[1])),
                    -(k * (r[0] * a[1] + r[1] * a[0])),
                ];
                let z = [zd[0].hi(), zd[1].hi()];
                let u = [k * r[0], k * r[1], d(p[0]), d(p[1])];
                let c = surface_coordinates(zd);
                (z.iter().chain(&c).all(|v| v.is_finite()) && z[1] >= 0.0).then_some((u, z, c))
            })
            .collect()
    })
}

/// Damped Newton in double-double on the state equations from `u`
/// (closed-form Jacobian, the step halved until the residual falls): `u`
/// and the residual (relative to the data's scale) after the last step.
fn state_newton(mut u: [D; 4], w: [D; 2], z: [D; 2], tol: f64) -> ([D; 4], f64) {
    let scale = z[0].hi().hypot(z[1].hi()).max(w[0].hi().hypot(w[1].hi()));
    let size = |r: &[D; 4]| r.iter().map(|x| x.hi().abs()).fold(0.0, f64::max) / scale;
    let (mut r, mut jac) = state_residual_and_jacobian(&u, w, z);
    for _ in 0..40 {
        // (NaN stops too.)
        if size(&r).partial_cmp(&tol) != Some(std::cmp::Ordering::Greater) {
            break;
        }
        let step = solve4(jac, [-r[0], -r[1], -r[2], -r[3]]);
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..20 {
            let mut trial = u;
            for j in 0..4 {
                trial[j] += step[j] * lambda;
            }
            let (rt, jt) = state_residual_and_jacobian(&trial, w, z);
            if size(&rt) < size(&r) {
                (u, r, jac, accepted) = (trial, rt, jt, true);
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    (u, size(&r))
}

/// The unit problem's solution at `J = jd`, continued from a grid point's
/// (`u` at `start`, whose surface coordinates are `start_c`) along a line in
/// `J`, or in `(ln|G|, kappa)` when the data is `near` the switching surface;
/// `None` when a step cannot be taken even at 1/1024 of the way.
fn continuation(
    mut u: [D; 4],
    start: [f64; 2],
    start_c: [f64; 2],
    jd: [D; 2],
    target: [f64; 2],
    near: bool,
) -> Option<[D; 4]> {
    let j = [jd[0].hi(), jd[1].hi()];
    let at = |lambda: f64| -> [D; 2] {
        if near {
            from_surface_coordinates([
                start_c[0] + lambda * (target[0] - start_c[0]),
                start_c[1] + lambda * (target[1] - start_c[1]),
            ])
        } else {
            [
                d(start[0]) + (d(j[0]) - d(start[0])) * lambda,
                d(start[1]) + (d(j[1]) - d(start[1])) * lambda,
            ]
        }
    };
    let unit_w = [d(1.0), d(0.0)];
    let (mut lambda, mut step) = (0.0f64, 0.25f64);
    while lambda < 1.0 {
        let next = (lambda + step).min(1.0);
        let zn = if next == 1.0 { jd } else { at(next) };
        let (un, rn) = state_newton(u, unit_w, zn, 1e-20);
        if rn <= 1e-20 {
            (u, lambda) = (un, next);
            step = (2.0 * step).min(0.5);
        } else {
            step *= 0.5;
            if step < 1.0 / 1024.0 {
                return None;
            }
        }
    }
    Some(u)
}

/// High-precision minimum time for planar data (already scaled to rbar = 1,
/// `w = (wx, 0)` with `wx > 0`), from the data alone: the grid point
/// nearest the data's shape, a continuation of the unit problem from that
/// shape to the data's ([`continuation`]), then Newton on the data itself.
/// Returns `(T, residual after the final step)`, the residual relative to
/// the data's scale, or `None` where the continuation cannot reach the data
/// (most data within 1e-2 of the switching surface, and near-colinear data
/// whose shape is far from every grid point's).
pub fn reference_time(w: [f64; 2], z: [f64; 2]) -> Option<(f64, f64)> {
    reference_time_dd([d(w[0]), d(w[1])], [d(z[0]), d(z[1])])
}

/// [`reference_time`] on data given in double-double (3-D data reduced to
/// the plane without the reduction's f64 rounding, [`reduce_dd`]).
pub fn reference_time_dd(wd: [D; 2], zd: [D; 2]) -> Option<(f64, f64)> {
    // The data's J = z conj(w) / |w|^(3/2) = z / sqrt(wx).
    let sw = wd[0].sqrt();
    let jd = [zd[0] / sw, zd[1] / sw];
    let j = [jd[0].hi(), jd[1].hi()];
    let target = surface_coordinates(jd);
    let near = target[0] < NEAR_SURFACE.ln();
    let distance = |p: &GridPoint| {
        if near {
            (p.2[0] - target[0]).abs() + (p.2[1] - target[1]).abs() / (1.0 + target[1].abs())
        } else {
            (p.1[0] - j[0]).hypot(p.1[1] - j[1])
        }
    };
    // (More starts, the next nearest grid points, reach no further.)
    let &(u, start, start_c) = grid()
        .iter()
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
        .expect("the grid is not empty");
    let u = continuation(u, start, start_c, jd, target, near)?;
    // Scale the unit solution to the data (T scales with sqrt(wx)) and
    // finish on the data itself.
    let u = [u[0] * sw, u[1] * sw, u[2], u[3]];
    Some(finish(u, wd, zd))
}

/// A state residual of the reference's Newton below which its root is
/// certified: far below the ~1e-16 at which Newton stops when it cannot
/// move along the near-null direction, so a root of the data given.
pub const CERTIFIED_RESIDUAL: f64 = 1e-26;

/// Newton in double-double on the data's state equations from `u`:
/// `(T, residual after the final step)`.
fn finish(u: [D; 4], w: [D; 2], z: [D; 2]) -> (f64, f64) {
    let (u, res) = state_newton(u, w, z, 1e-29);
    ((u[0] * u[0] + u[1] * u[1]).sqrt().hi(), res)
}

/// The same Newton started from a given solution `(T, rotation, P)`: the
/// accuracy of a root found, not whether it is the right one (for the data
/// [`reference_time`] cannot reach from its own start).
pub fn reference_time_from(
    w: [f64; 2],
    z: [f64; 2],
    t: f64,
    rot: [f64; 2],
    p: [f64; 2],
) -> (f64, f64) {
    reference_time_from_dd([d(w[0]), d(w[1])], [d(z[0]), d(z[1])], t, rot, p)
}

/// [`reference_time_from`] on data given in double-double.
pub fn reference_time_from_dd(
    w: [D; 2],
    z: [D; 2],
    t: f64,
    rot: [f64; 2],
    p: [f64; 2],
) -> (f64, f64) {
    let u = [d(t * rot[0]), d(t * rot[1]), d(p[0]), d(p[1])];
    finish(u, w, z)
}

/// The scaled planar data `(|w0|, 0)`, `(w0 . z0 / |w0|, z_perp)` over
/// `rbar` of 3-D data, the first three in double-double from the components
/// (the f64 reduction's rounding of them moves `T` by its condition next to
/// the switching surface); `z_perp`, which does not cancel, as the f64
/// reduction gives it.
pub fn reduce_dd(
    w0: &nalgebra::Vector3<f64>,
    z0: &nalgebra::Vector3<f64>,
    z_perp: f64,
    rbar: f64,
) -> ([D; 2], [D; 2]) {
    let (mut sq, mut dot) = (d(0.0), d(0.0));
    for i in 0..3 {
        sq += d(w0[i]) * d(w0[i]);
        dot += d(w0[i]) * d(z0[i]);
    }
    let norm = sq.sqrt();
    let r = d(rbar);
    ([norm / r, d(0.0)], [dot / norm / r, d(z_perp) / r])
}
