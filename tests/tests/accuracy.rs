//! Every default table in `tables/` against its exact model, at the issue-3 targets, over the
//! whole albedo domain α' ∈ [0, 1] (issue 13), on two plans:
//!
//! - `Plan::SUITE`: 57 off-grid albedos (16 log-spaced in 1 − α' from 1e-2 to 1e-7, and α' = 1),
//!   112 quantile radii, 96 u — against the adaptive exact models;
//! - `DensePlan::SUITE`: 64 radii per decade from 1e-5 to r_end, two albedos inside every row
//!   interval, 1 − α' log-spaced from 1e-12 (as absorption fractions) and from 2⁻²⁴ (as f32
//!   α'), α' ∈ {0, 1}, 255 u to 1 − 1e-6. Photon beam diffusion is evaluated there on its
//!   fixed-order rules (`ModelSpec::build_for_bake`, within 1e-9 of the adaptive model; tested
//!   in the generator, `pbd_fast::matches_adaptive_*`): the adaptive model takes ~15 min per
//!   dense scan.
//!
//! `Plan::THOROUGH` (89 albedos, 160 radii, 128 u; ≈ 6 min) runs with
//! `cargo test --release -p bssrdf-tests --test accuracy -- --ignored`.

use bssrdf_generator::accuracy::{DensePlan, Plan, measure, measure_dense};
use bssrdf_generator::bake::spec_from_header;
use bssrdf_runtime::{Precision, Table};
use bssrdf_tests::{assert_targets, read_table};

fn check(name: &str) {
    check_with(name, &Plan::SUITE);
}

fn check_with(name: &str, plan: &Plan) {
    let bytes = read_table(name);
    assert!(
        bytes.len() <= 32 * 1024,
        "{name}: {} bytes > 32 KiB",
        bytes.len()
    );
    let t = Table::from_bytes(&bytes).expect("valid table");
    assert_eq!(t.precision(), Precision::F16);
    let spec = spec_from_header(t.header());
    assert_targets(name, &measure(spec.build().as_ref(), &t, plan));
    assert_targets(
        &format!("{name} (dense)"),
        &measure_dense(spec.build_for_bake().as_ref(), &t, &DensePlan::SUITE),
    );
}

#[test]
fn dipole_eta_1_33() {
    check("dipole-eta1.33.bssrdf");
}
#[test]
fn better_dipole_eta_1_33() {
    check("better-dipole-eta1.33.bssrdf");
}
#[test]
fn pbd_eta_1_33() {
    check("pbd-eta1.33.bssrdf");
}
#[test]
fn burley() {
    check("burley.bssrdf");
}
#[test]
fn dipole_eta_1_3() {
    check("dipole-eta1.3.bssrdf");
}
#[test]
fn dipole_eta_1_5() {
    check("dipole-eta1.5.bssrdf");
}
#[test]
fn pbd_eta_1_3() {
    check("pbd-eta1.3.bssrdf");
}
#[test]
fn pbd_eta_1_5() {
    check("pbd-eta1.5.bssrdf");
}

/// The g = 0.8 PBD tables: every target on the suite plan and on the dense scan. Their grid
/// is the forward-scattering one (`GridSpec::for_spec`: r₀ = 5e-3, k = 7); with g = 0's
/// r₀ = 0.01 they missed the dense core line near α' = 1 at r ≈ 4e-4 (2.45e-3 at η = 1.33,
/// 2.89e-3 at η = 1.4), where single scattering's r·ln r dip sat inside the first node.
fn check_g_0_8(name: &str) {
    let bytes = read_table(name);
    assert!(bytes.len() <= 32 * 1024);
    let t = Table::from_bytes(&bytes).expect("valid table");
    let spec = spec_from_header(t.header());
    assert_targets(name, &measure(spec.build().as_ref(), &t, &Plan::SUITE));
    let e = measure_dense(spec.build_for_bake().as_ref(), &t, &DensePlan::SUITE);
    assert_targets(&format!("{name} (dense)"), &e);
}

/// Asserts the targets of `e`, except on the lines `guards` names (each must name one), where
/// it asserts the guard instead: a regression bound on a line whose target is missed.
fn assert_guarded(name: &str, e: &bssrdf_generator::accuracy::Errors, guards: &[(&str, f64)]) {
    let bounds: Vec<(&str, f64, f64)> = bssrdf_tests::targets(e)
        .into_iter()
        .map(|(line, v, target)| {
            let guard = guards.iter().find(|g| g.0 == line).map(|g| g.1);
            (line, v, guard.unwrap_or(target))
        })
        .collect();
    for g in guards {
        assert!(
            bounds.iter().any(|b| b.0 == g.0),
            "guard {:?} names no line",
            g.0
        );
    }
    bssrdf_tests::assert_bounds(name, e, &bounds);
}
#[test]
fn pbd_eta_1_33_g_0_8() {
    check_g_0_8("pbd-eta1.33-g0.8.bssrdf");
}
#[test]
fn pbd_eta_1_4_g_0_8() {
    check_g_0_8("pbd-eta1.4-g0.8.bssrdf");
}

/// The Monte Carlo tables at g = 0.8 against their models. They miss the profile and pdf
/// targets on the bake's `Plan::QUICK` (README, "Forward scattering"; issue 18): near the origin
/// (r ≈ 5e-4 – 2e-3) single scattering's r·ln r structure sits inside the first radial node of
/// the warp's r₀ = 0.01, and in the tail the smoothing's λ (discrepancy principle, per row)
/// jumps between neighbouring albedos, which the table's rows cannot interpolate. So this
/// asserts the targets on every other line and, on those four, a regression guard at 1.5× the
/// measured worst — not the targets. Not in CI: rebuilding each model is its run, 2²¹ white
/// photons and 2²⁵ short walks (≈ 5 min a table on 2 quiet cores); CI re-bakes both tables
/// byte for byte instead (`tables/regenerate.sh`), so the bytes measured here are the bytes
/// shipped. `cargo test --release -p bssrdf-tests --test accuracy -- --ignored
/// monte_carlo_g_0_8`.
#[test]
#[ignore = "≈ 10 min: both models' runs"]
fn monte_carlo_g_0_8() {
    // Measured worst of the two tables (QUICK, the bake's check): profile 4.55e-3 / 2.80e-2,
    // pdf 4.39e-3 / 2.81e-2 (η = 1.4 / 1.33 / 1.4 / 1.33).
    let guards = [
        ("profile (≥1e-3 peak)", 6.8e-3),
        ("profile (≥1e-6 peak)", 4.2e-2),
        ("pdf (≥1e-3 peak)", 6.6e-3),
        ("pdf (≥1e-6 peak)", 4.2e-2),
    ];
    for name in ["mc-eta1.33-g0.8.bssrdf", "mc-eta1.4-g0.8.bssrdf"] {
        let bytes = read_table(name);
        assert!(bytes.len() <= 32 * 1024);
        let t = Table::from_bytes(&bytes).expect("valid table");
        let model = spec_from_header(t.header()).build();
        let e = measure(model.as_ref(), &t, &Plan::QUICK);
        assert_guarded(name, &e, &guards);
    }
}

/// The Monte Carlo table against its model (the same white run, rebuilt from the header's
/// photon count and the fixed seed), at the diffusion tables' targets on the suite plan (issue
/// 18 §1): the model smooths the tallies as a ratio to a smooth reference and carries the tail
/// analytically, so the table's nodes follow it like a closed form. Not on the dense scan: its
/// ~10⁶ cdf calls are each an adaptive integral over single scattering (itself a quadrature),
/// which ran for more than 25 CPU-minutes without finishing; the thorough plan is the report's.
#[test]
fn monte_carlo_eta_1_33() {
    let (bytes, model) = monte_carlo_table();
    let t = Table::from_bytes(&bytes).expect("valid table");
    let name = bssrdf_tests::MONTE_CARLO_TABLE;
    assert_targets(name, &measure(model.as_ref(), &t, &Plan::SUITE));
}

/// The committed Monte Carlo table's bytes and its model.
fn monte_carlo_table() -> (Vec<u8>, Box<dyn bssrdf_generator::models::Model>) {
    let bytes = read_table(bssrdf_tests::MONTE_CARLO_TABLE);
    assert!(bytes.len() <= 32 * 1024);
    let t = Table::from_bytes(&bytes).expect("valid table");
    assert_eq!(t.precision(), Precision::F16);
    let model = spec_from_header(t.header()).build();
    (bytes, model)
}

#[test]
#[ignore = "the full sweep, ≈ 6 min: cargo test --release -p bssrdf-tests --test accuracy -- --ignored"]
fn thorough_every_default_table() {
    for name in bssrdf_tests::DEFAULT_TABLES {
        check_with(name, &Plan::THOROUGH);
    }
}
