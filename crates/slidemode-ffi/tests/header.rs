//! `include/slidemode.h` is what cbindgen generates from the crate today: CI fails when the
//! checked-in header drifts from the code. `SLIDEMODE_UPDATE_HEADER=1 cargo test -p
//! slidemode-ffi --test header` rewrites it.

use std::path::Path;

#[test]
fn the_checked_in_header_is_the_generated_one() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen reads the crate")
        .write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = crate_dir.join("../../include/slidemode.h");
    if std::env::var_os("SLIDEMODE_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == generated,
        "include/slidemode.h differs from the code; regenerate it with \
         SLIDEMODE_UPDATE_HEADER=1 cargo test -p slidemode-ffi --test header"
    );
}
