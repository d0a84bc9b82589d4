//! Every default table in `tables/` against its exact model, at the issue-3 targets: in CI with
//! `Plan::SUITE` (56 off-grid albedos, 16 of them in [0.99, 0.9999], 112 quantile radii, 96 u),
//! and with `Plan::THOROUGH` (88 albedos, 160 radii, 128 u; ≈ 6 min) by
//! `cargo test --release -p bssrdf-tests --test accuracy -- --ignored`.

use bssrdf_generator::accuracy::{Plan, measure};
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
    let model = spec_from_header(t.header())
        .expect("diffusion model")
        .build();
    assert_targets(name, &measure(model.as_ref(), &t, plan));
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

#[test]
#[ignore = "the full sweep, ≈ 6 min: cargo test --release -p bssrdf-tests --test accuracy -- --ignored"]
fn thorough_every_default_table() {
    for name in bssrdf_tests::DEFAULT_TABLES {
        check_with(name, &Plan::THOROUGH);
    }
}
