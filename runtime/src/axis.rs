//! The grid coordinates ("warps") shared by the baker, which places nodes with them, and the
//! runtime, which looks values up with them. See FORMAT.md, "Axes", for why each is shaped so.

use crate::math::{ln_1p, powf, sqrt};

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
        let a = albedo.clamp(0.0, 1.0);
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

/// Radial warp of one row: w(r) = ln(1 + r/r₀) + k·r/r_end, normalised to ŵ = w/w(r_end).
///
/// Logarithmic spacing between r₀ and the bulk (the near field has structure on the scale of a
/// mean free path whatever the albedo), linear spacing in the far tail so an exponential decay
/// is sampled at a constant number of e-folds per node.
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
        ln_1p(r / self.r0) + self.k * r / r_end
    }
    /// dw/dr.
    #[inline(always)]
    pub fn dw_dr(&self, r: f32, r_end: f32) -> f32 {
        1.0 / (r + self.r0) + self.k / r_end
    }
    /// w(r) in f64, for the baker.
    pub fn w_f64(&self, r: f64, r_end: f64) -> f64 {
        libm::log1p(r / f64::from(self.r0)) + f64::from(self.k) * r / r_end
    }
    /// dw/dr in f64, for the baker.
    pub fn dw_dr_f64(&self, r: f64, r_end: f64) -> f64 {
        1.0 / (r + f64::from(self.r0)) + f64::from(self.k) / r_end
    }
}

/// Inverse-CDF axis: ν = √(t / t_top) with t = −ln(1 − u) and a fixed t_top (header), nodes
/// uniform in ν ∈ [0, 1].
///
/// Near u = 0, t ≈ u and ν ∝ √u, so r(ν) is smooth whether the CDF starts like r² (dipoles) or
/// like r (1/r profiles); far out t grows linearly with r for an exponential tail and like ln r
/// for a power law, so the tail stays smooth too.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UAxis;

impl UAxis {
    /// t(u) = −ln(1 − u).
    #[inline(always)]
    pub fn t(u: f32) -> f32 {
        -ln_1p(-u)
    }
}
