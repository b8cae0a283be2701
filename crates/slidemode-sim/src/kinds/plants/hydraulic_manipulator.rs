//! `kind = "hydraulic_manipulator"`: P5, seed 004 (1), (4)–(10), the 2-DOF deep-sea hydraulic
//! manipulator (cylinders, flow law, servo valves, end stops;
//! [`slidemode_plants::HydraulicManipulator`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::engine::lane_blocks::same;
use slidemode_plants::{HydraulicManipulator, HydraulicManipulatorParams, Linkage};

/// `[plant] kind = "hydraulic_manipulator"`: every parameter of spec P5, named.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicManipulatorSpec {
    /// `m1, m2` \[kg\] (> 0).
    pub link_mass: [f64; 2],
    /// `l1, l2` \[m\] (> 0).
    pub link_length: [f64; 2],
    /// Added inertia / link inertia about its joint (>= 0).
    pub added_inertia_fraction: f64,
    /// `cd` \[N m s^2/rad^2\] (>= 0).
    pub drag_coefficient: f64,
    /// `g` \[m/s^2\] (>= 0).
    pub gravity: f64,
    /// `Fc` \[N m\] (>= 0).
    pub coulomb_friction: f64,
    /// `b` \[N m s/rad\] (>= 0).
    pub viscous_friction: f64,
    /// `A` \[m^2\] (> 0).
    pub piston_area: f64,
    /// `V01 = V02` \[m^3\] (> 0).
    pub chamber_volume: f64,
    /// The lever `y = ra q`: `ra` \[m/rad\] (> 0) (give this or `slider_crank`).
    #[serde(default)]
    pub lever_arm: Option<f64>,
    /// A slider–crank linkage instead of the lever.
    #[serde(default)]
    pub slider_crank: Option<SliderCrankSpec>,
    /// Half stroke \[m\] (> 0, < chamber_volume / piston_area) (end stops).
    pub half_stroke: f64,
    /// `Ps` \[Pa\] (> return_pressure).
    pub supply_pressure: f64,
    /// `Pr` \[Pa\] (>= 0).
    pub return_pressure: f64,
    /// `βe` \[Pa\] (> 0).
    pub bulk_modulus: f64,
    /// `kq` \[m^3/(s sqrt(Pa))\] (> 0).
    pub flow_gain: f64,
    /// Spool travel in command units (> 0) (flow saturates beyond it).
    pub valve_range: f64,
    /// Internal leakage `Cl` \[m^3/(s Pa)\] (>= 0) from chamber 1 to 2; absent: 0 (seed 004's assumption).
    #[serde(default)]
    pub internal_leakage: Option<f64>,
    /// Valve `ωv` \[rad/s\] (> 0).
    pub valve_frequency: f64,
    /// Valve `ζv` (> 0).
    pub valve_damping: f64,
    /// `(q1, q2, q1', q2', P1_1, P1_2, P2_1, P2_2, xv1, xv2, xv1', xv2')` at t = 0.
    pub initial_state: Vec<f64>,
}

/// `plant.slider_crank`: `y(q) = L(q) − L(0)`, `L = sqrt(a² + b² − 2ab cos(q + q0))`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SliderCrankSpec {
    /// `a` \[m\] (> 0): joint to the cylinder's pivot.
    pub base: f64,
    /// `b` \[m\] (> 0): joint to the rod's attachment on the link.
    pub crank: f64,
    /// `q0` \[rad\] (in (0, π)): the angle between them at q = 0.
    pub offset: f64,
}

impl HydraulicManipulatorSpec {
    /// The physical parameters; exactly one of `lever_arm` and `slider_crank` must be given.
    pub fn params(
        &self,
    ) -> Result<slidemode_plants::HydraulicManipulatorParams<f64>, ScenarioError> {
        use slidemode_plants::Linkage;
        let linkage = match (self.lever_arm, self.slider_crank) {
            (Some(arm), None) => Linkage::Lever { arm },
            (None, Some(c)) => Linkage::SliderCrank {
                base: c.base,
                crank: c.crank,
                offset: c.offset,
            },
            (Some(_), Some(_)) => {
                return Err(ScenarioError::new(
                    "plant.slider_crank",
                    "give either lever_arm or slider_crank, not both",
                ))
            }
            (None, None) => return Err(ScenarioError::new(
                "plant.lever_arm",
                "missing: give lever_arm (y = ra q) or a slider_crank = { base, crank, offset }",
            )),
        };
        Ok(slidemode_plants::HydraulicManipulatorParams {
            link_mass: self.link_mass,
            link_length: self.link_length,
            added_inertia_fraction: self.added_inertia_fraction,
            drag_coefficient: self.drag_coefficient,
            gravity: self.gravity,
            coulomb_friction: self.coulomb_friction,
            viscous_friction: self.viscous_friction,
            piston_area: self.piston_area,
            chamber_volume: self.chamber_volume,
            linkage,
            half_stroke: self.half_stroke,
            supply_pressure: self.supply_pressure,
            return_pressure: self.return_pressure,
            bulk_modulus: self.bulk_modulus,
            flow_gain: self.flow_gain,
            valve_range: self.valve_range,
            internal_leakage: self.internal_leakage.unwrap_or(0.0),
            valve_frequency: self.valve_frequency,
            valve_damping: self.valve_damping,
        })
    }
}

impl PlantKind for HydraulicManipulatorSpec {
    const NAME: &'static str = "hydraulic_manipulator";
    const SUMMARY: &'static str = "P5 2-DOF deep-sea hydraulic manipulator, seed 004: cylinders, flow law, servo valves, end stops; valve commands, torques [N m]";
    const KEYS: &'static [KeyDoc] = generated_keys!(HydraulicManipulatorSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            HydraulicManipulator::new(self.params()?).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each
            .iter()
            .map(|s| s.params().ok())
            .collect::<Option<_>>()?;
        let p: Vec<&HydraulicManipulatorParams<f64>> = ps.iter().collect();
        let g = |f: fn(&HydraulicManipulatorParams<f64>) -> f64| lift.gather(&p, f);
        // The linkage's numbers: the lever's arm, or the slider–crank's base, crank and offset.
        let number = |k: usize| {
            lift.gather(&p, |q| match q.linkage {
                Linkage::Lever { arm } => [arm, f64::NAN, f64::NAN][k],
                Linkage::SliderCrank {
                    base,
                    crank,
                    offset,
                } => [base, crank, offset][k],
            })
        };
        same(&p, |q| std::mem::discriminant(&q.linkage))?;
        let linkage = match p[0].linkage {
            Linkage::Lever { .. } => Linkage::Lever { arm: number(0) },
            Linkage::SliderCrank { .. } => Linkage::SliderCrank {
                base: number(0),
                crank: number(1),
                offset: number(2),
            },
        };
        Some(Box::new(
            HydraulicManipulator::new(HydraulicManipulatorParams {
                link_mass: [g(|q| q.link_mass[0]), g(|q| q.link_mass[1])],
                link_length: [g(|q| q.link_length[0]), g(|q| q.link_length[1])],
                added_inertia_fraction: g(|q| q.added_inertia_fraction),
                drag_coefficient: g(|q| q.drag_coefficient),
                gravity: g(|q| q.gravity),
                coulomb_friction: g(|q| q.coulomb_friction),
                viscous_friction: g(|q| q.viscous_friction),
                piston_area: g(|q| q.piston_area),
                chamber_volume: g(|q| q.chamber_volume),
                linkage,
                half_stroke: g(|q| q.half_stroke),
                supply_pressure: g(|q| q.supply_pressure),
                return_pressure: g(|q| q.return_pressure),
                bulk_modulus: g(|q| q.bulk_modulus),
                flow_gain: g(|q| q.flow_gain),
                valve_range: g(|q| q.valve_range),
                internal_leakage: g(|q| q.internal_leakage),
                valve_frequency: g(|q| q.valve_frequency),
                valve_damping: g(|q| q.valve_damping),
            })
            .ok()?,
        ))
    }
}
