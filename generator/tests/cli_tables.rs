//! `bake`, `export`, `inspect` and `query` end to end on small, fast tables.

mod common;

use common::{run as bake_cmd, run_with_stdin, s, scratch};
use std::path::PathBuf;

#[test]
fn bake_export_inspect_query_round_trip() {
    let d = scratch("roundtrip");
    let (t, exr, arch, t2) = (
        d.join("b.bssrdf"),
        d.join("b.exr"),
        d.join("b.arch"),
        d.join("b2.bssrdf"),
    );
    let (rc, out, err) = bake_cmd(&[
        "bake",
        "--model",
        "burley",
        "--albedo-rows",
        "24",
        "--radius-nodes",
        "32",
        "--u-nodes",
        "32",
        "-o",
        s(&t),
        "--exr",
        s(&exr),
        "--archive",
        s(&arch),
        "--quiet",
    ]);
    assert_eq!(rc, 0, "{err}");
    assert!(out.contains("bytes") && out.contains("sample"), "{out}");
    // Atomic writes leave nothing else behind.
    let mut names: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert_eq!(names, ["b.arch", "b.bssrdf", "b.exr"]);
    // EXR starts with the OpenEXR magic number.
    assert_eq!(
        &std::fs::read(&exr).unwrap()[..4],
        &[0x76, 0x2f, 0x31, 0x01]
    );
    // export re-encodes the archive to the same bytes without the model.
    let (rc, _, err) = bake_cmd(&["export", s(&arch), "-o", s(&t2), "--no-check"]);
    assert_eq!(rc, 0, "{err}");
    assert_eq!(std::fs::read(&t).unwrap(), std::fs::read(&t2).unwrap());
    let (rc, _, _) = bake_cmd(&[
        "export",
        s(&arch),
        "--precision",
        "f32",
        "-o",
        s(&t2),
        "--no-check",
    ]);
    assert_eq!(rc, 0);
    assert!(std::fs::read(&t2).unwrap().len() > std::fs::read(&t).unwrap().len());
    // inspect
    let (rc, out, _) = bake_cmd(&["inspect", s(&t), "--json"]);
    assert_eq!(rc, 0);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["model"], "burley");
    assert_eq!(v["checksum_ok"], true);
    assert_eq!(v["valid"], true);
    // query has the same keys as exact, and agrees with it to table accuracy.
    let q = [
        "--albedo",
        "0.95",
        "--radius",
        "1.5",
        "--u",
        "0.5",
        "--rho-eff",
        "0.6",
        "--json",
    ];
    let (rc, tq, _) = bake_cmd(&[&["query", s(&t)][..], &q[..]].concat());
    assert_eq!(rc, 0);
    let (_, eq, _) = bake_cmd(&[&["exact", "--model", "burley"][..], &q[..]].concat());
    let (tq, eq): (serde_json::Value, serde_json::Value) = (
        serde_json::from_str(tq.trim()).unwrap(),
        serde_json::from_str(eq.trim()).unwrap(),
    );
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<_> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&tq), keys(&eq));
    for k in ["rho_eff", "pdf", "cdf", "albedo_from_rho_eff"] {
        let (a, b) = (tq[k].as_f64().unwrap(), eq[k].as_f64().unwrap());
        assert!(
            (a - b).abs() <= 5e-3 * b.abs().max(1e-3),
            "{k}: table {a} vs exact {b}"
        );
    }
    // Batch mode through the table.
    let (rc, out, _) = run_with_stdin(
        &["query", s(&t), "--stdin"],
        Some(b"{\"albedo\":0.5,\"u\":0.25}\n{\"albedo\":0.99}\n"),
    );
    assert_eq!(rc, 0);
    assert_eq!(out.lines().count(), 2);
    // Table answers are f32: printed with the shortest digits that give the f32 back, in text
    // and JSON alike (not the 17 digits of the f64 widening).
    let bytes = std::fs::read(&t).unwrap();
    let table = bssrdf_runtime::Table::from_bytes(&bytes).unwrap();
    let want = table.sample(0.95f32, 0.5f32);
    for json in [false, true] {
        let mut args = vec!["query", s(&t), "--albedo", "0.95", "--u", "0.5"];
        if json {
            args.push("--json");
        }
        let (rc, out, _) = bake_cmd(&args);
        assert_eq!(rc, 0);
        let printed = if json {
            let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
            v["sample"].to_string()
        } else {
            out.lines()
                .find_map(|l| l.strip_prefix("sample "))
                .unwrap()
                .to_string()
        };
        assert_eq!(printed.parse::<f32>().unwrap(), want, "{printed}");
        assert_eq!(printed, format!("{want}"), "shortest round-trip digits");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn corrupt_or_missing_tables_fail_cleanly() {
    let d = scratch("corrupt");
    let t = d.join("c.bssrdf");
    let (rc, _, _) = bake_cmd(&[
        "bake",
        "--model",
        "dipole",
        "--albedo-rows",
        "16",
        "-o",
        s(&t),
        "--no-check",
        "-q",
    ]);
    assert_eq!(rc, 0);
    let mut b = std::fs::read(&t).unwrap();
    let n = b.len();
    b[n - 7] ^= 0x55;
    std::fs::write(&t, &b).unwrap();
    let (rc, out, _) = bake_cmd(&["inspect", s(&t)]);
    assert_eq!(rc, 2);
    assert!(out.contains("MISMATCH"), "{out}");
    let (rc, _, err) = bake_cmd(&["query", s(&t), "--albedo", "0.5"]);
    assert_eq!(rc, 2);
    assert!(err.contains("checksum"), "{err}");
    let (rc, _, err) = bake_cmd(&["query", s(&d.join("nope.bssrdf")), "--albedo", "0.5"]);
    assert_eq!(rc, 2, "a missing input is the user's error");
    assert!(err.contains("nope.bssrdf"), "{err}");
    std::fs::write(&t, b"short").unwrap();
    let (rc, _, err) = bake_cmd(&["inspect", s(&t)]);
    assert_eq!(rc, 2);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_bake_arguments_name_the_value() {
    for (args, needle) in [
        (vec!["--precision", "f8"], "f8"),
        (vec!["--albedo-rows", "2"], "2"),
        (vec!["--radius-nodes", "x"], "x"),
        (vec!["--eta", "0"], "eta"),
    ] {
        let mut full = vec![
            "bake",
            "--model",
            "dipole",
            "-o",
            "/nonexistent-dir/t.bssrdf",
        ];
        full.extend(args.iter().copied());
        let (rc, _, err) = bake_cmd(&full);
        assert_eq!(rc, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // An output in a missing directory is the user's error (exit 2), found before the bake,
    // and names the path.
    let (rc, _, err) = bake_cmd(&[
        "bake",
        "--model",
        "dipole",
        "--albedo-rows",
        "8",
        "-o",
        "/nonexistent-dir/t.bssrdf",
        "--no-check",
    ]);
    assert_eq!(rc, 2);
    assert!(err.contains("/nonexistent-dir/t.bssrdf"), "{err}");
}

#[test]
fn query_with_a_material_answers_per_channel() {
    let table = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tables/dipole-eta1.3.bssrdf");
    let (rc, out, err) = bake_cmd(&["query", s(&table), "--material", "skin1", "--json"]);
    assert_eq!(rc, 0, "{err}");
    assert!(err.is_empty(), "same η, no note: {err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    let (_, ex, _) = bake_cmd(&[
        "exact",
        "--model",
        "dipole",
        "--material",
        "skin1",
        "--json",
    ]);
    let e: serde_json::Value = serde_json::from_str(ex.trim()).unwrap();
    for c in 0..3 {
        let (a, b) = (
            v["rho_eff"][c].as_f64().unwrap(),
            e["rho_eff"][c].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 2e-4, "table {a} vs exact {b}");
        let (a, b) = (
            v["r_max"][c].as_f64().unwrap(),
            e["r_max"][c].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 2e-3 * b, "r_max table {a} vs exact {b}");
        assert_eq!(v["sigma_t_prime"][c], e["sigma_t_prime"][c]);
    }
    // A table at another η answers with its own, and says so.
    let other = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tables/dipole-eta1.5.bssrdf");
    let (rc, _, err) = bake_cmd(&["query", s(&other), "--material", "skin1"]);
    assert_eq!(rc, 0);
    assert!(err.contains("eta 1.5") && err.contains("skin1"), "{err}");
}

#[test]
fn report_writes_markdown_and_pngs() {
    let table = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tables/burley.bssrdf");
    let d = scratch("report");
    let (rc, out, err) = bake_cmd(&["report", s(&table), "-o", s(&d), "--quick"]);
    assert_eq!(rc, 0, "{err}");
    assert!(out.contains("| [burley.bssrdf]"), "{out}");
    let md = std::fs::read_to_string(d.join("report.md")).unwrap();
    for needle in [
        "profile (≥1e-3 peak)",
        "χ²",
        "profile.png",
        "error_map.png",
        "histogram.png",
        "rho_eff.png",
    ] {
        assert!(md.contains(needle), "report.md lacks {needle}");
    }
    for png in [
        "profile.png",
        "error_map.png",
        "histogram.png",
        "rho_eff.png",
    ] {
        let bytes = std::fs::read(d.join(png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png} is not a PNG");
        // IHDR: width and height as drawn.
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert!(w >= 900 && h >= 400, "{png}: {w}×{h}");
    }
    // A table that is not a table is named, exit 2, nothing written.
    let bad = d.join("bad.bssrdf");
    std::fs::write(&bad, b"not a table").unwrap();
    let out_dir = d.join("bad-out");
    let (rc, _, err) = bake_cmd(&["report", s(&bad), "-o", s(&out_dir)]);
    assert_eq!(rc, 2, "{err}");
    assert!(err.contains("bad.bssrdf"), "{err}");
    assert!(!out_dir.join("report.md").exists());
}

#[test]
fn monte_carlo_tables_go_through_the_same_pipeline() {
    let d = scratch("mc");
    let t = d.join("mc.bssrdf");
    let (rc, out, err) = bake_cmd(&[
        "bake",
        "--model",
        "mc",
        "--mc-photons-log2",
        "12",
        "--albedo-rows",
        "8",
        "--radius-nodes",
        "16",
        "--u-nodes",
        "16",
        "--rho-nodes",
        "16",
        "--quiet",
        "--no-check",
        "-o",
        s(&t),
    ]);
    assert_eq!(rc, 0, "{err}");
    assert!(out.contains("mc"), "{out}");
    let (rc, out, _) = bake_cmd(&["inspect", s(&t), "--json"]);
    assert_eq!(rc, 0);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["model"], "mc");
    assert_eq!(
        v["variant"], 12,
        "photons per albedo are recorded as log2 in the variant"
    );
    let (rc, out, _) = bake_cmd(&["query", s(&t), "--albedo", "0.9", "--u", "0.5", "--json"]);
    assert_eq!(rc, 0);
    let q: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert!(q["sample"].as_f64().unwrap() > 0.0 && q["rho_eff"].as_f64().unwrap() > 0.2);
}

#[test]
fn report_model_error_compares_every_model_with_monte_carlo() {
    let d = scratch("model-error");
    let (rc, _, err) = bake_cmd(&[
        "report",
        "--model-error",
        "--mc-photons",
        "20000",
        "-o",
        s(&d),
    ]);
    assert_eq!(rc, 0, "{err}");
    let md = std::fs::read_to_string(d.join("model-error/model_error.md")).unwrap();
    for m in ["dipole", "better-dipole", "pbd", "burley", "MC ρ_eff"] {
        assert!(md.contains(m), "model_error.md lacks {m}");
    }
    for png in ["model_rho_eff.png", "model_profiles.png"] {
        let bytes = std::fs::read(d.join("model-error").join(png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    }
}
