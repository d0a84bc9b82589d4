//! Writes the runtime's WGSL shader, or a naga translation of it.
//!
//! ```text
//! bssrdf-shader --lang {wgsl,hlsl,glsl,msl,spirv} -o FILE
//! bssrdf-shader --check-dir DIR    # every translation equals DIR/<file> byte for byte
//! ```

use bssrdf_gpu_tests::translate::{Lang, translate};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut lang = None;
    let mut out = None;
    let mut check = None;
    let mut i = 0;
    while i < args.len() {
        match (args[i].as_str(), args.get(i + 1)) {
            ("--lang", Some(v)) => lang = Some(v.clone()),
            ("-o", Some(v)) => out = Some(v.clone()),
            ("--check-dir", Some(v)) => check = Some(v.clone()),
            _ => {
                eprintln!(
                    "usage: bssrdf-shader --lang {{wgsl,hlsl,glsl,msl,spirv}} -o FILE | --check-dir DIR"
                );
                return ExitCode::from(2);
            }
        }
        i += 2;
    }
    if let Some(dir) = check {
        let mut ok = true;
        for l in Lang::ALL {
            let path = std::path::Path::new(&dir).join(l.file_name());
            let want = match translate(l) {
                Ok(b) => b,
                Err(e) => {
                    eprintln!("{}: {e}", l.name());
                    return ExitCode::FAILURE;
                }
            };
            match std::fs::read(&path) {
                Ok(have) if have == want => println!("ok   {}", path.display()),
                Ok(_) => {
                    println!(
                        "DIFF {} (run runtime/shaders/regenerate.sh)",
                        path.display()
                    );
                    ok = false;
                }
                Err(e) => {
                    println!("MISSING {}: {e}", path.display());
                    ok = false;
                }
            }
        }
        return if ok {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        };
    }
    let (Some(lang), Some(out)) = (lang, out) else {
        eprintln!("bssrdf-shader: --lang and -o are required");
        return ExitCode::from(2);
    };
    let Some(l) = Lang::from_name(&lang) else {
        eprintln!("bssrdf-shader: unknown language {lang}");
        return ExitCode::from(2);
    };
    match translate(l).and_then(|b| std::fs::write(&out, b).map_err(|e| format!("{out}: {e}"))) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bssrdf-shader: {e}");
            ExitCode::FAILURE
        }
    }
}
