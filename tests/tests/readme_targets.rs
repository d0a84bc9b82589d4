//! The README's accuracy table quotes the targets from their one definition,
//! `bssrdf_generator::accuracy::Targets::DEFAULT_TABLE` (which the suite asserts and the report
//! draws): its `target` column must say the same numbers.

use bssrdf_generator::accuracy::Targets;

#[test]
fn readme_target_column_is_targets_default_table() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"))
        .expect("README.md");
    let t = Targets::DEFAULT_TABLE;
    // (the README's line label, the bound it must show)
    let rows = [
        ("profile (≥1e-3 peak)", t.profile_core),
        ("profile (≥1e-6 peak)", t.profile_tail),
        ("cdf (abs)", t.cdf),
        ("sample \\|cdf(sample(u))−u\\|, u ≤ 0.999", t.sample),
        ("sample, u > 0.999", t.sample_top),
        ("ρ_eff (abs)", t.rho_eff),
        ("r_max(0.999) (rel)", t.r_max),
    ];
    for (label, bound) in rows {
        let prefix = format!("| {label} | ");
        let line = readme
            .lines()
            .find(|l| l.starts_with(&prefix))
            .unwrap_or_else(|| panic!("README has no accuracy row {label:?}"));
        let quoted = line[prefix.len()..].split(" |").next().unwrap_or("");
        assert_eq!(quoted, format!("{bound:.0e}"), "README row {label:?}");
    }
}
