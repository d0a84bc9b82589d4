//! Baking the analytic models' default tables, on one thread and on all cores
//! (`cargo bench -p bssrdf-generator`). Photon beam diffusion (≈ 0.3 s a table) and every other
//! default table are timed by `cargo run --release -p bssrdf-generator --example bake_times`.

use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn bakes(c: &mut Criterion) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut g = c.benchmark_group("bake");
    g.sample_size(20);
    for kind in [
        ModelKind::Dipole,
        ModelKind::BetterDipole,
        ModelKind::Burley,
    ] {
        let spec = BakeSpec {
            model: ModelSpec::new(kind),
            grid: GridSpec::for_model(kind),
        };
        for threads in [1, cores] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("thread pool");
            g.bench_function(
                BenchmarkId::new(kind.name(), format!("{threads} threads")),
                |b| b.iter(|| pool.install(|| bake(&spec, &|| {}))),
            );
        }
    }
    g.finish();
}

criterion_group!(benches, bakes);
criterion_main!(benches);
