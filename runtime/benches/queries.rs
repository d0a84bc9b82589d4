//! Per-call cost of the runtime queries on the default f16 tables, beside baselines run in the
//! same process: the exact f64 models (generator) and Burley's closed-form inverse CDF in f32.
//!
//! `cargo bench -p bssrdf-runtime` (criterion, release). Inputs are pre-generated outside the
//! timed loop; each iteration answers `N` queries, so per-call time is the reported time / N.

use bssrdf_generator::models::{Burley, BurleyFit, Model, PhotonBeamDiffusion};
use bssrdf_runtime::probe::Frame;
use bssrdf_runtime::{Material, Preset, Table};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::{Vec2, Vec3};
use std::hint::black_box;

static PBD: &[u8] = include_bytes!("../../tables/pbd-eta1.33.bssrdf");
static DIPOLE: &[u8] = include_bytes!("../../tables/dipole-eta1.33.bssrdf");
static BURLEY: &[u8] = include_bytes!("../../tables/burley.bssrdf");

const N: usize = 4096;

struct Inputs {
    albedo: Vec<f32>,
    u: Vec<f32>,
    r: Vec<f32>,
    rho: Vec<f32>,
}

fn inputs(t: &Table<'_>) -> Inputs {
    let mut s = 0x1234_5678_9abc_def0u64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    let albedo: Vec<f32> = (0..N).map(|_| 1.0 - next().powi(3)).collect(); // denser near 1
    let u: Vec<f32> = (0..N).map(|_| next()).collect();
    let r: Vec<f32> = albedo
        .iter()
        .zip(&u)
        .map(|(&a, &u)| t.sample(a, u))
        .collect();
    let rho: Vec<f32> = (0..N).map(|_| next() * 0.9).collect();
    Inputs { albedo, u, r, rho }
}

fn table_queries(c: &mut Criterion) {
    for (name, bytes) in [("pbd", PBD), ("dipole", DIPOLE), ("burley", BURLEY)] {
        let t = Table::from_bytes(bytes).unwrap();
        let x = inputs(&t);
        let mut g = c.benchmark_group(format!("table/{name}"));
        g.throughput(Throughput::Elements(N as u64));
        g.bench_function("sample", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += t.sample(black_box(x.albedo[i]), black_box(x.u[i]));
                }
                acc
            })
        });
        let mut out = vec![0.0f32; N];
        g.bench_function("sample_into (slice, per-element albedo)", |b| {
            b.iter(|| {
                t.sample_into(black_box(&x.albedo), black_box(&x.u), &mut out);
                out[N / 2]
            })
        });
        g.bench_function("sample_many (slice, one albedo)", |b| {
            b.iter(|| {
                t.sample_many(black_box(x.albedo[7]), black_box(&x.u), &mut out);
                out[N / 2]
            })
        });
        g.bench_function("profile", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += t.profile(black_box(x.albedo[i]), black_box(x.r[i]));
                }
                acc
            })
        });
        g.bench_function("pdf", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += t.pdf(black_box(x.albedo[i]), black_box(x.r[i]));
                }
                acc
            })
        });
        g.bench_function("cdf", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += t.cdf(black_box(x.albedo[i]), black_box(x.r[i]));
                }
                acc
            })
        });
        g.bench_function("rho_eff", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += t.rho_eff(black_box(x.albedo[i]));
                }
                acc
            })
        });
        g.bench_function("albedo_from_rho_eff", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += t.albedo_from_rho_eff(black_box(x.rho[i]));
                }
                acc
            })
        });
        g.bench_function("r_max(0.999)", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += t.r_max(black_box(x.albedo[i]), 0.999);
                }
                acc
            })
        });
        g.finish();
    }
}

/// The exact models as baselines (fewer calls per iteration: they are slow).
fn exact_baselines(c: &mut Criterion) {
    let t = Table::from_bytes(PBD).unwrap();
    let x = inputs(&t);
    let mut g = c.benchmark_group("exact");
    let m = 64;
    g.throughput(Throughput::Elements(m as u64));
    let pbd = PhotonBeamDiffusion::new(1.33, 0.0);
    // One profile per albedo is how a renderer would have to use the exact model.
    let profiles: Vec<_> = x.albedo[..8]
        .iter()
        .map(|&a| pbd.at(f64::from(a)))
        .collect();
    g.bench_function(BenchmarkId::new("pbd", "sample (inverse CDF, f64)"), |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..m {
                acc += profiles[i % 8].sample(black_box(f64::from(x.u[i])));
            }
            acc
        })
    });
    g.bench_function(BenchmarkId::new("pbd", "profile (f64)"), |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..m {
                acc += profiles[i % 8].profile(black_box(f64::from(x.r[i])));
            }
            acc
        })
    });
    let burley = Burley::new(BurleyFit::Transmission);
    let bp: Vec<_> = x.albedo[..8]
        .iter()
        .map(|&a| burley.at(f64::from(a)))
        .collect();
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function(
        BenchmarkId::new("burley", "sample (f64, closed form + Newton)"),
        |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += bp[i % 8].sample(black_box(f64::from(x.u[i])));
                }
                acc
            })
        },
    );
    g.bench_function(
        BenchmarkId::new("burley", "sample (f32 closed form)"),
        |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += burley_sample_f32(black_box(1.0), black_box(x.u[i]));
                }
                acc
            })
        },
    );
    g.finish();
}

/// Burley's inverse CDF in f32: with x = e^{−r/(3d)}, 1 − u = (x³ + 3x)/4, so
/// x = 2 sinh(asinh(2(1 − u))/3) and r = −3d ln x.
fn burley_sample_f32(d: f32, u: f32) -> f32 {
    let x = 2.0 * libm::sinhf(libm::asinhf(2.0 * (1.0 - u)) / 3.0);
    -3.0 * d * libm::logf(x)
}

fn engine(c: &mut Criterion) {
    let t = Table::from_bytes(PBD).unwrap();
    let m = Material::from_preset(t, Preset::by_name("skin1").unwrap());
    let x = inputs(&t);
    let frame = Frame::from_normal(Vec3::Z);
    let offsets: Vec<Vec3> = (0..N)
        .map(|i| Vec3::new(x.r[i] * 0.7, x.r[(i + 1) % N] * 0.7, 0.0))
        .collect();
    let mut g = c.benchmark_group("material/skin1-pbd");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("sample_radius + pdf_radius (MIS, RGB)", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..N {
                let (_, r) = m.sample_radius(black_box(x.u[i]));
                acc += m.pdf_radius(r);
            }
            acc
        })
    });
    g.bench_function("probe_pdf", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for o in &offsets {
                acc += m.probe_pdf(&frame, black_box(*o), Vec3::Z);
            }
            acc
        })
    });
    g.bench_function("sample_probe", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..N {
                let p = m.sample_probe(
                    &frame,
                    Vec3::ZERO,
                    x.u[i],
                    Vec2::new(x.u[(i + 7) % N], x.u[(i + 3) % N]),
                );
                acc += p.length;
            }
            acc
        })
    });
    g.finish();
}

criterion_group!(benches, table_queries, exact_baselines, engine);
criterion_main!(benches);
