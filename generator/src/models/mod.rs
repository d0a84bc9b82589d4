//! The exact diffusion models, in f64 and optical units (σ't = 1), behind one trait.
//!
//! A [`Model`] is a family of radial profiles indexed by the reduced albedo α'; [`Model::at`]
//! fixes α' and returns a [`Profile`] holding whatever per-albedo constants the model needs
//! (for photon beam diffusion that includes its normalisation, a 2-D integral). Adding a model
//! is one new file implementing these two traits plus a line in [`ModelSpec::build`].

mod better_dipole;
mod burley;
mod dipole;
mod kernels;
mod monte_carlo;
mod pbd;
mod pbd_fast;
mod single_scattering;
mod total;
mod valid_range;

pub use better_dipole::BetterDipole;
pub use burley::{Burley, BurleyFit};
pub use dipole::Dipole;
pub use monte_carlo::{COLLISION_CAP, McProfile, MonteCarloModel, WHITE_RUN_SEED};
pub use pbd::PhotonBeamDiffusion;
pub use pbd_fast::{FastPbdProfile, FastPhotonBeamDiffusion};
pub use single_scattering::SingleScattering;
pub use total::{Total, TotalModel};
pub use valid_range::{
    HEADER_ETA, HEADER_G, PBD_MAX_WHITE_RHO_EFF, Range, RangeError, show_number,
};

use crate::quad::{illinois, solve_increasing};

/// Which model, with its parameters: everything needed to rebuild it exactly.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModelSpec {
    /// The model family.
    pub kind: ModelKind,
    /// Relative index of refraction η = n_inside/n_outside (unused by Burley).
    pub eta: f64,
    /// Henyey–Greenstein anisotropy g (used by photon beam diffusion's single scattering).
    pub g: f64,
    /// The s(A) fit for normalized diffusion (unused by the others).
    pub burley_fit: BurleyFit,
    /// log₂ of the photons per albedo of the Monte Carlo model (unused by the others).
    #[serde(default = "default_mc_photons_log2")]
    pub mc_photons_log2: u8,
}

/// 2²⁰ photons in the white run behind every albedo of a Monte Carlo table (≈ 27 s on 2 cores).
pub const DEFAULT_MC_PHOTONS_LOG2: u8 = 20;

fn default_mc_photons_log2() -> u8 {
    DEFAULT_MC_PHOTONS_LOG2
}

/// The model families.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ModelKind {
    /// Classical dipole, Jensen et al. 2001.
    Dipole,
    /// Better dipole, d'Eon 2012.
    BetterDipole,
    /// Photon beam diffusion, Habel et al. 2013.
    Pbd,
    /// Normalized diffusion, Christensen & Burley 2015.
    Burley,
    /// Monte Carlo radiative transport (the ground truth, with statistical noise).
    MonteCarlo,
}

impl ModelKind {
    /// Every model, in CLI order.
    pub const ALL: [ModelKind; 5] = [
        ModelKind::Dipole,
        ModelKind::BetterDipole,
        ModelKind::Pbd,
        ModelKind::Burley,
        ModelKind::MonteCarlo,
    ];

    /// The CLI name (`dipole`, `better-dipole`, `pbd`, `burley`, `mc`).
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Dipole => "dipole",
            ModelKind::BetterDipole => "better-dipole",
            ModelKind::Pbd => "pbd",
            ModelKind::Burley => "burley",
            ModelKind::MonteCarlo => "mc",
        }
    }

    /// Parses a CLI name.
    pub fn from_name(s: &str) -> Option<ModelKind> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

impl ModelSpec {
    /// A spec with the defaults η = 1.33, g = 0, Burley fit = diffuse transmission.
    pub fn new(kind: ModelKind) -> ModelSpec {
        ModelSpec {
            kind,
            eta: 1.33,
            g: 0.0,
            burley_fit: BurleyFit::Transmission,
            mc_photons_log2: DEFAULT_MC_PHOTONS_LOG2,
        }
    }

    /// The model the baker tabulates: [`build`](Self::build), except that photon beam
    /// diffusion is evaluated on fixed-order rules ([`FastPhotonBeamDiffusion`], within 1e-9
    /// of the adaptive model over the table domain) instead of nested adaptive quadrature.
    /// Its profiles are [`Total`].
    pub fn build_for_bake(&self) -> Box<dyn Model> {
        match self.kind {
            ModelKind::Pbd => Box::new(TotalModel(Box::new(FastPhotonBeamDiffusion::new(
                self.eta, self.g,
            )))),
            _ => self.build(),
        }
    }

    /// Instantiates the model (exact: adaptive quadrature where there is no closed form); its
    /// profiles are [`Total`] (any f64 argument, NaN and ±∞ included).
    pub fn build(&self) -> Box<dyn Model> {
        Box::new(TotalModel(self.build_raw()))
    }

    fn build_raw(&self) -> Box<dyn Model> {
        match self.kind {
            ModelKind::Dipole => Box::new(Dipole::new(self.eta)),
            ModelKind::BetterDipole => Box::new(BetterDipole::new(self.eta)),
            ModelKind::Pbd => Box::new(PhotonBeamDiffusion::new(self.eta, self.g)),
            ModelKind::Burley => Box::new(Burley::new(self.burley_fit)),
            ModelKind::MonteCarlo => Box::new(MonteCarloModel::new(
                self.eta,
                self.g,
                1u64 << self.mc_photons_log2.min(40),
            )),
        }
    }
}

/// A diffusion model: radial profiles indexed by the reduced albedo α' ∈ [0, 1].
pub trait Model: Send + Sync {
    /// The profile at albedo α' (clamped to [0, 1]; NaN is treated as 0).
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_>;

    /// Effective albedo ρ_eff(α') = ∫ 2πr R_d(r) dr.
    fn rho_eff(&self, albedo: f64) -> f64 {
        self.at(albedo).rho_eff()
    }

    /// The albedo α' whose ρ_eff is `rho`, clamped to [0, 1] when `rho` is outside
    /// [ρ_eff(0), ρ_eff(1)]. Illinois regula falsi on the monotone ρ_eff, to 1e-14 in α'.
    fn albedo_from_rho_eff(&self, rho: f64) -> f64 {
        let (fa, fb) = (self.rho_eff(0.0) - rho, self.rho_eff(1.0) - rho);
        if !(fa < 0.0) {
            return 0.0;
        }
        if !(fb > 0.0) {
            return 1.0;
        }
        illinois(|a| self.rho_eff(a) - rho, 0.0, 1.0, fa, fb, 1e-14)
    }
}

/// One radial profile (fixed α'), optical units.
pub trait Profile {
    /// The reduced albedo this profile was built for.
    fn albedo(&self) -> f64;

    /// R_d(r): diffuse reflectance per unit area at distance `r` per unit incident power.
    fn profile(&self, r: f64) -> f64;

    /// ρ_eff / α', finite as α' → 0 (so tables can interpolate it without losing relative
    /// accuracy at low albedo).
    fn rho_eff_per_albedo(&self) -> f64;

    /// ρ_eff = ∫₀^∞ 2πr R_d(r) dr.
    fn rho_eff(&self) -> f64 {
        self.albedo() * self.rho_eff_per_albedo()
    }

    /// Radial density 2πr R_d(r)/ρ_eff; at α' = 0 the limit shape.
    fn pdf(&self, r: f64) -> f64;

    /// ∫₀^r pdf.
    fn cdf(&self, r: f64) -> f64;

    /// 1 − cdf(r), computed without cancellation in the tail.
    fn ccdf(&self, r: f64) -> f64 {
        1.0 - self.cdf(r)
    }

    /// A length over which the profile changes, to bracket the inverse CDF.
    fn length_scale(&self) -> f64 {
        1.0
    }

    /// The radius r with cdf(r) = u (0 for u ≤ 0, +∞ for u ≥ 1), relative accuracy 1e-13.
    fn sample(&self, u: f64) -> f64 {
        invert_cdf(self, u)
    }

    /// The radius holding fraction `q` of the energy: the inverse CDF at q.
    fn r_max(&self, q: f64) -> f64 {
        self.sample(q)
    }
}

/// Inverse CDF by safeguarded Newton: on cdf for u ≤ ½, on the complement for u > ½ (so the
/// tail keeps its relative accuracy).
pub fn invert_cdf<P: Profile + ?Sized>(p: &P, u: f64) -> f64 {
    if !(u > 0.0) {
        return 0.0;
    }
    if u >= 1.0 {
        return f64::INFINITY;
    }
    // Bracket by doubling from the profile's length scale.
    let mut hi = p.length_scale();
    let mut lo = 0.0;
    let mut guard = 0;
    while p.cdf(hi) < u && guard < 2000 {
        lo = hi;
        hi *= 2.0;
        guard += 1;
    }
    let x0 = 0.5 * (lo + hi);
    if u <= 0.5 {
        solve_increasing(|r| p.cdf(r) - u, |r| p.pdf(r), lo, hi, x0, 1e-14, 1e-300)
    } else {
        let tail = 1.0 - u;
        solve_increasing(
            |r| tail - p.ccdf(r),
            |r| p.pdf(r),
            lo,
            hi,
            x0,
            1e-14,
            1e-300,
        )
    }
}

/// `(1 − e^{−σδ})/σ`, stable for small σδ and exact (= δ) at σ = 0.
pub(crate) fn one_minus_exp_over(sigma: f64, delta: f64) -> f64 {
    if sigma == 0.0 {
        delta
    } else {
        -(-sigma * delta).exp_m1() / sigma
    }
}

/// Clamps an albedo argument into [0, 1] (NaN → 0).
pub(crate) fn clamp_albedo(a: f64) -> f64 {
    if a.is_nan() { 0.0 } else { a.clamp(0.0, 1.0) }
}

#[cfg(test)]
pub(crate) mod checks;
