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
mod transport_decay;
mod valid_range;

pub use better_dipole::BetterDipole;
pub use burley::{Burley, BurleyFit};
pub use dipole::Dipole;
pub use monte_carlo::{COLLISION_CAP, MIN_PHOTONS, McProfile, MonteCarloModel, WHITE_RUN_SEED};
pub use pbd::PhotonBeamDiffusion;
pub use pbd_fast::{FastPbdProfile, FastPhotonBeamDiffusion};
pub use single_scattering::SingleScattering;
pub use total::{Total, TotalModel};
pub use valid_range::{
    HEADER_ETA, HEADER_G, PBD_MAX_WHITE_RHO_EFF, Range, RangeError, eta_range, g_range, show_number,
};

use crate::quad::{illinois, solve_increasing};

/// Which model, with its parameters: everything needed to rebuild it exactly.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModelSpec {
    /// The model family.
    #[serde(with = "kind_serde")]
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
    /// Monte Carlo: log₂ of the short walks ([`crate::monte_carlo::SHORT_CAP`]) per photon of
    /// the white run: 0 (none), 2, 4 or 6 ([`MC_SHORT_LOG2`]). They take the noise out of the
    /// rows whose energy comes from short walks (all but α' → 1 at forward scattering).
    #[serde(default)]
    pub mc_short_log2: u8,
}

/// The legal values of [`ModelSpec::mc_short_log2`]: the header's variant byte keeps them in
/// its top two bits (value / 2), beside log₂ of the white run's photons.
pub const MC_SHORT_LOG2: [u8; 4] = [0, 2, 4, 6];

/// 2²⁰ photons in the white run behind every albedo of a Monte Carlo table (≈ 27 s on 2 cores).
pub const DEFAULT_MC_PHOTONS_LOG2: u8 = 20;

fn default_mc_photons_log2() -> u8 {
    DEFAULT_MC_PHOTONS_LOG2
}

/// The model families: the runtime's own enum (the header's model byte), so the format and the
/// generator name each model once. Adding a model is one variant there and one file here.
pub use bssrdf_runtime::ModelKind;

/// `serde` for [`ModelKind`] (the runtime has no serde): the archive encoding the derive on the
/// generator's former enum produced (variant index and name), so tally and master files keep
/// their bytes.
mod kind_serde {
    use super::ModelKind;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// The wire form: variants in [`ModelKind::ALL`] order with their archived names.
    #[derive(Serialize, Deserialize)]
    #[serde(rename = "ModelKind")]
    enum Wire {
        Dipole,
        BetterDipole,
        Pbd,
        Burley,
        MonteCarlo,
    }

    pub(super) fn serialize<S: Serializer>(k: &ModelKind, s: S) -> Result<S::Ok, S::Error> {
        match k {
            ModelKind::Dipole => Wire::Dipole,
            ModelKind::BetterDipole => Wire::BetterDipole,
            ModelKind::PhotonBeam => Wire::Pbd,
            ModelKind::Burley => Wire::Burley,
            ModelKind::MonteCarlo => Wire::MonteCarlo,
        }
        .serialize(s)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<ModelKind, D::Error> {
        Ok(match Wire::deserialize(d)? {
            Wire::Dipole => ModelKind::Dipole,
            Wire::BetterDipole => ModelKind::BetterDipole,
            Wire::Pbd => ModelKind::PhotonBeam,
            Wire::Burley => ModelKind::Burley,
            Wire::MonteCarlo => ModelKind::MonteCarlo,
        })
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
            mc_short_log2: 0,
        }
    }

    /// The Monte Carlo run this spec describes: 2^`mc_photons_log2` white photons and
    /// 2^`mc_short_log2` short walks per white photon (none for 0).
    pub fn mc_plan(&self) -> crate::monte_carlo::RunPlan {
        self.mc_plan_with(1u64 << self.mc_photons_log2.min(40))
    }

    /// [`mc_plan`](Self::mc_plan) with `photons` in the white run instead (`exact --photons`).
    pub fn mc_plan_with(&self, photons: u64) -> crate::monte_carlo::RunPlan {
        crate::monte_carlo::RunPlan {
            photons,
            short: if self.mc_short_log2 == 0 {
                0
            } else {
                photons << self.mc_short_log2.min(6)
            },
        }
    }

    /// The header's variant byte for this spec: the Burley fit ([`BurleyFit::variant_byte`])
    /// or, for Monte Carlo, log₂ of the photon count in the low six bits and
    /// [`mc_short_log2`](Self::mc_short_log2) / 2 in the top two; 0 for the others.
    pub fn header_variant(&self) -> u8 {
        match self.kind {
            ModelKind::Burley => self.burley_fit.variant_byte(),
            ModelKind::MonteCarlo => {
                (self.mc_photons_log2 & 0x3f) | (((self.mc_short_log2 / 2) & 3) << 6)
            }
            ModelKind::Dipole | ModelKind::BetterDipole | ModelKind::PhotonBeam => 0,
        }
    }

    /// The exact model a table header describes (η and g as stored, in f32; the variant byte
    /// read back as [`header_variant`](Self::header_variant) wrote it).
    pub fn from_header(h: &bssrdf_runtime::Header) -> ModelSpec {
        let defaults = ModelSpec::new(h.model);
        ModelSpec {
            eta: f64::from(h.eta),
            g: f64::from(h.g),
            burley_fit: BurleyFit::from_variant_byte(h.variant),
            mc_photons_log2: if h.model == ModelKind::MonteCarlo {
                h.variant & 0x3f
            } else {
                defaults.mc_photons_log2
            },
            mc_short_log2: if h.model == ModelKind::MonteCarlo {
                (h.variant >> 6) * 2
            } else {
                0
            },
            ..defaults
        }
    }

    /// The Monte Carlo model this spec describes (its white run simulated now, whatever the
    /// kind): what [`build`](Self::build) wraps for [`ModelKind::MonteCarlo`]. Callers that need
    /// the run's statistics besides the model keep this value (cloning shares the run).
    pub fn monte_carlo(&self) -> MonteCarloModel {
        MonteCarloModel::with_plan(self.eta, self.g, self.mc_plan(), WHITE_RUN_SEED, &|_| {})
    }

    /// The model the baker tabulates: [`build`](Self::build), except that photon beam
    /// diffusion is evaluated on fixed-order rules ([`FastPhotonBeamDiffusion`], within 1e-9
    /// of the adaptive model over the table domain) instead of nested adaptive quadrature.
    /// Its profiles are [`Total`].
    pub fn build_for_bake(&self) -> Box<dyn Model> {
        match self.kind {
            ModelKind::PhotonBeam => Box::new(TotalModel(Box::new(FastPhotonBeamDiffusion::new(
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
            ModelKind::PhotonBeam => Box::new(PhotonBeamDiffusion::new(self.eta, self.g)),
            ModelKind::Burley => Box::new(Burley::new(self.burley_fit)),
            ModelKind::MonteCarlo => Box::new(self.monte_carlo()),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The archived form of a spec's kind is what the generator's own enum's derive wrote
    /// (bincode: the variant index in `ModelKind::ALL` order), and it reads back; the header
    /// variant byte round-trips through `from_header`.
    #[test]
    fn kind_archives_as_before_and_headers_round_trip() {
        let cfg = bincode::config::standard();
        for (i, kind) in ModelKind::ALL.into_iter().enumerate() {
            let spec = ModelSpec::new(kind);
            let bytes = bincode::serde::encode_to_vec(spec, cfg).unwrap();
            assert_eq!(usize::from(bytes[0]), i, "{kind:?}");
            let (back, _): (ModelSpec, usize) =
                bincode::serde::decode_from_slice(&bytes, cfg).unwrap();
            assert_eq!(back, spec);
        }
        for fit in BurleyFit::ALL {
            assert_eq!(BurleyFit::from_variant_byte(fit.variant_byte()), fit);
        }
    }
}
