//! The tables against the published reference values of DESIGN.md (not against the code's own
//! exact models), at the tables' accuracy targets.

use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use bssrdf_runtime::{Precision, Table};
use bssrdf_tests::read_table;

#[test]
fn classical_dipole_eta_1_3_effective_albedo() {
    let bytes = read_table("dipole-eta1.3.bssrdf");
    let t = Table::from_bytes(&bytes).unwrap();
    for (a, want) in [(0.9f32, 0.299129), (0.99, 0.644525), (0.999, 0.863916)] {
        let got = f64::from(t.rho_eff(a));
        assert!(
            (got - want).abs() <= 2e-4,
            "ρ_eff({a}) = {got}, published {want}"
        );
        // And the inversion returns the albedo.
        let back = t.albedo_from_rho_eff(want as f32);
        assert!(
            (back - a).abs() <= 2e-4,
            "albedo_from_rho_eff({want}) = {back}"
        );
    }
}

#[test]
fn better_dipole_eta_1_3_effective_albedo() {
    // No default table is baked at η = 1.3 for the better dipole: bake one (milliseconds).
    let mut model = ModelSpec::new(ModelKind::BetterDipole);
    model.eta = 1.3;
    let spec = BakeSpec {
        model,
        grid: GridSpec::for_model(ModelKind::BetterDipole),
    };
    let bytes = bake(&spec, &|| {}).encode(Precision::F16);
    let t = Table::from_bytes(&bytes).unwrap();
    let got = f64::from(t.rho_eff(0.9));
    assert!((got - 0.270317).abs() <= 2e-4, "ρ_eff(0.9) = {got}");
    // pbrt's polynomial moment fits give 0.270469: the table must be closer to the exact value.
    assert!((got - 0.270317).abs() < (got - 0.270469).abs());
}

#[test]
fn burley_quantiles_and_cdf() {
    // The normalised-diffusion profile depends on r/d only, so quantile ratios and cdf(16 d) are
    // the published sr values at every albedo (d = sr(0.5)/1.552 from the table itself).
    let bytes = read_table("burley.bssrdf");
    let t = Table::from_bytes(&bytes).unwrap();
    for a in [0.05f32, 0.3, 0.7, 0.9, 0.99, 0.999, 0.9999] {
        let r50 = f64::from(t.sample(a, 0.5));
        let d = r50 / 1.552;
        for (u, sr) in [(0.9f32, 6.062), (0.999, 19.860)] {
            let ratio = f64::from(t.sample(a, u)) / r50;
            let want = sr / 1.552;
            assert!(
                (ratio - want).abs() <= 2e-3 * want,
                "α'={a}: sample({u})/sample(0.5) = {ratio}, published {want}"
            );
        }
        let c = f64::from(t.cdf(a, (16.0 * d) as f32));
        assert!(
            (c - 0.9963790093708328).abs() <= 3e-4,
            "α'={a}: cdf(16 d) = {c}"
        );
    }
}
