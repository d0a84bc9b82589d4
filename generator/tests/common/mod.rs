//! What every end-to-end test of `bssrdf-bake` needs: run the binary, a scratch folder, paths
//! as arguments, JSON answers. One copy, used by each `cli_*` test target through `mod common;`
//! (each target uses its own subset, hence the `dead_code` allowance).

#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// The binary under test.
pub(crate) const BIN: &str = env!("CARGO_BIN_EXE_bssrdf-bake");

/// Runs the binary with an empty stdin; returns (exit code, stdout, stderr).
pub(crate) fn run(args: &[&str]) -> (i32, String, String) {
    run_with_stdin(args, None)
}

/// Runs the binary with `stdin` written to its standard input (then closed); returns (exit
/// code, stdout, stderr). The program may stop reading early (that is the point of a cap), so a
/// failed write is not an error here.
pub(crate) fn run_with_stdin(args: &[&str], stdin: Option<&[u8]>) -> (i32, String, String) {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn bssrdf-bake");
    let mut input = child.stdin.take().expect("stdin");
    if let Some(bytes) = stdin {
        let _ = input.write_all(bytes);
    }
    drop(input);
    let out = child.wait_with_output().expect("wait");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Starts the binary in the background, stdout discarded, stderr piped.
pub(crate) fn spawn<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Child {
    Command::new(BIN)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn bssrdf-bake")
}

/// A fresh, empty folder for one test: `bssrdf-<test target>-<pid>-<name>` under the system's
/// temporary folder (the target and pid keep concurrent test binaries apart).
pub(crate) fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "bssrdf-{}-{}-{name}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A path as a command-line argument.
pub(crate) fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Parses one JSON answer (a line of `--json` output).
pub(crate) fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s.trim()).expect("valid JSON")
}
