//! Helpers shared by the CLI's end-to-end tests.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// Runs the `slidemode` binary from the repository root.
pub fn slidemode(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slidemode"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

/// A fresh, absent temporary path of this test process.
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("slidemode-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}
