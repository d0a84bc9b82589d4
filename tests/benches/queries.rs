//! Per-call cost of the runtime queries on the default f16 tables, beside peer baselines run in
//! the same process and on the same inputs: the pbrt-style table (`bssrdf_tests::pbrt_style`,
//! exact photon beam diffusion at η = 1.33 on pbrt's 100 × 64 Catmull-Rom grid), the exact f64
//! models (generator) and Burley's closed-form inverse CDF in f32.
//!
//! `cargo bench -p bssrdf-tests --bench queries` (criterion, release). Inputs are pre-generated
//! outside the timed loop ([`bssrdf_tests::speed::inputs`]); each iteration answers `N` = 4096
//! queries, so per-call time is the reported time / N (criterion's element throughput).

use bssrdf_generator::models::{Burley, BurleyFit, Model, PhotonBeamDiffusion};
use bssrdf_runtime::probe::Frame;
use bssrdf_runtime::{Material, Preset, Table};
use bssrdf_tests::pbrt_style::PbrtStyleTable;
use bssrdf_tests::speed::{N, burley_d, burley_sample_f32, inputs};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::{Vec2, Vec3};
use std::hint::black_box;

static PBD: &[u8] = include_bytes!("../../tables/pbd-eta1.33.bssrdf");
static DIPOLE: &[u8] = include_bytes!("../../tables/dipole-eta1.33.bssrdf");
static BURLEY: &[u8] = include_bytes!("../../tables/burley.bssrdf");

/// Sums `f(i)` over the N inputs (the sum keeps every call alive).
#[inline(always)]
fn sum(mut f: impl FnMut(usize) -> f32) -> f32 {
    let mut acc = 0.0;
    for i in 0..N {
        acc += f(i);
    }
    acc
}

fn table_queries(c: &mut Criterion) {
    let pbrt = PbrtStyleTable::pbd();
    for (name, bytes) in [("pbd", PBD), ("dipole", DIPOLE), ("burley", BURLEY)] {
        let t = Table::from_bytes(bytes).unwrap();
        let x = inputs(&t, N);
        let mut g = c.benchmark_group(format!("table/{name}"));
        g.throughput(Throughput::Elements(N as u64));
        // The pbrt-style peer tabulates photon beam diffusion: it sits in the PBD group, on the
        // same inputs (its cost does not depend on the model it tabulates).
        let peer = name == "pbd";
        g.bench_function("sample", |b| {
            b.iter(|| sum(|i| t.sample(black_box(x.albedo[i]), black_box(x.u[i]))))
        });
        if peer {
            g.bench_function("pbrt-style sample", |b| {
                b.iter(|| sum(|i| pbrt.sample(black_box(x.albedo[i]), black_box(x.u[i]))))
            });
        }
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
        if peer {
            g.bench_function("pbrt-style sample (loop, one albedo)", |b| {
                b.iter(|| {
                    let a = black_box(x.albedo[7]);
                    for (o, &u) in out.iter_mut().zip(black_box(&x.u)) {
                        *o = pbrt.sample(a, u);
                    }
                    out[N / 2]
                })
            });
        }
        g.bench_function("profile", |b| {
            b.iter(|| sum(|i| t.profile(black_box(x.albedo[i]), black_box(x.r[i]))))
        });
        if peer {
            g.bench_function("pbrt-style profile", |b| {
                b.iter(|| sum(|i| pbrt.profile(black_box(x.albedo[i]), black_box(x.r[i]))))
            });
        }
        g.bench_function("pdf", |b| {
            b.iter(|| sum(|i| t.pdf(black_box(x.albedo[i]), black_box(x.r[i]))))
        });
        if peer {
            g.bench_function("pbrt-style pdf", |b| {
                b.iter(|| sum(|i| pbrt.pdf(black_box(x.albedo[i]), black_box(x.r[i]))))
            });
        }
        g.bench_function("cdf", |b| {
            b.iter(|| sum(|i| t.cdf(black_box(x.albedo[i]), black_box(x.r[i]))))
        });
        g.bench_function("rho_eff", |b| {
            b.iter(|| sum(|i| t.rho_eff(black_box(x.albedo[i]))))
        });
        if peer {
            g.bench_function("pbrt-style rho_eff", |b| {
                b.iter(|| sum(|i| pbrt.rho_eff(black_box(x.albedo[i]))))
            });
        }
        g.bench_function("albedo_from_rho_eff", |b| {
            b.iter(|| sum(|i| t.albedo_from_rho_eff(black_box(x.rho[i]))))
        });
        if peer {
            g.bench_function("pbrt-style albedo_from_rho_eff", |b| {
                b.iter(|| sum(|i| pbrt.albedo_from_rho_eff(black_box(x.rho[i]))))
            });
        }
        g.bench_function("r_max(0.999)", |b| {
            b.iter(|| sum(|i| t.r_max(black_box(x.albedo[i]), 0.999)))
        });
        if peer {
            g.bench_function("pbrt-style r_max(0.999) (second sample)", |b| {
                b.iter(|| sum(|i| pbrt.r_max(black_box(x.albedo[i]), 0.999)))
            });
        }
        if name == "burley" {
            // The closed form at each input's own d = 1/s(A(α')), computed outside the loop.
            let d: Vec<f32> = x.albedo.iter().map(|&a| burley_d(a)).collect();
            g.bench_function("closed-form sample (f32)", |b| {
                b.iter(|| sum(|i| burley_sample_f32(black_box(d[i]), black_box(x.u[i]))))
            });
        }
        g.finish();
    }
}

/// The exact models as baselines (fewer calls per iteration: they are slow).
fn exact_baselines(c: &mut Criterion) {
    let t = Table::from_bytes(PBD).unwrap();
    let x = inputs(&t, N);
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
        BenchmarkId::new("burley", "sample (f32 closed form, d = 1)"),
        |b| b.iter(|| sum(|i| burley_sample_f32(black_box(1.0), black_box(x.u[i])))),
    );
    g.finish();
}

/// A material of three high albedos (σ't = 1, so its radii are the baseline's optical ones),
/// per channel and in one RGB MIS step, against the pbrt-style table at the same albedos.
fn material_vs_peer(c: &mut Criterion) {
    let t = Table::from_bytes(PBD).unwrap();
    let pbrt = PbrtStyleTable::pbd();
    let albedo = [0.99f32, 0.999, 0.9999];
    let m = Material::from_albedo(t, Vec3::from_array(albedo), Vec3::ONE, 1.33);
    let x = inputs(&t, N);
    let ch: Vec<usize> = (0..N).map(|i| i % 3).collect();
    // Radii of each input's channel, sampled by that channel.
    let r: Vec<f32> = (0..N).map(|i| m.sample(ch[i], x.u[i])).collect();
    let mut g = c.benchmark_group("material/pbd-0.99-0.999-0.9999");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("sample(c, u)", |b| {
        b.iter(|| sum(|i| m.sample(black_box(ch[i]), black_box(x.u[i]))))
    });
    g.bench_function("pbrt-style sample at the channel's albedo", |b| {
        b.iter(|| sum(|i| pbrt.sample(albedo[black_box(ch[i])], black_box(x.u[i]))))
    });
    g.bench_function("pdf_channel(c, r)", |b| {
        b.iter(|| sum(|i| m.pdf_channel(black_box(ch[i]), black_box(r[i]))))
    });
    g.bench_function("pbrt-style pdf at the channel's albedo", |b| {
        b.iter(|| sum(|i| pbrt.pdf(albedo[black_box(ch[i])], black_box(r[i]))))
    });
    g.bench_function("profile_channel(c, r)", |b| {
        b.iter(|| sum(|i| m.profile_channel(black_box(ch[i]), black_box(r[i]))))
    });
    g.bench_function("pbrt-style profile at the channel's albedo", |b| {
        b.iter(|| sum(|i| pbrt.profile(albedo[black_box(ch[i])], black_box(r[i]))))
    });
    g.bench_function("sample_radius_pdf (MIS, RGB, one lookup)", |b| {
        b.iter(|| {
            sum(|i| {
                let (_, r, pdf) = m.sample_radius_pdf(black_box(x.u[i]));
                pdf + r * 0.0
            })
        })
    });
    g.bench_function("sample_radius + pdf_radius (MIS, RGB)", |b| {
        b.iter(|| {
            sum(|i| {
                let (_, r) = m.sample_radius(black_box(x.u[i]));
                m.pdf_radius(r)
            })
        })
    });
    g.bench_function("pbrt-style one sample + three pdfs", |b| {
        b.iter(|| sum(|i| pbrt_rgb_step(pbrt, &albedo, black_box(x.u[i]))))
    });
    g.bench_function("r_max (precomputed per channel)", |b| {
        b.iter(|| sum(|i| black_box(&m).r_max()[black_box(ch[i])]))
    });
    g.bench_function("pbrt-style r_max (second sample at 0.999)", |b| {
        b.iter(|| sum(|i| pbrt.r_max(albedo[black_box(ch[i])], 0.999)))
    });
    g.finish();
}

/// The pbrt-style RGB step: pick a channel with u and reuse it rescaled for the radius, then
/// the density of that radius averaged over the three channels.
#[inline(always)]
fn pbrt_rgb_step(t: &PbrtStyleTable, albedo: &[f32; 3], u: f32) -> f32 {
    let u3 = u * 3.0;
    let c = (u3 as usize).min(2);
    let r = t.sample(albedo[c], u3 - c as f32);
    (t.pdf(albedo[0], r) + t.pdf(albedo[1], r) + t.pdf(albedo[2], r)) / 3.0
}

fn engine(c: &mut Criterion) {
    let t = Table::from_bytes(PBD).unwrap();
    let m = Material::from_preset(t, Preset::by_name("skin1").unwrap());
    let x = inputs(&t, N);
    let frame = Frame::from_normal(Vec3::Z);
    let offsets: Vec<Vec3> = (0..N)
        .map(|i| Vec3::new(x.r[i] * 0.7, x.r[(i + 1) % N] * 0.7, 0.0))
        .collect();
    let mut g = c.benchmark_group("material/skin1-pbd");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("sample_radius + pdf_radius (MIS, RGB)", |b| {
        b.iter(|| {
            sum(|i| {
                let (_, r) = m.sample_radius(black_box(x.u[i]));
                m.pdf_radius(r)
            })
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
            sum(|i| {
                let p = m.sample_probe(
                    &frame,
                    Vec3::ZERO,
                    x.u[i],
                    Vec2::new(x.u[(i + 7) % N], x.u[(i + 3) % N]),
                );
                p.length
            })
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    table_queries,
    exact_baselines,
    material_vs_peer,
    engine
);
criterion_main!(benches);
