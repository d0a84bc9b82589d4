//! The model-error section: each diffusion model against the Monte Carlo transport truth.
//!
//! ρ_eff(α') of every model against the Monte Carlo model's ρ_eff (`MonteCarloModel`, the one
//! `bake --model mc` tabulates: one non-absorbing run gives every albedo, its standard error
//! from the same paths), and the radial profile at
//! a few albedos against per-albedo runs with their per-bin standard errors.

use plotters::prelude::*;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

use super::ReportError;
use super::plot::{Area, FAMILY, PALETTE, draw, err, frame, legend, sci};
use crate::atomic::write_atomic;
use crate::models::{Model, ModelKind, ModelSpec, MonteCarloModel};
use crate::monte_carlo::{Bins, Setup, Tally, simulate};

/// Albedos of the profile comparison.
pub const PROFILE_ALBEDOS: [f64; 3] = [0.5, 0.9, 0.99];

/// The diffusion models compared.
const MODELS: [ModelKind; 4] = [
    ModelKind::Dipole,
    ModelKind::BetterDipole,
    ModelKind::PhotonBeam,
    ModelKind::Burley,
];

/// The files [`render_model_error`] returns, in order.
pub const FILES: [&str; 3] = ["model_rho_eff.png", "model_profiles.png", "model_error.md"];

/// What the section compares at: η, g, and the Monte Carlo budget.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    /// Relative index of refraction.
    pub eta: f64,
    /// Henyey–Greenstein anisotropy: the diffusion models see it through the reduced
    /// coefficients (and PBD's single scattering), Monte Carlo walks it.
    pub g: f64,
    /// Photons per Monte Carlo run (the white run and each profile run).
    pub photons: u64,
    /// log₂ of the white run's short walks per photon ([`ModelSpec::mc_short_log2`]).
    pub short_log2: u8,
}

/// Writes `model_error.md`, `model_rho_eff.png` and `model_profiles.png` into `dir` for
/// `setting`. Returns the Markdown.
pub fn write_model_error(dir: &Path, setting: Setting) -> Result<String, ReportError> {
    let files = render_model_error(setting)?;
    std::fs::create_dir_all(dir).map_err(|source| ReportError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    for (name, bytes) in &files {
        let path = dir.join(name);
        write_atomic(&path, bytes).map_err(|source| ReportError::Io { path, source })?;
    }
    Ok(String::from_utf8_lossy(&files[2].1).into_owned())
}

/// The model-error section's [`FILES`] in memory, nothing written: the comparison computed once,
/// then the Markdown and the two plots drawn from it.
pub fn render_model_error(setting: Setting) -> Result<Vec<(&'static str, Vec<u8>)>, ReportError> {
    let c = Comparison::compute(setting);
    let md = c.markdown();
    Ok(vec![
        (FILES[0], c.rho_plot()?),
        (FILES[1], c.profiles_plot()?),
        (FILES[2], md.into_bytes()),
    ])
}

/// One albedo of the ρ_eff comparison: α', the Monte Carlo ρ_eff and its standard error, each
/// model's ρ_eff (in [`MODELS`] order).
type RhoRow = (f64, (f64, f64), Vec<f64>);

/// Everything the section shows, computed once.
struct Comparison {
    eta: f64,
    g: f64,
    photons: u64,
    short_log2: u8,
    /// The diffusion models at η and g, in [`MODELS`] order.
    models: Vec<(ModelKind, Box<dyn Model>)>,
    /// The Monte Carlo model (`bake --model mc`'s estimator) behind the ρ_eff comparison.
    mc: MonteCarloModel,
    /// ρ_eff over 1 − α' log-spaced from 1 (α' = 0) to 1e-4, 61 albedos.
    rows: Vec<RhoRow>,
    /// Per model: the largest |ρ_eff − ρ_MC| over `rows` and the albedo where it is.
    worst: Vec<(f64, f64)>,
    /// The radial bins of the profile runs.
    bins: Bins,
    /// One Monte Carlo run per [`PROFILE_ALBEDOS`] entry, tallied on `bins`, per unit power
    /// entering.
    profiles: Vec<(f64, Tally)>,
}

impl Comparison {
    /// The models, the Monte Carlo ρ_eff rows and the profile runs.
    fn compute(setting: Setting) -> Comparison {
        let Setting {
            eta,
            g,
            photons,
            short_log2,
        } = setting;
        let models: Vec<_> = MODELS
            .iter()
            .map(|&k| {
                let mut s = ModelSpec::new(k);
                s.eta = eta;
                s.g = g;
                (k, s.build())
            })
            .collect();
        // ρ_eff and its standard error from the one Monte Carlo estimator: the tabulated model
        // `bake --model mc` uses (white run of `photons`, exact single scattering), per unit
        // power entering (the models' convention).
        let spec = ModelSpec {
            eta,
            g,
            mc_short_log2: short_log2,
            ..ModelSpec::new(ModelKind::MonteCarlo)
        };
        let mc = MonteCarloModel::with_plan(
            eta,
            g,
            spec.mc_plan_with(photons),
            crate::models::WHITE_RUN_SEED,
            &|_| {},
        );
        let rows = rho_rows(&models, &mc);
        let worst = worst_rows(&rows);
        let bins = Bins::log_linear(48, 0.05, 60.0);
        let profiles = profile_runs(eta, g, photons, &bins);
        Comparison {
            eta,
            g,
            photons,
            short_log2,
            models,
            mc,
            rows,
            worst,
            bins,
            profiles,
        }
    }

    /// The Monte Carlo ρ_eff at α' and its standard error.
    fn mc_rho(&self, alpha: f64) -> (f64, f64) {
        (self.mc.rho_eff(alpha), self.mc.rho_eff_stderr(alpha))
    }

    /// `model_error.md`: the ρ_eff table, the largest differences, the profile table, the
    /// plots' links.
    fn markdown(&self) -> String {
        let (eta, g, photons) = (self.eta, self.g, self.photons);
        let short = if self.short_log2 == 0 {
            String::new()
        } else {
            format!(
                " and {} short walks (≤ {} collisions) per white photon",
                1u64 << self.short_log2,
                crate::monte_carlo::SHORT_CAP
            )
        };
        let mut md = String::new();
        let _ = writeln!(
            md,
            "# Diffusion models against Monte Carlo transport (η = {eta}, g = {g})\n\nMonte Carlo: {photons} photons per run (white run for ρ_eff{short}; one run per albedo for the profiles), standard errors beside the values. The diffusion models see g through the reduced coefficients (photon beam diffusion also in its single scattering); Monte Carlo walks the Henyey–Greenstein phase function. Everything is per unit power entering the medium (the models' convention; the entry Fresnel factor 1 − F(1) is the renderer's).\n"
        );
        self.rho_table(&mut md);
        self.worst_list(&mut md);
        self.profile_table(&mut md);
        let _ = writeln!(
            md,
            "\n![ρ_eff](model_rho_eff.png)\n\n![profiles](model_profiles.png)"
        );
        md
    }

    /// ρ_eff of Monte Carlo and of each model (with its difference) at six albedos.
    fn rho_table(&self, md: &mut String) {
        let _ = writeln!(
            md,
            "| α' | MC ρ_eff ± σ | {} |",
            MODELS
                .iter()
                .map(|k| format!("{} (Δ)", k.name()))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        let _ = writeln!(md, "|---|---|{}", "---|".repeat(MODELS.len()));
        for a in [0.1, 0.5, 0.9, 0.99, 0.999, 0.9999] {
            let (m, se) = self.mc_rho(a);
            let _ = writeln!(
                md,
                "| {a} | {m:.5} ± {se:.5} | {} |",
                self.models
                    .iter()
                    .map(|(_, model)| {
                        let v = model.rho_eff(a);
                        format!("{v:.5} ({:+.4})", v - m)
                    })
                    .collect::<Vec<_>>()
                    .join(" | ")
            );
        }
    }

    /// Each model's largest |ρ_eff − ρ_MC| over the rows.
    fn worst_list(&self, md: &mut String) {
        let _ = writeln!(
            md,
            "\nLargest |ρ_eff − ρ_MC| over the {} albedos (1 − α' log-spaced from 1 to 1e-4):\n",
            self.rows.len()
        );
        for (k, (e, a)) in MODELS.iter().zip(&self.worst) {
            let _ = writeln!(md, "- {}: {e:.4} at α' = {a:.4}", k.name());
        }
    }

    /// The rms and largest relative profile difference of each model against the runs' bins
    /// (where Monte Carlo has ≥ 3σ).
    fn profile_table(&self, md: &mut String) {
        let _ = writeln!(
            md,
            "\nRadial profile R(r) against Monte Carlo (bin averages of R over 48 bins; relative difference where MC has ≥ 3σ):\n\n| α' | {} |\n|---|{}",
            MODELS
                .iter()
                .map(|k| format!("{} rms / max", k.name()))
                .collect::<Vec<_>>()
                .join(" | "),
            "---|".repeat(MODELS.len())
        );
        for (a, t) in &self.profiles {
            let cells: Vec<String> = self
                .models
                .iter()
                .map(|(_, m)| {
                    let (rms, max) = profile_error(m.as_ref(), *a, t, &self.bins);
                    format!("{rms:.3} / {max:.3}")
                })
                .collect();
            let _ = writeln!(md, "| {a} | {} |", cells.join(" | "));
        }
    }

    /// `model_rho_eff.png`: model − MC over 1 − α', with the MC ±2σ band.
    fn rho_plot(&self) -> Result<Vec<u8>, ReportError> {
        let (eta, g, rows) = (self.eta, self.g, &self.rows);
        let lim = self.worst.iter().map(|w| w.0).fold(0.01, f64::max) * 1.1;
        draw(960, 520, |root| {
            let mut ch = frame(
                root,
                format!("ρ_eff(model) − ρ_eff(Monte Carlo), η = {eta}, g = {g} (grey: MC ±2σ)"),
                18,
                12,
                (36, 64),
            )
            .build_cartesian_2d((1e-4..1.0f64).log_scale(), -lim..lim)
            .map_err(err)?;
            ch.configure_mesh()
                .x_desc("1 − α'")
                .x_label_formatter(&sci)
                .y_label_formatter(&|v| format!("{v:+.3}"))
                .label_style((FAMILY, 14))
                .draw()
                .map_err(err)?;
            ch.draw_series(rows.windows(2).map(|w| {
                let (x0, x1) = ((1.0 - w[0].0).max(1e-4), (1.0 - w[1].0).max(1e-4));
                let s = 2.0 * w[0].1.1.max(w[1].1.1);
                Rectangle::new([(x0, -s), (x1, s)], RGBColor(215, 215, 215).filled())
            }))
            .map_err(err)?;
            for (j, (k, _)) in self.models.iter().enumerate() {
                let col = PALETTE[j % PALETTE.len()];
                ch.draw_series(LineSeries::new(
                    rows.iter().map(|r| ((1.0 - r.0).max(1e-4), r.2[j] - r.1.0)),
                    col.stroke_width(2),
                ))
                .map_err(err)?
                .label(k.name())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                });
            }
            legend(&mut ch, SeriesLabelPosition::LowerLeft, 14)
        })?
        .png()
    }

    /// `model_profiles.png`: R(r) of each model and the Monte Carlo bins (±1σ), one panel per
    /// albedo.
    fn profiles_plot(&self) -> Result<Vec<u8>, ReportError> {
        draw(1260, 440, |root| {
            for (area, (a, t)) in root.split_evenly((1, 3)).iter().zip(&self.profiles) {
                self.profile_panel(area, *a, t)?;
            }
            Ok(())
        })?
        .png()
    }

    /// One panel of [`profiles_plot`](Self::profiles_plot): albedo `a`, its run `t`.
    fn profile_panel(&self, area: &Area<'_>, a: f64, t: &Tally) -> Result<(), ReportError> {
        let bins = &self.bins;
        let pts: Vec<(f64, f64, f64)> = (0..t.radial.len())
            .map(|k| {
                let (m, se) = t.profile(k);
                let rc = 0.5 * (bins.edges[k] + bins.edges[k + 1]);
                (rc, m, se)
            })
            .filter(|p| p.1 > 0.0)
            .collect();
        let lo = pts
            .iter()
            .map(|p| p.1)
            .fold(f64::INFINITY, f64::min)
            .max(1e-12);
        let hi = pts.iter().map(|p| p.1).fold(0.0, f64::max) * 3.0;
        let mut ch = frame(
            area,
            format!("α' = {a}: R(r), MC (dots ±1σ) vs models"),
            16,
            10,
            (34, 56),
        )
        .build_cartesian_2d((0.05..60.0f64).log_scale(), (lo * 0.5..hi).log_scale())
        .map_err(err)?;
        ch.configure_mesh()
            .x_desc("r·σ't")
            .x_label_formatter(&sci)
            .y_label_formatter(&sci)
            .label_style((FAMILY, 12))
            .draw()
            .map_err(err)?;
        for (j, (_, m)) in self.models.iter().enumerate() {
            let p = m.at(a);
            let col = PALETTE[j % PALETTE.len()];
            ch.draw_series(LineSeries::new(
                (0..200)
                    .map(|i| 0.05 * (1200f64).powf(i as f64 / 199.0))
                    .map(|r| (r, p.profile(r).max(lo * 0.5))),
                col.stroke_width(2),
            ))
            .map_err(err)?;
        }
        ch.draw_series(
            pts.iter()
                .map(|p| Circle::new((p.0, p.1), 3, BLACK.filled())),
        )
        .map_err(err)?;
        ch.draw_series(pts.iter().map(|p| {
            PathElement::new(
                vec![(p.0, (p.1 - p.2).max(lo * 0.5)), (p.0, p.1 + p.2)],
                BLACK.stroke_width(1),
            )
        }))
        .map_err(err)?;
        Ok(())
    }
}

/// ρ_eff of Monte Carlo (with its standard error) and of each model, over 1 − α' log-spaced
/// from 1 (α' = 0) to 1e-4 in 60 steps.
fn rho_rows(models: &[(ModelKind, Box<dyn Model>)], mc: &MonteCarloModel) -> Vec<RhoRow> {
    let albedos: Vec<f64> = (0..=60)
        .map(|i| 1.0 - 10f64.powf(-4.0 * i as f64 / 60.0))
        .collect();
    albedos
        .par_iter()
        .map(|&a| {
            (
                a,
                (mc.rho_eff(a), mc.rho_eff_stderr(a)),
                models.iter().map(|(_, m)| m.rho_eff(a)).collect(),
            )
        })
        .collect()
}

/// Per model, the largest |ρ_eff − ρ_MC| over `rows` and its albedo.
fn worst_rows(rows: &[RhoRow]) -> Vec<(f64, f64)> {
    (0..MODELS.len())
        .map(|j| {
            rows.iter()
                .map(|r| ((r.2[j] - r.1.0).abs(), r.0))
                .fold((0.0, 0.0), |acc, x| if x.0 > acc.0 { x } else { acc })
        })
        .collect()
}

/// One Monte Carlo run of `photons` per [`PROFILE_ALBEDOS`] entry, tallied on `bins`, per unit
/// power entering.
fn profile_runs(eta: f64, g: f64, photons: u64, bins: &Bins) -> Vec<(f64, Tally)> {
    PROFILE_ALBEDOS
        .iter()
        .map(|&a| {
            let t = simulate(
                &Setup {
                    albedo: a,
                    eta,
                    g,
                    photons,
                    seed: 0xAB ^ a.to_bits(),
                    analog: false,
                },
                bins,
                &|_| {},
            )
            .per_entering();
            (a, t)
        })
        .collect()
}

/// The rms and largest relative difference of the model's bin averages at albedo `a` against
/// the run `t`'s bins (only bins where Monte Carlo has ≥ 3σ).
fn profile_error(m: &dyn Model, a: f64, t: &Tally, bins: &Bins) -> (f64, f64) {
    let p = m.at(a);
    let (mut sq, mut mx, mut cnt) = (0.0f64, 0.0f64, 0);
    for k in 0..t.radial.len() {
        let (mc, se) = t.profile(k);
        if !(mc > 3.0 * se && mc > 0.0) {
            continue;
        }
        let (r0, r1) = (bins.edges[k], bins.edges[k + 1]);
        // Bin average of the model's profile: (cdf(r1) − cdf(r0)) ρ / area.
        let area = std::f64::consts::PI * (r1 * r1 - r0 * r0);
        let model = (p.cdf(r1) - p.cdf(r0)) * p.rho_eff() / area;
        let rel = model / mc - 1.0;
        sq += rel * rel;
        mx = mx.max(rel.abs());
        cnt += 1;
    }
    ((sq / cnt.max(1) as f64).sqrt(), mx)
}
