//! `kind = "external"`: a plant whose equations a program supplies (Python:
//! `slidemode.CallablePlant`, a Python callable or a compiled function such as a numba
//! `cfunc`), declared by its signals and named parameters; a scenario file alone cannot run it.
//! The parameters are key paths (`plant.parameters.m`) for overrides and sweeps: the program
//! reads each run's values from the resolved table when it supplies that run's plant
//! ([`crate::runs::batch::PlantSupplier`]).

use std::collections::BTreeMap;

use serde::Deserialize;

use super::ExternalPlant;
use super::{BoxedPlant, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;

/// `kind = "external"`: the signals of a plant whose equations a program supplies.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExternalPlantSpec {
    /// State names.
    pub states: Vec<String>,
    /// Their units (default `-`).
    #[serde(default)]
    pub state_units: Option<Vec<String>>,
    /// Input names (units `-`).
    pub inputs: Vec<String>,
    /// The measured outputs, as indices of states (`y_i = x[outputs[i]]`).
    pub outputs: Vec<usize>,
    /// Disturbance channel names (default none).
    #[serde(default)]
    pub disturbances: Vec<String>,
    /// The nominal input matrix (outputs × inputs, row-major), for `controller.input_gain =
    /// { kind = "plant" }`; absent: the plant has none.
    #[serde(default)]
    pub input_matrix: Option<Vec<f64>>,
    /// `x(0)`.
    pub initial_state: Vec<f64>,
    /// Named constants the supplied equations read, each a key path (`plant.parameters.m`)
    /// for `--set` and sweeps (e.g. { m = 1.0, k = 20.0 }; default none).
    #[serde(default)]
    pub parameters: BTreeMap<String, f64>,
}

impl PlantKind for ExternalPlantSpec {
    const NAME: &'static str = "external";
    const SUMMARY: &'static str = "a plant whose equations a program supplies (Python: slidemode.CallablePlant); states, inputs, outputs (state indices), disturbances, parameters, initial_state";
    const KEYS: &'static [KeyDoc] = generated_keys!(ExternalPlantSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Err(ScenarioError::new(
            "plant.kind",
            "`external` plants are supplied by a program (Python: slidemode.run(..., \
             plant=slidemode.CallablePlant(...))); a scenario file cannot run one alone",
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn supplied(&self, plant: ExternalPlant) -> Result<BoxedPlant, ScenarioError> {
        let names = |v: &[slidemode_plants::SignalInfo]| {
            v.iter().map(|s| s.name.to_string()).collect::<Vec<_>>()
        };
        if names(plant.states()) != self.states
            || names(plant.inputs()) != self.inputs
            || names(plant.disturbances()) != self.disturbances
            || plant.outputs().len() != self.outputs.len()
        {
            return Err(ScenarioError::new(
                "plant",
                "the supplied plant's signals differ from the scenario's `external` declaration",
            ));
        }
        for (i, v) in self.initial_state.iter().enumerate() {
            crate::language::values::finite(&format!("plant.initial_state[{i}]"), *v)?;
        }
        for (name, v) in &self.parameters {
            crate::language::values::finite(&format!("plant.parameters.{name}"), *v)?;
        }
        if self.initial_state.len() != self.states.len() {
            return Err(ScenarioError::new(
                "plant.initial_state",
                format!(
                    "must have {} entries, got {}",
                    self.states.len(),
                    self.initial_state.len()
                ),
            ));
        }
        Ok(plant)
    }
}
