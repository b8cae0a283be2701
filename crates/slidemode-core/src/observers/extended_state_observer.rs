//! B2, the linear extended state observer (ESO) with bandwidth parameterization, one channel;
//! seed 004's controller C2.
//!
//! For `x' = χ(x, u) + f` with `f` an unknown lumped disturbance:
//!
//! ```text
//! x̂' = χ + f̂ + 2ω (x − x̂)
//! f̂' = ω² (x − x̂)
//! ```
//!
//! Both observer poles at `−ω`. The known part `χ` is an input evaluated by the caller.
//!
//! | symbol | field | unit | constraint | seed 004 |
//! |---|---|---|---|---|
//! | `ω` | `bandwidth` | [rad/s] | > 0 | `ω_e1 = [100, 150]`, `ω_e2 = [120, 115]` |
//! | `h` | `sample_time` | \[s\] | > 0 | 5 ms |
//! | `(x̂, f̂)(0)` | `initial_state` | \[x\], [x/s] | finite | |
//!
//! Discretization: explicit Euler (stable for `ω h < 1`; seed 004's 150 rad/s at 5 ms gives 0.75).
//!
//! Guarantee: for `|f'| ≤ D` the estimation error is ultimately bounded by `O(D/ω²)` in `x` and
//! `O(D/ω)` in `f̂`; for a constant `f` it converges exponentially to zero.
//!
//! Reference: Z. Gao, "Scaling and bandwidth-parameterization based controller tuning",
//! Proc. ACC 2003, doi:10.1109/ACC.2003.1242516.
//!
//! ```
//! use slidemode_core::observers::{DisturbanceObserverInput, ExtendedStateObserver, ExtendedStateObserverParams};
//! use slidemode_core::DiscreteBlock;
//! let mut eso = ExtendedStateObserver::new(ExtendedStateObserverParams { bandwidth: 50.0_f64, sample_time: 1e-3, initial_state: [0.0, 0.0] }).unwrap();
//! // x' = 3 (χ = 0, f = 3): f̂ → 3.
//! let mut out = eso.step(DisturbanceObserverInput { measured: 0.0, known: 0.0 });
//! for k in 1..2000 { out = eso.step(DisturbanceObserverInput { measured: 3.0 * k as f64 * 1e-3, known: 0.0 }); }
//! assert!((out.disturbance - 3.0).abs() < 1e-3);
//! ```

use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::error::{ensure_finite, ensure_positive, ParamError};
use crate::observers::DisturbanceObserverInput;
use crate::{ContinuousBlock, DiscreteBlock, Real};

/// Parameters of [`ExtendedStateObserver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtendedStateObserverParams<T: Real> {
    /// Observer bandwidth `ω` [rad/s], > 0.
    pub bandwidth: T,
    /// Period `h` \[s\] of `step` (explicit Euler), > 0.
    pub sample_time: T,
    /// `(x̂, f̂)` at the start.
    pub initial_state: [T; 2],
}

/// The estimates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ExtendedStateObserverState<T: Real> {
    /// `x̂`.
    pub estimate: T,
    /// `f̂`.
    pub disturbance: T,
}

/// Estimates and the innovation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtendedStateObserverOutput<T: Real> {
    /// `x̂` \[x\].
    pub estimate: T,
    /// `f̂` [x/s], the lumped-disturbance estimate.
    pub disturbance: T,
    /// `x − x̂` \[x\].
    pub error: T,
}

impl<T: Real> Diagnostics for ExtendedStateObserverOutput<T> {
    const FIELDS: &'static [Field] = &[
        Field::new("estimate", Quantity::Output),
        Field::new("disturbance", Quantity::OutputRate),
        Field::new("error", Quantity::Output),
    ];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.estimate.as_f64();
        out[1] = self.disturbance.as_f64();
        out[2] = self.error.as_f64();
    }
}

/// The B2 observer, one channel.
#[derive(Debug, Clone)]
pub struct ExtendedStateObserver<T: Real> {
    params: ExtendedStateObserverParams<T>,
    state: ExtendedStateObserverState<T>,
}

impl<T: Real> ExtendedStateObserver<T> {
    /// Validates the parameters.
    pub fn new(params: ExtendedStateObserverParams<T>) -> Result<Self, ParamError> {
        ensure_positive("bandwidth", params.bandwidth)?;
        ensure_positive("sample_time", params.sample_time)?;
        let [estimate, disturbance] = params.initial_state;
        ensure_finite("initial_state", estimate)?;
        ensure_finite("initial_state", disturbance)?;
        Ok(ExtendedStateObserver {
            params,
            state: ExtendedStateObserverState {
                estimate,
                disturbance,
            },
        })
    }

    fn rates(&self, x_hat: T, f_hat: T, input: &DisturbanceObserverInput<T>) -> [T; 2] {
        let w = self.params.bandwidth;
        let innovation = input.measured - x_hat;
        [
            input.known + f_hat + T::lit(2.0) * w * innovation,
            w * w * innovation,
        ]
    }
}

impl<T: Real> DiscreteBlock<T> for ExtendedStateObserver<T> {
    type Input = DisturbanceObserverInput<T>;
    type Output = ExtendedStateObserverOutput<T>;
    type State = ExtendedStateObserverState<T>;

    fn step(&mut self, input: DisturbanceObserverInput<T>) -> ExtendedStateObserverOutput<T> {
        let h = self.params.sample_time;
        let s = self.state;
        let r = self.rates(s.estimate, s.disturbance, &input);
        // Output the estimates at t_k, then advance (explicit Euler).
        self.state = ExtendedStateObserverState {
            estimate: s.estimate + h * r[0],
            disturbance: s.disturbance + h * r[1],
        };
        ExtendedStateObserverOutput {
            estimate: s.estimate,
            disturbance: s.disturbance,
            error: input.measured - s.estimate,
        }
    }
    fn reset(&mut self) {
        let [estimate, disturbance] = self.params.initial_state;
        self.state = ExtendedStateObserverState {
            estimate,
            disturbance,
        };
    }
    fn sample_time(&self) -> T {
        self.params.sample_time
    }
    fn state(&self) -> ExtendedStateObserverState<T> {
        self.state
    }
    fn set_state(&mut self, state: ExtendedStateObserverState<T>) {
        self.state = state;
    }
}

impl<T: Real> ContinuousBlock<T> for ExtendedStateObserver<T> {
    type Input = DisturbanceObserverInput<T>;
    type Output = ExtendedStateObserverOutput<T>;

    fn state_dim(&self) -> usize {
        2
    }
    fn initial_state(&self, x: &mut [T]) {
        x[..2].copy_from_slice(&self.params.initial_state);
    }
    fn derivative(&self, _t: T, x: &[T], input: &DisturbanceObserverInput<T>, dx: &mut [T]) {
        dx[..2].copy_from_slice(&self.rates(x[0], x[1], input));
    }
    fn output(
        &self,
        _t: T,
        x: &[T],
        input: &DisturbanceObserverInput<T>,
    ) -> ExtendedStateObserverOutput<T> {
        ExtendedStateObserverOutput {
            estimate: x[0],
            disturbance: x[1],
            error: input.measured - x[0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_parameters() {
        let p = ExtendedStateObserverParams {
            bandwidth: 0.0_f64,
            sample_time: 1e-3,
            initial_state: [0.0; 2],
        };
        assert!(matches!(
            ExtendedStateObserver::new(p),
            Err(ParamError::NonPositive {
                name: "bandwidth",
                ..
            })
        ));
    }

    #[test]
    fn tracks_a_sinusoidal_disturbance_with_the_predicted_lag() {
        // x' = f = sin t, χ = 0: error in f̂ is bounded by about |f'|·2/ω = 2/ω for ω = 200.
        let (w, h) = (200.0_f64, 1e-4);
        let mut eso = ExtendedStateObserver::new(ExtendedStateObserverParams {
            bandwidth: w,
            sample_time: h,
            initial_state: [0.0; 2],
        })
        .unwrap();
        let mut worst = 0.0_f64;
        for k in 0..100_000 {
            let t = k as f64 * h;
            let out = eso.step(DisturbanceObserverInput {
                measured: 1.0 - t.cos(),
                known: 0.0,
            });
            if t > 1.0 {
                worst = worst.max((out.disturbance - t.sin()).abs());
            }
        }
        assert!(worst < 2.0 / w, "{worst}");
        assert!(worst > 0.1 / w, "the bound is not vacuous: {worst}");
    }
}
