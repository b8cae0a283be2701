//! `kind = "two_link_arm"`: P2, seed 000 (49)–(51), the planar two-link arm
//! `M(q) q̈ + C(q, q̇) q̇ + G(q) = τ + p(t)` ([`slidemode_plants::TwoLinkArm`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use slidemode_plants::{TwoLinkArm, TwoLinkArmParams};

/// `[plant] kind = "two_link_arm"`: P2, seed 000 (49)–(51).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwoLinkArmSpec {
    /// `m1` \[kg\] (> 0).
    pub mass1: f64,
    /// `m2` \[kg\] (> 0).
    pub mass2: f64,
    /// `Iz1` \[kg m^2\] (> 0).
    pub inertia1: f64,
    /// `Iz2` \[kg m^2\] (> 0).
    pub inertia2: f64,
    /// `l1` \[m\] (> 0).
    pub length1: f64,
    /// `r1` \[m\] (> 0).
    pub com1: f64,
    /// `r2` \[m\] (> 0).
    pub com2: f64,
    /// `g` \[m/s^2\] (>= 0).
    pub gravity: f64,
    /// `(q1, q2, q1', q2')` at t = 0.
    pub initial_state: Vec<f64>,
}

impl TwoLinkArmSpec {
    /// The model's parameters (the lockstep reads them too).
    pub fn params(&self) -> TwoLinkArmParams<f64> {
        TwoLinkArmParams {
            mass1: self.mass1,
            mass2: self.mass2,
            inertia1: self.inertia1,
            inertia2: self.inertia2,
            length1: self.length1,
            com1: self.com1,
            com2: self.com2,
            gravity: self.gravity,
        }
    }
}

impl PlantKind for TwoLinkArmSpec {
    const NAME: &'static str = "two_link_arm";
    const SUMMARY: &'static str =
        "P2 planar two-link arm, seed 000 (49)-(51); torques [N m], disturbance p(t) [N m]";
    const KEYS: &'static [KeyDoc] = generated_keys!(TwoLinkArmSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            TwoLinkArm::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        let g = |f: fn(&TwoLinkArmParams<f64>) -> f64| lift.gather(&p, f);
        Some(Box::new(
            TwoLinkArm::new(TwoLinkArmParams {
                mass1: g(|q| q.mass1),
                mass2: g(|q| q.mass2),
                inertia1: g(|q| q.inertia1),
                inertia2: g(|q| q.inertia2),
                length1: g(|q| q.length1),
                com1: g(|q| q.com1),
                com2: g(|q| q.com2),
                gravity: g(|q| q.gravity),
            })
            .ok()?,
        ))
    }
}
