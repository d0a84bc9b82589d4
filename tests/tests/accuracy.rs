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

#[test]
fn pbd_eta_1_33_g_0_8() {
    check_g_0_8("pbd-eta1.33-g0.8.bssrdf");
}
#[test]
fn pbd_eta_1_4_g_0_8() {
    check_g_0_8("pbd-eta1.4-g0.8.bssrdf");
}

/// The Monte Carlo tables at g = 0.8 against their models, at the diffusion tables' targets on
/// the bake's `Plan::QUICK`. They missed the profile lines before issue 18's fourth pass (3.5e-3
/// / 4.5e-3 core, 2.8e-2 / 2.0e-2 tail): the forward-scattering grid (r₀ = 5e-3, k = 7) took
/// single scattering's dip near the origin into the radial nodes, and the model became smooth
/// in α' (tent-shared bins, λ averaged over albedos, a wider ease past the tail's end). Not in
/// CI: rebuilding each model is its run, 2²¹ white photons and 2²⁵ short walks (≈ 5 min a
/// table on 2 quiet cores); CI re-bakes both tables byte for byte instead
/// (`tables/regenerate.sh`), so the bytes measured here are the bytes shipped. `cargo test
/// --release -p bssrdf-tests --test accuracy -- --ignored monte_carlo_g_0_8`.
#[test]
#[ignore = "≈ 10 min: both models' runs"]
fn monte_carlo_g_0_8() {
    for name in ["mc-eta1.33-g0.8.bssrdf", "mc-eta1.4-g0.8.bssrdf"] {
        let bytes = read_table(name);
        assert!(bytes.len() <= 32 * 1024);
        let t = Table::from_bytes(&bytes).expect("valid table");
        let model = spec_from_header(t.header()).build();
        assert_targets(name, &measure(model.as_ref(), &t, &Plan::QUICK));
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
