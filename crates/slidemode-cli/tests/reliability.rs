//! Regression tests of the adversarial findings of the second reliability round: each runs
//! the binary on the input that once hung, injected, or was accepted, under a wall-clock guard
//! where the failure was a hang.

mod common;

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{root, slidemode, tmp};

/// Runs the binary with `args`, killed (and the test failed) after `limit`.
fn guarded(args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_slidemode"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "`slidemode {}` did not end within {limit:?}",
                args.join(" ")
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_column_spanning_the_largest_numbers_is_drawn_and_the_run_ends() {
    let out = tmp("hang-1e308");
    let file = root().join("scenarios/studies/benchmark/two_link_arm__relay__continuous.toml");
    let o = guarded(
        &[
            "run",
            path(&file),
            "--set",
            "reference[0].angular_frequency=1e308",
            "--set",
            "simulation.duration=0.5",
            "--set",
            "metrics.final_window=0.1",
            "--out",
            path(&out),
            "--quiet",
        ],
        Duration::from_secs(300),
    );
    assert!(matches!(o.status.code(), Some(0 | 3)), "{}", stderr(&o));
    assert!(out.join("errors.png").is_file() && out.join("errors.svg").is_file());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_set_value_is_one_toml_value_and_finite() {
    let file = root().join("scenarios/pendulum_pd.toml");
    for (set, words) in [
        ("plant.mass=1.0\nseed = 99", "more than one TOML value"),
        ("plant.mass=nan", "non-finite"),
        ("controller.law.kp=[1.0, inf]", "non-finite"),
    ] {
        let o = slidemode(&["validate", path(&file), "--set", set]);
        assert_eq!(o.status.code(), Some(2), "{set}: {}", stderr(&o));
        assert!(stderr(&o).contains(words), "{set}: {}", stderr(&o));
        // The newline is shown escaped, on the message's one line.
        assert!(!stderr(&o).contains("\nseed = 99"), "{}", stderr(&o));
    }
}

#[test]
fn overlapping_and_non_finite_sweep_keys_are_refused() {
    let dir = tmp("bad-sweeps");
    std::fs::create_dir_all(&dir).unwrap();
    let file = root().join("scenarios/pendulum_pd.toml");
    for (text, words) in [
        (
            "[[parameter]]\nkey = \"controller.law.kp[0]\"\nvalues = [10.0, 20.0]\n\
             [[parameter]]\nkey = \"controller.law.kp\"\nvalues = [[300.0]]",
            "overlaps parameter[0]",
        ),
        (
            "[[parameter]]\nkey = \"controller.law.kp[0]\"\nvalues = [10.0]\n\
             [[parameter]]\nkey = \"controller.law.kp[00]\"\nvalues = [20.0]",
            "swept twice",
        ),
        (
            "runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nuniform = [-1e308, 1e308]",
            "overflows",
        ),
        (
            "[[parameter]]\nkey = \"plant.mass\"\nvalues = [nan, inf]",
            "not a finite number",
        ),
    ] {
        let sweep = dir.join("s.toml");
        std::fs::write(&sweep, text).unwrap();
        let out = dir.join("out");
        let o = slidemode(&[
            "sweep",
            path(&file),
            "--sweep",
            path(&sweep),
            "--out",
            path(&out),
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        assert!(stderr(&o).contains(words), "{text}: {}", stderr(&o));
        assert!(!out.exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn jobs_are_capped_at_the_runs_and_the_cores() {
    let dir = tmp("jobs");
    std::fs::create_dir_all(&dir).unwrap();
    let sweep = dir.join("s.toml");
    std::fs::write(
        &sweep,
        "[set]\n\"simulation.duration\" = 0.2\n\"metrics.final_window\" = 0.1\n\
         [[parameter]]\nkey = \"controller.law.kp[0]\"\nvalues = [60.0, 80.0, 100.0, 120.0]",
    )
    .unwrap();
    let file = root().join("scenarios/pendulum_pd.toml");
    let o = guarded(
        &[
            "sweep",
            path(&file),
            "--sweep",
            path(&sweep),
            "--out",
            path(&dir.join("out")),
            "--jobs",
            "100000",
        ],
        Duration::from_secs(120),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--jobs 100000: 4 worker threads"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn endless_binary_and_oversized_input_is_refused_at_once() {
    let o = guarded(&["validate", "/dev/zero"], Duration::from_secs(60));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("byte offset 0"), "{}", stderr(&o));
    let dir = tmp("big-input");
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.toml");
    std::fs::write(&big, vec![b'#'; 17 << 20]).unwrap();
    let o = slidemode(&["validate", path(&big)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("larger than 16 MiB"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_work_of_a_step_is_bounded() {
    let dir = tmp("terms");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/dc_motor_pendulum_pd.toml")).unwrap();
    let terms = "{ kind = \"sine\", amplitude = 1e-6, angular_frequency = 1.0 },\n".repeat(10_001);
    let many = text.replace(
        "    { kind = \"constant\", value = 0.84 },\n",
        &format!("    {{ kind = \"constant\", value = 0.84 }},\n{terms}"),
    );
    assert_ne!(many, text);
    let file = dir.join("many.toml");
    std::fs::write(&file, many).unwrap();
    let o = slidemode(&["validate", path(&file)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("terms per step"), "{}", stderr(&o));
    // 500 terms per step are allowed, and counted into max_steps' estimate of the work.
    let some = text.replace(
        "    { kind = \"constant\", value = 0.84 },\n",
        &format!(
            "    {{ kind = \"constant\", value = 0.84 }},\n{}",
            "{ kind = \"sine\", amplitude = 1e-6, angular_frequency = 1.0 },\n".repeat(500)
        ),
    );
    std::fs::write(&file, some).unwrap();
    assert!(slidemode(&["validate", path(&file)]).status.success());
    let o = slidemode(&[
        "validate",
        path(&file),
        "--set",
        "simulation.max_steps=1000000",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("the work of"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A copy of the shtessel2012 study's scenario folder in `dir`.
fn study_copy(dir: &Path) -> std::path::PathBuf {
    let copy = dir.join("scenarios");
    std::fs::create_dir_all(&copy).unwrap();
    for e in std::fs::read_dir(root().join("scenarios/studies/shtessel2012")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, copy.join(p.file_name().unwrap())).unwrap();
    }
    copy
}

/// `slidemode study shtessel2012 --fast --scenarios SCENARIOS --out OUT EXTRA...`.
fn study(scenarios: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "study",
        "shtessel2012",
        "--fast",
        "--scenarios",
        path(scenarios),
    ];
    args.extend(["--out", path(out)]);
    args.extend_from_slice(extra);
    slidemode(&args)
}

#[test]
fn a_study_never_writes_over_its_inputs_nor_follows_links_out() {
    let dir = tmp("study-inputs");
    let copy = study_copy(&dir);
    let before = std::fs::read_dir(&copy).unwrap().count();
    let o = study(&copy, &copy, &["--force"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("holds the input"), "{}", stderr(&o));
    assert_eq!(std::fs::read_dir(&copy).unwrap().count(), before);
    let o = study(&copy, &dir, &["--force"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "an --out above the inputs: {}",
        stderr(&o)
    );
    #[cfg(unix)]
    {
        let first = std::fs::read_dir(&copy)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.extension().is_some_and(|x| x == "toml"))
            .unwrap();
        std::fs::remove_file(&first).unwrap();
        std::os::unix::fs::symlink("/etc/passwd", &first).unwrap();
        let o = study(&copy, &dir.join("out"), &[]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("outside the folder"), "{}", stderr(&o));
        assert!(!stderr(&o).contains("root:"), "{}", stderr(&o));
        assert!(!dir.join("out").exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn control_characters_in_names_reach_the_terminal_escaped() {
    let o = slidemode(&["validate", "no\x1b[2Jsuch\r.toml"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(!e.contains('\x1b') && !e.contains('\r'), "{e:?}");
    assert!(e.contains("no\\u{1b}[2Jsuch\\r.toml"), "{e}");
}

#[test]
fn a_diverged_differentiation_study_keeps_its_files_up_to_the_divergence() {
    let out = tmp("diverged-differentiation");
    let file = root().join("scenarios/differentiation_noisy_sines.toml");
    let o = slidemode(&[
        "run",
        path(&file),
        "--set",
        "differentiator[2].lipschitz=1e308",
        "--out",
        path(&out),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(metrics["diverged"]["channel"], "A1_continuous.state[0]");
    assert!(metrics["differentiators"].is_array(), "{metrics}");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(csv.lines().count() >= 2 && !csv.contains("NaN") && !csv.contains("inf"));
    assert!(out.join("estimates.png").is_file());
    let _ = std::fs::remove_dir_all(&out);
}
