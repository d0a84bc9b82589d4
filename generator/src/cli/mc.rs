//! `exact --model mc`: Monte Carlo estimates of the exact-query keys, with standard errors.

use clap::Args;
use serde::Serialize;
use std::io::{IsTerminal, Write};

use super::args::{check_albedo, check_radius, check_u};
use super::limits::{MAX_COLLISIONS, MAX_PHOTONS};
use super::{CliError, ExactArgs};
use crate::models::show_number;
use crate::monte_carlo::{Bins, Setup, Tally, photons_for_stderr, simulate};

/// Monte Carlo options.
#[derive(Args, Debug, Clone)]
pub struct McArgs {
    /// Photon budget, at most 2^34 (default: enough for --target-stderr, from a pilot run).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=super::limits::MAX_PHOTONS), allow_hyphen_values = true)]
    pub photons: Option<u64>,
    /// Target standard error of ρ_eff when --photons is not given [default: 1e-3]; refused
    /// when it needs more than 2^34 photons.
    #[arg(long, value_parser = super::args::finite, allow_hyphen_values = true)]
    pub target_stderr: Option<f64>,
    /// Seed of the deterministic random streams [default: 1].
    #[arg(long, allow_hyphen_values = true)]
    pub seed: Option<u64>,
}

impl McArgs {
    /// Whether any Monte Carlo option was given.
    pub fn given(&self) -> bool {
        self.photons.is_some() || self.target_stderr.is_some() || self.seed.is_some()
    }
}

/// The estimates (standard errors beside each value; profile, pdf and cdf are bin averages of
/// the radial histogram around the asked radius).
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
    /// Photons simulated.
    pub photons: u64,
    /// Total diffuse reflectance per unit power entering the medium (the convention of every
    /// model and table here: the entry Fresnel factor is the renderer's).
    pub rho_eff: f64,
    /// Its standard error.
    pub rho_eff_stderr: f64,
    /// Total diffuse reflectance per unit incident power, specular reflection excluded:
    /// (1 − F(1)) ρ_eff.
    pub diffuse_reflectance: f64,
    /// Radius holding 0.999 of the exiting energy (from the histogram; bin resolution).
    pub r_max: f64,
    /// R(radius), the histogram bin's average (per unit power entering).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<f64>,
    /// Standard error of `profile`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile_stderr: Option<f64>,
    /// Radial pdf at radius (bin average).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pdf: Option<f64>,
    /// CDF at radius (interpolated in the bin).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdf: Option<f64>,
    /// Inverse CDF at u (interpolated in the bin).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample: Option<f64>,
    /// Collisions per photon, on average.
    pub collisions_per_photon: f64,
    /// Photons stopped at the collision cap (only near α' = 1).
    pub truncated: u64,
}

/// Cumulative exiting weight at the bin edges, normalised to the reflectance.
fn cumulative(t: &Tally) -> Vec<f64> {
    let mut c = vec![0.0];
    let mut acc = 0.0;
    for &(w, _) in &t.radial {
        acc += w;
        c.push(acc / t.reflectance.max(f64::MIN_POSITIVE));
    }
    c
}

fn invert(t: &Tally, cum: &[f64], u: f64) -> f64 {
    let k = cum.partition_point(|&c| c < u).clamp(1, cum.len() - 1) - 1;
    let span = (cum[k + 1] - cum[k]).max(f64::MIN_POSITIVE);
    let f = ((u - cum[k]) / span).clamp(0.0, 1.0);
    t.bins.edges[k] + f * (t.bins.edges[k + 1] - t.bins.edges[k])
}

/// Refuses a run whose work, in collisions (what the time is proportional to), exceeds
/// [`MAX_COLLISIONS`]: collisions per photon are measured on a pilot of at most 2¹² photons of
/// the same setup (another seed), then multiplied by the budget.
fn check_cost(setup: &Setup, photons_given: bool, target: f64) -> Result<(), CliError> {
    let pilot = Setup {
        photons: setup.photons.min(1 << 12),
        seed: setup.seed ^ 0x5EED_C057,
        ..*setup
    };
    let t = simulate(&pilot, &Bins::log_linear(1, 1.0, 1.0), &|_| {});
    let per_photon = t.collisions as f64 / pilot.photons as f64;
    let total = per_photon * setup.photons as f64;
    if total <= MAX_COLLISIONS as f64 {
        return Ok(());
    }
    let asked = if photons_given {
        format!("--photons {}", setup.photons)
    } else {
        format!(
            "--target-stderr {} ({} photons)",
            show_number(target),
            setup.photons
        )
    };
    Err(CliError::Usage(format!(
        "{asked} at albedo {} needs ≈ {total:.2e} collisions ({per_photon:.0} per photon), more than the cap 2^37 (≈ 90 min); ask for fewer photons",
        setup.albedo
    )))
}

/// Runs `exact --model mc`.
pub fn run(a: &ExactArgs) -> Result<(), CliError> {
    let q = &a.query;
    if q.stdin || q.material.is_some() || q.rho_eff.is_some() {
        return Err(CliError::Usage(
            "model mc answers one --albedo with --radius/--u (no --stdin, --material or --rho-eff)"
                .into(),
        ));
    }
    let albedo = check_albedo(q.albedo.unwrap_or(f64::NAN)).map_err(CliError::Usage)?;
    let spec = a.model.spec()?;
    let (eta, g) = (spec.eta, spec.g);
    if let Some(r) = q.radius {
        check_radius(r).map_err(CliError::Usage)?;
    }
    if let Some(u) = q.u {
        check_u(u).map_err(CliError::Usage)?;
    }
    let target = a.mc.target_stderr.unwrap_or(1e-3);
    if !(target.is_finite() && target > 0.0) {
        return Err(CliError::Usage(format!(
            "--target-stderr {} must be finite and > 0",
            show_number(target)
        )));
    }
    let mut setup = Setup {
        albedo,
        eta,
        g,
        photons: 0,
        seed: a.mc.seed.unwrap_or(1),
        analog: true,
    };
    setup.photons = match a.mc.photons {
        Some(0) => return Err(CliError::Usage("--photons 0 must be > 0".into())),
        Some(n) => n,
        None => {
            let n = photons_for_stderr(&setup, target);
            if n > MAX_PHOTONS {
                return Err(CliError::Usage(format!(
                    "--target-stderr {} needs {n} photons, more than the cap 2^34 = {MAX_PHOTONS}; ask for a larger target",
                    show_number(target)
                )));
            }
            n
        }
    };
    check_cost(&setup, a.mc.photons.is_some(), target)?;
    // Bins: fine near the origin, out to where α' = 1 still holds most of the energy.
    let bins = Bins::log_linear(400, 0.01, 2000.0);
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(setup.photons);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "mc [{bar:40}] {human_pos}/{human_len} photons, {per_sec}, eta {eta}",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let t = simulate(&setup, &bins, &|n| bar.inc(n));
    bar.finish_and_clear();
    let cum = cumulative(&t);
    // The tally is per incident photon; the answer is per unit power entering.
    let diffuse_reflectance = t.reflectance;
    let t = t.per_entering();
    let bin_of = |r: f64| {
        let k = t.bins.edges.partition_point(|&e| e <= r);
        (k >= 1 && k < t.bins.edges.len()).then(|| k - 1)
    };
    let at = q.radius.and_then(bin_of);
    let ans = McAnswer {
        model: "mc",
        albedo,
        eta,
        g,
        photons: setup.photons,
        rho_eff: t.reflectance,
        rho_eff_stderr: t.stderr,
        diffuse_reflectance,
        r_max: invert(&t, &cum, 0.999),
        profile: at.map(|k| t.profile(k).0),
        profile_stderr: at.map(|k| t.profile(k).1),
        pdf: at.map(|k| {
            let width = t.bins.edges[k + 1] - t.bins.edges[k];
            t.radial[k].0 / t.reflectance.max(f64::MIN_POSITIVE) / width
        }),
        cdf: q.radius.map(|r| match bin_of(r) {
            Some(k) => {
                let f = (r - t.bins.edges[k]) / (t.bins.edges[k + 1] - t.bins.edges[k]);
                cum[k] + f * (cum[k + 1] - cum[k])
            }
            None => 1.0,
        }),
        sample: q.u.map(|u| invert(&t, &cum, u)),
        collisions_per_photon: t.collisions as f64 / setup.photons as f64,
        truncated: t.truncated,
    };
    let text = if q.json {
        serde_json::to_string(&ans).unwrap_or_default() + "\n"
    } else {
        let v = serde_json::to_value(&ans).unwrap_or_default();
        let mut s = String::new();
        if let Some(map) = v.as_object() {
            for (k, v) in map {
                s.push_str(&format!("{k} {}\n", v.to_string().trim_matches('"')));
            }
        }
        s
    };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(CliError::io)?;
    let values = serde_json::to_value(&ans).unwrap_or_default();
    match values
        .as_object()
        .and_then(|m| m.iter().find(|(_, v)| v.is_null()))
    {
        Some((k, _)) => Err(CliError::NotFinite(format!(
            "{k} is not finite (printed as null)"
        ))),
        None => Ok(()),
    }
}
