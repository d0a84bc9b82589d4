//! `bake --model mc --shard K/N` and `merge`, end to end in separate processes: a merged set of
//! shards is the single-process bake byte for byte (table and EXR), for any N and any order;
//! incomplete, duplicated, mismatched and corrupted sets are named errors (exit 2) that write
//! nothing.

mod common;

use common::{run, s, scratch, spawn};
use std::path::{Path, PathBuf};
use std::process::Child;

/// A small Monte Carlo bake: 2¹⁶ photons (4 chunks), a tiny grid.
const SMALL: &[&str] = &[
    "--model",
    "mc",
    "--mc-photons-log2",
    "16",
    "--albedo-rows",
    "8",
    "--radius-nodes",
    "16",
    "--u-nodes",
    "16",
    "--rho-nodes",
    "16",
    "--quiet",
];

/// Bakes shards `ks` of `n` of `SMALL` + `extra` at once, one process each, into `dir`.
fn bake_shards(dir: &Path, n: u32, ks: &[u32], extra: &[&str], tag: &str) -> Vec<PathBuf> {
    let jobs: Vec<(PathBuf, Child)> = ks
        .iter()
        .map(|&k| {
            let out = dir.join(format!("{tag}part-{k}-of-{n}.tally"));
            let mut args: Vec<String> = ["bake"].iter().map(|x| x.to_string()).collect();
            args.extend(SMALL.iter().chain(extra).map(|x| x.to_string()));
            args.extend([
                "--shard".to_string(),
                format!("{k}/{n}"),
                "-o".into(),
                s(&out).into(),
            ]);
            // Thread counts differ between shards: the bits must not depend on them.
            args.extend(["--threads".into(), (1 + k % 2).to_string()]);
            (out, spawn(&args))
        })
        .collect();
    jobs.into_iter()
        .map(|(out, child)| {
            let o = child.wait_with_output().unwrap();
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            out
        })
        .collect()
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn merged_shards_are_the_single_process_bake_byte_for_byte() {
    let d = scratch("identical");
    let (single, single_exr) = (d.join("single.bssrdf"), d.join("single.exr"));
    let mut args = vec!["bake"];
    args.extend(SMALL);
    args.extend(["--no-check", "-o", s(&single), "--exr", s(&single_exr)]);
    let (rc, _, err) = run(&args);
    assert_eq!(rc, 0, "{err}");
    let want = std::fs::read(&single).unwrap();
    let want_exr = std::fs::read(&single_exr).unwrap();

    for (n, order) in [
        (4u32, vec![2usize, 0, 3, 1]),
        (3, vec![1, 2, 0]),
        (1, vec![0]),
    ] {
        let ks: Vec<u32> = (0..n).collect();
        let parts = bake_shards(&d, n, &ks, &[], "");
        let listed: Vec<&str> = order.iter().map(|&i| s(&parts[i])).collect();
        let (table, exr) = (d.join(format!("m{n}.bssrdf")), d.join(format!("m{n}.exr")));
        let mut args = vec!["merge"];
        args.extend(&listed);
        args.extend(["-o", s(&table), "--exr", s(&exr), "--quiet"]);
        // The merge's own check (against the merged model, ≈ 25 s) once.
        if n != 1 {
            args.push("--no-check");
        }
        let (rc, out, err) = run(&args);
        assert_eq!(rc, 0, "N={n}: {err}");
        assert_eq!(
            out.contains("errors against the exact model"),
            n == 1,
            "{out}"
        );
        assert!(
            std::fs::read(&table).unwrap() == want,
            "N={n}: merged table differs from the single-process bake"
        );
        assert!(
            std::fs::read(&exr).unwrap() == want_exr,
            "N={n}: merged EXR differs from the single-process bake"
        );
    }
    // Nothing but the outputs: no temporaries or locks left behind.
    assert!(
        files(&d).iter().all(|f| !f.starts_with('.')),
        "{:?}",
        files(&d)
    );
}

#[test]
fn short_walks_shard_and_merge_byte_for_byte() {
    // With short walks the run has 4 white and 16 short chunks; 3 shards take both kinds, out
    // of order, and the merge is the single-process bake. The header records the short walks,
    // so the table describes its own model.
    let d = scratch("short");
    let extra = ["--g", "0.5", "--mc-short-log2", "2"];
    let single = d.join("single.bssrdf");
    let mut args = vec!["bake"];
    args.extend(SMALL);
    args.extend(extra);
    args.extend(["--no-check", "-o", s(&single)]);
    let (rc, _, err) = run(&args);
    assert_eq!(rc, 0, "{err}");
    let want = std::fs::read(&single).unwrap();
    let parts = bake_shards(&d, 3, &[0, 1, 2], &extra, "");
    let table = d.join("merged.bssrdf");
    let (rc, _, err) = run(&[
        "merge",
        s(&parts[2]),
        s(&parts[0]),
        s(&parts[1]),
        "-o",
        s(&table),
        "--no-check",
        "--quiet",
    ]);
    assert_eq!(rc, 0, "{err}");
    assert!(std::fs::read(&table).unwrap() == want, "merged differs");
    // Not the white-only bake: the short walks are in it.
    let white = d.join("white.bssrdf");
    let mut args = vec!["bake"];
    args.extend(SMALL);
    args.extend(["--g", "0.5", "--no-check", "-o", s(&white)]);
    assert_eq!(run(&args).0, 0);
    assert!(std::fs::read(&white).unwrap() != want);
    // A shard of another short-walk count is a named mismatch.
    let other = bake_shards(&d, 3, &[1], &["--g", "0.5", "--mc-short-log2", "4"], "s4-");
    let bad = d.join("bad.bssrdf");
    let (rc, _, err) = run(&[
        "merge",
        s(&parts[0]),
        s(&other[0]),
        s(&parts[2]),
        "-o",
        s(&bad),
        "--quiet",
    ]);
    assert_eq!(rc, 2, "{err}");
    assert!(err.contains("short walks 2^4"), "{err}");
    // Values the header cannot hold are refused up front, naming the option.
    let x = d.join("x.bssrdf");
    let mut args = vec!["bake"];
    args.extend(SMALL);
    args.extend(["--mc-short-log2", "3", "-o", s(&x)]);
    let (rc, _, err) = run(&args);
    assert_eq!(rc, 2);
    assert!(err.contains("--mc-short-log2"), "{err}");
}

#[test]
fn bad_shard_options_are_named_before_any_work() {
    let d = scratch("options");
    let t = d.join("p.tally");
    let cases: &[(&[&str], &str)] = &[
        (&["--shard", "4/4"], "4/4"),
        (&["--shard", "0/0"], "0/0"),
        (&["--shard", "-1/4"], "-1/4"),
        (&["--shard", "2"], "K/N"),
        (&["--shard", "a/4"], "a/4"),
        // 2¹⁶ photons are 4 chunks of 2¹⁴.
        (&["--shard", "0/5"], "at most 4"),
        (&["--shard", "0/2", "--exr", "x.exr"], "--exr"),
        (&["--shard", "0/2", "--archive", "x.arch"], "--archive"),
    ];
    for (extra, named) in cases {
        let mut args = vec!["bake"];
        args.extend(SMALL);
        args.extend(*extra);
        args.extend(["-o", s(&t)]);
        let (rc, _, err) = run(&args);
        assert_eq!(rc, 2, "{extra:?}: {err}");
        assert!(err.contains(named), "{extra:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let (rc, _, err) = run(&[
        "bake",
        "--model",
        "dipole",
        "--shard",
        "0/2",
        "-o",
        s(&t),
        "--quiet",
    ]);
    assert_eq!(rc, 2, "{err}");
    assert!(err.contains("--model mc"), "{err}");
    assert!(files(&d).is_empty(), "{:?}", files(&d));
}

#[test]
fn incomplete_duplicated_mismatched_and_corrupted_sets_are_refused() {
    let d = scratch("refused");
    let good = bake_shards(&d, 2, &[0, 1], &[], "");
    let (p0, p1) = (s(&good[0]).to_string(), s(&good[1]).to_string());
    let shard1 = |extra: &[&str], tag: &str| -> String {
        s(&bake_shards(&d, 2, &[1], extra, tag)[0]).to_string()
    };
    let eta = shard1(&["--eta", "1.4"], "eta-");
    let g = shard1(&["--g", "0.3"], "g-");
    // SMALL with one option's value replaced, shard 1/2.
    let replaced = |option: &str, value: &str, tag: &str| -> String {
        let mut small: Vec<String> = SMALL.iter().map(|x| x.to_string()).collect();
        let at = small.iter().position(|x| x == option).unwrap() + 1;
        small[at] = value.into();
        let mut args = vec!["bake".to_string()];
        args.extend(small);
        let out = d.join(format!("{tag}part-1.tally"));
        args.extend(["--shard".into(), "1/2".into(), "-o".into(), s(&out).into()]);
        let o = spawn(&args).wait_with_output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        s(&out).to_string()
    };
    let grid = replaced("--radius-nodes", "17", "grid-");
    let precision = shard1(&["--precision", "f32"], "f32-");
    let photons = replaced("--mc-photons-log2", "17", "photons-");
    let of_three = s(&bake_shards(&d, 3, &[1], &[], "three-")[0]).to_string();
    let bytes = std::fs::read(&good[1]).unwrap();
    let corrupt = d.join("corrupt.tally");
    let mut b = bytes.clone();
    let mid = b.len() / 2;
    b[mid] ^= 0x01;
    std::fs::write(&corrupt, &b).unwrap();
    let truncated = d.join("truncated.tally");
    std::fs::write(&truncated, &bytes[..bytes.len() - 3]).unwrap();
    let not_tally = d.join("table.bssrdf");
    std::fs::write(
        &not_tally,
        b"BSSRDFtb and then some bytes that are no tally",
    )
    .unwrap();
    let (corrupt, truncated, not_tally) = (
        s(&corrupt).to_string(),
        s(&truncated).to_string(),
        s(&not_tally).to_string(),
    );

    // An existing output that every refused merge must leave as it was.
    let out = d.join("out.bssrdf");
    std::fs::write(&out, b"previous table").unwrap();
    let exr = d.join("out.exr");
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec![&p0], vec!["missing shard 1/2"]),
        (vec![&p1], vec!["missing shard 0/2"]),
        (vec![&p0, &p1, &p0], vec!["duplicate shard 0", &p0]),
        (vec![&p1, &p1, &p0], vec!["duplicate shard 1"]),
        (vec![&p0, &eta], vec!["mismatched", "eta 1.4", "1.33", &eta]),
        (vec![&p0, &g], vec!["mismatched", "g 0.3", &g]),
        (vec![&p0, &grid], vec!["mismatched", "grid", &grid]),
        (vec![&p0, &precision], vec!["mismatched", "precision f32"]),
        (
            vec![&p0, &photons],
            vec!["mismatched", "photons 2^17", "2^16"],
        ),
        (vec![&p0, &of_three], vec!["mismatched", "shard count N 3"]),
        (vec![&p0, &corrupt], vec!["checksum", &corrupt]),
        (vec![&p0, &truncated], vec!["truncated", &truncated]),
        (vec![&not_tally, &p1], vec!["magic", &not_tally]),
        (vec![&p0, "/dev/zero"], vec!["magic", "/dev/zero"]),
        (
            vec![&p0, "/nonexistent/part-1.tally"],
            vec!["/nonexistent/part-1.tally"],
        ),
        (vec![&p0, s(&d)], vec!["directory"]),
    ];
    for (inputs, named) in &cases {
        let mut args = vec!["merge"];
        args.extend(inputs);
        args.extend(["-o", s(&out), "--exr", s(&exr), "--quiet"]);
        let (rc, so, err) = run(&args);
        assert_eq!(rc, 2, "{inputs:?}: {err}");
        assert!(so.is_empty(), "{so}");
        for n in named {
            assert!(err.contains(n), "{inputs:?}: {err:?} lacks {n:?}");
        }
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(std::fs::read(&out).unwrap(), b"previous table");
        assert!(!exr.exists());
    }
    // A merge may not overwrite one of its inputs.
    let (rc, _, err) = run(&["merge", &p0, &p1, "-o", &p1, "--quiet"]);
    assert_eq!(rc, 2, "{err}");
    assert_eq!(std::fs::read(&good[1]).unwrap(), bytes);
    // No temporaries or locks left by the refused runs; the good pair still merges.
    assert!(
        files(&d).iter().all(|f| !f.starts_with('.')),
        "{:?}",
        files(&d)
    );
    let (rc, _, err) = run(&["merge", &p1, &p0, "-o", s(&out), "--no-check", "--quiet"]);
    assert_eq!(rc, 0, "{err}");
    assert_ne!(std::fs::read(&out).unwrap(), b"previous table");
}
