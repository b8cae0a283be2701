//! `kind = "dc_motor_pendulum"`: P3, seed 001 (1)–(4), the DC motor–pendulum
//! `θ̈ = −f0 θ̇ − (fc/J) sgn θ̇ − (gmL/J) sin θ + (ku/J) v + Z/J`
//! ([`slidemode_plants::DcMotorPendulum`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use slidemode_plants::{DcMotorPendulum, DcMotorPendulumParams};

/// `[plant] kind = "dc_motor_pendulum"`: P3, seed 001 (1)–(4).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcMotorPendulumSpec {
    /// `f0` \[1/s\] (>= 0).
    pub viscous_coefficient: f64,
    /// `fc/J` \[rad/s^2\] (>= 0).
    pub coulomb_coefficient: f64,
    /// `gmL/J` \[rad/s^2\] (>= 0).
    pub gravity_coefficient: f64,
    /// `ku/J` \[rad/(s^2 V)\] (> 0).
    pub input_gain: f64,
    /// `(theta, omega)` at t = 0.
    pub initial_state: Vec<f64>,
}

impl DcMotorPendulumSpec {
    /// The model's parameters (the lockstep reads them too).
    pub fn params(&self) -> DcMotorPendulumParams<f64> {
        DcMotorPendulumParams {
            viscous_coefficient: self.viscous_coefficient,
            coulomb_coefficient: self.coulomb_coefficient,
            gravity_coefficient: self.gravity_coefficient,
            input_gain: self.input_gain,
        }
    }
}

impl PlantKind for DcMotorPendulumSpec {
    const NAME: &'static str = "dc_motor_pendulum";
    const SUMMARY: &'static str =
        "P3 DC motor-pendulum, seed 001 (1)-(4); input voltage [V], load Z/J [rad/s^2]";
    const KEYS: &'static [KeyDoc] = generated_keys!(DcMotorPendulumSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            DcMotorPendulum::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        let g = |f: fn(&DcMotorPendulumParams<f64>) -> f64| lift.gather(&p, f);
        Some(Box::new(
            DcMotorPendulum::new(DcMotorPendulumParams {
                viscous_coefficient: g(|q| q.viscous_coefficient),
                coulomb_coefficient: g(|q| q.coulomb_coefficient),
                gravity_coefficient: g(|q| q.gravity_coefficient),
                input_gain: g(|q| q.input_gain),
            })
            .ok()?,
        ))
    }
}
