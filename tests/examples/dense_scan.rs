//! Every default table against its exact model on the dense scans (`DensePlan::SUITE`): 64
//! radii per decade from 1e-5 to r_end, albedos between every pair of rows plus α' ∈ {0, 1} and
//! 1 − α' log-spaced from 1e-12, u to 1 − 1e-6. Prints each line's worst error and where.
//!
//! `cargo run --release -p bssrdf-tests --example dense_scan [TABLE...]`

use bssrdf_generator::accuracy::{DensePlan, measure_dense};
use bssrdf_generator::bake::spec_from_header;
use bssrdf_runtime::Table;
use bssrdf_tests::{DEFAULT_TABLES, read_table};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let names: Vec<String> = if args.is_empty() {
        // The Monte Carlo table's model re-weights its whole photon run for every albedo: a dense
        // scan of it takes tens of minutes (name it to run it anyway).
        DEFAULT_TABLES.iter().map(|s| s.to_string()).collect()
    } else {
        args
    };
    for name in names {
        let bytes = read_table(&name);
        let t = Table::from_bytes(&bytes).expect("valid table");
        // Photon beam diffusion on its fixed-order rules (within 1e-9 of the adaptive model, tested
        // in the generator): the adaptive one takes ~15 min per dense scan.
        let model = spec_from_header(t.header()).build_for_bake();
        let start = std::time::Instant::now();
        let e = measure_dense(model.as_ref(), &t, &DensePlan::SUITE);
        println!("{name} ({:.1} s)", start.elapsed().as_secs_f64());
        for (line, w) in e.lines() {
            println!(
                "  {line:28} {:.3e}  α'={:.9} (1−α'={:.2e}) at {:.5}",
                w.error, w.albedo, w.absorption, w.at
            );
        }
    }
}
