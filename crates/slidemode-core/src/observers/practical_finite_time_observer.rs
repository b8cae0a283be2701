//! B3, the practical finite-time observer (PFTO) of seed 004 (14)–(17), one channel.
//!
//! For `x' = χ(x) + Θ φ + f` with `x̃ = x − x̂`:
//!
//! ```text
//! x̂' = χ + Θ̂ φ + û
//! û  = η̂ + kf1 x̃ + kf2 sig(x̃)^((r−1)/r)
//! η̂' = ω1 x̃ − ω2 η̂
//! ```
//!
//! `û` is the lumped-disturbance estimate; the caller passes `χ + Θ̂φ` as the known part.
//!
//! | symbol | field | unit | constraint | seed 004 (f1 j1, f1 j2, f2 j1, f2 j2) |
//! |---|---|---|---|---|
//! | `kf1` | `kf1` | [1/s] | > 0 | 100, 80, 50, 55 |
//! | `kf2` | `kf2` | [x^(1/r)/s] | > 0 | 50, 60, 35, 35 |
//! | `r` | `r` | - | ≥ 2 | 3, 2, 2, 4 |
//! | `ω1` | `omega1` | [1/s²] | > 0 | 110, 100, 65, 70 |
//! | `ω2` | `omega2` | [1/s] | > 0 | 225, 210, 175, 190 |
//! | `h` | `sample_time` | \[s\] | > 0 | 5 ms |
//!
//! **Inconsistency in seed 004**: its analysis requires `r > 2`, yet it lists `r = 2` for two
//! channels; `r ≥ 2` is accepted here (r = 2 gives the exponent 1/2).
//!
//! Discretization: explicit Euler on `(x̂, η̂)`.
//!
//! Guarantee (seed 004 Theorem 1): `x̃` and the disturbance estimation error converge in finite
//! time to a neighbourhood of zero whose size shrinks with the gains (practical finite time).
//!
//! Reference: seed 004, Chen et al., "Practical Finite-Time Observer-Based Adaptive Backstepping
//! Super-Twisting Sliding Mode Control for Deep-Sea Hydraulic Manipulator", IEEE, 2024–25.
//!
//! ```
//! use slidemode_core::observers::{DisturbanceObserverInput, PracticalFiniteTimeObserver, PracticalFiniteTimeObserverParams};
//! use slidemode_core::DiscreteBlock;
//! let mut pfto = PracticalFiniteTimeObserver::new(PracticalFiniteTimeObserverParams {
//!     kf1: 100.0_f64, kf2: 50.0, r: 3.0, omega1: 110.0, omega2: 225.0, sample_time: 1e-4, initial_state: [0.0, 0.0],
//! }).unwrap();
//! // x' = 2 (f = 2, χ = 0): û → 2.
//! let mut out = pfto.step(DisturbanceObserverInput { measured: 0.0, known: 0.0 });
//! for k in 1..50_000 { out = pfto.step(DisturbanceObserverInput { measured: 2.0 * k as f64 * 1e-4, known: 0.0 }); }
//! assert!((out.disturbance - 2.0).abs() < 1e-2);
//! ```

use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::error::{ensure_finite, ensure_in_range, ensure_positive, ParamError};
use crate::functions::sig;
use crate::observers::DisturbanceObserverInput;
use crate::{ContinuousBlock, DiscreteBlock, Real};

/// Parameters of [`PracticalFiniteTimeObserver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PracticalFiniteTimeObserverParams<T: Real> {
    /// Linear gain `kf1`, > 0.
    pub kf1: T,
    /// Fractional-power gain `kf2`, > 0.
    pub kf2: T,
    /// Exponent parameter `r` (power `(r−1)/r`), ≥ 2.
    pub r: T,
    /// `ω1`, > 0.
    pub omega1: T,
    /// `ω2`, > 0.
    pub omega2: T,
    /// Period `h` \[s\] of `step` (explicit Euler), > 0.
    pub sample_time: T,
    /// `(x̂, η̂)` at the start.
    pub initial_state: [T; 2],
}

/// The observer state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PracticalFiniteTimeObserverState<T: Real> {
    /// `x̂`.
    pub estimate: T,
    /// `η̂`.
    pub eta: T,
}

/// Estimates and the innovation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PracticalFiniteTimeObserverOutput<T: Real> {
    /// `x̂` \[x\].
    pub estimate: T,
    /// `û` [x/s], the lumped-disturbance estimate.
    pub disturbance: T,
    /// `x̃ = x − x̂` \[x\].
    pub error: T,
    /// `η̂` [x/s].
    pub eta: T,
}

impl<T: Real> Diagnostics for PracticalFiniteTimeObserverOutput<T> {
    const FIELDS: &'static [Field] = &[
        Field::new("estimate", Quantity::Output),
        Field::new("disturbance", Quantity::OutputRate),
        Field::new("error", Quantity::Output),
        Field::new("eta", Quantity::OutputRate),
    ];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.estimate.as_f64();
        out[1] = self.disturbance.as_f64();
        out[2] = self.error.as_f64();
        out[3] = self.eta.as_f64();
    }
}

/// The B3 observer, one channel.
#[derive(Debug, Clone)]
pub struct PracticalFiniteTimeObserver<T: Real> {
    params: PracticalFiniteTimeObserverParams<T>,
    exponent: T,
    state: PracticalFiniteTimeObserverState<T>,
}

impl<T: Real> PracticalFiniteTimeObserver<T> {
    /// Validates the parameters.
    pub fn new(params: PracticalFiniteTimeObserverParams<T>) -> Result<Self, ParamError> {
        ensure_positive("kf1", params.kf1)?;
        ensure_positive("kf2", params.kf2)?;
        ensure_in_range("r", params.r, 2.0, f64::MAX)?;
        ensure_positive("omega1", params.omega1)?;
        ensure_positive("omega2", params.omega2)?;
        ensure_positive("sample_time", params.sample_time)?;
        let [estimate, eta] = params.initial_state;
        ensure_finite("initial_state", estimate)?;
        ensure_finite("initial_state", eta)?;
        let exponent = (params.r - T::one()) / params.r;
        Ok(PracticalFiniteTimeObserver {
            params,
            exponent,
            state: PracticalFiniteTimeObserverState { estimate, eta },
        })
    }

    /// `(x̂', η̂')` and the output at `(x_hat, eta)`.
    fn evaluate(
        &self,
        x_hat: T,
        eta: T,
        input: &DisturbanceObserverInput<T>,
    ) -> ([T; 2], PracticalFiniteTimeObserverOutput<T>) {
        let p = &self.params;
        let e = input.measured - x_hat;
        let u_hat = eta + p.kf1 * e + p.kf2 * sig(e, self.exponent);
        let out = PracticalFiniteTimeObserverOutput {
            estimate: x_hat,
            disturbance: u_hat,
            error: e,
            eta,
        };
        ([input.known + u_hat, p.omega1 * e - p.omega2 * eta], out)
    }
}

impl<T: Real> DiscreteBlock<T> for PracticalFiniteTimeObserver<T> {
    type Input = DisturbanceObserverInput<T>;
    type Output = PracticalFiniteTimeObserverOutput<T>;
    type State = PracticalFiniteTimeObserverState<T>;

    fn step(&mut self, input: DisturbanceObserverInput<T>) -> PracticalFiniteTimeObserverOutput<T> {
        let h = self.params.sample_time;
        let (r, out) = self.evaluate(self.state.estimate, self.state.eta, &input);
        self.state = PracticalFiniteTimeObserverState {
            estimate: self.state.estimate + h * r[0],
            eta: self.state.eta + h * r[1],
        };
        // Output the estimates at t_k (computed before the explicit Euler update).
        out
    }
    fn reset(&mut self) {
        let [estimate, eta] = self.params.initial_state;
        self.state = PracticalFiniteTimeObserverState { estimate, eta };
    }
    fn sample_time(&self) -> T {
        self.params.sample_time
    }
    fn state(&self) -> PracticalFiniteTimeObserverState<T> {
        self.state
    }
    fn set_state(&mut self, state: PracticalFiniteTimeObserverState<T>) {
        self.state = state;
    }
}

impl<T: Real> ContinuousBlock<T> for PracticalFiniteTimeObserver<T> {
    type Input = DisturbanceObserverInput<T>;
    type Output = PracticalFiniteTimeObserverOutput<T>;

    fn state_dim(&self) -> usize {
        2
    }
    fn initial_state(&self, x: &mut [T]) {
        x[..2].copy_from_slice(&self.params.initial_state);
    }
    fn derivative(&self, _t: T, x: &[T], input: &DisturbanceObserverInput<T>, dx: &mut [T]) {
        dx[..2].copy_from_slice(&self.evaluate(x[0], x[1], input).0);
    }
    fn output(
        &self,
        _t: T,
        x: &[T],
        input: &DisturbanceObserverInput<T>,
    ) -> PracticalFiniteTimeObserverOutput<T> {
        self.evaluate(x[0], x[1], input).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> PracticalFiniteTimeObserverParams<f64> {
        PracticalFiniteTimeObserverParams {
            kf1: 100.0,
            kf2: 50.0,
            r: 3.0,
            omega1: 110.0,
            omega2: 225.0,
            sample_time: 1e-4,
            initial_state: [0.0; 2],
        }
    }

    #[test]
    fn refuses_bad_parameters() {
        assert!(matches!(
            PracticalFiniteTimeObserver::new(PracticalFiniteTimeObserverParams {
                r: 1.5,
                ..params()
            }),
            Err(ParamError::OutOfRange { name: "r", .. })
        ));
        assert!(matches!(
            PracticalFiniteTimeObserver::new(PracticalFiniteTimeObserverParams {
                omega2: 0.0,
                ..params()
            }),
            Err(ParamError::NonPositive { name: "omega2", .. })
        ));
        assert!(
            PracticalFiniteTimeObserver::new(PracticalFiniteTimeObserverParams {
                r: 2.0,
                ..params()
            })
            .is_ok()
        );
    }

    #[test]
    fn converges_on_a_known_disturbance() {
        // x' = χ + f with χ = −x (known) and f = 1 + 0.5 sin 2t (unknown).
        let h = 1e-4;
        let mut obs = PracticalFiniteTimeObserver::new(params()).unwrap();
        let mut x = 0.0_f64;
        let mut worst_late = 0.0_f64;
        for k in 0..200_000 {
            let t = k as f64 * h;
            let f = 1.0 + 0.5 * (2.0 * t).sin();
            let out = obs.step(DisturbanceObserverInput {
                measured: x,
                known: -x,
            });
            if t > 5.0 {
                worst_late = worst_late.max((out.disturbance - f).abs());
            }
            x += h * (-x + f);
        }
        assert!(worst_late < 0.05, "disturbance estimate error {worst_late}");
    }
}
