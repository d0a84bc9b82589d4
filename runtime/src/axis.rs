//! The grid coordinates ("warps") shared by the baker, which places nodes with them, and the
//! runtime, which looks values up with them. See FORMAT.md, "Axes", for why each is shaped so.

use crate::math::{powf, sqrt};

/// Albedo axis: x = (1 − α'^q)^p, rows uniform in x ∈ [0, 1], row 0 at α' = 1.
///
/// p = ¼ crowds rows near α' = 1 (x ≈ (q(1 − α'))^¼), where the radial tail turns from
/// exponential into a power law (σ_tr ∝ √(1 − α')) and real materials live (α' ≈ 0.99–0.9999).
/// q = 1 for the dipoles and Burley; q = ¼ for photon beam diffusion makes α' = (1 − x⁴)⁴
/// quartic in the distance from the last row, which resolves how fast its shape changes as
/// multiple scattering (∝ α'²) overtakes single scattering (∝ α') near α' = 0. The inverse is
/// α' = (1 − x^{1/p})^{1/q}.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlbedoAxis {
    /// Outer exponent p.
    pub power: f32,
    /// Inner exponent q.
    pub inner: f32,
}

impl AlbedoAxis {
    /// x(α') for α' ∈ [0, 1].
    #[inline(always)]
    pub fn coord(&self, albedo: f32) -> f32 {
        let a = crate::math::unit(albedo);
        // The exponents the baker uses get exact-enough fast paths (two square roots are ~10×
        // cheaper than powf); any other value takes powf.
        let aq = if self.inner == 1.0 {
            a
        } else if self.inner == 0.5 {
            sqrt(a)
        } else if self.inner == 0.25 {
            sqrt(sqrt(a))
        } else {
            powf(a, self.inner)
        };
        let s = (1.0 - aq).max(0.0);
        if self.power == 0.25 {
            sqrt(sqrt(s))
        } else if self.power == 0.5 {
            sqrt(s)
        } else {
            powf(s, self.power)
        }
    }
    /// α'(x), the inverse of [`coord`](Self::coord).
    #[inline(always)]
    pub fn albedo(&self, x: f32) -> f32 {
        let x = x.clamp(0.0, 1.0);
        let s = if self.power == 0.25 {
            (x * x) * (x * x)
        } else {
            powf(x, 1.0 / self.power)
        };
        let aq = (1.0 - s).max(0.0);
        let a = if self.inner == 0.5 {
            aq * aq
        } else {
            powf(aq, 1.0 / self.inner)
        };
        a.clamp(0.0, 1.0)
    }
    /// x(α') in f64, for the baker.
    pub fn coord_f64(&self, albedo: f64) -> f64 {
        let a = albedo.clamp(0.0, 1.0);
        libm::pow(
            (1.0 - libm::pow(a, f64::from(self.inner))).max(0.0),
            f64::from(self.power),
        )
    }
    /// α'(x) in f64, for the baker.
    pub fn albedo_f64(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        let aq = (1.0 - libm::pow(x, 1.0 / f64::from(self.power))).max(0.0);
        libm::pow(aq, 1.0 / f64::from(self.inner)).clamp(0.0, 1.0)
    }
}

/// λ(x), a pseudo-logarithm in base 2 that costs a few integer and float operations: the
/// float's unbiased exponent e plus a quartic in its mantissa fraction m ∈ [0, 1),
/// λ(2^e (1 + m)) = e + P(m), P(m) = (152m − 72m² + 32m³ − 7m⁴)/105.
///
/// *Why this quartic*: it is the one with λ = e at every power of two and continuous first,
/// second and third derivatives across them (P⁽ᵏ⁾(1) = P⁽ᵏ⁾(0)/2ᵏ, k = 1, 2, 3). The grids store
/// densities with respect to warps built on λ, which contain λ'; a merely C¹ λ (the quadratic
/// e + m(4 − m)/3) left kinks in λ' at every octave that Catmull-Rom cannot follow (measured:
/// profile error 4e-2 instead of 1e-3). It stays within 0.0018 of log₂ and replaces ln on the
/// hot path (FORMAT.md, "Axes"): no division, no branch. For normal positive x; 0 gives −127.
#[inline(always)]
pub fn plog2(x: f32) -> f32 {
    let b = x.to_bits();
    let e = ((b >> 23) & 0xff) as i32 - 127;
    let m = f32::from_bits((b & 0x007f_ffff) | 0x3f80_0000) - 1.0;
    e as f32 + mantissa_poly(m)
}

/// P(m) of [`plog2`].
#[inline(always)]
fn mantissa_poly(m: f32) -> f32 {
    // Estrin's scheme: two independent halves, so the latency is three multiply-adds, not four.
    let m2 = m * m;
    m * (P1 + m * P2) + m2 * m * (P3 + m * P4)
}

const P1: f32 = 152.0 / 105.0;
const P2: f32 = -72.0 / 105.0;
const P3: f32 = 32.0 / 105.0;
const P4: f32 = -7.0 / 105.0;

/// λ(x) and its derivative λ'(x) = P'(m) · 2^−e, for normal positive x.
#[inline(always)]
pub fn plog2_with_derivative(x: f32) -> (f32, f32) {
    let b = x.to_bits();
    let biased = (b >> 23) & 0xff;
    let m = f32::from_bits((b & 0x007f_ffff) | 0x3f80_0000) - 1.0;
    // 2^−e from the exponent bits (biased 254 − E; 0 for E = 254, far beyond any radius).
    let inv_scale = f32::from_bits(254u32.saturating_sub(biased) << 23);
    let dp = P1 + m * (2.0 * P2 + m * (3.0 * P3 + m * (4.0 * P4)));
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

fn mantissa_poly_f64(m: f64) -> f64 {
    m * (152.0 + m * (-72.0 + m * (32.0 + m * -7.0))) / 105.0
}

/// λ(x) in f64 (the same function; for the baker), for normal positive x.
pub fn plog2_f64(x: f64) -> f64 {
    let (e, m) = split_f64(x);
    f64::from(e) + mantissa_poly_f64(m)
}

/// λ'(x) in f64.
pub fn plog2_derivative_f64(x: f64) -> f64 {
    let (e, m) = split_f64(x);
    (152.0 + m * (-144.0 + m * (96.0 + m * -28.0))) / 105.0 * libm::exp2(-f64::from(e))
}

/// The inverse of [`plog2_f64`]: x with λ(x) = y (P is increasing on [0, 1]; Newton from
/// the log₂ guess, to the last bit).
pub fn pexp2_f64(y: f64) -> f64 {
    let e = libm::floor(y);
    let f = y - e;
    let mut m = libm::exp2(f) - 1.0;
    for _ in 0..8 {
        let d = (152.0 + m * (-144.0 + m * (96.0 + m * -28.0))) / 105.0;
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
/// Q(u) = 1 − P(1 − 2u) = (152u/105)(1 + u(72/152 + …)) (1 − u ∈ [½, 1) is one octave), so τ
/// keeps full relative precision for tiny u (where 1 − u rounds to 1) and needs no logarithm
/// for u near 1.
///
/// Near u = 0, τ ∝ u and ν ∝ √u, so r(ν) is smooth whether the CDF starts like r² (dipoles)
/// or like r (1/r profiles); far out τ grows linearly with r for an exponential tail and like
/// log r for a power law, so the tail stays smooth too.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UAxis;

// Q(u) = 1 − P(1 − 2u).
const Q1: f32 = 152.0 / 105.0;
const Q2: f32 = 72.0 / 105.0;
const Q3: f32 = 32.0 / 105.0;
const Q4: f32 = 112.0 / 105.0;

impl UAxis {
    /// τ(u) for u ∈ [0, 1] (τ(1) = 127).
    #[inline(always)]
    pub fn tau(u: f32) -> f32 {
        let u2 = u * u;
        let low = u * (Q1 + u * Q2) + u2 * u * (Q3 + u * Q4);
        let high = -plog2(1.0 - u);
        crate::math::select(u <= 0.5, low, high)
    }
    /// τ(u) in f64, for the baker.
    pub fn tau_f64(u: f64) -> f64 {
        if u <= 0.5 {
            u * (152.0 + u * (72.0 + u * (32.0 + u * 112.0))) / 105.0
        } else {
            -plog2_f64(1.0 - u)
        }
    }
    /// u(τ), the inverse of [`tau_f64`](Self::tau_f64).
    pub fn u_of_tau_f64(tau: f64) -> f64 {
        if tau <= 1.0 {
            // Newton on the increasing quartic Q (from its linear term).
            let mut u = tau * 105.0 / 152.0;
            for _ in 0..40 {
                let q = Self::tau_f64(u) - tau;
                let d = (152.0 + u * (144.0 + u * (96.0 + u * 448.0))) / 105.0;
                u = (u - q / d).clamp(0.0, 0.5);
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
        assert!(worst < 0.0018, "{worst}");
        // Continuity and C¹ across a power of two; C² and C³ by the mantissa polynomial's own
        // derivatives, P⁽ᵏ⁾(1) = P⁽ᵏ⁾(0)/2ᵏ (so every derivative of λ in x matches).
        let p = [0.0, 152.0, -72.0, 32.0, -7.0].map(|c: f64| c / 105.0);
        let deriv = |k: usize, m: f64| -> f64 {
            (k..5)
                .map(|i| p[i] * (i - k + 1..=i).product::<usize>() as f64 * m.powi((i - k) as i32))
                .sum()
        };
        for k in 1..=3 {
            let (d0, d1) = (deriv(k, 0.0), deriv(k, 1.0));
            assert!(
                (d1 - d0 / f64::from(1u32 << k)).abs() < 1e-12,
                "order {k}: {d0} {d1}"
            );
        }
        assert!((deriv(0, 1.0) - 1.0).abs() < 1e-15);
        for e in [-10i32, 0, 1, 7, 20] {
            let x = libm::exp2(f64::from(e));
            let (lo, hi) = (x * (1.0 - 1e-12), x * (1.0 + 1e-12));
            assert!((plog2_f64(lo) - plog2_f64(hi)).abs() < 1e-11);
            let (dl, dh) = (plog2_derivative_f64(lo), plog2_derivative_f64(hi));
            assert!((dl - dh).abs() < 1e-9 * dh, "{e}: {dl} {dh}");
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
        // Tiny u keeps its relative precision (τ ≈ 152u/105).
        let t = UAxis::tau(1e-30);
        assert!((t / (152.0 / 105.0 * 1e-30) - 1.0).abs() < 1e-6);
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
