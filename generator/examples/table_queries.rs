//! The runtime's answers on a grid of nodes, as exact f32 bit patterns, for checkers outside
//! Rust (`tables/check_exr.py` compares an EXR read with the OpenEXR Python bindings with them).
//!
//! `cargo run --release -p bssrdf-generator --example table_queries -- TABLE.bssrdf < nodes`
//!
//! stdin: three lines of space-separated f32 bit patterns (decimal u32): the absorption
//! fractions 1 − α' of the rows, the radii, the u values. stdout: one line per quantity, its
//! name then the f32 bit patterns, row-major over (row, column): `R`, `pdf`, `cdf` over the
//! radii, `radius_of_u` over the u values, then per row `rho_eff`, `r_max` (q = 0.999),
//! `r_end`. Every query takes `Albedo::from_absorption(row)`.

use bssrdf_runtime::{Albedo, Table};
use std::io::{BufRead, Write};
use std::process::ExitCode;

fn parse_line(line: Option<std::io::Result<String>>, what: &str) -> Result<Vec<f32>, String> {
    let line = line
        .ok_or(format!("stdin: no line of {what}"))?
        .map_err(|e| e.to_string())?;
    line.split_whitespace()
        .map(|w| {
            w.parse::<u32>()
                .map(f32::from_bits)
                .map_err(|e| format!("{what}: {w}: {e}"))
        })
        .collect()
}

fn run() -> Result<(), String> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: table_queries TABLE.bssrdf < nodes")?;
    let bytes = std::fs::read(&path).map_err(|e| format!("{path}: {e}"))?;
    let t = Table::from_bytes(&bytes).map_err(|e| format!("{path}: {e}"))?;
    let stdin = std::io::stdin();
    let mut lines = stdin.lock().lines();
    let absorption = parse_line(lines.next(), "absorptions")?;
    let radius = parse_line(lines.next(), "radii")?;
    let u = parse_line(lines.next(), "u values")?;
    let rows: Vec<Albedo> = absorption
        .iter()
        .map(|&a| Albedo::from_absorption(a))
        .collect();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let mut line = |name: &str, values: &mut dyn Iterator<Item = f32>| {
        let mut s = String::from(name);
        for v in values {
            s.push(' ');
            s.push_str(&v.to_bits().to_string());
        }
        writeln!(out, "{s}").map_err(|e| e.to_string())
    };
    let grid = |cols: &[f32], f: &dyn Fn(Albedo, f32) -> f32| -> Vec<f32> {
        rows.iter()
            .flat_map(|&a| cols.iter().map(move |&c| (a, c)))
            .map(|(a, c)| f(a, c))
            .collect()
    };
    line("R", &mut grid(&radius, &|a, r| t.profile(a, r)).into_iter())?;
    line("pdf", &mut grid(&radius, &|a, r| t.pdf(a, r)).into_iter())?;
    line("cdf", &mut grid(&radius, &|a, r| t.cdf(a, r)).into_iter())?;
    line(
        "radius_of_u",
        &mut grid(&u, &|a, u| t.sample(a, u)).into_iter(),
    )?;
    line("rho_eff", &mut rows.iter().map(|&a| t.rho_eff(a)))?;
    line("r_max", &mut rows.iter().map(|&a| t.r_max(a, 0.999)))?;
    line("r_end", &mut rows.iter().map(|&a| t.r_end(a)))?;
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("table_queries: {e}");
            ExitCode::from(2)
        }
    }
}
