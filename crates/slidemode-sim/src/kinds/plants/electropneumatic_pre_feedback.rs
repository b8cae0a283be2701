//! The pneumatic papers' pre-feedback (`[controller.pre_feedback] kind = "pneumatic"`), which
//! belongs to the electropneumatic plant: the law sees a sliding variable built from the
//! plant's measured states and the reference, and its output ν becomes the input through the
//! control model, `u = b0⁻¹ (−a0 + ν)` (seed 002 (61)) or `u = F_nom⁻¹ (−C_nom + w)` (seed 003
//! (26)).
//!
//! The states are read as measured (pressures, velocity and position, as the benches have
//! sensors for them) — an idealization stated in every report that uses it; the acceleration
//! comes from the control model's force balance or from differencing the measured velocity
//! (`acceleration` key).

use serde::Deserialize;
use slidemode_plants::{PneumaticControlModel, PneumaticParams};

use super::electropneumatic_actuator::ElectropneumaticSpec;
use crate::engine::pre_feedback::PreFeedbackStage;
use crate::engine::signal::Derivatives;
use crate::kinds::plants::PlantSpec;
use crate::language::error::ScenarioError;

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

pub(crate) fn pre_feedback(
    spec: &PreFeedbackSpec,
    plant: &PlantSpec,
    has_input_gain: bool,
    sample_time: Option<f64>,
) -> Result<Box<dyn PreFeedbackStage>, ScenarioError> {
    let path = "controller.pre_feedback";
    if has_input_gain {
        return Err(ScenarioError::new(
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
    let Some(plant) = plant.get::<ElectropneumaticSpec>() else {
        return Err(ScenarioError::new(
            path,
            "the pneumatic pre-feedback needs plant.kind = \"electropneumatic_actuator\"",
        ));
    };
    let factor = |key: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
        match v {
            None => Ok(1.0),
            Some(f) => crate::language::values::positive(&format!("{path}.{key}"), f),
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
    let model =
        PneumaticControlModel::new(params).map_err(|e| ScenarioError::from_param(path, e))?;
    let variable = match sliding_variable {
        SlidingVariableSpec::Shtessel2012 {
            xi,
            natural_frequency,
        } => SlidingVariable::Shtessel2012 {
            xi: crate::language::values::positive(&format!("{path}.sliding_variable.xi"), *xi)?,
            wn: crate::language::values::positive(
                &format!("{path}.sliding_variable.natural_frequency"),
                *natural_frequency,
            )?,
        },
        SlidingVariableSpec::Taleb2013 { slope } => SlidingVariable::Taleb2013 {
            rho: crate::language::values::positive(
                &format!("{path}.sliding_variable.slope"),
                *slope,
            )?,
        },
    };
    let acceleration = match (acceleration, sample_time) {
        (None | Some(AccelerationSpec::ControlModel), _) => AccelerationSource::ControlModel,
        (Some(AccelerationSpec::VelocityDifference), Some(h)) => {
            AccelerationSource::VelocityDifference { sample_time: h }
        }
        (Some(AccelerationSpec::VelocityDifference), None) => {
            return Err(ScenarioError::new(
                format!("{path}.acceleration"),
                "velocity_difference differences the velocity at the controller's samples: \
                 give controller.sample_time, or use control_model",
            ))
        }
    };
    Ok(Box::new(PneumaticPreFeedback {
        model,
        variable,
        acceleration,
        velocity_memory: None,
        measured_acceleration: 0.0,
        last: [0.0; 4],
    }))
}

/// Which sliding variable the law sees.
#[derive(Debug, Clone, Copy, PartialEq)]
enum SlidingVariable {
    /// Seed 002 (59): `σ = ë + 2ξωn ė + ωn² e` (relative degree one); the law reads `(σ, 0)`.
    Shtessel2012 { xi: f64, wn: f64 },
    /// Seed 003 (22): `s = ė + ρ e` (relative degree two); the law reads `(s, ṡ)`.
    Taleb2013 { rho: f64 },
}

/// Where the acceleration in the sliding variable (and in the nominal terms) comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum AccelerationSource {
    /// The control model's force balance on the measured pressures and velocity,
    /// `(A(p_P − p_N) − b_v v)/M`: blind to the external force and to friction.
    ControlModel,
    /// The backward difference of the measured velocity over the controller's sample time
    /// (zero at the first sample): sees every force, half a sample late.
    VelocityDifference { sample_time: f64 },
}

/// The stage.
#[derive(Debug, Clone)]
pub struct PneumaticPreFeedback {
    model: PneumaticControlModel<f64>,
    variable: SlidingVariable,
    acceleration: AccelerationSource,
    /// The previous sample's velocity and the differenced acceleration (velocity_difference).
    velocity_memory: Option<f64>,
    measured_acceleration: f64,
    /// Last `(s, ṡ, a0, b0)` for the record.
    last: [f64; 4],
}

impl PneumaticPreFeedback {
    /// The acceleration the stage uses.
    fn acceleration(&self, x: &[f64]) -> f64 {
        match self.acceleration {
            AccelerationSource::ControlModel => self.model.acceleration(x),
            AccelerationSource::VelocityDifference { .. } => self.measured_acceleration,
        }
    }

    fn take_sample(&mut self, x: &[f64]) {
        if let AccelerationSource::VelocityDifference { sample_time } = self.acceleration {
            if let Some(v0) = self.velocity_memory {
                self.measured_acceleration = (x[2] - v0) / sample_time;
            }
            self.velocity_memory = Some(x[2]);
        }
    }

    fn errors(&self, x: &[f64], r: &Derivatives) -> (f64, f64, f64) {
        (x[3] - r[0], x[2] - r[1], self.acceleration(x) - r[2])
    }

    fn law_input(&self, x: &[f64], r: &Derivatives) -> (f64, f64) {
        let (e, de, dde) = self.errors(x, r);
        match self.variable {
            SlidingVariable::Shtessel2012 { xi, wn } => {
                (dde + 2.0 * xi * wn * de + wn * wn * e, 0.0)
            }
            SlidingVariable::Taleb2013 { rho } => (de + rho * e, dde + rho * de),
        }
    }

    fn input(&mut self, x: &[f64], r: &Derivatives, sliding: (f64, f64), nu: f64) -> f64 {
        let rr = [r[0], r[1], r[2], r[3]];
        // The nominal terms with the acceleration in use. a0 does not depend on the sign of u;
        // the gain does (through ψ), and as b0 > 0, sign(u) = sign(ν − a0).
        let accel = self.acceleration(x);
        let (a0, b0_filling) = match self.variable {
            SlidingVariable::Shtessel2012 { xi, wn } => {
                self.model.astw_nominal(x, accel, &rr, xi, wn, 1.0)
            }
            SlidingVariable::Taleb2013 { rho } => {
                self.model.twisting_nominal(x, accel, &rr, rho, 1.0)
            }
        };
        let b0 = if nu - a0 >= 0.0 {
            b0_filling
        } else {
            self.model.jerk_gain(x, -1.0)
        };
        self.last = [sliding.0, sliding.1, a0, b0];
        if b0 > 0.0 {
            (nu - a0) / b0
        } else {
            0.0
        }
    }
}

impl PreFeedbackStage for PneumaticPreFeedback {
    fn observe(&mut self, x: &[f64]) {
        self.take_sample(x)
    }
    fn sliding(&self, x: &[f64], r: &Derivatives) -> (f64, f64) {
        self.law_input(x, r)
    }
    fn apply(&mut self, x: &[f64], r: &Derivatives, sliding: (f64, f64), nu: f64) -> f64 {
        self.input(x, r, sliding, nu)
    }
    fn record(&self) -> &[f64] {
        &self.last
    }
    fn columns(&self) -> &'static [(&'static str, &'static str)] {
        &[
            ("sliding_variable", "-"),
            ("sliding_rate", "-"),
            ("a0", "-"),
            ("b0", "-"),
        ]
    }
    fn clone_box(&self) -> Box<dyn PreFeedbackStage> {
        Box::new(self.clone())
    }
}
