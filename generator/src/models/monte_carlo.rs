//! The Monte Carlo transport model behind the same [`Model`] trait as the diffusion models, so
//! it bakes into tables like any other (`bake --model mc`).
//!
//! Everything comes from one non-absorbing ("white") run plus exact single scattering:
//!
//! - In units of the unreduced mean free path the walk does not depend on α'; only the weight
//!   a^k a path with k collisions keeps does (a = σs/σt). The white run records every exit's
//!   (k, radius), so ρ_eff(α') and the radial profile at *any* albedo are weighted sums over the
//!   same paths: smooth and monotone in α' (the noise is shared between albedos, so rows of a
//!   table do not jitter against each other, and the model is a deterministic function that
//!   the table can be measured against like any closed form).
//! - Paths with one collision are the exact single-scattering term
//!   ([`SingleScattering`], quadrature), not tallies: that term holds the 1/r peak at the
//!   origin that no histogram can resolve, and most of the energy at low albedo. The tallies
//!   supply k ≥ 2 only.
//! - The multiple-scattering part is tallied on [`BINS`] radial bins (uniform in ln(1 + r/r₀))
//!   and smoothed as a ratio to a smooth reference (`Reference`: the dipole's shape with
//!   transport's asymptotic decay constant): Whittaker–Henderson on ln(R_ms/R_ref), λ by the
//!   discrepancy principle (the smoothest ratio the tallies cannot reject), averaged over
//!   neighbouring albedos (`SmoothingCurve`). The ratio is nearly flat where ln R falls by
//!   decades, so the fit follows the profile without its noise. What is fitted are the exits
//!   shared linearly between the two nearest bin centres (`tent`), not hard bins: as σt scales
//!   the radii with α', an exit then moves between bins continuously, and the model is smooth
//!   in α' as well as in r — what a table's rows and radial nodes interpolate.
//!   Bins whose exits are a few long walks (past where the bins fall below 256 effective exits)
//!   do not weigh in: their means sit far below the truth. Past the last reliable bin the ratio
//!   eases to a constant, so the tail continues at transport's decay rate (Henyey–Greenstein's
//!   own, `transport_decay`) and the reference's closed-form tail integral carries it to
//!   r = ∞; inside the first bin centre it continues linearly in r. The raw
//!   tallies' noise is ~1/√(exits per bin); [`MonteCarloModel::bin_noise`] reports it.
//! - Walks are capped at [`COLLISION_CAP`] collisions; the capped ones are put back
//!   analytically (`CapTail`: the first-return law P(K > k) ∝ k^{−1/2} for how many, a
//!   lateral Gaussian of variance ∝ K for where), so a non-absorbing row keeps its energy
//!   (ρ_eff(1) = 1 within the run's noise; without it the cap took 0.7 % at η = 1.33).
//!
//! Values are per unit power *entering* the medium, the convention of every model here (the
//! entry Fresnel factor 1 − F(1) of a normally incident beam is the renderer's to apply).
//! The profile integrates to ρ_eff over [0, ∞).
//!
//! The run is seeded and deterministic, and it is a value: there is no process-wide cache.
//! A caller that needs the same run twice (a bake, its accuracy check and its noise summary)
//! builds the model once and passes it, or clones it (the run is shared, not copied).

use std::sync::{Arc, OnceLock};

use bssrdf_runtime::axis::AlbedoAxis;
use rayon::prelude::*;

use super::kernels::Source;
use super::single_scattering::SingleScattering;
use super::transport_decay;
use super::{Model, Profile};
use crate::coefficients::unreduced;
use crate::fresnel::fdr_polynomial;
use crate::monte_carlo::{Bins, RunPlan, WhiteRun, planned_run};
use crate::quad::{integrate, solve_increasing};
use std::f64::consts::PI;

/// Collision cap of the white run (work per photon grows like √cap).
pub const COLLISION_CAP: u32 = 1 << 17;
/// Radial bins of the multiple-scattering tallies.
pub(crate) const BINS: usize = 128;
/// Bins are uniform in ln(1 + r/R0) …
const R0: f64 = 0.02;
/// … up to R_TOP (optical radius).
const R_TOP: f64 = 5000.0;
/// Seed of the white run behind every Monte Carlo table (recorded in shard tallies).
pub const WHITE_RUN_SEED: u64 = 0xC011;
/// The smallest white run a model is built from (fewer photons are raised to this).
pub const MIN_PHOTONS: u64 = 1 << 12;

/// The Monte Carlo model at one (η, g): a white run of `photons`. Cloning shares the run.
#[derive(Clone, Debug)]
pub struct MonteCarloModel {
    eta: f64,
    g: f64,
    run: Arc<WhiteRun>,
    /// (k, exits) for k ≥ 2 of the white walks.
    counts: Vec<(u32, u64)>,
    /// (k, exits) for k ≥ 2 of the short walks.
    short_counts: Vec<(u32, u64)>,
    /// The smoothing strength over α' (built on first use, shared by clones).
    smoothing: Arc<OnceLock<SmoothingCurve>>,
}

impl MonteCarloModel {
    /// The model from a white run of `photons` (at least [`MIN_PHOTONS`]).
    pub fn new(eta: f64, g: f64, photons: u64) -> MonteCarloModel {
        Self::with_progress(eta, g, photons, &|_| {})
    }

    /// [`MonteCarloModel::new`], reporting simulated photons to `progress`.
    pub fn with_progress(
        eta: f64,
        g: f64,
        photons: u64,
        progress: &(dyn Fn(u64) + Sync),
    ) -> MonteCarloModel {
        Self::with_seed(eta, g, photons, WHITE_RUN_SEED, progress)
    }

    /// [`MonteCarloModel::with_progress`] from a white run seeded with `seed` instead of
    /// [`WHITE_RUN_SEED`] (`exact --model mc --seed`: an independent estimate of the same
    /// model). Tables are always baked from [`WHITE_RUN_SEED`].
    pub fn with_seed(
        eta: f64,
        g: f64,
        photons: u64,
        seed: u64,
        progress: &(dyn Fn(u64) + Sync),
    ) -> MonteCarloModel {
        Self::with_plan(eta, g, RunPlan::white(photons), seed, progress)
    }

    /// [`MonteCarloModel::with_seed`] for a run that adds short walks to the white run
    /// ([`RunPlan::short`], [`crate::monte_carlo::SHORT_CAP`]): exits after fewer than
    /// SHORT_CAP collisions are then averaged over every photon of both, the rest over the
    /// white run's (a stratified estimate, unbiased like the white run alone).
    pub fn with_plan(
        eta: f64,
        g: f64,
        plan: RunPlan,
        seed: u64,
        progress: &(dyn Fn(u64) + Sync),
    ) -> MonteCarloModel {
        let plan = RunPlan {
            photons: plan.photons.max(MIN_PHOTONS),
            ..plan
        };
        Self::from_run(planned_run(eta, g, plan, seed, COLLISION_CAP, progress))
    }

    /// The model from a white run simulated elsewhere (the chunks of `bake --shard` tallies,
    /// assembled by [`WhiteRun::from_chunks`]): the model of [`MonteCarloModel::new`] when the
    /// run is the one it would simulate (same η, g, photons, [`WHITE_RUN_SEED`] and
    /// [`COLLISION_CAP`]).
    pub fn from_run(run: WhiteRun) -> MonteCarloModel {
        let counts = run.counts().into_iter().filter(|c| c.0 >= 2).collect();
        let short_counts = run
            .short_counts()
            .into_iter()
            .filter(|c| c.0 >= 2)
            .collect();
        MonteCarloModel {
            eta: run.eta,
            g: run.g,
            run: Arc::new(run),
            counts,
            short_counts,
            smoothing: Arc::new(OnceLock::new()),
        }
    }

    /// How the run's exits at α' are combined ([`Strata`]): the short walks' weight `c` is
    /// the one that minimises the variance of the row's k ≥ 2 energy.
    fn strata(&self, albedo: f64) -> Strata {
        let run = &self.run;
        let plain = Strata {
            boundary: if run.short_photons == 0 {
                0
            } else {
                run.short_cap
            },
            n_white: run.photons as f64,
            n_short: run.short_photons as f64,
            c: 0.0,
        };
        plain.mixed_for(&self.row_moments(albedo, &plain))
    }

    /// The moments of the k ≥ 2 energy at α' per part of the run.
    fn row_moments(&self, albedo: f64, strata: &Strata) -> Moments {
        let (a, _) = self.coefficients(albedo.clamp(0.0, 1.0));
        let mut m = Moments::default();
        for &(k, n) in &self.counts {
            let w = a.powi(k as i32);
            if w == 0.0 {
                break;
            }
            m.add(strata.part(k), n as f64 * w, n as f64 * w * w);
        }
        for &(k, n) in &self.short_counts {
            let w = a.powi(k as i32);
            if w == 0.0 {
                break;
            }
            m.add(Part::Short, n as f64 * w, n as f64 * w * w);
        }
        m
    }

    /// The white run behind the model.
    pub fn run(&self) -> &WhiteRun {
        &self.run
    }

    /// Single-scattering albedo a = σs/σt and σt for reduced albedo α'.
    fn coefficients(&self, albedo: f64) -> (f64, f64) {
        let (ss, st) = unreduced(albedo, self.g);
        (if st > 0.0 { ss / st } else { 0.0 }, st)
    }

    /// The multiple-scattering (k ≥ 2) reflectance at α' and its standard error.
    pub fn multiple_scattering(&self, albedo: f64) -> (f64, f64) {
        let albedo = albedo.clamp(0.0, 1.0);
        let strata = self.strata(albedo);
        let (mean, var) = self.row_moments(albedo, &strata).mean_var(&strata);
        let n = self.run.photons as f64;
        // The capped walks: their share T is a binomial estimate, its variance T(1 − T)/n
        // scaled by the row's weight per unit share.
        let cap = self.cap_tail(albedo);
        let cap_total = cap.total();
        let t = cap.share;
        let cap_var = if t > 0.0 {
            (cap_total / t).powi(2) * t * (1.0 - t) / n
        } else {
            0.0
        };
        (mean + cap_total, (var + cap_var).sqrt())
    }

    /// The capped walks' analytic tail at α'.
    fn cap_tail(&self, albedo: f64) -> CapTail {
        let (a, sigma_t) = self.coefficients(albedo);
        CapTail::new(
            self.run.truncated as f64 / self.run.photons as f64,
            a,
            sigma_t,
            self.g,
        )
    }

    /// The standard error of ρ_eff(α') (single scattering is exact; this is the tallies').
    pub fn rho_eff_stderr(&self, albedo: f64) -> f64 {
        self.multiple_scattering(albedo).1
    }

    /// Relative standard errors of the multiple-scattering bins at α', with the bins'
    /// share of the row's energy: (share, relative error) per bin.
    pub fn bin_noise(&self, albedo: f64) -> Vec<(f64, f64)> {
        let t = self.tally(albedo.clamp(0.0, 1.0));
        let rho = self.rho_eff(albedo).max(f64::MIN_POSITIVE);
        (0..t.bins())
            .map(|i| {
                let (mean, var) = t.mean_var(i);
                let se = var.sqrt();
                (mean / rho, if mean > 0.0 { se / mean } else { 0.0 })
            })
            .collect()
    }

    /// The standard error of the radial profile R(r) at α' from the raw tallies: the k ≥ 2
    /// tally of the bin holding `r` (its [`bin_noise`](Self::bin_noise)), as an area density
    /// (the bin mass's standard error over the bin's area; single scattering is exact and adds
    /// none). It is the raw bin's noise: the smoothed profile the model answers is usually
    /// closer to the truth than this. `None` for `r` outside the bins (NaN, negative, or past
    /// the last edge, 5000 optical radii).
    pub fn profile_stderr(&self, albedo: f64, r: f64) -> Option<f64> {
        let edges = Bins::log_linear(BINS, R0, R_TOP).edges;
        let k = edges.partition_point(|&e| e <= r);
        if !(k >= 1 && k < edges.len()) {
            return None;
        }
        let (share, rel) = self.bin_noise(albedo)[k - 1];
        let mass_stderr = rel * share * self.rho_eff(albedo).max(f64::MIN_POSITIVE);
        let area = PI * (edges[k] * edges[k] - edges[k - 1] * edges[k - 1]);
        Some(mass_stderr / area)
    }

    /// The run's own noise in the radial profile at α': the largest relative standard error
    /// of a radial bin's energy (exact single scattering plus the raw k ≥ 2 tallies; only the
    /// tallies are noisy) among the bins whose area density is at least `floor` × the row's
    /// densest bin. The smoothed model is usually closer to the truth than the raw bins.
    pub fn profile_noise(&self, albedo: f64, floor: f64) -> f64 {
        self.profile_noises(albedo, [floor])[0]
    }

    /// [`profile_noise`](Self::profile_noise) at several floors from one pass over the run
    /// (the tally and the single-scattering bin integrals are shared; the same values).
    pub fn profile_noises<const N: usize>(&self, albedo: f64, floors: [f64; N]) -> [f64; N] {
        let albedo = albedo.clamp(0.0, 1.0);
        let t = self.tally(albedo);
        let ss = SingleScattering::new(albedo, self.eta, self.g);
        let e = &t.edges;
        let area = |i: usize| PI * (e[i + 1] * e[i + 1] - e[i] * e[i]);
        let ss_total = albedo * ss.total_per_albedo();
        let bins: Vec<(f64, f64)> = (0..t.bins())
            .map(|i| {
                let (mean, var) = t.mean_var(i);
                let se = var.sqrt();
                let single = albedo
                    * integrate(
                        |r| 2.0 * PI * ss.r_ss(r),
                        e[i],
                        e[i + 1],
                        1e-8,
                        1e-14 * ss_total,
                    );
                (mean + single, se)
            })
            .collect();
        let peak = (0..bins.len())
            .map(|i| bins[i].0 / area(i))
            .fold(0.0, f64::max);
        floors.map(|floor| {
            (0..bins.len())
                .filter(|&i| bins[i].0 > 0.0 && bins[i].0 / area(i) >= floor * peak)
                .map(|i| bins[i].1 / bins[i].0)
                .fold(0.0, f64::max)
        })
    }

    /// The k ≥ 2 exits at α' binned on the row's radial bins (weights per entering photon).
    fn tally(&self, albedo: f64) -> RowTally {
        let (a, sigma_t) = self.coefficients(albedo);
        let strata = self.strata(albedo);
        let edges = Bins::log_linear(BINS, R0, R_TOP).edges;
        let mut bins = vec![Moments::default(); BINS];
        let mut spread = vec![Moments::default(); BINS];
        let mut beyond = Moments::default();
        let white = self.run.exits.iter().map(|&(k, r)| (k, r, strata.part(k)));
        let short = self
            .run
            .short_exits
            .iter()
            .map(|&(k, r)| (k, r, Part::Short));
        let mut last_k = 0;
        let mut w = 0.0;
        for (k, r, low) in white.chain(short) {
            if k < 2 {
                continue;
            }
            if k != last_k {
                w = a.powi(k as i32);
                last_k = k;
            }
            if w == 0.0 {
                // Sorted by k: the rest of this list weighs nothing either.
                continue;
            }
            // Mean free paths → σ't units at this albedo.
            let r = f64::from(r) / sigma_t;
            let x = bin_coordinate(r);
            let mut b = x as usize;
            if b >= BINS {
                beyond.add(low, w, w * w);
                continue;
            }
            let (j, f) = tent_split(x);
            let (w0, w1) = (w * (1.0 - f), w * f);
            spread[j].add(low, w0, w0 * w0);
            if f > 0.0 {
                spread[j + 1].add(low, w1, w1 * w1);
            }
            // The closed form can be one off at an edge; the edges decide.
            if r < edges[b] && b > 0 {
                b -= 1;
            } else if b + 1 < edges.len() && r >= edges[b + 1] {
                b += 1;
                if b >= BINS {
                    beyond.add(low, w, w * w);
                    continue;
                }
            }
            bins[b].add(low, w, w * w);
        }
        RowTally {
            edges,
            bins,
            spread,
            beyond,
            strata,
        }
    }
}

/// The walks the collision cap stopped, put back analytically: their exits carry the energy
/// the cap would otherwise take from rows near α' = 1 (all of the 0.7 % a non-absorbing row
/// loses at η = 1.33).
///
/// - How many: a walk still in the medium after c collisions returns at collision K > k with
///   P(K > k) = T·√(c/k) (the first-return law of a diffusing walk, measured to hold within
///   ≤ 0.8 % for k = 2¹⁰ … 2¹⁶ by `examples/cap_tail.rs`), T the run's truncated share. With
///   v = √(c/K), uniform on (0, 1), a row's share is T ∫₀¹ a^{c/v²} dv.
/// - Where: after K ≫ 1 collisions the exit point is the sum of K lateral steps, a 2-D
///   Gaussian of variance σ²K per axis, σ² = 2/(3(1 − g)) mean free paths² (⟨l²⟩ = 2 of an
///   exponential step, directions correlated by g per collision; `caps_lateral_spread` checks
///   ⟨r²⟩ = 2σ²K on the run's long walks).
///
/// Exact in the limit the law holds, and smooth in r and α' (no tallies).
#[derive(Clone, Copy, Debug)]
struct CapTail {
    /// T: the share of walks stopped at the cap.
    share: f64,
    /// x = c ln(1/a): the weight a^{c/v²} is e^{−x/v²}.
    x: f64,
    /// q = σt²/(2σ²c) in σ't units: the Gaussian of a walk of K = c/v² is e^{−q r² v²}.
    q: f64,
}

impl CapTail {
    fn new(share: f64, a: f64, sigma_t: f64, g: f64) -> CapTail {
        let c = f64::from(COLLISION_CAP);
        let lateral = 2.0 / (3.0 * (1.0 - g));
        CapTail {
            share,
            x: if a > 0.0 { -c * a.ln() } else { f64::INFINITY },
            q: sigma_t * sigma_t / (2.0 * lateral * c),
        }
    }

    /// Whether the row gets anything from the capped walks (e^{−x} underflows otherwise).
    fn active(&self) -> bool {
        self.share > 0.0 && self.x < 700.0
    }

    /// T ∫₀¹ e^{−x/v²} f(v) dv.
    fn over_walks(&self, f: impl Fn(f64) -> f64) -> f64 {
        if !self.active() {
            return 0.0;
        }
        let x = self.x;
        self.share
            * integrate(
                |v| {
                    if v > 0.0 {
                        (-x / (v * v)).exp() * f(v)
                    } else {
                        0.0
                    }
                },
                0.0,
                1.0,
                1e-11,
                0.0,
            )
    }

    /// Energy of the capped walks per entering photon.
    fn total(&self) -> f64 {
        self.over_walks(|_| 1.0)
    }

    /// Their energy inside radius r.
    fn head(&self, r: f64) -> f64 {
        let q = self.q * r * r;
        self.over_walks(|v| -(-q * v * v).exp_m1())
    }

    /// Their energy beyond radius r.
    fn tail(&self, r: f64) -> f64 {
        let q = self.q * r * r;
        self.over_walks(|v| (-q * v * v).exp())
    }

    /// Their area density at r.
    fn density(&self, r: f64) -> f64 {
        let (q, q2) = (self.q, self.q * r * r);
        self.over_walks(|v| q * v * v / PI * (-q2 * v * v).exp())
    }
}

/// The smooth reference the tallies are smoothed against: the classical dipole's flux shape at
/// the same η, with the transport's asymptotic decay constant ν₀ in place of diffusion's σ_tr
/// (closed form). Dividing by it takes out the decades that ln R falls over a row, so what is
/// smoothed, ln(R_ms/R_ref), is nearly flat: a strong smoother then follows it without
/// following the noise, and past the last reliable bin the ratio is held constant, which
/// continues the tail at the rate transport decays (diffusion's σ_tr decays too fast at low
/// albedo: √3 against 1 at α' → 0).
#[derive(Clone, Copy, Debug)]
struct Reference {
    real: Source,
    virt: Source,
}

impl Reference {
    fn new(albedo: f64, eta: f64, g: f64) -> Reference {
        let fdr = fdr_polynomial(eta);
        let gap = 4.0 * (1.0 + fdr) / (1.0 - fdr) / 3.0;
        // Per reduced mean free path (σ't = 1): at g = 0 Case's relation in α' itself; else
        // HG's κ per unreduced mfp times σt (the similarity relation's ν₀(α') decays too
        // slowly at g = 0.8 and low α', and the ratio's falling tail was extrapolated).
        // (σt = (1 − α') + α'/(1 − g) > 0 for every α' ∈ [0, 1].)
        let sigma = if g == 0.0 {
            transport_decay::isotropic(albedo)
        } else {
            let (ss, st) = unreduced(albedo, g);
            transport_decay::henyey_greenstein(ss / st, g) * st
        };
        Reference {
            real: Source { z: 1.0, sigma },
            virt: Source {
                z: 1.0 + gap,
                sigma,
            },
        }
    }

    /// ln of the reference area density at r (no underflow far out: the exponentials are
    /// kept in the log).
    fn ln_density(&self, r: f64) -> f64 {
        let ln_flux = |s: &Source| {
            let d = (r * r + s.z * s.z).sqrt();
            (s.z * (1.0 + s.sigma * d) / (4.0 * PI * d * d * d)).ln() - s.sigma * d
        };
        let (a, b) = (ln_flux(&self.real), ln_flux(&self.virt));
        let (hi, lo) = if a >= b { (a, b) } else { (b, a) };
        hi + (lo - hi).exp().ln_1p()
    }

    /// ln of the reference's mass under spread bin i's kernel, ∫ tent(i, x(r)) R_ref dA
    /// (what that bin's tally would hold if the ratio were 1).
    fn ln_tent_mass(&self, i: usize) -> f64 {
        let r_at = |x: f64| R0 * ((R_TOP / R0).ln_1p() * x / BINS as f64).exp_m1();
        let c = i as f64 + 0.5;
        let lo = if i == 0 { 0.0 } else { c - 1.0 };
        let hi = if i + 1 == BINS { BINS as f64 } else { c + 1.0 };
        let at = self.ln_density(r_at(c));
        let part = |a: f64, b: f64| {
            integrate(
                |r| 2.0 * PI * r * tent(i, bin_coordinate(r)) * (self.ln_density(r) - at).exp(),
                r_at(a),
                r_at(b),
                1e-12,
                0.0,
            )
        };
        // Split at the centre, where the kernel has its kink.
        at + (part(lo, c) + part(c, hi)).ln()
    }
}

/// A bin weighs fully in the fit from this many effective exits (Σw)²/Σw², …
const FIT_FULL_EXITS: f64 = 16.0;
/// … nothing below this, and in between the weight blends smoothly (so the model stays a
/// continuous function of α').
const FIT_RAW_EXITS: f64 = 2.0;
/// The tail ends where bins fall below this many effective exits (blending over a factor 4
/// either side): far out a bin's exits are a few long walks whose weights a^k span decades,
/// and its mean sits far below the truth (the short walks that dominate it are rarely drawn).
/// Near the origin the same counts are short walks of like weight, unbiased.
const TAIL_FULL_EXITS: f64 = 256.0;

/// Bins over which the smoothed ratio eases from the last reliable bin to a constant. The end
/// moves with α' (the weights a^k thin the far bins as α' falls), and at a fixed r the model
/// turns from the fit to the eased extrapolation as it passes: over 8 bins that turn was
/// narrower in α' than the table's rows (Δα' ≈ 0.04 at α' = 0.16) and the g = 0.8 tail missed
/// by 2.9e-2 between rows; over 16, 1.3e-2 (24: 1.26e-2).
const EASE: f64 = 16.0;

/// A smoothstep in ln exits from 0 at `raw` to 1 at `full`.
fn ramp(exits: f64, raw: f64, full: f64) -> f64 {
    if !(exits > raw) {
        return 0.0;
    }
    let t = ((exits / raw).ln() / (full / raw).ln()).min(1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Smoothing of one row's k ≥ 2 tallies: ln of each spread bin's mass over the reference's
/// under the same kernel ([`tent`], [`Reference::ln_tent_mass`]), one value per bin centre,
/// and the bin coordinates (on the centres' axis) of the first and last bins of the fit,
/// outside which the ratio eases to a constant.
///
/// - The tail's end: where the bins' effective exits cross [`TAIL_FULL_EXITS`], as the sum of
///   each bin's smoothstep, bins inside the row's bulk counting fully (so it moves
///   continuously and gently with α'); bins past it weigh nothing, easing out over [`EASE`]
///   bins.
/// - The fit: Whittaker–Henderson (third differences) with weights the effective exits
///   (the inverse variance of the log) times their ramp from [`FIT_RAW_EXITS`] to
///   [`FIT_FULL_EXITS`] and the tail's, bias-corrected by 1/(2 exits) (delta method). λ is
///   `ln_lambda`: the model's [`SmoothingCurve`] (each node's λ by Morozov's discrepancy
///   principle with τ = 1 + 2√(2/m), the smoothest ratio the tallies reject at < 2σ,
///   averaged over neighbouring albedos), or this row's own. One reweighting by the fit's
///   expected counts: weights from observed counts favour bins that fluctuated up. Bins that
///   weigh nothing are filled by the penalty.
fn smoothed_ln_ratio(t: &RowTally, reference: Reference, ln_lambda: &LnLambda) -> SmoothedRatio {
    let nb = t.bins();
    let Some(fit) = FitInput::new(t, &reference) else {
        return SmoothedRatio {
            ln_ratio: vec![0.0; nb],
            start: 0.0,
            end: 0.0,
            reference,
        };
    };
    let mut z = match ln_lambda {
        LnLambda::Discrepancy => fit.discrepancy_fit(),
        LnLambda::Given(l) => fit.fit_at(*l),
    };
    let tail = z[z.len() - 1];
    z.resize(nb, tail);
    SmoothedRatio {
        ln_ratio: z,
        start: fit.start,
        end: fit.end,
        reference,
    }
}

/// How a row's smoothing strength is chosen.
enum LnLambda {
    /// The row's own discrepancy principle.
    Discrepancy,
    /// A given ln λ (relative to the mean weight).
    Given(f64),
}

/// One row's smoothing problem ([`smoothed_ln_ratio`]): the ln ratios and weights of the
/// bins out to the last one that weighs, the χ² target, and the reliable range.
struct FitInput {
    y: Vec<f64>,
    w: Vec<f64>,
    target: f64,
    start: f64,
    end: f64,
}

impl FitInput {
    /// None when no bin weighs.
    fn new(t: &RowTally, reference: &Reference) -> Option<FitInput> {
        let nb = t.bins();
        let exits: Vec<f64> = (0..nb)
            .map(|i| {
                let (mean, var) = t.spread_mean_var(i);
                if mean > 0.0 && var > 0.0 {
                    mean * mean / var
                } else {
                    0.0
                }
            })
            .collect();
        // The end moves continuously and gently with α': each bin counts by its ramp (fully
        // from TAIL_FULL_EXITS · 4, not at all below TAIL_FULL_EXITS / 4, so the sum sits
        // where the exits cross TAIL_FULL_EXITS), except that bins inside the row's bulk
        // count fully whatever their exits (the few bins at the origin have small areas and
        // few exits). "Inside" is a smoothstep of the share of the row's k ≥ 2 energy inside
        // the bin, from 1/2 to 9/10. Counting "the last bin with TAIL_FULL_EXITS", the end
        // jumped by whole bins within a few 1e-3 of α' as bins crossed the threshold (5.8e-2
        // of tail error at α' = 0.16, g = 0.8); counting from the busiest bin, it jumped
        // when the busiest bin changed in a small run.
        let masses: Vec<f64> = (0..nb).map(|i| t.spread_mean_var(i).0.max(0.0)).collect();
        let all: f64 = masses.iter().sum();
        let mut inside = 0.0;
        let end = ((0..nb)
            .map(|i| {
                inside += masses[i];
                let past = if all > 0.0 {
                    let u = ((inside / all - 0.5) / 0.4).clamp(0.0, 1.0);
                    u * u * (3.0 - 2.0 * u)
                } else {
                    1.0
                };
                let c = ramp(exits[i], TAIL_FULL_EXITS / 4.0, TAIL_FULL_EXITS * 4.0);
                1.0 - past * (1.0 - c)
            })
            .sum::<f64>()
            - 1.0)
            .clamp(0.0, nb as f64 - 1.5 - EASE);
        // Bins past the end ease out of the fit (continuous in the end, hence in α').
        let share: Vec<f64> = (0..nb)
            .map(|i| {
                let past = ((i as f64 - end) / EASE).clamp(0.0, 1.0);
                let keep = 1.0 - past * past * (3.0 - 2.0 * past);
                keep * ramp(exits[i], FIT_RAW_EXITS, FIT_FULL_EXITS)
            })
            .collect();
        let last = share.iter().rposition(|&s| s > 0.0)?;
        // The first bin that weighs nearly fully, as a soft minimum (one bin wide): a hard
        // minimum turns with α' wherever another bin takes over, and that kink in where the
        // fit starts moved the whole row's scale (3e-3 in ln pdf within 5e-4 of α' in a 2¹⁵
        // run).
        let cost = |i: usize| i as f64 + 2.0 * nb as f64 * (1.0 - share[i]);
        let least = (0..=last).map(cost).fold(f64::INFINITY, f64::min);
        let start = (least
            - (0..=last)
                .map(|i| (least - cost(i)).exp())
                .sum::<f64>()
                .ln())
        .clamp(0.0, end);
        let y: Vec<f64> = (0..=last)
            .map(|i| {
                if share[i] > 0.0 {
                    t.spread_mean_var(i).0.ln() + 0.5 / exits[i] - reference.ln_tent_mass(i)
                } else {
                    0.0
                }
            })
            .collect();
        let w: Vec<f64> = (0..=last).map(|i| share[i] * exits[i]).collect();
        let m: f64 = share.iter().sum();
        Some(FitInput {
            y,
            w,
            target: m + 2.0 * (2.0 * m).sqrt(),
            start,
            end,
        })
    }

    /// The weights reweighted by a first fit's expected counts.
    fn reweighted(&self, z: &[f64]) -> Vec<f64> {
        self.w
            .iter()
            .zip(z.iter().zip(&self.y))
            .map(|(&w, (z, y))| {
                if w > 0.0 {
                    w * (z - y).exp().clamp(0.25, 4.0)
                } else {
                    w
                }
            })
            .collect()
    }

    /// The second pass's discrepancy ln λ (None: too few points to smooth).
    fn discrepancy_ln_lambda(&self) -> Option<f64> {
        let z = crate::smoothing::smooth_to(&self.y, &self.w, self.target);
        crate::smoothing::discrepancy_ln_lambda(&self.y, &self.reweighted(&z), self.target)
    }

    /// Both passes by the row's own discrepancy principle.
    fn discrepancy_fit(&self) -> Vec<f64> {
        let z = crate::smoothing::smooth_to(&self.y, &self.w, self.target);
        crate::smoothing::smooth_to(&self.y, &self.reweighted(&z), self.target)
    }

    /// Both passes at a given ln λ.
    fn fit_at(&self, ln_lambda: f64) -> Vec<f64> {
        let z = crate::smoothing::smooth_with(&self.y, &self.w, ln_lambda);
        crate::smoothing::smooth_with(&self.y, &self.reweighted(&z), ln_lambda)
    }
}

/// One row's smoothed k ≥ 2 part, before its energy is fixed: the ln ratio per bin, the
/// reliable range on the centres' axis and the reference.
struct SmoothedRatio {
    ln_ratio: Vec<f64>,
    start: f64,
    end: f64,
    reference: Reference,
}

/// One albedo's k ≥ 2 exits on the radial bins: each bin's weight sums and squared-weight
/// sums per stratum, and the weight beyond the last edge.
struct RowTally {
    edges: Vec<f64>,
    bins: Vec<Moments>,
    /// The same exits shared between the two nearest bin centres ([`tent`]): what the
    /// smoothing fits. A hard bin edge made the model jump with α' (as σt scales the exits'
    /// radii, each crosses edges; one heavy exit moved the g = 0.8 tail at r ≈ 10 by 1.8 %
    /// within 2.5e-4 of α'); shared linearly, each exit moves between centres continuously.
    spread: Vec<Moments>,
    beyond: Moments,
    strata: Strata,
}

impl RowTally {
    fn bins(&self) -> usize {
        self.bins.len()
    }

    /// Bin i's energy per entering photon and the variance of that estimate, with the bin's
    /// own c* ([`Strata`]): where a bin is small against the row (all bins, nearly), the two
    /// strata hardly anticorrelate and the short walks weigh in fully, also at α' = 1. The
    /// row's energy ([`total`](Self::total)) keeps the row's c*; the smoothed shape is scaled
    /// to it.
    fn mean_var(&self, i: usize) -> (f64, f64) {
        let b = &self.bins[i];
        b.mean_var(&self.strata.mixed_for(b))
    }

    /// [`mean_var`](Self::mean_var) of the spread bin i ([`tent`]).
    fn spread_mean_var(&self, i: usize) -> (f64, f64) {
        let b = &self.spread[i];
        b.mean_var(&self.strata.mixed_for(b))
    }

    /// The energy in the bins per entering photon.
    fn total(&self) -> f64 {
        let mut all = Moments::default();
        for b in &self.bins {
            all.wl.0 += b.wl.0;
            all.wh.0 += b.wh.0;
            all.sh.0 += b.sh.0;
        }
        all.mean_var(&self.strata).0
    }
}

/// Which part of the run an exit belongs to.
#[derive(Clone, Copy, Debug)]
enum Part {
    /// A white walk's exit after fewer than the short walks' cap of collisions.
    WhiteLow,
    /// A white walk's exit after more.
    WhiteHigh,
    /// A short walk's exit.
    Short,
}

/// How a run's exits are combined into one estimate per quantity X (a row's energy, a bin's).
/// Split X = X_low + X_high at the short walks' cap (`boundary` collisions; 0 without short
/// walks). The white run estimates both; the short walks (`n_short` photons) estimate X_low
/// again, independently. The estimate is m̂_white(X) + c·(m̂_short(X_low) − m̂_white(X_low)):
/// unbiased for any fixed c. c = n_s/(n_w + n_s) would pool the low stratum, but it drops the
/// white run's anticorrelation between the strata (a walk exits in one or the other), which
/// near α' = 1 is what keeps ρ_eff's noise small; the variance is least at
/// c* = n_s/(n_w + n_s) · (1 − m_low·m_high/V_low), which falls from pooling at low albedo
/// (m_high ≈ 0) to ≈ 0 at α' = 1 for a row's energy. c is set from the run's own moments (a
/// bias of order 1/n, far below the noise), per row for its energy and per bin for the shape.
#[derive(Clone, Copy, Debug)]
struct Strata {
    boundary: u32,
    n_white: f64,
    n_short: f64,
    c: f64,
}

impl Strata {
    fn part(&self, k: u32) -> Part {
        if k < self.boundary {
            Part::WhiteLow
        } else {
            Part::WhiteHigh
        }
    }

    /// These strata with c* for the quantity of moments `m`.
    fn mixed_for(self, m: &Moments) -> Strata {
        if self.n_short == 0.0 {
            return self;
        }
        let n_low = self.n_white + self.n_short;
        let m_low = (m.wl.0 + m.sh.0) / n_low;
        let v_low = ((m.wl.1 + m.sh.1) / n_low - m_low * m_low).max(0.0);
        let m_high = m.wh.0 / self.n_white;
        let share = if v_low > 0.0 {
            (1.0 - m_low * m_high / v_low).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Strata {
            c: self.n_short / n_low * share,
            ..self
        }
    }
}

/// Σw and Σw² of one quantity's exits, per part of the run.
#[derive(Clone, Copy, Debug, Default)]
struct Moments {
    wl: (f64, f64),
    wh: (f64, f64),
    sh: (f64, f64),
}

impl Moments {
    fn add(&mut self, part: Part, w: f64, w2: f64) {
        let s = match part {
            Part::WhiteLow => &mut self.wl,
            Part::WhiteHigh => &mut self.wh,
            Part::Short => &mut self.sh,
        };
        s.0 += w;
        s.1 += w2;
    }

    /// The estimate per entering photon and its variance ([`Strata`]). Without short walks,
    /// the white run's plain mean and variance, to the bit.
    fn mean_var(&self, s: &Strata) -> (f64, f64) {
        let nw = s.n_white;
        let mean_w = (self.wl.0 + self.wh.0) / nw;
        if s.n_short == 0.0 {
            let var_w = ((self.wl.1 + self.wh.1) / nw - mean_w * mean_w).max(0.0) / nw;
            return (mean_w, var_w);
        }
        let ns = s.n_short;
        let n_low = nw + ns;
        let (m_lw, m_ls) = (self.wl.0 / nw, self.sh.0 / ns);
        let m_low = (self.wl.0 + self.sh.0) / n_low;
        let v_low = ((self.wl.1 + self.sh.1) / n_low - m_low * m_low).max(0.0);
        let m_high = self.wh.0 / nw;
        let v_high = (self.wh.1 / nw - m_high * m_high).max(0.0);
        let c = s.c;
        let mean = mean_w + c * (m_ls - m_lw);
        // From the per-photon moments (the low stratum's from both parts): the white run's
        // own sample variance is far noisier than the pooled one, and a difference of the two
        // could fall to 0.
        let cov = -m_low * m_high;
        let var = (v_low + v_high + 2.0 * cov) / nw + c * c * v_low * (1.0 / ns + 1.0 / nw)
            - 2.0 * c * (v_low + cov) / nw;
        (mean, var.max(0.0))
    }
}

impl MonteCarloModel {
    /// The row at α' (already clamped) as its concrete type.
    fn profile_at(&self, albedo: f64) -> McProfile {
        let ss = SingleScattering::new(albedo, self.eta, self.g);
        let t = self.tally(albedo);
        let ln_lambda = self.smoothing_curve().at(albedo);
        let ratio = smoothed_ln_ratio(&t, Reference::new(albedo, self.eta, self.g), &ln_lambda);
        let tallied = t.total();
        let beyond = t.beyond.mean_var(&t.strata).0;
        McProfile::new(
            albedo,
            ss,
            self.cap_tail(albedo),
            t.edges,
            ratio,
            tallied,
            beyond,
        )
    }
}

impl MonteCarloModel {
    /// The smoothing strength over α' ([`SmoothingCurve`]), computed on first use: each
    /// node's row by its own discrepancy principle, in parallel (the same bits for any
    /// thread count: nodes are independent and collected in order).
    fn smoothing_curve(&self) -> &SmoothingCurve {
        self.smoothing.get_or_init(|| {
            let raw: Vec<Option<f64>> = (0..SMOOTHING_NODES)
                .into_par_iter()
                .map(|j| {
                    let albedo = SmoothingCurve::node_albedo(j);
                    let t = self.tally(albedo);
                    let reference = Reference::new(albedo, self.eta, self.g);
                    FitInput::new(&t, &reference)?.discrepancy_ln_lambda()
                })
                .collect();
            SmoothingCurve::from_nodes(&raw)
        })
    }
}

/// Nodes of the smoothing-strength curve, uniform in [`SMOOTHING_AXIS`].
const SMOOTHING_NODES: usize = 64;
/// Their albedo axis: the Monte Carlo tables' own (rows crowd where the profile's shape
/// changes fastest).
const SMOOTHING_AXIS: AlbedoAxis = AlbedoAxis {
    d: 3e4,
    k: 2.0,
    b: 300.0,
};
/// Half-width (in nodes) of the triangular window that averages the nodes' ln λ.
const SMOOTHING_WINDOW: usize = 4;

/// ln λ of the multiple-scattering smoothing as a function of α': the discrepancy
/// principle's per-row choice, averaged over neighbouring albedos and interpolated.
///
/// Why not each row's own λ: the discrepancy principle answers one χ² level, and within a
/// few 1e-3 of α' its λ jumps by e¹ (ln λ = 5.0, 3.9, 4.6, 6.0 at α' = 0.125 … 0.146,
/// g = 0.8) as noise crosses it; the fit's last reliable bins moved by several per cent with
/// it, between rows a table cannot interpolate.
#[derive(Debug)]
struct SmoothingCurve {
    /// ln λ per node (empty: no node had enough points, each row then chooses its own).
    ln_lambda: Vec<f64>,
}

impl SmoothingCurve {
    fn node_albedo(j: usize) -> f64 {
        1.0 - SMOOTHING_AXIS.absorption_f64(j as f64 / (SMOOTHING_NODES - 1) as f64)
    }

    /// The window average of each node's ln λ over the nodes that have one; nodes without
    /// any in their window take the nearest node's average.
    fn from_nodes(raw: &[Option<f64>]) -> SmoothingCurve {
        let n = raw.len();
        let avg: Vec<Option<f64>> = (0..n)
            .map(|j| {
                let (lo, hi) = (
                    j.saturating_sub(SMOOTHING_WINDOW),
                    (j + SMOOTHING_WINDOW).min(n - 1),
                );
                let (mut sum, mut weight) = (0.0, 0.0);
                for (i, v) in raw.iter().enumerate().take(hi + 1).skip(lo) {
                    if let Some(v) = v {
                        let c = (SMOOTHING_WINDOW + 1 - i.abs_diff(j)) as f64;
                        sum += c * v;
                        weight += c;
                    }
                }
                (weight > 0.0).then(|| sum / weight)
            })
            .collect();
        let Some(first) = avg.iter().position(Option::is_some) else {
            return SmoothingCurve {
                ln_lambda: Vec::new(),
            };
        };
        let mut held = avg[first].unwrap_or(0.0);
        let ln_lambda = avg
            .iter()
            .map(|v| {
                if let Some(v) = v {
                    held = *v;
                }
                held
            })
            .collect();
        SmoothingCurve { ln_lambda }
    }

    /// ln λ at α', linear between nodes.
    fn at(&self, albedo: f64) -> LnLambda {
        let n = self.ln_lambda.len();
        if n == 0 {
            return LnLambda::Discrepancy;
        }
        let x = SMOOTHING_AXIS.coord_f64(1.0 - albedo) * (n - 1) as f64;
        let i = (x.floor().max(0.0) as usize).min(n - 2);
        let f = (x - i as f64).clamp(0.0, 1.0);
        LnLambda::Given(self.ln_lambda[i] + f * (self.ln_lambda[i + 1] - self.ln_lambda[i]))
    }
}

impl Model for MonteCarloModel {
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_> {
        let albedo = if albedo.is_nan() {
            0.0
        } else {
            albedo.clamp(0.0, 1.0)
        };
        Box::new(self.profile_at(albedo))
    }

    fn rho_eff(&self, albedo: f64) -> f64 {
        let albedo = if albedo.is_nan() {
            0.0
        } else {
            albedo.clamp(0.0, 1.0)
        };
        albedo * SingleScattering::new(albedo, self.eta, self.g).total_per_albedo()
            + self.multiple_scattering(albedo).0
    }
}

/// One albedo of the Monte Carlo model: exact single scattering plus the tallied rest.
#[derive(Debug)]
pub struct McProfile {
    albedo: f64,
    ss: SingleScattering,
    /// ρ_eff/α' (the single-scattering limit at α' = 0).
    rho_per_albedo: f64,
    edges: Vec<f64>,
    /// Cumulative single-scattering energy ∫₀^{r_k} 2πr SS at the edges (per α').
    ss_head: Vec<f64>,
    /// The smoothed ln(R_ms/R_ref) of each bin, placed at the bin centres of the bin
    /// coordinate and interpolated by Catmull–Rom (C¹).
    ln_ratio: Vec<f64>,
    /// Bin coordinates (on the centres' axis) of the first and last reliable bins.
    start: f64,
    end: f64,
    /// The reference profile the ratio is taken against.
    reference: Reference,
    /// The capped walks, added as they are (not smoothed, not rescaled).
    cap: CapTail,
    /// Their energy inside each edge.
    cap_head: Vec<f64>,
    /// Scale of that density so its integral is the tallied energy.
    ms_scale: f64,
    /// Cumulative multiple-scattering energy at the edges (per entering photon).
    ms_head: Vec<f64>,
    /// Total energy inside the last edge: α' ss_head[n] + ms_head[n].
    total: f64,
    /// The cdf at the edges (what `sample` searches).
    edge_cdf: Vec<f64>,
}

/// The bin coordinate x(r) = BINS·ln(1 + r/R0)/ln(1 + R_TOP/R0) (bin i is [i, i+1)).
fn bin_coordinate(r: f64) -> f64 {
    (r / R0).ln_1p() / (R_TOP / R0).ln_1p() * BINS as f64
}

/// The radius of the first bin centre (bin coordinate ½).
fn first_centre() -> f64 {
    R0 * ((R_TOP / R0).ln_1p() * 0.5 / BINS as f64).exp_m1()
}

/// The spread bins' kernel: bin i's share of an exit at bin coordinate x, a tent of one bin
/// either side of the bin centre i + ½, flat out to the axis ends (x < ½ all to bin 0,
/// x ≥ BINS − ½ all to the last), so the shares of every x < BINS sum to 1.
fn tent(i: usize, x: f64) -> f64 {
    let c = i as f64 + 0.5;
    if (i == 0 && x < c) || (i + 1 == BINS && x >= c && x < BINS as f64) {
        return 1.0;
    }
    (1.0 - (x - c).abs()).max(0.0)
}

/// The two bins an exit at bin coordinate x ∈ [0, BINS) is shared between: (j, f), f going
/// to bin j + 1 and 1 − f to bin j ([`tent`]; f = 0 at the axis ends).
fn tent_split(x: f64) -> (usize, f64) {
    let y = x - 0.5;
    if y < 0.0 {
        return (0, 0.0);
    }
    let j = y as usize;
    if j + 1 >= BINS {
        return (BINS - 1, 0.0);
    }
    (j, y - j as f64)
}

impl McProfile {
    fn new(
        albedo: f64,
        ss: SingleScattering,
        cap: CapTail,
        edges: Vec<f64>,
        ratio: SmoothedRatio,
        tallied: f64,
        ms_beyond: f64,
    ) -> McProfile {
        let n = edges.len();
        // Single scattering by bins until two bins in a row add < 1e-17 of it.
        let ss_total = ss.total_per_albedo();
        let mut ss_head = vec![0.0; n];
        let mut quiet = 0;
        for k in 0..n - 1 {
            let part = if quiet < 2 {
                integrate(
                    |r| 2.0 * PI * ss.r_ss(r),
                    edges[k],
                    edges[k + 1],
                    1e-10,
                    1e-18 * ss_total,
                )
            } else {
                0.0
            };
            quiet = if part < 1e-17 * ss_total && k > 8 {
                quiet + 1
            } else {
                0
            };
            ss_head[k + 1] = ss_head[k] + part;
        }
        let mut p = McProfile {
            albedo,
            ss,
            rho_per_albedo: 0.0,
            edges,
            ss_head,
            ln_ratio: ratio.ln_ratio,
            start: ratio.start,
            end: ratio.end,
            reference: ratio.reference,
            cap,
            cap_head: Vec::new(),
            ms_scale: 1.0,
            ms_head: vec![0.0; n],
            total: 0.0,
            edge_cdf: Vec::new(),
        };
        // The smoothed density by cells, until two cells in a row add < 1e-17 of the total.
        if tallied > 0.0 {
            let mut quiet = 0;
            for k in 0..n - 1 {
                let part = if quiet < 2 {
                    integrate(
                        |r| p.ms_density(r),
                        p.edges[k],
                        p.edges[k + 1],
                        1e-10,
                        1e-18 * p.ms_head[k].max(f64::MIN_POSITIVE),
                    )
                } else {
                    0.0
                };
                quiet = if part < 1e-17 * p.ms_head[k] && k > 8 {
                    quiet + 1
                } else {
                    0
                };
                p.ms_head[k + 1] = p.ms_head[k] + part;
            }
        }
        // Past the last edge the ratio is constant, so the reference's closed-form tail
        // integral carries the smoothed part to infinity; the whole smoothed part holds every
        // tallied exit, the few beyond the last edge included.
        let last = p.edges[n - 1];
        let tail = if tallied > 0.0 {
            p.ms_tail_unscaled(last)
        } else {
            0.0
        };
        if p.ms_head[n - 1] + tail > 0.0 {
            p.ms_scale = (tallied + ms_beyond) / (p.ms_head[n - 1] + tail);
            for h in &mut p.ms_head {
                *h *= p.ms_scale;
            }
        }
        p.cap_head = p.edges.iter().map(|&e| cap.head(e)).collect();
        for (h, c) in p.ms_head.iter_mut().zip(&p.cap_head) {
            *h += c;
        }
        let cap_total = cap.total();
        let ms_all = tallied + ms_beyond + cap_total;
        p.rho_per_albedo = if albedo > 0.0 {
            ss_total + ms_all / albedo
        } else {
            ss_total
        };
        // Everything inside the last edge plus the two analytic tails beyond it (the smoothed
        // part's and the capped walks').
        p.total = albedo * p.ss_head[n - 1]
            + (p.ms_head[n - 1] + p.ms_scale * tail + (cap_total - p.cap_head[n - 1]));
        p.edge_cdf = (0..n)
            .map(|k| {
                if albedo > 0.0 {
                    (albedo * p.ss_head[k] + p.ms_head[k]) / p.norm()
                } else {
                    p.ss_head[k] / p.norm()
                }
            })
            .collect();
        p
    }

    /// ∫_r^∞ of the unscaled smoothed density, for r past the last reliable bin (where the
    /// ratio is constant): the ratio times the reference's closed-form tail.
    fn ms_tail_unscaled(&self, r: f64) -> f64 {
        let c = self.ln_ratio_at(r);
        c.exp() * (self.reference.real.flux_tail(r) + self.reference.virt.flux_tail(r))
    }

    /// The energy beyond r ≥ the last edge, unnormalised.
    fn beyond(&self, r: f64) -> f64 {
        if self.albedo > 0.0 {
            self.ms_scale * self.ms_tail_unscaled(r) + self.cap.tail(r)
        } else {
            0.0
        }
    }

    /// The cell [e_k, e_{k+1}) holding r (None past the last edge).
    fn cell(&self, r: f64) -> Option<usize> {
        let k = self.edges.partition_point(|&e| e <= r);
        (k >= 1 && k < self.edges.len()).then(|| k - 1)
    }

    /// Unscaled multiple-scattering density 2πr R_ms(r): the reference times the exponential
    /// of the Catmull–Rom interpolant of the smoothed ln ratio through the bin centres
    /// (constant before the first centre and past the last).
    fn ms_density(&self, r: f64) -> f64 {
        2.0 * PI * r * (self.ln_ratio_at(r) + self.reference.ln_density(r)).exp()
    }

    /// The smoothed ln ratio at r: the Catmull–Rom interpolant through the bin centres
    /// between the first and the last reliable bin, and outside them eased to a constant over
    /// [`EASE`] bins with a quadratic that keeps it C¹ (a hard stop put a kink in the tail
    /// that no table follows; the penalty's own extrapolation is a quadratic that runs off).
    /// Inside the first bin centre it continues linearly in r with the slope there: a constant
    /// put a kink at r ≈ 1e-3 that the tables' radial nodes near the origin (linear in r)
    /// could not follow (5.7e-3 of profile error at every row α' > 0.4 at g = 0.8, where
    /// single scattering's 1/r peak is too weak to hide it).
    fn ln_ratio_at(&self, r: f64) -> f64 {
        let x = bin_coordinate(r) - 0.5;
        if x < 0.0 {
            let (c, slope) = self.in_bins(0.0);
            let rc = first_centre();
            let dx_dr = BINS as f64 / ((R_TOP / R0).ln_1p() * (R0 + rc));
            return c + slope * dx_dr * (r - rc);
        }
        self.in_bins(x).0
    }

    /// The smoothed ln ratio at bin coordinate x ≥ 0 (on the centres' axis) and its slope.
    fn in_bins(&self, x: f64) -> (f64, f64) {
        let (edge, outside) = if x > self.end {
            (self.end, x - self.end)
        } else if x < self.start {
            (self.start, x - self.start)
        } else {
            return self.catmull_rom(x);
        };
        let (c, slope) = self.catmull_rom(edge);
        let u = (outside.abs() / EASE).min(1.0);
        (
            c + slope * outside.signum() * EASE * (u - 0.5 * u * u),
            slope * (1.0 - u),
        )
    }

    /// The Catmull–Rom interpolant of the smoothed ln ratio at bin coordinate x, and its slope.
    fn catmull_rom(&self, x: f64) -> (f64, f64) {
        let nb = self.ln_ratio.len();
        let i = (x as usize).min(nb - 1);
        let t = (x - i as f64).min(1.0);
        let at = |j: isize| self.ln_ratio[j.clamp(0, nb as isize - 1) as usize];
        let i = i as isize;
        let (p0, p1, p2, p3) = (at(i - 1), at(i), at(i + 1), at(i + 2));
        let (b, c, d) = (
            p2 - p0,
            2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3,
            3.0 * p1 - p0 - 3.0 * p2 + p3,
        );
        (
            0.5 * (2.0 * p1 + b * t + c * t * t + d * t * t * t),
            0.5 * (b + 2.0 * c * t + 3.0 * d * t * t),
        )
    }

    /// Unnormalised energy inside r on cell k.
    fn head(&self, k: usize, r: f64) -> f64 {
        let ss = self.ss_head[k]
            + integrate(|x| 2.0 * PI * self.ss.r_ss(x), self.edges[k], r, 1e-12, 0.0);
        if self.albedo > 0.0 {
            let ms = self.ms_head[k]
                + self.ms_scale * integrate(|x| self.ms_density(x), self.edges[k], r, 1e-12, 0.0)
                + (self.cap.head(r) - self.cap_head[k]);
            self.albedo * ss + ms
        } else {
            ss
        }
    }

    /// Unnormalised density 2πr R at r.
    fn density(&self, r: f64) -> f64 {
        let ss = 2.0 * PI * self.ss.r_ss(r);
        if self.albedo > 0.0 {
            self.albedo * ss
                + self.ms_scale * self.ms_density(r)
                + 2.0 * PI * r * self.cap.density(r)
        } else {
            ss
        }
    }

    /// Normalisation of pdf/cdf (the single-scattering shape at α' = 0).
    fn norm(&self) -> f64 {
        if self.albedo > 0.0 {
            self.total
        } else {
            self.ss_head[self.edges.len() - 1]
        }
    }
}

impl Profile for McProfile {
    fn albedo(&self) -> f64 {
        self.albedo
    }
    fn profile(&self, r: f64) -> f64 {
        if r <= 0.0 {
            return f64::INFINITY;
        }
        self.albedo * self.rho_per_albedo * self.pdf(r) / (2.0 * PI * r)
    }
    fn rho_eff_per_albedo(&self) -> f64 {
        self.rho_per_albedo
    }
    fn pdf(&self, r: f64) -> f64 {
        if !(r >= 0.0) {
            return 0.0;
        }
        self.density(r) / self.norm()
    }
    fn cdf(&self, r: f64) -> f64 {
        if !(r > 0.0) {
            return 0.0;
        }
        match self.cell(r) {
            Some(k) => (self.head(k, r) / self.norm()).clamp(0.0, 1.0),
            None => (1.0 - self.beyond(r) / self.norm()).clamp(0.0, 1.0),
        }
    }
    fn ccdf(&self, r: f64) -> f64 {
        if !(r > 0.0) {
            return 1.0;
        }
        match self.cell(r) {
            Some(k) => (1.0 - self.head(k, r) / self.norm()).clamp(0.0, 1.0),
            None => (self.beyond(r) / self.norm()).clamp(0.0, 1.0),
        }
    }
    fn length_scale(&self) -> f64 {
        1.0
    }
    /// Safeguarded Newton on the cell of the edge sums that holds u.
    fn sample(&self, u: f64) -> f64 {
        if !(u > 0.0) {
            return 0.0;
        }
        let n = self.edges.len();
        if u >= 1.0 {
            return f64::INFINITY;
        }
        if u > self.edge_cdf[n - 1] {
            // In the analytic tail: bracket by doubling, then the same safeguarded Newton.
            let (a, mut b) = (self.edges[n - 1], 2.0 * self.edges[n - 1]);
            while self.ccdf(b) > 1.0 - u && b < 1e300 {
                b *= 2.0;
            }
            return solve_increasing(
                |r| self.cdf(r) - u,
                |r| self.pdf(r),
                a,
                b,
                0.5 * (a + b),
                1e-14,
                1e-300,
            );
        }
        let k = self.edge_cdf.partition_point(|&c| c < u).clamp(1, n - 1) - 1;
        let (c0, c1) = (self.edge_cdf[k], self.edge_cdf[k + 1]);
        let (a, b) = (self.edges[k], self.edges[k + 1]);
        let x0 = a + (b - a) * ((u - c0) / (c1 - c0).max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
        solve_increasing(
            |r| self.cdf(r) - u,
            |r| self.pdf(r),
            a,
            b,
            x0,
            1e-14,
            1e-300,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monte_carlo::{SHORT_CAP, white_run_capped};

    #[test]
    fn the_default_seed_is_the_tables_and_another_is_another_run() {
        let table = MonteCarloModel::new(1.33, 0.0, MIN_PHOTONS);
        let same = MonteCarloModel::with_seed(1.33, 0.0, MIN_PHOTONS, WHITE_RUN_SEED, &|_| {});
        let other = MonteCarloModel::with_seed(1.33, 0.0, MIN_PHOTONS, 7, &|_| {});
        assert_eq!(table.run().exits, same.run().exits);
        assert_ne!(table.run().exits, other.run().exits);
        // Fewer photons than the minimum are raised to it.
        assert_eq!(
            MonteCarloModel::new(1.33, 0.0, 10).run().photons,
            MIN_PHOTONS
        );
    }

    #[test]
    fn profile_stderr_is_the_raw_bins_noise_as_an_area_density() {
        let m = MonteCarloModel::new(1.33, 0.0, 1 << 14);
        let albedo = 0.9;
        let edges = Bins::log_linear(BINS, R0, R_TOP).edges;
        let noise = m.bin_noise(albedo);
        let rho = m.rho_eff(albedo);
        for k in [0, 10, 40, 80] {
            let r = 0.5 * (edges[k] + edges[k + 1]);
            let (share, rel) = noise[k];
            let area = PI * (edges[k + 1] * edges[k + 1] - edges[k] * edges[k]);
            let want = rel * share * rho / area;
            let got = m.profile_stderr(albedo, r).unwrap();
            assert!(
                (got - want).abs() <= 1e-12 * want.abs(),
                "bin {k}: {got} vs {want}"
            );
        }
        // Where the tallies have exits the noise is below the value it describes.
        let r = 1.0;
        let se = m.profile_stderr(albedo, r).unwrap();
        assert!(se > 0.0 && se < m.at(albedo).profile(r), "{se}");
        // Outside the bins there is no bin to ask.
        for r in [-1.0, f64::NAN, R_TOP, 1e9] {
            assert_eq!(m.profile_stderr(albedo, r), None, "{r}");
        }
        // Single scattering is exact: at α' = 0 nothing is noisy.
        assert_eq!(m.profile_stderr(0.0, 1.0), Some(0.0));
    }

    #[test]
    fn profile_pdf_cdf_sample_are_one_function() {
        let m = MonteCarloModel::new(1.33, 0.0, 1 << 14);
        for albedo in [0.0, 0.3, 0.9, 0.999, 1.0] {
            let p = m.at(albedo);
            // ∫ pdf = cdf (Simpson on log-spaced panels, across the last edge into the analytic
            // tail), sample inverts cdf.
            let mut r = 1e-4;
            let mut acc = p.cdf(r);
            while r < 2e4 {
                let r2 = r * 1.02;
                let mid = 0.5 * (r + r2);
                acc += (r2 - r) / 6.0 * (p.pdf(r) + 4.0 * p.pdf(mid) + p.pdf(r2));
                r = r2;
                assert!(
                    (acc - p.cdf(r)).abs() < 2e-4,
                    "α'={albedo} r={r}: {acc} vs {}",
                    p.cdf(r)
                );
            }
            for u in [1e-4, 0.1, 0.5, 0.9, 0.999, 0.999_99] {
                let s = p.sample(u);
                assert!((p.cdf(s) - u).abs() < 1e-10, "α'={albedo} u={u}");
            }
            // profile = ρ_eff pdf / 2πr, ρ_eff = the model's.
            let rho = m.rho_eff(albedo);
            assert!((p.rho_eff() - rho).abs() <= 1e-15 + 1e-12 * rho);
        }
    }

    #[test]
    fn stated_noise_falls_like_one_over_root_photons() {
        // Runs of 2¹⁴ and 2¹⁶ photons (the larger holds the smaller's one chunk), each error
        // estimated from its own run: 4× the photons halve the standard errors
        // (ratios within 20 % of 2), on ρ_eff and on the profile bins ≥ 1e-3 of the peak.
        let (a, b) = (
            MonteCarloModel::new(1.33, 0.0, 1 << 14),
            MonteCarloModel::new(1.33, 0.0, 1 << 16),
        );
        for albedo in [0.5, 0.9, 0.99] {
            let rho = a.rho_eff_stderr(albedo) / b.rho_eff_stderr(albedo);
            let bins = a.profile_noise(albedo, 1e-3) / b.profile_noise(albedo, 1e-3);
            assert!(
                (rho / 2.0 - 1.0).abs() < 0.2,
                "α'={albedo}: ρ_eff ratio {rho}"
            );
            // The worst bin is the sparsest one, itself noisy: a wider band.
            assert!(
                (bins / 2.0 - 1.0).abs() < 0.35,
                "α'={albedo}: bin ratio {bins}"
            );
            assert!(b.profile_noise(albedo, 1e-3) > 0.0);
        }
    }

    #[test]
    fn capped_walks_give_back_the_energy_of_a_white_row() {
        // Without absorption every walk returns, so ρ_eff(α' = 1) = 1 exactly. The cap takes
        // ≈ 0.7 % (≈ 6σ of this run); the analytic tail must put it back within 3σ.
        for (eta, g) in [(1.33, 0.0), (1.0, 0.6)] {
            let m = MonteCarloModel::new(eta, g, 1 << 16);
            let (rho, se) = (m.rho_eff(1.0), m.rho_eff_stderr(1.0));
            let cap = m.cap_tail(1.0).total();
            eprintln!("η={eta} g={g}: ρ_eff(1) = {rho:.5} ± {se:.1e}, cap part {cap:.2e}");
            assert!((rho - 1.0).abs() < 3.0 * se, "η={eta} g={g}: {rho} ± {se}");
            assert!(
                cap > 3.0 * se,
                "the test must be able to fail: cap {cap} vs σ {se}"
            );
            // The profile carries it: the cdf reaches 1 only at infinity, ∫pdf = ρ_eff.
            let p = m.at(1.0);
            assert!(p.ccdf(1e4) > 0.0 && p.ccdf(1e4) < 1e-2);
            assert!((p.rho_eff() - rho).abs() < 1e-12);
        }
    }

    #[test]
    fn capped_walks_spread_like_a_lateral_gaussian() {
        // The cap tail places a walk of K collisions at a 2-D Gaussian of variance σ²K per
        // axis, σ² = 2/(3(1 − g)): on the run's own long walks, ⟨r²⟩ = 2σ²K within 4 standard
        // errors of the ratio's mean (measured: 0.98–1.03 for K = 2⁸ … 2¹⁷ at g = 0).
        for (g, photons) in [(0.0, 1u64 << 16), (0.6, 1 << 15)] {
            let run = white_run_capped(1.33, g, photons, 5, COLLISION_CAP, &|_| {});
            let var = 2.0 / (3.0 * (1.0 - g));
            let ratios: Vec<f64> = run
                .exits
                .iter()
                .filter(|e| e.0 >= 1 << 12)
                .map(|&(k, r)| f64::from(r).powi(2) / (2.0 * var * f64::from(k)))
                .collect();
            let n = ratios.len() as f64;
            let mean = ratios.iter().sum::<f64>() / n;
            let sd = (ratios.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let se = sd / n.sqrt();
            eprintln!("g={g}: {n} long walks, ⟨r²⟩/(2σ²K) = {mean:.4} ± {se:.4}");
            assert!(n > 500.0);
            assert!((mean - 1.0).abs() < 4.0 * se, "g={g}: {mean} ± {se}");
        }
    }

    #[test]
    fn short_walks_cut_the_noise_and_keep_the_mean() {
        // g = 0.8: a white run of 2¹⁴ with 16 short walks per photon against an independent
        // white run of 2¹⁶ (seed 77). The means agree (|z| < 4 with both errors), the short
        // walks cut the stated error where short walks carry the row (measured ≈ √17 ≈ 4.1×
        // at α' ≤ 0.7), and at α' = 1, where c* ≈ 0, the error is the white run's.
        let (eta, g) = (1.33, 0.8);
        let white = MonteCarloModel::with_seed(eta, g, 1 << 14, WHITE_RUN_SEED, &|_| {});
        let plan = RunPlan {
            photons: 1 << 14,
            short: 1 << 18,
        };
        let both = MonteCarloModel::with_plan(eta, g, plan, WHITE_RUN_SEED, &|_| {});
        assert_eq!(
            both.run().exits,
            white.run().exits,
            "the white part is the same run"
        );
        assert!(both.run().short_exits.iter().all(|e| e.0 < SHORT_CAP));
        let reference = MonteCarloModel::with_seed(eta, g, 1 << 16, 77, &|_| {});
        for albedo in [0.05, 0.2, 0.5, 0.7, 0.9, 0.99, 1.0] {
            let (m, se) = both.multiple_scattering(albedo);
            let (mw, sew) = white.multiple_scattering(albedo);
            let (mr, ser) = reference.multiple_scattering(albedo);
            let z = (m - mr) / (se * se + ser * ser).sqrt();
            eprintln!(
                "α'={albedo}: {m:.6} ± {se:.1e} (white alone {mw:.6} ± {sew:.1e}), reference {mr:.6} ± {ser:.1e}, z = {z:+.2}"
            );
            assert!(z.abs() < 4.0, "α'={albedo}: z = {z}");
            if albedo <= 0.7 {
                assert!(se < 0.4 * sew, "α'={albedo}: {se} vs {sew}");
            }
            assert!(se <= 1.05 * sew, "α'={albedo}: {se} vs {sew}");
        }
        // Energy: a white row keeps it, the short walks' share included.
        let rho = both.rho_eff(1.0);
        let se = both.rho_eff_stderr(1.0);
        assert!((rho - 1.0).abs() < 4.0 * se, "{rho} ± {se}");
    }

    #[test]
    fn stratified_moments_without_short_walks_are_the_plain_estimate() {
        // The strata must not move a white-only table by a bit.
        let mut m = Moments::default();
        for (i, w) in [0.3, 0.01, 0.7, 0.2].into_iter().enumerate() {
            m.add(Part::WhiteHigh, w * (i + 1) as f64, w * w * (i + 1) as f64);
        }
        let s = Strata {
            boundary: 0,
            n_white: 1000.0,
            n_short: 0.0,
            c: 0.0,
        };
        let (mean, var) = m.mean_var(&s.mixed_for(&m));
        let want = m.wh.0 / 1000.0;
        assert_eq!(mean.to_bits(), want.to_bits());
        let want_var = (m.wh.1 / 1000.0 - want * want).max(0.0) / 1000.0;
        assert_eq!(var.to_bits(), want_var.to_bits());
    }

    #[test]
    fn rho_eff_is_monotone_and_deterministic() {
        let a = MonteCarloModel::new(1.33, 0.3, 1 << 13);
        let mut last = -1.0;
        for i in 0..=100 {
            let al = i as f64 / 100.0;
            let r = a.rho_eff(al);
            assert!(r >= last, "{al}");
            last = r;
        }
        let b = MonteCarloModel::new(1.33, 0.3, 1 << 13);
        assert_eq!(a.rho_eff(0.77).to_bits(), b.rho_eff(0.77).to_bits());
    }

    #[test]
    fn tent_shares_sum_to_one_and_split_names_them() {
        for step in 0..=4 * BINS * 7 {
            let x = step as f64 / 28.0 * 0.999_999;
            if x >= BINS as f64 {
                break;
            }
            let sum: f64 = (0..BINS).map(|i| tent(i, x)).sum();
            assert!((sum - 1.0).abs() < 1e-12, "x = {x}: {sum}");
            let (j, f) = tent_split(x);
            assert!((tent(j, x) - (1.0 - f)).abs() < 1e-12, "x = {x}");
            if f > 0.0 {
                assert!((tent(j + 1, x) - f).abs() < 1e-12, "x = {x}");
            }
            // Continuous in x: a small step moves every share by at most the step.
            let dx = 1e-7;
            for i in 0..BINS {
                assert!((tent(i, x + dx) - tent(i, x)).abs() <= 1.01 * dx || x + dx >= BINS as f64);
            }
        }
    }

    #[test]
    fn the_tent_masses_add_up_to_the_references_closed_form() {
        // The kernels sum to 1 on [0, R_TOP), so the masses sum to the reference's flux
        // inside R_TOP, which its closed-form tail integral gives independently.
        for (albedo, g) in [(0.3, 0.0), (0.9, 0.0), (0.16, 0.8), (0.99, 0.8)] {
            let reference = Reference::new(albedo, 1.33, g);
            let sum: f64 = (0..BINS).map(|i| reference.ln_tent_mass(i).exp()).sum();
            let flux = |s: &Source| s.flux_tail(0.0) - s.flux_tail(R_TOP);
            let want = flux(&reference.real) + flux(&reference.virt);
            assert!(
                (sum / want - 1.0).abs() < 1e-8,
                "α' = {albedo}, g = {g}: {sum} vs {want}"
            );
        }
    }

    #[test]
    fn the_smoothing_curve_averages_neighbours_and_fills_gaps() {
        let n = SMOOTHING_NODES;
        let raw: Vec<Option<f64>> = (0..n)
            .map(|j| match j {
                0..=2 => None,
                _ => Some(5.0 + if j % 2 == 0 { 1.0 } else { -1.0 }),
            })
            .collect();
        let c = SmoothingCurve::from_nodes(&raw);
        assert_eq!(c.ln_lambda.len(), n);
        // Alternating ±1 averages to within a small fraction of the mean away from the ends.
        for j in 2 * SMOOTHING_WINDOW..n - SMOOTHING_WINDOW {
            assert!(
                (c.ln_lambda[j] - 5.0).abs() < 0.25,
                "{j}: {}",
                c.ln_lambda[j]
            );
        }
        // Nodes without a value in their window take the nearest average.
        let none = SmoothingCurve::from_nodes(&[None, None, Some(2.0), Some(2.0), Some(2.0)]);
        assert!(none.ln_lambda.iter().all(|&v| v == 2.0));
        // Linear between nodes: at a node its value, between two nodes between them.
        for j in [3, 17, 40] {
            let a = SmoothingCurve::node_albedo(j);
            let LnLambda::Given(v) = c.at(a) else {
                panic!()
            };
            assert!((v - c.ln_lambda[j]).abs() < 1e-6, "{j}");
            let mid = 0.5 * (a + SmoothingCurve::node_albedo(j + 1));
            let LnLambda::Given(v) = c.at(mid) else {
                panic!()
            };
            let (lo, hi) = (
                c.ln_lambda[j].min(c.ln_lambda[j + 1]),
                c.ln_lambda[j].max(c.ln_lambda[j + 1]),
            );
            assert!(v >= lo - 1e-9 && v <= hi + 1e-9);
        }
        assert!(matches!(
            SmoothingCurve::from_nodes(&[None; 4]).at(0.5),
            LnLambda::Discrepancy
        ));
    }

    /// The model is a smooth function of α', which is what a table's rows interpolate:
    /// second differences of ln pdf over steps of 5e-4 in α' stay below 1e-3 (measured
    /// 3.4e-4). Hard bin edges (before the tent) jumped by 1.8e-2 in one step at 2²¹ photons,
    /// g = 0.8, r = 10.4; a hard minimum for where the fit starts, by 3.4e-3 here.
    #[test]
    fn the_tail_is_smooth_in_albedo() {
        let m = MonteCarloModel::new(1.33, 0.8, 1 << 15);
        let radii = [1.0, 4.0, 8.0, 10.0];
        let steps = 24;
        let rows: Vec<Vec<f64>> = (0..=steps)
            .map(|i| {
                let p = m.at(0.15 + 5e-4 * i as f64);
                radii.iter().map(|&r| p.pdf(r).ln()).collect()
            })
            .collect();
        for (c, r) in radii.iter().enumerate() {
            let worst = (1..steps)
                .map(|i| (rows[i + 1][c] - 2.0 * rows[i][c] + rows[i - 1][c]).abs())
                .fold(0.0, f64::max);
            println!("r = {r}: max |Δ² ln pdf| = {worst:.2e}");
            assert!(worst < 1e-3, "r = {r}: {worst}");
        }
    }

    /// rms relative bin error of the raw and of the smoothed tallies of `m` against the truth,
    /// estimated from the raw tallies of an independent `reference` run: the mean squared
    /// difference minus the reference's own variance (known per bin), over bins holding ≥ 1 %
    /// of the peak bin.
    fn bin_errors(m: &MonteCarloModel, reference: &MonteCarloModel, albedo: f64) -> (f64, f64) {
        let (t, tr) = (m.tally(albedo), reference.tally(albedo));
        let p = m.profile_at(albedo);
        // The smoothed tallies alone (the capped walks' analytic part taken out).
        let sm: Vec<f64> = (0..p.edges.len() - 1)
            .map(|i| p.ms_head[i + 1] - p.ms_head[i] - (p.cap_head[i + 1] - p.cap_head[i]))
            .collect();
        let peak = (0..tr.bins()).map(|i| tr.mean_var(i).0).fold(0.0, f64::max);
        let (mut raw, mut smooth, mut ref_var, mut bins) = (0.0, 0.0, 0.0, 0.0);
        for (i, &smoothed) in sm.iter().enumerate() {
            let (r, var) = tr.mean_var(i);
            if r >= 1e-2 * peak {
                raw += (t.mean_var(i).0 / r - 1.0).powi(2);
                smooth += (smoothed / r - 1.0).powi(2);
                ref_var += var / (r * r);
                bins += 1.0;
            }
        }
        // And the smoothed part keeps the tallied energy: its bins plus its analytic tail past
        // the last edge hold every tallied k ≥ 2 exit, those beyond the edge included.
        let sum: f64 =
            sm.iter().sum::<f64>() + p.ms_scale * p.ms_tail_unscaled(p.edges[p.edges.len() - 1]);
        let tallied: f64 = t.total() + t.beyond.mean_var(&t.strata).0;
        assert!((sum / tallied - 1.0).abs() < 1e-12, "{sum} vs {tallied}");
        let true_rms = |x: f64| ((x - ref_var) / bins).max(0.0).sqrt();
        (true_rms(raw), true_rms(smooth))
    }

    /// A model from a run with another seed.
    fn independent(photons: u64) -> MonteCarloModel {
        MonteCarloModel::from_run(white_run_capped(
            1.33,
            0.0,
            photons,
            77,
            COLLISION_CAP,
            &|_| {},
        ))
    }

    #[test]
    fn smoothing_brings_the_tallies_closer_to_a_larger_run() {
        // 2¹⁷ photons, smoothed and raw, against an independent run of 2¹⁹ (errors against
        // the truth, the reference's own variance taken out): smoothing must cut the rms bin
        // error of the k ≥ 2 part at every albedo. Measured: by 1.3–3.5× (2¹⁷), 1.4–∞× (2²⁰,
        // the ignored test below). A 2¹⁵ run is at parity (0.93–1.11× raw): its bins near the
        // origin hold a few exits each, and there the ratio to the reference still rises
        // (k ≥ 2 exits grow like ln(1/r) where the dipole is flat), so that budget is not
        // asserted.
        let reference = independent(1 << 19);
        let m = MonteCarloModel::new(1.33, 0.0, 1 << 17);
        for albedo in [0.5, 0.9, 0.97, 0.99, 0.999] {
            let (raw, smooth) = bin_errors(&m, &reference, albedo);
            eprintln!("2^17 α'={albedo}: rms bin error raw {raw:.4}, smoothed {smooth:.4}");
            assert!(
                smooth < 0.8 * raw,
                "2^17 α'={albedo}: smoothed {smooth} vs raw {raw}"
            );
        }
    }

    /// rms relative error of the total profile's bin energies (exact single scattering, the
    /// smoothed k ≥ 2 part and the capped walks) of `m` against an independent `reference` run
    /// (its raw tallies plus its own capped walks), over the bins whose area density is ≥ 1e-3
    /// of the peak bin's; the reference's own variance (known per bin) is subtracted.
    /// Also the reference's own rms relative noise over those bins (what "0" resolves to).
    fn total_profile_error(
        m: &MonteCarloModel,
        reference: &MonteCarloModel,
        albedo: f64,
    ) -> (f64, f64) {
        let tr = reference.tally(albedo);
        let (p, rc) = (m.profile_at(albedo), reference.profile_at(albedo));
        let e = &p.edges;
        let mass = |h: &[f64], i: usize| h[i + 1] - h[i];
        let area = |i: usize| PI * (e[i + 1] * e[i + 1] - e[i] * e[i]);
        let nb = e.len() - 1;
        let truth: Vec<f64> = (0..nb)
            .map(|i| albedo * mass(&p.ss_head, i) + tr.mean_var(i).0 + mass(&rc.cap_head, i))
            .collect();
        let peak = (0..nb).map(|i| truth[i] / area(i)).fold(0.0, f64::max);
        let (mut sq, mut var, mut bins) = (0.0, 0.0, 0.0);
        for i in (0..nb).filter(|&i| truth[i] / area(i) >= 1e-3 * peak) {
            let model = albedo * mass(&p.ss_head, i) + mass(&p.ms_head, i);
            sq += (model / truth[i] - 1.0).powi(2);
            var += tr.mean_var(i).1 / truth[i].powi(2);
            bins += 1.0;
        }
        (((sq - var) / bins).max(0.0).sqrt(), (var / bins).sqrt())
    }

    /// The g = 0.8 table's run (η = 1.33: 2²¹ white photons + 2²⁵ short walks,
    /// `tables/regenerate.sh`) against an independent run of the same plan (seed 77), the
    /// reference's own variance subtracted (≈ 13 min on 2 cores: both runs):
    /// `cargo test --release -p bssrdf-generator --lib -- --ignored table_run_at_g_0_8`.
    /// Issue 18 §1's lines against the true transport at g = 0.8: ρ_eff's relative standard
    /// error ≤ 1e-3 and within 4σ of the independent run, the total profile's rms bin error
    /// where ≥ 1e-3 of the peak ≤ 5e-3. Measured at α' = 0.3 … 1: total profile 1.2e-3 –
    /// 3.6e-3 (the reference's own noise 3.8e-3 – 4.5e-3), ρ_eff relative standard error
    /// ≤ 5.8e-4, |z| ≤ 0.55; the k ≥ 2 bins' rms error smoothed 0–1.1 %, raw 0–1.6 % (not
    /// asserted: at α' = 0.7 the smoothed one is the larger, 0.49 % against 0).
    #[test]
    #[ignore = "≈ 15 min"]
    fn table_run_at_g_0_8_against_an_independent_run() {
        let plan = RunPlan {
            photons: 1 << 21,
            short: 1 << 25,
        };
        let m = MonteCarloModel::with_plan(1.33, 0.8, plan, WHITE_RUN_SEED, &|_| {});
        let reference = MonteCarloModel::with_plan(1.33, 0.8, plan, 77, &|_| {});
        let albedos = [0.3, 0.5, 0.7, 0.9, 0.97, 0.99, 0.999, 1.0];
        against_an_independent_run("g=0.8", &m, &reference, &albedos, false);
    }

    /// The default table's run (2²¹, `tables/regenerate.sh`) against an independent 2²² run
    /// (≈ 10 min on 2 loaded cores): `cargo test --release -p bssrdf-generator --lib --
    /// --ignored table_run_against`. Measured: ρ_eff within |z| ≤ 1.21; the total profile's rms
    /// bin error where ≥ 1e-3 of the peak not distinguishable from zero at the reference's own
    /// noise, 1.4e-3–4.5e-3 (asserted ≤ 5e-3, issue 18 §1).
    #[test]
    #[ignore = "≈ 10 min"]
    fn table_run_against_an_independent_larger_run() {
        let m = MonteCarloModel::new(1.33, 0.0, 1 << 21);
        let reference = independent(1 << 22);
        let albedos = [0.3, 0.5, 0.7, 0.9, 0.97, 0.99, 0.999, 0.9999, 1.0];
        against_an_independent_run("g=0", &m, &reference, &albedos, true);
    }

    /// Issue 18 §1's lines of `m` against the true transport, measured by an independent
    /// `reference` run at each albedo: the total profile's rms bin error (≥ 1e-3 of the peak,
    /// the reference's variance subtracted) ≤ 5e-3, ρ_eff's relative standard error ≤ 1e-3 and
    /// within 4σ of the reference's; with `smoothing_helps`, also the smoothed k ≥ 2 bins no
    /// further from the reference than the raw ones.
    fn against_an_independent_run(
        what: &str,
        m: &MonteCarloModel,
        reference: &MonteCarloModel,
        albedos: &[f64],
        smoothing_helps: bool,
    ) {
        for &albedo in albedos {
            let (raw, smooth) = bin_errors(m, reference, albedo);
            let (total, noise) = total_profile_error(m, reference, albedo);
            let (rho, se) = m.multiple_scattering(albedo);
            let (rho_ref, se_ref) = reference.multiple_scattering(albedo);
            let z = (rho - rho_ref) / (se * se + se_ref * se_ref).sqrt();
            let rel = se / m.rho_eff(albedo);
            eprintln!(
                "{what} α'={albedo}: k ≥ 2 bins rms error raw {raw:.4}, smoothed {smooth:.4}; \
                 total profile {total:.2e} (reference's own noise {noise:.1e}); ρ_eff rel. \
                 stderr {rel:.1e}, z = {z:+.2}"
            );
            if smoothing_helps {
                assert!(smooth <= raw, "{what} α'={albedo}");
            }
            assert!(total <= 5e-3, "{what} α'={albedo}: {total}");
            assert!(rel <= 1e-3, "{what} α'={albedo}: {rel}");
            assert!(z.abs() < 4.0, "{what} α'={albedo}: z = {z}");
        }
    }
}
