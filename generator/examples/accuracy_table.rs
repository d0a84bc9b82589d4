//! Prints the README's accuracy table: every model's default grid baked in f16 and f32,
//! measured against the exact model with the thorough plan (what the accuracy suite uses).
//!
//! `cargo run --release -p bssrdf-generator --example accuracy_table` (several minutes: photon
//! beam diffusion's exact model is a 2-D integral).

use bssrdf_generator::accuracy::{Plan, measure};
use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use bssrdf_runtime::{Precision, Table};

fn main() {
    let mut lines: Vec<String> = Vec::new();
    let mut header = String::from("| line | target |");
    let mut rule = String::from("|---|---|");
    let targets = [2e-3, 2e-2, 2e-3, 2e-2, f64::NAN, 3e-4, 2e-4, 2e-4, 2e-3];
    let mut cols: Vec<Vec<f64>> = Vec::new();
    let mut names: Vec<&str> = Vec::new();
    // The diffusion models (Monte Carlo has no exact reference to measure a table against).
    for kind in ModelKind::ALL
        .into_iter()
        .filter(|&k| k != ModelKind::MonteCarlo)
    {
        let spec = BakeSpec {
            model: ModelSpec::new(kind),
            grid: GridSpec::for_model(kind),
        };
        let master = bake(&spec, &|| {});
        let model = spec.model.build();
        for precision in [Precision::F16, Precision::F32] {
            let bytes = master.encode(precision);
            let t = Table::from_bytes(&bytes).expect("valid");
            let e = measure(model.as_ref(), &t, &Plan::THOROUGH);
            header.push_str(&format!(
                " {} {} ({} B) |",
                kind.name(),
                precision.name(),
                bytes.len()
            ));
            rule.push_str("---|");
            cols.push(e.lines().iter().map(|(_, w)| w.error).collect());
            if names.is_empty() {
                names = e.lines().iter().map(|(n, _)| *n).collect();
            }
            eprintln!("measured {} {}", kind.name(), precision.name());
        }
    }
    for (i, name) in names.iter().enumerate() {
        let target = if targets[i].is_nan() {
            "–".to_string()
        } else {
            format!("{:.0e}", targets[i])
        };
        let mut l = format!("| {} | {target} |", name.replace('|', "\\|"));
        for c in &cols {
            l.push_str(&format!(" {:.2e} |", c[i]));
        }
        lines.push(l);
    }
    println!("{header}\n{rule}");
    for l in lines {
        println!("{l}");
    }
}
