//! The `bssrdf-bake` command line.

pub mod answer;
pub mod args;
pub mod bake;
pub mod error;
pub mod exact;
pub mod input;
pub mod limits;
pub mod lock;
pub mod material;
pub mod mc;
pub mod output;
pub mod report_cmd;
pub mod shard;
pub mod signals;
pub mod table_cmds;

pub use error::CliError;

use clap::{Args, Parser, Subcommand};
use std::io::Write;

use crate::models::{BurleyFit, ModelKind, ModelSpec};
use answer::Query;
use args::finite;

/// What `--help` says about exit codes and valid ranges (the README's rule).
pub const AFTER_HELP: &str = "\
Exit codes: 0 when every output is complete and every answer finite; 2 for anything given \
wrong (a bad option or value, a value outside the model's range, a missing, unreadable or \
invalid input file, an output that cannot be written or aliases an input or another output, \
a non-finite answer: JSON null is never success); 1 for an I/O failure that could not be \
foreseen, or outputs locked by another running bake; 130 when stopped by SIGINT/SIGTERM \
(temporaries removed, nothing replaced).

Valid ranges (checked before any work): dipole eta [0.3, 3.5]; better-dipole and burley eta \
[0.01, 100]; pbd eta [0.5, 3.5], g [-0.95, 0.95] and rho_eff(albedo 1) <= 1.1; mc eta \
[0.5, 3.5], g [-0.9, 0.9]; g of the other models is only recorded: [-0.9999, 0.9999]. \
exact --model mc: at most 2^34 photons (--photons, or what --target-stderr needs) and 2^37 \
collisions (about 35 min on 2 cores; measured on a pilot of the white run, at most 16384 photons). \
Input tables are read up to the largest legal table (201 MB); --stdin lines up to 64 KiB. \
-o through a symlink replaces the file it points to.";

/// Bakes and queries BSSRDF lookup tables; evaluates the exact diffusion models.
#[derive(Parser, Debug)]
#[command(name = "bssrdf-bake", version, about, after_help = AFTER_HELP)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Print the exact model's values (f64) for one query or a JSON Lines batch.
    #[command(after_help = AFTER_HELP)]
    Exact(ExactArgs),
    /// Tabulate a model into a table file (and optionally EXR and an f64 archive).
    #[command(after_help = AFTER_HELP)]
    Bake(bake::BakeArgs),
    /// Assemble the shard tallies of a `bake --model mc --shard K/N` run into the table (and
    /// EXR) the unsharded bake writes, byte for byte.
    #[command(after_help = AFTER_HELP)]
    Merge(shard::MergeArgs),
    /// Re-encode a `bake --archive` file without evaluating the model again.
    #[command(after_help = AFTER_HELP)]
    Export(bake::ExportArgs),
    /// Print a table's header, axes, size and checksum status.
    #[command(after_help = AFTER_HELP)]
    Inspect(table_cmds::InspectArgs),
    /// Answer queries from a table (same keys and batch interface as `exact`).
    #[command(after_help = AFTER_HELP)]
    Query(table_cmds::QueryCmdArgs),
    /// Write accuracy reports (Markdown + PNG plots) of tables against their exact models.
    #[command(after_help = AFTER_HELP)]
    Report(report_cmd::ReportArgs),
}

/// η when neither `--eta` nor a material gives one.
pub const DEFAULT_ETA: f64 = 1.33;

/// The model and its parameters.
#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Model: dipole, better-dipole, pbd, burley, or mc (Monte Carlo transport).
    #[arg(long, value_parser = parse_model)]
    pub model: ModelKind,
    /// Monte Carlo: log₂ of the photons of the white run behind every albedo, 12..=34
    /// [default: 20]; the white run costs ≈ 27 s × 2^(K − 20) on 2 cores.
    #[arg(long, value_parser = clap::value_parser!(u8).range(12..=34), allow_hyphen_values = true)]
    pub mc_photons_log2: Option<u8>,
    /// Monte Carlo: also walk 2^S short walks (at most 256 collisions each) per photon of the
    /// white run, S = 0 (none), 2, 4 or 6; exits after < 256 collisions are then averaged over
    /// both. At forward scattering this takes most of the noise out of every row but α' → 1 for
    /// a fraction of the white run's cost (at g = 0.8, S = 4 costs ≈ 0.5× the white run and
    /// acts like 17× its photons there).
    #[arg(long, default_value_t = 0, value_parser = parse_short_log2)]
    pub mc_short_log2: u8,
    /// Relative index of refraction η = n_inside/n_outside [default: 1.33, or the --material's];
    /// each model's valid range is listed below.
    #[arg(long, value_parser = finite, allow_hyphen_values = true)]
    pub eta: Option<f64>,
    /// Henyey–Greenstein anisotropy (PBD single scattering, Monte Carlo; recorded only by the
    /// other models); each model's valid range is listed below.
    #[arg(long, default_value_t = 0.0, value_parser = finite, allow_hyphen_values = true)]
    pub g: f64,
    /// Normalized-diffusion s(A) fit: searchlight, transmission or mfp.
    #[arg(long, default_value = "transmission", value_parser = parse_fit)]
    pub burley_fit: BurleyFit,
}

impl ModelArgs {
    /// The validated model spec.
    pub fn spec(&self) -> Result<ModelSpec, CliError> {
        self.spec_with_default_eta(DEFAULT_ETA)
    }

    /// The validated model spec, with `eta` where `--eta` was not given.
    pub fn spec_with_default_eta(&self, eta: f64) -> Result<ModelSpec, CliError> {
        let spec = ModelSpec {
            kind: self.model,
            eta: self.eta.unwrap_or(eta),
            g: self.g,
            burley_fit: self.burley_fit,
            mc_photons_log2: self
                .mc_photons_log2
                .unwrap_or(crate::models::DEFAULT_MC_PHOTONS_LOG2),
            mc_short_log2: self.mc_short_log2,
        };
        spec.check_range()?;
        let total = u32::from(spec.mc_photons_log2) + u32::from(spec.mc_short_log2);
        if spec.kind == ModelKind::MonteCarlo && spec.mc_short_log2 > 0 && total > 34 {
            return Err(error::BadValue::new(
                "--mc-short-log2",
                spec.mc_short_log2.to_string(),
                format!(
                    "2^{} photons with 2^{} short walks each are 2^{total} walks, more than 2^34",
                    spec.mc_photons_log2, spec.mc_short_log2
                ),
            )
            .into());
        }
        Ok(spec)
    }
}

/// One query's values from the command line, or `--stdin` for a batch.
#[derive(Args, Debug, Clone)]
pub struct QueryArgs {
    /// Reduced albedo α' ∈ [0, 1] (required unless --stdin or --material).
    #[arg(long, value_parser = finite, required_unless_present_any = ["stdin", "material"], allow_hyphen_values = true)]
    pub albedo: Option<f64>,
    /// A measured material (skin1, marble, ...): answers per R, G, B channel in mm, with the
    /// material's η unless --eta is given.
    #[arg(long, conflicts_with_all = ["albedo", "rho_eff", "stdin"])]
    pub material: Option<String>,
    /// Optical radius r·σ't for profile, pdf and cdf (with --material: physical radius, mm).
    #[arg(long, value_parser = finite, allow_hyphen_values = true)]
    pub radius: Option<f64>,
    /// Random number u ∈ [0, 1] for sample.
    #[arg(long, value_parser = finite, allow_hyphen_values = true)]
    pub u: Option<f64>,
    /// Effective albedo to invert (albedo_from_rho_eff).
    #[arg(long = "rho-eff", value_parser = finite, allow_hyphen_values = true)]
    pub rho_eff: Option<f64>,
    /// Print one JSON object instead of `key value` lines.
    #[arg(long)]
    pub json: bool,
    /// Read JSON Lines queries ({"albedo":0.9,"radius":1.5,"u":0.3}) from stdin, write one JSON
    /// object per line.
    #[arg(long, conflicts_with_all = ["albedo", "radius", "u", "rho_eff"])]
    pub stdin: bool,
    /// With --stdin: stop at the first bad line (by default every bad line gets an
    /// {"line":N,"error":...} record, the batch goes on, and the exit code says whether any
    /// line failed).
    #[arg(long)]
    pub fail_fast: bool,
}

impl QueryArgs {
    /// Runs the query (or batch) against `a`.
    pub fn run(&self, a: &mut dyn answer::Answerer) -> Result<(), CliError> {
        if self.fail_fast && !self.stdin {
            return Err(CliError::Usage(
                "--fail-fast applies to --stdin batches only".into(),
            ));
        }
        if let Some(name) = &self.material {
            // Callers with a material go through `run_material`.
            let p = material::preset(name)?;
            return self.run_material(p, material::decimal(p.eta), a);
        }
        let stdout = std::io::stdout();
        let mut out = std::io::BufWriter::new(stdout.lock());
        if self.stdin {
            let stdin = std::io::stdin();
            answer::batch(a, &mut stdin.lock(), &mut out, self.fail_fast)?;
        } else {
            let q = Query {
                albedo: self.albedo.unwrap_or(f64::NAN),
                radius: self.radius,
                u: self.u,
                rho_eff: self.rho_eff,
            };
            answer::single(a, &q, self.json, &mut out)?;
        }
        out.flush().map_err(CliError::io)
    }
}

impl QueryArgs {
    /// Answers for a preset per channel, `eta` being the η of the model that answers.
    pub fn run_material(
        &self,
        p: &'static bssrdf_runtime::Preset,
        eta: f64,
        a: &mut dyn answer::Answerer,
    ) -> Result<(), CliError> {
        let ans = material::answer(p, eta, a, self.radius, self.u)?;
        material::print(&ans, self.json)
    }
}

/// `exact` arguments.
#[derive(Args, Debug)]
pub struct ExactArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The query.
    #[command(flatten)]
    pub query: QueryArgs,
    /// Monte Carlo options (`--model mc`).
    #[command(flatten)]
    pub mc: mc::McArgs,
}

fn parse_model(s: &str) -> Result<ModelKind, String> {
    ModelKind::from_name(s).ok_or_else(|| {
        let names: Vec<_> = ModelKind::ALL.iter().map(|k| k.name()).collect();
        format!("unknown model (expected one of {})", names.join(", "))
    })
}

pub(crate) fn parse_short_log2(s: &str) -> Result<u8, String> {
    s.parse::<u8>()
        .ok()
        .filter(|v| crate::models::MC_SHORT_LOG2.contains(v))
        .ok_or_else(|| "expected 0 (no short walks), 2, 4 or 6".into())
}

fn parse_fit(s: &str) -> Result<BurleyFit, String> {
    BurleyFit::from_name(s)
        .ok_or_else(|| "unknown fit (expected searchlight, transmission or mfp)".into())
}

/// Parses arguments and runs; returns the process exit code.
pub fn main_with_args(args: impl IntoIterator<Item = std::ffi::OsString>) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = write!(std::io::stdout(), "{e}");
                return 0;
            }
            eprintln!("{}", one_line(&e.render().to_string()));
            return 2;
        }
    };
    match run(cli) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}

/// Writes `text` to stdout and flushes; a closed pipe or a full disk is an I/O error (exit 1),
/// never a panic.
pub fn stdout(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| CliError::Io(format!("stdout: {e}")))
}

/// clap's message on one line: its lines (the argument names of a missing-argument error
/// included) joined, without the usage and "for more information" lines.
fn one_line(msg: &str) -> String {
    let parts: Vec<&str> = msg
        .lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty() && !l.starts_with("Usage:") && !l.starts_with("For more information")
        })
        .collect();
    if parts.is_empty() {
        "error: bad arguments".into()
    } else {
        parts.join(" ")
    }
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Exact(a) => {
            if a.model.model == ModelKind::MonteCarlo {
                return mc::run(&a);
            }
            if a.mc.given() {
                return Err(CliError::Usage(
                    "--photons, --target-stderr and --seed need --model mc".into(),
                ));
            }
            if let Some(name) = &a.query.material {
                let p = material::preset(name)?;
                let spec = a.model.spec_with_default_eta(material::decimal(p.eta))?;
                let model = spec.build();
                let mut ans = exact::ExactAnswerer::new(model.as_ref());
                return a.query.run_material(p, spec.eta, &mut ans);
            }
            let model = a.model.spec()?.build();
            a.query.run(&mut exact::ExactAnswerer::new(model.as_ref()))
        }
        Command::Bake(a) => bake::run_bake(&a),
        Command::Merge(a) => shard::run_merge(&a),
        Command::Export(a) => bake::run_export(&a),
        Command::Inspect(a) => table_cmds::run_inspect(&a),
        Command::Query(a) => table_cmds::run_query(&a),
        Command::Report(a) => report_cmd::run_report(&a),
    }
}
