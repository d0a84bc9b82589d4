//! The two point-source kernels of diffusion theory and their radial energy integrals, in the
//! cancellation-free forms the dipole-type models share.
//!
//! For a source at depth |z| and a surface point at distance r, d = √(r² + z²):
//! - the fluence shape φ(r) = e^{−σd}/(4πd) (only ever needed as a difference of two sources,
//!   see [`phi_difference`]), and
//! - the flux shape E(r) = |z|(1 + σd)e^{−σd}/(4πd³),
//!
//! with `∫₀^r 2πr′ φ dr′ = ½(e^{−σ|z|} − e^{−σd})/σ` and
//! `∫₀^r 2πr′ E dr′ = ½(e^{−σ|z|} − |z|e^{−σd}/d)`.

use super::one_minus_exp_over;
use core::f64::consts::PI;

/// A point source at depth `z` (sign ignored) in a medium with transport coefficient `sigma`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Source {
    /// |z|.
    pub z: f64,
    /// σ_tr.
    pub sigma: f64,
}

impl Source {
    /// Distance to the surface point at radius r, and δ = d − |z| without cancellation.
    #[inline]
    pub(crate) fn dist(&self, r: f64) -> (f64, f64) {
        let d = (r * r + self.z * self.z).sqrt();
        let delta = if d + self.z > 0.0 {
            r * r / (d + self.z)
        } else {
            0.0
        };
        (d, delta)
    }

    /// E(r) = |z|(1 + σd)e^{−σd}/(4πd³).
    #[inline]
    pub(crate) fn flux(&self, r: f64) -> f64 {
        let (d, _) = self.dist(r);
        self.z * (1.0 + self.sigma * d) * (-self.sigma * d).exp() / (4.0 * PI * d * d * d)
    }

    /// ∫₀^r 2πr′ φ dr′ = ½ e^{−σ|z|}(1 − e^{−σδ})/σ.
    pub(crate) fn phi_head(&self, r: f64) -> f64 {
        let (_, delta) = self.dist(r);
        0.5 * (-self.sigma * self.z).exp() * one_minus_exp_over(self.sigma, delta)
    }

    /// ∫₀^r 2πr′ E dr′ = ½ e^{−σ|z|}[(1 − e^{−σδ}) + e^{−σδ} δ/d].
    pub(crate) fn flux_head(&self, r: f64) -> f64 {
        let (d, delta) = self.dist(r);
        if d == 0.0 {
            return 0.0;
        }
        let e = (-self.sigma * delta).exp();
        0.5 * (-self.sigma * self.z).exp() * (-(-self.sigma * delta).exp_m1() + e * delta / d)
    }

    /// ∫_r^∞ 2πr′ E dr′ = ½ |z| e^{−σd}/d.
    pub(crate) fn flux_tail(&self, r: f64) -> f64 {
        let (d, _) = self.dist(r);
        if d == 0.0 {
            return 0.5;
        }
        0.5 * self.z * (-self.sigma * d).exp() / d
    }

    /// ∫₀^∞ 2πr′ E dr′ = ½ e^{−σ|z|}.
    pub(crate) fn flux_total(&self) -> f64 {
        0.5 * (-self.sigma * self.z).exp()
    }
}

/// φ_near(r) − φ_far(r) for two sources with |z_near| < |z_far|, without the cancellation that
/// the plain difference suffers far out (both ~1/r, the difference ~1/r³):
/// e^{−σd_n}[Δ/(d_n d_f) + (1 − e^{−σΔ})/d_f]/(4π), Δ = d_f − d_n.
pub(crate) fn phi_difference(near: &Source, far: &Source, r: f64) -> f64 {
    let (dn, _) = near.dist(r);
    let (df, _) = far.dist(r);
    let gap = (far.z * far.z - near.z * near.z) / (dn + df);
    let spread = -(-near.sigma * gap).exp_m1();
    (-near.sigma * dn).exp() * (gap / (dn * df) + spread / df) / (4.0 * PI)
}

/// ∫_r^∞ 2πr′ (φ_near − φ_far) dr′ for two sources with |z_near| < |z_far| (finite even at
/// σ = 0, where each alone diverges): ½ e^{−σd_near}(1 − e^{−σ(d_far − d_near)})/σ.
pub(crate) fn phi_difference_tail(near: &Source, far: &Source, r: f64) -> f64 {
    let (dn, _) = near.dist(r);
    let (df, _) = far.dist(r);
    let gap = (far.z * far.z - near.z * near.z) / (dn + df);
    0.5 * (-near.sigma * dn).exp() * one_minus_exp_over(near.sigma, gap)
}

/// ∫₀^∞ 2πr′ (φ_near − φ_far) dr′ = ½ e^{−σ|z_near|}(1 − e^{−σ(|z_far| − |z_near|)})/σ.
pub(crate) fn phi_difference_total(near: &Source, far: &Source) -> f64 {
    0.5 * (-near.sigma * near.z).exp() * one_minus_exp_over(near.sigma, far.z - near.z)
}
