//! `kind = "pmsm"`: P12 (plants-m2.md), the surface permanent-magnet synchronous motor in the dq
//! frame, the BLY171D motor by default ([`slidemode_plants::Pmsm`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::engine::lane_blocks::same;
use slidemode_plants::{Pmsm, PmsmOutput, PmsmParams};

/// `kind = "pmsm"`: every parameter defaults to the BLY171D motor of `plants-m2.md`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PmsmSpec {
    /// `p` (>= 1, <= 1000).
    pub pole_pairs: f64,
    /// `R_s` \[Ω\] (>= 0).
    pub resistance: f64,
    /// `L_d` \[H\] (> 0).
    pub inductance_d: f64,
    /// `L_q` \[H\] (> 0).
    pub inductance_q: f64,
    /// `ψ_f` \[Wb\] (>= 0).
    pub flux: f64,
    /// `J` \[kg m^2\] (> 0).
    pub inertia: f64,
    /// `B` \[N m s\] (>= 0).
    pub friction: f64,
    /// Adds the rotor angle `θ_m` as a fourth state.
    pub with_angle: bool,
    /// `currents_and_speed` (`y = (i_d, i_q, ω_m)`, default) or `d_current_and_speed`
    /// (`y = (i_d, ω_m)`, one output per voltage for per-channel laws).
    pub output: PmsmOutputSpec,
    /// `(i_d, i_q, ω_m[, θ_m])` at t = 0 (default at rest).
    pub initial_state: Vec<f64>,
}

/// What the drive measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PmsmOutputSpec {
    /// `y = (i_d, i_q, ω_m)`.
    #[default]
    CurrentsAndSpeed,
    /// `y = (i_d, ω_m)`.
    DCurrentAndSpeed,
}

impl Default for PmsmSpec {
    fn default() -> Self {
        let p = slidemode_plants::PmsmParams::<f64>::bly171d();
        PmsmSpec {
            pole_pairs: p.pole_pairs,
            resistance: p.resistance,
            inductance_d: p.inductance_d,
            inductance_q: p.inductance_q,
            flux: p.flux,
            inertia: p.inertia,
            friction: p.friction,
            with_angle: false,
            output: PmsmOutputSpec::CurrentsAndSpeed,
            initial_state: vec![0.0; 3],
        }
    }
}

impl PmsmSpec {
    /// The model's parameters (the lockstep reads them too).
    pub fn params(&self) -> PmsmParams<f64> {
        PmsmParams {
            pole_pairs: self.pole_pairs,
            resistance: self.resistance,
            inductance_d: self.inductance_d,
            inductance_q: self.inductance_q,
            flux: self.flux,
            inertia: self.inertia,
            friction: self.friction,
            with_angle: self.with_angle,
            output: match self.output {
                PmsmOutputSpec::CurrentsAndSpeed => PmsmOutput::CurrentsAndSpeed,
                PmsmOutputSpec::DCurrentAndSpeed => PmsmOutput::DCurrentAndSpeed,
            },
        }
    }
}

impl PlantKind for PmsmSpec {
    const NAME: &'static str = "pmsm";
    const SUMMARY: &'static str = "P12 surface PMSM in the dq frame (plants-m2), BLY171D by default; voltages v_d, v_q [V], load torque [N m]; output currents_and_speed or d_current_and_speed";
    const KEYS: &'static [KeyDoc] = generated_keys!(PmsmSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            Pmsm::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        Some(Box::new(
            Pmsm::new(PmsmParams {
                pole_pairs: lift.gather(&p, |q| q.pole_pairs),
                resistance: lift.gather(&p, |q| q.resistance),
                inductance_d: lift.gather(&p, |q| q.inductance_d),
                inductance_q: lift.gather(&p, |q| q.inductance_q),
                flux: lift.gather(&p, |q| q.flux),
                inertia: lift.gather(&p, |q| q.inertia),
                friction: lift.gather(&p, |q| q.friction),
                with_angle: same(&p, |q| q.with_angle)?,
                output: same(&p, |q| q.output)?,
            })
            .ok()?,
        ))
    }
}
