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
use super::plot::{Canvas, FAMILY, PALETTE, err, legend, sci};
use crate::atomic::write_atomic;
use crate::models::{Model, ModelKind, ModelSpec, MonteCarloModel};
use crate::monte_carlo::{Bins, Setup, simulate};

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

/// Writes `model_error.md`, `model_rho_eff.png` and `model_profiles.png` into `dir`, for η and
/// g = 0, with `photons` per Monte Carlo run. Returns the Markdown.
pub fn write_model_error(dir: &Path, eta: f64, photons: u64) -> Result<String, ReportError> {
    let files = render_model_error(eta, photons)?;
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

/// The model-error section's [`FILES`] in memory, nothing written.
pub fn render_model_error(
    eta: f64,
    photons: u64,
) -> Result<Vec<(&'static str, Vec<u8>)>, ReportError> {
    let mut files = Vec::new();
    let build = |k: ModelKind| {
        let mut s = ModelSpec::new(k);
        s.eta = eta;
        s.build()
    };
    let models: Vec<_> = MODELS.iter().map(|&k| (k, build(k))).collect();
    // ρ_eff and its standard error from the one Monte Carlo estimator: the tabulated model
    // `bake --model mc` uses (white run of `photons`, exact single scattering), per unit power
    // entering (the models' convention).
    let mc = MonteCarloModel::new(eta, 0.0, photons);
    let mc_rho = |alpha: f64| (mc.rho_eff(alpha), mc.rho_eff_stderr(alpha));
    // 1 − α' log-spaced from 1 (α' = 0) to 1e-4, 60 steps.
    let albedos: Vec<f64> = (0..=60)
        .map(|i| 1.0 - 10f64.powf(-4.0 * i as f64 / 60.0))
        .collect();
    let rows: Vec<(f64, (f64, f64), Vec<f64>)> = albedos
        .par_iter()
        .map(|&a| {
            (
                a,
                mc_rho(a),
                models.iter().map(|(_, m)| m.rho_eff(a)).collect(),
            )
        })
        .collect();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Diffusion models against Monte Carlo transport (η = {eta}, g = 0)\n\nMonte Carlo: {photons} photons per run (white run for ρ_eff; one run per albedo for the profiles), standard errors beside the values. Everything is per unit power entering the medium (the models' convention; the entry Fresnel factor 1 − F(1) is the renderer's).\n"
    );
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
        let (m, se) = mc_rho(a);
        let _ = writeln!(
            md,
            "| {a} | {m:.5} ± {se:.5} | {} |",
            models
                .iter()
                .map(|(_, model)| {
                    let v = model.rho_eff(a);
                    format!("{v:.5} ({:+.4})", v - m)
                })
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    let worst: Vec<(f64, f64)> = (0..MODELS.len())
        .map(|j| {
            rows.iter()
                .map(|r| ((r.2[j] - r.1.0).abs(), r.0))
                .fold((0.0, 0.0), |acc, x| if x.0 > acc.0 { x } else { acc })
        })
        .collect();
    let _ = writeln!(
        md,
        "\nLargest |ρ_eff − ρ_MC| over the {} albedos (1 − α' log-spaced from 1 to 1e-4):\n",
        rows.len()
    );
    for (k, (e, a)) in MODELS.iter().zip(&worst) {
        let _ = writeln!(md, "- {}: {e:.4} at α' = {a:.4}", k.name());
    }

    // Profiles: MC histogram with 1σ bars against each model.
    let bins = Bins::log_linear(48, 0.05, 60.0);
    let profiles: Vec<_> = PROFILE_ALBEDOS
        .iter()
        .map(|&a| {
            let t = simulate(
                &Setup {
                    albedo: a,
                    eta,
                    g: 0.0,
                    photons,
                    seed: 0xAB ^ a.to_bits(),
                    analog: false,
                },
                &bins,
                &|_| {},
            )
            .per_entering();
            (a, t)
        })
        .collect();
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
    for (a, t) in &profiles {
        let mut cells = Vec::new();
        for (_, m) in &models {
            let p = m.at(*a);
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
            cells.push(format!(
                "{:.3} / {:.3}",
                (sq / cnt.max(1) as f64).sqrt(),
                mx
            ));
        }
        let _ = writeln!(md, "| {a} | {} |", cells.join(" | "));
    }
    let _ = writeln!(
        md,
        "\n![ρ_eff](model_rho_eff.png)\n\n![profiles](model_profiles.png)"
    );

    // ρ_eff plot: model − MC, with the MC ±2σ band.
    let mut c = Canvas::new(960, 520);
    {
        let root = BitMapBackend::with_buffer(&mut c.rgb, (c.w, c.h)).into_drawing_area();
        let lim = worst.iter().map(|w| w.0).fold(0.01, f64::max) * 1.1;
        let mut ch = ChartBuilder::on(&root)
            .caption(
                format!("ρ_eff(model) − ρ_eff(Monte Carlo), η = {eta}, g = 0 (grey: MC ±2σ)"),
                (FAMILY, 18),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(64)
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
        for (j, (k, _)) in models.iter().enumerate() {
            let col = PALETTE[j % PALETTE.len()];
            ch.draw_series(LineSeries::new(
                rows.iter().map(|r| ((1.0 - r.0).max(1e-4), r.2[j] - r.1.0)),
                col.stroke_width(2),
            ))
            .map_err(err)?
            .label(k.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
        }
        legend(&mut ch, SeriesLabelPosition::LowerLeft, 14)?;
        root.present().map_err(err)?;
    }
    files.push((FILES[0], c.png()?));

    // Profiles: 2πr R(r) per model and MC points, one panel per albedo.
    let mut c = Canvas::new(1260, 440);
    {
        let root = BitMapBackend::with_buffer(&mut c.rgb, (c.w, c.h)).into_drawing_area();
        for (area, (a, t)) in root.split_evenly((1, 3)).iter().zip(&profiles) {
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
            let mut ch = ChartBuilder::on(area)
                .caption(
                    format!("α' = {a}: R(r), MC (dots ±1σ) vs models"),
                    (FAMILY, 16),
                )
                .margin(10)
                .x_label_area_size(34)
                .y_label_area_size(56)
                .build_cartesian_2d((0.05..60.0f64).log_scale(), (lo * 0.5..hi).log_scale())
                .map_err(err)?;
            ch.configure_mesh()
                .x_desc("r·σ't")
                .x_label_formatter(&sci)
                .y_label_formatter(&sci)
                .label_style((FAMILY, 12))
                .draw()
                .map_err(err)?;
            for (j, (_, m)) in models.iter().enumerate() {
                let p = m.at(*a);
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
        }
        root.present().map_err(err)?;
    }
    files.push((FILES[1], c.png()?));
    files.push((FILES[2], md.into_bytes()));
    Ok(files)
}
