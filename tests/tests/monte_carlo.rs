//! The Monte Carlo model against exact transport results that do not come from the walk:
//! Chandrasekhar's H function (η = 1, isotropic scattering), energy conservation without
//! absorption, and the single-scattering limit with a Fresnel boundary and anisotropy.

use bssrdf_generator::fresnel::dielectric;
use bssrdf_generator::monte_carlo::{Bins, Setup, simulate};
use bssrdf_generator::quad::integrate;

/// Gauss–Legendre nodes and weights on [0, 1] (Newton on P_n).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            (0.5 * (x + 1.0), 0.5 * w)
        })
        .collect()
}

/// Chandrasekhar's H(μ) for isotropic scattering with single-scattering albedo `a`, from the
/// fixed point 1/H(μ) = √(1 − a) + (a/2) ∫₀¹ μ' H(μ')/(μ + μ') dμ', on 200 Gauss nodes.
/// Returns H at the nodes and a closure-free evaluator for any μ.
fn h_function(a: f64) -> (Vec<(f64, f64)>, Vec<f64>) {
    let q = gauss_legendre(200);
    let mut h = vec![1.0; q.len()];
    for _ in 0..100_000 {
        let next: Vec<f64> = q
            .iter()
            .map(|&(mu, _)| {
                let s: f64 = q
                    .iter()
                    .zip(&h)
                    .map(|(&(m, w), &hj)| w * m * hj / (mu + m))
                    .sum();
                1.0 / ((1.0 - a).sqrt() + 0.5 * a * s)
            })
            .collect();
        let change = next
            .iter()
            .zip(&h)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        h = next;
        if change < 1e-14 {
            break;
        }
    }
    (q, h)
}

fn h_at(q: &[(f64, f64)], h: &[f64], a: f64, mu: f64) -> f64 {
    let s: f64 = q
        .iter()
        .zip(h)
        .map(|(&(m, w), &hj)| w * m * hj / (mu + m))
        .sum();
    1.0 / ((1.0 - a).sqrt() + 0.5 * a * s)
}

#[test]
fn h_function_solver_meets_its_moment_identity() {
    // ∫₀¹ H dμ = (2/a)(1 − √(1 − a)) (Chandrasekhar, Radiative Transfer, §28). (The fixed
    // point converges too slowly at a = 1 to use there; the walk's a = 1 check is energy.)
    for a in [0.3, 0.5, 0.7, 0.9, 0.95, 0.99] {
        let (q, h) = h_function(a);
        let m0: f64 = q.iter().zip(&h).map(|(&(_, w), &hj)| w * hj).sum();
        let want = 2.0 / a * (1.0 - (1.0 - a).sqrt());
        assert!((m0 - want).abs() < 2e-6, "a={a}: ∫H = {m0} vs {want}");
    }
}

#[test]
fn reflectance_matches_chandrasekhar_for_eta_1_isotropic() {
    // Semi-infinite medium, normal incidence: R = 1 − H(1)·√(1 − a).
    for (i, a) in [0.3, 0.5, 0.7, 0.9, 0.95, 0.99].into_iter().enumerate() {
        let (q, h) = h_function(a);
        let exact = 1.0 - h_at(&q, &h, a, 1.0) * (1.0 - a).sqrt();
        let setup = Setup {
            albedo: a,
            eta: 1.0,
            g: 0.0,
            photons: 1_000_000,
            seed: 100 + i as u64,
            analog: true,
        };
        let t = simulate(&setup, &Bins::log_linear(8, 0.1, 10.0), &|_| {});
        eprintln!(
            "a={a}: MC {:.6} ± {:.6}, H-function {exact:.6}, z = {:+.2}",
            t.reflectance,
            t.stderr,
            (t.reflectance - exact) / t.stderr
        );
        assert!(
            (t.reflectance - exact).abs() <= 3.0 * t.stderr,
            "a={a}: {} ± {} vs {exact}",
            t.reflectance,
            t.stderr
        );
    }
}

#[test]
fn without_absorption_no_energy_is_lost() {
    // a = 1: every photon that enters leaves (or is still walking at the collision cap, which
    // is counted); with a Fresnel boundary too, total internal reflection included.
    for (eta, g) in [(1.0, 0.0), (1.33, 0.0), (1.5, 0.6), (1.33, 0.8)] {
        let setup = Setup {
            albedo: 1.0,
            eta,
            g,
            photons: 20_000,
            seed: 5,
            analog: g != 0.0,
        };
        let t = simulate(&setup, &Bins::log_linear(8, 0.1, 10.0), &|_| {});
        let entered = 1.0 - dielectric(1.0, eta);
        let still_walking = t.truncated as f64 / setup.photons as f64 * entered;
        let total = t.reflectance + still_walking;
        assert!(
            (total - entered).abs() < 1e-12,
            "η={eta} g={g}: out {} + walking {still_walking} vs in {entered}",
            t.reflectance
        );
        // Walks still going at the cap: in a non-absorbing half-space P(K > c) ∝ c^(−1/2), and
        // with anisotropy g a walk of K collisions diffuses like (1 − g)K isotropic ones
        // (similarity), so the share at a fixed cap grows as 1/√(1 − g).
        eprintln!("η={eta} g={g}: {still_walking:.2e} still walking at the cap");
        assert!(
            still_walking < 5e-3 / (1.0 - g).sqrt(),
            "η={eta} g={g}: {still_walking} still walking"
        );
    }
}

#[test]
fn low_albedo_limit_is_single_scattering() {
    // As a → 0 only single scattering is left (derived in optical depth of σt): a photon
    // entering with weight T₀ = 1 − F(1), scattering at depth τ (density e^{−τ}) into the upward
    // direction of cosine μ with HG(−μ), escapes with e^{−τ/μ} and transmittance 1 − F_int(μ):
    //   R/a → T₀ · 2π ∫₀¹ HG(−μ) (1 − F_int(μ)) μ/(1 + μ) dμ.
    // Double scattering adds O(a²): at α' = 1e-4 below 0.1 % of R, the allowance added to 3σ.
    for (eta, g) in [(1.33, 0.0), (1.33, 0.5), (1.5, -0.3), (1.33, 0.8)] {
        let hg = |c: f64| {
            (1.0 - g * g) / (4.0 * std::f64::consts::PI * (1.0 + g * g - 2.0 * g * c).powf(1.5))
        };
        let inside = integrate(
            |mu| hg(-mu) * (1.0 - dielectric(mu, 1.0 / eta)) * mu / (1.0 + mu),
            0.0,
            1.0,
            1e-12,
            0.0,
        );
        // Split at the critical cosine for accuracy.
        let mu_c = (1.0 - 1.0 / (eta * eta)).sqrt();
        let inside_split = integrate(
            |mu| hg(-mu) * (1.0 - dielectric(mu, 1.0 / eta)) * mu / (1.0 + mu),
            mu_c,
            1.0,
            1e-12,
            0.0,
        );
        assert!((inside - inside_split).abs() < 1e-8);
        let t0 = 1.0 - dielectric(1.0, eta);
        let alpha = 1e-4; // reduced albedo; the single-scattering albedo a = σs/σt:
        let sigma_s = alpha / (1.0 - g);
        let a = sigma_s / (1.0 - alpha + sigma_s);
        let want = a * t0 * 2.0 * std::f64::consts::PI * inside_split;
        let setup = Setup {
            albedo: alpha,
            eta,
            g,
            photons: 5_000_000,
            seed: 9,
            analog: false,
        };
        let t = simulate(&setup, &Bins::log_linear(8, 0.1, 10.0), &|_| {});
        eprintln!(
            "η={eta} g={g}: MC {:.4e} ± {:.1e}, single scattering {want:.4e}",
            t.reflectance, t.stderr
        );
        assert!(
            (t.reflectance - want).abs() <= 3.0 * t.stderr + 1e-3 * want,
            "η={eta} g={g}: {} ± {} vs {want}",
            t.reflectance,
            t.stderr
        );
    }
}

/// The Monte Carlo model takes its one-collision exits from the single-scattering integral
/// instead of tallies; the walk's one-collision exits must be distributed like it, in total and
/// by radius, with a Fresnel boundary and with anisotropy (α' = 1, walks stopped after the
/// second collision, which does not touch the exits after the first).
#[test]
fn one_collision_exits_are_the_single_scattering_integral() {
    use bssrdf_generator::models::SingleScattering;
    use bssrdf_generator::monte_carlo::white_run_capped;
    let photons = 1u64 << 21;
    for (eta, g) in [(1.33, 0.0), (1.5, 0.6), (1.0, -0.3), (1.33, 0.8)] {
        let ss = SingleScattering::new(1.0, eta, g);
        let run = white_run_capped(eta, g, photons, 99, 2, &|_| {});
        // Exit radii in σ't units (the run stores mean free paths).
        let radii: Vec<f64> = run
            .exits
            .iter()
            .filter(|e| e.0 == 1)
            .map(|e| f64::from(e.1) / ss.sigma_t)
            .collect();
        let n = photons as f64;
        let p = ss.total_per_albedo();
        let k1 = radii.len() as f64;
        let z = (k1 - n * p) / (n * p * (1.0 - p)).sqrt();
        assert!(
            z.abs() < 4.0,
            "η={eta} g={g}: {k1} exits, expected {}, z={z:.2}",
            n * p
        );
        // By radius: 12 bins, log-spaced edges from 0.01 to 10 (plus the ends).
        let mut edges = vec![0.0];
        edges.extend((0..=11).map(|i| 0.01 * 1000f64.powf(i as f64 / 11.0)));
        edges.push(f64::INFINITY);
        for w in edges.windows(2) {
            let (a, b) = (w[0], w[1]);
            let hi = if b.is_finite() { b } else { 1e3 };
            let mass = integrate(
                |r| 2.0 * std::f64::consts::PI * ss.r_ss(r),
                a,
                hi,
                1e-10,
                0.0,
            );
            let expected = n * mass;
            let observed = radii.iter().filter(|&&r| r >= a && r < b).count() as f64;
            let z = (observed - expected) / expected.max(1.0).sqrt();
            assert!(
                z.abs() < 4.5,
                "η={eta} g={g} [{a:.3}, {b:.3}): {observed} vs {expected:.1} (z={z:.2})"
            );
        }
    }
}
