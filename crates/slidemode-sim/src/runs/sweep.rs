//! Sweeps: grids and Monte-Carlo draws over any scenario values, as a [`Batch`] of variants.
//!
//! A sweep file (`SWEEP.toml`) names parameters by key path, each either a grid axis
//! (`values = [..]`) or a random draw (`relative = 0.2`: uniform within ±20 % of the scenario's
//! value; `uniform = [lo, hi]`; `normal = { mean = .., sd = .. }`):
//!
//! ```toml
//! runs = 1000          # random draws (omit for a pure grid); grid axes multiply with the draws
//! seed = 7             # master seed of the draws and of the per-run noise seeds
//! common_draws = true  # default: every grid point sees the same draws (common random numbers)
//! [set]                # values every run overrides (key paths), e.g. a shorter horizon
//! "simulation.duration" = 2.0
//! [[parameter]]
//! key = "plant.gravity_coefficient"
//! relative = 0.2
//! ```
//!
//! **Run order.** Grid points in row-major order (the first axis varies slowest), and within a
//! point the draws `0..runs`: run `i = g · runs + j`. **Seeds.** Draw `d` takes its parameter
//! values from the stream `Rng::new(seed, 2d)` and its noise seed (the scenario's `seed`) from
//! `Rng::new(seed, 2d + 1)` (its top 63 bits: a TOML integer is signed), where `d = j` with common draws and `d = i` without, so every run
//! is a pure function of (sweep seed, run index) and a sweep's results do not depend on the
//! number of threads or the order the runs finish in. With common draws the grid points differ
//! only in their grid values, which makes their comparison sharper (common random numbers).
//! A pure grid (no `runs`) keeps the scenario's own seed, so each point reproduces
//! `slidemode run` of the scenario with those values.

use std::collections::BTreeMap;

use crate::engine::simulation::Metrics;
use crate::language::error::ScenarioError;
use crate::runs::batch::{
    Batch, BatchOptions, PlantSupplier, RunHook, RunOutcome, RunStatus, Variant,
};
use crate::runs::sweep_table::{Compactor, SweepTable};

pub use crate::runs::statistics::Statistics;
pub use crate::runs::sweep_spec::{Distribution, Parameter, SweepPoint, SweepSpec, MAX_RUNS};

/// Runs made and run at a time by [`Sweep::run_table`] (a multiple of the lockstep's 8 lanes).
pub const TABLE_BLOCK: usize = 4096;

/// A base scenario and a sweep over it.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The base scenario.
    pub batch: Batch,
    /// The sweep file.
    pub spec: SweepSpec,
}

/// A finished sweep: each run's point and outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// The base scenario's name.
    pub scenario: String,
    /// The sweep file.
    pub spec: SweepSpec,
    /// Every run, in run order.
    pub points: Vec<SweepPoint>,
    /// Its outcome, same order.
    pub outcomes: Vec<RunOutcome>,
}

impl Sweep {
    /// Reads the base scenario (validated and built once) and the sweep file; the error says
    /// whether it is the sweep file's (`true`) or the scenario's.
    pub fn from_toml(scenario: &str, sweep: &str) -> Result<Sweep, (bool, ScenarioError)> {
        let base = crate::language::parse::parse_table(scenario).map_err(|e| (false, e))?;
        Sweep::from_table(base, sweep)
    }

    /// As [`Sweep::from_toml`], from a parsed scenario table.
    pub fn from_table(base: toml::Table, sweep: &str) -> Result<Sweep, (bool, ScenarioError)> {
        Sweep::with_supplier(base, sweep, None)
    }

    /// As [`Sweep::from_table`], the runs' plants made by `supplier` (see
    /// [`Batch::with_supplier`]).
    pub fn with_supplier(
        base: toml::Table,
        sweep: &str,
        supplier: Option<PlantSupplier>,
    ) -> Result<Sweep, (bool, ScenarioError)> {
        let batch = Batch::with_supplier(base, supplier).map_err(|e| (false, e))?;
        let spec = SweepSpec::from_toml(sweep, batch.base()).map_err(|e| (true, e))?;
        Ok(Sweep { batch, spec })
    }

    /// Runs the points `range` (a chunk of a distributed sweep); the outcomes carry their run
    /// index and equal those of the whole sweep's run.
    pub fn run_range(
        &self,
        range: std::ops::Range<usize>,
        options: &BatchOptions,
        hook: &dyn RunHook,
    ) -> Result<Vec<RunOutcome>, String> {
        let total = self.spec.run_count();
        if range.start > range.end || range.end > total {
            return Err(format!(
                "runs {}..{} are outside the sweep's 0..{total}",
                range.start, range.end
            ));
        }
        let variants: Vec<Variant> = self
            .spec
            .points_in(range.clone())
            .into_iter()
            .map(|p| p.variant)
            .collect();
        self.batch.run_from(range.start, &variants, options, hook)
    }

    /// Runs every point, keeping each run's summary row only ([`SweepTable`]): the variants
    /// are made and run in blocks of [`TABLE_BLOCK`], each outcome reduced to its row on the
    /// worker that ran it, so memory grows by about 200 B per run, not by the outcome's 22 KB.
    /// The table's files are the bytes of [`Sweep::run`]'s.
    pub fn run_table(
        &self,
        options: &BatchOptions,
        hook: &dyn RunHook,
    ) -> Result<SweepTable, String> {
        let total = self.spec.run_count();
        let compactor = Compactor::default();
        let mut table = compactor.table(self.batch.name().to_string(), self.spec.clone(), total);
        let mut start = 0;
        while start < total {
            let end = (start + TABLE_BLOCK).min(total);
            let variants: Vec<Variant> = self
                .spec
                .points_in(start..end)
                .into_iter()
                .map(|p| p.variant)
                .collect();
            let block = self
                .batch
                .run_from_map(start, &variants, options, hook, &|o| compactor.keep(o))?;
            block.into_iter().for_each(|row| table.push(row));
            start = end;
        }
        Ok(compactor.finish(table))
    }

    /// The result from every run's outcome (e.g. chunks gathered from a cluster), checked to
    /// be exactly the sweep's runs.
    pub fn assemble(&self, mut outcomes: Vec<RunOutcome>) -> Result<SweepResult, String> {
        outcomes.sort_by_key(|o| o.index);
        let total = self.spec.run_count();
        if outcomes.len() != total || outcomes.iter().enumerate().any(|(i, o)| o.index != i) {
            return Err(format!(
                "the outcomes are not the sweep's {total} runs, each once ({} given)",
                outcomes.len()
            ));
        }
        Ok(SweepResult {
            scenario: self.batch.name().to_string(),
            spec: self.spec.clone(),
            points: self.spec.points(),
            outcomes,
        })
    }

    /// Runs every point.
    pub fn run(&self, options: &BatchOptions, hook: &dyn RunHook) -> Result<SweepResult, String> {
        let points = self.spec.points();
        let variants: Vec<Variant> = points.iter().map(|p| p.variant.clone()).collect();
        let outcomes = self.batch.run(&variants, options, hook)?;
        Ok(SweepResult {
            scenario: self.batch.name().to_string(),
            spec: self.spec.clone(),
            points,
            outcomes,
        })
    }
}

/// One run's outcome as JSON (no record), for moving chunks between processes.
#[derive(serde::Serialize, serde::Deserialize)]
struct OutcomeRecord {
    index: usize,
    seed: Option<u64>,
    status: RunStatus,
    message: String,
    metrics: Option<Metrics>,
}

/// Outcomes as a JSON array (their records are dropped).
pub fn outcomes_to_json(outcomes: &[RunOutcome]) -> String {
    let records: Vec<OutcomeRecord> = outcomes
        .iter()
        .map(|o| OutcomeRecord {
            index: o.index,
            seed: o.seed,
            status: o.status,
            message: o.message.clone(),
            metrics: o.metrics.clone(),
        })
        .collect();
    serde_json::to_string(&records).unwrap_or_default()
}

/// The inverse of [`outcomes_to_json`].
pub fn outcomes_from_json(text: &str) -> Result<Vec<RunOutcome>, String> {
    let records: Vec<OutcomeRecord> =
        serde_json::from_str(text).map_err(|e| format!("not a chunk of sweep outcomes: {e}"))?;
    Ok(records
        .into_iter()
        .map(|r| RunOutcome {
            index: r.index,
            seed: r.seed,
            status: r.status,
            message: r.message,
            metrics: r.metrics,
            record: None,
        })
        .collect())
}

impl SweepResult {
    /// Every metric column, in order of first appearance over the runs.
    pub fn metric_columns(&self) -> Vec<String> {
        self.table().metric_columns()
    }

    /// The value of metric column `column` for each run (`None`: not ok, or no value).
    pub fn metric(&self, column: &str) -> Vec<Option<f64>> {
        self.table().metric(column)
    }

    /// How many runs ended with each status.
    pub fn counts(&self) -> BTreeMap<&'static str, usize> {
        self.table().counts()
    }

    /// The compact form of the result, from which its files are written ([`SweepTable`]).
    pub fn table(&self) -> SweepTable {
        let compactor = Compactor::default();
        let mut table = compactor.table(
            self.scenario.clone(),
            self.spec.clone(),
            self.outcomes.len(),
        );
        for o in &self.outcomes {
            table.push(compactor.keep(o.clone()));
        }
        compactor.finish(table)
    }

    /// `summary.csv` ([`SweepTable::write_summary_csv`]).
    pub fn summary_csv(&self) -> String {
        self.table().summary_csv()
    }

    /// `summary.json` ([`SweepTable::write_summary_json`]).
    pub fn summary_json(&self) -> String {
        self.table().summary_json()
    }

    /// Runs that did not complete.
    pub fn failures(&self) -> impl Iterator<Item = &RunOutcome> {
        self.outcomes.iter().filter(|o| o.status != RunStatus::Ok)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::metrics::{ControlMetrics, ErrorMetrics};

    #[test]
    fn quantiles_interpolate() {
        let s = Statistics::of(&[4.0, 1.0, 3.0, 2.0, f64::NAN]).unwrap();
        assert_eq!((s.n, s.min, s.max, s.median), (4, 1.0, 4.0, 2.5));
        assert!((s.p05 - 1.15).abs() < 1e-12 && (s.p95 - 3.85).abs() < 1e-12);
        assert!((s.sd - (5.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(Statistics::of(&[f64::NAN]), None);
    }

    #[test]
    fn metric_cells_cover_every_serialized_metric() {
        // A metric added to metrics.json must appear in the sweep summary too.
        let e = ErrorMetrics {
            ame: 1.0,
            mean: 0.0,
            mse: 0.0,
            sd: 0.0,
            rms: 0.0,
            iae: 0.0,
            ise: 0.0,
            itae: 0.0,
            time_to_band: Some(1.0),
            settling_time: Some(1.0),
            steady_state_mean_abs: 0.0,
            steady_state_max_abs: 0.0,
            overshoot: 0.0,
        };
        let u = ControlMetrics {
            energy: 0.0,
            peak: 0.0,
            total_variation_per_second: 0.0,
            high_frequency_power_share: Some(0.0),
        };
        let keys = |v: serde_json::Value| -> Vec<String> {
            v.as_object().unwrap().keys().cloned().collect()
        };
        let mut a: Vec<String> = e.cells().iter().map(|(k, _)| k.to_string()).collect();
        let mut b = keys(serde_json::to_value(&e).unwrap());
        a.sort();
        b.sort();
        assert_eq!(a, b);
        let mut a: Vec<String> = u.cells().iter().map(|(k, _)| k.to_string()).collect();
        let mut b = keys(serde_json::to_value(&u).unwrap());
        a.sort();
        b.sort();
        assert_eq!(a, b);
    }
}
