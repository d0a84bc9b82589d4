//! The generator's layers point one way (runtime/ARCHITECTURE.md): physics uses neither the
//! baker nor the tool, the baker does not use the tool. Checked on the sources, so a `use`
//! pointing back up fails here even when it compiles.

use std::path::{Path, PathBuf};

const PHYSICS: [&str; 7] = [
    "models",
    "monte_carlo.rs",
    "quad.rs",
    "fresnel.rs",
    "smoothing.rs",
    "rng.rs",
    "coefficients.rs",
];
const BAKER: [&str; 4] = ["bake.rs", "accuracy.rs", "goodness.rs", "tally.rs"];
const BAKER_MODULES: [&str; 4] = ["bake", "accuracy", "goodness", "tally"];
const TOOL_MODULES: [&str; 4] = ["cli", "report", "exr_export", "atomic"];

fn sources(entry: &str) -> Vec<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("src")
        .join(entry);
    if p.is_dir() {
        let mut v: Vec<PathBuf> = std::fs::read_dir(&p)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "rs"))
            .collect();
        v.sort();
        v
    } else if p.is_file() {
        vec![p]
    } else {
        vec![]
    }
}

fn uses(file: &Path, module: &str) -> bool {
    let text = std::fs::read_to_string(file).unwrap();
    text.contains(&format!("crate::{module}::"))
        || text.contains(&format!("crate::{module};"))
        || text.contains(&format!("crate::{{{module}"))
}

#[test]
fn nothing_points_back_up() {
    let mut wrong = Vec::new();
    for entry in PHYSICS {
        for f in sources(entry) {
            for m in BAKER_MODULES.iter().chain(&TOOL_MODULES) {
                if uses(&f, m) {
                    wrong.push(format!("physics {} uses crate::{m}", f.display()));
                }
            }
        }
    }
    for entry in BAKER {
        for f in sources(entry) {
            for m in TOOL_MODULES {
                if uses(&f, m) {
                    wrong.push(format!("baker {} uses crate::{m}", f.display()));
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    // The lists cover the sources: every top-level module is in exactly one layer.
    let listed = PHYSICS.len() + BAKER.len() + TOOL_MODULES.len();
    // A module is a file `m.rs`, a folder `m/`, or both (counted once).
    let mut top: Vec<String> = std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("src"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name != "lib.rs" && name != "bin")
        .map(|name| name.trim_end_matches(".rs").to_owned())
        .collect();
    top.sort();
    top.dedup();
    let top = top.len();
    assert_eq!(top, listed, "a module is missing from the layer lists");
}
