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
    #[arg(required = true)]
    pub tables: Vec<PathBuf>,
    /// Output directory (created if missing).
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// A fast, coarse report (smoke tests): QUICK plan, 2e5 samples.
    #[arg(long)]
    pub quick: bool,
}

/// Runs `report`.
pub fn run_report(a: &ReportArgs) -> Result<(), CliError> {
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
