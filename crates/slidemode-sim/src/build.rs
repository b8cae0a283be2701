//! Scenario → [`Simulation`]: every value, rate and dimension is checked here, before step 0.

use std::collections::VecDeque;

use slidemode_core::ParamError;
use slidemode_plants::{
    CartFriction, CartPole, CartPoleOutput, CartPoleParams, Crane, CraneOutput, CraneParams,
    DcMotorPendulum, DcMotorPendulumParams, DoubleIntegrator, DoubleIntegratorParams,
    DoublePendulumCrane, DoublePendulumCraneOutput, DoublePendulumCraneParams,
    ElectropneumaticActuator, HydraulicManipulator, IntegratorOutput, Pendulum, PendulumParams,
    Plant, Pmsm, PmsmOutput, PmsmParams, PneumaticControlModel, PneumaticParams, QuadInput,
    QuadOutput, Quadrotor, QuadrotorParams, StateSpace, StateSpaceParams, SurfaceVessel,
    TwoLinkArm, TwoLinkArmParams, VesselParams,
};

use crate::actuator::{Actuator, Dynamics};
use crate::closed_loop::{ClosedLoop, ReferenceChannel};
use crate::controller::{Controller, InputGain, Mode};
use crate::derivative::DerivativeSource;
use crate::error::ScenarioError;
use crate::integrator::Integrator;
use crate::laws::BuiltLaw;
use crate::metrics::MetricsSettings;
use crate::pre_feedback::{AccelerationSource, PreFeedback, SlidingVariable};
use crate::rng::Rng;
use crate::scenario::*;
use crate::sensor::{Noise, NoiseKind, Sampling, Sensor};
use crate::signal::{SignalSpec, MAX_DERIVATIVE};
use crate::simulation::Simulation;

/// Default `simulation.divergence_bound`.
pub const DEFAULT_DIVERGENCE_BOUND: f64 = 1e6;

fn err(path: impl Into<String>, message: impl Into<String>) -> ScenarioError {
    ScenarioError::new(path, message)
}

pub(crate) fn finite(path: &str, v: f64) -> Result<f64, ScenarioError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(path, format!("must be a finite number, got {v}")))
    }
}

pub(crate) fn positive(path: &str, v: f64) -> Result<f64, ScenarioError> {
    finite(path, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(err(path, format!("must be positive (> 0), got {v}")))
    }
}

/// `period` as a whole number of steps of `dt`.
pub(crate) fn steps_of(path: &str, period: f64, dt: f64) -> Result<u64, ScenarioError> {
    positive(path, period)?;
    let n = (period / dt).round();
    if n < 1.0 || (n * dt - period).abs() > 1e-9 * period {
        let lower = (period / dt).floor().max(1.0);
        return Err(err(
            path,
            format!(
                "{} s is not an integer multiple of simulation.dt = {} s; \
                 valid: k·dt, e.g. {} or {}",
                crate::error::number(period),
                crate::error::number(dt),
                crate::error::number(lower * dt),
                crate::error::number((lower + 1.0) * dt)
            ),
        ));
    }
    Ok(n as u64)
}

fn param(section: &str) -> impl Fn(ParamError) -> ScenarioError + '_ {
    move |e| ScenarioError::from_param(section, e)
}

fn per_channel<'a>(path: &str, values: &'a [f64], n: usize) -> Result<&'a [f64], ScenarioError> {
    if values.len() != n {
        return Err(err(
            path,
            format!(
                "must have {n} entries (one per plant output), got {}",
                values.len()
            ),
        ));
    }
    Ok(values)
}

struct BuiltPlant {
    plant: Box<dyn Plant<f64> + Send + Sync>,
    x0: Vec<f64>,
}

/// A plant a program supplies for a `kind = "external"` scenario (see [`build_with_plant`]).
pub type ExternalPlant = Box<dyn Plant<f64> + Send + Sync>;

fn build_plant(
    spec: &PlantSpec,
    external: Option<ExternalPlant>,
) -> Result<BuiltPlant, ScenarioError> {
    let s = "plant";
    if let PlantSpec::External(e) = spec {
        let Some(plant) = external else {
            return Err(err(
                "plant.kind",
                "`external` plants are supplied by a program (Python: slidemode.run(..., \
                 plant=slidemode.CallablePlant(...))); a scenario file cannot run one alone",
            ));
        };
        let names = |v: &[slidemode_plants::SignalInfo]| {
            v.iter().map(|s| s.name.to_string()).collect::<Vec<_>>()
        };
        if names(plant.states()) != e.states
            || names(plant.inputs()) != e.inputs
            || names(plant.disturbances()) != e.disturbances
            || plant.outputs().len() != e.outputs.len()
        {
            return Err(err(
                "plant",
                "the supplied plant's signals differ from the scenario's `external` declaration",
            ));
        }
        for (i, v) in e.initial_state.iter().enumerate() {
            finite(&format!("plant.initial_state[{i}]"), *v)?;
        }
        if e.initial_state.len() != e.states.len() {
            return Err(err(
                "plant.initial_state",
                format!(
                    "must have {} entries, got {}",
                    e.states.len(),
                    e.initial_state.len()
                ),
            ));
        }
        return Ok(BuiltPlant {
            plant,
            x0: e.initial_state.clone(),
        });
    }
    if external.is_some() {
        return Err(err(
            "plant.kind",
            "a plant was supplied, so the scenario's [plant] must be `kind = \"external\"`",
        ));
    }
    let (plant, x0): (Box<dyn Plant<f64> + Send + Sync>, &Vec<f64>) = match spec {
        PlantSpec::External(_) => unreachable!("handled above"),
        PlantSpec::DoubleIntegrator { initial_state, .. } => (
            Box::new(
                DoubleIntegrator::new(double_integrator_params(spec).ok_or_else(mismatch)?)
                    .map_err(param(s))?,
            ),
            initial_state,
        ),
        PlantSpec::CartPole { initial_state, .. } => (
            Box::new(
                CartPole::new(cart_pole_params(spec).ok_or_else(mismatch)?).map_err(param(s))?,
            ),
            initial_state,
        ),
        PlantSpec::Crane { initial_state, .. } => (
            Box::new(Crane::new(crane_params(spec).ok_or_else(mismatch)?).map_err(param(s))?),
            initial_state,
        ),
        PlantSpec::DoublePendulumCrane(c) => (
            Box::new(
                DoublePendulumCrane::new(DoublePendulumCraneParams {
                    trolley_mass: c.trolley_mass,
                    hook_mass: c.hook_mass,
                    payload_mass: c.payload_mass,
                    hook_rope: c.hook_rope,
                    payload_rope: c.payload_rope,
                    gravity: c.gravity,
                    friction_level: c.friction_level,
                    hook_damping: c.hook_damping,
                    payload_damping: c.payload_damping,
                    output: match c.output {
                        DoublePendulumCraneOutputSpec::All => DoublePendulumCraneOutput::All,
                        DoublePendulumCraneOutputSpec::Position => {
                            DoublePendulumCraneOutput::Position
                        }
                    },
                })
                .map_err(param(s))?,
            ),
            &c.initial_state,
        ),
        PlantSpec::Quadrotor(q) => (
            Box::new(
                Quadrotor::new(QuadrotorParams {
                    mass: q.mass,
                    arm: q.arm,
                    inertia_xx: q.inertia_xx,
                    inertia_yy: q.inertia_yy,
                    inertia_zz: q.inertia_zz,
                    torque_ratio: q.torque_ratio,
                    thrust_limit: q.thrust_limit,
                    gravity: q.gravity,
                    input: match q.input {
                        QuadInputSpec::Wrench => QuadInput::Wrench,
                        QuadInputSpec::Thrusts => QuadInput::Thrusts,
                    },
                    output: match q.output {
                        QuadOutputSpec::AltitudeAttitude => QuadOutput::AltitudeAttitude,
                        QuadOutputSpec::Pose => QuadOutput::Pose,
                    },
                })
                .map_err(param(s))?,
            ),
            &q.initial_state,
        ),
        PlantSpec::Pmsm(m) => (
            Box::new(
                Pmsm::new(PmsmParams {
                    pole_pairs: m.pole_pairs,
                    resistance: m.resistance,
                    inductance_d: m.inductance_d,
                    inductance_q: m.inductance_q,
                    flux: m.flux,
                    inertia: m.inertia,
                    friction: m.friction,
                    with_angle: m.with_angle,
                    output: match m.output {
                        PmsmOutputSpec::CurrentsAndSpeed => PmsmOutput::CurrentsAndSpeed,
                        PmsmOutputSpec::DCurrentAndSpeed => PmsmOutput::DCurrentAndSpeed,
                    },
                })
                .map_err(param(s))?,
            ),
            &m.initial_state,
        ),
        PlantSpec::SurfaceVessel(v) => (
            Box::new(
                SurfaceVessel::new(VesselParams {
                    mass: v.mass,
                    yaw_inertia: v.yaw_inertia,
                    cg_x: v.cg_x,
                    x_udot: v.x_udot,
                    y_vdot: v.y_vdot,
                    y_rdot: v.y_rdot,
                    n_vdot: v.n_vdot,
                    n_rdot: v.n_rdot,
                    x_u: v.x_u,
                    x_uu: v.x_uu,
                    x_uuu: v.x_uuu,
                    y_v: v.y_v,
                    y_vv: v.y_vv,
                    y_rv: v.y_rv,
                    y_r: v.y_r,
                    y_vr: v.y_vr,
                    y_rr: v.y_rr,
                    n_v: v.n_v,
                    n_vv: v.n_vv,
                    n_rv: v.n_rv,
                    n_r: v.n_r,
                    n_vr: v.n_vr,
                    n_rr: v.n_rr,
                })
                .map_err(param(s))?,
            ),
            &v.initial_state,
        ),
        PlantSpec::StateSpace {
            a,
            b,
            e,
            c,
            d,
            initial_state,
        } => (
            Box::new(build_state_space(a, b, e.as_deref(), c, d.as_deref())?),
            initial_state,
        ),
        PlantSpec::Pendulum { initial_state, .. } => (
            Box::new(Pendulum::new(pendulum_params(spec).ok_or_else(mismatch)?).map_err(param(s))?),
            initial_state,
        ),
        PlantSpec::TwoLinkArm {
            mass1,
            mass2,
            inertia1,
            inertia2,
            length1,
            com1,
            com2,
            gravity,
            initial_state,
        } => (
            Box::new(
                TwoLinkArm::new(TwoLinkArmParams {
                    mass1: *mass1,
                    mass2: *mass2,
                    inertia1: *inertia1,
                    inertia2: *inertia2,
                    length1: *length1,
                    com1: *com1,
                    com2: *com2,
                    gravity: *gravity,
                })
                .map_err(param(s))?,
            ),
            initial_state,
        ),
        PlantSpec::ElectropneumaticActuator(p) => (
            Box::new(
                ElectropneumaticActuator::new(
                    p.params(),
                    p.friction(),
                    p.valve_frequency,
                    p.valve_damping,
                )
                .map_err(param(s))?
                .with_stage_pressures(match p.stage_pressures {
                    None | Some(StagePressuresSpec::Clamped) => {
                        slidemode_plants::StagePressures::Clamped
                    }
                    Some(StagePressuresSpec::Raw) => slidemode_plants::StagePressures::Raw,
                }),
            ),
            &p.initial_state,
        ),
        PlantSpec::HydraulicManipulator(p) => (
            Box::new(HydraulicManipulator::new(p.params()?).map_err(param(s))?),
            &p.initial_state,
        ),
        PlantSpec::DcMotorPendulum { initial_state, .. } => (
            Box::new(
                DcMotorPendulum::new(dc_motor_pendulum_params(spec).ok_or_else(mismatch)?)
                    .map_err(param(s))?,
            ),
            initial_state,
        ),
    };
    let names: Vec<&str> = plant.states().iter().map(|s| s.name).collect();
    if x0.len() != names.len() {
        return Err(err(
            "plant.initial_state",
            format!(
                "must have {} entries ({}), got {}",
                names.len(),
                names.join(", "),
                x0.len()
            ),
        ));
    }
    for (i, v) in x0.iter().enumerate() {
        finite(&format!("plant.initial_state[{i}]"), *v)?;
    }
    Ok(BuiltPlant {
        plant,
        x0: x0.clone(),
    })
}

/// The error of a `*_params` function called on another kind's table (the match arms that call
/// them have checked the kind: never returned).
fn mismatch() -> ScenarioError {
    err(
        "plant.kind",
        "internal error: the plant's table does not match its kind",
    )
}

/// The double integrator's parameters from its table (`None` for another plant kind). The
/// plants the lockstep gathers ([`crate::lane_blocks`]) read their tables through these
/// functions too, so both builds make the same parameters.
pub(crate) fn double_integrator_params(spec: &PlantSpec) -> Option<DoubleIntegratorParams> {
    match spec {
        PlantSpec::DoubleIntegrator { order, output, .. } => Some(DoubleIntegratorParams {
            order: *order,
            output: match output {
                None | Some(ChainOutput::Position) => IntegratorOutput::Position,
                Some(ChainOutput::Full) => IntegratorOutput::Full,
            },
        }),
        _ => None,
    }
}

/// The cart-pole's parameters from its table; `J = m l² / 3` by default.
pub(crate) fn cart_pole_params(spec: &PlantSpec) -> Option<CartPoleParams<f64>> {
    match spec {
        PlantSpec::CartPole {
            cart_mass,
            pole_mass,
            half_length,
            pole_inertia,
            gravity,
            cart_friction,
            hinge_friction,
            output,
            ..
        } => Some(CartPoleParams {
            cart_mass: *cart_mass,
            pole_mass: *pole_mass,
            half_length: *half_length,
            pole_inertia: pole_inertia.unwrap_or(pole_mass * half_length * half_length / 3.0),
            gravity: *gravity,
            cart_friction: match cart_friction {
                None => CartFriction::None,
                Some(CartFrictionSpec::Viscous { coefficient }) => {
                    CartFriction::Viscous(*coefficient)
                }
                Some(CartFrictionSpec::CoulombBsa { coefficient }) => {
                    CartFriction::CoulombBsa(*coefficient)
                }
            },
            hinge_friction: *hinge_friction,
            output: match output {
                None | Some(CartPoleOutputSpec::Both) => CartPoleOutput::Both,
                Some(CartPoleOutputSpec::Angle) => CartPoleOutput::Angle,
                Some(CartPoleOutputSpec::Position) => CartPoleOutput::Position,
            },
        }),
        _ => None,
    }
}

/// The crane's parameters from its table.
pub(crate) fn crane_params(spec: &PlantSpec) -> Option<CraneParams<f64>> {
    match spec {
        PlantSpec::Crane {
            trolley_mass,
            payload_mass,
            rope_length,
            gravity,
            friction_level,
            friction_smoothing,
            friction_quadratic,
            output,
            ..
        } => Some(CraneParams {
            trolley_mass: *trolley_mass,
            payload_mass: *payload_mass,
            rope_length: *rope_length,
            gravity: *gravity,
            friction_level: *friction_level,
            friction_smoothing: *friction_smoothing,
            friction_quadratic: *friction_quadratic,
            output: match output {
                None | Some(CraneOutputSpec::Both) => CraneOutput::Both,
                Some(CraneOutputSpec::Position) => CraneOutput::Position,
                Some(CraneOutputSpec::Angle) => CraneOutput::Angle,
            },
        }),
        _ => None,
    }
}

/// The pendulum's parameters from its table; `J = M L²` by default.
pub(crate) fn pendulum_params(spec: &PlantSpec) -> Option<PendulumParams<f64>> {
    match spec {
        PlantSpec::Pendulum {
            mass,
            length,
            gravity,
            viscous_friction,
            inertia,
            ..
        } => Some(PendulumParams {
            mass: *mass,
            length: *length,
            gravity: *gravity,
            viscous_friction: *viscous_friction,
            inertia: inertia.unwrap_or(mass * length * length),
        }),
        _ => None,
    }
}

/// The DC motor–pendulum's parameters from its table.
pub(crate) fn dc_motor_pendulum_params(spec: &PlantSpec) -> Option<DcMotorPendulumParams<f64>> {
    match spec {
        PlantSpec::DcMotorPendulum {
            viscous_coefficient,
            coulomb_coefficient,
            gravity_coefficient,
            input_gain,
            ..
        } => Some(DcMotorPendulumParams {
            viscous_coefficient: *viscous_coefficient,
            coulomb_coefficient: *coulomb_coefficient,
            gravity_coefficient: *gravity_coefficient,
            input_gain: *input_gain,
        }),
        _ => None,
    }
}

pub(crate) fn build_sensor(
    spec: &SensorSpec,
    seed: u64,
    ny: usize,
    dt: f64,
) -> Result<Sensor, ScenarioError> {
    let noise = match &spec.noise {
        None => None,
        Some(n) => {
            let (kind, period) = match n {
                NoiseSpec::Uniform {
                    amplitude,
                    sample_time,
                } => (
                    NoiseKind::Uniform(nonneg("sensor.noise.amplitude", *amplitude)?),
                    *sample_time,
                ),
                NoiseSpec::Gaussian {
                    std_dev,
                    sample_time,
                } => (
                    NoiseKind::Gaussian(nonneg("sensor.noise.std_dev", *std_dev)?),
                    *sample_time,
                ),
            };
            // Noise is redrawn with its sensor's samples unless it has its own period.
            let period = period.or(spec.sample_time).ok_or_else(|| {
                err(
                    "sensor.noise.sample_time",
                    "needed for a continuous sensor (no sensor.sample_time): how often the \
                     noise is redrawn, e.g. 1e-3",
                )
            })?;
            Some(Noise {
                kind,
                period_steps: steps_of("sensor.noise.sample_time", period, dt)?,
                streams: (0..ny).map(|i| Rng::new(seed, i as u64)).collect(),
                held: vec![0.0; ny],
            })
        }
    };
    if let Some(q) = spec.quantization {
        positive("sensor.quantization", q)?;
    }
    let sampling = match spec.sample_time {
        None => {
            if spec.delay_samples > 0 {
                return Err(err(
                    "sensor.delay_samples",
                    "a delay in samples needs a sensor sample time: set sensor.sample_time",
                ));
            }
            None
        }
        Some(ts) => Some(Sampling {
            period_steps: steps_of("sensor.sample_time", ts, dt)?,
            delay: spec.delay_samples as usize,
            buffers: vec![VecDeque::new(); ny],
            held: vec![0.0; ny],
        }),
    };
    Ok(Sensor {
        noise,
        quantization: spec.quantization,
        sampling,
    })
}

pub(crate) fn nonneg(path: &str, v: f64) -> Result<f64, ScenarioError> {
    finite(path, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(err(path, format!("must be non-negative (>= 0), got {v}")))
    }
}

fn build_actuator(spec: &ActuatorSpec, nu: usize, dt: f64) -> Result<Actuator, ScenarioError> {
    if let Some(s) = spec.saturation {
        positive("actuator.saturation", s)?;
    }
    if let Some(r) = spec.rate_limit {
        positive("actuator.rate_limit", r)?;
    }
    let dynamics = match &spec.dynamics {
        None => None,
        Some(DynamicsSpec::FirstOrder { time_constant }) => Some(Dynamics::FirstOrder {
            time_constant: positive("actuator.dynamics.time_constant", *time_constant)?,
        }),
        Some(DynamicsSpec::SecondOrder {
            natural_frequency,
            damping,
        }) => Some(Dynamics::SecondOrder {
            natural_frequency: positive("actuator.dynamics.natural_frequency", *natural_frequency)?,
            damping: positive("actuator.dynamics.damping", *damping)?,
        }),
    };
    Ok(Actuator {
        saturation: spec.saturation,
        rate_limit: spec.rate_limit,
        dynamics,
        held: vec![0.0; nu],
        dt,
    })
}

fn build_metrics(
    spec: &MetricsSpec,
    duration: f64,
    dt: f64,
) -> Result<MetricsSettings, ScenarioError> {
    let window = match spec.window {
        None => [0.0, duration],
        Some([a, b]) => {
            finite("metrics.window[0]", a)?;
            finite("metrics.window[1]", b)?;
            if a < 0.0 || b > duration + 1e-9 * duration || b - a < 2.0 * dt {
                return Err(err(
                    "metrics.window",
                    format!(
                        "[{a}, {b}] must satisfy 0 <= start < end <= simulation.duration = {duration} \
                         and span at least two steps"
                    ),
                ));
            }
            [a, b]
        }
    };
    let length = window[1] - window[0];
    let band = spec.band.map(|b| positive("metrics.band", b)).transpose()?;
    let final_window = match spec.final_window {
        None => 0.1 * length,
        Some(f) => {
            positive("metrics.final_window", f)?;
            if f > length {
                return Err(err(
                    "metrics.final_window",
                    format!("{f} s is longer than the metric window ({length} s)"),
                ));
            }
            f
        }
    };
    let nyquist = 0.5 / dt;
    let chattering_cutoff = match spec.chattering_cutoff {
        None => None,
        Some(fc) => {
            positive("metrics.chattering_cutoff", fc)?;
            if fc >= nyquist {
                return Err(err(
                    "metrics.chattering_cutoff",
                    format!("{fc} Hz must be below the Nyquist frequency 1/(2 dt) = {nyquist} Hz"),
                ));
            }
            Some(fc)
        }
    };
    Ok(MetricsSettings {
        window,
        band,
        final_window,
        chattering_cutoff,
    })
}

fn build_pre_feedback(
    spec: &PreFeedbackSpec,
    plant: &PlantSpec,
    has_input_gain: bool,
    sample_time: Option<f64>,
) -> Result<PreFeedback, ScenarioError> {
    let path = "controller.pre_feedback";
    if has_input_gain {
        return Err(err(
            path,
            "a pre-feedback replaces controller.input_gain: give one or the other",
        ));
    }
    let PreFeedbackSpec::Pneumatic {
        sliding_variable,
        mass_factor,
        viscous_friction_factor,
        flow_gain_factor,
        polytropic_index,
        acceleration,
    } = spec;
    let PlantSpec::ElectropneumaticActuator(plant) = plant else {
        return Err(err(
            path,
            "the pneumatic pre-feedback needs plant.kind = \"electropneumatic_actuator\"",
        ));
    };
    let factor = |key: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
        match v {
            None => Ok(1.0),
            Some(f) => positive(&format!("{path}.{key}"), f),
        }
    };
    let base = plant.params();
    let params = PneumaticParams {
        polytropic_index: polytropic_index.unwrap_or(base.polytropic_index),
        mass: base.mass * factor("mass_factor", *mass_factor)?,
        viscous_friction: base.viscous_friction
            * factor("viscous_friction_factor", *viscous_friction_factor)?,
        conductance: base.conductance * factor("flow_gain_factor", *flow_gain_factor)?,
        ..base
    };
    let model = PneumaticControlModel::new(params).map_err(param(path))?;
    let variable = match sliding_variable {
        SlidingVariableSpec::Shtessel2012 {
            xi,
            natural_frequency,
        } => SlidingVariable::Shtessel2012 {
            xi: positive(&format!("{path}.sliding_variable.xi"), *xi)?,
            wn: positive(
                &format!("{path}.sliding_variable.natural_frequency"),
                *natural_frequency,
            )?,
        },
        SlidingVariableSpec::Taleb2013 { slope } => SlidingVariable::Taleb2013 {
            rho: positive(&format!("{path}.sliding_variable.slope"), *slope)?,
        },
    };
    let acceleration = match (acceleration, sample_time) {
        (None | Some(AccelerationSpec::ControlModel), _) => AccelerationSource::ControlModel,
        (Some(AccelerationSpec::VelocityDifference), Some(h)) => {
            AccelerationSource::VelocityDifference { sample_time: h }
        }
        (Some(AccelerationSpec::VelocityDifference), None) => {
            return Err(err(
                format!("{path}.acceleration"),
                "velocity_difference differences the velocity at the controller's samples: \
                 give controller.sample_time, or use control_model",
            ))
        }
    };
    Ok(PreFeedback {
        model,
        variable,
        acceleration,
        velocity_memory: None,
        measured_acceleration: 0.0,
        last: [0.0; 4],
    })
}

/// A matrix given as rows, flattened row-major after checking its shape: `rows` rows (when
/// known) of `cols` entries each (when known); returns `(entries, rows, cols)`.
fn matrix(
    key: &str,
    rows_of: &[Vec<f64>],
    rows: Option<usize>,
    cols: Option<usize>,
    shape: &str,
) -> Result<(Vec<f64>, usize, usize), ScenarioError> {
    let path = format!("plant.{key}");
    if rows_of.is_empty() {
        return Err(err(&path, format!("needs at least one row ({shape})")));
    }
    if let Some(r) = rows.filter(|r| *r != rows_of.len()) {
        return Err(err(
            &path,
            format!("has {} rows; {shape} needs {r}", rows_of.len()),
        ));
    }
    let width = cols.unwrap_or(rows_of[0].len());
    let mut flat = Vec::with_capacity(rows_of.len() * width);
    for (i, row) in rows_of.iter().enumerate() {
        if row.len() != width {
            return Err(err(
                format!("{path}[{i}]"),
                format!("has {} entries; {shape} needs {width} per row", row.len()),
            ));
        }
        for (j, v) in row.iter().enumerate() {
            finite(&format!("{path}[{i}][{j}]"), *v)?;
        }
        flat.extend_from_slice(row);
    }
    Ok((flat, rows_of.len(), width))
}

fn build_state_space(
    a: &[Vec<f64>],
    b: &[Vec<f64>],
    e: Option<&[Vec<f64>]>,
    c: &[Vec<f64>],
    d: Option<&[Vec<f64>]>,
) -> Result<StateSpace<f64>, ScenarioError> {
    let (a, n, _) = matrix("a", a, None, Some(a.len()), "A (n × n)")?;
    let (b, _, m) = matrix("b", b, Some(n), None, "B (n × m)")?;
    let e = e
        .map(|e| matrix("e", e, Some(n), None, "E (n × q)"))
        .transpose()?;
    let (c, p, _) = matrix("c", c, None, Some(n), "C (p × n)")?;
    let d = d
        .map(|d| matrix("d", d, Some(p), Some(m), "D (p × m)"))
        .transpose()?;
    StateSpace::new(StateSpaceParams {
        a: &a,
        b: &b,
        e: e.as_ref().map(|(v, _, _)| v.as_slice()),
        c: &c,
        d: d.as_ref().map(|(v, _, _)| v.as_slice()),
        states: n,
        inputs: m,
        outputs: p,
        disturbances: e.as_ref().map_or(m, |(_, _, q)| *q),
    })
    .map_err(param("plant"))
}

/// One signal per plant disturbance channel: the scenario's `[[disturbance]]` tables, checked,
/// or zero for every channel when there are none.
pub(crate) fn disturbance_signals(
    s: &Scenario,
    plant: &dyn Plant<f64>,
) -> Result<Vec<SignalSpec>, ScenarioError> {
    let nw = plant.disturbances().len();
    if !s.disturbance.is_empty() && s.disturbance.len() != nw {
        let names: Vec<String> = plant
            .disturbances()
            .iter()
            .map(|d| format!("{} [{}]", d.name, d.unit))
            .collect();
        return Err(err(
            "disturbance",
            format!(
                "the plant has {nw} disturbance channel(s) ({}); give one [[disturbance]] each, \
                 or none for zero, got {}",
                names.join(", "),
                s.disturbance.len()
            ),
        ));
    }
    for (i, d) in s.disturbance.iter().enumerate() {
        d.validate(&format!("disturbance[{i}]"), false)?;
    }
    Ok(if s.disturbance.is_empty() {
        vec![SignalSpec::Constant { value: 0.0 }; nw]
    } else {
        s.disturbance.clone()
    })
}

/// The plant of a scenario and its initial state, alone (for [`crate::session`]).
pub(crate) fn build_plant_for_session(
    spec: &PlantSpec,
) -> Result<(ExternalPlant, Vec<f64>), ScenarioError> {
    let BuiltPlant { plant, x0 } = build_plant(spec, None)?;
    Ok((plant, x0))
}

/// Validates a scenario and wires its simulation.
pub fn build(s: &Scenario) -> Result<Simulation, ScenarioError> {
    build_inner(s, None)
}

/// As [`build`], with the plant of a `kind = "external"` scenario supplied by the caller; its
/// signal names must match the declaration.
pub fn build_with_plant(s: &Scenario, plant: ExternalPlant) -> Result<Simulation, ScenarioError> {
    build_inner(s, Some(plant))
}

fn build_inner(s: &Scenario, external: Option<ExternalPlant>) -> Result<Simulation, ScenarioError> {
    let sim = &s.simulation;
    let dt = positive("simulation.dt", sim.dt)?;
    let steps = sim.steps(dt)?;
    let signals: Vec<(String, &crate::signal::SignalSpec)> = (s.reference.iter().enumerate())
        .map(|(i, r)| (format!("reference[{i}]"), r))
        .chain(
            s.disturbance
                .iter()
                .enumerate()
                .map(|(i, d)| (format!("disturbance[{i}]"), d)),
        )
        .collect();
    crate::signal::check_work(
        &signals,
        steps,
        sim.max_steps.unwrap_or(crate::scenario::DEFAULT_MAX_STEPS),
    )?;
    s.assumptions.validate()?;
    // A block that samples less often than once per run would act only at t = 0.
    for (path, ts) in [
        ("controller.sample_time", s.controller.sample_time),
        ("sensor.sample_time", s.sensor.sample_time),
    ] {
        if let Some(ts) = ts.filter(|ts| *ts > sim.duration) {
            return Err(err(
                path,
                format!(
                    "{} s is longer than the run (simulation.duration = {} s): it would sample \
                     only at t = 0; valid: at most the duration",
                    crate::error::number(ts),
                    crate::error::number(sim.duration)
                ),
            ));
        }
    }
    let divergence_bound = match sim.divergence_bound {
        Some(b) => positive("simulation.divergence_bound", b)?,
        None => DEFAULT_DIVERGENCE_BOUND,
    };

    let BuiltPlant { plant, x0 } = build_plant(&s.plant, external)?;
    if let PlantSpec::StateSpace { d: Some(d), .. } = &s.plant {
        let feedthrough = d.iter().flatten().any(|v| *v != 0.0);
        if feedthrough && s.derivative.exact_rate() {
            return Err(err(
                "derivative.kind",
                "`measured` reads the plant's output rate, which a feedthrough D ≠ 0 leaves \
                 undefined (it needs u'); use a differentiator (backward_difference, levant, ...)",
            ));
        }
    }
    let (ny, nu) = (plant.outputs().len(), plant.inputs().len());
    let output_names: Vec<&str> = plant.outputs().iter().map(|o| o.name).collect();

    if s.reference.len() != ny {
        return Err(err(
            "reference",
            format!(
                "needs one [[reference]] per plant output ({}: {}), got {}",
                ny,
                output_names.join(", "),
                s.reference.len()
            ),
        ));
    }
    let mut references = Vec::with_capacity(ny);
    let mut reference_x0 = Vec::new();
    for (i, r) in s.reference.iter().enumerate() {
        r.validate(&format!("reference[{i}]"), true)?;
        references.push(match r {
            SignalSpec::ThirdOrderFilter {
                pole,
                input,
                initial_state,
            } => {
                let offset = reference_x0.len();
                reference_x0.extend(initial_state.unwrap_or([0.0; 3]));
                ReferenceChannel::Filter {
                    pole: *pole,
                    input: (**input).clone(),
                    offset,
                }
            }
            other => ReferenceChannel::Signal(other.clone()),
        });
    }
    let disturbances = disturbance_signals(s, plant.as_ref())?;

    let sensor = build_sensor(&s.sensor, s.seed, ny, dt)?;

    let derivative = match &s.derivative {
        spec if spec.exact_rate() => DerivativeSource::Measured,
        spec => {
            let mut blocks = Vec::with_capacity(ny);
            for i in 0..ny {
                blocks.push(
                    spec.build("derivative", dt, (i, ny))?
                        .expect("the exact rate is handled above"),
                );
            }
            DerivativeSource::blocks(blocks)
        }
    };

    let c = &s.controller;
    let ctx = crate::laws::LawContext {
        channels: ny,
        sample_time: c.sample_time.unwrap_or(dt),
        sampled: c.sample_time.is_some(),
        plant: Some(&s.plant),
        second_derivative: derivative.provides_second_derivative(),
    };
    let controller = match c.law.build(&ctx)? {
        BuiltLaw::Manipulator(stage) => {
            for (key, given) in [
                ("controller.input_gain", c.input_gain.is_some()),
                ("controller.pre_feedback", c.pre_feedback.is_some()),
                ("derivative", !s.derivative.exact_rate()),
            ] {
                if given {
                    return Err(err(
                        key,
                        "does not apply to backstepping_super_twisting (it estimates the velocity \
                     with its own A1 differentiator and computes the valve commands itself)",
                    ));
                }
            }
            let ts = c
                .sample_time
                .expect("checked by the backstepping_super_twisting builder");
            Controller::hydraulic(*stage, steps_of("controller.sample_time", ts, dt)?, nu)
        }
        BuiltLaw::Whole(law) => {
            law.check_plant(plant.as_ref())?;
            for (key, given) in [
                ("controller.input_gain", c.input_gain.is_some()),
                ("controller.pre_feedback", c.pre_feedback.is_some()),
                (
                    "controller.disturbance_compensation",
                    c.disturbance_compensation.is_some(),
                ),
            ] {
                if given {
                    return Err(err(
                        key,
                        format!("does not apply to {} (it computes the plant input from the plant's own model)", c.law.kind()),
                    ));
                }
            }
            let mode = match c.sample_time {
                None => Mode::Continuous,
                Some(ts) => Mode::Sampled {
                    period_steps: steps_of("controller.sample_time", ts, dt)?,
                },
            };
            Controller::whole(law, mode, nu, ny)
        }
        BuiltLaw::Channels(laws) => {
            let mode = match c.sample_time {
                None => Mode::Continuous,
                Some(ts) => Mode::Sampled {
                    period_steps: steps_of("controller.sample_time", ts, dt)?,
                },
            };
            if c.sample_time.is_none() && !laws.has_continuous_form() {
                return Err(err(
                    "controller.law.kind",
                    format!(
                        "{} is discrete by design: set controller.sample_time to its period",
                        c.law.kind()
                    ),
                ));
            }
            if nu != ny {
                return Err(err(
                "controller.law",
                format!("per-channel laws need as many plant inputs as outputs; the plant has {nu} inputs and {ny} outputs"),
            ));
            }
            let gain = match &c.input_gain {
                None => InputGain::Identity,
                Some(InputGainSpec::Constant { values }) => {
                    let v = per_channel("controller.input_gain.values", values, ny)?;
                    for (i, g) in v.iter().enumerate() {
                        finite(&format!("controller.input_gain.values[{i}]"), *g)?;
                    }
                    InputGain::Diagonal(v.to_vec())
                }
                Some(InputGainSpec::Plant {}) => {
                    let mut probe = vec![0.0; nu * ny];
                    let y0 = vec![0.0; ny];
                    if !plant.input_matrix(&y0, &mut probe) {
                        return Err(err(
                            "controller.input_gain",
                            "this plant has no nominal input matrix; use kind = \"constant\"",
                        ));
                    }
                    InputGain::Plant
                }
            };
            let mut controller = Controller::new(laws, ny, mode, gain, nu);
            if c.disturbance_compensation.unwrap_or(false) {
                if !s.derivative.estimates_disturbance() {
                    return Err(err(
                    "controller.disturbance_compensation",
                    "needs derivative.kind = \"disturbance_observer\" (the estimate d-hat it subtracts)",
                ));
                }
                if controller.gain != InputGain::Plant {
                    return Err(err(
                    "controller.disturbance_compensation",
                    "needs controller.input_gain = { kind = \"plant\" }: d-hat is an acceleration, subtracted from the law's acceleration command",
                ));
                }
                controller.compensation = Some(vec![0.0; ny]);
            }
            controller
        }
    };
    let actuator = build_actuator(&s.actuator, nu, dt)?;
    let metrics = build_metrics(&s.metrics, sim.duration, dt)?;
    if s.output.decimation == 0 {
        return Err(err(
            "output.decimation",
            "must be at least 1 (record every step)",
        ));
    }

    let pre_feedback = match &c.pre_feedback {
        None => None,
        Some(spec) => Some(build_pre_feedback(
            spec,
            &s.plant,
            c.input_gain.is_some(),
            c.sample_time,
        )?),
    };
    let mut lp = ClosedLoop::new(
        plant,
        references,
        disturbances,
        sensor,
        derivative,
        controller,
        actuator,
        reference_x0.len(),
    );
    lp.pre_feedback = pre_feedback;
    // The channel laws and derivative sources read r, r', r'' (LawInput); the pneumatic
    // pre-feedback and C9 read higher derivatives.
    let reads_jerk = lp.pre_feedback.is_some() || lp.controller.hydraulic.is_some();
    lp.set_reference_order(if reads_jerk { MAX_DERIVATIVE } else { 2 });
    let x0 = lp.initial_state(&x0, &reference_x0);
    let state_names = state_names(&lp);
    Ok(Simulation {
        name: s.name.clone(),
        integrator: Integrator::new(sim.integrator, x0.len()),
        x0,
        lp,
        dt,
        steps,
        decimation: s.output.decimation as u64,
        divergence_bound,
        state_names,
        metrics,
        plant_spec: s.plant.clone(),
    })
}

fn state_names(lp: &ClosedLoop) -> Vec<String> {
    let mut names: Vec<String> = lp
        .plant
        .states()
        .iter()
        .map(|s| format!("plant.{}", s.name))
        .collect();
    for (i, ch) in lp.references.iter().enumerate() {
        if let ReferenceChannel::Filter { .. } = ch {
            for d in ["xr", "xr_rate", "xr_accel"] {
                names.push(format!("reference[{i}].{d}"));
            }
        }
    }
    for i in 0..lp.layout.derivative.len() {
        names.push(format!("derivative.state[{i}]"));
    }
    for i in 0..lp.layout.controller.len() {
        names.push(format!("controller.state[{i}]"));
    }
    for i in 0..lp.layout.actuator.len() {
        names.push(format!("actuator.state[{i}]"));
    }
    names
}
