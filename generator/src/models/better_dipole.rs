//! Better dipole (d'Eon 2012): the dipole with Grosjean's diffusion coefficient, an extrapolated
//! boundary from exact Fresnel moments, and both fluence and flux terms.
//!
//! σ't = 1: D = (2σa + σ's)/3 = (2 − α')/3, σ_tr = √(σa/D), A = (1 + 3ρ₂)/(1 − 2ρ₁) with ρₙ the
//! exact internal Fresnel moments, z_b = 2AD, z_r = 1, z_v = −z_r − 2z_b,
//! R_d = α' [C_φ φ(r) + C_E E(r)], C_φ = (1 − 2ρ₁)/4, C_E = (1 − 3ρ₂)/2, where
//! φ = (φ_r − φ_v)/D and E = E_r + E_v in the notation of the kernels module.

use super::kernels::{Source, phi_difference, phi_difference_tail, phi_difference_total};
use super::{Model, Profile, clamp_albedo};
use crate::fresnel::internal_moment;
use core::f64::consts::PI;

/// Boundary constants from the exact Fresnel moments, shared with photon beam diffusion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Boundary {
    /// A = (1 + 3ρ₂)/(1 − 2ρ₁).
    pub a: f64,
    /// C_φ = (1 − 2ρ₁)/4.
    pub c_phi: f64,
    /// C_E = (1 − 3ρ₂)/2.
    pub c_e: f64,
}

impl Boundary {
    /// The constants for relative index η, moments integrated exactly.
    pub(crate) fn new(eta: f64) -> Boundary {
        let rho1 = internal_moment(1, eta);
        let rho2 = internal_moment(2, eta);
        Boundary {
            a: (1.0 + 3.0 * rho2) / (1.0 - 2.0 * rho1),
            c_phi: 0.25 * (1.0 - 2.0 * rho1),
            c_e: 0.5 * (1.0 - 3.0 * rho2),
        }
    }
}

/// Grosjean's D and σ_tr in optical units for albedo α'.
pub(crate) fn diffusion_constants(albedo: f64) -> (f64, f64) {
    let d = (2.0 - albedo) / 3.0;
    (d, ((1.0 - albedo) / d).sqrt())
}

/// The better dipole for relative index η.
#[derive(Clone, Copy, Debug)]
pub struct BetterDipole {
    boundary: Boundary,
}

impl BetterDipole {
    /// A better dipole for relative index η.
    pub fn new(eta: f64) -> BetterDipole {
        BetterDipole {
            boundary: Boundary::new(eta),
        }
    }
}

/// The better dipole at one albedo.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BetterDipoleProfile {
    albedo: f64,
    real: Source,
    virt: Source,
    /// C_φ / D.
    k_phi: f64,
    c_e: f64,
    total: f64,
}

impl Model for BetterDipole {
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_> {
        let albedo = clamp_albedo(albedo);
        let (d, sigma) = diffusion_constants(albedo);
        let zb = 2.0 * self.boundary.a * d;
        let real = Source { z: 1.0, sigma };
        let virt = Source {
            z: 1.0 + 2.0 * zb,
            sigma,
        };
        let k_phi = self.boundary.c_phi / d;
        let c_e = self.boundary.c_e;
        let total = k_phi * phi_difference_total(&real, &virt)
            + c_e * (real.flux_total() + virt.flux_total());
        Box::new(BetterDipoleProfile {
            albedo,
            real,
            virt,
            k_phi,
            c_e,
            total,
        })
    }
}

impl BetterDipoleProfile {
    fn shape(&self, r: f64) -> f64 {
        self.k_phi * phi_difference(&self.real, &self.virt, r)
            + self.c_e * (self.real.flux(r) + self.virt.flux(r))
    }
}

impl Profile for BetterDipoleProfile {
    fn albedo(&self) -> f64 {
        self.albedo
    }
    fn profile(&self, r: f64) -> f64 {
        self.albedo * self.shape(r)
    }
    fn rho_eff_per_albedo(&self) -> f64 {
        self.total
    }
    fn pdf(&self, r: f64) -> f64 {
        2.0 * PI * r * self.shape(r) / self.total
    }
    fn cdf(&self, r: f64) -> f64 {
        // Far out the two φ heads grow alike (∝ r at σ = 0) and their difference cancels;
        // the complement has no cancellation there.
        if r > 4.0 * self.virt.z {
            return 1.0 - self.ccdf(r);
        }
        let head = self.k_phi * (self.real.phi_head(r) - self.virt.phi_head(r))
            + self.c_e * (self.real.flux_head(r) + self.virt.flux_head(r));
        head / self.total
    }
    fn ccdf(&self, r: f64) -> f64 {
        let tail = self.k_phi * phi_difference_tail(&self.real, &self.virt, r)
            + self.c_e * (self.real.flux_tail(r) + self.virt.flux_tail(r));
        tail / self.total
    }
    fn length_scale(&self) -> f64 {
        self.virt.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::checks;

    #[test]
    fn published_effective_albedo() {
        // d'Eon's model with exactly integrated moments; pbrt's fits give 0.270469.
        let m = BetterDipole::new(1.3);
        assert!(
            (m.rho_eff(0.9) - 0.270_316_973_103_545_5).abs() < 1e-12,
            "{}",
            m.rho_eff(0.9)
        );
    }

    #[test]
    fn consistency_and_limits() {
        for eta in [1.0, 1.33, 1.5] {
            let m = BetterDipole::new(eta);
            checks::all_checks(&m, 1e-10);
            // α' = 1 conserves energy exactly: C_φ·2A + C_E = 1.
            assert!((m.rho_eff(1.0) - 1.0).abs() < 1e-14, "{}", m.rho_eff(1.0));
        }
    }
}
