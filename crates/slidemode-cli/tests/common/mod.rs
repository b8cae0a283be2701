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

/// `slidemode run` of the pendulum PD scenario, shortened to 0.5 s by `--set`, writing only
/// metrics and the scenario to `out`; `extra` arguments follow.
#[allow(dead_code)] // not every test binary that includes this module runs a scenario
pub fn run_short_pendulum(out: &Path, extra: &[&str]) -> Output {
    let file = root().join("scenarios/pendulum_pd.toml");
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--outputs",
        "metrics,scenario",
        "--set",
        "simulation.duration=0.5",
        "--set",
        "metrics.final_window=0.2",
    ];
    args.extend_from_slice(extra);
    slidemode(&args)
}
