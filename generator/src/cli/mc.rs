//! `exact --model mc`: the Monte Carlo model's values at one albedo, with standard errors.
//!
//! The answers come from the one Monte Carlo estimator, [`MonteCarloModel`] (a white run
//! reweighted to the albedo, exact single scattering, smoothed k ≥ 2 tallies): the model
//! `bake --model mc` tabulates and `report` measures a Monte Carlo table against. With the
//! photons and seed of a bake (`--photons 2^n --seed 49169`, [`WHITE_RUN_SEED`]) the answers
//! are the bake's model's; another seed is an independent estimate of the same model.
//!
//! The steps of [`run`]: `check_query` (the asked albedo, radius and u), `budget` (the
//! white run's photons: given, or from a pilot's standard error; refused over the work cap),
//! `simulate` (the white run, under a progress bar), [`answer`] (the keys), then printing.

use clap::Args;
use serde::Serialize;
use std::io::IsTerminal;

use super::answer::{Answerer, Query};
use super::args::{check_albedo, check_radius, check_u};
use super::error::BadValue;
use super::exact::ExactAnswerer;
use super::limits::{MAX_COLLISIONS, MAX_PHOTONS};
use super::{CliError, ExactArgs};
use crate::fresnel::dielectric;
use crate::models::{
    MIN_PHOTONS, Model, ModelSpec, MonteCarloModel, TotalModel, WHITE_RUN_SEED, show_number,
};
use crate::monte_carlo::CHUNK;

/// Monte Carlo options.
#[derive(Args, Debug, Clone)]
pub struct McArgs {
    /// Photons of the white run, at most 2^34, at least 4096 (default: enough for
    /// --target-stderr, from a pilot run).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=super::limits::MAX_PHOTONS), allow_hyphen_values = true)]
    pub photons: Option<u64>,
    /// Target standard error of ρ_eff when --photons is not given [default: 1e-3]; refused
    /// when it needs more than 2^34 photons.
    #[arg(long, value_parser = super::args::finite, allow_hyphen_values = true)]
    pub target_stderr: Option<f64>,
    /// Seed of the white run's deterministic random streams [default: 49169, the seed every
    /// Monte Carlo table is baked with].
    #[arg(long, allow_hyphen_values = true)]
    pub seed: Option<u64>,
}

impl McArgs {
    /// Whether any Monte Carlo option was given.
    pub fn given(&self) -> bool {
        self.photons.is_some() || self.target_stderr.is_some() || self.seed.is_some()
    }
}

/// The Monte Carlo model's values at one albedo, standard errors beside ρ_eff and the profile.
#[derive(Clone, Debug, Serialize)]
pub struct McAnswer {
    /// Model name.
    pub model: &'static str,
    /// Reduced albedo α'.
    pub albedo: f64,
    /// η.
    pub eta: f64,
    /// g.
    pub g: f64,
    /// Photons of the white run (at least 4096).
    pub photons: u64,
    /// Total diffuse reflectance per unit power entering the medium (the convention of every
    /// model and table here: the entry Fresnel factor is the renderer's):
    /// [`MonteCarloModel`]'s ρ_eff.
    pub rho_eff: f64,
    /// Its standard error ([`MonteCarloModel::rho_eff_stderr`]: single scattering is exact,
    /// this is the k ≥ 2 tallies').
    pub rho_eff_stderr: f64,
    /// Total diffuse reflectance per unit incident power, specular reflection excluded:
    /// (1 − F(1)) ρ_eff.
    pub diffuse_reflectance: f64,
    /// Radius holding 0.999 of the exiting energy (the model's profile).
    pub r_max: f64,
    /// R(radius), the model's (smoothed) profile, per unit power entering.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<f64>,
    /// Standard error of `profile`: the raw k ≥ 2 tally's noise in the radial bin holding the
    /// radius, as an area density ([`MonteCarloModel::profile_stderr`]). It is the raw bin's
    /// noise applied to the smoothed value, usually an overstatement of the smoothed profile's
    /// error; absent past the bins' last edge (5000 optical radii).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile_stderr: Option<f64>,
    /// Radial pdf at radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pdf: Option<f64>,
    /// CDF at radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdf: Option<f64>,
    /// Inverse CDF at u.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample: Option<f64>,
    /// Collisions per photon of the white run, on average (the cost; the white run does not
    /// depend on the albedo).
    pub collisions_per_photon: f64,
    /// Walks of the white run stopped at the collision cap and left out (they matter only
    /// near α' = 1).
    pub truncated: u64,
}

/// Photons of the pilot white run that measures the work per photon and, without `--photons`,
/// the standard error per photon (one chunk: the first chunk of the run itself).
const PILOT_PHOTONS: u64 = CHUNK;

/// Default target standard error of ρ_eff.
const DEFAULT_TARGET_STDERR: f64 = 1e-3;

/// The asked albedo, radius and u, checked (model mc answers one albedo from the command line).
fn check_query(a: &ExactArgs) -> Result<(f64, Option<f64>, Option<f64>), CliError> {
    let q = &a.query;
    if q.stdin || q.material.is_some() || q.rho_eff.is_some() {
        return Err(CliError::Usage(
            "model mc answers one --albedo with --radius/--u (no --stdin, --material or --rho-eff)"
                .into(),
        ));
    }
    let albedo = check_albedo(q.albedo.unwrap_or(f64::NAN))?;
    if let Some(r) = q.radius {
        check_radius(r)?;
    }
    if let Some(u) = q.u {
        check_u(u)?;
    }
    Ok((albedo, q.radius, q.u))
}

/// The white run's photons ([`photons_for`]) and the pilot that sized and priced them
/// ([`check_cost`]). The pilot is a prefix of the run itself (chunk 0 of the same seed), no
/// longer than it: when the run is no longer than the pilot, the pilot is the run.
fn budget(
    a: &ExactArgs,
    spec: &ModelSpec,
    albedo: f64,
    seed: u64,
) -> Result<(u64, MonteCarloModel), CliError> {
    let target = a.mc.target_stderr.unwrap_or(DEFAULT_TARGET_STDERR);
    if !(target.is_finite() && target > 0.0) {
        return Err(BadValue::new(
            "--target-stderr",
            show_number(target),
            "must be finite and > 0",
        )
        .into());
    }
    let pilot_photons =
        a.mc.photons
            .map_or(PILOT_PHOTONS, |n| n.clamp(MIN_PHOTONS, PILOT_PHOTONS));
    let pilot = MonteCarloModel::with_plan(
        spec.eta,
        spec.g,
        spec.mc_plan_with(pilot_photons),
        seed,
        &|_| {},
    );
    let photons = photons_for(a.mc.photons, &pilot, albedo, target)?;
    check_cost(a.mc.photons.is_some(), spec, &pilot, photons, target)?;
    Ok((photons, pilot))
}

/// `--photons` (at least [`MIN_PHOTONS`]), or what `target` needs at `albedo`: the pilot's
/// standard error scaled by 1/√N; refused over [`MAX_PHOTONS`].
fn photons_for(
    given: Option<u64>,
    pilot: &MonteCarloModel,
    albedo: f64,
    target: f64,
) -> Result<u64, CliError> {
    if let Some(n) = given {
        return Ok(n.max(MIN_PHOTONS));
    }
    let per_photon_var = pilot.rho_eff_stderr(albedo).powi(2) * pilot.run().photons as f64;
    // Saturating (f64 → u64 casts clamp), compared with the cap next.
    let n = ((per_photon_var / (target * target)).ceil() as u64).max(MIN_PHOTONS);
    if n > MAX_PHOTONS {
        return Err(BadValue::new(
            "--target-stderr",
            show_number(target),
            format!(
                "needs {n} photons, more than the cap 2^34 = {MAX_PHOTONS}; ask for a larger target"
            ),
        )
        .into());
    }
    Ok(n)
}

/// Refuses a run whose work, in collisions (what the time is proportional to; per photon
/// measured on the pilot, the same at every albedo), is over [`MAX_COLLISIONS`], naming the
/// option that asked for it.
fn check_cost(
    photons_given: bool,
    spec: &ModelSpec,
    pilot: &MonteCarloModel,
    photons: u64,
    target: f64,
) -> Result<(), CliError> {
    let per_photon = pilot.run().collisions as f64 / pilot.run().photons as f64;
    let total = per_photon * photons as f64;
    if total <= MAX_COLLISIONS as f64 {
        return Ok(());
    }
    let why = format!(
        "needs ≈ {total:.2e} collisions ({per_photon:.0} per photon of the white run at eta {}, g {}), more than the cap 2^37 (≈ 35 min on 2 cores); ask for fewer photons",
        spec.eta, spec.g
    );
    Err(if photons_given {
        BadValue::new("--photons", photons.to_string(), why)
    } else {
        BadValue::new(
            "--target-stderr",
            format!("{} ({photons} photons)", show_number(target)),
            why,
        )
    }
    .into())
}

/// The white run of `photons` seeded with `seed`, under a progress bar when stderr is a
/// terminal.
fn simulate(spec: &ModelSpec, photons: u64, seed: u64) -> MonteCarloModel {
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(
            spec.mc_plan_with(photons).photons + spec.mc_plan_with(photons).short,
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "mc white run [{bar:40}] {human_pos}/{human_len} photons, {per_sec}, eta {eta}",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let plan = spec.mc_plan_with(photons);
    let model = MonteCarloModel::with_plan(spec.eta, spec.g, plan, seed, &|n| bar.inc(n));
    bar.finish_and_clear();
    model
}

/// The model's values at `albedo`: ρ_eff and its standard error from the model, profile, pdf,
/// cdf, sample and r_max from its profile through the answerer every `exact` model uses.
pub fn answer(
    model: &MonteCarloModel,
    albedo: f64,
    radius: Option<f64>,
    u: Option<f64>,
) -> McAnswer {
    let total = TotalModel(Box::new(model.clone()));
    let p = ExactAnswerer::new(&total).answer(&Query {
        albedo,
        radius,
        u,
        rho_eff: None,
    });
    let rho_eff = model.rho_eff(albedo);
    let run = model.run();
    McAnswer {
        model: "mc",
        albedo,
        eta: run.eta,
        g: run.g,
        photons: run.photons,
        rho_eff,
        rho_eff_stderr: model.rho_eff_stderr(albedo),
        diffuse_reflectance: (1.0 - dielectric(1.0, run.eta)) * rho_eff,
        r_max: p.r_max,
        profile: p.profile,
        profile_stderr: radius.and_then(|r| model.profile_stderr(albedo, r)),
        pdf: p.pdf,
        cdf: p.cdf,
        sample: p.sample,
        collisions_per_photon: run.collisions as f64 / run.photons as f64,
        truncated: run.truncated,
    }
}

/// `key value` lines, or one JSON object.
fn render(ans: &McAnswer, json: bool) -> String {
    if json {
        return serde_json::to_string(ans).unwrap_or_default() + "\n";
    }
    let v = serde_json::to_value(ans).unwrap_or_default();
    let mut s = String::new();
    if let Some(map) = v.as_object() {
        for (k, v) in map {
            s.push_str(&format!("{k} {}\n", v.to_string().trim_matches('"')));
        }
    }
    s
}

/// The first key whose value is not finite (JSON prints it as null).
fn first_non_finite(ans: &McAnswer) -> Option<String> {
    let values = serde_json::to_value(ans).unwrap_or_default();
    values
        .as_object()
        .and_then(|m| m.iter().find(|(_, v)| v.is_null()))
        .map(|(k, _)| k.clone())
}

/// Runs `exact --model mc`.
pub fn run(a: &ExactArgs) -> Result<(), CliError> {
    let (albedo, radius, u) = check_query(a)?;
    let spec = a.model.spec()?;
    let seed = a.mc.seed.unwrap_or(WHITE_RUN_SEED);
    let (photons, pilot) = budget(a, &spec, albedo, seed)?;
    // The same (η, g, photons, seed) is the same run, bit for bit.
    let model = if pilot.run().photons == photons {
        pilot
    } else {
        simulate(&spec, photons, seed)
    };
    let ans = answer(&model, albedo, radius, u);
    super::stdout(&render(&ans, a.query.json))?;
    match first_non_finite(&ans) {
        Some(k) => Err(CliError::NotFinite(format!(
            "{k} is not finite (printed as null)"
        ))),
        None => Ok(()),
    }
}
