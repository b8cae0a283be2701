//! Batches: many variants of one closed-loop scenario, run in parallel on a rayon pool.
//!
//! A variant is the base scenario with a seed and key-path overrides ([`crate::language::overrides`]).
//! Each variant is resolved, validated, built and run on its own, so a variant the simulator
//! refuses or one that diverges becomes an outcome with its status and message, never an abort
//! of the batch. Outcomes come back in variant order and each depends only on its variant, so a
//! batch gives the same results, bit for bit, on any number of threads.
//!
//! Groups of [`LANES`] consecutive variants that differ in numbers only run in lockstep, one
//! run per SIMD lane ([`crate::engine::lockstep`]): each run's outcome is the bits it gets alone, about
//! twice as fast per run. [`BatchOptions::lockstep`] turns it off; [`RunHook::in_lanes`] says
//! which runs took it.

use rayon::prelude::*;
use serde::Serialize;

use crate::engine::lane_blocks::LANES;
use crate::engine::recorder::{Column, RowSink, ThinnedSeries, TimeSeries};
use crate::engine::simulation::Metrics;
use crate::language::error::ScenarioError;
use crate::language::overrides::KeyPath;
use crate::language::parse::parse_table;
use crate::scenario::{Scenario, ScenarioFile};
use crate::{ExternalPlant, Simulation};

/// How one run of a batch ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// Ran to the end.
    Ok,
    /// Stopped: a state left the admissible region.
    Diverged,
    /// Not run: the variant is not a valid scenario.
    Refused,
}

impl RunStatus {
    /// `ok`, `diverged` or `refused`.
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Diverged => "diverged",
            RunStatus::Refused => "refused",
        }
    }
}

/// One variant of the base scenario.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Variant {
    /// Replaces the scenario's `seed` (applied before the overrides).
    pub seed: Option<u64>,
    /// Values set in order, e.g. `(plant.gravity_coefficient, 13.1)`.
    pub overrides: Vec<(KeyPath, toml::Value)>,
}

/// What one run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// Position of the variant in the batch.
    pub index: usize,
    /// The seed the run used (`None` when refused before the seed was read).
    pub seed: Option<u64>,
    /// How it ended.
    pub status: RunStatus,
    /// Empty when ok; the divergence or the refusal otherwise (with the key path).
    pub message: String,
    /// The metrics of a completed run.
    pub metrics: Option<Metrics>,
    /// The thinned record, for the first [`BatchOptions::record_runs`] runs.
    pub record: Option<TimeSeries>,
}

/// How a batch runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BatchOptions {
    /// Worker threads; 0 uses every core. Capped by [`worker_threads`].
    pub threads: usize,
    /// The first this many runs keep a thinned record (e.g. for an overlay figure).
    pub record_runs: usize,
    /// Rows of each such record (at most).
    pub record_rows: usize,
    /// Runs groups of variants that differ in numbers only in lockstep, one run per SIMD lane
    /// ([`crate::engine::lockstep`]; the outcomes are the same bits either way). Default: on.
    pub lockstep: bool,
}

impl Default for BatchOptions {
    fn default() -> Self {
        BatchOptions {
            threads: 0,
            record_runs: 0,
            record_rows: 2000,
            lockstep: true,
        }
    }
}

/// Worker threads per core at most: more only add switching (a sweep's runs are CPU-bound).
pub const MAX_THREADS_PER_CORE: usize = 4;

/// The worker threads a batch of `runs` runs starts for `requested` threads (0: every core):
/// at most one per run and at most [`MAX_THREADS_PER_CORE`] per core, at least one.
pub fn worker_threads(requested: usize, runs: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let wanted = if requested == 0 { cores } else { requested };
    wanted.min(MAX_THREADS_PER_CORE * cores).min(runs).max(1)
}

/// A variant resolved, parsed and built, ready to run.
struct Prepared {
    table: toml::Table,
    scenario: Box<crate::scenario::Scenario>,
    sim: crate::Simulation,
}

/// Receives each run's rows and its end; e.g. the CLI's per-run folders (`--keep-runs`).
pub trait RunRecorder: RowSink {
    /// The run ended (any status).
    fn finish(self: Box<Self>, outcome: &RunOutcome);
}

/// Called by the workers around each run; must be cheap and thread-safe.
pub trait RunHook: Sync {
    /// Run `index` is about to start from `scenario` (resolved); a recorder returned here
    /// receives every recorded row. Not called for a refused variant.
    fn start(
        &self,
        _index: usize,
        _scenario: &toml::Table,
        _columns: &[Column],
    ) -> Option<Box<dyn RunRecorder>> {
        None
    }
    /// Run `index` ended (called for every run, refused ones included).
    fn done(&self, _outcome: &RunOutcome) {}
    /// Run `index` ran in a lockstep group (called before its `done`).
    fn in_lanes(&self, _index: usize) {}
    /// Whether the batch should stop (e.g. Ctrl-C in a Python session): polled before each
    /// run and every [`STOP_POLL_STEPS`](crate::engine::recorder::STOP_POLL_STEPS) steps of each run;
    /// a batch that sees `true` starts no further run and returns `Err` (a run it cut short
    /// reaches [`Self::done`] as diverged, with the interruption as its message). Default:
    /// never.
    fn stop_requested(&self) -> bool {
        false
    }
}

/// A hook that does nothing.
pub struct NoHook;
impl RunHook for NoHook {}

/// The plant of each run of a `kind = "external"` batch, made by the program that runs it
/// (Python: a numba `cfunc`'s address) from the run's resolved scenario, so the values of its
/// `plant.parameters` can differ between runs. Called on the worker threads.
#[derive(Clone)]
pub struct PlantSupplier(pub std::sync::Arc<SupplyPlant>);

/// What a [`PlantSupplier`] calls: the plant of one run, or why not.
pub type SupplyPlant = dyn Fn(&Scenario) -> Result<ExternalPlant, ScenarioError> + Send + Sync;

impl std::fmt::Debug for PlantSupplier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("PlantSupplier")
    }
}

/// A base scenario, validated, from which variants are run.
#[derive(Debug, Clone)]
pub struct Batch {
    base: toml::Table,
    name: String,
    supplier: Option<PlantSupplier>,
    /// What the base scenario's plant shares between runs (an FMU), held for the batch's life.
    held: Held,
    /// Whether the base scenario's plant has a lane form: without one no group of runs is
    /// prepared together (an FMU's runs would hold eight live instances per thread).
    plant_in_lanes: bool,
}

/// [`crate::kinds::plants::PlantKind::shared`] of the base scenario's plant.
#[derive(Clone, Default)]
struct Held(Option<crate::kinds::plants::SharedResource>);

impl std::fmt::Debug for Held {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.is_some() {
            "Held(..)"
        } else {
            "Held(none)"
        })
    }
}

/// A run's sink: its recorder and thinned record (either may be absent), polling the hook for
/// a stop.
struct Both<'a> {
    recorder: Option<Box<dyn RunRecorder>>,
    thinned: Option<ThinnedSeries>,
    hook: &'a dyn RunHook,
}

impl RowSink for Both<'_> {
    fn row(&mut self, row: &[f64]) {
        if let Some(r) = self.recorder.as_mut() {
            r.row(row);
        }
        if let Some(t) = self.thinned.as_mut() {
            t.row(row);
        }
    }
    fn stop_requested(&self) -> bool {
        self.hook.stop_requested()
    }
}

impl Batch {
    /// Parses, validates and builds the base scenario once (a batch of a scenario that is
    /// itself refused is refused as a whole).
    pub fn from_toml(text: &str) -> Result<Batch, ScenarioError> {
        Batch::from_table(parse_table(text)?)
    }

    /// As [`Batch::from_toml`], from a parsed table.
    pub fn from_table(base: toml::Table) -> Result<Batch, ScenarioError> {
        Batch::with_supplier(base, None)
    }

    /// As [`Batch::from_table`], for a `kind = "external"` scenario whose runs' plants
    /// `supplier` makes (`None`: the scenario builds its own).
    pub fn with_supplier(
        base: toml::Table,
        supplier: Option<PlantSupplier>,
    ) -> Result<Batch, ScenarioError> {
        let mut batch = Batch {
            base,
            name: String::new(),
            supplier,
            held: Held::default(),
            plant_in_lanes: false,
        };
        batch.name = match ScenarioFile::from_table(batch.base.clone())? {
            ScenarioFile::ClosedLoop(s) => {
                batch.held = Held(s.plant.shared()?);
                let each: Vec<&dyn crate::engine::lane_blocks::PlantLanes> = vec![&s.plant; LANES];
                batch.plant_in_lanes =
                    crate::engine::lane_blocks::PlantLanes::lanes(&s.plant, &each).is_some();
                batch.build(&s)?;
                s.name
            }
            ScenarioFile::Differentiation(_) => {
                return Err(ScenarioError::new(
                    "type",
                    "batches and sweeps run closed-loop scenarios; this is a differentiation study",
                ))
            }
        };
        Ok(batch)
    }

    /// A run's simulation, with the supplied plant where the batch has a supplier.
    fn build(&self, s: &Scenario) -> Result<Simulation, ScenarioError> {
        match &self.supplier {
            None => crate::build(s),
            Some(supply) => crate::build_with_plant(s, (supply.0)(s)?),
        }
    }

    /// The base scenario's `name`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The base scenario as parsed.
    pub fn base(&self) -> &toml::Table {
        &self.base
    }

    /// The scenario of one variant: the base with its seed and overrides applied.
    pub fn resolve(&self, variant: &Variant) -> Result<toml::Table, ScenarioError> {
        let mut table = self.base.clone();
        if let Some(seed) = variant.seed {
            // TOML integers are i64: a seed above i64::MAX is refused by the scenario parser.
            let value = i64::try_from(seed).map_err(|_| {
                ScenarioError::new(
                    "seed",
                    format!("{seed} does not fit a TOML integer (at most {})", i64::MAX),
                )
            })?;
            table.insert("seed".into(), toml::Value::Integer(value));
        }
        for (path, value) in &variant.overrides {
            path.set(&mut table, value.clone())
                .map_err(|m| path.error(m))?;
        }
        Ok(table)
    }

    /// Runs every variant; outcomes come back in variant order.
    pub fn run(
        &self,
        variants: &[Variant],
        options: &BatchOptions,
        hook: &dyn RunHook,
    ) -> Result<Vec<RunOutcome>, String> {
        self.run_from(0, variants, options, hook)
    }

    /// As [`Batch::run`], for a slice of a larger batch whose first variant has index `first`
    /// (a chunk of a distributed sweep): outcomes carry their index in the whole batch.
    pub fn run_from(
        &self,
        first: usize,
        variants: &[Variant],
        options: &BatchOptions,
        hook: &dyn RunHook,
    ) -> Result<Vec<RunOutcome>, String> {
        self.run_from_map(first, variants, options, hook, &|o| o)
    }

    /// As [`Batch::run_from`], each outcome passed through `keep` on its worker as soon as its
    /// group ends (after the hook saw it), so a caller that keeps a compact form of it (a
    /// sweep's summary row) never holds the whole outcomes of a large batch at once.
    pub fn run_from_map<T: Send>(
        &self,
        first: usize,
        variants: &[Variant],
        options: &BatchOptions,
        hook: &dyn RunHook,
        keep: &(dyn Fn(RunOutcome) -> T + Sync),
    ) -> Result<Vec<T>, String> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(worker_threads(options.threads, variants.len()))
            .build()
            .map_err(|e| format!("cannot start the worker threads: {e}"))?;
        let outcomes = pool.install(|| {
            // Groups of consecutive variants, each tried in lockstep; a group's outcomes are
            // each variant's own, so the grouping does not change a bit. A group is about
            // twice as fast per run as a run alone, but one core runs it: with fewer groups
            // than threads, runs alone finish first.
            let threads = rayon::current_num_threads();
            let lanes =
                options.lockstep && self.plant_in_lanes && variants.len() >= LANES * threads;
            let group = if lanes { LANES } else { 1 };
            let groups: Vec<Vec<T>> = variants
                .par_chunks(group)
                .enumerate()
                .map(|(g, chunk)| {
                    self.run_group(first + g * group, chunk, options, hook)
                        .into_iter()
                        .map(keep)
                        .collect()
                })
                .collect();
            groups.into_iter().flatten().collect()
        });
        if hook.stop_requested() {
            return Err("the batch was interrupted on request".into());
        }
        Ok(outcomes)
    }

    /// Runs consecutive variants from index `first`: in lockstep where they allow it, else
    /// one by one.
    fn run_group(
        &self,
        first: usize,
        chunk: &[Variant],
        options: &BatchOptions,
        hook: &dyn RunHook,
    ) -> Vec<RunOutcome> {
        // A stopped batch returns `Err` (`run_from`): these outcomes are never seen.
        if hook.stop_requested() {
            return Vec::new();
        }
        let prepared: Vec<Result<Prepared, Box<RunOutcome>>> = chunk
            .iter()
            .enumerate()
            .map(|(i, v)| self.prepare(first + i, v))
            .collect();
        let recorded = |i: usize| first + i < options.record_runs;
        let mut recorders: Vec<Option<Box<dyn RunRecorder>>> = prepared
            .iter()
            .enumerate()
            .map(|(i, p)| match p {
                Ok(p) => hook.start(first + i, &p.table, &p.sim.columns()),
                Err(_) => None,
            })
            .collect();
        let mut lockstep = None;
        let ready = prepared.iter().filter(|p| p.is_ok()).count();
        // A group costs about LANES / 2 runs alone: a short one (the batch's tail, refusals)
        // runs alone.
        if ready >= LANES / 2
            && recorders.iter().all(Option::is_none)
            && !(0..chunk.len()).any(recorded)
        {
            lockstep = self.run_lockstep(&prepared, hook);
        }
        let mut metrics = lockstep.map(Vec::into_iter);
        prepared
            .into_iter()
            .zip(recorders.iter_mut())
            .enumerate()
            .map(|(i, (p, recorder))| {
                let outcome = match (p, metrics.as_mut()) {
                    (Err(refused), _) => *refused,
                    (Ok(p), Some(m)) => {
                        hook.in_lanes(first + i);
                        RunOutcome {
                            index: first + i,
                            seed: Some(p.scenario.seed),
                            status: RunStatus::Ok,
                            message: String::new(),
                            metrics: m.next(),
                            record: None,
                        }
                    }
                    (Ok(p), None) => {
                        self.run_prepared(first + i, p, recorder.take(), options, hook)
                    }
                };
                hook.done(&outcome);
                outcome
            })
            .collect()
    }

    /// The metrics of the prepared variants of a group run in lockstep (padded to [`LANES`]
    /// runs with copies of the first), or `None` when they do not run in lanes.
    fn run_lockstep(
        &self,
        prepared: &[Result<Prepared, Box<RunOutcome>>],
        hook: &dyn RunHook,
    ) -> Option<Vec<Metrics>> {
        let ready: Vec<&Prepared> = prepared.iter().filter_map(|p| p.as_ref().ok()).collect();
        if !ready.iter().all(|p| p.sim.is_compiled()) {
            return None;
        }
        // Fresh builds: the prepared simulations stay for the one-by-one fallback.
        let mut sims = Vec::with_capacity(LANES);
        for p in &ready {
            sims.push(self.build(&p.scenario).ok()?);
        }
        while sims.len() < LANES {
            sims.push(self.build(&ready[0].scenario).ok()?);
        }
        let mut polled = Both {
            recorder: None,
            thinned: None,
            hook,
        };
        let mut metrics = crate::engine::lockstep::run_group_polled(sims, &mut polled)?;
        metrics.truncate(ready.len());
        Some(metrics)
    }

    /// Runs one variant on the calling thread.
    pub fn run_one(
        &self,
        index: usize,
        variant: &Variant,
        options: &BatchOptions,
        hook: &dyn RunHook,
    ) -> RunOutcome {
        match self.prepare(index, variant) {
            Ok(p) => {
                let recorder = hook.start(index, &p.table, &p.sim.columns());
                self.run_prepared(index, p, recorder, options, hook)
            }
            Err(refused) => *refused,
        }
    }

    /// Resolves, parses and builds a variant, or its refusal as an outcome.
    fn prepare(&self, index: usize, variant: &Variant) -> Result<Prepared, Box<RunOutcome>> {
        let refused = |seed: Option<u64>, e: ScenarioError| {
            Box::new(RunOutcome {
                index,
                seed,
                status: RunStatus::Refused,
                message: e.to_string(),
                metrics: None,
                record: None,
            })
        };
        let table = self
            .resolve(variant)
            .map_err(|e| refused(variant.seed, e))?;
        let scenario = match ScenarioFile::from_table(table.clone()) {
            Ok(ScenarioFile::ClosedLoop(s)) => s,
            Ok(ScenarioFile::Differentiation(_)) => {
                return Err(refused(
                    variant.seed,
                    ScenarioError::new("type", "a variant must stay a closed-loop scenario"),
                ))
            }
            Err(e) => return Err(refused(variant.seed, e)),
        };
        let sim = self
            .build(&scenario)
            .map_err(|e| refused(Some(scenario.seed), e))?;
        Ok(Prepared {
            table,
            scenario,
            sim,
        })
    }

    /// Runs a prepared variant alone.
    fn run_prepared(
        &self,
        index: usize,
        prepared: Prepared,
        recorder: Option<Box<dyn RunRecorder>>,
        options: &BatchOptions,
        hook: &dyn RunHook,
    ) -> RunOutcome {
        let Prepared { scenario, sim, .. } = prepared;
        let seed = Some(scenario.seed);
        let columns = sim.columns();
        let mut sink = Both {
            recorder,
            thinned: (index < options.record_runs)
                .then(|| ThinnedSeries::new(columns, options.record_rows)),
            hook,
        };
        let result = sim.run_into(&mut sink, &mut |_, _| {});
        let Both {
            recorder, thinned, ..
        } = sink;
        let mut outcome = RunOutcome {
            index,
            seed,
            status: RunStatus::Ok,
            message: String::new(),
            metrics: None,
            record: thinned.map(ThinnedSeries::into_series),
        };
        match result {
            Ok(m) => outcome.metrics = Some(m),
            Err(e) => {
                outcome.status = RunStatus::Diverged;
                outcome.message = e.to_string();
            }
        }
        if let Some(r) = recorder {
            r.finish(&outcome);
        }
        outcome
    }
}
