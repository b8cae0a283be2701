//! Any scenario file as one runnable job: a closed loop or a differentiation study.

use crate::engine::divergence::DivergenceError;
use crate::engine::recorder::TimeSeries;
use crate::engine::simulation::{Simulation, SimulationResult};
use crate::language::error::ScenarioError;
use crate::runs::differentiation::{DifferentiationResult, DifferentiationStudy};
use crate::scenario::ScenarioFile;

/// A validated scenario of either type.
pub enum Job {
    /// A plant in closed loop.
    ClosedLoop(Box<Simulation>),
    /// An open-loop differentiation study.
    Differentiation(Box<DifferentiationStudy>),
}

/// What a job produced.
#[derive(Debug, Clone, PartialEq)]
pub enum JobOutput {
    /// From a closed loop.
    ClosedLoop(SimulationResult),
    /// From a differentiation study.
    Differentiation(DifferentiationResult),
}

impl Job {
    /// Parses and validates any scenario file.
    pub fn from_toml(text: &str) -> Result<Job, ScenarioError> {
        Job::from_table(crate::language::parse::parse_table(text)?)
    }

    /// Validates a parsed scenario table (e.g. one with overrides applied).
    pub fn from_table(table: toml::Table) -> Result<Job, ScenarioError> {
        Ok(match ScenarioFile::from_table(table)? {
            ScenarioFile::ClosedLoop(s) => Job::ClosedLoop(Box::new(crate::build(&s)?)),
            ScenarioFile::Differentiation(s) => {
                Job::Differentiation(Box::new(DifferentiationStudy::build(&s)?))
            }
        })
    }

    /// The scenario's `name`.
    pub fn name(&self) -> &str {
        match self {
            Job::ClosedLoop(s) => s.name(),
            Job::Differentiation(s) => s.name(),
        }
    }

    /// Integration steps.
    pub fn steps(&self) -> u64 {
        match self {
            Job::ClosedLoop(s) => s.steps(),
            Job::Differentiation(s) => s.steps(),
        }
    }

    /// Rows and columns of its `timeseries.csv`.
    pub fn record_size(&self) -> (u64, usize) {
        match self {
            Job::ClosedLoop(s) => (s.rows(), s.columns().len()),
            Job::Differentiation(s) => (s.rows(), s.column_count()),
        }
    }

    /// Runs it, keeping also `time` and the named columns at every integration step (closed
    /// loops; a differentiation study has no such record: `None`).
    pub fn run_full_resolution(
        self,
        columns: &[&str],
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<(JobOutput, Option<TimeSeries>), DivergenceError> {
        Ok(match self {
            Job::ClosedLoop(s) => {
                let (result, full) = s.run_full_resolution(columns, progress)?;
                (JobOutput::ClosedLoop(result), Some(full))
            }
            Job::Differentiation(s) => (JobOutput::Differentiation(s.run(progress)?), None),
        })
    }

    /// Runs it.
    pub fn run(self, progress: &mut dyn FnMut(u64, u64)) -> Result<JobOutput, DivergenceError> {
        Ok(match self {
            Job::ClosedLoop(s) => JobOutput::ClosedLoop(s.run(progress)?),
            Job::Differentiation(s) => JobOutput::Differentiation(s.run(progress)?),
        })
    }
}

impl JobOutput {
    /// The recorded time series.
    pub fn series(&self) -> &TimeSeries {
        match self {
            JobOutput::ClosedLoop(r) => &r.series,
            JobOutput::Differentiation(r) => &r.series,
        }
    }

    /// `metrics.json`, pretty-printed, with a final newline.
    pub fn metrics_json(&self) -> String {
        match self {
            JobOutput::ClosedLoop(r) => r.metrics.json(),
            JobOutput::Differentiation(r) => {
                // Plain numbers, strings and maps: encoding cannot fail.
                let mut json = serde_json::to_string_pretty(&r.metrics).expect("metrics serialize");
                json.push('\n');
                json
            }
        }
    }
}
