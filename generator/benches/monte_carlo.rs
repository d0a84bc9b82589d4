//! Monte Carlo throughput: photon paths per second at α' = 0.9 (η = 1.33, g = 0, analog
//! absorption, the `exact --model mc` default), on one thread and on all cores
//! (`cargo bench -p bssrdf-generator --bench monte_carlo`; criterion reports elements/s).

use bssrdf_generator::monte_carlo::{Bins, Setup, simulate};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

fn photons(c: &mut Criterion) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let setup = Setup {
        albedo: 0.9,
        eta: 1.33,
        g: 0.0,
        photons: 1 << 19,
        seed: 1,
        analog: true,
    };
    let bins = Bins::log_linear(400, 0.01, 2000.0);
    let mut g = c.benchmark_group("monte_carlo");
    g.sample_size(10);
    g.throughput(Throughput::Elements(setup.photons));
    let pool = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool")
    };
    // Baseline in the same process: the general scattering path (rotation into the old
    // direction's frame), forced by a negligible anisotropy.
    let general = Setup { g: 1e-3, ..setup };
    let one = pool(1);
    g.bench_function("albedo 0.9, general rotation (g = 1e-3), 1 thread", |b| {
        b.iter(|| one.install(|| simulate(&general, &bins, &|_| {})))
    });
    for threads in [1, cores] {
        let pool = pool(threads);
        g.bench_function(
            BenchmarkId::new("albedo 0.9", format!("{threads} threads")),
            |b| b.iter(|| pool.install(|| simulate(&setup, &bins, &|_| {}))),
        );
    }
    g.finish();
}

criterion_group!(benches, photons);
criterion_main!(benches);
