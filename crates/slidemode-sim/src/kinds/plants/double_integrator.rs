//! `kind = "double_integrator"`: P6 (plants-m2.md), the chain of `n` integrators
//! `x_n' = u + d` ([`slidemode_plants::DoubleIntegrator`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::engine::lane_blocks::same;
use slidemode_plants::{DoubleIntegrator, DoubleIntegratorParams, IntegratorOutput};

/// `[plant] kind = "double_integrator"`: P6 (plants-m2.md), the n-th order chain of
/// integrators, `x_n' = u + d`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DoubleIntegratorSpec {
    /// `n` (>= 1, <= 8) (default 2).
    #[serde(default = "default_chain_order")]
    pub order: usize,
    /// `position` (`y = x1`, default) or `full` (`y = x`).
    #[serde(default)]
    pub output: Option<ChainOutput>,
    /// `x(0)`, n entries.
    pub initial_state: Vec<f64>,
}

fn default_chain_order() -> usize {
    2
}

/// What a chain of integrators measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChainOutput {
    /// `y = x1`.
    Position,
    /// `y = x`.
    Full,
}

impl DoubleIntegratorSpec {
    /// The model's parameters (the lockstep reads them too).
    pub fn params(&self) -> DoubleIntegratorParams {
        DoubleIntegratorParams {
            order: self.order,
            output: match self.output {
                None | Some(ChainOutput::Position) => IntegratorOutput::Position,
                Some(ChainOutput::Full) => IntegratorOutput::Full,
            },
        }
    }
}

impl PlantKind for DoubleIntegratorSpec {
    const NAME: &'static str = "double_integrator";
    const SUMMARY: &'static str = "P6 chain of n integrators (plants-m2), x_n' = u + d; order 1-8 (default 2), output position or full";
    const KEYS: &'static [KeyDoc] = generated_keys!(DoubleIntegratorSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            DoubleIntegrator::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], _lift: &Lift<T>) -> Option<GenericPlant<T>> {
        // Parameter-free: the same chain for every run.
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        Some(Box::new(DoubleIntegrator::new(same(&p, |q| *q)?).ok()?))
    }
}
