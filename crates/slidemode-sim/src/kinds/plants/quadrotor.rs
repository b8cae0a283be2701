//! `kind = "quadrotor"`: P11 (plants-m2.md), the quadrotor with '+' rotors, Z-Y-X Euler angles
//! and z up, Luukkonen's parameters by default ([`slidemode_plants::Quadrotor`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::engine::lane_blocks::same;
use slidemode_plants::{QuadInput, QuadOutput, Quadrotor, QuadrotorParams};

/// `kind = "quadrotor"`: every parameter defaults to `plants-m2.md`'s (Luukkonen 2011).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct QuadrotorSpec {
    /// `m` \[kg\] (> 0).
    pub mass: f64,
    /// `l` \[m\] (> 0).
    pub arm: f64,
    /// `Ixx` \[kg m^2\] (> 0).
    pub inertia_xx: f64,
    /// `Iyy` \[kg m^2\] (> 0).
    pub inertia_yy: f64,
    /// `Izz` \[kg m^2\] (> 0).
    pub inertia_zz: f64,
    /// `c_τ = k_m/k_f` \[m\] (> 0).
    pub torque_ratio: f64,
    /// Per-rotor thrust limit `f_max` \[N\] (> 0) (default none).
    pub thrust_limit: Option<f64>,
    /// `g` \[m/s^2\] (>= 0).
    pub gravity: f64,
    /// `wrench` (`(T, τx, τy, τz)`, default) or `thrusts` (`f1 … f4`).
    pub input: QuadInputSpec,
    /// `altitude_attitude` (`(z, φ, θ, ψ)`, default) or `pose` (`(x, y, z, φ, θ, ψ)`).
    pub output: QuadOutputSpec,
    /// The 12 states at t = 0 (default at rest at the origin).
    pub initial_state: Vec<f64>,
}

/// The quadrotor's inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum QuadInputSpec {
    /// `(T, τx, τy, τz)`.
    #[default]
    Wrench,
    /// `f1 … f4`.
    Thrusts,
}

/// The quadrotor's outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum QuadOutputSpec {
    /// `(z, φ, θ, ψ)`.
    #[default]
    AltitudeAttitude,
    /// `(x, y, z, φ, θ, ψ)`.
    Pose,
}

impl Default for QuadrotorSpec {
    fn default() -> Self {
        let p = slidemode_plants::QuadrotorParams::<f64>::luukkonen();
        QuadrotorSpec {
            mass: p.mass,
            arm: p.arm,
            inertia_xx: p.inertia_xx,
            inertia_yy: p.inertia_yy,
            inertia_zz: p.inertia_zz,
            torque_ratio: p.torque_ratio,
            thrust_limit: None,
            gravity: p.gravity,
            input: QuadInputSpec::Wrench,
            output: QuadOutputSpec::AltitudeAttitude,
            initial_state: vec![0.0; 12],
        }
    }
}

impl QuadrotorSpec {
    /// The model's parameters (the lockstep reads them too).
    pub fn params(&self) -> QuadrotorParams<f64> {
        QuadrotorParams {
            mass: self.mass,
            arm: self.arm,
            inertia_xx: self.inertia_xx,
            inertia_yy: self.inertia_yy,
            inertia_zz: self.inertia_zz,
            torque_ratio: self.torque_ratio,
            thrust_limit: self.thrust_limit,
            gravity: self.gravity,
            input: match self.input {
                QuadInputSpec::Wrench => QuadInput::Wrench,
                QuadInputSpec::Thrusts => QuadInput::Thrusts,
            },
            output: match self.output {
                QuadOutputSpec::AltitudeAttitude => QuadOutput::AltitudeAttitude,
                QuadOutputSpec::Pose => QuadOutput::Pose,
            },
        }
    }
}

impl PlantKind for QuadrotorSpec {
    const NAME: &'static str = "quadrotor";
    const SUMMARY: &'static str = "P11 quadrotor (plants-m2), '+' rotors, Z-Y-X Euler angles, z up; input wrench or thrusts, output altitude_attitude or pose; input matrix diag(m/(c phi c theta), Ixx, Iyy, Izz)";
    const KEYS: &'static [KeyDoc] = generated_keys!(QuadrotorSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            Quadrotor::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        // A limit in every run or in none.
        let limited = same(&p, |q| q.thrust_limit.is_some())?;
        Some(Box::new(
            Quadrotor::new(QuadrotorParams {
                mass: lift.gather(&p, |q| q.mass),
                arm: lift.gather(&p, |q| q.arm),
                inertia_xx: lift.gather(&p, |q| q.inertia_xx),
                inertia_yy: lift.gather(&p, |q| q.inertia_yy),
                inertia_zz: lift.gather(&p, |q| q.inertia_zz),
                torque_ratio: lift.gather(&p, |q| q.torque_ratio),
                thrust_limit: limited
                    .then(|| lift.gather(&p, |q| q.thrust_limit.unwrap_or(f64::NAN))),
                gravity: lift.gather(&p, |q| q.gravity),
                input: same(&p, |q| q.input)?,
                output: same(&p, |q| q.output)?,
            })
            .ok()?,
        ))
    }
}
