#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod actuator;
pub mod batch;
mod build;
pub mod catalog;
pub mod chattering;
pub mod check;
mod closed_loop;
pub mod compiled;
pub mod conditions;
mod controller;
mod derivative;
pub mod differentiation;
pub mod discretization;
pub mod divergence;
pub mod error;
pub mod field_values;
pub mod input;
pub mod integrator;
pub mod job;
pub mod keys;
pub mod kinds;
pub mod lane_blocks;
pub mod lanes;
pub mod law_stage;
pub mod laws;
pub mod lockstep;
pub mod metrics;
pub mod overrides;
mod parse;
mod pipeline;
#[cfg(test)]
mod plant_fuzz;
mod pre_feedback;
pub mod printable;
pub mod recorder;
pub mod rng;
pub mod scenario;
pub mod schema;
mod sensor;
pub mod session;
mod short_copy;
pub mod signal;
pub mod simulation;
pub mod statistics;
pub mod sweep;
pub mod sweep_spec;
pub mod sweep_table;
pub mod table_keys;
pub mod template;
mod time_cache;
mod values;

pub use build::{build, build_with_plant, ExternalPlant, DEFAULT_DIVERGENCE_BOUND};
pub use divergence::{DivergenceError, DivergenceKind};
pub use error::ScenarioError;
pub use job::{Job, JobOutput};
pub use scenario::{Scenario, ScenarioFile};
pub use simulation::{Metrics, Simulation, SimulationResult};

/// Parses, validates and builds a scenario from TOML text.
pub fn load(text: &str) -> Result<Simulation, ScenarioError> {
    build(&Scenario::from_toml(text)?)
}
