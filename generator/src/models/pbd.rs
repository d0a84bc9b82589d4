//! Photon beam diffusion (Habel et al. 2013, in the form pbrt-v3 uses): multiple scattering from
//! the better-dipole kernels integrated along the refracted beam, plus exact single scattering.
//!
//! In optical units (σ't = 1) with σs = α'/(1 − g), σt = (1 − α') + σs:
//!
//! - MS(r) = α'² ∫₀^∞ e^{−z} κ(r, z) [C_φ φ(r; z) + C_E E(r; z)] dz, the real source at depth z,
//!   the virtual one at −z − 2z_b, κ = 1 − e^{−2(d_r + z)};
//! - SS(r) = ∫_{t_c}^∞ σs e^{−σt(t + d)} p(−t/d) (1 − F(t/d)) (t/d)/d² dt, evaluated through
//!   t = r cot θ as SS(r) = (σs/r) ∫₀^{θc} e^{−σt r cot(θ/2)} p(−cos θ)(1 − F(cos θ)) cos θ dθ,
//!   θc the critical angle (sin θc = 1/η), p the Henyey–Greenstein phase function of the angle
//!   between the downward beam and the upward path to the exit point.
//!
//! Both integrals are adaptive (pbrt's fixed 100-point rules are ~19% off at r = 0.0025). The
//! radial normalisation ρ_eff/α' = ∫ 2πr (α' MS′ + SS′) dr is a 2-D integral; each
//! [`PbdProfile`] computes it once on doubling radial panels and keeps the cumulative sums, so
//! cdf(r) costs one short panel. SS grows like 1/r and MS like ln(1/r) as r → 0: the profile is
//! +∞ at r = 0 while the pdf (∝ r·R) stays finite.
//!
//! This is the converged reference (`exact`, the report and the accuracy suite use it). The
//! baker uses the same model on fixed-order rules, [`super::pbd_fast`], tested against this
//! one to ≤ 1e-9 relative.

use super::better_dipole::{Boundary, diffusion_constants};
use super::kernels::{Source, phi_difference};
use super::single_scattering::SingleScattering;
use super::{Model, Profile, clamp_albedo};
use crate::quad::{integrate, integrate_to_infinity, solve_increasing};
use core::f64::consts::PI;

/// Relative tolerance of the inner (per-radius) integrals.
const INNER_TOL: f64 = 1e-12;
/// Relative tolerance of each radial panel.
const PANEL_TOL: f64 = 1e-11;
/// First radial knot after 0; knots then double.
const FIRST_KNOT: f64 = 1.0 / 1024.0;

/// Photon beam diffusion for relative index η and anisotropy g.
#[derive(Clone, Copy, Debug)]
pub struct PhotonBeamDiffusion {
    eta: f64,
    g: f64,
    boundary: Boundary,
}

impl PhotonBeamDiffusion {
    /// PBD for relative index η and Henyey–Greenstein anisotropy g ∈ (−1, 1).
    pub fn new(eta: f64, g: f64) -> PhotonBeamDiffusion {
        PhotonBeamDiffusion {
            eta,
            g,
            boundary: Boundary::new(eta),
        }
    }

    /// Total single-scattering reflectance divided by α' (see
    /// [`SingleScattering::total_per_albedo`]; independent of the radial quadrature).
    pub fn single_scattering_total_per_albedo(&self, albedo: f64) -> f64 {
        SingleScattering::new(albedo, self.eta, self.g).total_per_albedo()
    }
}

/// PBD at one albedo, with its radial cumulative sums.
#[derive(Clone, Debug)]
pub(crate) struct PbdProfile {
    albedo: f64,
    sigma_tr: f64,
    zb: f64,
    k_phi: f64,
    c_e: f64,
    ss: SingleScattering,
    /// Radial knots 0 = r₀ < r₁ < … (doubling from [`FIRST_KNOT`]).
    knots: Vec<f64>,
    /// ∫₀^{r_k} 2πr R/α' dr.
    head: Vec<f64>,
    /// ∫_{r_k}^∞ 2πr R/α' dr.
    tail: Vec<f64>,
    /// ρ_eff/α'.
    total: f64,
}

impl Model for PhotonBeamDiffusion {
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_> {
        Box::new(PbdProfile::new(self, albedo))
    }
}

impl PbdProfile {
    /// Builds the profile and its radial cumulative sums.
    pub(crate) fn new(m: &PhotonBeamDiffusion, albedo: f64) -> PbdProfile {
        let albedo = clamp_albedo(albedo);
        let (d, sigma_tr) = diffusion_constants(albedo);
        let mut p = PbdProfile {
            albedo,
            sigma_tr,
            zb: 2.0 * m.boundary.a * d,
            k_phi: m.boundary.c_phi / d,
            c_e: m.boundary.c_e,
            ss: SingleScattering::new(albedo, m.eta, m.g),
            knots: vec![0.0],
            head: vec![0.0],
            tail: Vec::new(),
            total: 0.0,
        };
        // Panels double until two in a row add < 1e-16 of the total; a 1/r² tail beyond the
        // last knot is then below that too (α' = 1 is the only such tail; the rest decay
        // exponentially).
        let mut parts = Vec::new();
        let (mut lo, mut hi) = (0.0, FIRST_KNOT);
        let mut sum = 0.0;
        let mut quiet = 0;
        while quiet < 2 && parts.len() < 200 {
            let part = integrate(|r| 2.0 * PI * p.r_shape(r), lo, hi, PANEL_TOL, 0.0);
            sum += part;
            parts.push(part);
            p.knots.push(hi);
            p.head.push(sum);
            quiet = if part <= 1e-16 * sum { quiet + 1 } else { 0 };
            lo = hi;
            hi *= 2.0;
        }
        p.total = sum;
        // Tails summed from the far end so they keep relative accuracy.
        let mut t = 0.0;
        p.tail = vec![0.0; p.knots.len()];
        for k in (0..parts.len()).rev() {
            t += parts[k];
            p.tail[k] = t;
        }
        p
    }

    /// r·R(r)/α' = α' r MS′(r) + r SS′(r), finite at r = 0.
    fn r_shape(&self, r: f64) -> f64 {
        let ms = if r > 0.0 {
            self.albedo * r * self.ms(r)
        } else {
            0.0
        };
        ms + self.r_ss(r)
    }

    /// MS(r)/α'² = ∫₀^∞ e^{−z} κ [C_φ φ + C_E E] dz.
    fn ms(&self, r: f64) -> f64 {
        let f = |z: f64| {
            let real = Source {
                z,
                sigma: self.sigma_tr,
            };
            let virt = Source {
                z: z + 2.0 * self.zb,
                sigma: self.sigma_tr,
            };
            let (dr, _) = real.dist(r);
            let kappa = -(-2.0 * (dr + z)).exp_m1();
            let kernel = self.k_phi * phi_difference(&real, &virt, r)
                + self.c_e * (real.flux(r) + virt.flux(r));
            (-z).exp() * kappa * kernel
        };
        integrate_to_infinity(f, 0.0, 0.25 * r.min(1.0), INNER_TOL)
    }

    /// r·SS(r)/α'.
    fn r_ss(&self, r: f64) -> f64 {
        self.ss.r_ss(r)
    }

    /// Index k of the panel [r_k, r_{k+1}) holding r (None past the last knot, or for NaN).
    fn panel(&self, r: f64) -> Option<usize> {
        let k = self.knots.partition_point(|&x| x <= r);
        (k >= 1 && k < self.knots.len()).then(|| k - 1)
    }
}

impl Profile for PbdProfile {
    fn albedo(&self) -> f64 {
        self.albedo
    }
    fn profile(&self, r: f64) -> f64 {
        if !(r > 0.0) {
            return f64::INFINITY;
        }
        self.albedo * self.r_shape(r) / r
    }
    fn rho_eff_per_albedo(&self) -> f64 {
        self.total
    }
    fn pdf(&self, r: f64) -> f64 {
        if !(r >= 0.0) {
            return 0.0;
        }
        2.0 * PI * self.r_shape(r) / self.total
    }
    fn cdf(&self, r: f64) -> f64 {
        if !(r > 0.0) {
            return 0.0;
        }
        let f = |x: f64| 2.0 * PI * self.r_shape(x);
        match self.panel(r) {
            Some(k) => (self.head[k] + integrate(f, self.knots[k], r, PANEL_TOL, 0.0)) / self.total,
            None => 1.0 - self.ccdf(r),
        }
    }
    fn ccdf(&self, r: f64) -> f64 {
        if !(r > 0.0) {
            return 1.0;
        }
        let f = |x: f64| 2.0 * PI * self.r_shape(x);
        match self.panel(r) {
            Some(k) => {
                (integrate(f, r, self.knots[k + 1], PANEL_TOL, 0.0) + self.tail[k + 1]) / self.total
            }
            None => integrate_to_infinity(f, r, r, PANEL_TOL) / self.total,
        }
    }
    fn length_scale(&self) -> f64 {
        1.0 + 2.0 * self.zb
    }
    /// Newton on the panel of the cumulative sums that holds u (no bracketing search).
    fn sample(&self, u: f64) -> f64 {
        if !(u > 0.0) {
            return 0.0;
        }
        if u >= 1.0 {
            return f64::INFINITY;
        }
        let target = u * self.total;
        let k = self
            .head
            .partition_point(|&h| h < target)
            .clamp(1, self.knots.len() - 1)
            - 1;
        let (lo, hi) = (self.knots[k], self.knots[k + 1]);
        let f = |x: f64| 2.0 * PI * self.r_shape(x);
        // Linear guess inside the panel.
        let span = (self.head[k + 1] - self.head[k]).max(f64::MIN_POSITIVE);
        let x0 = lo + (hi - lo) * ((target - self.head[k]) / span).clamp(0.0, 1.0);
        if u <= 0.5 {
            let g = |r: f64| (self.head[k] + integrate(f, lo, r, PANEL_TOL, 0.0)) / self.total - u;
            solve_increasing(g, |r| self.pdf(r), lo, hi, x0, 1e-14, 1e-300)
        } else {
            let tail = 1.0 - u;
            let g = |r: f64| {
                tail - (integrate(f, r, hi, PANEL_TOL, 0.0) + self.tail[k + 1]) / self.total
            };
            solve_increasing(g, |r| self.pdf(r), lo, hi, x0, 1e-14, 1e-300)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fresnel::internal;
    use crate::models::checks;
    use crate::models::single_scattering::hg;

    #[test]
    fn consistency_and_limits() {
        checks::all_checks(&PhotonBeamDiffusion::new(1.33, 0.0), 1e-10);
    }

    #[test]
    fn single_scattering_energy_matches_angular_closed_form() {
        for (eta, g) in [(1.33, 0.0), (1.5, 0.6), (1.0, -0.3)] {
            let m = PhotonBeamDiffusion::new(eta, g);
            // At α' = 0 only single scattering remains (MS ∝ α'²).
            let p = PbdProfile::new(&m, 0.0);
            let exact = m.single_scattering_total_per_albedo(0.0);
            assert!(
                (p.total / exact - 1.0).abs() < 1e-10,
                "η={eta} g={g}: {} vs {exact}",
                p.total
            );
        }
    }

    #[test]
    fn single_scattering_radial_form_matches_depth_form() {
        // The θ-substituted SS against the direct depth integral of DESIGN.md.
        let m = PhotonBeamDiffusion::new(1.33, 0.4);
        let p = PbdProfile::new(&m, 0.8);
        for r in [0.0025, 0.1, 1.0, 4.0] {
            let tc = r * (1.33f64 * 1.33 - 1.0).sqrt();
            let f = |t: f64| {
                let d = (r * r + t * t).sqrt();
                let c = t / d;
                (-p.ss.sigma_t * (t + d)).exp() * hg(-c, 0.4) * (1.0 - internal(c, 1.33)) * c
                    / (d * d)
            };
            let direct = integrate_to_infinity(f, tc, r, 1e-13) / (1.0 - 0.4);
            let via_theta = p.r_ss(r) / r;
            assert!(
                (direct / via_theta - 1.0).abs() < 1e-10,
                "r={r}: {direct} vs {via_theta}"
            );
        }
    }

    #[test]
    fn converged_where_fixed_rules_fail() {
        // pbrt's fixed 100-point rule is ~19% off at r = 0.0025; refine and compare.
        let m = PhotonBeamDiffusion::new(1.33, 0.0);
        let p = PbdProfile::new(&m, 0.9);
        let r = 0.0025;
        let coarse = p.ms(r);
        let fine = integrate(
            |z| {
                let real = Source {
                    z,
                    sigma: p.sigma_tr,
                };
                let virt = Source {
                    z: z + 2.0 * p.zb,
                    sigma: p.sigma_tr,
                };
                let (dr, _) = real.dist(r);
                let kernel = p.k_phi * phi_difference(&real, &virt, r)
                    + p.c_e * (real.flux(r) + virt.flux(r));
                (-z).exp() * -(-2.0 * (dr + z)).exp_m1() * kernel
            },
            0.0,
            60.0,
            1e-14,
            0.0,
        );
        assert!((coarse / fine - 1.0).abs() < 1e-10, "{coarse} vs {fine}");
    }
}
