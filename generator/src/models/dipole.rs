//! Classical dipole (Jensen et al. 2001), the model derived in the seed lecture.
//!
//! σ't = 1, D = 1/3, σ_tr = √(3σa) = √(3(1 − α')), z_r = 1, z_v = z_r + 4AD with
//! A = (1 + F_dr)/(1 − F_dr) and F_dr from the polynomial fit. Both sources contribute flux:
//! R_d(r) = α' [E_r(r) + E_v(r)], so ρ_eff = (α'/2)(e^{−σ_tr z_r} + e^{−σ_tr z_v}) and the CDF
//! and its complement are closed forms.

use super::kernels::Source;
use super::{Model, Profile, clamp_albedo};
use crate::fresnel::fdr_polynomial;
use core::f64::consts::PI;

/// The classical dipole for relative index `eta`.
#[derive(Clone, Copy, Debug)]
pub struct Dipole {
    /// z_v − z_r = 4AD in mean free paths (depends on η only).
    gap: f64,
}

impl Dipole {
    /// A classical dipole for relative index η.
    pub fn new(eta: f64) -> Dipole {
        let fdr = fdr_polynomial(eta);
        let a = (1.0 + fdr) / (1.0 - fdr);
        Dipole { gap: 4.0 * a / 3.0 }
    }
}

/// The dipole at one albedo.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DipoleProfile {
    albedo: f64,
    real: Source,
    virt: Source,
    total: f64,
}

impl Model for Dipole {
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_> {
        let albedo = clamp_albedo(albedo);
        let sigma = (3.0 * (1.0 - albedo)).sqrt();
        let real = Source { z: 1.0, sigma };
        let virt = Source {
            z: 1.0 + self.gap,
            sigma,
        };
        let total = real.flux_total() + virt.flux_total();
        Box::new(DipoleProfile {
            albedo,
            real,
            virt,
            total,
        })
    }
}

impl Profile for DipoleProfile {
    fn albedo(&self) -> f64 {
        self.albedo
    }
    fn profile(&self, r: f64) -> f64 {
        self.albedo * (self.real.flux(r) + self.virt.flux(r))
    }
    fn rho_eff_per_albedo(&self) -> f64 {
        self.total
    }
    fn pdf(&self, r: f64) -> f64 {
        2.0 * PI * r * (self.real.flux(r) + self.virt.flux(r)) / self.total
    }
    fn cdf(&self, r: f64) -> f64 {
        (self.real.flux_head(r) + self.virt.flux_head(r)) / self.total
    }
    fn ccdf(&self, r: f64) -> f64 {
        (self.real.flux_tail(r) + self.virt.flux_tail(r)) / self.total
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
    fn published_effective_albedos_at_eta_1_3() {
        let m = Dipole::new(1.3);
        for (a, rho) in [(0.9, 0.299129), (0.99, 0.644525), (0.999, 0.863916)] {
            assert!(
                (m.rho_eff(a) - rho).abs() < 5e-7,
                "α'={a}: {}",
                m.rho_eff(a)
            );
        }
    }

    #[test]
    fn consistency_and_limits() {
        for eta in [1.0, 1.5] {
            checks::all_checks(&Dipole::new(eta), 1e-10);
        }
        let m = Dipole::new(1.3);
        checks::all_checks(&m, 1e-10);
        // α' = 1: no absorption, everything comes back.
        assert!((m.rho_eff(1.0) - 1.0).abs() < 1e-15);
        assert_eq!(m.rho_eff(0.0), 0.0);
    }
}
