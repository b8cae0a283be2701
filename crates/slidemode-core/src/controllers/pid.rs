//! PID with clamping anti-windup (spec C1).
//!
//! Law: `u = −kp e − kd d − ki I`, `I' = e`, where `e = y − r` and `d` is the error rate from any
//! derivative source (seed 000's PD uses the A4 backward difference).
//!
//! Discrete update (`step`, period `h = sample_time`): `u_k = −kp e_k − kd d_k − ki I_k`, then
//! `I_{k+1} = I_k + h e_k` (explicit Euler). The continuous form integrates `I' = e`.
//!
//! Anti-windup by clamping: with an `output_limit`, `u` is clipped to `[−limit, limit]` and the
//! integrator stops while the output is saturated and integrating would push it further in.
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `kp` | `kp` | [u/e] | ≥ 0 |
//! | `ki` | `ki` | [u/(e·s)] | ≥ 0 |
//! | `kd` | `kd` | [u·s/e] | ≥ 0 |
//! | `ū` | `output_limit` | \[u\] | > 0 or none |
//! | `h` | `sample_time` | \[s\] | > 0 |
//!
//! Guarantee: for a linear second-order plant `ë = v/J`, `kp, kd > 0` place the closed-loop
//! poles at the roots of `J s² + kd s + kp`; nothing is guaranteed against unmatched bounded
//! disturbances except a bounded error (seed 000 §4 shows PD cannot reject η).
//!
//! Reference: K. J. Åström, T. Hägglund, *Advanced PID Control*, ISA, 2006, ISBN 978-1-55617-942-6.
//!
//! ```
//! use slidemode_core::controllers::{Pid, PidParams, TrackingInput};
//! use slidemode_core::DiscreteBlock;
//! let mut pid = Pid::new(PidParams { kp: 2.0_f64, ki: 1.0, kd: 0.5, output_limit: None, sample_time: 0.1 }).unwrap();
//! let out = pid.step(TrackingInput { error: 1.0, error_rate: -2.0 });
//! assert!((out.u - (-2.0 + 1.0)).abs() < 1e-12); // I_0 = 0
//! let out = pid.step(TrackingInput { error: 1.0, error_rate: 0.0 });
//! assert!((out.integral - (-0.1)).abs() < 1e-12); // −ki · I_1, I_1 = 0.1
//! ```

use crate::controllers::TrackingInput;
use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::error::{ensure_non_negative, ensure_positive, ParamError};
use crate::{ContinuousBlock, DiscreteBlock, Real};

/// PID gains and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidParams<T: Real> {
    /// Proportional gain `kp` [u/e], ≥ 0.
    pub kp: T,
    /// Integral gain `ki` [u/(e·s)], ≥ 0.
    pub ki: T,
    /// Derivative gain `kd` [u·s/e], ≥ 0.
    pub kd: T,
    /// Symmetric output limit `ū` \[u\], > 0; `None` for no limit (and no anti-windup).
    pub output_limit: Option<T>,
    /// Period `h` \[s\] of `step`, > 0 (unused by the continuous form).
    pub sample_time: T,
}

/// The integrator state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PidState<T: Real> {
    /// `I = ∫e dt` [e·s].
    pub integral: T,
}

/// The control and its terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidOutput<T: Real> {
    /// Control `u` after the output limit \[u\].
    pub u: T,
    /// `−kp e` \[u\].
    pub proportional: T,
    /// `−ki I` \[u\].
    pub integral: T,
    /// `−kd d` \[u\].
    pub derivative: T,
    /// Whether the output limit is active.
    pub saturated: bool,
}

impl<T: Real> Diagnostics for PidOutput<T> {
    const FIELDS: &'static [Field] = &[
        Field::new("u", Quantity::Input),
        Field::new("p_term", Quantity::Input),
        Field::new("i_term", Quantity::Input),
        Field::new("d_term", Quantity::Input),
        Field::new("saturated", Quantity::Dimensionless),
    ];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.u.as_f64();
        out[1] = self.proportional.as_f64();
        out[2] = self.integral.as_f64();
        out[3] = self.derivative.as_f64();
        out[4] = if self.saturated { 1.0 } else { 0.0 };
    }
}

/// PID controller (C1).
#[derive(Debug, Clone)]
pub struct Pid<T: Real> {
    params: PidParams<T>,
    state: PidState<T>,
}

impl<T: Real> Pid<T> {
    /// Validates the gains; the integrator starts at zero.
    pub fn new(params: PidParams<T>) -> Result<Self, ParamError> {
        ensure_non_negative("kp", params.kp)?;
        ensure_non_negative("ki", params.ki)?;
        ensure_non_negative("kd", params.kd)?;
        if let Some(limit) = params.output_limit {
            ensure_positive("output_limit", limit)?;
        }
        ensure_positive("sample_time", params.sample_time)?;
        Ok(Pid {
            params,
            state: PidState::default(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &PidParams<T> {
        &self.params
    }

    /// The law at integrator value `integral`; also says whether to keep integrating.
    fn law(&self, integral: T, input: &TrackingInput<T>) -> (PidOutput<T>, bool) {
        let p = &self.params;
        let proportional = -p.kp * input.error;
        let integral_term = -p.ki * integral;
        let derivative = -p.kd * input.error_rate;
        let raw = proportional + integral_term + derivative;
        let (u, saturated) = match p.output_limit {
            Some(limit) if raw.abs() > limit => (raw.signum() * limit, true),
            _ => (raw, false),
        };
        // Integrating e changes u by −ki·e: stop when that pushes a saturated output further out.
        let winding_up = saturated && (-p.ki * input.error) * raw > T::zero();
        let out = PidOutput {
            u,
            proportional,
            integral: integral_term,
            derivative,
            saturated,
        };
        (out, !winding_up)
    }
}

impl<T: Real> DiscreteBlock<T> for Pid<T> {
    type Input = TrackingInput<T>;
    type Output = PidOutput<T>;
    type State = PidState<T>;

    fn step(&mut self, input: TrackingInput<T>) -> PidOutput<T> {
        let (out, integrate) = self.law(self.state.integral, &input);
        if integrate {
            self.state.integral = self.state.integral + self.params.sample_time * input.error;
        }
        out
    }
    fn reset(&mut self) {
        self.state = PidState::default();
    }
    fn sample_time(&self) -> T {
        self.params.sample_time
    }
    fn state(&self) -> PidState<T> {
        self.state
    }
    fn set_state(&mut self, state: PidState<T>) {
        self.state = state;
    }
}

impl<T: Real> ContinuousBlock<T> for Pid<T> {
    type Input = TrackingInput<T>;
    type Output = PidOutput<T>;

    fn state_dim(&self) -> usize {
        1
    }
    fn initial_state(&self, x: &mut [T]) {
        x[0] = T::zero();
    }
    fn derivative(&self, _t: T, x: &[T], input: &TrackingInput<T>, dx: &mut [T]) {
        let (_, integrate) = self.law(x[0], input);
        dx[0] = if integrate { input.error } else { T::zero() };
    }
    fn output(&self, _t: T, x: &[T], input: &TrackingInput<T>) -> PidOutput<T> {
        self.law(x[0], input).0
    }
    fn output_and_derivative(
        &self,
        _t: T,
        x: &[T],
        input: &TrackingInput<T>,
        dx: &mut [T],
    ) -> PidOutput<T> {
        let (out, integrate) = self.law(x[0], input);
        dx[0] = if integrate { input.error } else { T::zero() };
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn params() -> PidParams<f64> {
        PidParams {
            kp: 4.0,
            ki: 2.0,
            kd: 1.0,
            output_limit: None,
            sample_time: 0.01,
        }
    }

    #[test]
    fn refuses_bad_gains() {
        let e = Pid::new(PidParams {
            kp: -1.0,
            ..params()
        })
        .unwrap_err();
        assert_eq!(
            e,
            ParamError::Negative {
                name: "kp",
                value: -1.0
            }
        );
        let e = Pid::new(PidParams {
            kd: f64::NAN,
            ..params()
        })
        .unwrap_err();
        assert!(matches!(e, ParamError::NotFinite { name: "kd", .. }));
        let e = Pid::new(PidParams {
            output_limit: Some(0.0),
            ..params()
        })
        .unwrap_err();
        assert!(matches!(
            e,
            ParamError::NonPositive {
                name: "output_limit",
                ..
            }
        ));
        let e = Pid::new(PidParams {
            sample_time: 0.0,
            ..params()
        })
        .unwrap_err();
        assert!(matches!(
            e,
            ParamError::NonPositive {
                name: "sample_time",
                ..
            }
        ));
    }

    #[test]
    fn hand_computed_steps() {
        let mut pid = Pid::new(params()).unwrap();
        let input = TrackingInput {
            error: 0.5,
            error_rate: -1.0,
        };
        // k = 0: I = 0 → u = −4·0.5 + 1 = −1.
        assert_relative_eq!(pid.step(input).u, -1.0, epsilon = 1e-15);
        // k = 1: I = 0.005 → u = −2 + 1 − 0.01.
        assert_relative_eq!(pid.step(input).u, -1.01, epsilon = 1e-15);
        assert_relative_eq!(pid.state().integral, 0.01, epsilon = 1e-15);
    }

    #[test]
    fn clamping_stops_windup() {
        let limit = 1.0;
        let mut pid = Pid::new(PidParams {
            output_limit: Some(limit),
            ..params()
        })
        .unwrap();
        let input = TrackingInput {
            error: -10.0,
            error_rate: 0.0,
        };
        for _ in 0..100 {
            let out = pid.step(input);
            assert!(out.u <= limit && out.saturated);
        }
        assert_eq!(
            pid.state().integral,
            0.0,
            "integrator must not wind up while saturated"
        );
        // Back inside the limit: the integrator runs again.
        pid.step(TrackingInput {
            error: 0.1,
            error_rate: 0.0,
        });
        assert!(pid.state().integral > 0.0);
    }

    #[test]
    fn continuous_form_matches_law() {
        let pid = Pid::new(params()).unwrap();
        let input = TrackingInput {
            error: 1.0,
            error_rate: 2.0,
        };
        let out = ContinuousBlock::output(&pid, 0.0, &[0.5], &input);
        assert_relative_eq!(out.u, -4.0 - 1.0 - 2.0, epsilon = 1e-15);
        let mut dx = [0.0];
        pid.derivative(0.0, &[0.5], &input, &mut dx);
        assert_eq!(dx[0], 1.0);
    }
}
