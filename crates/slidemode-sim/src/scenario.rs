//! Scenario files (TOML): the data a simulation is built from.
//!
//! Every table refuses unknown keys; every tagged choice is written `kind = "..."`. Parsing
//! checks syntax and types ([`Scenario::from_toml`]); [`crate::build`] checks values and
//! dimensions. Both report the key path. See `scenarios/*.toml` for complete examples.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::error::ScenarioError;
/// `[derivative]`: the error-rate source, one of the registered derivative kinds
/// ([`crate::kinds::derivatives`]).
pub use crate::kinds::derivatives::DerivativeSpec;
use crate::signal::SignalSpec;

/// The schema version this build reads.
pub const SCHEMA_VERSION: u32 = 1;

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Must equal [`SCHEMA_VERSION`] (1).
    pub schema_version: u32,
    /// Short identifier, used in reports.
    pub name: String,
    /// One or two sentences on what the scenario shows.
    #[serde(default)]
    pub description: String,
    /// Seed of every random stream (sensor noise) (default 0).
    #[serde(default)]
    pub seed: u64,
    /// Time base and integrator.
    pub simulation: SimulationSpec,
    /// The plant and its initial state.
    pub plant: PlantSpec,
    /// One signal per plant disturbance channel (`[[disturbance]]`); absent means zero.
    #[serde(default)]
    pub disturbance: Vec<SignalSpec>,
    /// One signal per plant output (`[[reference]]`).
    pub reference: Vec<SignalSpec>,
    /// Measurement chain; absent means ideal.
    #[serde(default)]
    pub sensor: SensorSpec,
    /// Where the controller's error rate comes from.
    pub derivative: DerivativeSpec,
    /// The control law and how it is wired.
    pub controller: ControllerSpec,
    /// Actuator chain; absent means ideal.
    #[serde(default)]
    pub actuator: ActuatorSpec,
    /// Metric settings.
    #[serde(default)]
    pub metrics: MetricsSpec,
    /// Recording settings.
    #[serde(default)]
    pub output: OutputSpec,
    /// Bounds the gain conditions need (`slidemode check`); never used by the simulation.
    #[serde(default)]
    pub assumptions: AssumptionsSpec,
}

/// `[assumptions]`: the bounds a designer assumed, which the gain conditions are checked against.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AssumptionsSpec {
    /// Bound on the differentiated signal's highest derivative (`L` of A1: `|f''| ≤ L`).
    #[serde(default)]
    pub lipschitz: Option<f64>,
    /// Bound on the matched disturbance: `|w| ≤ d0` (B1, C8's r), `|c| ≤ C` (C3).
    #[serde(default)]
    pub disturbance_bound: Option<f64>,
    /// C8's uncertainty bound `r` (`|w| ≤ r`); default `disturbance_bound`.
    #[serde(default)]
    pub uncertainty_bound: Option<f64>,
    /// Bound on the disturbance's rate `|δ'| ≤ C` (C4).
    #[serde(default)]
    pub disturbance_rate_bound: Option<f64>,
    /// `φ_m`: smallest input gain of the sliding dynamics (C3), default 1 (exact input gain).
    #[serde(default)]
    pub input_gain_min: Option<f64>,
    /// `φ_M`: largest input gain (C3), default 1.
    #[serde(default)]
    pub input_gain_max: Option<f64>,
    /// `p ∈ (0, 1)` of the B1 gain rule.
    #[serde(default)]
    pub observer_p: Option<f64>,
}

impl AssumptionsSpec {
    /// Checks every bound like any other scenario value: finite, non-negative bounds, `p` in
    /// (0, 1), input-gain bounds positive with min ≤ max.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let at = |k: &str| format!("assumptions.{k}");
        let num = crate::error::number;
        for (key, v) in [
            ("lipschitz", self.lipschitz),
            ("disturbance_bound", self.disturbance_bound),
            ("uncertainty_bound", self.uncertainty_bound),
            ("disturbance_rate_bound", self.disturbance_rate_bound),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(ScenarioError::new(
                        at(key),
                        format!("a bound must be a finite number ≥ 0, got {}", num(v)),
                    ));
                }
            }
        }
        for (key, v) in [
            ("input_gain_min", self.input_gain_min),
            ("input_gain_max", self.input_gain_max),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(ScenarioError::new(
                        at(key),
                        format!("an input-gain bound must be finite and > 0, got {}", num(v)),
                    ));
                }
            }
        }
        let (lo, hi) = (
            self.input_gain_min.unwrap_or(1.0),
            self.input_gain_max.unwrap_or(1.0),
        );
        if lo > hi {
            return Err(ScenarioError::new(
                at("input_gain_min"),
                format!(
                    "{} is above input_gain_max = {} (an omitted bound is 1); valid: min ≤ max",
                    num(lo),
                    num(hi)
                ),
            ));
        }
        if let Some(p) = self.observer_p {
            if !(p > 0.0 && p < 1.0) {
                return Err(ScenarioError::new(
                    at("observer_p"),
                    format!("must lie in (0, 1) (the B1 gain rule's p), got {}", num(p)),
                ));
            }
        }
        Ok(())
    }
}

fn default_chain_order() -> usize {
    2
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

/// What a chain of integrators measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChainOutput {
    /// `y = x1`.
    Position,
    /// `y = x`.
    Full,
}

/// `kind = "double_pendulum_crane"`: the substitute lab-scale defaults of `plants-m2.md`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DoublePendulumCraneSpec {
    /// `M` \[kg\].
    pub trolley_mass: f64,
    /// `m1` \[kg\].
    pub hook_mass: f64,
    /// `m2` \[kg\].
    pub payload_mass: f64,
    /// `l1` \[m\].
    pub hook_rope: f64,
    /// `l2` \[m\].
    pub payload_rope: f64,
    /// `g` \[m/s^2\].
    pub gravity: f64,
    /// `f_r0` \[N\] of `F_r = f_r0 tanh(ẋ/0.01)`.
    pub friction_level: f64,
    /// `d1` \[N m s\].
    pub hook_damping: f64,
    /// `d2` \[N m s\].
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
        let p = slidemode_plants::DoublePendulumCraneParams::<f64>::lab();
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

/// `kind = "quadrotor"`: every parameter defaults to `plants-m2.md`'s (Luukkonen 2011).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct QuadrotorSpec {
    /// `m` \[kg\].
    pub mass: f64,
    /// `l` \[m\].
    pub arm: f64,
    /// `Ixx` \[kg m^2\].
    pub inertia_xx: f64,
    /// `Iyy` \[kg m^2\].
    pub inertia_yy: f64,
    /// `Izz` \[kg m^2\].
    pub inertia_zz: f64,
    /// `c_τ = k_m/k_f` \[m\].
    pub torque_ratio: f64,
    /// Per-rotor thrust limit `f_max` \[N\] (default none).
    pub thrust_limit: Option<f64>,
    /// `g` \[m/s^2\].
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

/// `kind = "pmsm"`: every parameter defaults to the BLY171D motor of `plants-m2.md`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PmsmSpec {
    /// `p`.
    pub pole_pairs: f64,
    /// `R_s` \[Ω\].
    pub resistance: f64,
    /// `L_d` \[H\].
    pub inductance_d: f64,
    /// `L_q` \[H\].
    pub inductance_q: f64,
    /// `ψ_f` \[Wb\].
    pub flux: f64,
    /// `J` \[kg m^2\].
    pub inertia: f64,
    /// `B` \[N m s\].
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

/// `kind = "surface_vessel"`: every coefficient defaults to CyberShip II (Fossen's SNAME
/// names: `x_udot` is `X_u̇`, `y_rv` multiplies `|r| v`, `y_vr` multiplies `|v| r`, ...).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfaceVesselSpec {
    /// `m` \\[kg\\].
    pub mass: f64,
    /// `I_z` \[kg m^2\].
    pub yaw_inertia: f64,
    /// `x_g` \\[m\\].
    pub cg_x: f64,
    /// `x_udot`.
    pub x_udot: f64,
    /// `y_vdot`.
    pub y_vdot: f64,
    /// `y_rdot`.
    pub y_rdot: f64,
    /// `n_vdot`.
    pub n_vdot: f64,
    /// `n_rdot`.
    pub n_rdot: f64,
    /// `x_u`.
    pub x_u: f64,
    /// `x_uu`.
    pub x_uu: f64,
    /// `x_uuu`.
    pub x_uuu: f64,
    /// `y_v`.
    pub y_v: f64,
    /// `y_vv`.
    pub y_vv: f64,
    /// `y_rv`.
    pub y_rv: f64,
    /// `y_r`.
    pub y_r: f64,
    /// `y_vr`.
    pub y_vr: f64,
    /// `y_rr`.
    pub y_rr: f64,
    /// `n_v`.
    pub n_v: f64,
    /// `n_vv`.
    pub n_vv: f64,
    /// `n_rv`.
    pub n_rv: f64,
    /// `n_r`.
    pub n_r: f64,
    /// `n_vr`.
    pub n_vr: f64,
    /// `n_rr`.
    pub n_rr: f64,
    /// `(x_n, y_n, ψ, u, v, r)` at t = 0 (default at rest at the origin).
    pub initial_state: Vec<f64>,
}

impl Default for SurfaceVesselSpec {
    fn default() -> Self {
        let p = slidemode_plants::VesselParams::<f64>::cybership2();
        SurfaceVesselSpec {
            mass: p.mass,
            yaw_inertia: p.yaw_inertia,
            cg_x: p.cg_x,
            x_udot: p.x_udot,
            y_vdot: p.y_vdot,
            y_rdot: p.y_rdot,
            n_vdot: p.n_vdot,
            n_rdot: p.n_rdot,
            x_u: p.x_u,
            x_uu: p.x_uu,
            x_uuu: p.x_uuu,
            y_v: p.y_v,
            y_vv: p.y_vv,
            y_rv: p.y_rv,
            y_r: p.y_r,
            y_vr: p.y_vr,
            y_rr: p.y_rr,
            n_v: p.n_v,
            n_vv: p.n_vv,
            n_rv: p.n_rv,
            n_r: p.n_r,
            n_vr: p.n_vr,
            n_rr: p.n_rr,
            initial_state: vec![0.0; 6],
        }
    }
}

/// `kind = "external"`: the signals of a plant whose equations a program supplies.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExternalPlantSpec {
    /// State names.
    pub states: Vec<String>,
    /// Their units (default `-`).
    #[serde(default)]
    pub state_units: Option<Vec<String>>,
    /// Input names (units `-`).
    pub inputs: Vec<String>,
    /// The measured outputs, as indices of states (`y_i = x[outputs[i]]`).
    pub outputs: Vec<usize>,
    /// Disturbance channel names (default none).
    #[serde(default)]
    pub disturbances: Vec<String>,
    /// The nominal input matrix (outputs × inputs, row-major), for `controller.input_gain =
    /// { kind = "plant" }`; absent: the plant has none.
    #[serde(default)]
    pub input_matrix: Option<Vec<f64>>,
    /// `x(0)`.
    pub initial_state: Vec<f64>,
}

/// `[simulation]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// `rk4` (the papers' convention; default rk4) or `euler`.
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Integration step `dt` \[s\].
    pub dt: f64,
    /// Simulated time \[s\]; an integer multiple of `dt`.
    pub duration: f64,
    /// A state whose magnitude exceeds this stops the run as diverged (default 1e6).
    #[serde(default)]
    pub divergence_bound: Option<f64>,
    /// The most integration steps a run may take (default [`DEFAULT_MAX_STEPS`]): a typo in
    /// `duration` or `dt` is refused before it runs for hours. Raise it for a longer run.
    #[serde(default)]
    pub max_steps: Option<u64>,
}

/// Default `simulation.max_steps`: 10⁹ steps, some minutes of a typical loop on one core.
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000_000;

impl SimulationSpec {
    /// Steps of the run, checked against `max_steps` (overflow included).
    pub fn steps(&self, dt: f64) -> Result<u64, ScenarioError> {
        let limit = self.max_steps.unwrap_or(DEFAULT_MAX_STEPS);
        if limit == 0 {
            return Err(ScenarioError::new(
                "simulation.max_steps",
                "must be at least 1",
            ));
        }
        let n = self.duration / dt;
        if !n.is_finite() || n > limit as f64 + 0.5 {
            return Err(ScenarioError::new(
                "simulation.duration",
                format!(
                    "{} s at simulation.dt = {} s is {} steps, more than simulation.max_steps = {limit}; \
                     shorten the run, or raise max_steps if it is meant",
                    crate::error::number(self.duration),
                    crate::error::number(dt),
                    if n.is_finite() {
                        crate::error::number(n.round())
                    } else {
                        "too many".to_string()
                    }
                ),
            ));
        }
        crate::build::steps_of("simulation.duration", self.duration, dt)
    }
}

/// Fixed-step integrators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// Classic fourth-order Runge–Kutta (the default).
    #[default]
    Rk4,
    /// Explicit (forward) Euler.
    Euler,
}

/// `[plant]`: which model, its parameters and initial state.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PlantSpec {
    /// P1, seed 000 (42).
    Pendulum {
        /// `M` \[kg\].
        mass: f64,
        /// `L` \[m\].
        length: f64,
        /// `g` \[m/s^2\].
        gravity: f64,
        /// `Vs` \[N m s/rad\].
        viscous_friction: f64,
        /// `J` \[kg m^2\] (default M L^2, a point mass at the rod's end).
        #[serde(default)]
        inertia: Option<f64>,
        /// `(theta, omega)` at t = 0.
        initial_state: Vec<f64>,
    },
    /// P2, seed 000 (49)–(51).
    TwoLinkArm {
        /// `m1` \[kg\].
        mass1: f64,
        /// `m2` \[kg\].
        mass2: f64,
        /// `Iz1` \[kg m^2\].
        inertia1: f64,
        /// `Iz2` \[kg m^2\].
        inertia2: f64,
        /// `l1` \[m\].
        length1: f64,
        /// `r1` \[m\].
        com1: f64,
        /// `r2` \[m\].
        com2: f64,
        /// `g` \[m/s^2\].
        gravity: f64,
        /// `(q1, q2, q1', q2')` at t = 0.
        initial_state: Vec<f64>,
    },
    /// P4, seeds 002 §3 / 003 §3.1: the electropneumatic bench (simulation model).
    ElectropneumaticActuator(ElectropneumaticSpec),
    /// P6 (plants-m2.md): the n-th order chain of integrators, `x_n' = u + d`.
    DoubleIntegrator {
        /// `n`, 1 … 8 (default 2).
        #[serde(default = "default_chain_order")]
        order: usize,
        /// `position` (`y = x1`, default) or `full` (`y = x`).
        #[serde(default)]
        output: Option<ChainOutput>,
        /// `x(0)`, n entries.
        initial_state: Vec<f64>,
    },
    /// P8 (plants-m2.md): the inverted pendulum on a cart, Gymnasium's defaults.
    CartPole {
        /// `m_c` \[kg\] (default 1.0).
        #[serde(default = "default_cart_mass")]
        cart_mass: f64,
        /// `m_p` \[kg\] (default 0.1).
        #[serde(default = "default_pole_mass")]
        pole_mass: f64,
        /// `l` \[m\], pivot to the pole's centre of mass (default 0.5).
        #[serde(default = "default_half_length")]
        half_length: f64,
        /// `J_p` \[kg m^2\] about the centre of mass (default the uniform rod `m_p l²/3`).
        #[serde(default)]
        pole_inertia: Option<f64>,
        /// `g` \[m/s^2\] (default 9.8).
        #[serde(default = "default_cart_pole_gravity")]
        gravity: f64,
        /// Cart friction (default none).
        #[serde(default)]
        cart_friction: Option<CartFrictionSpec>,
        /// `μ_p` \[N m s\] (default 0).
        #[serde(default)]
        hinge_friction: f64,
        /// `both` (`y = (x_c, θ)`, default), `angle` or `position`.
        #[serde(default)]
        output: Option<CartPoleOutputSpec>,
        /// `(x_c, ẋ_c, θ, θ̇)` at t = 0.
        initial_state: Vec<f64>,
    },
    /// P9 (plants-m2.md): the single-pendulum overhead crane, fixed rope.
    Crane {
        /// `M` \[kg\] (default 7.0).
        #[serde(default = "default_trolley_mass")]
        trolley_mass: f64,
        /// `m` \[kg\] (default 1.025).
        #[serde(default = "default_payload_mass")]
        payload_mass: f64,
        /// `l` \[m\] (default 0.75).
        #[serde(default = "default_rope_length")]
        rope_length: f64,
        /// `g` \[m/s^2\] (default 9.8).
        #[serde(default = "default_cart_pole_gravity")]
        gravity: f64,
        /// `f_r0` \[N\] of `F_r = f_r0 tanh(ẋ/ε) − k_r |ẋ| ẋ` (default 0: no friction).
        #[serde(default)]
        friction_level: f64,
        /// `ε` \[m/s\] (default 0.01).
        #[serde(default = "default_friction_smoothing")]
        friction_smoothing: f64,
        /// `k_r` \[N s^2/m^2\] (default 0).
        #[serde(default)]
        friction_quadratic: f64,
        /// `both` (`y = (x, θ)`, default), `position` or `angle`.
        #[serde(default)]
        output: Option<CraneOutputSpec>,
        /// `(x, ẋ, θ, θ̇)` at t = 0.
        initial_state: Vec<f64>,
    },
    /// P10 (plants-m2.md): the overhead crane with a hook and a payload.
    DoublePendulumCrane(DoublePendulumCraneSpec),
    /// P11 (plants-m2.md): the quadrotor, Luukkonen's parameters by default.
    Quadrotor(QuadrotorSpec),
    /// P12 (plants-m2.md): the surface PMSM in the dq frame, the BLY171D motor by default.
    Pmsm(PmsmSpec),
    /// P13 (plants-m2.md): the 3-DOF surface vessel (Fossen), CyberShip II by default.
    SurfaceVessel(SurfaceVesselSpec),
    /// P7: `ẋ = A x + B u + E d`, `y = C x + D u`; matrices as arrays of rows.
    StateSpace {
        /// `A`, n × n.
        a: Vec<Vec<f64>>,
        /// `B`, n × m.
        b: Vec<Vec<f64>>,
        /// `E`, n × q (default `B`: matched).
        #[serde(default)]
        e: Option<Vec<Vec<f64>>>,
        /// `C`, p × n.
        c: Vec<Vec<f64>>,
        /// `D`, p × m (default zero).
        #[serde(default)]
        d: Option<Vec<Vec<f64>>>,
        /// `x(0)`, n entries.
        initial_state: Vec<f64>,
    },
    /// A plant supplied by a program (e.g. a Python callable, `slidemode.CallablePlant`),
    /// declared here by its signals; a scenario file alone cannot run it.
    External(ExternalPlantSpec),
    /// P5, seed 004 (1), (4)–(10): the 2-DOF deep-sea hydraulic manipulator.
    HydraulicManipulator(HydraulicManipulatorSpec),
    /// P3, seed 001 (1)–(4).
    DcMotorPendulum {
        /// `f0` \[1/s\].
        viscous_coefficient: f64,
        /// `fc/J` \[rad/s^2\].
        coulomb_coefficient: f64,
        /// `gmL/J` \[rad/s^2\].
        gravity_coefficient: f64,
        /// `ku/J` \[rad/(s^2 V)\].
        input_gain: f64,
        /// `(theta, omega)` at t = 0.
        initial_state: Vec<f64>,
    },
}

/// `[plant] kind = "electropneumatic_actuator"`: every parameter of spec P4, named.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElectropneumaticSpec {
    /// Piston area `S` \[m^2\].
    pub area: f64,
    /// Half stroke \[m\].
    pub half_stroke: f64,
    /// Dead volume per chamber \[m^3\].
    pub dead_volume: f64,
    /// `r` \[J/(kg K)\].
    pub gas_constant: f64,
    /// `T` \[K\].
    pub temperature: f64,
    /// `k`.
    pub polytropic_index: f64,
    /// Supply (absolute) \[Pa\].
    pub supply_pressure: f64,
    /// Exhaust (absolute) \[Pa\].
    pub exhaust_pressure: f64,
    /// `M` \[kg\].
    pub mass: f64,
    /// `bv` \[N s/m\].
    pub viscous_friction: f64,
    /// ISO 6358 `C_max` \[m^3/(s Pa)\].
    pub conductance: f64,
    /// ISO 6358 `b`.
    pub critical_ratio: f64,
    /// ISO 6358 `ρ0` \[kg/m^3\].
    pub reference_density: f64,
    /// ISO 6358 `T0` \[K\].
    pub reference_temperature: f64,
    /// Full-scale command \[V\].
    pub command_range: f64,
    /// Coulomb friction \[N\].
    pub coulomb: f64,
    /// Stiction \[N\].
    pub stiction: f64,
    /// Stribeck velocity \[m/s\].
    pub stribeck_velocity: f64,
    /// Stick band \[m/s\].
    pub stick_band: f64,
    /// Servodistributor `ωn` \[rad/s\].
    pub valve_frequency: f64,
    /// Servodistributor `ζ`.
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
}

/// `[plant] kind = "hydraulic_manipulator"`: every parameter of spec P5, named.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicManipulatorSpec {
    /// `m1, m2` \[kg\].
    pub link_mass: [f64; 2],
    /// `l1, l2` \[m\].
    pub link_length: [f64; 2],
    /// Added inertia / link inertia about its joint.
    pub added_inertia_fraction: f64,
    /// `cd` \[N m s^2/rad^2\].
    pub drag_coefficient: f64,
    /// `g` \[m/s^2\].
    pub gravity: f64,
    /// `Fc` \[N m\].
    pub coulomb_friction: f64,
    /// `b` \[N m s/rad\].
    pub viscous_friction: f64,
    /// `A` \[m^2\].
    pub piston_area: f64,
    /// `V01 = V02` \[m^3\].
    pub chamber_volume: f64,
    /// The lever `y = ra q`: `ra` \[m/rad\] (give this or `slider_crank`).
    #[serde(default)]
    pub lever_arm: Option<f64>,
    /// A slider–crank linkage instead of the lever.
    #[serde(default)]
    pub slider_crank: Option<SliderCrankSpec>,
    /// Half stroke \[m\] (end stops).
    pub half_stroke: f64,
    /// `Ps` \[Pa\].
    pub supply_pressure: f64,
    /// `Pr` \[Pa\].
    pub return_pressure: f64,
    /// `βe` \[Pa\].
    pub bulk_modulus: f64,
    /// `kq` \[m^3/(s sqrt(Pa))\].
    pub flow_gain: f64,
    /// Spool travel in command units (flow saturates beyond it).
    pub valve_range: f64,
    /// Internal leakage `Cl` \[m^3/(s Pa)\] from chamber 1 to 2; absent: 0 (seed 004's assumption).
    #[serde(default)]
    pub internal_leakage: Option<f64>,
    /// Valve `ωv` \[rad/s\].
    pub valve_frequency: f64,
    /// Valve `ζv`.
    pub valve_damping: f64,
    /// `(q1, q2, q1', q2', P1_1, P1_2, P2_1, P2_2, xv1, xv2, xv1', xv2')` at t = 0.
    pub initial_state: Vec<f64>,
}

/// `plant.slider_crank`: `y(q) = L(q) − L(0)`, `L = sqrt(a² + b² − 2ab cos(q + q0))`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SliderCrankSpec {
    /// `a` \[m\]: joint to the cylinder's pivot.
    pub base: f64,
    /// `b` \[m\]: joint to the rod's attachment on the link.
    pub crank: f64,
    /// `q0` \[rad\]: the angle between them at q = 0, in (0, π).
    pub offset: f64,
}

impl HydraulicManipulatorSpec {
    /// The physical parameters; exactly one of `lever_arm` and `slider_crank` must be given.
    pub fn params(
        &self,
    ) -> Result<slidemode_plants::HydraulicManipulatorParams<f64>, crate::ScenarioError> {
        use slidemode_plants::Linkage;
        let linkage = match (self.lever_arm, self.slider_crank) {
            (Some(arm), None) => Linkage::Lever { arm },
            (None, Some(c)) => Linkage::SliderCrank {
                base: c.base,
                crank: c.crank,
                offset: c.offset,
            },
            (Some(_), Some(_)) => {
                return Err(crate::ScenarioError::new(
                    "plant.slider_crank",
                    "give either lever_arm or slider_crank, not both",
                ))
            }
            (None, None) => return Err(crate::ScenarioError::new(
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

/// `[sensor]`: `y_m = delay(hold(quantize(y + noise)))`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Additive noise, held between its own sample instants.
    #[serde(default)]
    pub noise: Option<NoiseSpec>,
    /// Quantization step \[output unit\] (an encoder: 2π/counts).
    #[serde(default)]
    pub quantization: Option<f64>,
    /// Sample-and-hold period \[s\]; absent means a continuous measurement.
    #[serde(default)]
    pub sample_time: Option<f64>,
    /// Delay in whole sensor samples (needs `sample_time`).
    #[serde(default)]
    pub delay_samples: u32,
}

/// Sensor noise.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum NoiseSpec {
    /// Uniform in `[−amplitude, amplitude)`.
    Uniform {
        /// \[output unit\].
        amplitude: f64,
        /// A new value every `sample_time` \[s\] (default: the sensor's `sample_time`).
        #[serde(default)]
        sample_time: Option<f64>,
    },
    /// Zero-mean Gaussian.
    Gaussian {
        /// Standard deviation \[output unit\].
        std_dev: f64,
        /// A new value every `sample_time` \[s\] (default: the sensor's `sample_time`).
        #[serde(default)]
        sample_time: Option<f64>,
    },
}

/// How a differentiator's or an observer's state starts at `t = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DerivativeStart {
    /// The usual practice: the estimate of the signal itself (`z0`, `x̂1`, a filter's state)
    /// starts at the signal's first sample, the derivative estimates at 0, channel by channel.
    FirstSample,
    /// Every state at 0 (seed 000's `z0(0) = 0`; seed 001's observer "at the origin").
    Zero,
}

/// `initial_state` of a derivative source: one list for every channel, or one per channel.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(
    untagged,
    expecting = "a list of numbers (the start of every channel) or a list of such lists (one per channel)"
)]
pub enum InitialStateSpec {
    /// The same start on every channel.
    Every(Vec<f64>),
    /// One start per channel, in the plant's output order.
    PerChannel(Vec<Vec<f64>>),
}

/// Which A1 output is the derivative estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SuperTwistingEstimate {
    /// Levant's `z1`.
    Z1,
    /// `z0' = z1 − k1 sig(z0 − f)^(1/2)`, seed 000's `d`.
    Z0Rate,
}

/// Named discretizations (spec A3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DiscretizationSpec {
    /// Explicit Euler.
    ExplicitEuler,
    /// Implicit Euler (A1's closed form).
    ImplicitEuler,
    /// Taylor-augmented explicit (A2).
    TaylorAugmented,
}

impl From<DiscretizationSpec> for slidemode_core::discretization::Discretization {
    fn from(d: DiscretizationSpec) -> Self {
        use slidemode_core::discretization::Discretization as D;
        match d {
            DiscretizationSpec::ExplicitEuler => D::ExplicitEuler,
            DiscretizationSpec::ImplicitEuler => D::ImplicitEuler,
            DiscretizationSpec::TaylorAugmented => D::TaylorAugmented,
        }
    }
}

/// `[controller]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Sampled-data period with zero-order hold \[s\]; absent means continuous (evaluated at
    /// every integrator stage, the papers' convention).
    #[serde(default)]
    pub sample_time: Option<f64>,
    /// Premultiplication of the per-channel laws; absent means none.
    #[serde(default)]
    pub input_gain: Option<InputGainSpec>,
    /// The law, one channel per plant output.
    pub law: crate::laws::LawSpec,
    /// Composite control: subtract the disturbance observer's `d̂` from each channel's
    /// acceleration command (needs `derivative.kind = "disturbance_observer"` and
    /// `input_gain = { kind = "plant" }`); default false.
    #[serde(default)]
    pub disturbance_compensation: Option<bool>,
    /// The pneumatic papers' pre-feedback through a control model; absent means none.
    #[serde(default)]
    pub pre_feedback: Option<PreFeedbackSpec>,
}

/// `[controller.pre_feedback]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PreFeedbackSpec {
    /// The electropneumatic control model (spec P4), built from the plant's parameters with
    /// stated mismatch factors; the law sees the sliding variable, `u = b0⁻¹(−a0 + ν)`.
    Pneumatic {
        /// Seed 002's σ or seed 003's s.
        sliding_variable: SlidingVariableSpec,
        /// Model mass = plant mass × factor (default 1).
        #[serde(default)]
        mass_factor: Option<f64>,
        /// Model viscous friction = plant's × factor (default 1).
        #[serde(default)]
        viscous_friction_factor: Option<f64>,
        /// Model conductance = plant's × factor (default 1).
        #[serde(default)]
        flow_gain_factor: Option<f64>,
        /// The model's polytropic index (default the plant's).
        #[serde(default)]
        polytropic_index: Option<f64>,
        /// Where the acceleration comes from (default `control_model`).
        #[serde(default)]
        acceleration: Option<AccelerationSpec>,
    },
}

/// The acceleration the pneumatic pre-feedback uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AccelerationSpec {
    /// `(A(p_P − p_N) − b_v v)/M` of the control model (blind to the external force).
    ControlModel,
    /// Backward difference of the measured velocity at the controller's sample time (needs
    /// `controller.sample_time`).
    VelocityDifference,
}

/// The sliding variable of the pneumatic pre-feedback.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SlidingVariableSpec {
    /// Seed 002 (59): `σ = ë + 2ξωn ė + ωn² e`.
    Shtessel2012 {
        /// `ξ`.
        xi: f64,
        /// `ωn` \[rad/s\].
        natural_frequency: f64,
    },
    /// Seed 003 (22): `s = ė + ρ e`.
    Taleb2013 {
        /// `ρ` \[1/s\].
        slope: f64,
    },
}

/// How the channel laws `ν` become the plant input `u`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum InputGainSpec {
    /// `u_i = values_i ν_i`.
    Constant {
        /// One gain per channel.
        values: Vec<f64>,
    },
    /// `u = B(y_m) ν` with the plant's nominal input matrix (J, M(q), J/ku): seed 000's "−J(...)"
    /// and "M(q)(...)".
    Plant {},
}

/// `[actuator]`: `u_a = dynamics(rate_limit(saturate(u_c)))`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Symmetric limit `|u| ≤ saturation` \[input unit\].
    #[serde(default)]
    pub saturation: Option<f64>,
    /// `|du/dt| ≤ rate_limit` \[input unit/s\], applied once per integration step.
    #[serde(default)]
    pub rate_limit: Option<f64>,
    /// Actuator dynamics (unit DC gain).
    #[serde(default)]
    pub dynamics: Option<DynamicsSpec>,
}

/// Actuator dynamics.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum DynamicsSpec {
    /// `1/(τ s + 1)`.
    FirstOrder {
        /// `τ` \[s\].
        time_constant: f64,
    },
    /// `ωn²/(s² + 2ζωn s + ωn²)`.
    SecondOrder {
        /// `ωn` \[rad/s\].
        natural_frequency: f64,
        /// `ζ` \[-\].
        damping: f64,
    },
}

/// `[metrics]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsSpec {
    /// `[start, end]` \[s\]; default the whole run.
    #[serde(default)]
    pub window: Option<[f64; 2]>,
    /// Band `|e| < band` \[output unit\] for time-to-band and settling time.
    #[serde(default)]
    pub band: Option<f64>,
    /// Length of the final window for steady-state error \[s\]; default 10 % of the window.
    #[serde(default)]
    pub final_window: Option<f64>,
    /// Frequency above which u's power counts as chattering \[Hz\].
    #[serde(default)]
    pub chattering_cutoff: Option<f64>,
}

/// `[output]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Record every `decimation`-th integration step (default 1).
    #[serde(default = "one")]
    pub decimation: u32,
}

fn one() -> u32 {
    1
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec { decimation: 1 }
    }
}

/// A differentiation study (`type = "differentiation"`): one test signal through a sensor
/// chain, fed to several differentiators side by side, each compared with the signal's exact
/// derivatives.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DifferentiationScenario {
    /// Must equal [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Short identifier.
    pub name: String,
    /// What the study shows.
    #[serde(default)]
    pub description: String,
    /// Seed of the noise streams.
    pub seed: u64,
    /// Time base; continuous differentiators are integrated with this integrator at `dt`.
    pub simulation: SimulationSpec,
    /// The test signal (stateless).
    pub signal: SignalSpec,
    /// Unit of the signal, for column names and plots (default `-`).
    #[serde(default)]
    pub unit: Option<String>,
    /// Measurement chain.
    #[serde(default)]
    pub sensor: SensorSpec,
    /// The differentiators, each with a `label` (`[[differentiator]]`).
    pub differentiator: Vec<LabelledDerivative>,
    /// Metric window.
    #[serde(default)]
    pub metrics: StudyMetricsSpec,
    /// Recording.
    #[serde(default)]
    pub output: OutputSpec,
}

/// One `[[differentiator]]`: a label and a derivative source (the label is read first, see
/// [`ScenarioFile::from_toml`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LabelledDerivative {
    /// Name in columns, plots and metrics.
    pub label: String,
    /// The block.
    pub spec: DerivativeSpec,
}

impl<'de> Deserialize<'de> for LabelledDerivative {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // Labels are lifted out of the tables before deserializing; here only the block remains.
        let spec = DerivativeSpec::deserialize(d)?;
        Ok(LabelledDerivative {
            label: String::new(),
            spec,
        })
    }
}

/// `[metrics]` of a differentiation study.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyMetricsSpec {
    /// `[start, end]` \[s\]; default the whole run.
    #[serde(default)]
    pub window: Option<[f64; 2]>,
}

/// Any scenario file, by its top-level `type` (absent: `closed_loop`).
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioFile {
    /// A plant in closed loop.
    ClosedLoop(Box<Scenario>),
    /// An open-loop differentiation study.
    Differentiation(Box<DifferentiationScenario>),
}

/// Parses TOML text into a table (syntax only).
pub(crate) fn parse_table(text: &str) -> Result<toml::Table, ScenarioError> {
    text.parse().map_err(|e: toml::de::Error| {
        ScenarioError::new(
            "",
            format!("TOML syntax error: {}", e.to_string().trim_end()),
        )
    })
}

/// Deserializes a table with key paths in every error (see [`retag`]).
pub(crate) fn deserialize_table<T: serde::de::DeserializeOwned>(
    table: toml::Table,
) -> Result<T, ScenarioError> {
    shape_errors(&table)?;
    let mut tables = BTreeMap::new();
    let value = retag(toml::Value::Table(table), String::new(), &mut tables);
    serde_path_to_error::deserialize(value).map_err(|err| {
        let mut path = key_path(err.path());
        let raw = err.into_inner().to_string();
        // toml appends "in `key`" lines; the path already says where.
        let mut message = raw.split("\nin `").next().unwrap_or_default().trim_end().to_string();
        let enum_error =
            message.starts_with("unknown variant") || message.contains("wanted exactly 1 element");
        match tables.get(&path) {
            Some(true) if enum_error => path.push_str(".kind"),
            Some(false) if enum_error => {
                let valid = message.split_once("expected").map_or("", |(_, v)| v).trim().to_string();
                message = if valid.is_empty() {
                    "missing `kind`: this table is a tagged choice; `slidemode list` shows the kinds".into()
                } else {
                    format!("missing `kind`: this table is a tagged choice; valid kinds: {valid}")
                };
            }
            _ => {}
        }
        ScenarioError::new(path, message)
    })
}

/// The top-level tables a scenario holds once (`[simulation]`) and the arrays of tables it
/// holds as lists (`[[reference]]`).
const SINGLE_TABLES: [&str; 10] = [
    "simulation",
    "plant",
    "sensor",
    "derivative",
    "controller",
    "actuator",
    "metrics",
    "output",
    "assumptions",
    "signal",
];
const TABLE_LISTS: [&str; 3] = ["reference", "disturbance", "differentiator"];

/// Errors serde would word poorly: a table written as an array of tables or the other way
/// round, and a `kind` that is not a string.
fn shape_errors(table: &toml::Table) -> Result<(), ScenarioError> {
    for (key, value) in table {
        match value {
            toml::Value::Array(a)
                if SINGLE_TABLES.contains(&key.as_str()) && a.iter().all(|v| v.is_table()) =>
            {
                return Err(ScenarioError::new(
                    key.as_str(),
                    format!("is an array of tables ([[{key}]]); a scenario has one [{key}] table"),
                ))
            }
            toml::Value::Table(_) if TABLE_LISTS.contains(&key.as_str()) => {
                return Err(ScenarioError::new(
                    key.as_str(),
                    format!("is a single table ([{key}]); write [[{key}]], one per channel"),
                ))
            }
            _ => {}
        }
    }
    fn kinds(value: &toml::Value, path: &str) -> Result<(), ScenarioError> {
        match value {
            toml::Value::Table(t) => {
                if let Some(k) = t.get("kind").filter(|k| !k.is_str()) {
                    let at = if path.is_empty() {
                        "kind".to_string()
                    } else {
                        format!("{path}.kind")
                    };
                    return Err(ScenarioError::new(
                        at,
                        format!("must be a string naming the kind (e.g. kind = \"pid\"), got {k}; `slidemode list` shows the kinds"),
                    ));
                }
                for (k, v) in t {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    kinds(v, &p)?;
                }
                Ok(())
            }
            toml::Value::Array(items) => {
                for (i, v) in items.iter().enumerate() {
                    kinds(v, &format!("{path}[{i}]"))?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
    kinds(&toml::Value::Table(table.clone()), "")
}

fn check_schema(version: u32) -> Result<(), ScenarioError> {
    if version == SCHEMA_VERSION {
        Ok(())
    } else {
        Err(ScenarioError::new(
            "schema_version",
            format!("this build reads schema_version = {SCHEMA_VERSION}, got {version}"),
        ))
    }
}

/// Lifts `label` out of every `[[differentiator]]` table.
fn take_labels(table: &mut toml::Table) -> Result<Vec<String>, ScenarioError> {
    let Some(toml::Value::Array(items)) = table.get_mut("differentiator") else {
        return Err(ScenarioError::new(
            "differentiator",
            "a differentiation study needs at least one [[differentiator]] table",
        ));
    };
    let mut labels: Vec<String> = Vec::with_capacity(items.len());
    for (i, item) in items.iter_mut().enumerate() {
        let path = format!("differentiator[{i}].label");
        let label = match item.as_table_mut().and_then(|t| t.remove("label")) {
            Some(toml::Value::String(l)) => l,
            Some(other) => {
                return Err(ScenarioError::new(
                    path,
                    format!("must be a string, got {other}"),
                ))
            }
            None => {
                return Err(ScenarioError::new(
                    path,
                    "missing: every differentiator needs a label",
                ))
            }
        };
        let ok = !label.is_empty()
            && label
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_-+.=".contains(c));
        if !ok {
            return Err(ScenarioError::new(
                path,
                format!("`{label}` must be non-empty ASCII letters, digits or _-+.= (it names CSV columns)"),
            ));
        }
        if labels.contains(&label) {
            return Err(ScenarioError::new(
                path,
                format!("`{label}` is used twice; labels must differ"),
            ));
        }
        labels.push(label);
    }
    Ok(labels)
}

impl ScenarioFile {
    /// Parses any scenario file; errors carry the key path.
    pub fn from_toml(text: &str) -> Result<ScenarioFile, ScenarioError> {
        ScenarioFile::from_table(parse_table(text)?)
    }

    /// Reads a scenario from an already parsed TOML table (e.g. one with overrides applied).
    pub fn from_table(mut table: toml::Table) -> Result<ScenarioFile, ScenarioError> {
        match table.remove("type") {
            None => {}
            Some(toml::Value::String(t)) if t == "closed_loop" => {}
            Some(toml::Value::String(t)) if t == "differentiation" => {
                let labels = take_labels(&mut table)?;
                let mut study: DifferentiationScenario = deserialize_table(table)?;
                check_schema(study.schema_version)?;
                for (d, label) in study.differentiator.iter_mut().zip(labels) {
                    d.label = label;
                }
                return Ok(ScenarioFile::Differentiation(Box::new(study)));
            }
            Some(other) => {
                return Err(ScenarioError::new(
                    "type",
                    format!("unknown scenario type {other}; valid: \"closed_loop\" (default), \"differentiation\""),
                ))
            }
        }
        let scenario: Scenario = deserialize_table(table)?;
        check_schema(scenario.schema_version)?;
        Ok(ScenarioFile::ClosedLoop(Box::new(scenario)))
    }
}

impl Scenario {
    /// Parses a closed-loop scenario; errors carry the key path.
    pub fn from_toml(text: &str) -> Result<Scenario, ScenarioError> {
        match ScenarioFile::from_toml(text)? {
            ScenarioFile::ClosedLoop(s) => Ok(*s),
            ScenarioFile::Differentiation(_) => Err(ScenarioError::new(
                "type",
                "this file is a differentiation study, not a closed-loop scenario",
            )),
        }
    }
}

/// Rewrites every table `{ kind = "k", rest... }` as `{ k = { rest... } }`.
///
/// Scenario files write tagged choices internally tagged (`kind = "pid"`), which reads well;
/// serde's internally tagged enums buffer their content and lose the key path of any error
/// inside. Externally tagged enums keep it, so the text is retagged before deserializing and
/// the variant segment is dropped from error paths ([`key_path`]).
fn retag(value: toml::Value, path: String, tables: &mut BTreeMap<String, bool>) -> toml::Value {
    match value {
        toml::Value::Table(table) => {
            let join = |k: &str| {
                if path.is_empty() {
                    k.to_string()
                } else {
                    format!("{path}.{k}")
                }
            };
            let mut table: toml::Table = table
                .into_iter()
                .map(|(k, v)| (k.clone(), retag(v, join(&k), tables)))
                .collect();
            match table.remove("kind") {
                Some(toml::Value::String(kind)) => {
                    tables.insert(path, true);
                    let mut outer = toml::Table::new();
                    outer.insert(kind, toml::Value::Table(table));
                    toml::Value::Table(outer)
                }
                Some(other) => {
                    tables.insert(path, true);
                    table.insert("kind".to_string(), other);
                    toml::Value::Table(table)
                }
                None => {
                    tables.insert(path, false);
                    toml::Value::Table(table)
                }
            }
        }
        toml::Value::Array(items) => toml::Value::Array(
            items
                .into_iter()
                .enumerate()
                .map(|(i, v)| retag(v, format!("{path}[{i}]"), tables))
                .collect(),
        ),
        other => other,
    }
}

/// `controller.law.kp[1]`: map keys joined by dots, indices in brackets, variants left out.
pub(crate) fn key_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path.iter() {
        match segment {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Enum { .. } | Segment::Unknown => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
schema_version = 1
name = "t"
seed = 1
[simulation]
integrator = "rk4"
dt = 1e-3
duration = 1.0
[plant]
kind = "pendulum"
mass = 1.1
length = 1.0
gravity = 9.81
viscous_friction = 0.18
inertia = 1.1
initial_state = [-1.0, 3.0]
[[reference]]
kind = "constant"
value = 0.0
[derivative]
kind = "measured"
[controller.law]
kind = "pid"
kp = [110.0]
kd = [85.0]
"#;

    #[test]
    fn parses_minimal() {
        let s = Scenario::from_toml(MINIMAL).unwrap();
        assert_eq!(s.output.decimation, 1);
        assert!(s.controller.law.get::<crate::laws::pid::Pid>().is_some());
    }

    #[test]
    fn unknown_key_is_named_with_its_path() {
        let text = MINIMAL.replace("kd = [85.0]", "kd = [85.0]\nkpp = [1.0]");
        let err = Scenario::from_toml(&text).unwrap_err();
        assert!(err.path.starts_with("controller.law"), "{err}");
        assert!(err.message.contains("kpp"), "{err}");
        let text = MINIMAL.replace("mass = 1.1", "mas = 1.1");
        let err = Scenario::from_toml(&text).unwrap_err();
        assert!(err.path.starts_with("plant"), "{err}");
        assert!(err.message.contains("mas"), "{err}");
        let text = MINIMAL.replace("dt = 1e-3", "dt = 1e-3\nstep = 2");
        let err = Scenario::from_toml(&text).unwrap_err();
        assert!(err.path.starts_with("simulation"), "{err}");
        let text = MINIMAL.replace("kd = [85.0]", "kd = [85.0, \"x\"]");
        let err = Scenario::from_toml(&text).unwrap_err();
        assert_eq!(err.path, "controller.law.kd[1]", "{err}");
        let text = MINIMAL.replace("kind = \"pid\"", "kind = \"pidd\"");
        let err = Scenario::from_toml(&text).unwrap_err();
        assert_eq!(err.path, "controller.law.kind", "{err}");
        assert!(err.message.contains("twisting"), "{err}");
        let text = MINIMAL.replace("kind = \"pid\"\n", "");
        let err = Scenario::from_toml(&text).unwrap_err();
        assert_eq!(err.path, "controller.law", "{err}");
        assert!(err.message.contains("missing `kind`"), "{err}");
        let text = MINIMAL.replace("integrator = \"rk4\"", "integrator = \"rk5\"");
        let err = Scenario::from_toml(&text).unwrap_err();
        assert_eq!(err.path, "simulation.integrator", "{err}");
    }

    #[test]
    fn wrong_schema_version() {
        let text = MINIMAL.replace("schema_version = 1", "schema_version = 7");
        assert_eq!(
            Scenario::from_toml(&text).unwrap_err().path,
            "schema_version"
        );
    }
}
