//! `bssrdf-bake report`: how far a table is from its exact model, as Markdown and PNG plots.
//!
//! For one table it writes `report.md` with the worst errors (and where they occur), a
//! chi-square goodness-of-fit table of `sample` against `pdf`, and four plots:
//! `profile.png` (table vs exact, log-log, relative error beneath), `error_map.png` (relative
//! profile error over albedo × radius), `histogram.png` (10⁶ samples against pdf) and
//! `rho_eff.png` (ρ_eff table vs exact, and the albedo inversion round trip).

mod error;
pub mod model_error;
pub mod plot;

use plotters::prelude::*;
use rayon::prelude::*;
use std::fmt::Write as _;

use crate::accuracy::{DensePlan, Errors, Plan, Targets, measure, measure_dense};
use crate::bake::spec_from_header;
use crate::goodness::{ChiSquare, chi_square};
use crate::models::{Model, ModelKind, MonteCarloModel, TotalModel};
use crate::rng::SplitMix;
use bssrdf_runtime::{R_MAX_QUANTILE, R_MAX_QUANTILE_F64, Table};
pub use error::ReportError;
use plot::{Area, Canvas, FAMILY, PALETTE, draw, err, frame, legend, ramp, sci};

/// How much work a report does.
#[derive(Clone, Copy, Debug)]
pub struct Effort {
    /// Accuracy plan for the summary table.
    pub plan: Plan,
    /// The dense scans (every radius, albedos between every pair of rows, α' to 1).
    pub dense: DensePlan,
    /// Samples per albedo in the chi-square table.
    pub chi_samples: u64,
    /// Samples per histogram panel.
    pub histogram_samples: u64,
    /// Albedo columns × radius rows of the error map.
    pub map: (usize, usize),
    /// Albedos in the ρ_eff plot.
    pub rho_points: usize,
}

impl Effort {
    /// What the issue asks for: thorough plan, 10⁷ chi-square samples, 10⁶ histogram samples.
    pub const FULL: Effort = Effort {
        plan: Plan::THOROUGH,
        dense: DensePlan::SUITE,
        chi_samples: 10_000_000,
        histogram_samples: 1_000_000,
        map: (140, 120),
        rho_points: 160,
    };
    /// A fast smoke run (tests).
    pub const QUICK: Effort = Effort {
        plan: Plan::QUICK,
        dense: DensePlan::QUICK,
        chi_samples: 200_000,
        histogram_samples: 200_000,
        map: (24, 20),
        rho_points: 24,
    };
}

/// Albedos of the chi-square table and the profile plot.
pub const ALBEDOS: [f64; 5] = [0.3, 0.9, 0.99, 0.999, 0.9999];

/// Chi-square bins.
pub const CHI_BINS: usize = 100;

/// What one report found (for summaries across tables).
#[derive(Clone, Debug)]
pub struct Findings {
    /// Table file name.
    pub name: String,
    /// Model name, η and precision, for the summary line.
    pub describe: String,
    /// Worst errors.
    pub errors: Errors,
    /// Worst errors on the dense scans (`None` for Monte Carlo, whose model re-weights its
    /// whole photon run per albedo: a dense scan takes tens of minutes).
    pub dense: Option<Errors>,
    /// Chi-square results at [`ALBEDOS`].
    pub chi: Vec<ChiSquare>,
}

/// The files of one report, by name (`report.md` and the four PNGs), in memory.
pub type Files = Vec<(&'static str, Vec<u8>)>;

/// The first non-finite answer of `t` on a grid of albedos, radii and u (what the report's
/// plots and statistics would otherwise carry into NaN axes or a panic), named.
pub fn first_non_finite(t: &Table<'_>) -> Option<String> {
    let radii = |a: f32| {
        let end = t.r_max(a, R_MAX_QUANTILE) * 4.0;
        (0..=48).map(move |k| end * (k as f32 / 48.0).powi(2))
    };
    for i in 0..=32 {
        let a = i as f32 / 32.0;
        let a = 1.0 - (1.0 - a) * (1.0 - a);
        for (name, v) in [
            ("rho_eff", t.rho_eff(a)),
            ("r_max", t.r_max(a, R_MAX_QUANTILE)),
        ] {
            if !v.is_finite() {
                return Some(format!("{name}(α'={a}) = {v}"));
            }
        }
        for r in radii(a) {
            for (name, v) in [("pdf", t.pdf(a, r)), ("cdf", t.cdf(a, r))] {
                if !v.is_finite() {
                    return Some(format!("{name}(α'={a}, r={r}) = {v}"));
                }
            }
            if r > 0.0 && !t.profile(a, r).is_finite() {
                return Some(format!("profile(α'={a}, r={r}) = {}", t.profile(a, r)));
            }
        }
        for k in 0..=64 {
            let u = (k as f32 / 64.0).min(0.999_999);
            let v = t.sample(a, u);
            if !v.is_finite() {
                return Some(format!("sample(α'={a}, u={u}) = {v}"));
            }
        }
        let x = t.albedo_from_rho_eff(a);
        if !x.is_finite() {
            return Some(format!("albedo_from_rho_eff({a}) = {x}"));
        }
    }
    None
}

/// Computes the report for `bytes` (named `name`): its findings and its files, nothing written
/// yet. A table that does not validate, whose model has no exact counterpart or is outside its
/// valid range, or that answers NaN/∞, is refused here (before the costly part), as is a
/// report whose statistics come out non-finite.
/// Stages one table's report announces to the `progress` callback of [`render_report`].
pub const REPORT_STAGES: u64 = 7;

/// Renders one table's report; `progress(stage)` is called as each of its
/// [`REPORT_STAGES`] stages starts.
pub fn render_report(
    name: &str,
    bytes: &[u8],
    effort: &Effort,
    progress: &dyn Fn(&str),
) -> Result<(Findings, Files), ReportError> {
    let t = Table::from_bytes(bytes).map_err(|source| ReportError::Table {
        name: name.to_string(),
        source,
    })?;
    let spec = spec_from_header(t.header());
    spec.check_range().map_err(|source| ReportError::Range {
        name: name.to_string(),
        source,
    })?;
    if let Some(bad) = first_non_finite(&t) {
        return Err(ReportError::NotFinite {
            name: name.to_string(),
            what: format!("the table answers {bad}"),
        });
    }
    // A Monte Carlo table's model is built once: the noise section below reads its run.
    let mc = (spec.kind == ModelKind::MonteCarlo).then(|| spec.monte_carlo());
    let model: Box<dyn Model> = match &mc {
        Some(m) => Box::new(TotalModel(Box::new(m.clone()))),
        None => spec.build(),
    };
    let png = |c: Canvas| c.png();
    progress("profile plot");
    let profile = png(profile_plot(&t, model.as_ref())?)?;
    progress("error map");
    let map = png(error_map(&t, model.as_ref(), effort.map)?)?;
    progress("histogram");
    let hist = png(histogram(&t, model.as_ref(), effort.histogram_samples)?)?;
    progress("ρ_eff plot");
    let rho = png(rho_plot(&t, model.as_ref(), effort.rho_points)?)?;
    let mut files: Files = vec![
        ("profile.png", profile),
        ("error_map.png", map),
        ("histogram.png", hist),
        ("rho_eff.png", rho),
    ];
    progress("accuracy plan");
    let errors = measure(model.as_ref(), &t, &effort.plan);
    if let Some((line, w)) = errors
        .lines()
        .into_iter()
        .find(|(_, w)| !w.error.is_finite())
    {
        return Err(ReportError::NotFinite {
            name: name.to_string(),
            what: format!(
                "{line} error is {} (at α'={}, r|u={})",
                w.error, w.albedo, w.at
            ),
        });
    }
    // Photon beam diffusion on its fixed-order rules (within 1e-9 of the adaptive model):
    // the adaptive one would take ~15 min per dense scan.
    progress("dense scan");
    let dense = mc
        .is_none()
        .then(|| measure_dense(spec.build_for_bake().as_ref(), &t, &effort.dense));
    progress("χ² of sample");
    // Each albedo its own stream (one shared seed made the rows share their noise).
    let chi: Vec<ChiSquare> = ALBEDOS
        .iter()
        .enumerate()
        .map(|(i, &a)| {
            let seed = 0x5EED_2026 ^ (i as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            chi_square(&t, a as f32, effort.chi_samples, CHI_BINS, seed)
        })
        .collect();
    let h = t.header();
    let describe = format!(
        "{} η={} g={} {}",
        h.model.name(),
        h.eta,
        h.g,
        h.precision.name()
    );
    let findings = Findings {
        name: name.to_string(),
        describe,
        errors,
        dense,
        chi,
    };
    let mut md = markdown(&findings, &t, bytes.len(), effort);
    if let Some(m) = &mc {
        md.push_str(&monte_carlo_noise(&spec, m));
    }
    files.push(("report.md", md.into_bytes()));
    Ok((findings, files))
}

/// The statistical side of a Monte Carlo table: what the errors above (table against its own
/// model, i.e. against the same smoothed run) do not show.
fn monte_carlo_noise(spec: &crate::models::ModelSpec, m: &MonteCarloModel) -> String {
    let photons = 1u64 << spec.mc_photons_log2;
    let run = m.run();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n## Monte Carlo noise\n\nThe errors above compare the table with the function it tabulates: one white run of {photons} photons{} (seeded, so the model is rebuilt exactly), exact single scattering plus smoothed k ≥ 2 tallies. Against the true transport the table also carries the run's statistical error:\n\n- {:.1} collisions per white photon (short walks included); {} walks ({:.2e} of all) stopped at {} collisions — put back analytically (their first-return law and lateral spread), which matters for rows with 1 − α' ≲ 1e-4: at α' = 1 they carry that fraction of ρ_eff.\n",
        if run.short_photons == 0 {
            String::new()
        } else {
            format!(
                " and {} short walks (at most {} collisions, combined with the white run's exits below that count at the variance-minimising weight)",
                run.short_photons, run.short_cap
            )
        },
        run.collisions as f64 / photons as f64,
        run.truncated,
        run.truncated as f64 / photons as f64,
        crate::models::COLLISION_CAP
    );
    let _ = writeln!(
        s,
        "| α' | ρ_eff | standard error | relative | raw k ≥ 2 bin error (energy-weighted rms, bins ≥ 1e-3 of the peak) |\n|---|---|---|---|---|"
    );
    for a in [0.3, 0.9, 0.99, 0.999, 0.9999] {
        let rho = m.rho_eff(a);
        let se = m.rho_eff_stderr(a);
        let noise = m.bin_noise(a);
        let peak = noise.iter().map(|b| b.0).fold(0.0, f64::max);
        let (mut num, mut den) = (0.0, 0.0);
        for &(share, rel) in &noise {
            if share >= 1e-3 * peak {
                num += share * rel * rel;
                den += share;
            }
        }
        let _ = writeln!(
            s,
            "| {a} | {rho:.5} | {se:.2e} | {:.2e} | {:.2e} |",
            se / rho,
            (num / den.max(f64::MIN_POSITIVE)).sqrt()
        );
    }
    let _ = writeln!(
        s,
        "\nThe smoothing (Whittaker–Henderson on the ratio to a smooth reference, λ by the discrepancy principle) cuts the bin error against the truth 1.3–3.5× at 2¹⁷ photons and more at larger runs (estimated against an independent larger run; unit test `smoothing_brings_the_tallies_closer_to_a_larger_run`, and the ignored `table_run_against_an_independent_larger_run` for the default table's run); single scattering, most of the energy at low albedo, is exact."
    );
    s
}

fn markdown(f: &Findings, t: &Table<'_>, size: usize, effort: &Effort) -> String {
    let h = t.header();
    let mut s = String::new();
    let _ = writeln!(s, "# Accuracy report: `{}`\n", f.name);
    let _ = writeln!(
        s,
        "{} — {} albedo rows × {} radial nodes (+{} inverse-CDF nodes), {} ρ_eff inverse entries, {} bytes.\n",
        f.describe, h.n_albedo, h.n_radius, h.n_u, h.n_rho, size
    );
    let _ = writeln!(
        s,
        "Errors against the exact f64 model at off-grid points ({} + {} albedos in [0, 0.9999], {} quantile radii to u = 1 − 1e-6, {} u values):\n",
        effort.plan.albedos, effort.plan.high_albedos, effort.plan.radii, effort.plan.us
    );
    let _ = writeln!(s, "| quantity | worst error | at α' | at r (or u, ρ) |");
    let _ = writeln!(s, "|---|---|---|---|");
    for (line, w) in f.errors.lines() {
        let line = line.replace('|', "\\|");
        let _ = writeln!(
            s,
            "| {line} | {:.3e} | {:.6} | {:.4} |",
            w.error, w.albedo, w.at
        );
    }
    if let Some(dense) = &f.dense {
        let _ = writeln!(
            s,
            "\nDense scans ({} radii per decade from {:e} to r_end; α' = 0 and 1, 1 − α' log-spaced from 1e-12 as absorption fractions and from 2⁻²⁴ as f32 α', {} albedos inside every row interval; {} u from 1e-7 to 1 − 1e-6):\n",
            effort.dense.per_decade,
            effort.dense.r_min,
            effort.dense.per_row_interval,
            effort.dense.us().len()
        );
        let _ = writeln!(
            s,
            "| quantity | worst error | at α' | at 1 − α' | at r (or u, ρ) |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|");
        for (line, w) in dense.lines() {
            let line = line.replace('|', "\\|");
            let _ = writeln!(
                s,
                "| {line} | {:.3e} | {:.9} | {:.2e} | {:.5} |",
                w.error, w.albedo, w.absorption, w.at
            );
        }
    }
    let _ = writeln!(
        s,
        "\nGoodness of fit of `sample` against the table's own `pdf`: {} samples per albedo, {} equal-probability bins (edges from quadrature of pdf), a fixed seed per albedo. The rms discrepancy is √(max(0, χ² − dof)/N), the rms relative error of the bins' sampled mass that the χ² excess implies.\n",
        effort.chi_samples, CHI_BINS
    );
    let _ = writeln!(
        s,
        "| α' | χ² (dof {}) | p-value | rms discrepancy | worst bin z |",
        CHI_BINS - 1
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for c in &f.chi {
        let _ = writeln!(
            s,
            "| {} | {:.1} | {:.2e} | {} | {:+.1} (bin {}) |",
            c.albedo,
            c.statistic,
            c.p_value,
            discrepancy(c),
            c.worst.0,
            c.worst.1
        );
    }
    let _ = writeln!(
        s,
        "\n![profile](profile.png)\n\n![error map](error_map.png)\n\n![histogram](histogram.png)\n\n![rho_eff](rho_eff.png)"
    );
    s
}

/// The rms discrepancy a χ² implies, or "not detectable" when χ² ≤ dof (the sampler's error is
/// below what this many samples can resolve: printing 0.00e0 would claim it is exactly 0).
fn discrepancy(c: &ChiSquare) -> String {
    if c.statistic <= (CHI_BINS - 1) as f64 {
        "not detectable".into()
    } else {
        format!("{:.1e}", c.rms_relative_discrepancy)
    }
}

/// `n` log-spaced values over [lo, hi].
fn logspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1).max(1) as f64))
        .collect()
}

/// (r, table, exact, whether 2πrR ≥ 1e-6 of its peak there).
type CurvePoint = (f64, f64, f64, bool);

/// `profile.png`: [`profile_curves`], drawn by [`profile_panel`] above [`profile_error_panel`].
fn profile_plot(t: &Table<'_>, model: &dyn Model) -> Result<Canvas, ReportError> {
    let curves = profile_curves(t, model);
    let r_hi = curves
        .iter()
        .flat_map(|(_, v)| v.iter().map(|p| p.0))
        .fold(1.0, f64::max);
    let vals = curves
        .iter()
        .flat_map(|(_, v)| v.iter().filter(|p| p.3).map(|p| p.2));
    let (lo, hi) = vals.fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    let (lo, hi) = (lo.max(1e-14) * 0.5, hi * 2.0);
    draw(960, 760, |root| {
        let (upper, lower) = root.split_vertically(470);
        profile_panel(&upper, &curves, r_hi, (lo, hi))?;
        profile_error_panel(&lower, &curves, r_hi)
    })
}

/// Table and exact profile at each of [`ALBEDOS`], 240 log-spaced radii from 1e-3 to 3 r_max.
fn profile_curves(t: &Table<'_>, model: &dyn Model) -> Vec<(f64, Vec<CurvePoint>)> {
    ALBEDOS
        .par_iter()
        .map(|&a| {
            let p = model.at(a);
            let hi = 3.0 * p.r_max(R_MAX_QUANTILE_F64);
            let rs = logspace(1e-3, hi, 240);
            let peak = rs.iter().map(|&r| p.pdf(r)).fold(0.0, f64::max);
            let pts = rs
                .iter()
                .map(|&r| {
                    let tab = f64::from(t.profile(a as f32, r as f32));
                    (r, tab, p.profile(r), p.pdf(r) >= 1e-6 * peak)
                })
                .collect();
            (a, pts)
        })
        .collect()
}

/// R(r) of the table (lines) and the exact model (dots), log-log.
fn profile_panel(
    area: &Area<'_>,
    curves: &[(f64, Vec<CurvePoint>)],
    r_hi: f64,
    (lo, hi): (f64, f64),
) -> Result<(), ReportError> {
    let mut ch = frame(
        area,
        "profile R(r): table (lines) vs exact (dots)",
        22,
        12,
        (34, 70),
    )
    .build_cartesian_2d((1e-3..r_hi).log_scale(), (lo..hi).log_scale())
    .map_err(err)?;
    ch.configure_mesh()
        .x_desc("optical radius r·σ't")
        .y_desc("R(r)")
        .x_label_formatter(&sci)
        .y_label_formatter(&sci)
        .label_style((FAMILY, 14))
        .draw()
        .map_err(err)?;
    for (i, (a, pts)) in curves.iter().enumerate() {
        let col = PALETTE[i % PALETTE.len()];
        ch.draw_series(
            pts.iter()
                .filter(|p| p.3)
                .step_by(6)
                .map(|p| Circle::new((p.0, p.2), 3, BLACK.filled())),
        )
        .map_err(err)?;
        ch.draw_series(LineSeries::new(
            pts.iter().filter(|p| p.3 && p.1 > 0.0).map(|p| (p.0, p.1)),
            col.stroke_width(2),
        ))
        .map_err(err)?
        .label(format!("α' = {a}"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    legend(&mut ch, SeriesLabelPosition::LowerLeft, 15)
}

/// The relative profile error where 2πrR ≥ 1e-6 of its peak (axis to the worst, at most 5 %).
fn profile_error_panel(
    area: &Area<'_>,
    curves: &[(f64, Vec<CurvePoint>)],
    r_hi: f64,
) -> Result<(), ReportError> {
    let worst = curves
        .iter()
        .flat_map(|(_, v)| v.iter().filter(|p| p.3).map(|p| (p.1 / p.2 - 1.0).abs()))
        .fold(1e-4, f64::max)
        .min(0.05);
    let mut ch = frame(
        area,
        "relative error (table − exact)/exact, where 2πrR ≥ 1e-6 of its peak",
        18,
        12,
        (34, 70),
    )
    .build_cartesian_2d((1e-3..r_hi).log_scale(), -worst * 1.1..worst * 1.1)
    .map_err(err)?;
    ch.configure_mesh()
        .x_desc("optical radius r·σ't")
        .x_label_formatter(&sci)
        .y_label_formatter(&|v| format!("{v:.1e}"))
        .label_style((FAMILY, 14))
        .draw()
        .map_err(err)?;
    for (i, (_, pts)) in curves.iter().enumerate() {
        let col = PALETTE[i % PALETTE.len()];
        ch.draw_series(LineSeries::new(
            pts.iter()
                .filter(|p| p.3)
                .map(|p| (p.0, (p.1 / p.2 - 1.0).clamp(-worst * 1.1, worst * 1.1))),
            col.stroke_width(1),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// Colour range of the error map, in log10 |relative error|.
const MAP_RANGE: (f64, f64) = (-6.0, -1.5);

/// `error_map.png`: [`error_cells`] drawn by [`error_cells_panel`], with [`colour_bar`].
fn error_map(
    t: &Table<'_>,
    model: &dyn Model,
    (nx, ny): (usize, usize),
) -> Result<Canvas, ReportError> {
    // Rows: radius in mean free paths on a log scale, from 1e-3 to the longest row's r_end
    // (α' = 1); cells at or beyond a column's own r_end are grey like the far tail.
    let ys = (-3.0f64, f64::from(t.r_end(1.0f32)).log10());
    let cols = error_cells(t, model, (nx, ny), ys);
    draw(960, 560, |root| {
        let (main, bar) = root.split_horizontally(840);
        error_cells_panel(&main, t, &cols, ys)?;
        colour_bar(&bar)
    })
}

/// log10 |relative profile error| at the centres of `nx` albedo columns (on the table's albedo
/// axis, off its rows) × `ny` log-radius rows over `y_lo..y_hi`; `None` where 2πrR < 1e-6 of
/// the column's peak, at or past the column's r_end, or at α' = 0.
fn error_cells(
    t: &Table<'_>,
    model: &dyn Model,
    (nx, ny): (usize, usize),
    (y_lo, y_hi): (f64, f64),
) -> Vec<Vec<Option<f64>>> {
    let axis = t.header().albedo_axis;
    (0..nx)
        .into_par_iter()
        .map(|i| {
            let x = (i as f64 + 0.5) / nx as f64;
            let a = 1.0 - axis.absorption_f64(x);
            let p = model.at(a);
            let r_end = f64::from(t.r_end(a));
            let cells: Vec<(f64, f64)> = (0..ny)
                .map(|j| {
                    let r = 10f64.powf(y_lo + (y_hi - y_lo) * (j as f64 + 0.5) / ny as f64);
                    (r, if r < r_end { p.pdf(r) } else { 0.0 })
                })
                .collect();
            let peak = cells.iter().map(|c| c.1).fold(0.0, f64::max);
            cells
                .iter()
                .map(|&(r, pdf)| {
                    (pdf >= 1e-6 * peak && pdf > 0.0 && a > 0.0).then(|| {
                        let exact = p.profile(r);
                        let tab = f64::from(t.profile(a, r as f32));
                        ((tab - exact) / exact).abs().max(1e-12).log10()
                    })
                })
                .collect()
        })
        .collect()
}

/// The error map's cells over albedo (on the table's axis) × log radius.
fn error_cells_panel(
    area: &Area<'_>,
    t: &Table<'_>,
    cols: &[Vec<Option<f64>>],
    (y_lo, y_hi): (f64, f64),
) -> Result<(), ReportError> {
    let axis = t.header().albedo_axis;
    let (vmin, vmax) = MAP_RANGE;
    let fmt_a = |x: &f64| {
        let absorption = axis.absorption_f64(*x);
        if absorption < 1e-3 {
            format!("1−α'={absorption:.0e}")
        } else {
            format!("{:.3}", 1.0 - absorption)
        }
    };
    let mut ch = frame(
        area,
        "log10 |relative profile error| over albedo × radius (grey: 2πrR < 1e-6 peak or r ≥ r_end)",
        18,
        12,
        (40, 60),
    )
    .build_cartesian_2d(0.0..1.0f64, y_lo..y_hi)
    .map_err(err)?;
    let fmt_r = |y: &f64| format!("{:.0e}", 10f64.powf(*y));
    ch.configure_mesh()
        .disable_mesh()
        .x_desc("albedo α' (on the table's albedo axis: every decade of 1 − α' its share)")
        .y_desc("radius r·σ't (mean free paths, log scale)")
        .x_label_formatter(&fmt_a)
        .y_label_formatter(&fmt_r)
        .x_labels(8)
        .label_style((FAMILY, 13))
        .draw()
        .map_err(err)?;
    let (nx, ny) = (cols.len(), cols.first().map_or(0, Vec::len));
    let (dx, dy) = (1.0 / nx as f64, (y_hi - y_lo) / ny as f64);
    ch.draw_series(cols.iter().enumerate().flat_map(|(i, col)| {
        col.iter().enumerate().map(move |(j, v)| {
            let colour = match v {
                Some(v) => ramp((v - vmin) / (vmax - vmin)),
                None => RGBColor(200, 200, 200),
            };
            let (x0, y0) = (i as f64 * dx, y_lo + j as f64 * dy);
            Rectangle::new([(x0, y0), (x0 + dx, y0 + dy)], colour.filled())
        })
    }))
    .map_err(err)?;
    Ok(())
}

/// The error map's colour bar over [`MAP_RANGE`].
fn colour_bar(area: &Area<'_>) -> Result<(), ReportError> {
    let (vmin, vmax) = MAP_RANGE;
    let mut cb = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(52)
        .margin_right(10)
        .y_label_area_size(46)
        .build_cartesian_2d(0.0..1.0f64, vmin..vmax)
        .map_err(err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&|v| format!("10^{v:.1}"))
        .label_style((FAMILY, 12))
        .draw()
        .map_err(err)?;
    let steps = 100;
    cb.draw_series((0..steps).map(|k| {
        let v0 = vmin + (vmax - vmin) * k as f64 / steps as f64;
        let v1 = vmin + (vmax - vmin) * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, v0), (1.0, v1)],
            ramp(k as f64 / steps as f64).filled(),
        )
    }))
    .map_err(err)?;
    Ok(())
}

/// One histogram panel: the albedo, the radius range (u from 1e-4 to 0.9999), the histogram
/// bins (r₀, r₁, density per ln r) and the curves (r, r·table pdf, r·exact pdf).
struct HistogramPanel {
    albedo: f64,
    lo: f64,
    hi: f64,
    bins: Vec<(f64, f64, f64)>,
    curve: Vec<(f64, f64, f64)>,
}

/// `histogram.png`: `samples` table samples at three albedos ([`histogram_data`]) against the
/// table's and the exact pdf, one [`histogram_panel`] each.
fn histogram(t: &Table<'_>, model: &dyn Model, samples: u64) -> Result<Canvas, ReportError> {
    let albedos = [0.5f64, 0.99, 0.9999];
    let panels: Vec<HistogramPanel> = albedos
        .par_iter()
        .map(|&a| histogram_data(t, model, a, samples))
        .collect();
    draw(1260, 440, |root| {
        let areas = root.split_evenly((1, 3));
        for (area, panel) in areas.iter().zip(&panels) {
            histogram_panel(area, panel, samples)?;
        }
        Ok(())
    })
}

/// 60 log-radius bins of `samples` table samples at α' = `a` (its own random stream), and the
/// pdfs on 200 log-spaced radii.
fn histogram_data(t: &Table<'_>, model: &dyn Model, a: f64, samples: u64) -> HistogramPanel {
    let af = a as f32;
    let p = model.at(a);
    let (lo, hi) = (
        f64::from(t.sample(af, 1e-4)).max(1e-6),
        f64::from(t.sample(af, 0.9999)),
    );
    let bins = 60;
    let (llo, lhi) = (lo.ln(), hi.ln());
    let width = (lhi - llo) / bins as f64;
    let mut counts = vec![0u64; bins];
    let mut rng = SplitMix(0xB1A5 ^ a.to_bits());
    for _ in 0..samples {
        let r = f64::from(t.sample(af, rng.next_f32()));
        let k = ((r.ln() - llo) / width).floor();
        if k >= 0.0 && (k as usize) < bins {
            counts[k as usize] += 1;
        }
    }
    // Density per unit ln r: r·pdf(r).
    let hist: Vec<(f64, f64, f64)> = counts
        .iter()
        .enumerate()
        .map(|(k, &n)| {
            let x0 = llo + k as f64 * width;
            (
                x0.exp(),
                (x0 + width).exp(),
                n as f64 / (samples as f64 * width),
            )
        })
        .collect();
    let curve: Vec<(f64, f64, f64)> = logspace(lo, hi, 200)
        .into_iter()
        .map(|r| (r, r * f64::from(t.pdf(af, r as f32)), r * p.pdf(r)))
        .collect();
    HistogramPanel {
        albedo: a,
        lo,
        hi,
        bins: hist,
        curve,
    }
}

/// One albedo's histogram with the table's and the exact pdf.
fn histogram_panel(area: &Area<'_>, h: &HistogramPanel, samples: u64) -> Result<(), ReportError> {
    let top = h.bins.iter().map(|b| b.2).fold(0.0, f64::max) * 1.15;
    let mut ch = frame(
        area,
        format!("α' = {}: {samples} samples", h.albedo),
        18,
        10,
        (34, 56),
    )
    .build_cartesian_2d((h.lo..h.hi).log_scale(), 0.0..top)
    .map_err(err)?;
    ch.configure_mesh()
        .x_desc("r·σ't")
        .y_desc("density per ln r")
        .x_label_formatter(&sci)
        .y_label_formatter(&|v| format!("{v:.2}"))
        .label_style((FAMILY, 12))
        .draw()
        .map_err(err)?;
    ch.draw_series(h.bins.iter().map(|&(x0, x1, v)| {
        Rectangle::new([(x0, 0.0), (x1, v)], RGBColor(160, 190, 230).filled())
    }))
    .map_err(err)?
    .label("table sample (histogram)")
    .legend(|(x, y)| {
        Rectangle::new(
            [(x, y - 5), (x + 18, y + 5)],
            RGBColor(160, 190, 230).filled(),
        )
    });
    ch.draw_series(LineSeries::new(
        h.curve.iter().map(|c| (c.0, c.1)),
        PALETTE[1].stroke_width(2),
    ))
    .map_err(err)?
    .label("table pdf")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], PALETTE[1].stroke_width(2)));
    ch.draw_series(LineSeries::new(
        h.curve.iter().map(|c| (c.0, c.2)),
        BLACK.stroke_width(1),
    ))
    .map_err(err)?
    .label("exact pdf")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(1)));
    legend(&mut ch, SeriesLabelPosition::UpperLeft, 12)
}

/// (1 − α', exact ρ_eff, table ρ_eff, |albedo_from_rho_eff(exact) − α'|).
type RhoPoint = (f64, f64, f64, f64);

/// `rho_eff.png`: [`rho_points`] drawn by [`rho_panel`] above [`rho_error_panel`].
fn rho_plot(t: &Table<'_>, model: &dyn Model, n: usize) -> Result<Canvas, ReportError> {
    let pts = rho_points(t, model, n);
    draw(960, 720, |root| {
        let (upper, lower) = root.split_vertically(380);
        rho_panel(&upper, &pts)?;
        rho_error_panel(&lower, &pts)
    })
}

/// ρ_eff of the table and the model, and the inversion round trip, at `n` values of 1 − α'
/// log-spaced from 1e-5 to 1 (α' from 0.99999 down to 0).
fn rho_points(t: &Table<'_>, model: &dyn Model, n: usize) -> Vec<RhoPoint> {
    logspace(1e-5, 1.0, n)
        .into_par_iter()
        .map(|x| {
            let a = 1.0 - x;
            let exact = model.rho_eff(a);
            let tab = f64::from(t.rho_eff(a as f32));
            let back = f64::from(t.albedo_from_rho_eff(exact as f32));
            (x, exact, tab, (back - a).abs())
        })
        .collect()
}

/// ρ_eff of the table (line) and the exact model (dots) over 1 − α'.
fn rho_panel(area: &Area<'_>, pts: &[RhoPoint]) -> Result<(), ReportError> {
    let top = pts.iter().map(|p| p.1.max(p.2)).fold(0.0, f64::max) * 1.05;
    let mut ch = frame(
        area,
        "effective albedo ρ_eff(α'): table (line) vs exact (dots)",
        20,
        12,
        (34, 60),
    )
    .build_cartesian_2d((1e-5..1.0f64).log_scale(), 0.0..top)
    .map_err(err)?;
    ch.configure_mesh()
        .x_desc("1 − α'")
        .y_desc("ρ_eff")
        .x_label_formatter(&sci)
        .label_style((FAMILY, 14))
        .draw()
        .map_err(err)?;
    ch.draw_series(LineSeries::new(
        pts.iter().map(|p| (p.0, p.2)),
        PALETTE[0].stroke_width(2),
    ))
    .map_err(err)?;
    ch.draw_series(
        pts.iter()
            .step_by(4)
            .map(|p| Circle::new((p.0, p.1), 3, BLACK.filled())),
    )
    .map_err(err)?;
    Ok(())
}

/// |ρ_eff table − exact| and the inversion's |Δα'| against the target (dashed).
fn rho_error_panel(area: &Area<'_>, pts: &[RhoPoint]) -> Result<(), ReportError> {
    let errs = pts.iter().flat_map(|p| [(p.2 - p.1).abs(), p.3]);
    let lo = errs
        .clone()
        .filter(|&e| e > 0.0)
        .fold(1e-5, f64::min)
        .max(1e-10)
        * 0.5;
    let target = Targets::DEFAULT_TABLE.rho_eff;
    // The axis reaches at least 1.5 × the target (3e-4).
    let hi = errs.fold(3e-4, f64::max) * 2.0;
    let mut ch = frame(
        area,
        format!("absolute errors (target {target:.0e}, dashed)"),
        18,
        12,
        (34, 60),
    )
    .build_cartesian_2d((1e-5..1.0f64).log_scale(), (lo..hi).log_scale())
    .map_err(err)?;
    ch.configure_mesh()
        .x_desc("1 − α'")
        .x_label_formatter(&sci)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style((FAMILY, 14))
        .draw()
        .map_err(err)?;
    ch.draw_series(LineSeries::new(
        pts.iter().map(|p| (p.0, (p.2 - p.1).abs().max(lo))),
        PALETTE[0].stroke_width(2),
    ))
    .map_err(err)?
    .label("|ρ_eff table − exact|")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], PALETTE[0].stroke_width(2)));
    ch.draw_series(LineSeries::new(
        pts.iter().map(|p| (p.0, p.3.max(lo))),
        PALETTE[1].stroke_width(2),
    ))
    .map_err(err)?
    .label("|albedo_from_rho_eff(ρ_exact(α')) − α'|")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], PALETTE[1].stroke_width(2)));
    ch.draw_series(DashedLineSeries::new(
        [(1e-5, target), (1.0, target)],
        8,
        6,
        BLACK.stroke_width(1),
    ))
    .map_err(err)?;
    legend(&mut ch, SeriesLabelPosition::UpperLeft, 14)
}

/// One line per table for a cross-table summary (Markdown table rows): the quantile plan, then
/// the dense scans.
pub fn summary(findings: &[Findings], single: bool) -> String {
    let mut s = String::new();
    summary_quantiles(findings, single, &mut s);
    let _ = writeln!(
        s,
        "\nDense scans (every radius from 1e-5 to r_end at 64 per decade, albedos between every pair of rows, α' up to 1 and 1 − α' down to 1e-12; worst error, then where):\n"
    );
    let _ = writeln!(
        s,
        "| table | profile ≥1e-3 peak | profile ≥1e-6 peak | cdf | sample | sample u > 0.999 | ρ_eff | inversion | r_max |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for f in findings {
        let Some(e) = &f.dense else { continue };
        let cell = |w: &crate::accuracy::Worst| {
            format!("{:.2e} (1−α'={:.0e}, {:.3})", w.error, w.absorption, w.at)
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            f.name,
            cell(&e.profile_core),
            cell(&e.profile_tail),
            cell(&e.cdf),
            cell(&e.sample),
            cell(&e.sample_top),
            cell(&e.rho_eff),
            cell(&e.albedo_roundtrip),
            cell(&e.r_max)
        );
    }
    s
}

/// `single`: the one table's report is DIR/report.md itself (the links point there), else
/// DIR/<name>/report.md.
fn summary_quantiles(findings: &[Findings], single: bool, s: &mut String) {
    let _ = writeln!(
        s,
        "| table | model | profile ≥1e-3 peak | profile ≥1e-6 peak | pdf ≥1e-3 peak | sample | ρ_eff | inversion | r_max | χ² rms discrepancy (worst α') |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for f in findings {
        let e = &f.errors;
        let worst_chi = f.chi.iter().max_by(|a, b| {
            a.rms_relative_discrepancy
                .total_cmp(&b.rms_relative_discrepancy)
        });
        let chi = worst_chi.map_or("–".into(), |c| {
            format!("{} (α'={})", discrepancy(c), c.albedo)
        });
        let _ = writeln!(
            s,
            "| [{}]({}) | {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.1e} | {:.1e} | {:.1e} | {} |",
            f.name,
            if single {
                "report.md".to_string()
            } else {
                format!("{}/report.md", f.name.trim_end_matches(".bssrdf"))
            },
            f.describe,
            e.profile_core.error,
            e.profile_tail.error,
            e.pdf_core.error,
            e.sample.error,
            e.rho_eff.error,
            e.albedo_roundtrip.error,
            e.r_max.error,
            chi
        );
    }
}
