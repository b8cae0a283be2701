//! Output folders are written whole or not at all: refused when they exist (unless --force,
//! which replaces them whole), locked against a second writer, cleaned of dead writers'
//! leftovers, and never created by a failure or by a path that only passes through a folder.

mod common;

use std::path::Path;
use std::process::Command;

use common::{root, run_short_pendulum as run, slidemode, tmp};

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A PID no process has (above Linux's pid_max).
const DEAD: u32 = 4_194_305;

#[test]
fn an_existing_folder_is_refused_unless_forced_and_then_replaced_whole() {
    let dir = tmp("out-force");
    let out = dir.join("run");
    assert!(run(&out, &[]).status.success());
    std::fs::write(out.join("estimates.png"), b"stale").unwrap();
    let o = run(&out, &[]);
    assert_eq!(o.status.code(), Some(1), "an output problem is I/O");
    assert!(String::from_utf8_lossy(&o.stderr).contains("--force"));
    assert!(
        out.join("estimates.png").exists(),
        "a refusal must not touch the folder"
    );
    let o = run(&out, &["--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(names(&out), ["metrics.json", "scenario.toml"]);
    // No lock, staging or set-aside folder is left beside it.
    assert_eq!(names(&dir), ["run"]);
    // An empty folder is not an earlier run: written without --force.
    let empty = dir.join("empty");
    std::fs::create_dir(&empty).unwrap();
    assert!(run(&empty, &[]).status.success());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_live_writers_lock_is_respected_and_a_dead_ones_removed() {
    let dir = tmp("out-lock");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("run");
    // This test process holds the lock, as another writer would.
    let lock = std::fs::File::create(dir.join(".run.lock")).unwrap();
    lock.try_lock().unwrap();
    let o = run(&out, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another slidemode"));
    assert!(!out.exists());
    drop(lock);
    // A lock file whose holder is gone (its PID inside, no lock held) is no obstacle.
    std::fs::write(dir.join(".run.lock"), DEAD.to_string()).unwrap();
    let o = run(&out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(names(&dir), ["run"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two writers started together on one new folder: exactly one succeeds, 1000 times over
/// (the other is refused by the lock, exit 1, or finds the folder written, exit 2).
#[test]
fn two_writers_never_both_succeed() {
    let dir = tmp("out-race");
    let file = root().join("scenarios/pendulum_pd.toml");
    let writer = |out: &Path| {
        Command::new(env!("CARGO_BIN_EXE_slidemode"))
            .args([
                "run",
                file.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .args([
                "--quiet",
                "--outputs",
                "metrics",
                "--set",
                "simulation.duration=0.002",
            ])
            .args(["--set", "metrics.final_window=0.001"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    for k in 0..1000 {
        let out = dir.join(format!("r{k}"));
        let (a, b) = (writer(&out), writer(&out));
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        let codes = [a.status.code(), b.status.code()];
        let ok = codes.iter().filter(|c| **c == Some(0)).count();
        assert_eq!(
            ok,
            1,
            "race {k}: exit codes {codes:?}; {} / {}",
            String::from_utf8_lossy(&a.stderr),
            String::from_utf8_lossy(&b.stderr)
        );
        // The loser's is I/O either way: the lock held, or the folder written by then.
        assert!(codes.iter().all(|c| matches!(c, Some(0 | 1))), "{codes:?}");
        assert_eq!(names(&out), ["metrics.json"]);
    }
    let left: Vec<String> = names(&dir)
        .into_iter()
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "leftovers: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dead_writers_leftovers_are_cleaned_and_a_moved_aside_run_restored() {
    let dir = tmp("out-leftovers");
    std::fs::create_dir_all(dir.join(format!(".run.staging.{DEAD}"))).unwrap();
    std::fs::write(
        dir.join(format!(".run.staging.{DEAD}/timeseries.csv")),
        b"partial",
    )
    .unwrap();
    // A writer killed between moving the earlier run aside and renaming the new one in.
    let aside = dir.join(format!(".run.old.{DEAD}"));
    std::fs::create_dir_all(&aside).unwrap();
    std::fs::write(aside.join("metrics.json"), b"{}").unwrap();
    let out = dir.join("run");
    let o = run(&out, &[]);
    // The earlier run is back in place, whole, so this writer needs --force.
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(names(&out), ["metrics.json"]);
    assert_eq!(names(&dir), ["run"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_killed_run_leaves_no_target_and_the_next_writer_cleans_up() {
    let dir = tmp("out-kill");
    let out = dir.join("run");
    let file = root().join("scenarios/pendulum_pd.toml");
    let mut child = Command::new(env!("CARGO_BIN_EXE_slidemode"))
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--set",
            "simulation.duration=2000.0",
        ])
        .spawn()
        .unwrap();
    // Wait until it stages (its CSV streams into the staging folder), then kill it.
    let staging = dir.join(format!(".run.staging.{}", child.id()));
    for _ in 0..200 {
        if staging.join("timeseries.csv").exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(staging.exists(), "the run did not start staging");
    assert!(!out.exists(), "a killed run must not create its folder");
    let o = run(&out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        names(&dir),
        ["run"],
        "the dead writer's staging folder and lock are gone"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn failures_and_dot_dot_paths_create_no_folder() {
    let dir = tmp("out-paths");
    std::fs::create_dir_all(&dir).unwrap();
    // `a/missing/../b` is `a/b`: no `a/missing`.
    let through = dir.join("a/missing/../b");
    assert!(run(&through, &[]).status.success());
    assert_eq!(names(&dir.join("a")), ["b"]);
    // A study that fails after its folder was staged removes the staging and the parents it
    // created.
    let out = dir.join("new/parents/study");
    let o = slidemode(&[
        "study",
        "salgado2014",
        "--fast",
        "--out",
        out.to_str().unwrap(),
        "--scenarios",
        dir.join("no-such-folder").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!dir.join("new").exists());
    // A folder name is required.
    let o = run(Path::new(".."), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("name a folder"));
    let _ = std::fs::remove_dir_all(&dir);
}
