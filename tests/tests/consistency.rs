//! The runtime's pdf is the density of its own sampler (so a path tracer using both stays
//! unbiased), including between albedo rows; and bakes are bit-identical for any thread count.

use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use bssrdf_runtime::{Precision, Table};
use bssrdf_tests::{ANISOTROPIC_TABLES, DEFAULT_TABLES, read_table};

/// ∫ pdf over [a, b] by composite Simpson on `n` panels.
fn integral(t: &Table<'_>, albedo: f32, a: f32, b: f32, n: usize) -> f64 {
    let h = (f64::from(b) - f64::from(a)) / n as f64;
    let f = |x: f64| f64::from(t.pdf(albedo, x as f32));
    let mut s = f(f64::from(a)) + f(f64::from(b));
    for i in 1..n {
        s += f(f64::from(a) + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn pdf_integrates_to_the_samplers_cdf() {
    for name in DEFAULT_TABLES.into_iter().chain(ANISOTROPIC_TABLES) {
        let bytes = read_table(name);
        let t = Table::from_bytes(&bytes).unwrap();
        let mut worst = 0.0f64;
        // Albedos between rows, including where real materials are.
        for &albedo in &[
            0.03f32, 0.31, 0.66, 0.87, 0.951, 0.9902, 0.9977, 0.99931, 0.99987,
        ] {
            let mut mass = 0.0;
            let mut r_prev = 0.0;
            for k in 1..=200 {
                let u = k as f32 / 200.0 * 0.999;
                let r = t.sample(albedo, u);
                mass += integral(&t, albedo, r_prev, r, 64);
                r_prev = r;
                worst = worst.max((mass - f64::from(u)).abs());
                // The table's own cdf agrees with its sampler too.
                worst = worst.max(f64::from((t.cdf(albedo, r) - u).abs()));
            }
        }
        eprintln!("{name}: worst |∫₀^sample(u) pdf − u| or |cdf(sample(u)) − u| = {worst:.2e}");
        assert!(
            worst < 1e-3,
            "{name}: pdf and sample disagree by {worst:.2e}"
        );
    }
}

#[test]
fn bake_is_identical_for_any_thread_count() {
    // Photon beam diffusion bakes on its fixed-order rules in well under a second.
    for kind in [
        ModelKind::Dipole,
        ModelKind::Burley,
        ModelKind::BetterDipole,
        ModelKind::PhotonBeam,
    ] {
        let spec = BakeSpec {
            model: ModelSpec::new(kind),
            grid: GridSpec::for_model(kind),
        };
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| bake(&spec, &|| {}).encode(Precision::F16))
        };
        let one = run(1);
        assert_eq!(one, run(2), "{kind:?}: 1 vs 2 threads");
        assert_eq!(one, run(3), "{kind:?}: 1 vs 3 threads");
    }
}
