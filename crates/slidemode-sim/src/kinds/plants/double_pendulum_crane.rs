//! `kind = "double_pendulum_crane"`: P10 (plants-m2.md), the overhead crane with a hook and a
//! payload, `M(q) q̈ = Q` ([`slidemode_plants::DoublePendulumCrane`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::engine::lane_blocks::same;
use slidemode_plants::{DoublePendulumCrane, DoublePendulumCraneOutput, DoublePendulumCraneParams};

/// `kind = "double_pendulum_crane"`: the substitute lab-scale defaults of `plants-m2.md`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DoublePendulumCraneSpec {
    /// `M` \[kg\] (> 0).
    pub trolley_mass: f64,
    /// `m1` \[kg\] (> 0).
    pub hook_mass: f64,
    /// `m2` \[kg\] (> 0).
    pub payload_mass: f64,
    /// `l1` \[m\] (> 0).
    pub hook_rope: f64,
    /// `l2` \[m\] (> 0).
    pub payload_rope: f64,
    /// `g` \[m/s^2\] (>= 0).
    pub gravity: f64,
    /// `f_r0` \[N\] (>= 0) of `F_r = f_r0 tanh(ẋ/0.01)`.
    pub friction_level: f64,
    /// `d1` \[N m s\] (>= 0).
    pub hook_damping: f64,
    /// `d2` \[N m s\] (>= 0).
    pub payload_damping: f64,
    /// `all` (`y = (x, θ1, θ2)`, default) or `position`.
    pub output: DoublePendulumCraneOutputSpec,
    /// `(x, ẋ, θ1, θ̇1, θ2, θ̇2)` at t = 0 (default at rest).
    pub initial_state: Vec<f64>,
}

/// What the double-pendulum crane measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DoublePendulumCraneOutputSpec {
    /// `y = (x, θ1, θ2)`.
    #[default]
    All,
    /// `y = x`.
    Position,
}

impl Default for DoublePendulumCraneSpec {
    fn default() -> Self {
        let p = DoublePendulumCraneParams::<f64>::lab();
        DoublePendulumCraneSpec {
            trolley_mass: p.trolley_mass,
            hook_mass: p.hook_mass,
            payload_mass: p.payload_mass,
            hook_rope: p.hook_rope,
            payload_rope: p.payload_rope,
            gravity: p.gravity,
            friction_level: p.friction_level,
            hook_damping: p.hook_damping,
            payload_damping: p.payload_damping,
            output: DoublePendulumCraneOutputSpec::All,
            initial_state: vec![0.0; 6],
        }
    }
}

impl DoublePendulumCraneSpec {
    /// The model's parameters (the lockstep reads them too).
    pub fn params(&self) -> DoublePendulumCraneParams<f64> {
        DoublePendulumCraneParams {
            trolley_mass: self.trolley_mass,
            hook_mass: self.hook_mass,
            payload_mass: self.payload_mass,
            hook_rope: self.hook_rope,
            payload_rope: self.payload_rope,
            gravity: self.gravity,
            friction_level: self.friction_level,
            hook_damping: self.hook_damping,
            payload_damping: self.payload_damping,
            output: match self.output {
                DoublePendulumCraneOutputSpec::All => DoublePendulumCraneOutput::All,
                DoublePendulumCraneOutputSpec::Position => DoublePendulumCraneOutput::Position,
            },
        }
    }
}

impl PlantKind for DoublePendulumCraneSpec {
    const NAME: &'static str = "double_pendulum_crane";
    const SUMMARY: &'static str = "P10 overhead crane with hook and payload (plants-m2), M(q) q'' = Q; force [N], disturbances trolley force (matched) and payload force (unmatched); output all or position";
    const KEYS: &'static [KeyDoc] = generated_keys!(DoublePendulumCraneSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            DoublePendulumCrane::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        let g = |f: fn(&DoublePendulumCraneParams<f64>) -> f64| lift.gather(&p, f);
        Some(Box::new(
            DoublePendulumCrane::new(DoublePendulumCraneParams {
                trolley_mass: g(|q| q.trolley_mass),
                hook_mass: g(|q| q.hook_mass),
                payload_mass: g(|q| q.payload_mass),
                hook_rope: g(|q| q.hook_rope),
                payload_rope: g(|q| q.payload_rope),
                gravity: g(|q| q.gravity),
                friction_level: g(|q| q.friction_level),
                hook_damping: g(|q| q.hook_damping),
                payload_damping: g(|q| q.payload_damping),
                output: same(&p, |q| q.output)?,
            })
            .ok()?,
        ))
    }
}
