//! `kind = "pendulum"`: P1, seed 000 (42), the damped pendulum
//! `J θ̈ = −M g L sin θ − Vs θ̇ + u + J η` ([`slidemode_plants::Pendulum`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use slidemode_plants::{Pendulum, PendulumParams};

/// `[plant] kind = "pendulum"`: P1, seed 000 (42).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PendulumSpec {
    /// `M` \[kg\] (> 0).
    pub mass: f64,
    /// `L` \[m\] (> 0).
    pub length: f64,
    /// `g` \[m/s^2\] (>= 0).
    pub gravity: f64,
    /// `Vs` \[N m s/rad\] (>= 0).
    pub viscous_friction: f64,
    /// `J` \[kg m^2\] (> 0) (default M L^2, a point mass at the rod's end).
    #[serde(default)]
    pub inertia: Option<f64>,
    /// `(theta, omega)` at t = 0.
    pub initial_state: Vec<f64>,
}

impl PendulumSpec {
    /// The model's parameters; `J = M L²` by default (the lockstep reads them too).
    pub fn params(&self) -> PendulumParams<f64> {
        PendulumParams {
            mass: self.mass,
            length: self.length,
            gravity: self.gravity,
            viscous_friction: self.viscous_friction,
            inertia: self
                .inertia
                .unwrap_or(self.mass * self.length * self.length),
        }
    }
}

impl PlantKind for PendulumSpec {
    const NAME: &'static str = "pendulum";
    const SUMMARY: &'static str =
        "P1 damped pendulum, seed 000 (42); input torque [N m], disturbance eta [rad/s^2]";
    const KEYS: &'static [KeyDoc] = generated_keys!(PendulumSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            Pendulum::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        let g = |f: fn(&PendulumParams<f64>) -> f64| lift.gather(&p, f);
        Some(Box::new(
            Pendulum::new(PendulumParams {
                mass: g(|q| q.mass),
                length: g(|q| q.length),
                gravity: g(|q| q.gravity),
                viscous_friction: g(|q| q.viscous_friction),
                inertia: g(|q| q.inertia),
            })
            .ok()?,
        ))
    }
}
