//! Every default table in `tables/` against its exact model, at the issue-3 targets, with the
//! thorough plan (dense off-grid albedos, extra ones in [0.99, 0.9999]).

use bssrdf_generator::accuracy::{Plan, measure};
use bssrdf_generator::bake::spec_from_header;
use bssrdf_runtime::{Precision, Table};
use bssrdf_tests::{assert_targets, read_table};

fn check(name: &str) {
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
    assert_targets(name, &measure(model.as_ref(), &t, &Plan::THOROUGH));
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
