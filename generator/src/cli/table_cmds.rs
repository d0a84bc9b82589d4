//! `inspect` and `query`: read a table file with the runtime crate.

use clap::Args;
use std::fmt::Write as _;
use std::path::PathBuf;

use super::answer::{Answer, Answerer, Query};
use super::{CliError, QueryArgs};
use bssrdf_runtime::format::{checksum, parse_header, stored_checksum};
use bssrdf_runtime::{FormatError, Table};

/// `inspect` arguments.
#[derive(Args, Debug)]
pub struct InspectArgs {
    /// The table file.
    pub table: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// `query` arguments.
#[derive(Args, Debug)]
pub struct QueryCmdArgs {
    /// The table file.
    pub table: PathBuf,
    /// The query.
    #[command(flatten)]
    pub query: QueryArgs,
}

fn read(path: &std::path::Path) -> Result<Vec<u8>, CliError> {
    super::input::read_capped(path, super::limits::max_table_bytes(), "table")
}

/// Runs `inspect`: what the header says, and whether the whole file validates.
pub fn run_inspect(a: &InspectArgs) -> Result<(), CliError> {
    let bytes = read(&a.table)?;
    let header =
        parse_header(&bytes).map_err(|e| CliError::Usage(format!("{}: {e}", a.table.display())))?;
    let status: Result<Table<'_>, FormatError> = Table::from_bytes(&bytes);
    let (stored, computed) = (stored_checksum(&bytes), checksum(&bytes));
    let h = header;
    let v = serde_json::json!({
        "file": a.table.display().to_string(),
        "bytes": bytes.len(),
        "model": h.model.name(),
        "variant": h.variant,
        "eta": h.eta,
        "g": h.g,
        "precision": h.precision.name(),
        "albedo_axis": { "rows": h.n_albedo, "warp": "W = plog2(1 + d sqrt(1 - albedo)) + k sqrt(1 - albedo) - plog2(1 + b albedo)", "d": h.albedo_axis.d, "k": h.albedo_axis.k, "b": h.albedo_axis.b },
        "radius_axis": { "nodes": h.n_radius, "warp": "w = plog2(1 + r/r0) + k r/r_end", "r0": h.radius_warp.r0, "k": h.radius_warp.k, "origin_order": h.origin_order, "r_end": "tail_factor * r_max(0.999)", "tail_factor": h.tail_factor },
        "u_axis": { "nodes": h.n_u, "warp": "nu = sqrt(tau(u) / tau_top), tau = pseudo -log2(1-u)", "tau_top": h.tau_top },
        "rho_axis": { "nodes": h.n_rho, "rho_max": h.rho_max },
        "checksum": format!("{stored:#018x}"),
        "checksum_ok": stored == computed,
        "valid": status.is_ok(),
        "error": status.err().map(|e| e.to_string()),
    });
    let mut text = String::new();
    if a.json {
        let _ = writeln!(text, "{v}");
    } else {
        let _ = writeln!(
            text,
            "file        {} ({} bytes)",
            a.table.display(),
            bytes.len()
        );
        let _ = writeln!(
            text,
            "model       {} (variant {}) eta={} g={}",
            h.model.name(),
            h.variant,
            h.eta,
            h.g
        );
        let _ = writeln!(text, "precision   {}", h.precision.name());
        let _ = writeln!(
            text,
            "albedo      {} rows, W = plog2(1 + {}·δ) + {}·δ − plog2(1 + {}·albedo), δ = √(1 − albedo)",
            h.n_albedo, h.albedo_axis.d, h.albedo_axis.k, h.albedo_axis.b
        );
        let _ = writeln!(
            text,
            "radius      {} nodes, w = plog2(1 + r/{}) + {}·r/r_end, r_end = {}·r_max(0.999), origin order {}",
            h.n_radius, h.radius_warp.r0, h.radius_warp.k, h.tail_factor, h.origin_order
        );
        let _ = writeln!(
            text,
            "u           {} nodes, nu = sqrt(tau(u)/{}), tau = pseudo -log2(1-u)",
            h.n_u, h.tau_top
        );
        let _ = writeln!(
            text,
            "rho_eff     {} inverse entries up to {}",
            h.n_rho, h.rho_max
        );
        let _ = writeln!(
            text,
            "checksum    {stored:#018x} ({})",
            if stored == computed { "ok" } else { "MISMATCH" }
        );
        match &v["error"] {
            serde_json::Value::String(e) => {
                let _ = writeln!(text, "valid       no: {e}");
            }
            _ => {
                let _ = writeln!(text, "valid       yes");
            }
        }
    }
    super::stdout(&text)?;
    if v["valid"] == serde_json::Value::Bool(true) {
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "{} failed validation",
            a.table.display()
        )))
    }
}

/// The f32 `v` as the f64 of its shortest round-trip decimal (what `{}` prints for an f32), so
/// answers print as `0.3`, not the 17 digits of its f64 widening `0.30000001192092896`; parsed
/// as an f32, the printed value is `v` again. Non-finite values pass through.
fn shortest(v: f32) -> f64 {
    if v.is_finite() {
        format!("{v}").parse().unwrap_or(f64::from(v))
    } else {
        f64::from(v)
    }
}

/// Answers queries from a table through the runtime (f32 in, f32 out, printed with the
/// shortest digits that give the f32 back).
#[derive(Debug)]
pub struct TableAnswerer<'a> {
    table: Table<'a>,
}

impl Answerer for TableAnswerer<'_> {
    fn answer(&mut self, q: &Query) -> Answer {
        let t = &self.table;
        let a = q.albedo as f32;
        Answer {
            albedo: q.albedo,
            rho_eff: shortest(t.rho_eff(a)),
            r_max: shortest(t.r_max(a, 0.999)),
            profile: q.radius.map(|r| shortest(t.profile(a, r as f32))),
            pdf: q.radius.map(|r| shortest(t.pdf(a, r as f32))),
            cdf: q.radius.map(|r| shortest(t.cdf(a, r as f32))),
            sample: q.u.map(|u| shortest(t.sample(a, u as f32))),
            albedo_from_rho_eff: q.rho_eff.map(|x| shortest(t.albedo_from_rho_eff(x as f32))),
        }
    }
}

/// Runs `query`.
pub fn run_query(a: &QueryCmdArgs) -> Result<(), CliError> {
    let bytes = read(&a.table)?;
    let table = Table::from_bytes(&bytes)
        .map_err(|e| CliError::Usage(format!("{}: {e}", a.table.display())))?;
    if let Some(name) = &a.query.material {
        let p = super::material::preset(name)?;
        let eta = table.header().eta;
        if (eta - p.eta).abs() > 1e-6 {
            eprintln!(
                "note: {} was baked at eta {eta}; {} has eta {} (answers use the table's)",
                a.table.display(),
                p.name,
                p.eta
            );
        }
        return a.query.run_material(
            p,
            super::material::decimal(eta),
            &mut TableAnswerer { table },
        );
    }
    a.query.run(&mut TableAnswerer { table })
}
