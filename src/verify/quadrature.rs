//! Adaptive Gauss-Kronrod quadrature (7-point Gauss, 15-point Kronrod, the
//! QUADPACK `qk15` rule) of vector-valued integrands, with compensated
//! (Neumaier) sums: the forward evaluation of a claimed control law shares
//! no code with the solver's closed-form moments.

/// Kronrod nodes on `[-1, 1]` (non-negative half, the last is 0).
const XGK: [f64; 8] = [
    0.991455371120812639206854697526329,
    0.949107912342758524526189684047851,
    0.864864423359769072789712788640926,
    0.741531185599394439863864773280788,
    0.586087235467691130294144845693013,
    0.405845151377397166906606412076961,
    0.207784955007898467600689403773245,
    0.0,
];

/// Kronrod weights, for the nodes of [`XGK`].
const WGK: [f64; 8] = [
    0.022935322010529224963732008058970,
    0.063092092629978553290700663189204,
    0.104790010322250183839876322541518,
    0.140653259715525918745189590510238,
    0.169004726639267902826583426598550,
    0.190350578064785409913256402421014,
    0.204432940075298892414161999234649,
    0.209482141084727828012999174891714,
];

/// Gauss weights, for the nodes `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] = [
    0.129484966168869693270611432679082,
    0.279705391489276667901467771423780,
    0.381830050505118944950369775488975,
    0.417959183673469387755102040816327,
];

/// A compensated running sum (Neumaier).
#[derive(Debug, Clone, Copy, Default)]
pub struct Sum {
    sum: f64,
    compensation: f64,
}

impl Sum {
    /// Adds `x`.
    #[inline]
    pub fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.compensation += (self.sum - t) + x;
        } else {
            self.compensation += (x - t) + self.sum;
        }
        self.sum = t;
    }

    /// The sum.
    #[inline]
    pub fn value(&self) -> f64 {
        self.sum + self.compensation
    }
}

/// The result of [`integrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature<const M: usize> {
    /// The integral, component by component.
    pub value: [f64; M],
    /// Sum of the panels' error estimates (`|K15 - G7|`, largest component).
    pub error: f64,
    /// Panels used.
    pub panels: usize,
    /// `false` when a panel reached the depth limit with its error above
    /// its share of the tolerance.
    pub converged: bool,
}

/// Most panels [`integrate`] uses before it reports `converged: false`.
pub const MAX_PANELS: usize = 20_000;

/// Integrates `f` over `[a, b]` to an absolute error of about `tolerance`,
/// splitting at `breaks` (sorted points inside, where `f` turns fast) and
/// bisecting panels whose error exceeds their share of the tolerance, to
/// `max_depth` levels and [`MAX_PANELS`] panels. `f` returns the integrand
/// and an absolute bound on its own rounding error at that point; a panel
/// whose error estimate is at the rounding level of its sum (16 times the
/// larger of eps times its values and their rounding, times its length) is
/// accepted: bisecting it further cannot help.
pub fn integrate<const M: usize>(
    f: impl Fn(f64) -> ([f64; M], f64),
    a: f64,
    b: f64,
    breaks: &[f64],
    tolerance: f64,
    max_depth: u32,
) -> Quadrature<M> {
    let mut sums = [Sum::default(); M];
    let mut error = 0.0;
    let mut panels = 0;
    let mut converged = true;
    let length = (b - a).abs().max(f64::MIN_POSITIVE);
    let mut stack: Vec<(f64, f64, u32)> = Vec::with_capacity(64);
    let mut edges = vec![a];
    edges.extend(breaks.iter().copied().filter(|&x| x > a && x < b));
    edges.push(b);
    for w in edges.windows(2).rev() {
        stack.push((w[0], w[1], 0));
    }
    while let Some((lo, hi, depth)) = stack.pop() {
        let (k, e, size) = panel(&f, lo, hi);
        let share = (tolerance * (hi - lo) / length).max(16.0 * size);
        let last = depth >= max_depth
            || panels + stack.len() >= MAX_PANELS
            || hi - lo <= 4.0 * f64::EPSILON * lo.abs().max(hi.abs());
        if e <= share || last {
            converged &= e <= share;
            for (s, v) in sums.iter_mut().zip(k) {
                s.add(v);
            }
            error += e;
            panels += 1;
        } else {
            let mid = 0.5 * (lo + hi);
            stack.push((mid, hi, depth + 1));
            stack.push((lo, mid, depth + 1));
        }
    }
    Quadrature {
        value: sums.map(|s| s.value()),
        error,
        panels,
        converged,
    }
}

/// One Kronrod panel: the 15-point estimate, `|K15 - G7|`, and the rounding
/// level of the sum: the Kronrod-weighted integral over the panel of the
/// larger of eps `|f|` and the integrand's own rounding at each node.
fn panel<const M: usize>(
    f: &impl Fn(f64) -> ([f64; M], f64),
    lo: f64,
    hi: f64,
) -> ([f64; M], f64, f64) {
    let c = 0.5 * (lo + hi);
    let h = 0.5 * (hi - lo);
    let mut k = [0.0; M];
    let mut g = [0.0; M];
    let level =
        |v: &[f64; M], noise: f64| v.iter().fold(noise, |m, x| m.max(f64::EPSILON * x.abs()));
    let (centre, noise) = f(c);
    let mut rounding = WGK[7] * level(&centre, noise);
    for m in 0..M {
        k[m] = WGK[7] * centre[m];
        g[m] = WG[3] * centre[m];
    }
    for (i, (&x, &wk)) in XGK.iter().zip(&WGK).enumerate().take(7) {
        let ((l, nl), (r, nr)) = (f(c - h * x), f(c + h * x));
        rounding += wk * (level(&l, nl) + level(&r, nr));
        for m in 0..M {
            let s = l[m] + r[m];
            k[m] += wk * s;
            if i % 2 == 1 {
                g[m] += WG[i / 2] * s;
            }
        }
    }
    let mut e: f64 = 0.0;
    for m in 0..M {
        k[m] *= h;
        g[m] *= h;
        e = e.max((k[m] - g[m]).abs());
    }
    (k, e, h.abs() * rounding)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_is_exact_for_polynomials_and_converges_on_a_kink() {
        // K15 integrates degree 22 exactly, G7 degree 13: one panel each.
        for degree in 0..=22 {
            let q = integrate(|x| ([x.powi(degree)], 0.0), 0.0, 1.0, &[], 1e-300, 0);
            let exact = 1.0 / (degree as f64 + 1.0);
            assert!(
                (q.value[0] - exact).abs() < 1e-15,
                "degree {degree}: {}",
                q.value[0]
            );
        }
        let q = integrate(|x| ([x.powi(13)], 0.0), -1.0, 2.0, &[], 1e-300, 0);
        assert!(q.error < 1e-12, "G7 is exact to degree 13: {}", q.error);
        // |x - 1/3| on [0, 1], no break given: adaptive bisection.
        let q = integrate(|x| ([(x - 1.0 / 3.0).abs()], 0.0), 0.0, 1.0, &[], 1e-14, 60);
        assert!(
            (q.value[0] - 5.0 / 18.0).abs() < 1e-14 && q.converged,
            "{q:?}"
        );
        // With the break: one panel a side.
        let q = integrate(
            |x| ([(x - 1.0 / 3.0).abs()], 0.0),
            0.0,
            1.0,
            &[1.0 / 3.0],
            1e-14,
            60,
        );
        assert_eq!(q.panels, 2);
    }

    #[test]
    fn compensated_sums_keep_what_naive_sums_lose() {
        let mut s = Sum::default();
        for x in [1e16, 1.0, -1e16, 1.0] {
            s.add(x);
        }
        assert_eq!(s.value(), 2.0);
    }
}
