//! Issue 14 §2–§4 end to end, on the real binary: hostile values and paths exit 2 with one line
//! naming the option and the value, before any work; nothing is lost or mixed (outputs land
//! together, aliases are refused, locks, temporaries cleaned after signals and dead runs).

mod common;

use common::{run, run_with_stdin, s, scratch, spawn};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// Every entry of `dir` (hidden ones too), sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A tiny, fast bake's grid.
const SMALL: [&str; 8] = [
    "--albedo-rows",
    "8",
    "--radius-nodes",
    "16",
    "--u-nodes",
    "16",
    "--rho-nodes",
    "16",
];

fn small_bake(model: &str, out: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec!["bake", "--model", model, "-o", s(out), "-q", "--no-check"];
    args.extend(SMALL);
    args.extend(extra);
    run(&args)
}

fn assert_usage(args: &[&str], needles: &[&str]) {
    let started = Instant::now();
    let (rc, out, err) = run(args);
    assert_eq!(rc, 2, "{args:?}: {err}");
    assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {err:?} lacks {n:?}");
    }
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(out.is_empty(), "{args:?}: printed {out}");
    // Checked before any work: no model evaluation, no white run, no bake.
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "{args:?} took {:?}",
        started.elapsed()
    );
}

#[test]
fn values_outside_a_models_range_are_refused_before_work() {
    let d = scratch("ranges");
    let t = d.join("t.bssrdf");
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--model", "dipole", "--eta", "4"],
            &["--eta", "4", "dipole", "[0.3, 3.5]"],
        ),
        (
            &["--model", "dipole", "--eta", "0.2"],
            &["--eta", "0.2", "[0.3, 3.5]"],
        ),
        (
            &["--model", "better-dipole", "--eta", "1e300"],
            &["--eta", "1e300", "[0.01, 100]"],
        ),
        (
            &["--model", "pbd", "--g", "-0.9999"],
            &["--g", "-0.9999", "[-0.95, 0.95]"],
        ),
        (&["--model", "pbd", "--g", "0.99995"], &["--g", "0.99995"]),
        (
            &["--model", "pbd", "--g", "-0.5"],
            &["--g", "-0.5", "rho_eff(1)"],
        ),
        (
            &["--model", "pbd", "--eta", "100"],
            &["--eta", "100", "[0.5, 3.5]"],
        ),
        (
            &["--model", "mc", "--g", "0.95"],
            &["--g", "0.95", "[-0.9, 0.9]"],
        ),
        (&["--model", "burley", "--eta", "1000"], &["--eta", "1000"]),
        (
            &["--model", "dipole", "--g", "0.99995"],
            &["--g", "0.99995", "[-0.9999, 0.9999]"],
        ),
    ];
    for (model, needles) in cases {
        let mut exact = vec!["exact", "--albedo", "0.5"];
        exact.extend(model.iter());
        assert_usage(&exact, needles);
        let mut bake = vec!["bake", "-o", s(&t), "-q"];
        bake.extend(model.iter());
        assert_usage(&bake, needles);
    }
    // Nothing was created by any of them.
    assert!(listing(&d).is_empty(), "{:?}", listing(&d));
    // The ends of each range are accepted and give finite, physical answers.
    for (model, eta) in [
        ("dipole", "0.3"),
        ("dipole", "3.5"),
        ("better-dipole", "100"),
    ] {
        let (rc, out, err) = run(&[
            "exact", "--model", model, "--eta", eta, "--albedo", "0.01", "--radius", "1", "--json",
        ]);
        assert_eq!(rc, 0, "{model} {eta}: {err}");
        let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
        let rho = v["rho_eff"].as_f64().unwrap();
        let cdf = v["cdf"].as_f64().unwrap();
        assert!(
            (0.0..=1.0).contains(&rho) && (0.0..=1.0).contains(&cdf),
            "{v}"
        );
        assert!(v["r_max"].as_f64().unwrap() > 0.0 && v["profile"].as_f64().unwrap() >= 0.0);
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn messages_name_the_option_and_value_and_negative_numbers_parse() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &[
                "exact", "--model", "dipole", "--albedo", "0.5", "--radius", "-1e-300",
            ],
            &["radius", "-1e-300"],
        ),
        (
            &["exact", "--model", "dipole", "--albedo", "-inf"],
            &["--albedo", "-inf"],
        ),
        (
            &["exact", "--model", "dipole", "--albedo", "-0.5"],
            &["albedo", "-0.5"],
        ),
        (&["exact", "--model", "dipole"], &["required", "--albedo"]),
        (&["exact", "--albedo", "0.5"], &["required", "--model"]),
        (&["bake", "--model", "dipole"], &["required", "--output"]),
        (
            &[
                "bake",
                "--model",
                "dipole",
                "-o",
                "x.bssrdf",
                "--threads",
                "-1",
            ],
            &["--threads", "-1"],
        ),
        (
            &[
                "bake",
                "--model",
                "dipole",
                "-o",
                "x.bssrdf",
                "--threads",
                "0",
            ],
            &["--threads", "0"],
        ),
        (
            &[
                "bake",
                "--model",
                "dipole",
                "-o",
                "x.bssrdf",
                "--albedo-rows",
                "-1",
            ],
            &["--albedo-rows", "-1"],
        ),
        (
            &[
                "exact",
                "--model",
                "mc",
                "--albedo",
                "0.5",
                "--target-stderr",
                "-1",
            ],
            &["--target-stderr", "-1"],
        ),
        (
            &[
                "exact",
                "--model",
                "mc",
                "--albedo",
                "0.5",
                "--photons",
                "18446744073709551615",
            ],
            &["--photons", "18446744073709551615"],
        ),
        (
            &[
                "exact",
                "--model",
                "mc",
                "--albedo",
                "0.5",
                "--photons",
                "0",
            ],
            &["--photons", "0"],
        ),
        (
            &[
                "exact",
                "--model",
                "mc",
                "--albedo",
                "0.5",
                "--target-stderr",
                "1e-300",
            ],
            &["--target-stderr", "1e-300", "2^34"],
        ),
        (
            &["exact", "--model", "mc", "--albedo", "0.5", "--seed", "-3"],
            &["--seed", "-3"],
        ),
        (
            &[
                "bake",
                "--model",
                "mc",
                "-o",
                "x.bssrdf",
                "--albedo-rows",
                "8",
                "--mc-target-rel-stderr",
                "1e-320",
            ],
            &["--mc-target-rel-stderr", "1e-320", "2^34"],
        ),
        (
            // The photon cap alone would allow months at α' = 1 (walks of ~6500 collisions).
            &[
                "exact",
                "--model",
                "mc",
                "--albedo",
                "1",
                "--photons",
                "17179869184",
            ],
            &["--photons", "17179869184", "collisions", "2^37"],
        ),
        (
            &[
                "report",
                "-o",
                "r",
                "--model-error",
                "--mc-photons",
                "16777217",
            ],
            &["--mc-photons", "16777217"],
        ),
        (
            &["report", "-o", "r", "--model-error", "--eta", "4"],
            &["--eta", "4", "dipole"],
        ),
        (
            &["report", "t.bssrdf", "-o", "r", "--mc-photons", "-5"],
            &["--mc-photons", "-5"],
        ),
    ];
    for (args, needles) in cases {
        assert_usage(args, needles);
    }
}

#[test]
fn non_finite_answers_are_never_success() {
    // Burley's profile is 1/r at the origin: printed (inf / null), but exit 2 naming it.
    let (rc, out, err) = run(&[
        "exact", "--model", "burley", "--albedo", "0.5", "--radius", "0", "--json",
    ]);
    assert_eq!(rc, 2, "{err}");
    assert!(out.contains("\"profile\":null"), "{out}");
    assert!(err.contains("profile") && err.contains("radius 0"), "{err}");
    let (rc, _, err) = run(&["exact", "--model", "dipole", "--albedo", "0.5", "--u", "1"]);
    assert_eq!(rc, 2);
    assert!(err.contains("sample"), "{err}");
    // A batch answers every line, then names the first non-finite one.
    let input = b"{\"albedo\":0.5,\"radius\":1}\n{\"albedo\":0.5,\"radius\":0}\n{\"albedo\":0.9}\n";
    let (rc, out, err) = run_with_stdin(&["exact", "--model", "burley", "--stdin"], Some(input));
    assert_eq!(rc, 2);
    assert_eq!(out.lines().count(), 3);
    assert!(err.contains("line 2") && err.contains("profile"), "{err}");
    // Finite everywhere: exit 0.
    let (rc, _, err) = run(&[
        "exact", "--model", "burley", "--albedo", "0.5", "--radius", "1e-3", "--u", "0.999",
    ]);
    assert_eq!(rc, 0, "{err}");
}

#[test]
fn inputs_that_would_exhaust_the_machine_are_bounded() {
    for cmd in [
        &["inspect", "/dev/zero"][..],
        &["query", "/dev/zero", "--albedo", "0.5"],
    ] {
        let started = Instant::now();
        let (rc, _, err) = run(cmd);
        assert_eq!(rc, 2, "{cmd:?}: {err}");
        assert!(
            err.contains("/dev/zero") && err.contains("largest table"),
            "{err}"
        );
        assert!(started.elapsed() < Duration::from_secs(20));
    }
    // A stdin line without a newline: refused at the cap, not read to the end.
    let endless = vec![b' '; 4 << 20];
    let (rc, out, err) = run_with_stdin(&["exact", "--model", "dipole", "--stdin"], Some(&endless));
    assert_eq!(rc, 2, "{err}");
    assert!(out.is_empty());
    assert!(err.contains("line 1") && err.contains("65536"), "{err}");
}

#[test]
fn bad_paths_exit_2_before_any_work_and_create_nothing() {
    let d = scratch("paths");
    let missing = d.join("nope.bssrdf");
    let (rc, _, err) = run(&["query", s(&missing), "--albedo", "0.5"]);
    assert_eq!((rc, err.contains("nope.bssrdf")), (2, true), "{err}");
    let (rc, _, err) = run(&["inspect", s(&d)]);
    assert_eq!((rc, err.contains("directory")), (2, true), "{err}");
    // A missing table is bad input (exit 2), for `inspect` as for `query`, plain and --json.
    for json in [&[][..], &["--json"][..]] {
        let mut args = vec!["inspect", s(&missing)];
        args.extend_from_slice(json);
        let (rc, out, err) = run(&args);
        assert_eq!((rc, err.contains("nope.bssrdf")), (2, true), "{err}");
        assert!(out.is_empty(), "{out}");
    }
    let (rc, _, err) = run(&["report", s(&missing), "-o", s(&d.join("r")), "--quick"]);
    assert_eq!((rc, err.contains("nope.bssrdf")), (2, true), "{err}");
    let side = d.join("side.exr");
    for (o, needle) in [
        (".".to_string(), "file name"),
        ("/".to_string(), "file name"),
        (s(&d).to_string(), "directory"),
        (s(&d.join("nodir/x.bssrdf")).to_string(), "nodir"),
    ] {
        // The PBD default bake would take minutes: a bad -o must be found first.
        let started = Instant::now();
        let (rc, _, err) = run(&["bake", "--model", "pbd", "-o", &o, "--exr", s(&side), "-q"]);
        assert_eq!(rc, 2, "-o {o}: {err}");
        assert!(err.contains("-o") && err.contains(needle), "-o {o}: {err}");
        assert!(started.elapsed() < Duration::from_secs(10));
    }
    // A read-only directory (only testable without root, which ignores permissions).
    let ro = d.join("ro");
    std::fs::create_dir(&ro).unwrap();
    let mut perm = std::fs::metadata(&ro).unwrap().permissions();
    perm.set_readonly(true);
    std::fs::set_permissions(&ro, perm).unwrap();
    if std::fs::write(ro.join("probe"), b"x").is_err() {
        let (rc, _, err) = small_bake("dipole", &ro.join("t.bssrdf"), &[]);
        assert_eq!(rc, 2, "{err}");
        assert!(err.contains("ro/t.bssrdf"), "{err}");
    } else {
        let _ = std::fs::remove_file(ro.join("probe"));
    }
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::fs::remove_dir(&ro).unwrap();
    // report -o FILE.
    std::fs::write(d.join("file"), b"x").unwrap();
    let (rc, _, err) = run(&["report", "x.bssrdf", "-o", s(&d.join("file")), "--quick"]);
    assert_eq!((rc, err.contains("file")), (2, true), "{err}");
    // Nothing but the file this test wrote.
    assert_eq!(listing(&d), ["file"]);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn outputs_that_alias_inputs_or_each_other_are_refused() {
    let d = scratch("alias");
    let (t, a, e) = (d.join("t.bssrdf"), d.join("a.bin"), d.join("t.exr"));
    let (rc, _, err) = small_bake("dipole", &t, &["--archive", s(&a), "--exr", s(&e)]);
    assert_eq!(rc, 0, "{err}");
    let before: Vec<Vec<u8>> = [&t, &a, &e]
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    // Same path spelled differently, the same file by a hard link, an input as an output.
    let dotted = d.join(".").join("t.bssrdf");
    let linked = d.join("hard.bssrdf");
    std::fs::hard_link(&t, &linked).unwrap();
    for (args, needle) in [
        (vec!["--exr", s(&dotted)], "same file"),
        (vec!["--archive", s(&t)], "same file"),
        (vec!["--exr", s(&linked)], "same file"),
    ] {
        let (rc, _, err) = small_bake("burley", &t, &args);
        assert_eq!(rc, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let (rc, _, err) = run(&["export", s(&a), "-o", s(&a)]);
    assert_eq!(rc, 2, "{err}");
    assert!(err.contains("input"), "{err}");
    let (rc, _, err) = run(&[
        "export",
        s(&a),
        "-o",
        s(&d.join("u.bssrdf")),
        "--exr",
        s(&a),
    ]);
    assert_eq!(rc, 2, "{err}");
    // Nothing changed.
    let after: Vec<Vec<u8>> = [&t, &a, &e]
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    assert!(before == after, "an output was touched");
    // Two tables of the same name cannot share one report directory.
    std::fs::create_dir(d.join("b")).unwrap();
    std::fs::copy(&t, d.join("b/t.bssrdf")).unwrap();
    let (rc, _, err) = run(&[
        "report",
        s(&t),
        s(&d.join("b/t.bssrdf")),
        "-o",
        s(&d.join("rep")),
        "--quick",
    ]);
    assert_eq!(rc, 2, "{err}");
    assert!(
        err.contains("b/t.bssrdf") && err.contains("rename"),
        "{err}"
    );
    assert!(!d.join("rep").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_failed_bake_leaves_none_of_its_outputs() {
    let d = scratch("together");
    let side = d.join("side.exr");
    let arch = d.join("side.bin");
    let (rc, _, err) = small_bake(
        "dipole",
        &d.join("nodir/t.bssrdf"),
        &["--exr", s(&side), "--archive", s(&arch)],
    );
    assert_eq!(rc, 2, "{err}");
    assert!(listing(&d).is_empty(), "{:?}", listing(&d));
    // A successful one leaves exactly its three outputs (no temporaries, no locks).
    let (rc, _, err) = small_bake(
        "dipole",
        &d.join("t.bssrdf"),
        &["--exr", s(&side), "--archive", s(&arch)],
    );
    assert_eq!(rc, 0, "{err}");
    assert_eq!(listing(&d), ["side.bin", "side.exr", "t.bssrdf"]);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn output_through_a_symlink_replaces_the_file_it_points_to() {
    let d = scratch("symlink");
    std::fs::create_dir(d.join("real")).unwrap();
    let real = d.join("real/t.bssrdf");
    let link = d.join("t.bssrdf");
    std::os::unix::fs::symlink("real/t.bssrdf", &link).unwrap();
    // Dangling at first: the bake creates the file the link names.
    let (rc, _, err) = small_bake("dipole", &link, &[]);
    assert_eq!(rc, 0, "{err}");
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let (_, out, _) = run(&["inspect", s(&real)]);
    assert!(out.contains("model       dipole"), "{out}");
    let (rc, _, err) = small_bake("burley", &link, &[]);
    assert_eq!(rc, 0, "{err}");
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let (_, out, _) = run(&["inspect", s(&real)]);
    assert!(out.contains("model       burley"), "{out}");
    // The link and its target are one file: as two outputs they are refused.
    let (rc, _, err) = small_bake("burley", &link, &["--archive", s(&real)]);
    assert_eq!(rc, 2, "{err}");
    assert_eq!(listing(&d.join("real")), ["t.bssrdf"]);
    std::fs::remove_dir_all(&d).unwrap();
}

/// A PID that is certainly not running: a child that has exited and been reaped.
fn dead_pid() -> u32 {
    let mut c = Command::new("true").spawn().unwrap();
    let pid = c.id();
    c.wait().unwrap();
    pid
}

#[test]
fn leftovers_of_dead_runs_are_removed_and_live_locks_respected() {
    let d = scratch("stale");
    let t = d.join("t.bssrdf");
    let dead = dead_pid();
    std::fs::write(d.join(format!(".t.bssrdf.tmp-{dead}")), vec![0u8; 4096]).unwrap();
    std::fs::write(d.join(".t.bssrdf.lock"), dead.to_string()).unwrap();
    std::fs::write(d.join(format!(".t.bssrdf.lock.{dead}")), dead.to_string()).unwrap();
    let (rc, _, err) = small_bake("dipole", &t, &[]);
    assert_eq!(rc, 0, "{err}");
    assert_eq!(listing(&d), ["t.bssrdf"]);
    // A lock held by a live process (this test) refuses the bake, exit 1, target untouched.
    let before = std::fs::read(&t).unwrap();
    std::fs::write(d.join(".t.bssrdf.lock"), std::process::id().to_string()).unwrap();
    let (rc, _, err) = small_bake("burley", &t, &[]);
    assert_eq!(rc, 1, "{err}");
    assert!(err.contains(&std::process::id().to_string()), "{err}");
    assert_eq!(std::fs::read(&t).unwrap(), before);
    std::fs::remove_dir_all(&d).unwrap();
}

/// Starts a Monte Carlo bake (its white run takes seconds) and waits until it has reserved its
/// outputs (its temporary exists).
fn start_slow_bake(d: &Path) -> std::process::Child {
    let (t, exr) = (d.join("t.bssrdf"), d.join("t.exr"));
    let mut args = vec![
        "bake",
        "--model",
        "mc",
        "--mc-photons-log2",
        "24",
        "-q",
        "--no-check",
    ];
    args.extend(SMALL);
    args.extend(["-o", s(&t), "--exr", s(&exr)]);
    let child = spawn(&args);
    let tmp = d.join(format!(".t.bssrdf.tmp-{}", child.id()));
    let started = Instant::now();
    while !tmp.exists() {
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "no temporary appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child
}

#[test]
fn signals_remove_temporaries_and_concurrent_bakes_never_mix() {
    for signal in ["-INT", "-TERM"] {
        let d = scratch(&format!("signal{signal}"));
        let mut a = start_slow_bake(&d);
        // A second bake to the same outputs is refused while the first runs.
        let (rc, _, err) = small_bake(
            "dipole",
            &d.join("t.bssrdf"),
            &["--exr", s(&d.join("other.exr"))],
        );
        assert_eq!(rc, 1, "{err}");
        assert!(err.contains(&a.id().to_string()), "{err}");
        let (rc, _, err) = small_bake(
            "dipole",
            &d.join("x.bssrdf"),
            &["--exr", s(&d.join("t.exr"))],
        );
        assert_eq!(rc, 1, "{err}");
        let st = Command::new("kill")
            .args([signal, &a.id().to_string()])
            .status()
            .unwrap();
        assert!(st.success());
        let status = a.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{signal}");
        let mut msg = String::new();
        std::io::Read::read_to_string(a.stderr.as_mut().unwrap(), &mut msg).unwrap();
        assert!(msg.contains("interrupted"), "{msg}");
        assert!(listing(&d).is_empty(), "{signal}: {:?}", listing(&d));
        std::fs::remove_dir_all(&d).unwrap();
    }
}

/// A table whose answers are not finite, built through the baker's own encoder (so it does not
/// depend on byte offsets): a dipole grid with the header's largest warp k = 1000 and row 0's
/// ln r_end = −100, one of issue 14's accepted-but-NaN tables.
fn hostile_table() -> Vec<u8> {
    use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
    use bssrdf_generator::models::{ModelKind, ModelSpec};
    let spec = BakeSpec {
        model: ModelSpec::new(ModelKind::Dipole),
        grid: GridSpec {
            n_albedo: 8,
            n_radius: 16,
            n_u: 16,
            n_rho: 16,
            k: 1000.0,
            ..GridSpec::for_model(ModelKind::Dipole)
        },
    };
    let mut m = bake(&spec, &|| {});
    m.rows[0] = -100.0;
    m.encode(bssrdf_runtime::Precision::F16)
}

#[test]
fn a_report_on_a_non_finite_table_is_an_error_naming_it() {
    let d = scratch("nan-report");
    let t = d.join("hostile.bssrdf");
    std::fs::write(&t, hostile_table()).unwrap();
    let started = Instant::now();
    let (rc, out, err) = run(&["report", s(&t), "-o", s(&d.join("rep")), "--quick"]);
    eprintln!("report on the hostile table: {}", err.trim());
    assert_eq!(rc, 2, "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("hostile.bssrdf"), "{err}");
    // The value is named, whichever check caught it (the runtime's validation or the report's).
    assert!(
        err.contains("NaN")
            || err.contains("inf")
            || err.contains("out of range")
            || err.contains("invalid"),
        "{err}"
    );
    assert!(out.is_empty());
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{:?}",
        started.elapsed()
    );
    // No partial report: the directory it would have created is gone again.
    assert_eq!(listing(&d), ["hostile.bssrdf"]);
    // `query` at the issue's point: not a success either.
    let (rc, _, err) = run(&["query", s(&t), "--albedo", "1", "--radius", "0", "--json"]);
    eprintln!("query on the hostile table: {}", err.trim());
    assert_eq!(rc, 2, "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn help_states_the_exit_rule_and_the_ranges_the_code_checks() {
    use bssrdf_generator::models::ModelKind;
    for sub in ["exact", "bake", "report"] {
        let (rc, out, _) = run(&[sub, "--help"]);
        assert_eq!(rc, 0);
        let flat = out.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            flat.contains("Exit codes: 0 when every output is complete"),
            "{sub}"
        );
        for kind in ModelKind::ALL {
            let eta = bssrdf_generator::models::eta_range(kind).to_string();
            assert!(
                flat.contains(&eta),
                "{sub}: {} η {eta} not in help",
                kind.name()
            );
            if matches!(kind, ModelKind::PhotonBeam | ModelKind::MonteCarlo) {
                let g = bssrdf_generator::models::g_range(kind).to_string();
                assert!(
                    flat.contains(&g),
                    "{sub}: {} g {g} not in help",
                    kind.name()
                );
            }
        }
    }
}
