//! Reduction of the n-D problem to the plane spanned by position and velocity.
//!
//! The optimal motion stays in `M = span{w0, z0}` (Feng & Krogh,
//! Proposition). [`Plane`] holds `tau`, the `2 x n` matrix whose rows are an
//! orthonormal basis `b1, b2` of a plane containing `M`; `Lambda = tau'` maps
//! the planar control back. The basis is `b1 = w0/|w0|` and `b2` along the
//! part of `z0` perpendicular to `w0`, computed from accurately rounded 2x2
//! determinants (`w_i z_j - w_j z_i` with fused multiply-adds), so that data
//! at angles down to the underflow threshold keep their perpendicular
//! component to full relative precision. The paper's eq. (8) (from
//! `y = w0 x z0`, n = 3 only) gives the same plane; see [`paper_tau`].

use nalgebra::{SMatrix, SVector, Vector2};

/// An orthonormal 2-frame in R^n (`tau`); for n = 1 the second row is zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane<const N: usize> {
    /// `tau`: rows `b1'`, `b2'`.
    pub tau: SMatrix<f64, 2, N>,
}

impl<const N: usize> Plane<N> {
    /// `Lambda = tau'`, mapping planar vectors back to R^n.
    pub fn lambda(&self) -> SMatrix<f64, N, 2> {
        self.tau.transpose()
    }

    /// Coordinates of `v` in the plane (`tau v`).
    #[inline]
    pub fn project(&self, v: &SVector<f64, N>) -> Vector2<f64> {
        self.tau * v
    }

    /// The point of R^n with planar coordinates `c` (`Lambda c`).
    #[inline]
    pub fn lift(&self, c: &Vector2<f64>) -> SVector<f64, N> {
        self.tau.tr_mul(c)
    }
}

/// What the reduction found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Span {
    /// `w0 = z0 = 0`: already at rest at the goal.
    Point,
    /// `w0`, `z0` colinear (one may be zero): the 1-D problem along `b1`.
    Line,
    /// `w0`, `z0` independent.
    Plane,
}

/// The planar data: `w = (w1, 0)` with `w1 >= 0`, `z = (z1, z2)` with `z2 >= 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduction<const N: usize> {
    /// The frame.
    pub plane: Plane<N>,
    /// `tau w0`.
    pub w: [f64; 2],
    /// `tau z0`.
    pub z: [f64; 2],
    /// Dimension of `span{w0, z0}`.
    pub span: Span,
}

/// `a b - c d` with one rounding error (Kahan's algorithm), computed plainly
/// first: only when the two products nearly cancel is the fused form needed
/// (`mul_add` is a library call on targets without FMA).
#[inline]
pub(crate) fn diff_of_products(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let (ab, cd) = (a * b, c * d);
    let plain = ab - cd;
    if plain.abs() > 0.25 * (ab.abs() + cd.abs()) {
        // The products carry at most 2^-53 relative error each, so without
        // cancellation the plain difference is within a few ulps.
        return plain;
    }
    let err = (-c).mul_add(d, cd);
    a.mul_add(b, -cd) + err
}

/// Largest components of the data (and of the perpendicular part) for
/// which [`reduce`] needs no rescaling: with every largest component in
/// `[2^-60, 2^60]`, no product or sum of squares it forms overflows or
/// loses precision to underflow above the colinear threshold, so the
/// exact power-of-two scaling would change nothing but the exponents.
const UNSCALED_MIN: f64 = 8.673617379884035e-19; // 2^-60
const UNSCALED_MAX: f64 = 1.152921504606847e18; // 2^60

/// Whether a largest component `m` is in the range needing no rescaling.
#[inline]
pub(crate) fn unscaled(m: f64) -> bool {
    (UNSCALED_MIN..=UNSCALED_MAX).contains(&m)
}

/// The power of two `s` that brings `m >= 0` near 1, and `1 / s` (both
/// exact, so that multiplying by either is exact scaling and the divisions
/// by `s` are multiplications).
#[inline]
fn pow2_scale(m: f64) -> (f64, f64) {
    if m == 0.0 || !m.is_finite() {
        return (1.0, 1.0);
    }
    // The binary exponent of m, read from its bits (subnormals count as the
    // smallest normal exponent; their scaling is then by 2^1022, still exact).
    let e = (((m.to_bits() >> 52) & 0x7ff) as i32 - 1023).clamp(-1022, 1022);
    (
        f64::from_bits(((1023 - e) as u64) << 52),
        f64::from_bits(((1023 + e) as u64) << 52),
    )
}

/// Unit vector orthogonal to the unit vector `b` (zero for n = 1).
fn orthogonal<const N: usize>(b: &SVector<f64, N>) -> SVector<f64, N> {
    if N < 2 {
        return SVector::zeros();
    }
    let k = b.iamin();
    let mut o = SVector::<f64, N>::zeros();
    o[k] = 1.0;
    let o = o - b * b[k];
    o / o.norm()
}

/// `|v|` for a vector whose largest component is `m`, rescaled by a power of
/// two only where the sum of squares could underflow or overflow.
#[inline]
fn norm_of<const N: usize>(v: &SVector<f64, N>, m: f64) -> f64 {
    if unscaled(m) {
        v.norm()
    } else {
        let (s, inv_s) = pow2_scale(m);
        (v * s).norm() * inv_s
    }
}

/// Reduces `(w0, z0)` (finite) to the plane.
#[inline(always)]
pub fn reduce<const N: usize>(w0: &SVector<f64, N>, z0: &SVector<f64, N>) -> Reduction<N> {
    let (mw, mz) = (w0.amax(), z0.amax());
    // The usual data needs no rescaling; the branch is taken on a
    // prediction, so the scale's exponent arithmetic stays off the chain.
    if unscaled(mw) && unscaled(mz) {
        reduce_scaled(w0, z0, 1.0, 1.0)
    } else {
        let ((sw, inv_sw), (sz, inv_sz)) = (pow2_scale(mw), pow2_scale(mz));
        reduce_scaled(&(w0 * sw), &(z0 * sz), inv_sw, inv_sz)
    }
}

/// [`reduce`] on copies `wh = w0 sw`, `zh = z0 sz` scaled by powers of two
/// (their largest components near 1, or in the unscaled range), given
/// `inv_sw = 1 / sw` and `inv_sz = 1 / sz`.
#[inline(always)]
fn reduce_scaled<const N: usize>(
    wh: &SVector<f64, N>,
    zh: &SVector<f64, N>,
    inv_sw: f64,
    inv_sz: f64,
) -> Reduction<N> {
    let (nwh, nzh) = (wh.norm(), zh.norm());
    let line = |b1: SVector<f64, N>, w: f64, z: f64| {
        let mut tau = SMatrix::<f64, 2, N>::zeros();
        tau.set_row(0, &b1.transpose());
        tau.set_row(1, &orthogonal(&b1).transpose());
        Reduction {
            plane: Plane { tau },
            w: [w, 0.0],
            z: [z, 0.0],
            span: Span::Line,
        }
    };
    if nwh == 0.0 && nzh == 0.0 {
        let mut tau = SMatrix::<f64, 2, N>::zeros();
        tau[(0, 0)] = 1.0;
        if N > 1 {
            tau[(1, 1)] = 1.0;
        }
        return Reduction {
            plane: Plane { tau },
            w: [0.0; 2],
            z: [0.0; 2],
            span: Span::Point,
        };
    }
    if nwh == 0.0 {
        return line(zh / nzh, 0.0, nzh * inv_sz);
    }
    // b1 by division, so that data along an axis gives the axis exactly;
    // the reciprocal of the norm, formed beside the perpendicular part
    // (whose chain is the longer), scales |perp| below.
    let b1 = wh / nwh;
    let inv_nwh = 1.0 / nwh;
    let nw = nwh * inv_sw;
    // perp = |w|^2 z - (w.z) w = sum_j w_j (z_i w_j - w_i z_j), on the scaled copies.
    let mut perp = SVector::<f64, N>::zeros();
    for i in 0..N {
        let mut acc = 0.0;
        for j in 0..N {
            if i != j {
                acc += wh[j] * diff_of_products(zh[i], wh[j], wh[i], zh[j]);
            }
        }
        perp[i] = acc;
    }
    // The perpendicular part may be far below sqrt(MIN_POSITIVE).
    let np = norm_of(&perp, perp.amax());
    let z1 = b1.dot(zh) * inv_sz;
    // |perp| = |w_hat|^2 |z_hat_perp|: below COLINEAR_DATA of |z_hat| the
    // data is solved as colinear. The minimum time differs from the 1-D one
    // by the square of that angle (relative) off the 1-D switching curve,
    // but linearly on it (about 2.1 times the angle for w = 0.4608,
    // z = (-0.96, zp), rbar = 1), and the perpendicular velocity left is
    // that angle times |z0|: all far inside the contract at 1e-15.
    if np == 0.0 || nzh == 0.0 || np <= crate::tolerances::COLINEAR_DATA * nwh * nwh * nzh {
        return line(b1, nw, z1);
    }
    let z2 = np * (inv_nwh * inv_nwh * inv_sz);
    let mut tau = SMatrix::<f64, 2, N>::zeros();
    tau.set_row(0, &b1.transpose());
    tau.set_row(1, &(perp / np).transpose());
    Reduction {
        plane: Plane { tau },
        w: [nw, 0.0],
        z: [z1, z2],
        span: Span::Plane,
    }
}

/// The paper's `tau` (eq. (8)) for n = 3, from `y = w0 x z0`; `None` when
/// `y = 0` (colinear data), where eq. (8) is undefined.
///
/// Its rows span the same plane as [`reduce`]'s (they are another orthonormal
/// basis of `M`), so a planar solution maps back to the same 3-D control.
pub fn paper_tau(w0: &SVector<f64, 3>, z0: &SVector<f64, 3>) -> Option<SMatrix<f64, 2, 3>> {
    let y = w0.cross(z0);
    if y.norm() == 0.0 {
        return None;
    }
    let xi = y[1].atan2(y[0]);
    let psi = y[2].atan2(y[0].hypot(y[1]));
    let (sx, cx) = xi.sin_cos();
    let (sp, cp) = psi.sin_cos();
    Some(SMatrix::<f64, 2, 3>::new(
        -sx,
        cx,
        0.0,
        sp * cx,
        sp * sx,
        -cp,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn frame_is_orthonormal_and_contains_the_data() {
        let w0 = Vector3::new(0.3, -1.2, 2.0);
        let z0 = Vector3::new(-0.7, 0.1, 0.4);
        let r = reduce(&w0, &z0);
        let tt = r.plane.tau * r.plane.tau.transpose();
        assert!((tt - nalgebra::Matrix2::identity()).amax() < 1e-15);
        assert!((r.plane.lift(&Vector2::from(r.w)) - w0).amax() < 1e-15);
        assert!((r.plane.lift(&Vector2::from(r.z)) - z0).amax() < 1e-15);
        assert_eq!(r.span, Span::Plane);
    }

    #[test]
    fn near_colinear_perpendicular_part_is_exact() {
        // z0 = 3 w0 + 1e-14 * (unit vector perpendicular to w0), exactly
        // representable, just above COLINEAR_DATA.
        let w0 = Vector3::new(1.0, 1.0, 0.0);
        let z0 = Vector3::new(3.0, 3.0, 1e-14);
        let r = reduce(&w0, &z0);
        assert_eq!(r.span, Span::Plane);
        assert!((r.z[1] - 1e-14).abs() < 1e-29, "{}", r.z[1]);
        assert!((r.z[0] - 3.0 * 2f64.sqrt()).abs() < 1e-15);
        // Below it, the data is solved as colinear.
        let r = reduce(&w0, &Vector3::new(3.0, 3.0, 1e-200));
        assert_eq!(r.span, Span::Line);
    }

    #[test]
    fn paper_tau_spans_the_same_plane() {
        let w0 = Vector3::new(15.0, 10.0, 3.0);
        let z0 = Vector3::new(-1.0, 4.0, -2.0);
        let r = reduce(&w0, &z0);
        let t8 = paper_tau(&w0, &z0).unwrap();
        // Each basis lies in the other's plane: projecting onto it is the identity.
        let proj = r.plane.tau.transpose() * r.plane.tau;
        assert!((proj * t8.transpose() - t8.transpose()).amax() < 1e-14);
        assert!((t8 * t8.transpose() - nalgebra::Matrix2::identity()).amax() < 1e-15);
    }

    #[test]
    fn colinear_and_zero_cases() {
        let w0 = Vector3::new(1.0, 2.0, 3.0);
        assert_eq!(reduce(&w0, &(w0 * -2.0)).span, Span::Line);
        assert_eq!(reduce(&w0, &Vector3::zeros()).span, Span::Line);
        assert_eq!(reduce(&Vector3::zeros(), &w0).span, Span::Line);
        assert_eq!(
            reduce(&Vector3::<f64>::zeros(), &Vector3::zeros()).span,
            Span::Point
        );
        let r = reduce(&SVector::<f64, 1>::new(-2.0), &SVector::<f64, 1>::new(1.0));
        assert_eq!((r.w, r.z, r.span), ([2.0, 0.0], [-1.0, 0.0], Span::Line));
    }
}
