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
//!   and smoothed (Whittaker–Henderson on the log bin area densities, λ by the discrepancy
//!   principle: the smoothest curve the tallies cannot reject); its profile is the Catmull–Rom
//!   interpolant of ln R through the bin centres (C¹), scaled so it integrates to the tallies.
//!   The raw tallies' noise is ~1/√(exits per bin); [`MonteCarloModel::bin_noise`] reports it.
//!
//! Values are per unit power *entering* the medium, the convention of every model here (the
//! entry Fresnel factor 1 − F(1) of a normally incident beam is the renderer's to apply).
//! Walks are capped at [`COLLISION_CAP`] collisions: rows with 1 − α' ≥ 1e-4 lose nothing
//! measurable (weight ≤ e^{−13}); above that the missing mass grows to the truncated fraction
//! (≈ 0.8 % at η = 1.33) at α' = 1.
//!
//! The run is seeded and deterministic, and it is a value: there is no process-wide cache.
//! A caller that needs the same run twice (a bake, its accuracy check and its noise summary)
//! builds the model once and passes it, or clones it (the run is shared, not copied).

use std::sync::Arc;

use super::single_scattering::SingleScattering;
use super::{Model, Profile};
use crate::coefficients::unreduced;
use crate::monte_carlo::{Bins, WhiteRun, white_run_capped};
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
    /// (k, exits) for k ≥ 2.
    counts: Vec<(u32, u64)>,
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
        let photons = photons.max(MIN_PHOTONS);
        let run = Arc::new(white_run_capped(
            eta,
            g,
            photons,
            seed,
            COLLISION_CAP,
            progress,
        ));
        let counts = run.counts().into_iter().filter(|c| c.0 >= 2).collect();
        MonteCarloModel {
            eta,
            g,
            run,
            counts,
        }
    }

    /// The model from a white run simulated elsewhere (the chunks of `bake --shard` tallies,
    /// assembled by [`WhiteRun::from_chunks`]): the model of [`MonteCarloModel::new`] when the
    /// run is the one it would simulate (same η, g, photons, [`WHITE_RUN_SEED`] and
    /// [`COLLISION_CAP`]).
    pub fn from_run(run: WhiteRun) -> MonteCarloModel {
        let counts = run.counts().into_iter().filter(|c| c.0 >= 2).collect();
        MonteCarloModel {
            eta: run.eta,
            g: run.g,
            run: Arc::new(run),
            counts,
        }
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
        let (a, _) = self.coefficients(albedo.clamp(0.0, 1.0));
        let (mut s1, mut s2) = (0.0, 0.0);
        for &(k, n) in &self.counts {
            let w = a.powi(k as i32);
            if w == 0.0 {
                break;
            }
            s1 += n as f64 * w;
            s2 += n as f64 * w * w;
        }
        let n = self.run.photons as f64;
        let mean = s1 / n;
        (mean, ((s2 / n - mean * mean).max(0.0) / n).sqrt())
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
        let n = self.run.photons as f64;
        t.sum
            .iter()
            .zip(&t.sum_sq)
            .map(|(&s, &q)| {
                let mean = s / n;
                let se = ((q / n - mean * mean).max(0.0) / n).sqrt();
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
        let albedo = albedo.clamp(0.0, 1.0);
        let t = self.tally(albedo);
        let ss = SingleScattering::new(albedo, self.eta, self.g);
        let n = self.run.photons as f64;
        let e = &t.edges;
        let area = |i: usize| PI * (e[i + 1] * e[i + 1] - e[i] * e[i]);
        let ss_total = albedo * ss.total_per_albedo();
        let bins: Vec<(f64, f64)> = (0..t.sum.len())
            .map(|i| {
                let mean = t.sum[i] / n;
                let se = ((t.sum_sq[i] / n - mean * mean).max(0.0) / n).sqrt();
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
        (0..bins.len())
            .filter(|&i| bins[i].0 > 0.0 && bins[i].0 / area(i) >= floor * peak)
            .map(|i| bins[i].1 / bins[i].0)
            .fold(0.0, f64::max)
    }

    /// The k ≥ 2 exits at α' binned on the row's radial bins (weights per entering photon).
    fn tally(&self, albedo: f64) -> RowTally {
        let (a, sigma_t) = self.coefficients(albedo);
        let edges = Bins::log_linear(BINS, R0, R_TOP).edges;
        let mut sum = vec![0.0; BINS];
        let mut sum_sq = vec![0.0; BINS];
        let mut beyond = 0.0;
        let mut last_k = 0;
        let mut w = 0.0;
        for &(k, r) in &self.run.exits {
            if k < 2 {
                continue;
            }
            if k != last_k {
                w = a.powi(k as i32);
                last_k = k;
                if w == 0.0 {
                    break;
                }
            }
            // Mean free paths → σ't units at this albedo.
            let r = f64::from(r) / sigma_t;
            let mut b = bin_coordinate(r) as usize;
            if b >= BINS {
                beyond += w;
                continue;
            }
            // The closed form can be one off at an edge; the edges decide.
            if r < edges[b] && b > 0 {
                b -= 1;
            } else if b + 1 < edges.len() && r >= edges[b + 1] {
                b += 1;
                if b >= BINS {
                    beyond += w;
                    continue;
                }
            }
            sum[b] += w;
            sum_sq[b] += w * w;
        }
        RowTally {
            edges,
            sum,
            sum_sq,
            beyond,
        }
    }
}

/// Bins with at least this many effective exits are smoothed fully, …
const FULL_EXITS: f64 = 16.0;
/// … bins with fewer than this keep their raw tallies, and in between the two blend smoothly
/// (so the model stays a continuous function of α': a hard cut would move in steps).
const RAW_EXITS: f64 = 2.0;

/// How much bin i is smoothed, from its effective exits (Σw)²/Σw²: a smoothstep in ln exits.
fn smoothing_share(exits: f64) -> f64 {
    if !(exits > RAW_EXITS) {
        return 0.0;
    }
    let t = ((exits / RAW_EXITS).ln() / (FULL_EXITS / RAW_EXITS).ln()).min(1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The bins' masses per entering photon after Whittaker–Henderson smoothing of the log bin
/// area densities, with each bin's share of smoothing (see [`smoothing_share`]). The fit's
/// weights are share × effective exits (the inverse variance of the log) and its χ² target is
/// Σ share; each bin is then share × smoothed + (1 − share) × raw, and the smoothed bins are
/// rescaled so the row keeps its tallied energy (ρ_eff stays the unbiased sum).
fn smoothed_masses(t: &RowTally, n: f64) -> (Vec<f64>, Vec<f64>) {
    let raw: Vec<f64> = t.sum.iter().map(|s| s / n).collect();
    // Area of bin i: the smoothed quantity is ln R (the area density), which near the origin
    // behaves like ln ln(1/r) — far smoother in the bin index than the radial density.
    let area = |i: usize| PI * (t.edges[i + 1] * t.edges[i + 1] - t.edges[i] * t.edges[i]);
    let exits: Vec<f64> = (0..raw.len())
        .map(|i| {
            let mean = raw[i];
            let var = (t.sum_sq[i] / n - mean * mean).max(0.0) / n;
            if mean > 0.0 && var > 0.0 {
                mean * mean / var
            } else {
                0.0
            }
        })
        .collect();
    let share: Vec<f64> = exits.iter().map(|&e| smoothing_share(e)).collect();
    let Some(last) = share.iter().rposition(|&s| s > 0.0) else {
        return (raw, share);
    };
    // ln of the observed density is biased low by ≈ 1/(2 exits) (delta method); corrected.
    let y: Vec<f64> = (0..=last)
        .map(|i| {
            if raw[i] > 0.0 {
                (raw[i] / area(i)).ln() + 0.5 / exits[i]
            } else {
                0.0
            }
        })
        .collect();
    // Morozov's discrepancy principle with τ = 1 + 2√(2/m): the fit may sit two standard
    // deviations of χ²_m above its mean — the smoothest curve the tallies reject at < 2σ.
    let m: f64 = share.iter().sum();
    let target = m + 2.0 * (2.0 * m).sqrt();
    let mut w: Vec<f64> = (0..=last).map(|i| share[i] * exits[i]).collect();
    let mut z = crate::smoothing::smooth_to(&y, &w, target);
    // The variance of ln is 1/(expected exits), not 1/(observed): weights from the observed
    // counts favour bins that fluctuated up. One reweighting with the fit's expectation.
    for i in 0..=last {
        if w[i] > 0.0 {
            w[i] *= (z[i] - y[i]).exp().clamp(0.25, 4.0);
        }
    }
    z = crate::smoothing::smooth_to(&y, &w, target);
    // Rescale the smoothed part so the row's total is the tallied one.
    let (mut smooth_part, mut raw_part) = (0.0, 0.0);
    for i in 0..=last {
        smooth_part += share[i] * z[i].exp() * area(i);
        raw_part += share[i] * raw[i];
    }
    let scale = if smooth_part > 0.0 && smooth_part.is_finite() {
        raw_part / smooth_part
    } else {
        return (raw, vec![0.0; share.len()]);
    };
    let mut out = raw;
    for i in 0..=last {
        out[i] = share[i] * z[i].exp() * area(i) * scale + (1.0 - share[i]) * out[i];
    }
    (out, share)
}

/// One albedo's k ≥ 2 exits on the radial bins: weight sums, squared-weight sums (per-bin
/// variance), and the weight beyond the last edge.
struct RowTally {
    edges: Vec<f64>,
    sum: Vec<f64>,
    sum_sq: Vec<f64>,
    beyond: f64,
}

impl Model for MonteCarloModel {
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_> {
        let albedo = if albedo.is_nan() {
            0.0
        } else {
            albedo.clamp(0.0, 1.0)
        };
        let ss = SingleScattering::new(albedo, self.eta, self.g);
        let t = self.tally(albedo);
        let n = self.run.photons as f64;
        let (masses, share) = smoothed_masses(&t, n);
        Box::new(McProfile::new(
            albedo,
            ss,
            t.edges,
            &masses,
            share,
            t.beyond / n,
        ))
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
    /// ln of the multiple-scattering area density R of each bin (−∞ where empty), placed at
    /// the bin centres of the bin coordinate and interpolated by Catmull–Rom (C¹) across
    /// smoothed bins, linearly in R across raw ones (sparse tallies), blended by `share`.
    ln_r: Vec<f64>,
    /// Each bin's share of smoothing.
    share: Vec<f64>,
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

impl McProfile {
    fn new(
        albedo: f64,
        ss: SingleScattering,
        edges: Vec<f64>,
        masses: &[f64],
        share: Vec<f64>,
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
        let ln_r = (0..n - 1)
            .map(|k| {
                let area = PI * (edges[k + 1] * edges[k + 1] - edges[k] * edges[k]);
                (masses[k] / area).ln()
            })
            .collect();
        let mut p = McProfile {
            albedo,
            ss,
            rho_per_albedo: 0.0,
            edges,
            ss_head,
            ln_r,
            share,
            ms_scale: 1.0,
            ms_head: vec![0.0; n],
            total: 0.0,
            edge_cdf: Vec::new(),
        };
        let tallied: f64 = masses.iter().sum();
        for k in 0..n - 1 {
            let part = if masses[k] > 0.0 || (k > 0 && masses[k - 1] > 0.0) {
                integrate(
                    |r| p.ms_density(r),
                    p.edges[k],
                    p.edges[k + 1],
                    1e-10,
                    1e-16 * tallied,
                )
            } else {
                0.0
            };
            p.ms_head[k + 1] = p.ms_head[k] + part;
        }
        if p.ms_head[n - 1] > 0.0 {
            p.ms_scale = tallied / p.ms_head[n - 1];
            for h in &mut p.ms_head {
                *h *= p.ms_scale;
            }
        }
        let ms_all = tallied + ms_beyond;
        p.rho_per_albedo = if albedo > 0.0 {
            ss_total + ms_all / albedo
        } else {
            ss_total
        };
        p.total = albedo * p.ss_head[n - 1] + p.ms_head[n - 1];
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

    /// The cell [e_k, e_{k+1}) holding r (None past the last edge).
    fn cell(&self, r: f64) -> Option<usize> {
        let k = self.edges.partition_point(|&e| e <= r);
        (k >= 1 && k < self.edges.len()).then(|| k - 1)
    }

    /// Unscaled multiple-scattering density 2πr R_ms(r): Catmull–Rom of ln R through the bin
    /// centres where the bins are smoothed, linear in R where they are raw, blended by the
    /// least share of the four; constant before the first centre.
    fn ms_density(&self, r: f64) -> f64 {
        let nb = self.ln_r.len();
        let x = (bin_coordinate(r) - 0.5).max(0.0);
        let i = (x as usize).min(nb - 1);
        let t = x - i as f64;
        let at = |j: isize| self.ln_r[j.clamp(0, nb as isize - 1) as usize];
        let i = i as isize;
        let (p0, p1, p2, p3) = (at(i - 1), at(i), at(i + 1), at(i + 2));
        let share = |j: isize| self.share[j.clamp(0, nb as isize - 1) as usize];
        let s = share(i - 1)
            .min(share(i))
            .min(share(i + 1))
            .min(share(i + 2));
        let linear = (1.0 - t) * p1.exp() + t * p2.exp();
        let density = if s > 0.0 {
            let (t2, t3) = (t * t, t * t * t);
            let cr = 0.5
                * (2.0 * p1
                    + (p2 - p0) * t
                    + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2
                    + (3.0 * p1 - p0 - 3.0 * p2 + p3) * t3);
            s * cr.exp() + (1.0 - s) * linear
        } else {
            linear
        };
        2.0 * PI * r * density
    }

    /// Unnormalised energy inside r on cell k.
    fn head(&self, k: usize, r: f64) -> f64 {
        let ss = self.ss_head[k]
            + integrate(|x| 2.0 * PI * self.ss.r_ss(x), self.edges[k], r, 1e-12, 0.0);
        if self.albedo > 0.0 {
            let ms = self.ms_head[k]
                + self.ms_scale * integrate(|x| self.ms_density(x), self.edges[k], r, 1e-12, 0.0);
            self.albedo * ss + ms
        } else {
            ss
        }
    }

    /// Unnormalised density 2πr R at r.
    fn density(&self, r: f64) -> f64 {
        let ss = 2.0 * PI * self.ss.r_ss(r);
        if self.albedo > 0.0 {
            self.albedo * ss + self.ms_scale * self.ms_density(r)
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
        if !(r >= 0.0) || r >= *self.edges.last().unwrap_or(&0.0) {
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
            None => 1.0,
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
            return self.edges[n - 1];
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
        for albedo in [0.0, 0.3, 0.9, 0.999] {
            let p = m.at(albedo);
            // ∫ pdf = cdf (Simpson on log-spaced panels), sample inverts cdf.
            let mut r = 1e-4;
            let mut acc = p.cdf(r);
            while r < 200.0 {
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
            for u in [1e-4, 0.1, 0.5, 0.9, 0.999] {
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

    /// rms relative bin error of the raw and of the smoothed tallies of `m` against the truth,
    /// estimated from the raw tallies of an independent `reference` run: the mean squared
    /// difference minus the reference's own variance (known per bin), over bins holding ≥ 1 %
    /// of the peak bin.
    fn bin_errors(m: &MonteCarloModel, reference: &MonteCarloModel, albedo: f64) -> (f64, f64) {
        let (t, tr) = (m.tally(albedo), reference.tally(albedo));
        let (n, nr) = (m.run.photons as f64, reference.run.photons as f64);
        let sm = smoothed_masses(&t, n).0;
        let peak = tr.sum.iter().cloned().fold(0.0, f64::max) / nr;
        let (mut raw, mut smooth, mut ref_var, mut bins) = (0.0, 0.0, 0.0, 0.0);
        for (i, &truth) in tr.sum.iter().enumerate() {
            let r = truth / nr;
            if r >= 1e-2 * peak {
                raw += (t.sum[i] / n / r - 1.0).powi(2);
                smooth += (sm[i] / r - 1.0).powi(2);
                let var = (tr.sum_sq[i] / nr - r * r).max(0.0) / nr;
                ref_var += var / (r * r);
                bins += 1.0;
            }
        }
        // And the smoothed row keeps the tallied energy.
        let sum: f64 = sm.iter().sum();
        let tallied: f64 = t.sum.iter().sum::<f64>() / n;
        assert!((sum / tallied - 1.0).abs() < 1e-12);
        let true_rms = |x: f64| ((x - ref_var) / bins).max(0.0).sqrt();
        (true_rms(raw), true_rms(smooth))
    }

    /// A model from a run with another seed.
    fn independent(photons: u64) -> MonteCarloModel {
        let run = white_run_capped(1.33, 0.0, photons, 77, COLLISION_CAP, &|_| {});
        MonteCarloModel {
            eta: 1.33,
            g: 0.0,
            counts: run.counts().into_iter().filter(|c| c.0 >= 2).collect(),
            run: Arc::new(run),
        }
    }

    #[test]
    fn smoothing_brings_the_tallies_closer_to_a_larger_run() {
        // 2¹⁵ and 2¹⁷ photons, smoothed and raw, against an independent run of 2¹⁹ (errors
        // against the truth, the reference's own variance taken out): smoothing must cut the
        // rms bin error at every albedo, sparse (α' = 0.5, 2¹⁵) or plentiful. Measured: by
        // 1.3–15×; asserted: by ≥ 10 %.
        let reference = independent(1 << 19);
        for log2 in [15, 17] {
            let m = MonteCarloModel::new(1.33, 0.0, 1 << log2);
            for albedo in [0.5, 0.9, 0.97, 0.99, 0.999] {
                let (raw, smooth) = bin_errors(&m, &reference, albedo);
                eprintln!("2^{log2} α'={albedo}: rms bin error raw {raw:.4}, smoothed {smooth:.4}");
                assert!(
                    smooth < 0.9 * raw,
                    "2^{log2} α'={albedo}: smoothed {smooth} vs raw {raw}"
                );
            }
        }
    }

    /// The default table's run (2²⁰) against an independent 2²² run (≈ 2 min):
    /// `cargo test --release -p bssrdf-generator --lib -- --ignored table_run_against`.
    #[test]
    #[ignore = "≈ 2 min"]
    fn table_run_against_an_independent_larger_run() {
        let m = MonteCarloModel::new(1.33, 0.0, 1 << 20);
        let reference = independent(1 << 22);
        for albedo in [0.3, 0.5, 0.9, 0.97, 0.99, 0.999, 0.9999] {
            let (raw, smooth) = bin_errors(&m, &reference, albedo);
            let (rho, se) = m.multiple_scattering(albedo);
            let (rho_ref, se_ref) = reference.multiple_scattering(albedo);
            let z = (rho - rho_ref) / (se * se + se_ref * se_ref).sqrt();
            eprintln!(
                "α'={albedo}: rms bin error raw {raw:.4}, smoothed {smooth:.4}; ρ_ms z = {z:+.2}"
            );
            assert!(smooth < raw, "α'={albedo}");
            assert!(z.abs() < 4.0, "α'={albedo}: z = {z}");
        }
    }
}
