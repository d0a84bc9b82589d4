//! The collision cap's bias near α' = 1, measured on a white run assembled from shard tallies
//! (`bake --model mc --shard K/N`), and what an analytic tail for the capped walks would give.
//!
//! `cargo run --release -p bssrdf-generator --example cap_tail -- part-*.tally`
//!
//! In a non-absorbing half-space the number K of collisions before exit has a K^(−3/2) tail, so
//! for walks stopped at the cap c, P(K > k | K > c) → √(c/k). The example checks that law
//! inside the run (T(k) = P(K > k) against T(c)·√(c/k) for k < c) and prints, per albedo, the
//! missing k > c mass the law predicts: T(c)·E[a^K | K > c] with
//! E = e^(−x) − √(πx)·erfc(√x), x = c·ln(1/a) — next to the standard error of ρ_eff.

use bssrdf_generator::tally;

/// erfc, Numerical Recipes' Chebyshev fit (relative error < 1.2e-7 everywhere).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

fn main() {
    let paths: Vec<String> = std::env::args().skip(1).collect();
    if paths.is_empty() {
        eprintln!("usage: cap_tail PART.tally...");
        std::process::exit(2);
    }
    let tallies: Vec<_> = paths
        .iter()
        .map(|p| match tally::read(std::path::Path::new(p)) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("{p}: {e:?}");
                std::process::exit(2);
            }
        })
        .collect();
    let (id, run) = match tally::merge(tallies) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("{e:?}");
            std::process::exit(2);
        }
    };
    let n = run.photons as f64;
    let cap = f64::from(id.collision_cap);
    let t_cap = run.truncated as f64 / n;
    println!(
        "η = {}, g = {}, 2^{} photons, cap {cap}: truncated T(c) = {t_cap:.5} ({} walks), {:.0} collisions/photon",
        id.spec.model.eta,
        id.spec.model.g,
        id.spec.model.mc_photons_log2,
        run.truncated,
        run.collisions as f64 / n
    );
    println!("\nThe K^(-3/2) law inside the run: T(k) = P(K > k) against T(c)·√(c/k)");
    println!("| k | T(k) | T(c)√(c/k) | ratio | ±1σ |");
    println!("|---|---|---|---|---|");
    for log2 in 10..=16 {
        let k = 1u32 << log2;
        let beyond = run.exits.iter().filter(|e| e.0 > k).count() as u64 + run.truncated;
        let t = beyond as f64 / n;
        let law = t_cap * (cap / f64::from(k)).sqrt();
        println!(
            "| 2^{log2} | {t:.6} | {law:.6} | {:.4} | {:.4} |",
            t / law,
            1.0 / (beyond as f64).sqrt()
        );
    }
    let model = bssrdf_generator::models::MonteCarloModel::from_run(run);
    use bssrdf_generator::models::Model;
    println!(
        "\nMissing mass per albedo (g = 0: a = α'): T(c)·E[a^K | K > c] against ρ_eff and its standard error"
    );
    println!("| 1 − α' | ρ_eff (capped) | missing | missing/ρ_eff | stderr/ρ_eff |");
    println!("|---|---|---|---|---|");
    for one_minus in [1e-3, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7, 0.0] {
        let albedo: f64 = 1.0 - one_minus;
        let x = cap * -(albedo.ln());
        let e = if x == 0.0 {
            1.0
        } else {
            (-x).exp() - (std::f64::consts::PI * x).sqrt() * erfc(x.sqrt())
        };
        let missing = t_cap * e;
        let rho = model.rho_eff(albedo);
        println!(
            "| {one_minus:.0e} | {rho:.6} | {missing:.2e} | {:.2e} | {:.2e} |",
            missing / rho,
            model.rho_eff_stderr(albedo) / rho
        );
    }
}
