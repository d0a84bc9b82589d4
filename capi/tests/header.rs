//! `include/bssrdf.h` is what cbindgen generates from this crate, byte for byte.
//! Regenerate with `BSSRDF_BLESS=1 cargo test -p bssrdf-capi --test header`.

use std::path::Path;

#[test]
fn committed_header_is_what_cbindgen_generates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut generated);
    let path = dir.join("include/bssrdf.h");
    if std::env::var_os("BSSRDF_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("write include/bssrdf.h");
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "capi/include/bssrdf.h differs from cbindgen's output: \
         run `BSSRDF_BLESS=1 cargo test -p bssrdf-capi --test header` and commit it"
    );
}
