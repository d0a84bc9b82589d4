//! Exact single scattering of a normally incident pencil beam in a semi-infinite medium with a
//! smooth dielectric boundary: the first-order term of radiative transport, shared by photon
//! beam diffusion (as its SS term) and the Monte Carlo model (which takes its one-collision
//! exits from here instead of from noisy tallies).
//!
//! Light that entered travels down, collides at depth t (density σs e^{−σt t} of scattering),
//! scatters toward the exit point at distance d = √(r² + t²) with the Henyey–Greenstein phase
//! function of the angle between the downward beam and the upward path, is attenuated by
//! e^{−σt d} and leaves with the Fresnel transmittance 1 − F(cos θ), cos θ = t/d:
//! SS(r) = ∫ σs e^{−σt(t + d)} p(−cos θ)(1 − F(cos θ)) cos θ / d² dt. Through t = r cot θ this is
//! r·SS(r) = σs ∫₀^{θc} e^{−σt r cot(θ/2)} p(−cos θ)(1 − F(cos θ)) cos θ dθ, finite at r = 0.
//! Everything is per unit power *entering* the medium (the entry Fresnel factor is the
//! renderer's, as for every model here).

use crate::coefficients::unreduced;
use crate::fresnel::internal;
use crate::quad::integrate;
use core::f64::consts::PI;

/// Relative tolerance of the angular integrals.
const TOL: f64 = 1e-12;

/// Henyey–Greenstein phase function of the scattering cosine.
pub(crate) fn hg(cos_theta: f64, g: f64) -> f64 {
    let denom = 1.0 + g * g - 2.0 * g * cos_theta;
    (1.0 - g * g) / (4.0 * PI * denom * denom.sqrt())
}

/// Largest angle from the normal at which light inside can leave (π/2 when η ≤ 1).
pub(crate) fn critical_angle(eta: f64) -> f64 {
    if eta > 1.0 {
        (1.0 / eta).asin()
    } else {
        0.5 * PI
    }
}

/// Single scattering at one (α', η, g), in optical units (σ't = 1).
#[derive(Clone, Copy, Debug)]
pub struct SingleScattering {
    /// Unreduced extinction σt = (1 − α') + α'/(1 − g).
    pub sigma_t: f64,
    g: f64,
    eta: f64,
    theta_c: f64,
}

impl SingleScattering {
    /// Single scattering at reduced albedo α', relative index η, anisotropy g ∈ (−1, 1).
    pub fn new(albedo: f64, eta: f64, g: f64) -> SingleScattering {
        let (_, sigma_t) = unreduced(albedo, g);
        SingleScattering {
            sigma_t,
            g,
            eta,
            theta_c: critical_angle(eta),
        }
    }

    /// r·SS(r)/α' = (1/(1−g)) ∫₀^{θc} e^{−σt r cot(θ/2)} p(−cos θ)(1 − F(cos θ)) cos θ dθ.
    pub fn r_ss(&self, r: f64) -> f64 {
        let f = |th: f64| {
            if th <= 0.0 {
                return if r > 0.0 { 0.0 } else { self.angular(1.0) };
            }
            let decay = (-self.sigma_t * r / (0.5 * th).tan()).exp();
            if decay == 0.0 {
                0.0
            } else {
                decay * self.angular(th.cos())
            }
        };
        integrate(f, 0.0, self.theta_c, TOL, 0.0) / (1.0 - self.g)
    }

    /// Total single-scattering reflectance divided by α', from the 1-D angular form
    /// 2π/((1 − g)σt) ∫₀^{θc} p(−cos θ)(1 − F(cos θ)) cos θ tan(θ/2) dθ (independent of any
    /// radial quadrature).
    pub fn total_per_albedo(&self) -> f64 {
        let f = |th: f64| self.angular(th.cos()) * (0.5 * th).tan();
        2.0 * PI / ((1.0 - self.g) * self.sigma_t) * integrate(f, 0.0, self.theta_c, 1e-14, 0.0)
    }

    fn angular(&self, c: f64) -> f64 {
        hg(-c, self.g) * (1.0 - internal(c, self.eta)) * c
    }
}
