//! `bssrdf-bake report TABLE... -o DIR`: accuracy reports (Markdown + PNG) for tables.

use clap::Args;
use std::path::PathBuf;

use super::CliError;
use crate::atomic::write_atomic;
use crate::report::{Effort, summary, write_report};

/// `report` arguments.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Table files. With one, the report goes into DIR; with several, into DIR/<name>/ each,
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
    #[arg(long, default_value_t = 1.33, value_parser = super::args::finite)]
    pub eta: f64,
    /// Photons per Monte Carlo run of the model-error section.
    #[arg(long, default_value_t = 1 << 20)]
    pub mc_photons: u64,
}

/// Runs `report`.
pub fn run_report(a: &ReportArgs) -> Result<(), CliError> {
    if a.model_error {
        super::args::check_eta(a.eta).map_err(CliError::Usage)?;
        if a.mc_photons == 0 {
            return Err(CliError::Usage("mc-photons must be > 0".into()));
        }
        let dir = a.out.join("model-error");
        crate::report::model_error::write_model_error(&dir, a.eta, a.mc_photons)
            .map_err(CliError::Io)?;
        eprintln!("wrote {}", dir.join("model_error.md").display());
    }
    if a.tables.is_empty() {
        return Ok(());
    }
    let effort = if a.quick { Effort::QUICK } else { Effort::FULL };
    let mut all = Vec::new();
    for path in &a.tables {
        let bytes =
            std::fs::read(path).map_err(|e| CliError::Io(format!("{}: {e}", path.display())))?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| path.display().to_string());
        let dir = if a.tables.len() == 1 {
            a.out.clone()
        } else {
            a.out.join(name.trim_end_matches(".bssrdf"))
        };
        let f = write_report(&name, &bytes, &dir, &effort).map_err(CliError::Usage)?;
        eprintln!("wrote {}", dir.join("report.md").display());
        all.push(f);
    }
    let table = summary(&all);
    if a.tables.len() > 1 {
        let path = a.out.join("summary.md");
        let text = format!(
            "# Accuracy of the tables against their exact models\n\nRegenerate: `cargo run --release -p bssrdf-generator --bin bssrdf-bake -- report tables/*.bssrdf -o docs/report`\n\n{table}"
        );
        write_atomic(&path, text.as_bytes()).map_err(CliError::io)?;
        eprintln!("wrote {}", path.display());
    }
    print!("{table}");
    Ok(())
}
