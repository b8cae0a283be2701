//! The lockstep (`slidemode_sim::lockstep`): a group of runs in SIMD lanes gives each run its
//! scalar metrics, bit for bit; batches give the same outcomes with and without it, including
//! a run that diverges inside a group and runs the lockstep does not cover.

use std::sync::atomic::{AtomicUsize, Ordering};

use slidemode_sim::batch::{Batch, BatchOptions, RunHook, RunOutcome, Variant};
use slidemode_sim::lane_blocks::LANES;
use slidemode_sim::overrides::KeyPath;
use slidemode_sim::Simulation;

fn text(path: &str) -> String {
    std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// Seed 001's §4.1 loop (the Monte-Carlo sweep's), cut to 0.5 s.
fn seed_001() -> String {
    text("scenarios/studies/aguilar2012/sim_printed.toml")
        .replace("duration = 20.0", "duration = 0.5")
        .replace("final_window = 5.0", "final_window = 0.2")
}

fn variants(key: &str, values: &[f64]) -> Vec<Variant> {
    values
        .iter()
        .map(|v| Variant {
            seed: None,
            overrides: vec![(KeyPath::parse(key).unwrap(), toml::Value::Float(*v))],
        })
        .collect()
}

fn build_all(scenario: &str, variants: &[Variant]) -> Vec<Simulation> {
    let batch = Batch::from_toml(scenario).unwrap();
    variants
        .iter()
        .map(|v| {
            let table = batch.resolve(v).unwrap();
            slidemode_sim::load(&toml::to_string(&table).unwrap()).unwrap()
        })
        .collect()
}

/// Every outcome as JSON text (the bits of every number survive).
fn bytes(outcomes: &[RunOutcome]) -> Vec<String> {
    outcomes
        .iter()
        .map(|o| {
            format!(
                "{} {:?} {:?} {} {}",
                o.index,
                o.seed,
                o.status,
                o.message,
                serde_json::to_string(&o.metrics).unwrap()
            )
        })
        .collect()
}

/// Counts the runs that ran in lanes.
#[derive(Default)]
struct InLanes(AtomicUsize);

impl RunHook for InLanes {
    fn in_lanes(&self, _index: usize) {
        self.0.fetch_add(1, Ordering::Relaxed);
    }
}

/// The outcomes' bytes and how many runs ran in lanes.
fn run_batch_counting(
    scenario: &str,
    variants: &[Variant],
    lockstep: bool,
    threads: usize,
) -> (Vec<String>, usize) {
    let options = BatchOptions {
        threads,
        lockstep,
        ..BatchOptions::default()
    };
    let hook = InLanes::default();
    let outcomes = Batch::from_toml(scenario)
        .unwrap()
        .run(variants, &options, &hook)
        .unwrap();
    (bytes(&outcomes), hook.0.load(Ordering::Relaxed))
}

fn run_batch(scenario: &str, variants: &[Variant], lockstep: bool, threads: usize) -> Vec<String> {
    run_batch_counting(scenario, variants, lockstep, threads).0
}

fn gravities(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 14.03 * (0.8 + 0.4 * i as f64 / n as f64))
        .collect()
}

#[test]
fn a_group_in_lanes_gives_each_run_its_scalar_metrics_bit_for_bit() {
    let scenario = seed_001();
    let vs = variants("plant.gravity_coefficient", &gravities(LANES));
    let lanes = slidemode_sim::lockstep::run_group(build_all(&scenario, &vs))
        .expect("seed 001's loop runs in lanes");
    for (sim, m) in build_all(&scenario, &vs).into_iter().zip(&lanes) {
        let alone = sim.run_metrics(&mut |_, _| {}).unwrap();
        assert_eq!(
            serde_json::to_string(&alone).unwrap(),
            serde_json::to_string(m).unwrap()
        );
    }
    // The runs differ (the lanes are not one run repeated).
    assert_ne!(
        serde_json::to_string(&lanes[0]).unwrap(),
        serde_json::to_string(&lanes[1]).unwrap()
    );
}

#[test]
fn gains_and_observer_parameters_in_lanes_too() {
    let scenario = seed_001();
    for (key, base) in [
        ("controller.law.k[0]", 61.28),
        ("derivative.a2", 41.6),
        ("plant.input_gain", 5.4),
    ] {
        let values: Vec<f64> = (0..LANES)
            .map(|i| base * (0.9 + 0.2 * i as f64 / LANES as f64))
            .collect();
        let vs = variants(key, &values);
        let lanes = slidemode_sim::lockstep::run_group(build_all(&scenario, &vs))
            .unwrap_or_else(|| panic!("{key} in lanes"));
        for (sim, m) in build_all(&scenario, &vs).into_iter().zip(&lanes) {
            let alone = sim.run_metrics(&mut |_, _| {}).unwrap();
            assert_eq!(alone, *m, "{key}");
        }
    }
}

#[test]
fn batches_give_the_same_outcomes_with_and_without_lanes() {
    // 21 runs: two full groups and one of 5 padded with copies; one run diverges (a state past
    // the divergence bound), so its group runs again one by one.
    let mut vs = variants("plant.gravity_coefficient", &gravities(21));
    vs[9].overrides.push((
        KeyPath::parse("plant.initial_state[0]").unwrap(),
        toml::Value::Float(1e9),
    ));
    let (scalar, none) = run_batch_counting(&seed_001(), &vs, false, 1);
    assert_eq!(none, 0);
    assert!(scalar[9].contains("Diverged"), "{}", scalar[9]);
    // Groups 0..8 and 16..21 (padded) ran in lanes; 8..16 reran one by one.
    for threads in [1, 2] {
        let (lanes, in_lanes) = run_batch_counting(&seed_001(), &vs, true, threads);
        assert_eq!(scalar, lanes, "{threads} threads");
        assert_eq!(in_lanes, 8 + 5, "{threads} threads");
    }
}

#[test]
fn noise_seeds_run_in_lanes_each_with_its_own_stream() {
    // A noisy, quantized sensor: each run keeps its sensor; seeds make the runs differ.
    let scenario = seed_001().replace(
        "[derivative]",
        "[sensor]\nquantization = 1e-4\nnoise = { kind = \"gaussian\", std_dev = 1e-3, sample_time = 1e-3 }\n\n[derivative]",
    );
    let vs: Vec<Variant> = (0..LANES as u64)
        .map(|s| Variant {
            seed: Some(100 + s),
            overrides: Vec::new(),
        })
        .collect();
    let lanes = slidemode_sim::lockstep::run_group(build_all(&scenario, &vs)).expect("in lanes");
    for (sim, m) in build_all(&scenario, &vs).into_iter().zip(&lanes) {
        assert_eq!(sim.run_metrics(&mut |_, _| {}).unwrap(), *m);
    }
    assert_ne!(lanes[0], lanes[1]);
    // One thread: the batch of 8 runs is one group.
    let (lanes, in_lanes) = run_batch_counting(&scenario, &vs, true, 1);
    assert_eq!(run_batch(&scenario, &vs, false, 2), lanes);
    assert_eq!(in_lanes, LANES);
}

#[test]
fn loops_off_the_shortlist_run_alone() {
    // The hierarchical law (a whole-plant law) has no lane form (yet); the batch gives the
    // scalar outcomes.
    let scenario = text("scenarios/crane_hierarchical.toml")
        .replace("duration = 10.0", "duration = 0.5")
        .replace("final_window = 5.0", "final_window = 0.2");
    let x0: Vec<f64> = (0..LANES + 1).map(|j| 0.01 * j as f64).collect();
    let vs = variants("plant.initial_state[0]", &x0);
    assert!(slidemode_sim::lockstep::run_group(build_all(&scenario, &vs[..LANES])).is_none());
    let (lanes, in_lanes) = run_batch_counting(&scenario, &vs, true, 1);
    assert_eq!(run_batch(&scenario, &vs, false, 2), lanes);
    assert_eq!(in_lanes, 0);
}

/// Every shipped closed-loop scenario, 1 s long.
fn shipped() -> Vec<(String, String)> {
    fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "toml") {
                out.push(path);
            }
        }
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut paths = Vec::new();
    walk(&root, &mut paths);
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let name = p.strip_prefix(&root).unwrap().display().to_string();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect()
}

#[test]
fn every_shipped_loop_the_lanes_cover_gives_its_scalar_bits() {
    let (mut covered, mut alone) = (Vec::new(), Vec::new());
    for (path, text) in shipped() {
        let Ok(batch) = Batch::from_toml(&text) else {
            continue; // differentiation studies
        };
        let cut = |key: &str, v: f64| (KeyPath::parse(key).unwrap(), toml::Value::Float(v));
        // Eight runs that differ in their first initial state.
        let x0 = batch
            .base()
            .get("plant")
            .and_then(|p| p.get("initial_state"))
            .and_then(|v| v.as_array())
            .and_then(|a| a.first())
            .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)));
        let Some(x0) = x0 else { continue };
        let vs: Vec<Variant> = (0..LANES)
            .map(|j| Variant {
                seed: None,
                overrides: vec![
                    cut("simulation.duration", 1.0),
                    cut("metrics.final_window", 0.5),
                    cut(
                        "plant.initial_state[0]",
                        x0 * (1.0 + 0.01 * j as f64) + 0.01 * j as f64,
                    ),
                ],
            })
            .collect();
        let Ok(sims) = vs
            .iter()
            .map(|v| {
                let table = batch.resolve(v).map_err(|_| ())?;
                slidemode_sim::load(&toml::to_string(&table).unwrap()).map_err(|_| ())
            })
            .collect::<Result<Vec<_>, ()>>()
        else {
            continue;
        };
        let compiled = sims.iter().all(Simulation::is_compiled);
        let Some(lanes) = slidemode_sim::lockstep::run_group(sims) else {
            if compiled {
                alone.push(path);
            }
            continue;
        };
        for (v, m) in vs.iter().zip(&lanes) {
            let table = batch.resolve(v).unwrap();
            let sim = slidemode_sim::load(&toml::to_string(&table).unwrap()).unwrap();
            let alone = sim.run_metrics(&mut |_, _| {}).unwrap();
            assert_eq!(
                serde_json::to_string(&alone).unwrap(),
                serde_json::to_string(m).unwrap(),
                "{path}"
            );
        }
        covered.push(path);
    }
    eprintln!(
        "{} shipped loops run in lanes:\n{}",
        covered.len(),
        covered.join("\n")
    );
    eprintln!("compiled loops not in lanes:\n{}", alone.join("\n"));
    // The shortlist covers the seed-001 loops, the pendulum PD loops (a sampled backward
    // difference), the benchmark's loops on one channel (continuous and sampled, noisy
    // sensors), the salgado2014 loops. Some groups leave lockstep on a clamp that acts in some
    // runs only (the fast-terminal surface's e_min) and run alone: they are not counted.
    assert!(covered.len() >= 67, "{covered:?}");
}
