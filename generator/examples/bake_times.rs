//! Wall time to bake each default table (the specs of `tables/regenerate.sh`), on one thread
//! and on all cores, and the speed-up. One `name value` pair per line.
//!
//! ```text
//! cargo run --release -p bssrdf-generator --example bake_times [-- --skip-pbd]
//! ```
//!
//! Plain timing rather than criterion: a photon-beam-diffusion table takes about a minute, too
//! long to repeat; the analytic models are also in `cargo bench -p bssrdf-generator`.

use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use std::time::Instant;

fn main() {
    let skip_pbd = std::env::args().any(|a| a == "--skip-pbd");
    let tables = [
        ("dipole-eta1.33", ModelKind::Dipole, 1.33),
        ("better-dipole-eta1.33", ModelKind::BetterDipole, 1.33),
        ("pbd-eta1.33", ModelKind::Pbd, 1.33),
        ("burley", ModelKind::Burley, 1.33),
        ("dipole-eta1.3", ModelKind::Dipole, 1.3),
        ("dipole-eta1.5", ModelKind::Dipole, 1.5),
        ("pbd-eta1.3", ModelKind::Pbd, 1.3),
        ("pbd-eta1.5", ModelKind::Pbd, 1.5),
    ];
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let time = |spec: &BakeSpec, threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        let start = Instant::now();
        let master = pool.install(|| bake(spec, &|| {}));
        std::hint::black_box(master);
        start.elapsed().as_secs_f64()
    };
    let (mut one_total, mut all_total) = (0.0, 0.0);
    println!("cores {cores}");
    for (name, kind, eta) in tables {
        if skip_pbd && kind == ModelKind::Pbd {
            continue;
        }
        let mut model = ModelSpec::new(kind);
        model.eta = eta;
        let spec = BakeSpec {
            model,
            grid: GridSpec::for_model(kind),
        };
        let one = time(&spec, 1);
        let all = time(&spec, cores);
        one_total += one;
        all_total += all;
        println!("{name}_1_thread_s {one:.4}");
        println!("{name}_{cores}_threads_s {all:.4}");
        println!("{name}_speedup {:.2}", one / all);
    }
    println!("all_tables_1_thread_s {one_total:.3}");
    println!("all_tables_{cores}_threads_s {all_total:.3}");
    println!("all_tables_speedup {:.2}", one_total / all_total);
}
