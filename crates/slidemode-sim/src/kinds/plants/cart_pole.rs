//! `kind = "cart_pole"`: P8 (plants-m2.md), the inverted pendulum on a cart with Gymnasium's
//! defaults ([`slidemode_plants::CartPole`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::engine::lane_blocks::same;
use slidemode_plants::{CartFriction, CartPole, CartPoleOutput, CartPoleParams};

/// `[plant] kind = "cart_pole"`: P8 (plants-m2.md), the inverted pendulum on a cart,
/// Gymnasium's defaults.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CartPoleSpec {
    /// `m_c` \[kg\] (> 0) (default 1.0).
    #[serde(default = "default_cart_mass")]
    pub cart_mass: f64,
    /// `m_p` \[kg\] (> 0) (default 0.1).
    #[serde(default = "default_pole_mass")]
    pub pole_mass: f64,
    /// `l` \[m\] (> 0), pivot to the pole's centre of mass (default 0.5).
    #[serde(default = "default_half_length")]
    pub half_length: f64,
    /// `J_p` \[kg m^2\] (>= 0) about the centre of mass (default the uniform rod `m_p l²/3`).
    #[serde(default)]
    pub pole_inertia: Option<f64>,
    /// `g` \[m/s^2\] (>= 0) (default 9.8).
    #[serde(default = "default_cart_pole_gravity")]
    pub gravity: f64,
    /// Cart friction (default none).
    #[serde(default)]
    pub cart_friction: Option<CartFrictionSpec>,
    /// `μ_p` \[N m s\] (>= 0) (default 0).
    #[serde(default)]
    pub hinge_friction: f64,
    /// `both` (`y = (x_c, θ)`, default), `angle` or `position`.
    #[serde(default)]
    pub output: Option<CartPoleOutputSpec>,
    /// `(x_c, ẋ_c, θ, θ̇)` at t = 0.
    pub initial_state: Vec<f64>,
}

fn default_cart_mass() -> f64 {
    1.0
}

fn default_pole_mass() -> f64 {
    0.1
}

fn default_half_length() -> f64 {
    0.5
}

fn default_cart_pole_gravity() -> f64 {
    9.8
}

/// `plant.cart_friction`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum CartFrictionSpec {
    /// `b_c ẋ`.
    Viscous {
        /// `b_c` \[N s/m\].
        coefficient: f64,
    },
    /// BSA83's `μ_c sgn(ẋ)`, regularized with `tanh(ẋ/1e-3)`.
    CoulombBsa {
        /// `μ_c` \[N\].
        coefficient: f64,
    },
}

/// What the cart–pole measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CartPoleOutputSpec {
    /// `y = (x_c, θ)`.
    Both,
    /// `y = θ`.
    Angle,
    /// `y = x_c`.
    Position,
}

impl CartPoleSpec {
    /// The model's parameters; `J = m l² / 3` by default (the lockstep reads them too).
    pub fn params(&self) -> CartPoleParams<f64> {
        CartPoleParams {
            cart_mass: self.cart_mass,
            pole_mass: self.pole_mass,
            half_length: self.half_length,
            pole_inertia: self
                .pole_inertia
                .unwrap_or(self.pole_mass * self.half_length * self.half_length / 3.0),
            gravity: self.gravity,
            cart_friction: match self.cart_friction {
                None => CartFriction::None,
                Some(CartFrictionSpec::Viscous { coefficient }) => {
                    CartFriction::Viscous(coefficient)
                }
                Some(CartFrictionSpec::CoulombBsa { coefficient }) => {
                    CartFriction::CoulombBsa(coefficient)
                }
            },
            hinge_friction: self.hinge_friction,
            output: match self.output {
                None | Some(CartPoleOutputSpec::Both) => CartPoleOutput::Both,
                Some(CartPoleOutputSpec::Angle) => CartPoleOutput::Angle,
                Some(CartPoleOutputSpec::Position) => CartPoleOutput::Position,
            },
        }
    }
}

impl PlantKind for CartPoleSpec {
    const NAME: &'static str = "cart_pole";
    const SUMMARY: &'static str = "P8 inverted pendulum on a cart (plants-m2), Gymnasium's CartPole defaults; force [N], disturbances cart force (matched) and pole torque (unmatched); output both, angle or position";
    const KEYS: &'static [KeyDoc] = generated_keys!(CartPoleSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            CartPole::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        let friction = |q: &CartPoleParams<f64>| match q.cart_friction {
            CartFriction::None => f64::NAN,
            CartFriction::Viscous(c) | CartFriction::CoulombBsa(c) => c,
        };
        same(&p, |q| std::mem::discriminant(&q.cart_friction))?;
        Some(Box::new(
            CartPole::new(CartPoleParams {
                cart_mass: lift.gather(&p, |q| q.cart_mass),
                pole_mass: lift.gather(&p, |q| q.pole_mass),
                half_length: lift.gather(&p, |q| q.half_length),
                pole_inertia: lift.gather(&p, |q| q.pole_inertia),
                gravity: lift.gather(&p, |q| q.gravity),
                cart_friction: match p[0].cart_friction {
                    CartFriction::None => CartFriction::None,
                    CartFriction::Viscous(_) => CartFriction::Viscous(lift.gather(&p, friction)),
                    CartFriction::CoulombBsa(_) => CartFriction::CoulombBsa(lift.gather(&p, friction)),
                },
                hinge_friction: lift.gather(&p, |q| q.hinge_friction),
                output: same(&p, |q| q.output)?,
            })
            .ok()?,
        ))
    }
}
