//! The Monte Carlo transport model behind the same [`Model`] trait as the diffusion models, so
//! it bakes into tables like any other (`bake --model mc`).
//!
//! - ρ_eff(α') for *every* albedo comes from one non-absorbing run ("white" Monte Carlo): in
//!   units of the unreduced mean free path the walk does not depend on α' at all, only the weight
//!   a^k that a path with k collisions keeps does (a = σs/σt). Recording the collision count of
//!   every exit gives ρ_eff(α') = (1 − F(1))/N · Σ_exits a(α')^k exactly for those paths: smooth
//!   and monotone in α', so the baker's albedo inversion works on it as on a closed form.
//! - The radial shape at one albedo comes from its own run (implicit capture) tallied on fine
//!   bins; the profile is the derivative of a monotone C¹ (Fritsch–Carlson) interpolant of the
//!   cumulative exiting weight at the bin edges, so pdf, cdf and sample are one consistent,
//!   smooth function. Its noise is the simulation's: ~1/√(photons per bin).
//!
//! Seeds are fixed (per albedo, from the albedo's bits), so the model is deterministic.

use super::{Model, Profile};
use crate::fresnel::dielectric;
use crate::monte_carlo::{Bins, Setup, simulate};
use std::f64::consts::PI;

/// The Monte Carlo model at one (η, g), with the white run for ρ_eff.
pub struct MonteCarloModel {
    eta: f64,
    g: f64,
    photons: u64,
    /// (collision count, exits with that count) of the non-absorbing run, and its size.
    white: Vec<(u32, u64)>,
    white_photons: u64,
}

/// Radial bins of the per-albedo runs: 160 bins uniform in ln(1 + r/0.01) up to r = 5000
/// (~0.1 e-fold each; finer bins only buy noise at any affordable photon count).
fn radial_bins() -> Bins {
    Bins::log_linear(160, 0.01, 5000.0)
}

impl MonteCarloModel {
    /// The model with `photons` per albedo (and as many for the white run).
    pub fn new(eta: f64, g: f64, photons: u64) -> MonteCarloModel {
        let white_photons = photons.max(1 << 12);
        let counts = crate::monte_carlo::exit_collision_counts(eta, g, white_photons, 0xC011);
        MonteCarloModel {
            eta,
            g,
            photons: photons.max(1 << 12),
            white: counts,
            white_photons,
        }
    }

    /// Single-scattering albedo a = σs/σt for reduced albedo α'.
    fn single_albedo(&self, albedo: f64) -> f64 {
        let ss = albedo / (1.0 - self.g);
        let st = (1.0 - albedo) + ss;
        if st > 0.0 { ss / st } else { 0.0 }
    }
}

impl Model for MonteCarloModel {
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_> {
        let albedo = if albedo.is_nan() {
            0.0
        } else {
            albedo.clamp(0.0, 1.0)
        };
        // At α' = 0 nothing scatters; the profile there is the α' → 0 limit shape, which a run
        // at α' = 1e-6 gives (implicit capture keeps every path, only the weights scale).
        let sim = albedo.max(1e-6);
        let setup = Setup {
            albedo: sim,
            eta: self.eta,
            g: self.g,
            photons: self.photons,
            seed: albedo.to_bits() ^ 0x5EED,
            analog: false,
        };
        let t = simulate(&setup, &radial_bins(), &|_| {});
        let edges = t.bins.edges.clone();
        let mut cum = vec![0.0];
        let mut acc = 0.0;
        for &(w, _) in &t.radial {
            acc += w;
            cum.push(acc);
        }
        let total = acc.max(f64::MIN_POSITIVE);
        for c in &mut cum {
            *c /= total;
        }
        Box::new(McProfile::new(albedo, self.rho_eff(sim) / sim, edges, cum))
    }

    fn rho_eff(&self, albedo: f64) -> f64 {
        let a = self.single_albedo(albedo.clamp(0.0, 1.0));
        let w0 = 1.0 - dielectric(1.0, self.eta);
        let sum: f64 = self
            .white
            .iter()
            .map(|&(k, n)| n as f64 * a.powi(k as i32))
            .sum();
        w0 * sum / self.white_photons as f64
    }
}

/// A radial profile given by its cumulative distribution at bin edges.
pub struct McProfile {
    albedo: f64,
    rho_per_albedo: f64,
    edges: Vec<f64>,
    cum: Vec<f64>,
    /// Fritsch–Carlson slopes dC/dr at the edges.
    slope: Vec<f64>,
}

impl McProfile {
    fn new(albedo: f64, rho_per_albedo: f64, edges: Vec<f64>, cum: Vec<f64>) -> McProfile {
        let n = edges.len();
        let secant: Vec<f64> = (0..n - 1)
            .map(|k| (cum[k + 1] - cum[k]) / (edges[k + 1] - edges[k]))
            .collect();
        let mut slope = vec![0.0; n];
        slope[0] = secant[0];
        slope[n - 1] = secant[n - 2];
        for k in 1..n - 1 {
            let (a, b) = (secant[k - 1], secant[k]);
            slope[k] = if a * b <= 0.0 {
                0.0
            } else {
                // Weighted harmonic mean (monotone, C¹).
                let (h0, h1) = (edges[k] - edges[k - 1], edges[k + 1] - edges[k]);
                let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
                (w1 + w2) / (w1 / a + w2 / b)
            };
        }
        McProfile {
            albedo,
            rho_per_albedo,
            edges,
            cum,
            slope,
        }
    }

    fn cell(&self, r: f64) -> Option<usize> {
        let k = self.edges.partition_point(|&e| e <= r);
        (k >= 1 && k < self.edges.len()).then(|| k - 1)
    }

    /// Hermite cubic on cell k at r: (C(r), C'(r)).
    fn hermite(&self, k: usize, r: f64) -> (f64, f64) {
        let (x0, x1) = (self.edges[k], self.edges[k + 1]);
        let h = x1 - x0;
        let t = (r - x0) / h;
        let (c0, c1) = (self.cum[k], self.cum[k + 1]);
        let (m0, m1) = (self.slope[k] * h, self.slope[k + 1] * h);
        let (t2, t3) = (t * t, t * t * t);
        let c = (2.0 * t3 - 3.0 * t2 + 1.0) * c0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * c1
            + (t3 - t2) * m1;
        let d = ((6.0 * t2 - 6.0 * t) * c0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * c1
            + (3.0 * t2 - 2.0 * t) * m1)
            / h;
        (c, d.max(0.0))
    }
}

impl Profile for McProfile {
    fn albedo(&self) -> f64 {
        self.albedo
    }
    fn profile(&self, r: f64) -> f64 {
        if r <= 0.0 {
            return self.profile(1e-9);
        }
        self.albedo * self.rho_per_albedo * self.pdf(r) / (2.0 * PI * r)
    }
    fn rho_eff_per_albedo(&self) -> f64 {
        self.rho_per_albedo
    }
    fn pdf(&self, r: f64) -> f64 {
        match self.cell(r.max(0.0)) {
            Some(k) => self.hermite(k, r.max(0.0)).1,
            None => 0.0,
        }
    }
    fn cdf(&self, r: f64) -> f64 {
        if r <= 0.0 {
            return 0.0;
        }
        match self.cell(r) {
            Some(k) => self.hermite(k, r).0.clamp(0.0, 1.0),
            None => 1.0,
        }
    }
    fn length_scale(&self) -> f64 {
        1.0
    }
    fn sample(&self, u: f64) -> f64 {
        if !(u > 0.0) {
            return 0.0;
        }
        let last = *self.edges.last().unwrap_or(&0.0);
        if u >= 1.0 {
            return last;
        }
        let k = self
            .cum
            .partition_point(|&c| c < u)
            .clamp(1, self.cum.len() - 1)
            - 1;
        // Bisection on the monotone Hermite cubic of the cell (60 halvings: exact in f64).
        let (mut lo, mut hi) = (self.edges[k], self.edges[k + 1]);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.hermite(k, mid).0 < u {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}
