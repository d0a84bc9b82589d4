//! `bake` and `export`: tabulate a model (or re-encode an archive) and write the table
//! atomically, then report its size and measured errors.

use clap::Args;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::PathBuf;

use super::error::BadValue;
use super::output::OutputSet;
use super::{CliError, ModelArgs};
use crate::accuracy::{Plan, measure_with_progress};
use crate::bake::{BakeSpec, GridSpec, Master, bake, bake_model};
use crate::models::{Model, ModelKind, MonteCarloModel, TotalModel, WHITE_RUN_SEED};
use bssrdf_runtime::{Precision, Table};

/// Payload precision on the command line.
fn parse_precision(s: &str) -> Result<Precision, String> {
    match s {
        "f16" => Ok(Precision::F16),
        "f32" => Ok(Precision::F32),
        _ => Err("expected f16 or f32".into()),
    }
}

fn parse_axis(s: &str) -> Result<u16, String> {
    let n: u16 = s.parse().map_err(|_| "not an integer".to_string())?;
    if (4..=bssrdf_runtime::format::MAX_AXIS).contains(&n) {
        Ok(n)
    } else {
        Err(format!(
            "must be in 4..={}",
            bssrdf_runtime::format::MAX_AXIS
        ))
    }
}

/// Output options shared by `bake` and `export`.
#[derive(Args, Debug, Clone)]
pub struct OutputArgs {
    /// Payload precision of the grids: f16 (default) or f32.
    #[arg(long, default_value = "f16", value_parser = parse_precision)]
    pub precision: Precision,
    /// The table file to write.
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Also write the table as OpenEXR (the runtime's R, pdf, cdf and radius_of_u on axes stated in
    /// its header, and the raw grids; README, "The EXR twin").
    #[arg(long)]
    pub exr: Option<PathBuf>,
    /// Don't measure the written table against the exact model.
    #[arg(long)]
    pub no_check: bool,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// `bake` arguments.
#[derive(Args, Debug)]
pub struct BakeArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Albedo rows.
    #[arg(long, default_value_t = GridSpec::default().n_albedo, value_parser = parse_axis, allow_hyphen_values = true)]
    pub albedo_rows: u16,
    /// Radial nodes per row (profile and CDF).
    #[arg(long, default_value_t = GridSpec::default().n_radius, value_parser = parse_axis, allow_hyphen_values = true)]
    pub radius_nodes: u16,
    /// Inverse-CDF nodes per row.
    #[arg(long, default_value_t = GridSpec::default().n_u, value_parser = parse_axis, allow_hyphen_values = true)]
    pub u_nodes: u16,
    /// Entries of the effective-albedo inverse.
    #[arg(long, default_value_t = GridSpec::default().n_rho, value_parser = parse_axis, allow_hyphen_values = true)]
    pub rho_nodes: u16,
    /// Also write the f64 master grid and bake spec (bincode) for `export`.
    #[arg(long)]
    pub archive: Option<PathBuf>,
    /// Worker threads (default: all cores, at most 1024); the output is identical for any count.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024), allow_hyphen_values = true)]
    pub threads: Option<u16>,
    /// Monte Carlo: choose the photons (a power of two) so that the relative standard error
    /// of ρ_eff is at most this on every albedo row (sized by a 2¹⁴-photon pilot run).
    #[arg(long, conflicts_with = "mc_photons_log2", value_parser = super::args::finite, allow_hyphen_values = true)]
    pub mc_target_rel_stderr: Option<f64>,
    /// Monte Carlo: simulate only shard K of N (K = 0 … N − 1; chunk c of the white run is
    /// shard c mod N) and write its partial tallies to -o; `merge` sums a complete set into
    /// the table this bake would write without --shard, byte for byte.
    #[arg(long, value_name = "K/N", value_parser = super::shard::parse_shard, allow_hyphen_values = true)]
    pub shard: Option<super::shard::Shard>,
    /// Output options.
    #[command(flatten)]
    pub out: OutputArgs,
}

/// log₂ of the photons that bring the largest relative standard error of ρ_eff over the rows
/// of `grid` to `target`, from a pilot run (the error falls like 1/√photons); at least 12,
/// `Err(needed log₂)` above 34 (the `--mc-photons-log2` cap).
fn photons_log2_for(
    spec: &crate::models::ModelSpec,
    grid: &GridSpec,
    target: f64,
) -> Result<u8, f64> {
    const PILOT: u8 = 14;
    let pilot = MonteCarloModel::with_plan(
        spec.eta,
        spec.g,
        spec.mc_plan_with(1 << PILOT),
        WHITE_RUN_SEED,
        &|_| {},
    );
    let worst = (0..usize::from(grid.n_albedo))
        .map(|i| grid.row_albedo(i))
        .filter(|&a| a > 0.0)
        .map(|a| pilot.rho_eff_stderr(a) / pilot.rho_eff(a).max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max);
    let needed = ((worst / target).powi(2) * f64::from(1u32 << PILOT))
        .max(1.0)
        .log2()
        .ceil();
    if needed > 34.0 || needed.is_nan() {
        Err(needed)
    } else {
        Ok((needed as i64).clamp(12, 34) as u8)
    }
}

/// The model of a Monte Carlo bake, its white run simulated under a photons/s progress bar; the
/// bake, its noise summary and its accuracy check all use this one value.
fn run_white(spec: &crate::models::ModelSpec, quiet: bool) -> MonteCarloModel {
    use std::io::IsTerminal;
    let plan = spec.mc_plan();
    let bar = if quiet || !std::io::stderr().is_terminal() {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(plan.photons + plan.short);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "white run [{bar:40}] {human_pos}/{human_len} photons, {per_sec}, eta {eta}",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b
    };
    let m = MonteCarloModel::with_plan(spec.eta, spec.g, plan, WHITE_RUN_SEED, &|n| bar.inc(n));
    bar.finish_and_clear();
    m
}

/// One row's noise: ρ_eff's relative standard error, the profile's at floors 1e-3 and 1e-6.
type RowNoise = (f64, [f64; 2]);

/// The Monte Carlo run's own noise over the table's rows with α' > 0, one line for stderr:
/// the worst relative standard error of ρ_eff, and of the raw profile bins holding ≥ 1e-3 and
/// ≥ 1e-6 of the row's densest bin ([`MonteCarloModel::profile_noise`]), with where.
pub(crate) fn mc_noise(m: &MonteCarloModel, grid: &GridSpec) -> String {
    let rows: Vec<f64> = (0..usize::from(grid.n_albedo))
        .map(|i| grid.row_albedo(i))
        .filter(|&a| a > 0.0)
        .collect();
    // One pass over the run per row (both floors share its tally), rows in parallel: at the
    // g = 0.8 tables' budget each row's tally reads ≈ 2.7e7 exits. Collected in row order, so
    // the worst (the first strict maximum) is the same for any thread count.
    let per_row: Vec<RowNoise> = rows
        .par_iter()
        .map(|&a| {
            let rho = m.rho_eff_stderr(a) / m.rho_eff(a).max(f64::MIN_POSITIVE);
            (rho, m.profile_noises(a, [1e-3, 1e-6]))
        })
        .collect();
    let worst = |f: &dyn Fn(&RowNoise) -> f64| {
        per_row
            .iter()
            .zip(&rows)
            .map(|(v, &a)| (f(v), a))
            .fold((0.0, 0.0), |w, x| if x.0 > w.0 { x } else { w })
    };
    let rho = worst(&|v| v.0);
    let core = worst(&|v| v.1[0]);
    let tail = worst(&|v| v.1[1]);
    format!(
        "mc noise of the run itself (worst over {} rows): rho_eff rel. stderr {:.2e} (α'={:.6}); \
         profile bins >= 1e-3 of peak {:.2e} (α'={:.6}), >= 1e-6 of peak {:.2e} (α'={:.6})",
        rows.len(),
        rho.0,
        rho.1,
        core.0,
        core.1,
        tail.0,
        tail.1
    )
}

/// `export` arguments.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// An archive written by `bake --archive`.
    pub archive: PathBuf,
    /// Output options.
    #[command(flatten)]
    pub out: OutputArgs,
}

/// The bake's progress bar (hidden when `quiet` or stderr is not a terminal).
pub(crate) fn progress(total: u64, quiet: bool) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{msg} [{bar:40}] {pos}/{len} {elapsed_precise} eta {eta}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Runs `bake`.
pub fn run_bake(a: &BakeArgs) -> Result<(), CliError> {
    let model = a.model.spec()?;
    let mut spec = BakeSpec {
        model,
        grid: GridSpec {
            n_albedo: a.albedo_rows,
            n_radius: a.radius_nodes,
            n_u: a.u_nodes,
            n_rho: a.rho_nodes,
            ..GridSpec::for_spec(&model)
        },
    };
    if let Some(target) = a.mc_target_rel_stderr {
        if spec.model.kind != ModelKind::MonteCarlo {
            return Err(CliError::Usage(
                "--mc-target-rel-stderr needs --model mc".into(),
            ));
        }
        if !(target > 0.0 && target < 1.0) {
            return Err(BadValue::new(
                "--mc-target-rel-stderr",
                crate::models::show_number(target),
                "must be in (0, 1)",
            )
            .into());
        }
        spec.model.mc_photons_log2 =
            photons_log2_for(&spec.model, &spec.grid, target).map_err(|k| {
                BadValue::new(
                    "--mc-target-rel-stderr",
                    crate::models::show_number(target),
                    format!("needs 2^{k} photons, more than the cap 2^34"),
                )
            })?;
        eprintln!(
            "mc: 2^{} photons for a relative standard error of rho_eff <= {target}",
            spec.model.mc_photons_log2
        );
    }
    if let Some(shard) = a.shard {
        for (option, given) in [
            ("--exr", a.out.exr.is_some()),
            ("--archive", a.archive.is_some()),
        ] {
            if given {
                return Err(CliError::Usage(format!(
                    "--shard writes a tally to -o; {option} belongs to `merge` (the table is made there)"
                )));
            }
        }
        return super::shard::run_shard(
            &spec,
            shard,
            a.out.precision,
            &a.out.output,
            a.threads,
            a.out.quiet,
        );
    }
    let outputs = reserve(&a.out, a.archive.as_deref(), &[])?;
    let started = std::time::Instant::now();
    let run = || {
        // What `build_for_bake` returns, built once: its answers total like every model's.
        let mc = (spec.model.kind == ModelKind::MonteCarlo).then(|| {
            let m = run_white(&spec.model, a.out.quiet);
            (TotalModel(Box::new(m.clone())), m)
        });
        let bar = progress(Master::work(&spec), a.out.quiet);
        bar.set_message(format!("baking {}", spec.model.kind.name()));
        let m = match &mc {
            Some((model, _)) => bake_model(&spec, model, &|| bar.inc(1)),
            None => bake(&spec, &|| bar.inc(1)),
        };
        bar.finish_and_clear();
        (m, mc)
    };
    let (master, mc) = match a.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build()
            .map_err(|e| CliError::Io(e.to_string()))?
            .install(run),
        None => run(),
    };
    let elapsed = started.elapsed();
    let archive = match &a.archive {
        Some(_) => Some(
            bincode::serde::encode_to_vec(&master, bincode::config::standard())
                .map_err(|e| CliError::Io(format!("archive: {e}")))?,
        ),
        None => None,
    };
    eprintln!("baked {} in {:.2?}", spec.model.kind.name(), elapsed);
    if let Some((_, m)) = &mc {
        eprintln!("{}", mc_noise(m, &spec.grid));
    }
    emit(
        &master,
        &a.out,
        outputs,
        archive,
        mc.as_ref().map(|(m, _)| m as &dyn Model),
    )
}

/// Checks and reserves the table (`-o`), `--exr` and `--archive` outputs, in that order.
fn reserve(
    out: &OutputArgs,
    archive: Option<&std::path::Path>,
    inputs: &[&std::path::Path],
) -> Result<OutputSet, CliError> {
    let mut list: Vec<(&str, &std::path::Path)> = vec![("-o", out.output.as_path())];
    if let Some(e) = &out.exr {
        list.push(("--exr", e.as_path()));
    }
    if let Some(p) = archive {
        list.push(("--archive", p));
    }
    OutputSet::reserve(&list, inputs)
}

/// Runs `export`.
pub fn run_export(a: &ExportArgs) -> Result<(), CliError> {
    let outputs = reserve(&a.out, None, &[a.archive.as_path()])?;
    let bytes = super::input::read_capped(
        &a.archive,
        super::limits::max_archive_bytes(),
        "bake archive",
    )?;
    let (master, _): (Master, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).map_err(|e| {
            CliError::Usage(format!(
                "{} is not a bake archive: {e}",
                a.archive.display()
            ))
        })?;
    check_archive(&master, a.out.precision)
        .map_err(|e| CliError::Usage(format!("{}: {e}", a.archive.display())))?;
    emit(&master, &a.out, outputs, None, None)
}

/// Whether a decoded archive is one the baker could have written: axes in range, every
/// section the length its grid implies, every value finite, a model spec inside its range, and
/// an encoding the runtime accepts.
fn check_archive(m: &Master, precision: Precision) -> Result<(), String> {
    let g = &m.spec.grid;
    let axis = 4..=bssrdf_runtime::format::MAX_AXIS;
    for (name, n) in [
        ("albedo rows", g.n_albedo),
        ("radius nodes", g.n_radius),
        ("u nodes", g.n_u),
        ("rho nodes", g.n_rho),
    ] {
        if !axis.contains(&n) {
            return Err(format!("{name} {n} outside {axis:?}"));
        }
    }
    let (na, nr, nu) = (
        usize::from(g.n_albedo),
        usize::from(g.n_radius),
        usize::from(g.n_u),
    );
    for (name, len, want) in [
        (
            "rows",
            m.rows.len(),
            na * bssrdf_runtime::format::ROW_FIELDS,
        ),
        (
            "inverse_albedo",
            m.inverse_albedo.len(),
            usize::from(g.n_rho),
        ),
        ("profile", m.profile.len(), na * nr),
        ("forward", m.forward.len(), na * nr),
        ("inverse", m.inverse.len(), na * nu),
    ] {
        if len != want {
            return Err(format!(
                "inconsistent archive: {name} has {len} values, the grid needs {want}"
            ));
        }
    }
    let all = [
        &m.rows,
        &m.inverse_albedo,
        &m.profile,
        &m.forward,
        &m.inverse,
    ];
    if !m.rho_max.is_finite() || all.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
        return Err("the archive holds non-finite values".into());
    }
    m.spec.model.check_range().map_err(|e| e.to_string())?;
    Table::from_bytes(&m.encode(precision))
        .map(|_| ())
        .map_err(|e| format!("encodes to an invalid table: {e}"))
}

/// Encodes, writes every output of `outputs` together (table, EXR, archive) and reports; the
/// check measures the table against `model`, or against the model its spec builds.
pub(crate) fn emit(
    master: &Master,
    out: &OutputArgs,
    outputs: OutputSet,
    archive: Option<Vec<u8>>,
    model: Option<&dyn Model>,
) -> Result<(), CliError> {
    let bytes = master.encode(out.precision);
    let table = Table::from_bytes(&bytes)
        .map_err(|e| CliError::Io(format!("internal error, baked table invalid: {e}")))?;
    let image = match &out.exr {
        Some(_) => Some(
            crate::exr_export::encode(&table)
                .map_err(|e| CliError::Io(format!("internal error, {e}")))?,
        ),
        None => None,
    };
    let mut contents: Vec<&[u8]> = vec![&bytes];
    contents.extend(image.as_deref());
    contents.extend(archive.as_deref());
    outputs.commit(&contents)?;
    let mut text = String::new();
    let h = table.header();
    let _ = writeln!(
        text,
        "wrote {} ({} bytes = {:.1} KiB): {} η={} g={} {} grid {}×{} (+{} inverse), {} ρ_eff inverse",
        out.output.display(),
        bytes.len(),
        bytes.len() as f64 / 1024.0,
        h.model.name(),
        h.eta,
        h.g,
        h.precision.name(),
        h.n_albedo,
        h.n_radius,
        h.n_u,
        h.n_rho
    );
    if !out.no_check {
        let built;
        let model = match model {
            Some(m) => m,
            None => {
                built = master.spec.model.build();
                built.as_ref()
            }
        };
        // Minutes for photon beam diffusion's adaptive model: show it on a terminal.
        let plan = Plan::QUICK;
        let bar = progress(plan.albedo_points().len() as u64, out.quiet);
        bar.set_message("checking against the exact model (albedos)");
        let e = measure_with_progress(model, &table, &plan, &|n| bar.inc(n));
        bar.finish_and_clear();
        let _ = writeln!(
            text,
            "errors against the exact model at off-grid points (α' ∈ [0, 0.9999]):"
        );
        for (name, w) in e.lines() {
            let _ = writeln!(
                text,
                "  {name:28} {:10.3e}   (worst at α'={:.6}, r|u={:.4})",
                w.error, w.albedo, w.at
            );
        }
    }
    super::stdout(&text)?;
    Ok(())
}
