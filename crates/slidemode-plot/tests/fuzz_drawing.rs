//! Drawing fuzz: the figures of shipped scenarios whose signal parameters are scaled toward
//! ±1e308 (the class of input that once hung plotters' tick search forever), each drawn as PNG
//! and SVG under a wall-clock guard that turns a hang into a failure.
//!
//! Bounded for CI: `SLIDEMODE_DRAW_FUZZ_CASES` cases (default 150) from `SLIDEMODE_FUZZ_SEED`
//! (default 1); `scripts/fuzz` runs more.

use std::path::{Path, PathBuf};
use std::time::Duration;

use slidemode_sim::recorder::ThinnedSeries;
use slidemode_sim::rng::Rng;
use slidemode_sim::{Job, JobOutput, SimulationResult};

/// How long one case (run and every figure) may take before it counts as a hang.
const GUARD: Duration = Duration::from_secs(120);

fn env(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Shipped scenarios with references or disturbances (top level and the benchmark study).
fn scenario_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut out = Vec::new();
    for dir in [root.clone(), root.join("studies/benchmark")] {
        for e in std::fs::read_dir(&dir).unwrap().flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "toml") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The scenario cut to 300 steps, its metric windows inside the run.
fn shortened(text: &str) -> toml::Table {
    let mut t: toml::Table = text.parse().unwrap();
    let dt = t["simulation"]["dt"].as_float().unwrap();
    let sim = t["simulation"].as_table_mut().unwrap();
    sim.insert("duration".into(), toml::Value::Float(300.0 * dt));
    let closed_loop = !t.contains_key("type");
    if let Some(m) = t.get_mut("metrics").and_then(|m| m.as_table_mut()) {
        m.remove("window");
        if closed_loop {
            m.insert("final_window".into(), toml::Value::Float(100.0 * dt));
        }
    }
    for key in ["controller", "sensor"] {
        if let Some(c) = t.get_mut(key).and_then(|c| c.as_table_mut()) {
            if c.contains_key("sample_time") {
                c.insert("sample_time".into(), toml::Value::Float(10.0 * dt));
            }
        }
    }
    t
}

/// The number of floats inside `v` (tables and arrays searched).
fn count_floats(v: &toml::Value) -> usize {
    match v {
        toml::Value::Float(_) => 1,
        toml::Value::Array(a) => a.iter().map(count_floats).sum(),
        toml::Value::Table(t) => t.values().map(count_floats).sum(),
        _ => 0,
    }
}

/// Sets the `k`-th float inside `v` (in [`count_floats`]' order) to `new`; `k` counts down.
fn set_nth_float(v: &mut toml::Value, k: &mut usize, new: f64) -> bool {
    match v {
        toml::Value::Float(x) if *k == 0 => {
            *x = new;
            true
        }
        toml::Value::Float(_) => {
            *k -= 1;
            false
        }
        toml::Value::Array(a) => a.iter_mut().any(|x| set_nth_float(x, k, new)),
        toml::Value::Table(t) => t.iter_mut().any(|(_, x)| set_nth_float(x, k, new)),
        _ => false,
    }
}

/// Scales one or two of the signals' numbers toward ±1e308 (to a magnitude between 1e305
/// and 1.7e308, random sign): a signal or its derivative then spans nearly the whole range of
/// finite numbers, where an axis padded by 5 % overflows.
fn mutate(t: &mut toml::Table, rng: &mut Rng) -> bool {
    let mut signals = toml::Value::Array(Vec::new());
    for key in ["reference", "disturbance", "signal"] {
        if let (Some(v), toml::Value::Array(all)) = (t.remove(key), &mut signals) {
            all.push(toml::Value::Array(vec![toml::Value::String(key.into()), v]));
        }
    }
    let n = count_floats(&signals);
    if n > 0 {
        for _ in 0..1 + rng.next_u64() % 2 {
            let mut k = (rng.next_u64() % n as u64) as usize;
            let exponent = 305.0 + 3.3 * (0.5 * (rng.symmetric() + 1.0));
            let sign = if rng.next_u64() % 2 == 0 { 1.0 } else { -1.0 };
            set_nth_float(
                &mut signals,
                &mut k,
                sign * 10f64.powf(exponent).min(1.7e308),
            );
        }
    }
    // Put the signals back where they were.
    if let toml::Value::Array(all) = signals {
        for pair in all {
            if let toml::Value::Array(mut kv) = pair {
                let v = kv.pop().unwrap();
                let key = kv.pop().unwrap();
                t.insert(key.as_str().unwrap().to_string(), v);
            }
        }
    }
    n > 0
}

/// Runs the case and draws every figure (PNG and SVG), as `slidemode run` would: a diverged
/// closed loop draws its record up to the divergence.
fn draw_case(table: toml::Table, name: String) -> usize {
    let Ok(job) = Job::from_table(table) else {
        return 0; // refused: nothing to draw
    };
    let output = match job {
        Job::ClosedLoop(sim) => {
            let mut thinned = ThinnedSeries::new(sim.columns(), 100_000);
            let metrics = match sim.run_into(&mut thinned, &mut |_, _| {}) {
                Ok(m) => m,
                Err(e) => match e.partial {
                    Some(p) => *p,
                    None => return 0,
                },
            };
            JobOutput::ClosedLoop(SimulationResult {
                series: thinned.into_series(),
                metrics,
            })
        }
        job => match job.run(&mut |_, _| {}) {
            Ok(o) => o,
            Err(_) => return 0,
        },
    };
    let figures = slidemode_plot::figures(&output, &name);
    for (stem, fig) in &figures {
        let png = fig.to_png();
        assert!(png.is_ok(), "{name}: {stem}.png: {png:?}");
        let svg = fig.to_svg();
        assert!(!svg.contains("cannot draw"), "{name}: {stem}.svg");
    }
    figures.len()
}

#[test]
fn figures_of_signals_near_the_largest_numbers_draw_in_bounded_time() {
    let cases = env("SLIDEMODE_DRAW_FUZZ_CASES", 150);
    let mut rng = Rng::new(env("SLIDEMODE_FUZZ_SEED", 1), 77);
    let files = scenario_files();
    let mut drawn = 0;
    for case in 0..cases {
        let file = &files[(rng.next_u64() % files.len() as u64) as usize];
        let mut table = shortened(&std::fs::read_to_string(file).unwrap());
        if !mutate(&mut table, &mut rng) {
            continue;
        }
        let shown = toml::to_string(&table).unwrap();
        let name = format!("case {case} ({})", file.display());
        let (tx, rx) = std::sync::mpsc::channel();
        let label = name.clone();
        std::thread::spawn(move || {
            let _ = tx.send(draw_case(table, label));
        });
        match rx.recv_timeout(GUARD) {
            Ok(n) => drawn += n,
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                panic!("{name}: running and drawing took over {GUARD:?}:\n{shown}")
            }
            Err(e) => panic!("{name}: the case panicked ({e}):\n{shown}"),
        }
    }
    assert!(drawn > 0, "no case drew a figure");
}
