//! `kind = "electropneumatic_actuator"`: P4, seeds 002 §3 / 003 §3.1, the electropneumatic bench
//! (ISO 6358 valves, servodistributor dynamics, stiction; [`slidemode_plants::ElectropneumaticActuator`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::engine::lane_blocks::same;
use slidemode_plants::{ElectropneumaticActuator, FrictionParams, PneumaticParams};

/// `[plant] kind = "electropneumatic_actuator"`: every parameter of spec P4, named.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElectropneumaticSpec {
    /// Piston area `S` \[m^2\] (> 0).
    pub area: f64,
    /// Half stroke \[m\] (> 0).
    pub half_stroke: f64,
    /// Dead volume per chamber \[m^3\] (>= 0).
    pub dead_volume: f64,
    /// `r` \[J/(kg K)\] (> 0).
    pub gas_constant: f64,
    /// `T` \[K\] (> 0).
    pub temperature: f64,
    /// `k` (>= 1, <= 1.4).
    pub polytropic_index: f64,
    /// Supply (absolute) \[Pa\] (> exhaust_pressure).
    pub supply_pressure: f64,
    /// Exhaust (absolute) \[Pa\] (> 0).
    pub exhaust_pressure: f64,
    /// `M` \[kg\] (> 0).
    pub mass: f64,
    /// `bv` \[N s/m\] (>= 0).
    pub viscous_friction: f64,
    /// ISO 6358 `C_max` \[m^3/(s Pa)\] (> 0).
    pub conductance: f64,
    /// ISO 6358 `b` (>= 1e-6, <= 1 - 1e-6).
    pub critical_ratio: f64,
    /// ISO 6358 `ρ0` \[kg/m^3\] (> 0).
    pub reference_density: f64,
    /// ISO 6358 `T0` \[K\] (> 0).
    pub reference_temperature: f64,
    /// Full-scale command \[V\] (> 0).
    pub command_range: f64,
    /// Coulomb friction \[N\] (>= 0).
    pub coulomb: f64,
    /// Stiction \[N\] (>= coulomb).
    pub stiction: f64,
    /// Stribeck velocity \[m/s\] (> 0).
    pub stribeck_velocity: f64,
    /// Stick band \[m/s\] (> 0).
    pub stick_band: f64,
    /// Servodistributor `ωn` \[rad/s\] (> 0).
    pub valve_frequency: f64,
    /// Servodistributor `ζ` (> 0).
    pub valve_damping: f64,
    /// What the pressure rates and the piston force read inside an integration stage:
    /// `clamped` (default) or `raw` pressures (the flows always read them clamped).
    #[serde(default)]
    pub stage_pressures: Option<StagePressuresSpec>,
    /// `(p_P, p_N, v, y, x_v, x_v')` at t = 0.
    pub initial_state: Vec<f64>,
}

/// `plant.stage_pressures` of the electropneumatic actuator (see
/// [`slidemode_plants::StagePressures`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StagePressuresSpec {
    /// Clamped to `[p_e, p_s]` (default).
    Clamped,
    /// The stage's raw pressures.
    Raw,
}

impl ElectropneumaticSpec {
    /// The physical parameters (shared by the plant and its control model).
    pub fn params(&self) -> slidemode_plants::PneumaticParams<f64> {
        slidemode_plants::PneumaticParams {
            area: self.area,
            half_stroke: self.half_stroke,
            dead_volume: self.dead_volume,
            gas_constant: self.gas_constant,
            temperature: self.temperature,
            polytropic_index: self.polytropic_index,
            supply_pressure: self.supply_pressure,
            exhaust_pressure: self.exhaust_pressure,
            mass: self.mass,
            viscous_friction: self.viscous_friction,
            conductance: self.conductance,
            critical_ratio: self.critical_ratio,
            reference_density: self.reference_density,
            reference_temperature: self.reference_temperature,
            command_range: self.command_range,
        }
    }

    /// The friction parameters.
    pub fn friction(&self) -> slidemode_plants::FrictionParams<f64> {
        slidemode_plants::FrictionParams {
            coulomb: self.coulomb,
            stiction: self.stiction,
            stribeck_velocity: self.stribeck_velocity,
            stick_band: self.stick_band,
        }
    }

    /// `plant.stage_pressures`, `clamped` by default.
    fn stage_pressures(&self) -> slidemode_plants::StagePressures {
        match self.stage_pressures {
            None | Some(StagePressuresSpec::Clamped) => slidemode_plants::StagePressures::Clamped,
            Some(StagePressuresSpec::Raw) => slidemode_plants::StagePressures::Raw,
        }
    }
}

impl PlantKind for ElectropneumaticSpec {
    const NAME: &'static str = "electropneumatic_actuator";
    const SUMMARY: &'static str = "P4 electropneumatic bench, seeds 002/003: ISO 6358 valves, servo dynamics, stiction; voltage [V], force [N]";
    const KEYS: &'static [KeyDoc] = generated_keys!(ElectropneumaticSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            ElectropneumaticActuator::new(
                self.params(),
                self.friction(),
                self.valve_frequency,
                self.valve_damping,
            )
            .map_err(super::on_plant)?
            .with_stage_pressures(self.stage_pressures()),
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let p: Vec<_> = each.iter().map(|s| (s.params(), s.friction())).collect();
        let p: Vec<_> = p.iter().collect();
        let g = |f: fn(&PneumaticParams<f64>) -> f64| lift.gather(&p, |(q, _)| f(q));
        let h = |f: fn(&FrictionParams<f64>) -> f64| lift.gather(&p, |(_, q)| f(q));
        let params = PneumaticParams {
            area: g(|q| q.area),
            half_stroke: g(|q| q.half_stroke),
            dead_volume: g(|q| q.dead_volume),
            gas_constant: g(|q| q.gas_constant),
            temperature: g(|q| q.temperature),
            polytropic_index: g(|q| q.polytropic_index),
            supply_pressure: g(|q| q.supply_pressure),
            exhaust_pressure: g(|q| q.exhaust_pressure),
            mass: g(|q| q.mass),
            viscous_friction: g(|q| q.viscous_friction),
            conductance: g(|q| q.conductance),
            critical_ratio: g(|q| q.critical_ratio),
            reference_density: g(|q| q.reference_density),
            reference_temperature: g(|q| q.reference_temperature),
            command_range: g(|q| q.command_range),
        };
        let friction = FrictionParams {
            coulomb: h(|q| q.coulomb),
            stiction: h(|q| q.stiction),
            stribeck_velocity: h(|q| q.stribeck_velocity),
            stick_band: h(|q| q.stick_band),
        };
        Some(Box::new(
            ElectropneumaticActuator::new(
                params,
                friction,
                lift.gather(each, |s| s.valve_frequency),
                lift.gather(each, |s| s.valve_damping),
            )
            .ok()?
            .with_stage_pressures(same(each, |s| s.stage_pressures())?),
        ))
    }
}
