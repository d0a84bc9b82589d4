//! The runtime's engine layer (materials in physical units, Fresnel terms, presets) against the
//! exact f64 models and closed forms in the generator and in this file.

use bssrdf_generator::fresnel::dielectric;
use bssrdf_generator::models::{ModelKind, ModelSpec};
use bssrdf_generator::quad::integrate;
use bssrdf_runtime::fresnel::{Directional, first_moment, reflectance};
use bssrdf_runtime::{Material, PRESETS, Table};
use bssrdf_tests::read_table;
use glam::Vec3;

fn model_for(t: &Table<'_>) -> Box<dyn bssrdf_generator::models::Model> {
    let spec = ModelSpec::from_header(t.header());
    assert!(
        spec.kind != ModelKind::MonteCarlo,
        "no closed-form or quadrature model for {:?}",
        spec.kind
    );
    spec.build()
}

/// σ't from 0.01 to 100 per length unit: the physical queries match σ't² R(α', rσ't) etc. of the
/// exact model, within the table's own accuracy targets (profile 2e-3 relative where 2πrR is
/// ≥ 1e-3 of its peak, sample 3e-4 in cdf, r_max 2e-3 relative).
#[test]
fn physical_units_match_the_exact_model_from_0_01_to_100_per_unit() {
    for name in [
        "dipole-eta1.33.bssrdf",
        "better-dipole-eta1.33.bssrdf",
        "burley.bssrdf",
    ] {
        let bytes = read_table(name);
        let t = Table::from_bytes(&bytes).unwrap();
        let model = model_for(&t);
        let albedo = Vec3::new(0.2, 0.95, 0.9993);
        let exact: Vec<_> = (0..3).map(|c| model.at(f64::from(albedo[c]))).collect();
        for s in [0.01f32, 0.1, 1.0, 10.0, 100.0] {
            let m = Material::from_albedo(t, albedo, Vec3::new(s, 2.0 * s, 0.5 * s), 1.33);
            for c in 0..3 {
                let p = &exact[c];
                let sd = f64::from(m.sigma_t_prime()[c]);
                let peak = (1..400)
                    .map(|i| p.pdf(f64::from(i) * 0.02))
                    .fold(0.0f64, f64::max);
                for i in 1..200 {
                    let r_opt = p.sample(f64::from(i) / 200.0 * 0.998);
                    if p.pdf(r_opt) < 1e-3 * peak {
                        continue;
                    }
                    let r = (r_opt / sd) as f32;
                    let want = sd * sd * p.profile(f64::from(r) * sd);
                    let got = f64::from(m.profile(r)[c]);
                    assert!(
                        (got - want).abs() <= 2e-3 * want,
                        "{name} σ't={sd} α'={}: profile({r}) = {got}, exact {want}",
                        albedo[c]
                    );
                    let want_pdf = sd * p.pdf(f64::from(r) * sd);
                    let got_pdf = f64::from(m.pdf(r)[c]);
                    assert!((got_pdf - want_pdf).abs() <= 2e-3 * want_pdf, "{name} pdf");
                }
                for i in 0..=100 {
                    let u = (f64::from(i) + 0.5) / 101.0;
                    let r = f64::from(m.sample(c, u as f32)) * sd;
                    assert!((p.cdf(r) - u).abs() <= 3e-4, "{name} σ't={sd} sample u={u}");
                }
                let rm = f64::from(m.r_max()[c]) * sd;
                let want = p.r_max(0.999);
                assert!(
                    (rm - want).abs() <= 2e-3 * want,
                    "{name} r_max {rm} vs {want}"
                );
            }
        }
    }
}

/// The classical dipole's ρ_eff, written out here from Jensen et al. 2001 in physical units:
/// ρ_eff = (α'/2)(e^{−σtr z_r} + e^{−σtr z_v}), σtr = √(3 σa σ't), z_r = 1/σ't,
/// z_v = z_r (1 + 4A/3), A = (1 + F_dr)/(1 − F_dr), F_dr the polynomial fit.
fn dipole_rho_eff(sigma_a: f64, sigma_s_prime: f64, eta: f64) -> f64 {
    let st = sigma_a + sigma_s_prime;
    let alpha = sigma_s_prime / st;
    let fdr = -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta;
    let a = (1.0 + fdr) / (1.0 - fdr);
    let str_ = (3.0 * sigma_a * st).sqrt();
    let zr = 1.0 / st;
    let zv = zr * (1.0 + 4.0 * a / 3.0);
    0.5 * alpha * ((-str_ * zr).exp() + (-str_ * zv).exp())
}

#[test]
fn presets_have_the_classical_dipole_colour() {
    for p in &PRESETS {
        let name = match p.eta {
            1.3 => "dipole-eta1.3.bssrdf",
            1.5 => "dipole-eta1.5.bssrdf",
            other => panic!("no default dipole table at η = {other}"),
        };
        let bytes = read_table(name);
        let t = Table::from_bytes(&bytes).unwrap();
        let m = Material::from_preset(t, p);
        for c in 0..3 {
            let want = dipole_rho_eff(
                f64::from(p.sigma_a[c]),
                f64::from(p.sigma_s_prime[c]),
                f64::from(p.eta),
            );
            let got = f64::from(m.rho_eff()[c]);
            assert!(
                (got - want).abs() <= 2e-4,
                "{} channel {c}: ρ_eff {got} vs closed form {want}",
                p.name
            );
        }
    }
}

#[test]
fn fresnel_matches_the_generator() {
    for eta in [0.6f64, 0.9, 1.0, 1.1, 1.3, 1.33, 1.5, 2.0] {
        for i in 0..=1000 {
            // Compared at the f32 inputs, away from the TIR cosine (F has infinite slope there).
            let (mu32, eta32) = ((f64::from(i) / 1000.0) as f32, eta as f32);
            let (mu, eta_in) = (f64::from(mu32), f64::from(eta32));
            if eta_in < 1.0 && (mu - (1.0 - eta_in * eta_in).sqrt()).abs() < 1e-4 {
                continue;
            }
            let want = dielectric(mu, eta_in);
            let got = f64::from(reflectance(mu32, eta32));
            assert!((got - want).abs() < 2e-6, "η={eta} μ={mu}: {got} vs {want}");
        }
        // First moment by adaptive quadrature, split at the TIR cosine for η < 1.
        let f = |mu: f64| dielectric(mu, eta) * mu;
        let want = if eta < 1.0 {
            let mc = (1.0 - eta * eta).sqrt();
            integrate(f, 0.0, mc, 1e-13, 0.0) + integrate(f, mc, 1.0, 1e-13, 0.0)
        } else {
            integrate(f, 0.0, 1.0, 1e-13, 0.0)
        };
        let got = f64::from(first_moment(eta as f32));
        assert!((got - want).abs() < 2e-7, "η={eta}: moment {got} vs {want}");
        // The exit lobe integrates to 1 against cos over the hemisphere.
        let sw = Directional::new(eta as f32);
        let total = 2.0
            * std::f64::consts::PI
            * integrate(|mu| f64::from(sw.eval(mu as f32)) * mu, 0.0, 1.0, 1e-9, 0.0);
        assert!((total - 1.0).abs() < 1e-5, "η={eta}: ∫Sw cos = {total}");
    }
}
