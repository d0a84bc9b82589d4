//! The grid coordinates ("warps") shared by the baker, which places nodes with them, and the
//! runtime, which looks values up with them. See FORMAT.md, "Axes", for why each is shaped so.

use crate::math::sqrt;

/// Albedo axis (format v4): W = λ(1 + d·δ) + k·δ − λ(1 + b·α'), δ = √(1 − α'), rows uniform
/// in the normalised x = (W − W(α' = 1)) / (W(α' = 0) − W(α' = 1)) ∈ [0, 1], row 0 at α' = 1.
///
/// *Why*: near α' = 1 every tabulated quantity is an analytic function of δ (the dipoles'
/// e^{−σ_tr r} with σ_tr = √3 δ), linear for δ ≪ 1/r_end(1) ≈ 1e-4 and changing shape —
/// the tail turning from a power law into an exponential — over the decades of δ above it.
/// λ(1 + d·δ) is linear in δ below 1/d and logarithmic above, so rows cover every decade of
/// 1 − α' from 1e-10 to 1 evenly and still end smoothly at α' = 1 (a power of δ cannot do
/// both: v3's x = δ^½ put one row between α' = 1 and 1 − 4e-8 and the next at 1 − 7e-7, across
/// which r_max changed by 50 %). k·δ adds rows over the bulk of α' ∈ [0, 0.9]; the last term,
/// logarithmic in α' above 1/b, crowds rows towards α' = 0 for photon beam diffusion, whose
/// shape changes as multiple scattering (∝ α'²) overtakes single scattering (∝ α') (b = 0 turns
/// it off). Both λ are [`plog2`]: bits and a polynomial, no logarithm.
///
/// ```
/// use bssrdf_runtime::{Albedo, axis::AlbedoAxis};
/// let axis = AlbedoAxis { d: 1e5, k: 2.0, b: 0.0 };
/// assert_eq!(axis.coord(Albedo::ONE), 0.0);
/// assert!((axis.coord(Albedo::ZERO) - 1.0).abs() < 1e-6);
/// // Every decade of 1 − α' gets its share of rows.
/// let x = |a: f32| axis.coord(Albedo::from_absorption(a));
/// assert!(x(1e-9) < x(1e-8) && x(1e-8) < x(1e-7));
/// assert!((f64::from(x(1e-6)) - axis.coord_f64(1e-6)).abs() < 1e-6);
/// assert!((axis.absorption_f64(axis.coord_f64(1e-6)) / 1e-6 - 1.0).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlbedoAxis {
    /// d: 1/δ where the log part of δ takes over from the linear one.
    pub d: f32,
    /// k: weight of the linear term in δ.
    pub k: f32,
    /// b: 1/α' where the log part in α' takes over (0: no such term).
    pub b: f32,
}

impl AlbedoAxis {
    /// W(α') (unnormalised).
    #[inline(always)]
    pub fn w(&self, albedo: crate::Albedo) -> f32 {
        let delta = sqrt(albedo.absorption());
        plog2(1.0 + self.d * delta) + self.k * delta - plog2(1.0 + self.b * albedo.albedo())
    }
    /// W at α' = 1 (its minimum).
    pub fn w_one(&self) -> f32 {
        -plog2(1.0 + self.b)
    }
    /// W(α' = 0) − W(α' = 1), the span that normalises x.
    pub fn w_span(&self) -> f32 {
        plog2(1.0 + self.d) + self.k + plog2(1.0 + self.b)
    }
    /// x(α') ∈ [0, 1].
    #[inline(always)]
    pub fn coord(&self, albedo: crate::Albedo) -> f32 {
        ((self.w(albedo) - self.w_one()) / self.w_span()).clamp(0.0, 1.0)
    }
    /// x in f64 for absorption fraction `a` = 1 − α' ∈ [0, 1], for the baker.
    pub fn coord_f64(&self, absorption: f64) -> f64 {
        let a = absorption.clamp(0.0, 1.0);
        let (d, k, b) = (f64::from(self.d), f64::from(self.k), f64::from(self.b));
        let w = |delta: f64, albedo: f64| {
            plog2_f64(1.0 + d * delta) + k * delta - plog2_f64(1.0 + b * albedo)
        };
        let (lo, hi) = (w(0.0, 1.0), w(1.0, 0.0));
        (w(libm::sqrt(a), 1.0 - a) - lo) / (hi - lo)
    }
    /// The absorption fraction 1 − α' at coordinate x (the inverse of
    /// [`coord_f64`](Self::coord_f64): bisection on δ, to the last bit).
    pub fn absorption_f64(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..1100 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if self.coord_f64(mid * mid) < x {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let delta = if x - self.coord_f64(lo * lo) <= self.coord_f64(hi * hi) - x {
            lo
        } else {
            hi
        };
        delta * delta
    }
}

/// λ(x), a pseudo-logarithm in base 2 that costs a few integer and float operations: the
/// float's unbiased exponent e plus a polynomial in its mantissa fraction m ∈ [0, 1),
/// λ(2^e (1 + m)) = e + P(m), P of degree 8 with P(0) = 0 and P(1) = 1 exactly
/// ([`MANTISSA_POLY`]: Chebyshev interpolation of log₂(1 + m)).
///
/// *Why so close to log₂* (within 1.7e-7): the grids store densities with respect to warps
/// built on λ, which contain λ'. Any deviation of λ' from 1/(x ln 2) repeats once per octave,
/// and near the origin an octave is only a few grid nodes wide, so Catmull-Rom cannot follow
/// it: a quartic with exactly continuous 1st–3rd derivatives but a 0.5 % Jacobian ripple cost
/// photon beam diffusion 1.7e-3 of profile error at the origin (v2: 6e-4); a C¹ quadratic,
/// 4e-2. Here the ripple is 2.4e-6 and the derivative jumps by 3e-8 across powers of two. No
/// division, no branch, one Estrin polynomial. For normal positive x; 0 gives −127.
#[inline(always)]
pub fn plog2(x: f32) -> f32 {
    let b = x.to_bits();
    let e = ((b >> 23) & 0xff) as i32 - 127;
    let m = f32::from_bits((b & 0x007f_ffff) | 0x3f80_0000) - 1.0;
    e as f32 + mantissa_poly(m)
}

/// Coefficients p₀ … p₈ of P(m) = Σ pᵢ mⁱ (see [`plog2`]).
pub const MANTISSA_POLY: [f64; 9] = [
    0.0,
    1.442_694_092_696_613_6,
    -0.721_252_822_337_340_1,
    0.479_236_046_224_497_8,
    -0.348_815_292_918_734_75,
    0.243_766_341_501_007_9,
    -0.138_367_399_409_827_67,
    0.051_827_987_942_501_21,
    -0.009_088_953_698_718_108,
];

const fn f32s<const N: usize>(c: [f64; N]) -> [f32; N] {
    let mut out = [0.0f32; N];
    let mut i = 0;
    while i < N {
        out[i] = c[i] as f32;
        i += 1;
    }
    out
}

const P32: [f32; 9] = f32s(MANTISSA_POLY);
/// P'(m) coefficients.
const DP32: [f32; 8] = {
    let mut out = [0.0f32; 8];
    let mut i = 0;
    while i < 8 {
        out[i] = (MANTISSA_POLY[i + 1] * (i + 1) as f64) as f32;
        i += 1;
    }
    out
};

/// Σ c[i] mⁱ for eight coefficients by Estrin's scheme (latency of three multiply-adds).
#[inline(always)]
fn estrin8(c: &[f32], m: f32) -> f32 {
    let m2 = m * m;
    let m4 = m2 * m2;
    let lo = (c[0] + c[1] * m) + m2 * (c[2] + c[3] * m);
    let hi = (c[4] + c[5] * m) + m2 * (c[6] + c[7] * m);
    lo + m4 * hi
}

/// P(m) of [`plog2`].
#[inline(always)]
fn mantissa_poly(m: f32) -> f32 {
    m * estrin8(&P32[1..], m)
}

/// λ(x) and its derivative λ'(x) = P'(m) · 2^−e, for normal positive x.
#[inline(always)]
pub fn plog2_with_derivative(x: f32) -> (f32, f32) {
    let b = x.to_bits();
    let biased = (b >> 23) & 0xff;
    let m = f32::from_bits((b & 0x007f_ffff) | 0x3f80_0000) - 1.0;
    // 2^−e from the exponent bits (biased 254 − E; 0 for E = 254, far beyond any radius).
    let inv_scale = f32::from_bits(254u32.saturating_sub(biased) << 23);
    let dp = estrin8(&DP32, m);
    (
        (biased as i32 - 127) as f32 + mantissa_poly(m),
        dp * inv_scale,
    )
}

/// Exponent and mantissa fraction of a normal positive f64.
fn split_f64(x: f64) -> (i32, f64) {
    let b = x.to_bits();
    let e = ((b >> 52) & 0x7ff) as i32 - 1023;
    let m = f64::from_bits((b & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000) - 1.0;
    (e, m)
}

/// Σ c[i] xⁱ (Horner, f64).
fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

/// Σ i c[i] xⁱ⁻¹.
fn horner_derivative(c: &[f64], x: f64) -> f64 {
    c.iter()
        .enumerate()
        .skip(1)
        .rev()
        .fold(0.0, |acc, (i, &ci)| acc * x + i as f64 * ci)
}

fn mantissa_poly_f64(m: f64) -> f64 {
    horner(&MANTISSA_POLY, m)
}

/// λ(x) in f64 (the same function; for the baker), for normal positive x.
pub fn plog2_f64(x: f64) -> f64 {
    let (e, m) = split_f64(x);
    f64::from(e) + mantissa_poly_f64(m)
}

/// λ'(x) in f64.
pub fn plog2_derivative_f64(x: f64) -> f64 {
    let (e, m) = split_f64(x);
    horner_derivative(&MANTISSA_POLY, m) * libm::exp2(-f64::from(e))
}

/// The inverse of [`plog2_f64`]: x with λ(x) = y (P is increasing on [0, 1]; Newton from
/// the log₂ guess, to the last bit).
pub fn pexp2_f64(y: f64) -> f64 {
    let e = libm::floor(y);
    let f = y - e;
    let mut m = libm::exp2(f) - 1.0;
    for _ in 0..8 {
        let d = horner_derivative(&MANTISSA_POLY, m);
        m = (m - (mantissa_poly_f64(m) - f) / d).clamp(0.0, 1.0);
    }
    libm::exp2(e) * (1.0 + m)
}

/// Radial warp of one row: w(r) = λ(1 + r/r₀) + k·r/r_end (λ = [`plog2`]), normalised to
/// ŵ = w/w(r_end).
///
/// Logarithmic spacing between r₀ and the bulk (the near field has structure on the scale of a
/// mean free path whatever the albedo), linear spacing in the far tail so an exponential decay
/// is sampled at a constant number of e-folds per node. λ instead of ln keeps the spacing (to
/// 0.2 %) and takes the logarithm from the float's bits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadiusWarp {
    /// r₀, the crossover from linear to logarithmic spacing near the origin.
    pub r0: f32,
    /// k, the weight of the linear term.
    pub k: f32,
}

impl RadiusWarp {
    /// w(r) for a row ending at `r_end` (unnormalised).
    #[inline(always)]
    pub fn w(&self, r: f32, r_end: f32) -> f32 {
        plog2(1.0 + r / self.r0) + self.k * r / r_end
    }
    /// dw/dr.
    #[inline(always)]
    pub fn dw_dr(&self, r: f32, r_end: f32) -> f32 {
        plog2_with_derivative(1.0 + r / self.r0).1 / self.r0 + self.k / r_end
    }
    /// w(r) in f64, for the baker.
    pub fn w_f64(&self, r: f64, r_end: f64) -> f64 {
        let r0 = f64::from(self.r0);
        plog2_f64(1.0 + r / r0) + f64::from(self.k) * r / r_end
    }
    /// dw/dr in f64, for the baker.
    pub fn dw_dr_f64(&self, r: f64, r_end: f64) -> f64 {
        let r0 = f64::from(self.r0);
        plog2_derivative_f64(1.0 + r / r0) / r0 + f64::from(self.k) / r_end
    }
}

/// Inverse-CDF axis: ν = √(τ(u) / τ_top) with a fixed τ_top (header), nodes uniform in
/// ν ∈ [0, 1], where τ is a pseudo −log₂(1 − u):
///
/// τ(u) = −λ(1 − u), evaluated for u ≤ ½ as the polynomial it is there,
/// Q(u) = 1 − P(1 − 2u) (1 − u ∈ [½, 1) is one octave), so τ
/// keeps full relative precision for tiny u (where 1 − u rounds to 1) and needs no logarithm
/// for u near 1.
///
/// Near u = 0, τ ∝ u and ν ∝ √u, so r(ν) is smooth whether the CDF starts like r² (dipoles)
/// or like r (1/r profiles); far out τ grows linearly with r for an exponential tail and like
/// log r for a power law, so the tail stays smooth too.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UAxis;

/// Q(u) = 1 − P(1 − 2u) = Σ qᵢ uⁱ (q₀ = 0): τ below u = ½.
const TAU_POLY: [f64; 9] = [
    0.0,
    1.442_694_024_148_650_1,
    0.721_547_896_340_691_3,
    0.474_307_777_779_302,
    0.443_868_119_741_368_8,
    -0.225_014_889_396_698_64,
    1.923_979_992_091_280_8,
    -2.673_106_130_847_189,
    2.326_772_146_871_835_6,
];
const Q32: [f32; 9] = f32s(TAU_POLY);

impl UAxis {
    /// τ(u) for u ∈ [0, 1] (τ(1) = 127).
    #[inline(always)]
    pub fn tau(u: f32) -> f32 {
        let low = u * estrin8(&Q32[1..], u);
        let high = -plog2(1.0 - u);
        crate::math::select(u <= 0.5, low, high)
    }
    /// τ(u) in f64, for the baker.
    pub fn tau_f64(u: f64) -> f64 {
        if u <= 0.5 {
            horner(&TAU_POLY, u)
        } else {
            -plog2_f64(1.0 - u)
        }
    }
    /// u(τ), the inverse of [`tau_f64`](Self::tau_f64).
    pub fn u_of_tau_f64(tau: f64) -> f64 {
        if tau <= 1.0 {
            // Newton on the increasing polynomial Q (from its linear term).
            let mut u = tau / TAU_POLY[1];
            for _ in 0..40 {
                let q = horner(&TAU_POLY, u) - tau;
                u = (u - q / horner_derivative(&TAU_POLY, u)).clamp(0.0, 0.5);
            }
            u
        } else {
            1.0 - pexp2_f64(-tau)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plog2_is_close_to_log2_continuous_and_c1() {
        let mut worst = 0.0f64;
        for i in 0..100_000 {
            let x = 1e-6 * libm::pow(1e12, i as f64 / 100_000.0);
            worst = worst.max((plog2_f64(x) - libm::log2(x)).abs());
            // f32 and f64 agree to rounding.
            let d = (f64::from(plog2(x as f32)) - plog2_f64(f64::from(x as f32))).abs();
            assert!(d < 4e-6 * (1.0 + plog2_f64(x).abs()), "{x}: {d}");
        }
        assert!(worst < 2e-7, "{worst}");
        // P(0) = 0, P(1) = 1; the derivative's jump across a power of two (P'(1) vs P'(0)/2)
        // and the Jacobian ripple P'(m)(1 + m) ln 2 − 1 are tiny.
        assert_eq!(mantissa_poly_f64(0.0), 0.0);
        assert!((mantissa_poly_f64(1.0) - 1.0).abs() < 1e-15);
        let d = |m: f64| horner_derivative(&MANTISSA_POLY, m);
        assert!((d(1.0) - d(0.0) / 2.0).abs() < 1e-7);
        let ripple = (0..=10_000)
            .map(|j| {
                let m = f64::from(j) / 10_000.0;
                (d(m) * (1.0 + m) * core::f64::consts::LN_2 - 1.0).abs()
            })
            .fold(0.0, f64::max);
        assert!(ripple < 3e-6, "{ripple}");
        for e in [-10i32, 0, 1, 7, 20] {
            let x = libm::exp2(f64::from(e));
            let (lo, hi) = (x * (1.0 - 1e-12), x * (1.0 + 1e-12));
            assert!((plog2_f64(lo) - plog2_f64(hi)).abs() < 1e-11);
            let (dl, dh) = (plog2_derivative_f64(lo), plog2_derivative_f64(hi));
            assert!((dl - dh).abs() < 1e-7 * dh, "{e}: {dl} {dh}");
            let (_, d32) = plog2_with_derivative(x as f32);
            assert!((f64::from(d32) - dh).abs() < 1e-6 * dh);
        }
        // The derivative is the derivative (central differences inside an octave).
        for x in [1.1f64, 1.7, 3.3, 100.0, 0.37] {
            let h = 1e-6 * x;
            let fd = (plog2_f64(x + h) - plog2_f64(x - h)) / (2.0 * h);
            assert!((fd - plog2_derivative_f64(x)).abs() < 1e-6 * fd);
        }
        // pexp2 inverts plog2.
        for y in [-20.0f64, -3.7, -0.5, 0.0, 0.25, 1.0, 6.9, 33.3] {
            assert!((plog2_f64(pexp2_f64(y)) - y).abs() < 1e-12, "{y}");
        }
    }

    #[test]
    fn u_axis_is_continuous_precise_and_invertible() {
        // The two branches meet at u = ½ (τ = 1) and are one function below it.
        assert!((UAxis::tau(0.5) - 1.0).abs() < 2e-7);
        assert_eq!(-plog2(0.5), 1.0);
        assert!((UAxis::tau_f64(0.5 + 1e-12) - 1.0).abs() < 1e-11);
        for u in [1e-3f64, 0.1, 0.3, 0.45] {
            assert!(
                (UAxis::tau_f64(u) + plog2_f64(1.0 - u)).abs() < 1e-14,
                "{u}"
            );
        }
        // Tiny u keeps its relative precision (τ ≈ q₁u).
        let t = UAxis::tau(1e-30);
        assert!((f64::from(t) / (TAU_POLY[1] * 1e-30) - 1.0).abs() < 1e-6);
        assert_eq!(UAxis::tau(0.0), 0.0);
        assert_eq!(UAxis::tau(1.0), 127.0);
        for u in [1e-9f64, 1e-3, 0.3, 0.5, 0.6, 0.99, 1.0 - 1e-5, 1.0 - 1e-9] {
            let back = UAxis::u_of_tau_f64(UAxis::tau_f64(u));
            assert!((back - u).abs() < 1e-14 * u.max(1e-3), "{u}: {back}");
        }
        // Monotone in f32 over a dense sweep.
        let mut prev = -1.0f32;
        for i in 0..=1_000_000 {
            let u = i as f32 / 1_000_000.0;
            let t = UAxis::tau(u);
            assert!(t >= prev, "{u}");
            prev = t;
        }
    }
}
