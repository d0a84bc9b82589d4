//! Wall time to bake each default table (the specs of `tables/regenerate.sh`) on all cores.
//! One `name value` pair per line:
//!
//! - `cores N`;
//! - `bake_s.<table> S` for each of the 10 diffusion tables (names as in regenerate.sh, the
//!   g = 0.8 PBD tables included);
//! - `bake_s.all_diffusion S`, the 10 baked one after the other, each on all cores;
//! - with `--one-thread`, the same on one thread (`bake_s_1_thread.<table>`,
//!   `bake_s_1_thread.all_diffusion`) and `speedup.all_diffusion`;
//! - with `--mc`, `bake_s.mc-eta1.33 S` (the Monte Carlo table, ≈ 60 s, white run included).
//!
//! ```text
//! cargo run --release -p bssrdf-generator --example bake_times [-- --one-thread] [-- --mc]
//! ```
//!
//! Plain timing rather than criterion (one bake per table; the analytic models are also in
//! `cargo bench -p bssrdf-generator`).

use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use std::time::Instant;

/// The diffusion tables of `tables/regenerate.sh`, in its order: name, model, η, g, radial
/// nodes.
const TABLES: [(&str, ModelKind, f64, f64, u16); 10] = [
    ("dipole-eta1.33", ModelKind::Dipole, 1.33, 0.0, 80),
    (
        "better-dipole-eta1.33",
        ModelKind::BetterDipole,
        1.33,
        0.0,
        80,
    ),
    ("pbd-eta1.33", ModelKind::PhotonBeam, 1.33, 0.0, 80),
    ("burley", ModelKind::Burley, 1.33, 0.0, 80),
    ("dipole-eta1.3", ModelKind::Dipole, 1.3, 0.0, 80),
    ("dipole-eta1.5", ModelKind::Dipole, 1.5, 0.0, 80),
    ("pbd-eta1.3", ModelKind::PhotonBeam, 1.3, 0.0, 80),
    ("pbd-eta1.5", ModelKind::PhotonBeam, 1.5, 0.0, 80),
    ("pbd-eta1.33-g0.8", ModelKind::PhotonBeam, 1.33, 0.8, 88),
    ("pbd-eta1.4-g0.8", ModelKind::PhotonBeam, 1.4, 0.8, 88),
];

fn spec(kind: ModelKind, eta: f64, g: f64, n_radius: u16) -> BakeSpec {
    BakeSpec {
        model: ModelSpec {
            eta,
            g,
            ..ModelSpec::new(kind)
        },
        grid: GridSpec {
            n_radius,
            ..GridSpec::for_model(kind)
        },
    }
}

/// Seconds to bake `spec` on `threads` threads (the white run of a Monte Carlo model
/// included: it is part of building the model).
fn time(spec: &BakeSpec, threads: usize) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let start = Instant::now();
    let master = pool.install(|| bake(spec, &|| {}));
    std::hint::black_box(master);
    start.elapsed().as_secs_f64()
}

/// Bakes every diffusion table on `threads` threads, printing `prefix.<table>` lines and
/// `prefix.all_diffusion`; returns the total.
fn all_diffusion(prefix: &str, threads: usize) -> f64 {
    let start = Instant::now();
    for (name, kind, eta, g, n) in TABLES {
        println!(
            "{prefix}.{name} {:.4}",
            time(&spec(kind, eta, g, n), threads)
        );
    }
    let total = start.elapsed().as_secs_f64();
    println!("{prefix}.all_diffusion {total:.3}");
    total
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let flag = |f: &str| args.iter().any(|a| a == f);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("cores {cores}");
    let all = all_diffusion("bake_s", cores);
    if flag("--one-thread") {
        let one = all_diffusion("bake_s_1_thread", 1);
        println!("speedup.all_diffusion {:.2}", one / all);
    }
    if flag("--mc") {
        let mc = time(&spec(ModelKind::MonteCarlo, 1.33, 0.0, 80), cores);
        println!("bake_s.mc-eta1.33 {mc:.3}");
    }
}
