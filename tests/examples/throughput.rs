//! Speed of the runtime as ratios against peer baselines measured in the same process, on the
//! same inputs, without criterion:
//!
//! ```text
//! cargo run --release -p bssrdf-tests --example throughput
//! ```
//!
//! Prints, per figure, `speedup.<name> <x>` (baseline ns / ours ns), `ns.<name> <ns>` (ours,
//! per call) and the baseline's `ns.pbrt_<name> <ns>` (or `ns.burley_closed_form`), one
//! `key value` pair per line on stdout; the baseline's build time goes to stderr.
//!
//! - Baseline for `table_*`, `material_*` and `slice_sample`: the pbrt-style table
//!   ([`bssrdf_tests::pbrt_style`]: exact photon beam diffusion, η = 1.33, g = 0, on pbrt's
//!   100 × 64 Catmull-Rom grid); ours: `tables/pbd-eta1.33.bssrdf`.
//! - Baseline for `burley_sample_vs_closed_form`: Burley's closed-form f32 inverse CDF at each
//!   input's own d = 1/s (computed outside the timed loop); ours: `tables/burley.bssrdf`.
//!
//! Each side runs over the same 4096 pre-generated inputs ([`bssrdf_tests::speed::inputs`]),
//! twice per pass, each call's result stored (not summed, so calls do not wait on each other);
//! the figure is the best of 61 passes, the two sides interleaved pass by pass (ours, baseline,
//! ours, baseline, …) so that a disturbance of the shared machine hits both alike. Passes are
//! short (0.2–4 ms) so that, with other jobs on the machine, many of them run undisturbed: with
//! 16 sweeps and 9 passes the same figures moved by up to 1.75× between runs on a loaded
//! machine (load average 7 on 2 cores), with 2 sweeps and 61 passes by ≤ 2 % over five runs
//! but one outlier (15 %, once).

use bssrdf_runtime::{Material, PreparedTable, Table};
use bssrdf_tests::pbrt_style::PbrtStyleTable;
use bssrdf_tests::speed::{N, burley_d, burley_sample_f32, inputs};
use glam::Vec3;
use std::hint::black_box;
use std::time::Instant;

static PBD: &[u8] = include_bytes!("../../tables/pbd-eta1.33.bssrdf");
static BURLEY: &[u8] = include_bytes!("../../tables/burley.bssrdf");

/// Timed passes per side (the figure is the fastest).
const PASSES: usize = 61;
/// Sweeps over the N inputs per pass.
const SWEEPS: usize = 2;

/// One sweep of a query over the N inputs, writing each result to `out` (no dependency
/// between calls, so a fast query is not held to the latency of an accumulator).
fn per_call(mut f: impl FnMut(usize) -> f32) -> impl FnMut(&mut [f32]) {
    move |out: &mut [f32]| {
        for (i, o) in out.iter_mut().enumerate() {
            *o = f(i);
        }
    }
}

/// ns per call (per output element) of one pass: `SWEEPS` sweeps filling `out`.
fn pass(sweep: &mut impl FnMut(&mut [f32]), out: &mut [f32]) -> f64 {
    let start = Instant::now();
    for _ in 0..SWEEPS {
        sweep(out);
        // Every sweep's results are observed, so none can be skipped.
        black_box(&mut *out);
    }
    start.elapsed().as_secs_f64() * 1e9 / (SWEEPS * out.len()) as f64
}

/// Best-of-`PASSES` ns per call of ours and the baseline, interleaved pass by pass.
fn compare(mut ours: impl FnMut(&mut [f32]), mut base: impl FnMut(&mut [f32])) -> (f64, f64) {
    let mut out = vec![0.0f32; N];
    // One untimed pass of each warms caches and branch predictors.
    pass(&mut ours, &mut out);
    pass(&mut base, &mut out);
    let (mut o, mut b) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..PASSES {
        o = o.min(pass(&mut ours, &mut out));
        b = b.min(pass(&mut base, &mut out));
    }
    (o, b)
}

/// Prints one figure: its speed-up and both sides' ns per call.
fn report(name: &str, baseline: &str, (ours, base): (f64, f64)) {
    println!("speedup.{name} {:.3}", base / ours);
    println!("ns.{name} {ours:.2}");
    println!("ns.{baseline} {base:.2}");
}

/// Reports a figure against the pbrt-style baseline.
fn vs_pbrt(name: &str, ours: impl FnMut(usize) -> f32, base: impl FnMut(usize) -> f32) {
    report(
        name,
        &format!("pbrt_{name}"),
        compare(per_call(ours), per_call(base)),
    );
}

fn main() {
    let t = Table::from_bytes(PBD).expect("embedded table is valid");
    let pbrt = PbrtStyleTable::pbd();
    eprintln!(
        "pbrt-style baseline built in {:.2} s (exact PBD, η = 1.33; {} bytes)",
        pbrt.build_time().as_secs_f64(),
        pbrt.size_bytes()
    );
    let x = inputs(&t, N);

    // Table queries, a random albedo per call.
    vs_pbrt(
        "table_sample",
        |i| t.sample(black_box(x.albedo[i]), black_box(x.u[i])),
        |i| pbrt.sample(black_box(x.albedo[i]), black_box(x.u[i])),
    );
    vs_pbrt(
        "table_profile",
        |i| t.profile(black_box(x.albedo[i]), black_box(x.r[i])),
        |i| pbrt.profile(black_box(x.albedo[i]), black_box(x.r[i])),
    );
    vs_pbrt(
        "table_pdf",
        |i| t.pdf(black_box(x.albedo[i]), black_box(x.r[i])),
        |i| pbrt.pdf(black_box(x.albedo[i]), black_box(x.r[i])),
    );
    vs_pbrt(
        "table_albedo_from_rho_eff",
        |i| t.albedo_from_rho_eff(black_box(x.rho[i])),
        |i| pbrt.albedo_from_rho_eff(black_box(x.rho[i])),
    );
    vs_pbrt(
        "table_r_max",
        |i| t.r_max(black_box(x.albedo[i]), 0.999),
        |i| pbrt.r_max(black_box(x.albedo[i]), 0.999),
    );

    // The same table decoded once into f32 cubics (PreparedTable): a random albedo per call.
    let mut storage = vec![[0.0f32; 4]; PreparedTable::storage_len(&t)];
    let mut prep = f64::INFINITY;
    for _ in 0..20 {
        let start = Instant::now();
        black_box(
            t.prepare(black_box(&mut storage))
                .expect("storage_len cubics"),
        );
        prep = prep.min(start.elapsed().as_secs_f64() * 1e9);
    }
    println!("ns.prepared_build {prep:.0}");
    println!("bytes.prepared {}", storage.len() * 16);
    let p = t.prepare(&mut storage).expect("storage_len cubics");
    vs_pbrt(
        "prepared_sample",
        |i| p.sample(black_box(x.albedo[i]), black_box(x.u[i])),
        |i| pbrt.sample(black_box(x.albedo[i]), black_box(x.u[i])),
    );
    vs_pbrt(
        "prepared_profile",
        |i| p.profile(black_box(x.albedo[i]), black_box(x.r[i])),
        |i| pbrt.profile(black_box(x.albedo[i]), black_box(x.r[i])),
    );
    vs_pbrt(
        "prepared_pdf",
        |i| p.pdf(black_box(x.albedo[i]), black_box(x.r[i])),
        |i| pbrt.pdf(black_box(x.albedo[i]), black_box(x.r[i])),
    );
    vs_pbrt(
        "prepared_albedo_from_rho_eff",
        |i| p.albedo_from_rho_eff(black_box(x.rho[i])),
        |i| pbrt.albedo_from_rho_eff(black_box(x.rho[i])),
    );
    vs_pbrt(
        "prepared_r_max",
        |i| p.r_max(black_box(x.albedo[i]), 0.999),
        |i| pbrt.r_max(black_box(x.albedo[i]), 0.999),
    );

    // Per texel (colour from a texture at every hit, so no Material can be built): invert the
    // three colours, pick a channel, sample it, and the three-channel pdf of that radius, in
    // physical units (mean free paths 1, 0.5, 0.25). Ours on the prepared table, the
    // baseline's on its own inversion and queries.
    let mfp = [1.0f32, 0.5, 0.25];
    let texel = |i: usize| [x.rho[i], x.rho[(i + 1) % N], x.rho[(i + 2) % N]];
    vs_pbrt(
        "texel_rgb_step",
        |i| {
            let rho = black_box(texel(i));
            let a = rho.map(|r| p.albedo_for_rho_eff(r));
            let u3 = black_box(x.u[i]) * 3.0;
            let c = usize::from(u3 >= 1.0) + usize::from(u3 >= 2.0);
            let r = p.sample(a[c], u3 - c as f32) * mfp[c];
            (0..3)
                .map(|k| p.pdf(a[k], r / mfp[k]) / mfp[k])
                .sum::<f32>()
                / 3.0
        },
        |i| {
            let rho = black_box(texel(i));
            let a = rho.map(|r| pbrt.albedo_from_rho_eff(r));
            let u3 = black_box(x.u[i]) * 3.0;
            let c = (u3 as usize).min(2);
            let r = pbrt.sample(a[c], u3 - c as f32) * mfp[c];
            (0..3)
                .map(|k| pbrt.pdf(a[k], r / mfp[k]) / mfp[k])
                .sum::<f32>()
                / 3.0
        },
    );

    // A material built once: three albedos near 1, σ't = 1 (radii in the baseline's optical
    // units); the baseline answers at the channel's fixed albedo.
    let albedo = [0.99f32, 0.999, 0.9999];
    let m = Material::from_albedo(t, Vec3::from_array(albedo), Vec3::ONE, 1.33);
    let ch: Vec<usize> = (0..N).map(|i| i % 3).collect();
    let r: Vec<f32> = (0..N).map(|i| m.sample(ch[i], x.u[i])).collect();
    // What preparing a material costs (blending its rows and fitting its interval tables), and
    // its size: the price of the material figures below (per texel, build one only when it
    // serves several queries; otherwise use the table path).
    let mut build = f64::INFINITY;
    for k in 0..20 {
        let a = Vec3::from_array(albedo) - Vec3::splat(1e-4 * k as f32);
        let start = Instant::now();
        black_box(Material::from_albedo(t, black_box(a), Vec3::ONE, 1.33));
        build = build.min(start.elapsed().as_secs_f64() * 1e9);
    }
    println!("ns.material_build {build:.0}");
    println!("bytes.material {}", std::mem::size_of::<Material<'_>>());
    vs_pbrt(
        "material_sample",
        |i| m.sample(black_box(ch[i]), black_box(x.u[i])),
        |i| pbrt.sample(albedo[black_box(ch[i])], black_box(x.u[i])),
    );
    // Many radii of one channel: the lane-parallel slice call against the baseline's loop at
    // that channel's albedo.
    let ours = |out: &mut [f32]| m.sample_many(1, black_box(&x.u), out);
    let base = |out: &mut [f32]| {
        for (o, &u) in out.iter_mut().zip(black_box(&x.u)) {
            *o = pbrt.sample(albedo[1], u);
        }
    };
    report(
        "material_sample_many",
        "pbrt_material_sample_many",
        compare(ours, base),
    );
    vs_pbrt(
        "material_pdf",
        |i| m.pdf_channel(black_box(ch[i]), black_box(r[i])),
        |i| pbrt.pdf(albedo[black_box(ch[i])], black_box(r[i])),
    );
    vs_pbrt(
        "material_profile",
        |i| m.profile_channel(black_box(ch[i]), black_box(r[i])),
        |i| pbrt.profile(albedo[black_box(ch[i])], black_box(r[i])),
    );
    // One channel-MIS sample and the three-channel pdf of the radius it returns: from one
    // lookup (`sample_radius_pdf`), and as two (the sample, then `pdf_radius` at its radius).
    vs_pbrt(
        "material_rgb_step",
        |i| {
            let (_, r, pdf) = m.sample_radius_pdf(black_box(x.u[i]));
            // Both outputs observed (the radius's bits folded in add one operation).
            pdf + r * 0.0
        },
        |i| {
            let u3 = black_box(x.u[i]) * 3.0;
            let c = (u3 as usize).min(2);
            let r = pbrt.sample(albedo[c], u3 - c as f32);
            (pbrt.pdf(albedo[0], r) + pbrt.pdf(albedo[1], r) + pbrt.pdf(albedo[2], r)) / 3.0
        },
    );
    vs_pbrt(
        "material_rgb_step_two_lookups",
        |i| {
            let (_, r) = m.sample_radius(black_box(x.u[i]));
            m.pdf_radius(r)
        },
        |i| {
            let u3 = black_box(x.u[i]) * 3.0;
            let c = (u3 as usize).min(2);
            let r = pbrt.sample(albedo[c], u3 - c as f32);
            (pbrt.pdf(albedo[0], r) + pbrt.pdf(albedo[1], r) + pbrt.pdf(albedo[2], r)) / 3.0
        },
    );
    // The same step for a wavefront of hits on one material: the lane-parallel slice call.
    let mut pdf_out = vec![0.0f32; N];
    let ours = |out: &mut [f32]| {
        m.sample_radius_many(black_box(&x.u), out, &mut pdf_out);
        black_box(&mut pdf_out);
    };
    let base = |out: &mut [f32]| {
        for (o, &u) in out.iter_mut().zip(black_box(&x.u)) {
            let u3 = u * 3.0;
            let c = (u3 as usize).min(2);
            let r = pbrt.sample(albedo[c], u3 - c as f32);
            *o = (pbrt.pdf(albedo[0], r) + pbrt.pdf(albedo[1], r) + pbrt.pdf(albedo[2], r)) / 3.0;
        }
    };
    report(
        "material_rgb_step_many",
        "pbrt_material_rgb_step_many",
        compare(ours, base),
    );
    // Ours is precomputed per channel when the material is built (a load); the baseline takes
    // a second sample at u = 0.999 per call, as pbrt bounds its probe rays.
    vs_pbrt(
        "material_r_max",
        |i| black_box(&m).r_max()[black_box(ch[i])],
        |i| pbrt.r_max(albedo[black_box(ch[i])], 0.999),
    );

    // Many radii for one albedo: our blended-row slice call against the baseline in a loop.
    let a = x.albedo[7];
    let ours = |out: &mut [f32]| t.sample_many(black_box(a), black_box(&x.u), out);
    let base = |out: &mut [f32]| {
        let a = black_box(a);
        for (o, &u) in out.iter_mut().zip(black_box(&x.u)) {
            *o = pbrt.sample(a, u);
        }
    };
    report("slice_sample", "pbrt_slice_sample", compare(ours, base));
    let ours = |out: &mut [f32]| p.sample_many(black_box(a), black_box(&x.u), out);
    let base = |out: &mut [f32]| {
        let a = black_box(a);
        for (o, &u) in out.iter_mut().zip(black_box(&x.u)) {
            *o = pbrt.sample(a, u);
        }
    };
    report(
        "prepared_slice_sample",
        "pbrt_prepared_slice_sample",
        compare(ours, base),
    );

    // Burley: the table's sample against the closed form at each input's d = 1/s(A(α')).
    let tb = Table::from_bytes(BURLEY).expect("embedded table is valid");
    let xb = inputs(&tb, N);
    let d: Vec<f32> = xb.albedo.iter().map(|&a| burley_d(a)).collect();
    report(
        "burley_sample_vs_closed_form",
        "burley_closed_form",
        compare(
            per_call(|i| tb.sample(black_box(xb.albedo[i]), black_box(xb.u[i]))),
            per_call(|i| burley_sample_f32(black_box(d[i]), black_box(xb.u[i]))),
        ),
    );
    let mut storage = vec![[0.0f32; 4]; PreparedTable::storage_len(&tb)];
    let pb = tb.prepare(&mut storage).expect("storage_len cubics");
    report(
        "burley_prepared_sample_vs_closed_form",
        "burley_closed_form",
        compare(
            per_call(|i| pb.sample(black_box(xb.albedo[i]), black_box(xb.u[i]))),
            per_call(|i| burley_sample_f32(black_box(d[i]), black_box(xb.u[i]))),
        ),
    );
}
