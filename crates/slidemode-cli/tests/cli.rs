//! The `slidemode` binary end to end: golden metrics of every shipped scenario, refused
//! scenarios (exit code, message, no panic, no files), determinism, list and validate.
//!
//! Golden files (`scenarios/golden/NAME.metrics.json`) are snapshots of this program's own
//! output, kept to catch unintended changes; they are not independent references (those are
//! the analytic tests in the crates). Regenerate after an intended change with
//! `SLIDEMODE_UPDATE_GOLDEN=1 cargo test -p slidemode-cli --test cli` and review the diff.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{root, slidemode, tmp};
use serde_json::Value;

/// `slidemode run FILE --out OUT --quiet EXTRA...`.
fn run_quiet(file: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    slidemode(&args)
}

fn scenarios() -> Vec<PathBuf> {
    // scenarios/fmu_*.toml name the example FMUs the tests build into target/fmu/.
    for name in slidemode_fmu_import::example::NAMES {
        slidemode_fmu_import::example::built(name).unwrap();
    }
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

/// Numbers agree to 1e-9 relative (1e-12 absolute); everything else exactly.
fn same(a: &Value, b: &Value, path: &str) -> Result<(), String> {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if (x - y).abs() <= 1e-12 + 1e-9 * x.abs().max(y.abs()) {
                Ok(())
            } else {
                Err(format!("{path}: {x} != golden {y}"))
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            if x.keys().ne(y.keys()) {
                return Err(format!("{path}: keys differ"));
            }
            x.iter()
                .try_for_each(|(k, v)| same(v, &y[k], &format!("{path}.{k}")))
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .try_for_each(|(i, (u, v))| same(u, v, &format!("{path}[{i}]"))),
        _ if a == b => Ok(()),
        _ => Err(format!("{path}: {a} != golden {b}")),
    }
}

#[test]
fn shipped_scenarios_match_their_golden_metrics() {
    let update = std::env::var_os("SLIDEMODE_UPDATE_GOLDEN").is_some();
    let list = scenarios();
    assert!(list.len() >= 3, "scenarios/ must ship the examples");
    for file in list {
        let stem = file.file_stem().unwrap().to_str().unwrap().to_string();
        let out = tmp(&stem);
        let o = run_quiet(&file, &out, &[]);
        assert!(
            o.status.success(),
            "{stem}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        for f in ["timeseries.csv", "metrics.json", "scenario.toml"] {
            assert!(out.join(f).is_file(), "{stem}: missing {f}");
        }
        // Closed loops plot outputs, control and errors; studies plot estimates and errors.
        let figures: &[&str] = if stem.starts_with("differentiation") {
            &["estimates", "estimation_errors"]
        } else {
            &["outputs", "control", "errors"]
        };
        for fig in figures {
            for ext in ["png", "svg"] {
                assert!(
                    out.join(format!("{fig}.{ext}")).is_file(),
                    "{stem}: missing {fig}.{ext}"
                );
            }
        }
        let metrics = std::fs::read_to_string(out.join("metrics.json")).unwrap();
        let golden_path = root()
            .join("scenarios/golden")
            .join(format!("{stem}.metrics.json"));
        if update {
            std::fs::write(&golden_path, &metrics).unwrap();
        }
        let golden = std::fs::read_to_string(&golden_path)
            .unwrap_or_else(|_| panic!("no golden file {}", golden_path.display()));
        let (m, g): (Value, Value) = (
            serde_json::from_str(&metrics).unwrap(),
            serde_json::from_str(&golden).unwrap(),
        );
        if let Err(e) = same(&m, &g, &stem) {
            panic!("{e}");
        }
        std::fs::remove_dir_all(&out).unwrap();
    }
}

#[test]
fn same_scenario_twice_gives_identical_bytes() {
    let file = root().join("scenarios/pendulum_pd.toml");
    let (a, b) = (tmp("det-a"), tmp("det-b"));
    for d in [&a, &b] {
        let o = run_quiet(&file, d, &[]);
        assert!(o.status.success());
    }
    for f in [
        "timeseries.csv",
        "metrics.json",
        "outputs.png",
        "outputs.svg",
    ] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

/// Writes a broken copy of the pendulum scenario and checks the refusal.
fn refused(name: &str, from: &str, to: &str, expect: &[&str]) {
    let text = std::fs::read_to_string(root().join("scenarios/pendulum_pd.toml")).unwrap();
    assert!(text.contains(from), "{name}: pattern not in the scenario");
    let dir = tmp(name);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    std::fs::write(&file, text.replacen(from, to, 1)).unwrap();
    let out = dir.join("out");
    let o = slidemode(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{name}: {stderr}");
    for word in expect {
        assert!(stderr.contains(word), "{name}: `{word}` not in: {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{name}: {stderr}");
    assert!(!out.exists(), "{name}: output folder was created");
    let v = slidemode(&["validate", file.to_str().unwrap()]);
    assert_eq!(v.status.code(), Some(2), "{name}: validate must refuse too");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn misspelled_key_is_refused_with_its_path() {
    refused(
        "misspelled",
        "viscous_friction = 0.18",
        "viscous_fricton = 0.18",
        &["plant", "viscous_fricton", "expected"],
    );
}

#[test]
fn negative_mass_is_refused_with_the_range() {
    refused(
        "negative-mass",
        "mass = 1.1",
        "mass = -1.1",
        &["plant.mass", "must be positive (> 0)", "-1.1"],
    );
}

#[test]
fn sample_time_off_the_grid_is_refused() {
    refused(
        "off-grid",
        "sample_time = 1e-3",
        "sample_time = 1.05e-3",
        &[
            "derivative.sample_time",
            "not an integer multiple of simulation.dt",
            "valid",
        ],
    );
}

#[test]
fn nan_parameter_is_refused() {
    refused(
        "nan",
        "inertia = 1.1",
        "inertia = nan",
        &["plant.inertia", "finite"],
    );
}

#[test]
fn list_names_every_kind() {
    let o = slidemode(&["list"]);
    assert!(o.status.success());
    let s = String::from_utf8_lossy(&o.stdout);
    for kind in [
        "pendulum",
        "two_link_arm",
        "dc_motor_pendulum",
        "pid",
        "sliding_mode",
        "twisting",
        "backward_difference",
        "filtered_derivative",
        "super_twisting",
        "levant",
        "super_twisting_observer",
        "adaptive_super_twisting",
        "adaptive_twisting",
        "sliding_pd",
        "pd_uncertainty_estimator",
        "implicit_euler",
        "taylor_augmented",
        "chirp",
        "polynomial",
        "piecewise_polynomial",
        "third_order_filter",
        "uniform",
        "gaussian",
        "second_order",
        "differentiation",
        "disturbance_bound",
    ] {
        assert!(s.contains(kind), "list lacks {kind}");
    }
}

#[test]
fn validate_accepts_the_examples_and_help_works() {
    for file in scenarios() {
        let o = slidemode(&["validate", file.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    for args in [
        &["--help"][..],
        &["run", "--help"],
        &["validate", "--help"],
        &["list", "--help"],
    ] {
        assert!(slidemode(args).status.success());
    }
}

#[test]
fn check_reports_conditions_as_table_and_json() {
    let file = root().join("scenarios/dc_motor_pendulum_observer_pd.toml");
    let o = slidemode(&["check", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("dfl2005_root_gain") && table.contains("violated"),
        "{table}"
    );
    let o = slidemode(&["check", file.to_str().unwrap(), "--json"]);
    let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    let sign = rows
        .iter()
        .find(|r| r["id"] == "dfl2005_sign_gain")
        .unwrap();
    assert_eq!(sign["verdict"], "holds");
    assert!((sign["margin"].as_f64().unwrap() - (41.6 - 17.4)).abs() < 1e-9);
    let root_gain = rows
        .iter()
        .find(|r| r["id"] == "dfl2005_root_gain")
        .unwrap();
    assert_eq!(root_gain["verdict"], "violated");
    // Each condition says whether it is necessary or sufficient.
    assert!(rows
        .iter()
        .all(|r| ["sufficient", "necessary", "assumption", "value"]
            .contains(&r["kind"].as_str().unwrap())));
    assert_eq!(sign["kind"], "sufficient");
    let o = slidemode(&[
        "check",
        root()
            .join("scenarios/double_integrator_nested.toml")
            .to_str()
            .unwrap(),
        "--json",
    ]);
    let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
    let alpha = rows
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "hosm_alpha")
        .unwrap();
    assert_eq!(alpha["kind"], "necessary");
    // A differentiation scenario: the assumed bound against the test signal's actual one
    // (noisy sines: |f''| ≤ 5.009 against the assumed L = 6).
    let o = slidemode(&[
        "check",
        root()
            .join("scenarios/differentiation_noisy_sines.toml")
            .to_str()
            .unwrap(),
        "--json",
    ]);
    let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
    let bound = rows
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "signal_bound")
        .unwrap();
    assert_eq!(bound["kind"], "assumption");
    assert_eq!(bound["verdict"], "holds");
    assert!(
        (bound["rhs"].as_f64().unwrap() - 5.009).abs() < 1e-3,
        "{bound}"
    );
    // Every shipped scenario can be checked.
    for file in scenarios() {
        let o = slidemode(&["check", file.to_str().unwrap(), "--json"]);
        assert!(
            o.status.success(),
            "{}: {}",
            file.display(),
            String::from_utf8_lossy(&o.stderr)
        );
        let _: Value = serde_json::from_slice(&o.stdout).unwrap();
    }
    // The twisting example's own assumption makes C3 checkable.
    let o = slidemode(&[
        "check",
        root()
            .join("scenarios/pendulum_twisting.toml")
            .to_str()
            .unwrap(),
        "--json",
    ]);
    let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        rows.as_array()
            .unwrap()
            .iter()
            .all(|r| r["verdict"] == "holds"),
        "{rows}"
    );
}

#[test]
fn study_lists_and_runs_a_fast_variant() {
    let o = slidemode(&["study", "--list"]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success()
            && s.contains("salgado2014")
            && s.contains("aguilar2012")
            && s.contains("shtessel2012")
            && s.contains("taleb2013")
            && s.contains("chen2024"),
        "{s}"
    );
    let out = tmp("study-fast");
    let o = slidemode(&[
        "study",
        "aguilar2012",
        "--fast",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let claims: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("claims.json")).unwrap()).unwrap();
    assert!(claims.as_array().unwrap().len() >= 10);
    assert!(
        out.join("report.md").is_file() && out.join("runs/sim_printed/timeseries.csv").is_file()
    );
    assert!(out.join("figures/fig1_simulation.png").is_file());
    // report.html: the same report, figures captioned, provenance (shipped scenarios, no banner).
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("<figcaption>Figure 1:")
            && html.contains("Provenance")
            && html.contains(">shipped<")
    );
    assert!(!html.contains("class=\"banner\""));
    let _ = std::fs::remove_dir_all(&out);
    // An edited copy of the scenarios is named in a banner, file by file.
    let copy = tmp("study-copy");
    std::fs::create_dir_all(&copy).unwrap();
    for entry in std::fs::read_dir(root().join("scenarios/studies/aguilar2012")).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, copy.join(path.file_name().unwrap())).unwrap();
    }
    let lab = copy.join("lab_pd.toml");
    let text = std::fs::read_to_string(&lab)
        .unwrap()
        .replace("duration = 10.0", "duration = 9.0");
    std::fs::write(&lab, text).unwrap();
    let out = tmp("study-edited");
    let o = slidemode(&[
        "study",
        "aguilar2012",
        "--fast",
        "--scenarios",
        copy.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("1 of 6 differ from the shipped ones (<code>lab_pd</code>)"),
        "no banner"
    );
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&copy);
    // An unknown study is refused with the valid names and no output.
    let out = tmp("study-bad");
    let o = slidemode(&["study", "nope", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("salgado2014"));
    assert!(!out.exists());
}

#[test]
fn outputs_selects_the_files_and_streams_the_same_bytes() {
    let file = root().join("scenarios/pendulum_pd.toml");
    let (all, lean) = (tmp("outputs-all"), tmp("outputs-lean"));
    let o = run_quiet(&file, &all, &[]);
    assert!(o.status.success());
    let o = run_quiet(&file, &lean, &["--outputs", "metrics,timeseries"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&lean)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["metrics.json", "timeseries.csv"]);
    // The streamed CSV and the metrics equal those of a full run, byte for byte.
    for f in ["timeseries.csv", "metrics.json"] {
        assert_eq!(
            std::fs::read(all.join(f)).unwrap(),
            std::fs::read(lean.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let bad = slidemode(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        tmp("outputs-bad").to_str().unwrap(),
        "--outputs",
        "metrics,figures",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(stderr.contains("figures") && stderr.contains("timeseries, metrics, plots, scenario"));
    let _ = std::fs::remove_dir_all(&all);
    let _ = std::fs::remove_dir_all(&lean);
}

#[test]
fn a_diverged_run_keeps_its_files_up_to_the_divergence() {
    let text = std::fs::read_to_string(root().join("scenarios/pendulum_pd.toml")).unwrap();
    let dir = tmp("diverged");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("unstable.toml");
    // A huge integral gain without damping: the pendulum runs away past the divergence bound.
    let unstable = text
        .replacen("kp = [110.0]", "kp = [110.0]\nki = [1e9]", 1)
        .replacen("kd = [85.0]", "kd = [0.0]", 1);
    std::fs::write(&file, unstable).unwrap();
    let out = dir.join("out");
    let o = run_quiet(&file, &out, &[]);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("state `plant.") && stderr.contains("wrote"),
        "{stderr}"
    );
    let metrics: Value =
        serde_json::from_slice(&std::fs::read(out.join("metrics.json")).unwrap()).unwrap();
    let step = metrics["diverged"]["step"].as_u64().unwrap();
    assert!(
        step > 0 && metrics["steps"].as_u64() == Some(step),
        "{metrics}"
    );
    // The time series stops before the divergence, with no non-finite value in it.
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_non_finite_signal_is_a_divergence_naming_its_channel() {
    // An error gain of 1e308 makes the applied voltage infinite while the states stay finite.
    let out = tmp("nan-signal");
    let file = root().join("scenarios/electropneumatic_astw.toml");
    let o = run_quiet(&file, &out, &["--set", "controller.law.error_gain=[1e308]"]);
    assert_eq!(o.status.code(), Some(3));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("signal `") && stderr.contains("became non-finite"),
        "{stderr}"
    );
    let metrics: Value =
        serde_json::from_slice(&std::fs::read(out.join("metrics.json")).unwrap()).unwrap();
    assert!(
        metrics["diverged"]["channel"].as_str().is_some(),
        "{metrics}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn study_scenario_folders_must_hold_exactly_the_studys_files() {
    let dir = tmp("study-folder");
    let o = slidemode(&[
        "study",
        "aguilar2012",
        "--fast",
        "--out",
        dir.join("out").to_str().unwrap(),
        "--scenarios",
        dir.join("missing").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("cannot read the folder") && stderr.contains("sim_printed.toml"),
        "{stderr}"
    );
    let copy = dir.join("copy");
    std::fs::create_dir_all(&copy).unwrap();
    for e in std::fs::read_dir(root().join("scenarios/studies/aguilar2012")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, copy.join(p.file_name().unwrap())).unwrap();
    }
    std::fs::copy(
        copy.join("sim_printed.toml"),
        copy.join("sim_printed_v2.toml"),
    )
    .unwrap();
    std::fs::remove_file(copy.join("lab_pd.toml")).unwrap();
    let o = slidemode(&[
        "study",
        "aguilar2012",
        "--fast",
        "--out",
        dir.join("out").to_str().unwrap(),
        "--scenarios",
        copy.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("missing: lab_pd.toml")
            && stderr.contains("would not run): sim_printed_v2.toml"),
        "{stderr}"
    );
    assert!(!dir.join("out").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_closed_stdout_pipe_ends_quietly_and_stdin_is_a_scenario() {
    use std::io::{Read, Write};
    use std::process::{Command, Stdio};
    for args in [
        vec!["list"],
        vec![
            "check",
            "--json",
            "scenarios/dc_motor_pendulum_observer_pd.toml",
        ],
        vec!["study", "--list"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_slidemode"))
            .args(&args)
            .current_dir(root())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Read one byte, then close the pipe, as `| head -c 1` does.
        let mut stdout = child.stdout.take().unwrap();
        let mut byte = [0u8; 1];
        stdout.read_exact(&mut byte).unwrap();
        drop(stdout);
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            out.status.code().is_some_and(|c| c == 0),
            "{args:?}: {:?}",
            out.status
        );
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_slidemode"))
        .args(["validate", "-"])
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let text = std::fs::read(root().join("scenarios/pendulum_pd.toml")).unwrap();
    child.stdin.take().unwrap().write_all(&text).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("-: valid (200000 steps"));
}

#[test]
fn check_strict_exits_4_on_a_violated_condition() {
    // Every condition of the pendulum's twisting loop holds.
    let holds = root().join("scenarios/pendulum_twisting.toml");
    let o = slidemode(&["check", "--strict", holds.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("holds"));
    // Seed 001's observer gains violate the DFL2005 root-gain condition (a study finding).
    let file = root().join("scenarios/dc_motor_pendulum_observer_pd.toml");
    let o = slidemode(&["check", "--strict", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(4));
    let dir = tmp("strict");
    std::fs::create_dir_all(&dir).unwrap();
    let violated = dir.join("violated.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("disturbance_bound") {
                "disturbance_bound = 1000.0".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&violated, text).unwrap();
    let o = slidemode(&["check", "--strict", violated.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(4));
    assert!(String::from_utf8_lossy(&o.stderr).contains("dfl2005_sign_gain"));
    assert!(violated.exists());
    // Without --strict the table is the answer and the exit is 0.
    let o = slidemode(&["check", violated.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn list_json_names_every_kind_with_its_key() {
    let o = slidemode(&["list", "--json"]);
    assert!(o.status.success());
    let entries: Value = serde_json::from_slice(&o.stdout).unwrap();
    let entries = entries.as_array().unwrap();
    let plants: Vec<&str> = entries
        .iter()
        .filter(|e| e["key"] == "plant.kind")
        .map(|e| e["kind"].as_str().unwrap())
        .collect();
    for plant in [
        "pendulum",
        "double_integrator",
        "state_space",
        "cart_pole",
        "crane",
        "double_pendulum_crane",
        "quadrotor",
        "pmsm",
        "surface_vessel",
        "external",
    ] {
        assert!(plants.contains(&plant), "{plant} missing from {plants:?}");
    }
    assert!(entries
        .iter()
        .all(|e| !e["summary"].as_str().unwrap().is_empty()));
}

#[test]
fn list_kind_prints_its_keys_and_new_writes_a_template_that_validates() {
    let o = slidemode(&["list", "controller.law.smc.surface.terminal", "--json"]);
    assert!(o.status.success());
    let entries: Value = serde_json::from_slice(&o.stdout).unwrap();
    let keys = entries[0]["keys"].as_array().unwrap();
    let gamma = keys.iter().find(|k| k["name"] == "gamma").unwrap();
    assert_eq!(gamma["range"], "(0, 1)");
    assert_eq!(gamma["required"], true);
    let o = slidemode(&["list", "super_twisting"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("controller.law.kind = \"super_twisting\"")
            && text.contains("derivative.kind = \"super_twisting\""),
        "{text}"
    );
    let o = slidemode(&["list", "no_such_kind"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown kind"));
    // The whole catalog as JSON carries the keys too.
    let all: Value = serde_json::from_slice(&slidemode(&["list", "--json"]).stdout).unwrap();
    assert!(all
        .as_array()
        .unwrap()
        .iter()
        .any(|e| e["kind"] == "smc" && !e["keys"].as_array().unwrap().is_empty()));

    let dir = tmp("new-template");
    std::fs::create_dir_all(&dir).unwrap();
    for kind in [
        "smc",
        "controller.law.smc.surface.predefined_time",
        "adaptive_twisting",
    ] {
        let o = slidemode(&["new", kind]);
        assert!(
            o.status.success(),
            "{kind}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let file = dir.join("t.toml");
        std::fs::write(&file, &o.stdout).unwrap();
        let v = slidemode(&["validate", file.to_str().unwrap()]);
        assert!(
            v.status.success(),
            "{kind}: {}",
            String::from_utf8_lossy(&v.stderr)
        );
    }
    // A plant gives its shipped example, which validates; an integrator has no template.
    let o = slidemode(&["new", "pendulum"]);
    assert!(o.status.success());
    let file = dir.join("p.toml");
    std::fs::write(&file, &o.stdout).unwrap();
    assert!(slidemode(&["validate", file.to_str().unwrap()])
        .status
        .success());
    let o = slidemode(&["new", "rk4"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("has no template"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn validate_lists_every_missing_and_unknown_key_at_once() {
    let dir = std::env::temp_dir().join(format!("slidemode-all-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("new.toml");
    std::fs::write(
        &file,
        r#"schema_version = 1
name = "new"
[simulation]
dt = 1e-3
duration = 1.0
[plant]
kind = "pendulum"
mass = 1.1
gravity = 9.81
viscous_fricton = 0.18
initial_state = [0.0, 0.0]
[[reference]]
kind = "sine"
amplitude = 1.0
[derivative]
kind = "measured"
[controller]
[controller.law]
kind = "super_twisting"
k1 = [1.5]
"#,
    )
    .unwrap();
    let o = slidemode(&["validate", file.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    for path in [
        "plant.viscous_fricton",
        "plant.length",
        "reference[0].angular_frequency",
        "controller.law.k2",
    ] {
        assert!(
            err.contains(&format!("`{path}`")),
            "{path} missing from:\n{err}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
