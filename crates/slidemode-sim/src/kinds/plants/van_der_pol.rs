//! `kind = "van_der_pol"`: the Van der Pol oscillator with a matched input,
//! `x1' = x2, x2' = μ (1 − x1²) x2 − ω² x1 + u + d` (van der Pol 1926,
//! DOI 10.1080/14786442608564127; [`slidemode_plants::VanDerPol`]).

use serde::Deserialize;
use slidemode_core::Real;
use slidemode_plants::{VanDerPol, VanDerPolParams};

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::language::error::ScenarioError;

/// `[plant] kind = "van_der_pol"`: the self-excited oscillator, a nonlinear benchmark.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VanDerPolSpec {
    /// `μ` \[1/s\] (>= 0): the nonlinear damping, negative inside `|x1| < 1` (default 1.0).
    #[serde(default = "one")]
    pub damping: f64,
    /// `ω` \[rad/s\] (> 0) (default 1.0).
    #[serde(default = "one")]
    pub natural_frequency: f64,
    /// `(x1, x2)` at t = 0.
    pub initial_state: Vec<f64>,
}

fn one() -> f64 {
    1.0
}

impl VanDerPolSpec {
    /// The model's parameters (the lockstep reads them too).
    pub fn params(&self) -> VanDerPolParams<f64> {
        VanDerPolParams {
            damping: self.damping,
            natural_frequency: self.natural_frequency,
        }
    }
}

impl PlantKind for VanDerPolSpec {
    const NAME: &'static str = "van_der_pol";
    const SUMMARY: &'static str = "Van der Pol oscillator x'' = mu (1 - x^2) x' - w^2 x + u + d (van der Pol 1926), a self-excited nonlinear benchmark; input and disturbance matched [1/s^2], output x";
    const KEYS: &'static [KeyDoc] = generated_keys!(VanDerPolSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            VanDerPol::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        Some(Box::new(
            VanDerPol::new(VanDerPolParams {
                damping: lift.gather(&p, |q| q.damping),
                natural_frequency: lift.gather(&p, |q| q.natural_frequency),
            })
            .ok()?,
        ))
    }
}
