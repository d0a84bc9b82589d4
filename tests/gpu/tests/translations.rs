//! The committed translations in `runtime/shaders/generated/` are what naga makes of the
//! shader today, byte for byte, and naga reads each one back as a valid module.

use bssrdf_gpu_tests::generated_dir;
use bssrdf_gpu_tests::translate::{Lang, translate, validate_output};

#[test]
fn committed_translations_reproduce_and_validate() {
    let mut stale = Vec::new();
    for lang in Lang::ALL {
        let fresh = translate(lang).unwrap_or_else(|e| panic!("{}: {e}", lang.name()));
        // Deterministic: a second translation is the same bytes.
        assert_eq!(
            fresh,
            translate(lang).expect("translate"),
            "{}",
            lang.name()
        );
        validate_output(lang, &fresh).unwrap_or_else(|e| panic!("{e}"));
        let path = generated_dir().join(lang.file_name());
        match std::fs::read(&path) {
            Ok(committed) if committed == fresh => {}
            _ => stale.push(path.display().to_string()),
        }
    }
    assert!(
        stale.is_empty(),
        "stale or missing translations (run runtime/shaders/regenerate.sh): {stale:?}"
    );
}

#[test]
fn validation_rejects_a_broken_translation() {
    // The read-back check can fail: a truncated SPIR-V module and GLSL with a type error.
    let spv = translate(Lang::Spirv).expect("spirv");
    assert!(validate_output(Lang::Spirv, &spv[..spv.len() / 2]).is_err());
    let glsl = String::from_utf8(translate(Lang::Glsl).expect("glsl")).expect("utf-8");
    let broken = glsl.replacen(
        "void main()",
        "void main() { float x = vec3(1.0); }\nvoid unused()",
        1,
    );
    assert!(validate_output(Lang::Glsl, broken.as_bytes()).is_err());
}
