//! End-to-end accuracy suite: the baked tables in `tables/` against the exact f64 models.
//!
//! The tests live in `tests/tests/`; this library holds what they share: where the tables
//! are, how to rebuild each table's exact model from its header, and the accuracy targets —
//! plus the peer baseline the speed harness compares against ([`pbrt_style`]) and the inputs
//! that harness shares ([`speed`]; `benches/queries.rs`, `examples/throughput.rs`).

pub mod pbrt_style;
pub mod rng;
pub mod speed;

use bssrdf_generator::accuracy::{Errors, Targets};
use std::path::PathBuf;

/// The repository's `tables/` folder.
pub fn tables_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tables")
}

/// Reads `tables/NAME`.
pub fn read_table(name: &str) -> Vec<u8> {
    let p = tables_dir().join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e} (run tables/regenerate.sh)", p.display()))
}

/// The default tables (file names in `tables/`).
pub const DEFAULT_TABLES: [&str; 8] = [
    "dipole-eta1.33.bssrdf",
    "better-dipole-eta1.33.bssrdf",
    "pbd-eta1.33.bssrdf",
    "burley.bssrdf",
    "dipole-eta1.3.bssrdf",
    "dipole-eta1.5.bssrdf",
    "pbd-eta1.3.bssrdf",
    "pbd-eta1.5.bssrdf",
];

/// The anisotropic default tables (g = 0.8, issue 18 §3): photon beam diffusion and Monte Carlo
/// transport at η = 1.33 and 1.4, on 88 radial nodes (80 left PBD's profile at 2.2e-3 of its
/// target 2e-3; 88 is the most that fits 32 KiB).
pub const ANISOTROPIC_TABLES: [&str; 4] = [
    "pbd-eta1.33-g0.8.bssrdf",
    "pbd-eta1.4-g0.8.bssrdf",
    "mc-eta1.33-g0.8.bssrdf",
    "mc-eta1.4-g0.8.bssrdf",
];

/// The Monte Carlo table in `tables/` (tested on its own terms: it tabulates a noisy,
/// smoothed estimate, see `accuracy.rs`).
pub const MONTE_CARLO_TABLE: &str = "mc-eta1.33.bssrdf";

/// The accuracy targets of a default f16 table (issue 3), as (line, measured, bound) triples
/// checked against the measured [`Errors`]: the generator's [`Targets::DEFAULT_TABLE`], the one
/// definition the report and the README use too.
pub fn targets(e: &Errors) -> [(&'static str, f64, f64); 10] {
    e.against(&Targets::DEFAULT_TABLE)
}

/// Asserts every target, listing all misses (not just the first) with where they occur.
pub fn assert_targets(name: &str, e: &Errors) {
    assert_bounds(name, e, &targets(e));
}

/// Prints every measured line of `e`, then asserts each (line, value, bound) of `bounds`,
/// listing all misses.
pub fn assert_bounds(name: &str, e: &Errors, bounds: &[(&str, f64, f64)]) {
    for (line, w) in e.lines() {
        eprintln!(
            "{name}: {line:28} {:.3e} (α'={:.6}, 1−α'={:.3e}, at {:.4})",
            w.error, w.albedo, w.absorption, w.at
        );
    }
    let misses: Vec<String> = bounds
        .iter()
        .filter(|(_, v, bound)| !(v <= bound))
        .map(|(line, v, bound)| format!("{line}: {v:.3e} > {bound:.0e}"))
        .collect();
    assert!(
        misses.is_empty(),
        "{name} misses its bounds:\n{}",
        misses.join("\n")
    );
}
