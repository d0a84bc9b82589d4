//! `bssrdf-bake report TABLE... -o DIR`: accuracy reports (Markdown + PNG) for tables.

use clap::Args;
use std::path::PathBuf;

use super::CliError;
use super::input::read_capped;
use super::limits::max_table_bytes;
use super::output::OutputSet;
use crate::report::{Effort, REPORT_STAGES, render_report, summary};

/// `report` arguments.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Table files. With one, the report goes into DIR; with several, into `DIR/<name>/` each,
    /// plus DIR/summary.md.
    #[arg(required_unless_present = "model_error")]
    pub tables: Vec<PathBuf>,
    /// Output directory (created if missing).
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// A fast, coarse report (smoke tests): QUICK plan, 2e5 samples.
    #[arg(long)]
    pub quick: bool,
    /// Also (or only) write the model-error section: every diffusion model's ρ_eff and profile
    /// against Monte Carlo transport, into DIR/model-error/.
    #[arg(long)]
    pub model_error: bool,
    /// η of the model-error section.
    #[arg(long, default_value_t = 1.33, value_parser = super::args::finite, allow_hyphen_values = true)]
    pub eta: f64,
    /// Henyey–Greenstein anisotropy g of the model-error section (Monte Carlo walks it; the
    /// diffusion models see it through the reduced coefficients, PBD also in its single
    /// scattering).
    #[arg(long, default_value_t = 0.0, value_parser = super::args::finite, allow_hyphen_values = true)]
    pub g: f64,
    /// log₂ of the short walks per photon of the model-error section's white run: 0, 2, 4 or
    /// 6 (`bake --mc-short-log2`; 4 is what the g = 0.8 tables use).
    #[arg(long, default_value_t = 0, value_parser = super::parse_short_log2)]
    pub mc_short_log2: u8,
    /// Photons per Monte Carlo run of the model-error section, at most 2^24: the section costs
    /// ≈ 11 s + 1.4e-4 s per photon on 2 cores (2^20: ≈ 2.6 min, 2^24: ≈ 40 min).
    #[arg(long, default_value_t = 1 << 20, value_parser = clap::value_parser!(u64).range(1..=1 << 24), allow_hyphen_values = true)]
    pub mc_photons: u64,
    /// No progress bar (there is none either when stderr is not a terminal).
    #[arg(long)]
    pub quiet: bool,
}

/// A bar over the report's stages (labelled, with ETA) on a terminal; hidden otherwise or with
/// `--quiet`.
fn progress_bar(steps: u64, quiet: bool) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(steps);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "report [{bar:30}] {pos}/{len} stages, {elapsed} elapsed, eta {eta}: {msg}",
    ) {
        b.set_style(style.progress_chars("=> "));
    }
    b
}

/// The file names each table's report writes.
const REPORT_FILES: [&str; 5] = [
    "profile.png",
    "error_map.png",
    "histogram.png",
    "rho_eff.png",
    "report.md",
];

/// Runs `report`: every output directory and file is checked and reserved first, every report
/// computed in memory, then all files land together (see [`super::output`]).
pub fn run_report(a: &ReportArgs) -> Result<(), CliError> {
    if a.out.is_file() {
        return Err(CliError::output(
            &a.out,
            "-o is a file; it needs a directory",
        ));
    }
    if a.model_error {
        // Every compared model (and Monte Carlo) must accept this η.
        for kind in crate::models::ModelKind::ALL {
            crate::models::ModelSpec {
                eta: a.eta,
                g: a.g,
                ..crate::models::ModelSpec::new(kind)
            }
            .check_range()?;
        }
    }
    // Each table's directory: DIR, or DIR/<stem> with several; two tables of the same name
    // would share one.
    let mut dirs: Vec<(PathBuf, String)> = Vec::new();
    for path in &a.tables {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| CliError::input(path, "not a file name"))?;
        let dir = if a.tables.len() == 1 {
            a.out.clone()
        } else {
            a.out.join(name.trim_end_matches(".bssrdf"))
        };
        if let Some(k) = dirs.iter().position(|(d, _)| *d == dir) {
            return Err(CliError::Usage(format!(
                "{} and {} would both be reported in {}; rename one",
                a.tables[k].display(),
                path.display(),
                dir.display()
            )));
        }
        dirs.push((dir, name));
    }
    let mut created = Vec::new();
    let result = (|| {
        let mut files: Vec<(String, PathBuf)> = Vec::new();
        for (dir, _) in &dirs {
            if !dir.exists() {
                std::fs::create_dir_all(dir)
                    .map_err(|e| CliError::output(dir, format!("-o: {e}")))?;
                created.push(dir.clone());
            }
            for f in REPORT_FILES {
                files.push(("-o".into(), dir.join(f)));
            }
        }
        if a.tables.len() > 1 {
            files.push(("-o".into(), a.out.join("summary.md")));
        }
        let model_dir = a.out.join("model-error");
        if a.model_error {
            if !model_dir.exists() {
                std::fs::create_dir_all(&model_dir)
                    .map_err(|e| CliError::output(&model_dir, format!("-o: {e}")))?;
                created.push(model_dir.clone());
            }
            for f in crate::report::model_error::FILES {
                files.push(("-o".into(), model_dir.join(f)));
            }
        }
        let list: Vec<(&str, &std::path::Path)> = files
            .iter()
            .map(|(o, p)| (o.as_str(), p.as_path()))
            .collect();
        let inputs: Vec<&std::path::Path> = a.tables.iter().map(PathBuf::as_path).collect();
        let outputs = OutputSet::reserve(&list, &inputs)?;
        let effort = if a.quick { Effort::QUICK } else { Effort::FULL };
        let steps = a.tables.len() as u64 * REPORT_STAGES + u64::from(a.model_error);
        let bar = progress_bar(steps, a.quiet);
        let mut all = Vec::new();
        let mut contents: Vec<Vec<u8>> = Vec::new();
        for (path, (_, name)) in a.tables.iter().zip(&dirs) {
            let bytes = read_capped(path, max_table_bytes(), "table")?;
            let step = |stage: &str| {
                bar.set_message(format!("{name}: {stage}"));
                bar.inc(1);
            };
            let (f, report) = render_report(name, &bytes, &effort, &step)?;
            for (file, (got, data)) in REPORT_FILES.iter().zip(report) {
                debug_assert_eq!(*file, got);
                contents.push(data);
            }
            all.push(f);
        }
        let table = summary(&all, a.tables.len() == 1);
        if a.tables.len() > 1 {
            contents.push(format!(
                "# Accuracy of the tables against their exact models\n\nRegenerate: `cargo run --release -p bssrdf-generator --bin bssrdf-bake -- report tables/*.bssrdf -o docs/report`\n\n{table}"
            ).into_bytes());
        }
        if a.model_error {
            bar.set_message(format!("model error ({} photons per run)", a.mc_photons));
            bar.inc(1);
            let section = crate::report::model_error::render_model_error(
                crate::report::model_error::Setting {
                    eta: a.eta,
                    g: a.g,
                    photons: a.mc_photons,
                    short_log2: a.mc_short_log2,
                },
            )?;
            contents.extend(section.into_iter().map(|(_, bytes)| bytes));
        }
        bar.finish_and_clear();
        let refs: Vec<&[u8]> = contents.iter().map(Vec::as_slice).collect();
        outputs.commit(&refs)?;
        for (dir, _) in &dirs {
            eprintln!("wrote {}", dir.join("report.md").display());
        }
        if a.model_error {
            eprintln!("wrote {}", model_dir.join("model_error.md").display());
        }
        if !a.tables.is_empty() {
            super::stdout(&table)?;
        }
        Ok(())
    })();
    if result.is_err() {
        // Directories this run created stay only if something landed in them.
        for d in created.iter().rev() {
            let _ = std::fs::remove_dir(d);
        }
    }
    result
}
