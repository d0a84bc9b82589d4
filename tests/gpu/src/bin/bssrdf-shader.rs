//! Writes the runtime's WGSL shader translated by naga, and checks translations.
//!
//! ```text
//! bssrdf-shader --lang {wgsl,hlsl,glsl,msl,spirv} -o FILE   # one translation
//! bssrdf-shader --out-dir DIR                               # all five, under their names
//! bssrdf-shader --validate DIR                              # naga reads back DIR's files
//! ```

use bssrdf_gpu_tests::translate::{Lang, translate, validate_output};
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage: bssrdf-shader --lang {wgsl,hlsl,glsl,msl,spirv} -o FILE | --out-dir DIR | --validate DIR";

fn write(lang: Lang, path: &Path) -> Result<(), String> {
    let bytes = translate(lang)?;
    std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let get = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let result = if let Some(dir) = get("--out-dir") {
        Lang::ALL
            .into_iter()
            .try_for_each(|l| write(l, &Path::new(&dir).join(l.file_name())))
    } else if let Some(dir) = get("--validate") {
        Lang::ALL.into_iter().try_for_each(|l| {
            let path = Path::new(&dir).join(l.file_name());
            let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            validate_output(l, &bytes).map_err(|e| format!("{}: {e}", path.display()))?;
            let what = match l {
                Lang::Hlsl | Lang::Msl => "entry point present (naga has no front end for it)",
                _ => "naga reads it back, module valid",
            };
            println!("ok   {}: {what}", path.display());
            Ok(())
        })
    } else if let (Some(lang), Some(out)) = (get("--lang"), get("-o")) {
        match Lang::from_name(&lang) {
            Some(l) => write(l, Path::new(&out)),
            None => Err(format!("unknown language {lang}\n{USAGE}")),
        }
    } else {
        Err(USAGE.to_string())
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bssrdf-shader: {e}");
            ExitCode::FAILURE
        }
    }
}
