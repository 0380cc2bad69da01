//! A second, independent reference for planar data in multiple precision
//! (astro-float, 448 bits, about 134 digits), for the data on which the
//! double-double reference cannot converge: next to the 1-D switching
//! curve and within about 1e-11 of colinear (and where `|P|` passes through
//! infinity, near 1e-8), the Jacobian's condition passes what 106 bits
//! resolve.
//!
//! Unknowns `v' = T R P/|P|` and `Q = 1/P` (complex): the control
//! `u = (1 + P s)/|1 + P s| = (P/|P|) (Q + s)/|Q + s|` is smooth through
//! `|P| = infinity` (`Q = 0`), and the state equations read
//! `z + v' A'(Q) = 0`, `w - |v'| v' B'(Q) = 0` with
//! `A' = Int_0^1 (Q + s)/|Q + s| ds` and `B' = Int_0^1 (1 - s)(Q + s)/|Q + s| ds`
//! in closed form (`Q = a + i b`, `rho = |Q + s|`, `L = asinh((a + s)/|b|)`):
//! `A' = [rho] + i b [L]` and `Int s (Q + s)/|Q + s| = [((a + s) rho - b^2 L)/2 - a rho] + i b [rho - a L]`,
//! each bracket taken from `s = 0` to `1`.
//!
//! Newton from the f64 solver's answer does not converge there (it is a
//! near-root in a valley of the residual, with `T` off by up to 2e-8), so
//! the data is reached by continuation in its perpendicular velocity from
//! 1e-3 of the velocity along `w`, where Newton converges at once.
//!
//! A root of the state equations with this control is an extremal of the
//! linear time-optimal problem, hence its unique minimum time: a `T` whose
//! residual falls below 1e-100 is certified, whatever path led to it.

use astro_float::{BigFloat, Consts, RoundingMode};

/// Continuation steps at most, taken or halved: a path that needs more is
/// given up (as one that needs steps below 1e-6 of a decade).
const STEPS: usize = 300;

/// Working precision in bits.
const PREC: usize = 448;
const RM: RoundingMode = RoundingMode::ToEven;

type F = BigFloat;

fn f(x: f64) -> F {
    BigFloat::from_f64(x, PREC)
}
fn add(a: &F, b: &F) -> F {
    a.add(b, PREC, RM)
}
fn sub(a: &F, b: &F) -> F {
    a.sub(b, PREC, RM)
}
fn mul(a: &F, b: &F) -> F {
    a.mul(b, PREC, RM)
}
fn div(a: &F, b: &F) -> F {
    a.div(b, PREC, RM)
}
fn sqrt(a: &F) -> F {
    a.sqrt(PREC, RM)
}
fn hypot(a: &F, b: &F) -> F {
    sqrt(&add(&mul(a, a), &mul(b, b)))
}

/// The nearest f64 (through the decimal form, 134 digits).
pub fn to_f64(x: &F) -> f64 {
    format!("{x}").parse().unwrap_or(f64::NAN)
}

/// `A'(Q)`, `B'(Q)` as `[re, im]` pairs (`Im Q != 0`).
fn moments(q: &[F; 2], cc: &mut Consts) -> ([F; 2], [F; 2]) {
    let (a, b) = (&q[0], &q[1]);
    let beta = b.abs();
    let one = f(1.0);
    let half = f(0.5);
    let b2 = mul(b, b);
    // Per end point s = 0, 1: y = a + s, rho, L.
    let ends: Vec<(F, F, F)> = [a.clone(), add(a, &one)]
        .into_iter()
        .map(|y| {
            let rho = hypot(&y, b);
            let l = div(&y, &beta).asinh(PREC, RM, cc);
            (y, rho, l)
        })
        .collect();
    let diff = |g: &dyn Fn(&(F, F, F)) -> F| sub(&g(&ends[1]), &g(&ends[0]));
    let a_re = diff(&|(_, rho, _)| rho.clone());
    let a_im = mul(b, &diff(&|(_, _, l)| l.clone()));
    let s_re =
        diff(&|(y, rho, l)| sub(&mul(&half, &sub(&mul(y, rho), &mul(&b2, l))), &mul(a, rho)));
    let s_im = mul(b, &diff(&|(_, rho, l)| sub(rho, &mul(a, l))));
    let b_re = sub(&a_re, &s_re);
    let b_im = sub(&a_im, &s_im);
    ([a_re, a_im], [b_re, b_im])
}

fn cmul(x: &[F; 2], y: &[F; 2]) -> [F; 2] {
    [
        sub(&mul(&x[0], &y[0]), &mul(&x[1], &y[1])),
        add(&mul(&x[0], &y[1]), &mul(&x[1], &y[0])),
    ]
}

/// The residual `[z + v' A', w - |v'| v' B']` at `u = (v', Q)`.
fn residual(u: &[F; 4], w: &[F; 2], z: &[F; 2], cc: &mut Consts) -> [F; 4] {
    let v = [u[0].clone(), u[1].clone()];
    let (a, b) = moments(&[u[2].clone(), u[3].clone()], cc);
    let va = cmul(&v, &a);
    let t = hypot(&v[0], &v[1]);
    let vb = cmul(&v, &b);
    [
        add(&z[0], &va[0]),
        add(&z[1], &va[1]),
        sub(&w[0], &mul(&t, &vb[0])),
        sub(&w[1], &mul(&t, &vb[1])),
    ]
}

/// The residual relative to the data's scale.
fn size(r: &[F; 4], w: &[F; 2], z: &[F; 2]) -> f64 {
    let (nz, nw) = (to_f64(&hypot(&z[0], &z[1])), to_f64(&hypot(&w[0], &w[1])));
    let (rz, rw) = (to_f64(&hypot(&r[0], &r[1])), to_f64(&hypot(&r[2], &r[3])));
    (rz / nz.max(f64::MIN_POSITIVE)).max(rw / nw.max(f64::MIN_POSITIVE))
}

/// Gaussian elimination with partial pivoting.
fn solve4(mut m: Vec<Vec<F>>, mut r: Vec<F>) -> Option<Vec<F>> {
    for col in 0..4 {
        let piv = (col..4)
            .max_by(|&i, &j| to_f64(&m[i][col].abs()).total_cmp(&to_f64(&m[j][col].abs())))?;
        m.swap(col, piv);
        r.swap(col, piv);
        if m[col][col].is_zero() {
            return None;
        }
        for row in col + 1..4 {
            let g = div(&m[row][col], &m[col][col]);
            for k in col..4 {
                let t = mul(&g, &m[col][k]);
                m[row][k] = sub(&m[row][k], &t);
            }
            let t = mul(&g, &r[col]);
            r[row] = sub(&r[row], &t);
        }
    }
    let mut x = vec![f(0.0); 4];
    for row in (0..4).rev() {
        let mut s = r[row].clone();
        for k in row + 1..4 {
            s = sub(&s, &mul(&m[row][k], &x[k]));
        }
        x[row] = div(&s, &m[row][row]);
    }
    Some(x)
}

/// Damped Newton on the state equations from `u`, at most `iterations`
/// steps, the Jacobian by differences of step 1e-70 relative: `u` and the
/// final residual (relative to the data's scale).
fn newton(
    mut u: [F; 4],
    w: &[F; 2],
    z: &[F; 2],
    iterations: usize,
    cc: &mut Consts,
) -> ([F; 4], f64) {
    let mut r = residual(&u, w, z, cc);
    let mut res = size(&r, w, z);
    let rel = f(1e-70);
    for _ in 0..iterations {
        if res < 1e-110 {
            break;
        }
        let mut jac = vec![vec![f(0.0); 4]; 4];
        for j in 0..4 {
            let mut h = mul(&rel, &u[j].abs());
            if h.is_zero() {
                h = f(1e-90);
            }
            let mut up = u.clone();
            up[j] = add(&up[j], &h);
            let rp = residual(&up, w, z, cc);
            for i in 0..4 {
                jac[i][j] = div(&sub(&rp[i], &r[i]), &h);
            }
        }
        let Some(step) = solve4(jac, r.iter().map(|x| x.neg()).collect()) else {
            break;
        };
        let mut lambda = f(1.0);
        let mut taken = false;
        for _ in 0..80 {
            let trial: [F; 4] = std::array::from_fn(|j| add(&u[j], &mul(&lambda, &step[j])));
            // Stay off the bang-bang cut (Im Q = 0), where the forms divide.
            if !trial[3].is_zero() {
                let rt = residual(&trial, w, z, cc);
                let rs = size(&rt, w, z);
                if rs < res {
                    (u, r, res, taken) = (trial, rt, rs, true);
                    break;
                }
            }
            lambda = mul(&lambda, &f(0.5));
        }
        if !taken {
            break;
        }
    }
    (u, res)
}

/// The minimum time of the planar data `w = (wx, 0)`, `z = (z1, zp)`
/// (rbar = 1), continued in 448 bits from `zp0 = 1e-3 |z1|` (same sign),
/// where Newton from the f64 solver's answer certifies at once, down to
/// `zp` in geometric steps that shrink where Newton does not certify
/// (residual below 1e-100) and grow where it does. `None` when the steps
/// shrink below 1e-6 of a decade or run out: near `zp = 5e-6 |z1|` the path of some
/// data passes so close to `Q = 0`, where the moments are not smooth, that
/// it cannot be followed.
pub fn time_continued(wx: f64, z1: f64, zp: f64) -> Option<(F, f64)> {
    time_continued_exact([f(wx), f(z1), f(zp)])
}

/// The planar data `(|w0|, z0 . w0 / |w0|, |z0 - z1 w0/|w0||)` of 3-D data
/// (rbar = 1), reduced in 448 bits.
pub fn reduce_exact(w0: [f64; 3], z0: [f64; 3]) -> [F; 3] {
    let dot =
        |a: [f64; 3], b: [f64; 3]| (0..3).fold(f(0.0), |s, i| add(&s, &mul(&f(a[i]), &f(b[i]))));
    let wx = sqrt(&dot(w0, w0));
    let z1 = div(&dot(w0, z0), &wx);
    let zp = sqrt(&sub(&dot(z0, z0), &mul(&z1, &z1)));
    [wx, z1, zp]
}

/// [`time_continued`] on data given in 448 bits (`zp > 0`).
pub fn time_continued_exact(data: [F; 3]) -> Option<(F, f64)> {
    use nalgebra::Vector2;
    let mut cc = Consts::new().expect("astro-float constants");
    let [wxf, z1f, zpf] = data;
    let (wx, z1, zp) = (to_f64(&wxf), to_f64(&z1f), to_f64(&zpf));
    let zp0 = zp.signum() * 1e-3 * z1.abs();
    let s = tangent::solve(&Vector2::new(wx, 0.0), &Vector2::new(z1, zp0), 1.0).ok()?;
    let tangent::Case::Planar {
        p_normalized: p, ..
    } = s.case
    else {
        return None;
    };
    let (t, rot) = (s.t_final(), [s.law.e.x, s.law.e.y]);
    let pp = [f(p[0]), f(p[1])];
    let pn = hypot(&pp[0], &pp[1]);
    let ph = [div(&pp[0], &pn), div(&pp[1], &pn)];
    let v = cmul(&[mul(&f(t), &f(rot[0])), mul(&f(t), &f(rot[1]))], &ph);
    let pn2 = mul(&pn, &pn);
    let start = [
        v[0].clone(),
        v[1].clone(),
        div(&pp[0], &pn2),
        div(&pp[1], &pn2).neg(),
    ];
    let w = [wxf, f(0.0)];
    let data = |zp: &F| [z1f.clone(), zp.clone()];
    let (mut u, res) = newton(start, &w, &data(&f(zp0)), 40, &mut cc);
    if res > 1e-100 {
        return None;
    }
    // log10 of |zp| / |zp0|, walked from 0 to `goal` (< 0).
    let goal = (zp / zp0).log10();
    let (mut at, mut step) = (0.0f64, -0.25f64);
    let ten = f(10.0);
    let zp_at = |e: f64, cc: &mut Consts| -> F {
        if e == goal {
            zpf.clone()
        } else {
            mul(&f(zp0), &ten.pow(&f(e), PREC, RM, cc))
        }
    };
    let mut res = res;
    let mut previous: Option<([F; 4], f64)> = None;
    for _ in 0..STEPS {
        if at <= goal {
            return Some((hypot(&u[0], &u[1]), res));
        }
        let next = (at + step).max(goal);
        let zn = zp_at(next, &mut cc);
        // The secant through the last two solutions predicts the next.
        let guess = match &previous {
            Some((up, ap)) => {
                let k = f((next - at) / (at - ap));
                std::array::from_fn(|j| add(&u[j], &mul(&k, &sub(&u[j], &up[j]))))
            }
            None => u.clone(),
        };
        let (un, rn) = newton(guess, &w, &data(&zn), 20, &mut cc);
        if rn < 1e-100 {
            previous = Some((u, at));
            (u, res, at) = (un, rn, next);
            step = (step * 1.5).max(-1.0);
        } else {
            step *= 0.5;
            if step > -1e-6 {
                return None;
            }
        }
    }
    None
}
