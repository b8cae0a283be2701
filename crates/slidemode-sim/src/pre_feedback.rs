//! The pre-feedback of the pneumatic papers: the law sees a sliding variable built from the
//! plant's measured states and the reference, and its output ν becomes the input through the
//! control model, `u = b0⁻¹ (−a0 + ν)` (seed 002 (61)) or `u = F_nom⁻¹ (−C_nom + w)` (seed 003
//! (26)).
//!
//! The states are read as measured (pressures, velocity and position, as the benches have
//! sensors for them) — an idealization stated in every report that uses it; the acceleration
//! comes from the control model's force balance or from differencing the measured velocity
//! (`acceleration` key).

use slidemode_plants::PneumaticControlModel;

use crate::signal::Derivatives;

/// Which sliding variable the law sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SlidingVariable {
    /// Seed 002 (59): `σ = ë + 2ξωn ė + ωn² e` (relative degree one); the law reads `(σ, 0)`.
    Shtessel2012 { xi: f64, wn: f64 },
    /// Seed 003 (22): `s = ė + ρ e` (relative degree two); the law reads `(s, ṡ)`.
    Taleb2013 { rho: f64 },
}

/// Where the acceleration in the sliding variable (and in the nominal terms) comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum AccelerationSource {
    /// The control model's force balance on the measured pressures and velocity,
    /// `(A(p_P − p_N) − b_v v)/M`: blind to the external force and to friction.
    ControlModel,
    /// The backward difference of the measured velocity over the controller's sample time
    /// (zero at the first sample): sees every force, half a sample late.
    VelocityDifference { sample_time: f64 },
}

/// The stage.
#[derive(Debug, Clone)]
pub(crate) struct PreFeedback {
    pub model: PneumaticControlModel<f64>,
    pub variable: SlidingVariable,
    pub acceleration: AccelerationSource,
    /// The previous sample's velocity and the differenced acceleration (velocity_difference).
    pub velocity_memory: Option<f64>,
    pub measured_acceleration: f64,
    /// Last `(s, ṡ, a0, b0)` for the record.
    pub last: [f64; 4],
}

impl PreFeedback {
    /// The acceleration the stage uses.
    fn acceleration(&self, x: &[f64]) -> f64 {
        match self.acceleration {
            AccelerationSource::ControlModel => self.model.acceleration(x),
            AccelerationSource::VelocityDifference { .. } => self.measured_acceleration,
        }
    }

    /// Takes the controller sample's measurement (call once per sample, before `sliding`).
    pub fn observe(&mut self, x: &[f64]) {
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

    /// The law's input `(s, ṡ)` at plant state `x` and reference `r`.
    pub fn sliding(&self, x: &[f64], r: &Derivatives) -> (f64, f64) {
        let (e, de, dde) = self.errors(x, r);
        match self.variable {
            SlidingVariable::Shtessel2012 { xi, wn } => {
                (dde + 2.0 * xi * wn * de + wn * wn * e, 0.0)
            }
            SlidingVariable::Taleb2013 { rho } => (de + rho * e, dde + rho * de),
        }
    }

    /// `u` for the law's output `nu` given the law's input `sliding = (s, ṡ)` (from
    /// [`Self::sliding`] at the same `x`), and the record of `(s, ṡ, a0, b0)`.
    pub fn apply(&mut self, x: &[f64], r: &Derivatives, sliding: (f64, f64), nu: f64) -> f64 {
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
