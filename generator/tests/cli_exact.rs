//! The `exact` command end to end: values, keys, batch mode and bad input.

mod common;

use bssrdf_generator::models::{MIN_PHOTONS, Model, ModelKind, ModelSpec, TotalModel};
use common::{json, run, run_with_stdin};
use std::collections::BTreeMap;

#[test]
fn json_has_exactly_the_asked_keys() {
    let (rc, out, _) = run(&[
        "exact",
        "--model",
        "dipole",
        "--eta",
        "1.3",
        "--albedo",
        "0.9",
        "--radius",
        "1",
        "--u",
        "0.5",
        "--rho-eff",
        "0.3",
        "--json",
    ]);
    assert_eq!(rc, 0);
    let v = json(&out);
    let mut keys: Vec<_> = v.as_object().unwrap().keys().cloned().collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "albedo",
            "albedo_from_rho_eff",
            "cdf",
            "pdf",
            "profile",
            "r_max",
            "rho_eff",
            "sample"
        ]
    );
    // The published value (Jensen et al. 2001 dipole, η = 1.3, α' = 0.9).
    assert!((v["rho_eff"].as_f64().unwrap() - 0.299129).abs() < 5e-7);
    // Without --radius/--u/--rho-eff only the three row values appear.
    let (_, out, _) = run(&["exact", "--model", "burley", "--albedo", "0.5", "--json"]);
    let v = json(&out);
    assert_eq!(v.as_object().unwrap().len(), 3);
}

#[test]
fn text_output_is_key_value_lines() {
    let (rc, out, _) = run(&[
        "exact",
        "--model",
        "better-dipole",
        "--eta",
        "1.3",
        "--albedo",
        "0.9",
    ]);
    assert_eq!(rc, 0);
    let rho: f64 = out
        .lines()
        .find_map(|l| l.strip_prefix("rho_eff "))
        .expect("rho_eff line")
        .parse()
        .unwrap();
    assert!((rho - 0.270317).abs() < 5e-7);
}

#[test]
fn batch_answers_each_line_and_names_the_bad_one() {
    let input = "{\"albedo\":0.9,\"radius\":1.5,\"u\":0.3}\n\n{\"albedo\":0.5}\n{\"albedo\":1.5}\n";
    let (rc, out, err) = run_with_stdin(
        &["exact", "--model", "burley", "--stdin"],
        Some(input.as_bytes()),
    );
    assert_eq!(rc, 2);
    // One output line per question (the blank line is not one): two answers, one error record.
    let lines: Vec<_> = out.lines().collect();
    assert_eq!(lines.len(), 3, "{out}");
    let first = json(lines[0]);
    let u = first["cdf"].as_f64().unwrap();
    assert!(u > 0.0 && u < 1.0);
    let bad = json(lines[2]);
    assert_eq!(bad["line"].as_u64(), Some(4));
    assert!(bad["error"].as_str().unwrap().contains("1.5"), "{bad}");
    assert!(err.contains("line 4") && err.contains("1.5"), "{err}");
    let (rc, _, err) = run_with_stdin(
        &["exact", "--model", "dipole", "--stdin"],
        Some("{albedo\n".as_bytes()),
    );
    assert_eq!(rc, 2);
    assert!(err.contains("line 1"), "{err}");
    let (rc, _, err) = run_with_stdin(
        &["exact", "--model", "dipole", "--stdin"],
        Some("{\"albedo\":0.5,\"radiu\":1}\n".as_bytes()),
    );
    assert_eq!(rc, 2, "unknown field must be rejected");
    assert!(err.contains("radiu"), "{err}");
}

#[test]
fn batch_goes_on_past_bad_lines_unless_fail_fast() {
    let input = "{\"albedo\":2}\n{\"albedo\":0.5}\n{albedo\n{\"albedo\":0.9,\"u\":0.5}\n";
    let (rc, out, err) = run_with_stdin(
        &["exact", "--model", "dipole", "--stdin"],
        Some(input.as_bytes()),
    );
    assert_eq!(rc, 2, "any failed line fails the batch");
    let lines: Vec<_> = out.lines().map(json).collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[0]["line"].as_u64(), Some(1));
    assert!(lines[1]["rho_eff"].as_f64().unwrap() > 0.0);
    assert_eq!(lines[2]["line"].as_u64(), Some(3));
    assert!(lines[3]["sample"].as_f64().unwrap() > 0.0);
    assert!(
        err.contains("2 of 4 lines failed") && err.contains("line 1"),
        "{err}"
    );
    // --fail-fast: the first bad line stops the batch, nothing after it is answered.
    let (rc, out, err) = run_with_stdin(
        &["exact", "--model", "dipole", "--stdin", "--fail-fast"],
        Some(input.as_bytes()),
    );
    assert_eq!(rc, 2);
    assert_eq!(out.lines().count(), 0, "{out}");
    assert!(err.contains("line 1"), "{err}");
    // All good: exit 0.
    let (rc, out, _) = run_with_stdin(
        &["exact", "--model", "dipole", "--stdin"],
        Some("{\"albedo\":0.5}\n{\"albedo\":0.7}\n".as_bytes()),
    );
    assert_eq!((rc, out.lines().count()), (0, 2));
    // --fail-fast needs --stdin.
    let (rc, _, err) = run(&[
        "exact",
        "--model",
        "dipole",
        "--albedo",
        "0.5",
        "--fail-fast",
    ]);
    assert_eq!(rc, 2);
    assert!(err.contains("--stdin"), "{err}");
}

#[test]
fn bad_values_exit_2_with_one_line_naming_them() {
    for (args, needle) in [
        (vec!["--model", "dipole", "--albedo", "1.5"], "1.5"),
        (vec!["--model", "dipole", "--albedo", "-0.1"], "-0.1"),
        (vec!["--model", "dipole", "--albedo", "nan"], "nan"),
        (vec!["--model", "dipole", "--albedo", "inf"], "inf"),
        (
            vec!["--model", "dipole", "--albedo", "0.5", "--eta", "0"],
            "eta",
        ),
        (
            vec!["--model", "dipole", "--albedo", "0.5", "--eta", "-2"],
            "-2",
        ),
        (vec!["--model", "pbd", "--albedo", "0.5", "--g", "1"], "g"),
        (
            vec!["--model", "dipole", "--albedo", "0.5", "--radius", "-1"],
            "-1",
        ),
        (
            vec!["--model", "dipole", "--albedo", "0.5", "--u", "1.01"],
            "1.01",
        ),
        (
            vec!["--model", "dipole", "--albedo", "0.5", "--rho-eff", "5"],
            "5",
        ),
        (vec!["--model", "wax", "--albedo", "0.5"], "wax"),
        (
            vec![
                "--model",
                "burley",
                "--burley-fit",
                "best",
                "--albedo",
                "0.5",
            ],
            "best",
        ),
    ] {
        let mut full = vec!["exact"];
        full.extend(args.iter().copied());
        let (rc, out, err) = run(&full);
        assert_eq!(rc, 2, "{args:?}");
        assert!(out.is_empty(), "{args:?}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn sample_and_cdf_agree() {
    let (_, out, _) = run(&[
        "exact", "--model", "pbd", "--albedo", "0.95", "--u", "0.7", "--json",
    ]);
    let r = json(&out)["sample"].as_f64().unwrap();
    let (_, out, _) = run(&[
        "exact",
        "--model",
        "pbd",
        "--albedo",
        "0.95",
        "--radius",
        &r.to_string(),
        "--json",
    ]);
    let u = json(&out)["cdf"].as_f64().unwrap();
    assert!((u - 0.7).abs() < 1e-12, "{u}");
}

/// The classical dipole's ρ_eff in physical units (Jensen et al. 2001), written out here.
fn dipole_rho_eff(sigma_a: f64, sigma_s_prime: f64, eta: f64) -> f64 {
    let st = sigma_a + sigma_s_prime;
    let fdr = -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta;
    let a = (1.0 + fdr) / (1.0 - fdr);
    let s_tr = (3.0 * sigma_a * st).sqrt();
    let zr = 1.0 / st;
    let zv = zr * (1.0 + 4.0 * a / 3.0);
    0.5 * (sigma_s_prime / st) * ((-s_tr * zr).exp() + (-s_tr * zv).exp())
}

#[test]
fn material_presets_answer_per_channel_in_mm() {
    let (rc, out, err) = run(&[
        "exact",
        "--model",
        "dipole",
        "--material",
        "skin1",
        "--json",
    ]);
    assert_eq!(rc, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["material"], "skin1");
    assert_eq!(v["unit"], "mm");
    assert_eq!(v["eta"], 1.3); // the preset's
    // skin1 (CSV): σ's = 0.74 0.88 1.01, σa = 0.032 0.17 0.48 per mm.
    let ss = [0.74, 0.88, 1.01];
    let sa = [0.032, 0.17, 0.48];
    for c in 0..3 {
        let st = ss[c] + sa[c];
        assert!((v["sigma_t_prime"][c].as_f64().unwrap() - st).abs() < 1e-12);
        assert!((v["albedo"][c].as_f64().unwrap() - ss[c] / st).abs() < 1e-12);
        let rho = v["rho_eff"][c].as_f64().unwrap();
        assert!(
            (rho - dipole_rho_eff(sa[c], ss[c], 1.3)).abs() < 1e-12,
            "{rho}"
        );
        assert!(v["r_max"][c].as_f64().unwrap() > 0.0);
    }
    // r_max in mm is the optical r_max over σ't: compare with the optical query.
    let (_, opt, _) = run(&[
        "exact",
        "--model",
        "dipole",
        "--eta",
        "1.3",
        "--albedo",
        &format!("{}", 0.74 / 0.772),
        "--json",
    ]);
    let r_opt = json(&opt)["r_max"].as_f64().unwrap();
    assert!((v["r_max"][0].as_f64().unwrap() * 0.772 - r_opt).abs() < 1e-9 * r_opt);
    // --eta overrides the preset's.
    let (_, out2, _) = run(&[
        "exact",
        "--model",
        "dipole",
        "--material",
        "skin1",
        "--eta",
        "1.5",
        "--json",
    ]);
    let v2 = json(&out2);
    assert_eq!(v2["eta"], 1.5);
    assert!((v2["rho_eff"][1].as_f64().unwrap() - dipole_rho_eff(0.17, 0.88, 1.5)).abs() < 1e-12);
}

#[test]
fn material_radius_and_u_are_physical() {
    let (rc, out, err) = run(&[
        "exact",
        "--model",
        "burley",
        "--material",
        "marble",
        "--radius",
        "2",
        "--u",
        "0.5",
        "--json",
    ]);
    assert_eq!(rc, 0, "{err}");
    let v = json(&out);
    for c in 0..3 {
        let st = v["sigma_t_prime"][c].as_f64().unwrap();
        let a = v["albedo"][c].as_f64().unwrap();
        let (_, opt, _) = run(&[
            "exact",
            "--model",
            "burley",
            "--albedo",
            &a.to_string(),
            "--radius",
            &(2.0 * st).to_string(),
            "--u",
            "0.5",
            "--json",
        ]);
        let o = json(&opt);
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        assert!(
            rel(
                v["profile"][c].as_f64().unwrap(),
                o["profile"].as_f64().unwrap() * st * st
            ) < 1e-12
        );
        assert!(
            rel(
                v["pdf"][c].as_f64().unwrap(),
                o["pdf"].as_f64().unwrap() * st
            ) < 1e-12
        );
        assert!(
            rel(
                v["sample"][c].as_f64().unwrap(),
                o["sample"].as_f64().unwrap() / st
            ) < 1e-12
        );
    }
}

#[test]
fn unknown_material_is_named() {
    let (rc, _, err) = run(&["exact", "--model", "dipole", "--material", "unobtainium"]);
    assert_eq!(rc, 2);
    assert!(
        err.contains("unobtainium") && err.contains("skin1"),
        "{err}"
    );
    let (rc, _, err) = run(&[
        "exact",
        "--model",
        "dipole",
        "--material",
        "skin1",
        "--albedo",
        "0.5",
    ]);
    assert_eq!(rc, 2, "{err}");
}

/// `exact --model mc` at (η, α') with `extra` options: its `key value` lines (the text form,
/// whose numbers Rust parses back to the printed bits; serde_json's parser may round the last
/// bit).
fn mc(eta: f64, albedo: f64, extra: &[&str]) -> BTreeMap<String, String> {
    let (eta, albedo) = (eta.to_string(), albedo.to_string());
    let mut args = vec!["exact", "--model", "mc", "--eta", &eta, "--albedo", &albedo];
    args.extend(extra);
    let (rc, out, err) = run(&args);
    assert_eq!(rc, 0, "{args:?}: {err}");
    out.lines()
        .map(|l| {
            let (k, v) = l.split_once(' ').expect("key value");
            (k.to_owned(), v.to_owned())
        })
        .collect()
}

fn num(v: &BTreeMap<String, String>, key: &str) -> f64 {
    v.get(key)
        .unwrap_or_else(|| panic!("{key} missing: {v:?}"))
        .parse()
        .unwrap()
}

/// The answers are `MonteCarloModel`'s, the one Monte Carlo estimator: with the bake's seed
/// (the default) and photons they are the model `bake --model mc` tabulates, bit for bit.
#[test]
fn monte_carlo_answers_are_the_tabulated_models() {
    let v = mc(
        1.0,
        0.9,
        &["--photons", "8192", "--radius", "1", "--u", "0.5"],
    );
    let keys: Vec<_> = v.keys().cloned().collect();
    assert_eq!(
        keys,
        [
            "albedo",
            "cdf",
            "collisions_per_photon",
            "diffuse_reflectance",
            "eta",
            "g",
            "model",
            "pdf",
            "photons",
            "profile",
            "profile_stderr",
            "r_max",
            "rho_eff",
            "rho_eff_stderr",
            "sample",
            "truncated"
        ]
    );
    // What `bake --model mc --eta 1 --mc-photons-log2 13` builds and tabulates (its profiles
    // through `TotalModel`, as the bake's).
    let spec = ModelSpec {
        eta: 1.0,
        mc_photons_log2: 13,
        ..ModelSpec::new(ModelKind::MonteCarlo)
    };
    let m = spec.monte_carlo();
    let total = TotalModel(Box::new(m.clone()));
    let p = total.at(0.9);
    let same = |key: &str, want: f64| {
        assert_eq!(num(&v, key).to_bits(), want.to_bits(), "{key}: {v:?}");
    };
    same("rho_eff", m.rho_eff(0.9));
    same("rho_eff_stderr", m.rho_eff_stderr(0.9));
    same("profile", p.profile(1.0));
    same("profile_stderr", m.profile_stderr(0.9, 1.0).unwrap());
    same("pdf", p.pdf(1.0));
    same("cdf", p.cdf(1.0));
    same("sample", p.sample(0.5));
    same("r_max", p.r_max(0.999));
    let run = m.run();
    assert_eq!(v["photons"], run.photons.to_string());
    assert_eq!(v["truncated"], run.truncated.to_string());
    same(
        "collisions_per_photon",
        run.collisions as f64 / run.photons as f64,
    );
    // The profile's standard error is the raw bin's: positive, and smaller than the value.
    let (r, se) = (num(&v, "profile"), num(&v, "profile_stderr"));
    assert!(se > 0.0 && se < r, "{r} ± {se}");
    // The same seed gives the same bits.
    assert_eq!(
        mc(
            1.0,
            0.9,
            &["--photons", "8192", "--radius", "1", "--u", "0.5"]
        ),
        v
    );
}

/// Another seed is an independent estimate of the same quantity; both agree with the exact
/// value within their standard errors, which shrink like 1/√N.
#[test]
fn monte_carlo_seeds_agree_within_their_standard_errors() {
    // η = 1, isotropic, a = 0.9: 1 − H(1)√(1 − a) = 0.414947 (Chandrasekhar; tests/monte_carlo.rs).
    let exact = 0.414947;
    let a = mc(1.0, 0.9, &["--photons", "16384"]);
    let b = mc(1.0, 0.9, &["--photons", "16384", "--seed", "7"]);
    let (ra, sa) = (num(&a, "rho_eff"), num(&a, "rho_eff_stderr"));
    let (rb, sb) = (num(&b, "rho_eff"), num(&b, "rho_eff_stderr"));
    assert_ne!(ra, rb, "seed 7 must be another run");
    assert!(
        (ra - rb).abs() < 4.0 * (sa * sa + sb * sb).sqrt(),
        "{ra} ± {sa} vs {rb} ± {sb}"
    );
    for (r, se) in [(ra, sa), (rb, sb)] {
        assert!((r - exact).abs() < 4.0 * se, "{r} ± {se}");
    }
    // A quarter of the photons, twice the standard error (up to the estimate's own noise).
    let c = mc(1.0, 0.9, &["--photons", "4096", "--seed", "7"]);
    let ratio = num(&c, "rho_eff_stderr") / sb;
    assert!((1.6..2.5).contains(&ratio), "stderr ratio {ratio}");
    // --target-stderr sizes the run from a pilot: the standard error it gets is the target's.
    let t = mc(1.0, 0.9, &["--target-stderr", "3e-3"]);
    let se = num(&t, "rho_eff_stderr");
    assert!(se > 0.75 * 3e-3 && se < 1.25 * 3e-3, "{se}");
    let n: u64 = t["photons"].parse().unwrap();
    assert!(n > 4096, "{n}");
    // At α' = 0 only single scattering remains (exact): no noise, the smallest run.
    let z = mc(1.33, 0.0, &["--target-stderr", "1e-3"]);
    assert_eq!(num(&z, "rho_eff_stderr"), 0.0);
    assert_eq!(z["photons"], MIN_PHOTONS.to_string());
}

#[test]
fn monte_carlo_reflectance_conventions_and_refusals() {
    // ρ_eff is per unit power entering (the models' convention); the diffuse reflectance per
    // incident power carries the entry Fresnel factor 1 − F(1) = 1 − ((η − 1)/(η + 1))².
    let v = mc(1.5, 0.9, &["--photons", "4096"]);
    let (rho, diffuse) = (num(&v, "rho_eff"), num(&v, "diffuse_reflectance"));
    assert!(
        (diffuse / rho - (1.0 - 0.04)).abs() < 1e-12,
        "{diffuse} / {rho}"
    );
    let (rc, _, err) = run(&["exact", "--model", "mc", "--albedo", "0.9", "--stdin"]);
    assert_eq!(rc, 2, "{err}");
}

/// Photon beam diffusion is not energy conserving: ρ_eff(α' = 1) ≈ 1.033 at η = 1.33, so a
/// ρ_eff above 1 is a legal request (issue 13), answered below α' = 1; above ρ_eff(1) the
/// answer is α' = 1.
#[test]
fn rho_eff_above_one_is_answered_up_to_the_models_maximum() {
    let albedo = |rho: &str| {
        let (code, out, err) = run(&[
            "exact",
            "--model",
            "pbd",
            "--albedo",
            "1",
            "--rho-eff",
            rho,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v = json(&out);
        (
            v["rho_eff"].as_f64().unwrap(),
            v["albedo_from_rho_eff"].as_f64().unwrap(),
        )
    };
    let (rho_max, a) = albedo("1.02");
    assert!(rho_max > 1.02, "ρ_eff(1) = {rho_max}");
    assert!(a > 0.99 && a < 1.0, "{a}");
    assert_eq!(albedo("1.2").1, 1.0);
}
