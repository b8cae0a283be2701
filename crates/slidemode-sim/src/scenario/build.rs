//! Scenario → [`Simulation`]: every value, rate and dimension is checked here, before step 0.
//! Each kind builds its own block (`crate::kinds`); this file wires them into the loop and checks
//! what spans several tables (lengths per channel, sample times against `dt`, which stages apply
//! together).

use std::collections::VecDeque;

use slidemode_plants::Plant;

use crate::engine::actuator::Actuator;
use crate::engine::closed_loop::{ClosedLoop, ReferenceChannel};
use crate::engine::controller::{Controller, InputGain, Mode};
use crate::engine::derivative::DerivativeSource;
use crate::engine::integrator::Integrator;
use crate::engine::metrics::MetricsSettings;
use crate::engine::rng::Rng;
use crate::engine::sensor::{Noise, Sampling, Sensor};
use crate::engine::signal::{Signal, MAX_DERIVATIVE};
use crate::engine::simulation::Simulation;
use crate::kinds::input_gains::InputGainContext;
use crate::kinds::laws::BuiltLaw;
use crate::kinds::noise::BuiltNoise;
use crate::kinds::signals::{work::check_work, BuiltSignal};
use crate::language::error::ScenarioError;
use crate::language::values::{finite, positive, steps_of};
use crate::scenario::*;

/// Default `simulation.divergence_bound`.
pub const DEFAULT_DIVERGENCE_BOUND: f64 = 1e6;

fn err(path: impl Into<String>, message: impl Into<String>) -> ScenarioError {
    ScenarioError::new(path, message)
}

pub use crate::kinds::plants::ExternalPlant;

pub(crate) fn build_sensor(
    spec: &SensorSpec,
    seed: u64,
    ny: usize,
    dt: f64,
) -> Result<Sensor, ScenarioError> {
    let noise = match &spec.noise {
        None => None,
        Some(n) => {
            let BuiltNoise {
                distribution: kind,
                sample_time: period,
            } = n.build()?;
            // Noise is redrawn with its sensor's samples unless it has its own period; an
            // error names the key the period came from.
            let from = if period.is_some() {
                "sensor.noise.sample_time"
            } else {
                "sensor.sample_time"
            };
            let period = period.or(spec.sample_time).ok_or_else(|| {
                err(
                    "sensor.noise.sample_time",
                    "needed for a continuous sensor (no sensor.sample_time): how often the \
                     noise is redrawn, e.g. 1e-3",
                )
            })?;
            Some(Noise {
                kind,
                period_steps: steps_of(from, period, dt)?,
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

fn build_actuator(spec: &ActuatorSpec, nu: usize, dt: f64) -> Result<Actuator, ScenarioError> {
    if let Some(s) = spec.saturation {
        positive("actuator.saturation", s)?;
    }
    if let Some(r) = spec.rate_limit {
        positive("actuator.rate_limit", r)?;
    }
    let dynamics = match &spec.dynamics {
        None => None,
        Some(d) => Some(d.build()?.0),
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

/// One signal per plant disturbance channel: the scenario's `[[disturbance]]` tables, checked,
/// or zero for every channel when there are none.
pub(crate) fn disturbance_signals(
    s: &Scenario,
    plant: &dyn Plant<f64>,
) -> Result<Vec<Signal>, ScenarioError> {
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
    if s.disturbance.is_empty() {
        return Ok(vec![Signal::Constant { value: 0.0 }; nw]);
    }
    (s.disturbance.iter().enumerate())
        .map(|(i, d)| d.stateless(&format!("disturbance[{i}]")))
        .collect()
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
    let signals: Vec<(String, &crate::kinds::signals::SignalSpec)> =
        (s.reference.iter().enumerate())
            .map(|(i, r)| (format!("reference[{i}]"), r))
            .chain(
                s.disturbance
                    .iter()
                    .enumerate()
                    .map(|(i, d)| (format!("disturbance[{i}]"), d)),
            )
            .collect();
    check_work(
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
                    crate::language::error::number(ts),
                    crate::language::error::number(sim.duration)
                ),
            ));
        }
    }
    let divergence_bound = match sim.divergence_bound {
        Some(b) => positive("simulation.divergence_bound", b)?,
        None => DEFAULT_DIVERGENCE_BOUND,
    };

    let (plant, x0) = s.plant.build(external)?;
    if let Some(why) = s.plant.output_rate_undefined() {
        if s.derivative.exact_rate() {
            return Err(err("derivative.kind", why));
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
        references.push(match r.reference(&format!("reference[{i}]"))? {
            BuiltSignal::Filter {
                pole,
                input,
                initial_state,
            } => {
                let offset = reference_x0.len();
                reference_x0.extend(initial_state);
                ReferenceChannel::Filter {
                    pole,
                    input,
                    offset,
                }
            }
            BuiltSignal::Stateless(signal) => ReferenceChannel::Signal(signal),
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
    let ctx = crate::kinds::laws::LawContext {
        channels: ny,
        sample_time: c.sample_time.unwrap_or(dt),
        sampled: c.sample_time.is_some(),
        plant: Some(&s.plant),
        second_derivative: derivative.provides_second_derivative(),
    };
    let controller = match c.law.build(&ctx)? {
        BuiltLaw::MeasuredState(stage) => {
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
            Controller::measured_state(stage, steps_of("controller.sample_time", ts, dt)?, nu)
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
                Some(g) => {
                    let ctx = InputGainContext {
                        plant: plant.as_ref(),
                        channels: ny,
                        inputs: nu,
                    };
                    g.build(&ctx)?.0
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
        Some(spec) => Some(
            crate::kinds::plants::electropneumatic_pre_feedback::pre_feedback(
                spec,
                &s.plant,
                c.input_gain.is_some(),
                c.sample_time,
            )?,
        ),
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
    let reads_jerk = lp.pre_feedback.is_some() || lp.controller.state_law.is_some();
    lp.set_reference_order(if reads_jerk { MAX_DERIVATIVE } else { 2 });
    let x0 = lp.initial_state(&x0, &reference_x0);
    let state_names = state_names(&lp);
    Ok(Simulation {
        name: s.name.clone(),
        integrator: Integrator::new(sim.integrator.into(), x0.len()),
        x0,
        lp,
        dt,
        steps,
        decimation: s.output.decimation as u64,
        divergence_bound,
        state_names,
        metrics,
        plant_lanes: std::sync::Arc::new(s.plant.clone()),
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
