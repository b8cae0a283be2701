//! The compiled loop gives the general pipeline's bytes: every shipped scenario the compiled
//! loop covers (examples, study and benchmark scenarios), cut to a short run, records the same
//! time series and metrics, bit for bit, both ways.

use std::path::{Path, PathBuf};

fn scenario_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            scenario_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") {
            out.push(path);
        }
    }
}

/// The scenario cut to `seconds` (metric windows within the run).
fn cut(text: &str, seconds: f64) -> String {
    text.lines()
        .map(|l| {
            let key = l.split('=').next().unwrap_or("").trim();
            match key {
                "duration" => format!("duration = {seconds:?}"),
                "final_window" => format!("final_window = {:?}", seconds / 4.0),
                "window" => format!("window = [0.0, {seconds:?}]"),
                _ => l.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_compiled_loop_gives_the_general_pipelines_bytes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files = Vec::new();
    scenario_files(&root, &mut files);
    let (mut compiled, mut general) = (0, 0);
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let text = cut(&text, 0.4);
        // Differentiation scenarios and scenarios for a supplied plant are not closed loops.
        let Ok(sim) = slidemode_sim::load(&text) else {
            continue;
        };
        if !sim.is_compiled() {
            general += 1;
            continue;
        }
        compiled += 1;
        let fast = sim.run(&mut |_, _| {});
        let reference = slidemode_sim::load(&text)
            .unwrap()
            .run_general(&mut |_, _| {});
        match (fast, reference) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.series.columns, b.series.columns, "{}", path.display());
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert!(
                    bits(&a.series.data) == bits(&b.series.data),
                    "{}: time series differ",
                    path.display()
                );
                assert_eq!(a.metrics.json(), b.metrics.json(), "{}", path.display());
            }
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{}", path.display()),
            (a, b) => panic!(
                "{}: compiled {:?}, general {:?}",
                path.display(),
                a.err(),
                b.err()
            ),
        }
    }
    // The compiled loop covers most shipped loops; the others (several channels, pre-feedback,
    // whole-plant laws, actuator dynamics) run the general pipeline.
    eprintln!(
        "{compiled} compiled, {general} general, {} files",
        files.len()
    );
    assert!(compiled >= 60, "{compiled} compiled, {general} general");
    assert!(general >= 10, "{compiled} compiled, {general} general");
}
