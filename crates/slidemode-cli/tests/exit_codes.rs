//! The README's table of exit codes, row by row: each code the table lists is what one case of
//! its meaning exits with, and the table lists every code the CLI uses.

mod common;

use common::{root, run_short_pendulum, slidemode, tmp};

/// The codes of the README's exit-code table.
fn readme_codes() -> Vec<u8> {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let start = readme
        .find("| code | meaning |")
        .expect("the README's exit-code table");
    readme[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .next()
                .unwrap()
                .trim()
                .parse()
                .unwrap()
        })
        .collect()
}

#[test]
fn every_row_of_the_readme_exit_code_table_is_what_its_case_exits_with() {
    assert_eq!(readme_codes(), [0, 1, 2, 3, 4]);
    let dir = tmp("exit-codes");
    let pendulum = root().join("scenarios/pendulum_pd.toml");
    let pendulum = pendulum.to_str().unwrap();
    let code = |o: std::process::Output| o.status.code().unwrap();
    // 0: done.
    let out = dir.join("done");
    assert_eq!(code(run_short_pendulum(&out, &[])), 0);
    // 1: an output folder holding an earlier run, and a file that cannot be read.
    assert_eq!(code(run_short_pendulum(&out, &[])), 1);
    let missing = dir.join("no-such.toml");
    assert_eq!(code(slidemode(&["validate", missing.to_str().unwrap()])), 1);
    // 2: a refused value, named by its key path.
    let o = run_short_pendulum(&dir.join("refused"), &["--set", "plant.mass=-1.0"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("plant.mass"));
    assert_eq!(code(o), 2);
    // 3: a run that leaves its divergence bound.
    let o = run_short_pendulum(
        &dir.join("diverged"),
        &["--set", "simulation.divergence_bound=1e-9"],
    );
    assert_eq!(code(o), 3);
    // 4: a violated gain condition under check --strict (seed 001's observer, a study finding).
    let violated = root().join("scenarios/dc_motor_pendulum_observer_pd.toml");
    assert_eq!(
        code(slidemode(&[
            "check",
            "--strict",
            violated.to_str().unwrap()
        ])),
        4
    );
    assert_eq!(code(slidemode(&["validate", pendulum])), 0);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `slidemode run` of the pendulum PD writing metrics only, with `extra` arguments: its
/// summary line for `theta` and its metrics.json.
fn theta_summary(out: &std::path::Path, extra: &[&str]) -> (String, serde_json::Value) {
    let file = root().join("scenarios/pendulum_pd.toml");
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(["--outputs", "metrics"]);
    args.extend(extra);
    let o = slidemode(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = String::from_utf8_lossy(&o.stderr)
        .lines()
        .find(|l| l.starts_with("theta: "))
        .expect("a line for theta")
        .to_string();
    let metrics = std::fs::read_to_string(out.join("metrics.json")).unwrap();
    (line, serde_json::from_str(&metrics).unwrap())
}

#[test]
fn a_runs_summary_says_why_there_is_no_time_to_band() {
    // The pendulum PD's steady error (about 0.048 rad) stays above its band of 0.02 rad.
    let dir = tmp("summary");
    let (line, metrics) = theta_summary(&dir.join("run"), &[]);
    let theta = &metrics["errors"]["theta"];
    assert!(theta["time_to_band"].is_null());
    assert!(
        line.contains("never settles in the band ±0.02 rad: the steady error reaches "),
        "{line}"
    );
    // The number the line gives is metrics.json's, to its four digits.
    let reaches: f64 = line
        .split("reaches ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .expect("the steady error in the line");
    let steady = theta["steady_state_max_abs"].as_f64().unwrap();
    assert!(
        (reaches - steady).abs() <= 5e-4 * steady,
        "{reaches} against {steady}"
    );
    // With a band above the steady error the line gives the times instead.
    let (line, metrics) = theta_summary(&dir.join("wide"), &["--set", "metrics.band=0.1"]);
    assert!(!metrics["errors"]["theta"]["time_to_band"].is_null());
    assert!(
        line.contains("in the band ±0.1 rad at ") && line.contains("settled from"),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
