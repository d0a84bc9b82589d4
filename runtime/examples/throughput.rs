//! A quick speed check without criterion: ns per call of the main queries on the default PBD
//! table and of the exact f64 model doing the same job, and their ratios. One `name value` pair
//! per line.
//!
//! ```text
//! cargo run --release -p bssrdf-runtime --example throughput
//! ```
//!
//! Each figure is the best of 7 timed passes over pre-generated inputs (the machine is shared;
//! the minimum is the least disturbed run). The exact model answers per albedo from a profile
//! built once per albedo (building it is not timed, which flatters the exact model).

use bssrdf_generator::models::{Model, PhotonBeamDiffusion};
use bssrdf_runtime::Table;
use std::hint::black_box;
use std::time::Instant;

static PBD: &[u8] = include_bytes!("../../tables/pbd-eta1.33.bssrdf");

/// Best-of-7 ns per call of `f` over `n` calls.
fn ns_per_call(n: usize, mut f: impl FnMut(usize) -> f64) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..7 {
        let start = Instant::now();
        let mut acc = 0.0;
        for i in 0..n {
            acc += f(i);
        }
        black_box(acc);
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / n as f64);
    }
    best
}

fn main() {
    let t = Table::from_bytes(PBD).expect("embedded table is valid");
    let n = 1 << 16;
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    let albedo: Vec<f32> = (0..n).map(|_| 1.0 - next().powi(3)).collect();
    let u: Vec<f32> = (0..n).map(|_| next()).collect();
    let r: Vec<f32> = (0..n).map(|i| t.sample(albedo[i], u[i])).collect();
    let rho: Vec<f32> = (0..n).map(|_| 0.9 * next()).collect();

    let sample = ns_per_call(n, |i| {
        f64::from(t.sample(black_box(albedo[i]), black_box(u[i])))
    });
    let profile = ns_per_call(n, |i| {
        f64::from(t.profile(black_box(albedo[i]), black_box(r[i])))
    });
    let invert = ns_per_call(n, |i| f64::from(t.albedo_from_rho_eff(black_box(rho[i]))));

    // The exact model: 8 albedos, profiles built beforehand; far fewer calls (it is slow).
    let model = PhotonBeamDiffusion::new(1.33, 0.0);
    let profiles: Vec<_> = albedo[..8]
        .iter()
        .map(|&a| model.at(f64::from(a)))
        .collect();
    let m = 512;
    let exact_sample = ns_per_call(m, |i| profiles[i % 8].sample(black_box(f64::from(u[i]))));
    let exact_profile = ns_per_call(m, |i| profiles[i % 8].profile(black_box(f64::from(r[i]))));
    let exact_invert = ns_per_call(8, |i| {
        model.albedo_from_rho_eff(black_box(f64::from(rho[i])))
    });

    println!("table pbd-eta1.33.bssrdf");
    println!("sample_ns {sample:.2}");
    println!("profile_ns {profile:.2}");
    println!("albedo_from_rho_eff_ns {invert:.2}");
    println!("exact_sample_ns {exact_sample:.1}");
    println!("exact_profile_ns {exact_profile:.1}");
    println!("exact_albedo_from_rho_eff_ns {exact_invert:.1}");
    println!("sample_speedup {:.0}", exact_sample / sample);
    println!("profile_speedup {:.0}", exact_profile / profile);
    println!("albedo_from_rho_eff_speedup {:.0}", exact_invert / invert);
}
