//! Stopping a run on request (`RowSink::stop_requested`, `RunHook::stop_requested`, the
//! `*_until` functions; Ctrl-C in Python): a stop takes effect at the next poll, every
//! `STOP_POLL_STEPS` steps, and a sink or hook that never asks changes no bit of a run.

use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use slidemode_sim::batch::{Batch, BatchOptions, NoHook, RunHook, RunOutcome, Variant};
use slidemode_sim::differentiation::{differentiate_samples, differentiate_samples_until};
use slidemode_sim::lane_blocks::LANES;
use slidemode_sim::overrides::KeyPath;
use slidemode_sim::recorder::{RowSink, TimeSeries, STOP_POLL_STEPS};
use slidemode_sim::{DivergenceKind, Job};

fn text(path: &str) -> String {
    std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// Seed 000's pendulum, 2 s (20 000 steps: four polls and more).
fn pendulum() -> String {
    text("scenarios/pendulum_pd.toml")
        .replace("duration = 20.0", "duration = 2.0")
        .replace("final_window = 5.0", "final_window = 0.5")
}

/// Records rows and asks to stop once `after` rows are in (`None`: never).
struct Stopping {
    series: TimeSeries,
    after: Option<usize>,
    polls: Cell<u64>,
}

impl RowSink for Stopping {
    fn row(&mut self, row: &[f64]) {
        self.series.row(row);
    }
    fn stop_requested(&self) -> bool {
        self.polls.set(self.polls.get() + 1);
        self.after.is_some_and(|n| self.series.rows() >= n)
    }
}

fn stopping(after: Option<usize>) -> (slidemode_sim::Simulation, Stopping) {
    let sim = slidemode_sim::load(&pendulum()).unwrap();
    let sink = Stopping {
        series: TimeSeries::new(sim.columns()),
        after,
        polls: Cell::new(0),
    };
    (sim, sink)
}

#[test]
fn a_sink_stops_a_run_at_its_next_poll() {
    let (sim, mut sink) = stopping(Some(0));
    let e = sim.run_into(&mut sink, &mut |_, _| {}).unwrap_err();
    assert_eq!(
        (e.kind, e.step, e.time),
        (DivergenceKind::Interrupted, 0, 0.0)
    );
    assert_eq!(
        e.to_string(),
        "run interrupted on request at t = 0 s (step 0)"
    );
    assert_eq!(sink.series.rows(), 0);
    // Asked after the first rows: the run stops at the next multiple of STOP_POLL_STEPS.
    let (sim, mut sink) = stopping(Some(10));
    let e = sim.run_into(&mut sink, &mut |_, _| {}).unwrap_err();
    assert_eq!(e.kind, DivergenceKind::Interrupted);
    assert_eq!(e.step, STOP_POLL_STEPS);
    assert!(e.partial.is_some(), "the metrics so far are reported");
}

#[test]
fn a_sink_that_never_asks_changes_no_bit() {
    let (sim, mut sink) = stopping(None);
    assert!(sim.is_compiled());
    let metrics = sim.run_into(&mut sink, &mut |_, _| {}).unwrap();
    let plain = slidemode_sim::load(&pendulum())
        .unwrap()
        .run(&mut |_, _| {})
        .unwrap();
    assert_eq!(metrics.json(), plain.metrics.json());
    let bits = |s: &TimeSeries| s.data.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&sink.series), bits(&plain.series));
    // 20 000 steps: polled at steps 0, 4096, ..., 16 384.
    assert_eq!(sink.polls.get(), 20_000 / STOP_POLL_STEPS + 1);
}

/// Asks to stop after `polls` polls; counts the runs that reached `done`, were interrupted,
/// ran in lanes.
struct StopAfter {
    polls: usize,
    seen: AtomicUsize,
    done: AtomicUsize,
    interrupted: AtomicUsize,
    in_lanes: AtomicUsize,
}

impl StopAfter {
    fn new(polls: usize) -> Self {
        StopAfter {
            polls,
            seen: AtomicUsize::new(0),
            done: AtomicUsize::new(0),
            interrupted: AtomicUsize::new(0),
            in_lanes: AtomicUsize::new(0),
        }
    }
}

impl RunHook for StopAfter {
    fn stop_requested(&self) -> bool {
        self.seen.fetch_add(1, Ordering::Relaxed) >= self.polls
    }
    fn in_lanes(&self, _index: usize) {
        self.in_lanes.fetch_add(1, Ordering::Relaxed);
    }
    fn done(&self, outcome: &RunOutcome) {
        self.done.fetch_add(1, Ordering::Relaxed);
        if outcome.message.contains("interrupted on request") {
            self.interrupted.fetch_add(1, Ordering::Relaxed);
        }
    }
}

fn gains(n: usize) -> Vec<Variant> {
    (0..n)
        .map(|i| Variant {
            seed: None,
            overrides: vec![(
                KeyPath::parse("controller.law.kp[0]").unwrap(),
                toml::Value::Float(100.0 + i as f64),
            )],
        })
        .collect()
}

#[test]
fn a_hook_stops_a_batch_in_lanes_and_alone() {
    let batch = Batch::from_toml(&pendulum()).unwrap();
    let one = BatchOptions {
        threads: 1,
        ..BatchOptions::default()
    };
    // Stopped before the first run: no run starts.
    let hook = StopAfter::new(0);
    let e = batch.run(&gains(2 * LANES), &one, &hook).unwrap_err();
    assert!(e.contains("interrupted"), "{e}");
    assert_eq!(hook.done.load(Ordering::Relaxed), 0);
    // Stopped inside the first lockstep group: it falls back to runs alone, which stop at
    // step 0; the second group does not start.
    let hook = StopAfter::new(3);
    assert!(batch.run(&gains(2 * LANES), &one, &hook).is_err());
    assert_eq!(hook.done.load(Ordering::Relaxed), LANES);
    assert_eq!(hook.interrupted.load(Ordering::Relaxed), LANES);
    assert_eq!(hook.in_lanes.load(Ordering::Relaxed), 0);
    // Runs alone (too few for lanes), stopped inside the first.
    let hook = StopAfter::new(3);
    assert!(batch.run(&gains(3), &one, &hook).is_err());
    assert_eq!(hook.done.load(Ordering::Relaxed), 1);
    assert_eq!(hook.interrupted.load(Ordering::Relaxed), 1);
    // A hook that never asks: the outcomes are NoHook's.
    let hook = StopAfter::new(usize::MAX);
    let polled = batch.run(&gains(2 * LANES), &one, &hook).unwrap();
    let plain = batch.run(&gains(2 * LANES), &one, &NoHook).unwrap();
    assert_eq!(polled, plain);
    assert_eq!(hook.interrupted.load(Ordering::Relaxed), 0);
    // ... and they ran in lanes: the group above was stopped inside the lockstep.
    assert_eq!(hook.in_lanes.load(Ordering::Relaxed), 2 * LANES);
}

#[test]
fn differentiation_stops_at_a_poll() {
    let spec: toml::Table = "kind = \"levant\"\norder = 2\nlipschitz = 5.0"
        .parse()
        .unwrap();
    let y: Vec<f64> = (0..10_000).map(|k| (k as f64 * 1e-3).sin()).collect();
    let all = differentiate_samples(&spec, &y, 1e-3).unwrap();
    assert_eq!(
        differentiate_samples_until(&spec, &y, 1e-3, &|| false).unwrap(),
        all
    );
    let (orders, none) = differentiate_samples_until(&spec, &y, 1e-3, &|| true).unwrap();
    assert_eq!((orders, none.len()), (all.0.clone(), 0));
    let polls = Cell::new(0);
    let stop = || {
        polls.set(polls.get() + 1);
        polls.get() > 1
    };
    let (_, head) = differentiate_samples_until(&spec, &y, 1e-3, &stop).unwrap();
    assert_eq!(head[..], all.1[..STOP_POLL_STEPS as usize * 3]);
    // A differentiation study (a scenario of that type).
    let Job::Differentiation(study) =
        Job::from_toml(&text("scenarios/differentiation_noisy_sines.toml")).unwrap()
    else {
        panic!("a differentiation study");
    };
    let e = study.run_until(&mut |_, _| {}, &|| true).unwrap_err();
    assert_eq!((e.kind, e.step), (DivergenceKind::Interrupted, 0));
}
