//! `plant.kind = "fmu"` through the CLI: the shipped scenario's FMU path is relative to the
//! scenario file, a sweep over the FMU's mass writes the same bytes on one and two threads, and
//! broken FMUs are refused with exit code 2 and the reason, never a crash.

mod common;

use common::{root, slidemode, tmp};

fn scenario() -> std::path::PathBuf {
    slidemode_fmu_import::example::built("pendulum").unwrap();
    root().join("scenarios/fmu_pendulum_super_twisting.toml")
}

#[test]
fn a_sweep_of_the_fmus_mass_is_the_same_bytes_on_one_and_two_threads() {
    let file = scenario();
    let sweep = tmp("fmu-sweep.toml");
    std::fs::write(
        &sweep,
        "runs = 100\nseed = 3\n\n[[parameter]]\nkey = \"plant.parameters.m\"\nuniform = [0.8, 1.4]\n\n\
         [set]\n\"simulation.duration\" = 2.0\n\"metrics.final_window\" = 1.0\n",
    )
    .unwrap();
    let run = |jobs: &str| {
        let out = tmp(&format!("fmu-sweep-{jobs}"));
        let o = slidemode(&[
            "sweep",
            file.to_str().unwrap(),
            "--sweep",
            sweep.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            jobs,
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out.join("summary.csv")).unwrap()
    };
    let (one, two) = (run("1"), run("2"));
    assert_eq!(one, two);
    let rows: Vec<&str> = one.lines().collect();
    assert_eq!(rows.len(), 101, "a header and 100 runs");
    assert!(rows[0].contains("plant.parameters.m"), "{}", rows[0]);
    assert!(
        !one.contains(",refused,") && !one.contains(",diverged,"),
        "{one}"
    );
}

#[test]
fn the_fmu_path_is_relative_to_the_scenario_file_wherever_the_cli_runs() {
    let file = scenario();
    let out = tmp("fmu-elsewhere");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_slidemode"))
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .args([
            "--set",
            "simulation.duration=0.1",
            "--set",
            "metrics.final_window=0.05",
        ])
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The scenario as run keeps the path as written.
    let as_run = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(as_run.contains("../target/fmu/pendulum.fmu"), "{as_run}");
    let header = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(
        header.starts_with("time[s],state.theta[rad],state.omega[rad/s],input.torque[N.m]"),
        "{header:.80}"
    );
}

#[test]
fn broken_fmus_are_refused_with_the_reason() {
    let file = scenario();
    let dir = tmp("fmu-broken");
    std::fs::create_dir_all(&dir).unwrap();
    let good = std::fs::read(slidemode_fmu_import::example::built("pendulum").unwrap()).unwrap();
    let truncated = dir.join("truncated.fmu");
    std::fs::write(&truncated, &good[..good.len() / 3]).unwrap();
    let text = std::fs::write(dir.join("not-a-zip.fmu"), b"hello");
    text.unwrap();
    for (path, words) in [
        (
            truncated.to_str().unwrap().to_string(),
            "not a readable FMU",
        ),
        (
            dir.join("not-a-zip.fmu").to_str().unwrap().to_string(),
            "not a readable FMU",
        ),
        (
            dir.join("absent.fmu").to_str().unwrap().to_string(),
            "cannot read the FMU",
        ),
    ] {
        let o = slidemode(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
            "--quiet",
            "--set",
            &format!("plant.path={path:?}"),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{path}: {err}");
        assert!(
            err.contains("plant.path") && err.contains(words),
            "{path}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    // A failing FMU call is a diverged run (exit 3) naming the call and quoting the FMU's log.
    let o = slidemode(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "--quiet",
        "--set",
        "plant.parameters.fail_after=0.25",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("fmi2GetDerivatives returned Error") && err.contains("failed on request"),
        "{err}"
    );
}
