//! Shared test helpers: the case families and an independent high-precision
//! reference solver (double-double arithmetic, adaptive Gauss-Legendre
//! quadrature, Newton on the raw state equations).
#![allow(dead_code, clippy::needless_range_loop)]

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

/// `A = Int_0^1 u`, `B = Int_0^1 (1 - s) u`, `u = (1 + P s) / |1 + P s|`, in
/// double-double, on panels graded geometrically about the point where the
/// control turns fastest.
pub fn reference_moments(p: [D; 2]) -> ([D; 2], [D; 2]) {
    let (p1, p2) = (p[0].hi(), p[1].hi());
    let c = p1 * p1 + p2 * p2;
    let mut cuts = vec![0.0, 0.25, 0.5, 0.75, 1.0];
    if c > 0.0 {
        let sc = -p1 / c;
        let hw = (p2.abs() / c).max(1e-300);
        cuts.push(sc);
        for k in 0..1100 {
            let h = hw * 2f64.powi(k);
            if h > 2.0 {
                break;
            }
            cuts.push(sc + h);
            cuts.push(sc - h);
        }
    }
    let mut cuts: Vec<f64> = cuts
        .into_iter()
        .filter(|s| (0.0..=1.0).contains(s))
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut a = [d(0.0), d(0.0)];
    let mut b = [d(0.0), d(0.0)];
    RULE.with(|rule| {
        for win in cuts.windows(2) {
            let (lo, hi) = (d(win[0]), d(win[1]));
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
            }
        }
    });
    (a, b)
}

/// Residual of the state equations in unknowns `(v, P)`, `v = T R` (complex):
/// `z + v A(P) = 0`, `w - |v| v B(P) = 0` (scaled problem, rbar = 1).
fn state_residual(u: &[D; 4], w: [D; 2], z: [D; 2]) -> [D; 4] {
    let (a, b) = reference_moments([u[2], u[3]]);
    let (v0, v1) = (u[0], u[1]);
    let t = (v0 * v0 + v1 * v1).sqrt();
    [
        z[0] + v0 * a[0] - v1 * a[1],
        z[1] + v0 * a[1] + v1 * a[0],
        w[0] - t * (v0 * b[0] - v1 * b[1]),
        w[1] - t * (v0 * b[1] + v1 * b[0]),
    ]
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

/// High-precision minimum time for planar data (already scaled to rbar = 1):
/// Newton in double-double on the state equations, started from the fast
/// solver's `T`, rotation and `P`. Returns `(T, final residual)`.
pub fn reference_time(w: [f64; 2], z: [f64; 2], t: f64, rot: [f64; 2], p: [f64; 2]) -> (f64, f64) {
    let (wd, zd) = ([d(w[0]), d(w[1])], [d(z[0]), d(z[1])]);
    let mut u = [d(t * rot[0]), d(t * rot[1]), d(p[0]), d(p[1])];
    let scale = z[0].hypot(z[1]).max(w[0].hypot(w[1]));
    let mut res = f64::INFINITY;
    for _ in 0..10 {
        let r = state_residual(&u, wd, zd);
        res = r.iter().map(|x| x.hi().abs()).fold(0.0, f64::max) / scale;
        if res < 1e-28 {
            break;
        }
        let mut jac = [[d(0.0); 4]; 4];
        for j in 0..4 {
            let h = 1e-13 * (1.0 + u[j].hi().abs());
            let mut up = u;
            up[j] += d(h);
            let rp = state_residual(&up, wd, zd);
            for i in 0..4 {
                jac[i][j] = (rp[i] - r[i]) / h;
            }
        }
        let step = solve4(jac, [-r[0], -r[1], -r[2], -r[3]]);
        for j in 0..4 {
            u[j] += step[j];
        }
    }
    ((u[0] * u[0] + u[1] * u[1]).sqrt().hi(), res)
}
