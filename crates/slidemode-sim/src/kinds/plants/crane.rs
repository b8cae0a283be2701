//! `kind = "crane"`: P9 (plants-m2.md), the single-pendulum overhead crane with a fixed rope
//! ([`slidemode_plants::Crane`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::engine::lane_blocks::same;
use slidemode_plants::{Crane, CraneOutput, CraneParams};

/// `[plant] kind = "crane"`: P9 (plants-m2.md), the single-pendulum overhead crane, fixed
/// rope.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CraneSpec {
    /// `M` \[kg\] (> 0) (default 7.0).
    #[serde(default = "default_trolley_mass")]
    pub trolley_mass: f64,
    /// `m` \[kg\] (> 0) (default 1.025).
    #[serde(default = "default_payload_mass")]
    pub payload_mass: f64,
    /// `l` \[m\] (> 0) (default 0.75).
    #[serde(default = "default_rope_length")]
    pub rope_length: f64,
    /// `g` \[m/s^2\] (>= 0) (default 9.8).
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// `f_r0` \[N\] (>= 0) of `F_r = f_r0 tanh(ẋ/ε) − k_r |ẋ| ẋ` (default 0: no friction).
    #[serde(default)]
    pub friction_level: f64,
    /// `ε` \[m/s\] (> 0) (default 0.01).
    #[serde(default = "default_friction_smoothing")]
    pub friction_smoothing: f64,
    /// `k_r` \[N s^2/m^2\] (default 0).
    #[serde(default)]
    pub friction_quadratic: f64,
    /// `both` (`y = (x, θ)`, default), `position` or `angle`.
    #[serde(default)]
    pub output: Option<CraneOutputSpec>,
    /// `(x, ẋ, θ, θ̇)` at t = 0.
    pub initial_state: Vec<f64>,
}

fn default_trolley_mass() -> f64 {
    7.0
}

fn default_payload_mass() -> f64 {
    1.025
}

fn default_rope_length() -> f64 {
    0.75
}

fn default_friction_smoothing() -> f64 {
    0.01
}

/// What the crane measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CraneOutputSpec {
    /// `y = (x, θ)`.
    Both,
    /// `y = x`.
    Position,
    /// `y = θ`.
    Angle,
}

fn default_gravity() -> f64 {
    9.8
}

impl CraneSpec {
    /// The model's parameters (the lockstep reads them too).
    pub fn params(&self) -> CraneParams<f64> {
        CraneParams {
            trolley_mass: self.trolley_mass,
            payload_mass: self.payload_mass,
            rope_length: self.rope_length,
            gravity: self.gravity,
            friction_level: self.friction_level,
            friction_smoothing: self.friction_smoothing,
            friction_quadratic: self.friction_quadratic,
            output: match self.output {
                None | Some(CraneOutputSpec::Both) => CraneOutput::Both,
                Some(CraneOutputSpec::Position) => CraneOutput::Position,
                Some(CraneOutputSpec::Angle) => CraneOutput::Angle,
            },
        }
    }
}

impl PlantKind for CraneSpec {
    const NAME: &'static str = "crane";
    const SUMMARY: &'static str = "P9 single-pendulum overhead crane (plants-m2), fixed rope; force [N], disturbances trolley force (matched) and payload force (unmatched); output both, position or angle";
    const KEYS: &'static [KeyDoc] = generated_keys!(CraneSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            Crane::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        Some(Box::new(
            Crane::new(CraneParams {
                trolley_mass: lift.gather(&p, |q| q.trolley_mass),
                payload_mass: lift.gather(&p, |q| q.payload_mass),
                rope_length: lift.gather(&p, |q| q.rope_length),
                gravity: lift.gather(&p, |q| q.gravity),
                friction_level: lift.gather(&p, |q| q.friction_level),
                friction_smoothing: lift.gather(&p, |q| q.friction_smoothing),
                friction_quadratic: lift.gather(&p, |q| q.friction_quadratic),
                output: same(&p, |q| q.output)?,
            })
            .ok()?,
        ))
    }
}
