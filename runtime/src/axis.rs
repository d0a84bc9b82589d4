//! The grid coordinates ("warps") shared by the baker, which places nodes with them, and the
//! runtime, which looks values up with them. See FORMAT.md, "Axes", for why each is shaped so.

use crate::math::{ln_1p, powf, sqrt};

/// Albedo axis: x = (1 − α')^p, rows uniform in x ∈ [0, 1], row 0 at α' = 1.
///
/// With p = ½, x is proportional to the diffusion coefficient σ_tr ≈ √(3(1 − α')), so rows
/// crowd where the radial tail changes character (α' → 1, where real materials are).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlbedoAxis {
    /// Exponent p of the warp.
    pub power: f32,
}

impl AlbedoAxis {
    /// x(α') for α' ∈ [0, 1].
    #[inline]
    pub fn coord(&self, albedo: f32) -> f32 {
        let s = (1.0 - albedo).max(0.0);
        if self.power == 0.5 { sqrt(s) } else { powf(s, self.power) }
    }
    /// α'(x), the inverse of [`coord`](Self::coord).
    #[inline]
    pub fn albedo(&self, x: f32) -> f32 {
        let x = x.max(0.0);
        let s = if self.power == 0.5 { x * x } else { powf(x, 1.0 / self.power) };
        (1.0 - s).clamp(0.0, 1.0)
    }
    /// α'(x) in f64, for the baker.
    pub fn albedo_f64(&self, x: f64) -> f64 {
        (1.0 - libm::pow(x.max(0.0), 1.0 / f64::from(self.power))).clamp(0.0, 1.0)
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
    #[inline]
    pub fn w(&self, r: f32, r_end: f32) -> f32 {
        ln_1p(r / self.r0) + self.k * r / r_end
    }
    /// dw/dr.
    #[inline]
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

/// Inverse-CDF axis: ν = √(t / t_end) with t = −ln(1 − u), nodes uniform in ν ∈ [0, 1].
///
/// Near u = 0, t ≈ u and ν ∝ √u, so r(ν) is smooth whether the CDF starts like r² (dipoles) or
/// like r (1/r profiles); far out t grows linearly with r for an exponential tail and like ln r
/// for a power law, so the tail stays smooth too.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UAxis;

impl UAxis {
    /// t(u) = −ln(1 − u).
    #[inline]
    pub fn t(u: f32) -> f32 {
        -ln_1p(-u)
    }
}
