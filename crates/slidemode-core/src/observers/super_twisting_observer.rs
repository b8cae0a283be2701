//! B1, the super-twisting observer for mechanical systems (Davila, Fridman, Levant 2005);
//! seed 001 (12).
//!
//! For `x1' = x2, x2' = f_n(t, x1, x2, u) + w`, `x1` measured, `|w| ≤ d0`:
//!
//! ```text
//! e1   = x̂1 − x1
//! x̂1' = x̂2 − a1 sig(e1)^(1/2)
//! x̂2' = f_n(t, x1, x̂2, u) − a2 sign(e1)
//! ```
//!
//! Seed 001 uses `f_n = −f0 x̂2 + u` ([`ViscousModel`]); **\[R\]** the paper prints `+f0 x̂2`, its own
//! error equation (13) requires `−f0 x̂2`.
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `a1` | `a1` | [x1^(1/2)/s] | > 0 |
//! | `a2` | `a2` | [x1/s²] | > 0 (> d0 for convergence) |
//! | `h` | `sample_time` | \[s\] | > 0 |
//! | `x̂(0)` | `initial_state` | \[x1\], [x1/s] | finite (seed 001: the origin) |
//!
//! Gain rule: [`crate::analysis::gains::super_twisting_observer_conditions`] evaluates the DFL
//! 2005 inequalities (and seed 001's printed Lemma 2) for given gains.
//!
//! Discretization: explicit Euler; `step` returns `x̂_k` and then advances
//! `x̂⁺ = x̂ + h (x̂2 − a1 sig(e1)^(1/2), f_n − a2 sign(e1))` with `e1 = x̂1 − y_k`; it leaves `|e1| = O(a2 h²)` and `|x̂2 − x2| = O(a2 h)` after convergence.
//!
//! Guarantee (DFL 2005): with `a2 > d0` and `a1` large enough (the rule), `x̂ = x` after a finite
//! time, whatever the bounded `w`.
//!
//! Reference: J. Davila, L. Fridman, A. Levant, "Second-order sliding-mode observer for
//! mechanical systems", IEEE TAC 50(11), 2005, doi:10.1109/TAC.2005.858636; seed 001:
//! C. Aguilar-Ibañez et al., ISA Trans. 51 (2012), doi:10.1016/j.isatra.2012.06.015.
//!
//! ```
//! use slidemode_core::observers::{ObserverInput, SuperTwistingObserver, SuperTwistingObserverParams, ViscousModel};
//! use slidemode_core::discretization::Discretization;
//! use slidemode_core::DiscreteBlock;
//! let model = ViscousModel { damping: 0.0_f64, input_gain: 1.0 };
//! let mut obs = SuperTwistingObserver::new(SuperTwistingObserverParams {
//!     a1: 5.0, a2: 10.0, sample_time: 1e-3, discretization: Discretization::ExplicitEuler, initial_state: [0.0, 0.0],
//! }, model).unwrap();
//! // x1 = 2t (x2 = 2, no input): the velocity estimate converges to 2.
//! let mut out = obs.step(ObserverInput { time: 0.0, measured: 0.0, input: 0.0 });
//! for k in 1..5000 { let t = k as f64 * 1e-3; out = obs.step(ObserverInput { time: t, measured: 2.0 * t, input: 0.0 }); }
//! assert!((out.x2_hat - 2.0).abs() < 0.05);
//! ```

use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::discretization::Discretization;
use crate::error::{ensure_finite, ensure_positive, ParamError};
use crate::functions::{sig, sign};
use crate::{ContinuousBlock, DiscreteBlock, Real};

/// The nominal acceleration `f_n(t, x1, x2, u)` the observer believes.
pub trait NominalModel<T: Real> {
    /// `f_n` [x1/s²] at time `t` \[s\], measured position `x1`, estimated velocity `x2`, input `u`.
    fn acceleration(&self, t: T, x1: T, x2: T, u: T) -> T;
}

/// `f_n = −damping · x2 + input_gain · u` (seed 001: `damping = f0`, `u` in acceleration units,
/// or `input_gain = ku/J` with `u` the voltage).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscousModel<T: Real> {
    /// `f0` [1/s], ≥ 0.
    pub damping: T,
    /// `b` [x1/s² per input unit].
    pub input_gain: T,
}

impl<T: Real> NominalModel<T> for ViscousModel<T> {
    fn acceleration(&self, _t: T, _x1: T, x2: T, u: T) -> T {
        -self.damping * x2 + self.input_gain * u
    }
}

/// Any closure `|t, x1, x2, u| -> f_n` is a nominal model.
impl<T: Real, F: Fn(T, T, T, T) -> T> NominalModel<T> for F {
    fn acceleration(&self, t: T, x1: T, x2: T, u: T) -> T {
        self(t, x1, x2, u)
    }
}

/// Parameters of [`SuperTwistingObserver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuperTwistingObserverParams<T: Real> {
    /// Square-root gain `a1`, > 0.
    pub a1: T,
    /// Sign gain `a2` [x1/s²], > 0.
    pub a2: T,
    /// Period `h` \[s\] of `step`, > 0.
    pub sample_time: T,
    /// Explicit Euler only (the continuous form ignores it).
    pub discretization: Discretization,
    /// `(x̂1, x̂2)` at the start.
    pub initial_state: [T; 2],
}

/// What the observer reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverInput<T: Real> {
    /// Time \[s\] (for time-varying nominal models).
    pub time: T,
    /// The measured position `x1`.
    pub measured: T,
    /// The input `u` entering the nominal model.
    pub input: T,
}

/// The estimates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SuperTwistingObserverState<T: Real> {
    /// `x̂1`.
    pub x1_hat: T,
    /// `x̂2`.
    pub x2_hat: T,
}

/// Estimates and correction terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuperTwistingObserverOutput<T: Real> {
    /// `x̂1` \[x1\].
    pub x1_hat: T,
    /// `x̂2` [x1/s].
    pub x2_hat: T,
    /// `e1 = x̂1 − x1` \[x1\].
    pub error: T,
    /// `−a1 sig(e1)^(1/2)` [x1/s].
    pub root_term: T,
    /// `−a2 sign(e1)` [x1/s²].
    pub sign_term: T,
}

impl<T: Real> Diagnostics for SuperTwistingObserverOutput<T> {
    const FIELDS: &'static [Field] = &[
        Field::new("x1_hat", Quantity::Output),
        Field::new("x2_hat", Quantity::OutputRate),
        Field::new("error", Quantity::Output),
        Field::new("root_term", Quantity::OutputRate),
        Field::new("sign_term", Quantity::OutputDerivative(2)),
    ];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.x1_hat.as_f64();
        out[1] = self.x2_hat.as_f64();
        out[2] = self.error.as_f64();
        out[3] = self.root_term.as_f64();
        out[4] = self.sign_term.as_f64();
    }
}

/// The B1 observer over the nominal model `M`.
#[derive(Debug, Clone)]
pub struct SuperTwistingObserver<T: Real, M: NominalModel<T>> {
    params: SuperTwistingObserverParams<T>,
    model: M,
    state: SuperTwistingObserverState<T>,
}

impl<T: Real, M: NominalModel<T>> SuperTwistingObserver<T, M> {
    /// Validates the gains.
    pub fn new(params: SuperTwistingObserverParams<T>, model: M) -> Result<Self, ParamError> {
        ensure_positive("a1", params.a1)?;
        ensure_positive("a2", params.a2)?;
        ensure_positive("sample_time", params.sample_time)?;
        if params.discretization != Discretization::ExplicitEuler {
            return Err(ParamError::Unsupported {
                name: "discretization",
                value: params.discretization.name(),
                valid: "explicit_euler",
            });
        }
        let [x1_hat, x2_hat] = params.initial_state;
        ensure_finite("initial_state", x1_hat)?;
        ensure_finite("initial_state", x2_hat)?;
        Ok(SuperTwistingObserver {
            params,
            model,
            state: SuperTwistingObserverState { x1_hat, x2_hat },
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SuperTwistingObserverParams<T> {
        &self.params
    }

    /// The nominal model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// `(x̂1', x̂2')` and the output at estimates `(x1_hat, x2_hat)`.
    #[inline(always)]
    fn evaluate(
        &self,
        x1_hat: T,
        x2_hat: T,
        input: &ObserverInput<T>,
    ) -> ([T; 2], SuperTwistingObserverOutput<T>) {
        let e = x1_hat - input.measured;
        let root_term = -self.params.a1 * sig(e, T::lit(0.5));
        let sign_term = -self.params.a2 * sign(e);
        let fn_ = self
            .model
            .acceleration(input.time, input.measured, x2_hat, input.input);
        let out = SuperTwistingObserverOutput {
            x1_hat,
            x2_hat,
            error: e,
            root_term,
            sign_term,
        };
        ([x2_hat + root_term, fn_ + sign_term], out)
    }
}

impl<T: Real, M: NominalModel<T>> DiscreteBlock<T> for SuperTwistingObserver<T, M> {
    type Input = ObserverInput<T>;
    type Output = SuperTwistingObserverOutput<T>;
    type State = SuperTwistingObserverState<T>;

    fn step(&mut self, input: ObserverInput<T>) -> SuperTwistingObserverOutput<T> {
        let h = self.params.sample_time;
        // Output x̂_k, then advance with the sample y_k (explicit Euler).
        let (rates, out) = self.evaluate(self.state.x1_hat, self.state.x2_hat, &input);
        self.state.x1_hat = self.state.x1_hat + h * rates[0];
        self.state.x2_hat = self.state.x2_hat + h * rates[1];
        out
    }
    fn reset(&mut self) {
        let [x1_hat, x2_hat] = self.params.initial_state;
        self.state = SuperTwistingObserverState { x1_hat, x2_hat };
    }
    fn sample_time(&self) -> T {
        self.params.sample_time
    }
    fn state(&self) -> SuperTwistingObserverState<T> {
        self.state
    }
    fn set_state(&mut self, state: SuperTwistingObserverState<T>) {
        self.state = state;
    }
}

impl<T: Real, M: NominalModel<T>> ContinuousBlock<T> for SuperTwistingObserver<T, M> {
    type Input = ObserverInput<T>;
    type Output = SuperTwistingObserverOutput<T>;

    fn state_dim(&self) -> usize {
        2
    }
    fn initial_state(&self, x: &mut [T]) {
        x[..2].copy_from_slice(&self.params.initial_state);
    }
    #[inline(always)]
    fn derivative(&self, _t: T, x: &[T], input: &ObserverInput<T>, dx: &mut [T]) {
        let (rates, _) = self.evaluate(x[0], x[1], input);
        dx[..2].copy_from_slice(&rates);
    }
    #[inline(always)]
    fn output(&self, _t: T, x: &[T], input: &ObserverInput<T>) -> SuperTwistingObserverOutput<T> {
        self.evaluate(x[0], x[1], input).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> SuperTwistingObserverParams<f64> {
        SuperTwistingObserverParams {
            a1: 3.7,
            a2: 41.6,
            sample_time: 1e-4,
            discretization: Discretization::ExplicitEuler,
            initial_state: [0.0, 0.0],
        }
    }

    #[test]
    fn refuses_bad_parameters() {
        let m = ViscousModel {
            damping: 0.1,
            input_gain: 1.0,
        };
        assert!(matches!(
            SuperTwistingObserver::new(
                SuperTwistingObserverParams {
                    a2: -1.0,
                    ..params()
                },
                m
            ),
            Err(ParamError::NonPositive { name: "a2", .. })
        ));
        assert!(matches!(
            SuperTwistingObserver::new(
                SuperTwistingObserverParams {
                    discretization: Discretization::ImplicitEuler,
                    ..params()
                },
                m
            ),
            Err(ParamError::Unsupported {
                name: "discretization",
                ..
            })
        ));
    }

    #[test]
    fn closure_models_work_and_one_step_by_hand() {
        let model = |_t: f64, _x1: f64, x2: f64, u: f64| -0.5 * x2 + u;
        let mut obs = SuperTwistingObserver::new(
            SuperTwistingObserverParams {
                initial_state: [1.0, 2.0],
                sample_time: 0.01,
                ..params()
            },
            model,
        )
        .unwrap();
        // e1 = 1 − 0 = 1: x̂1⁺ = 1 + 0.01(2 − 3.7), x̂2⁺ = 2 + 0.01(−1 + 3 − 41.6).
        let out = obs.step(ObserverInput {
            time: 0.0,
            measured: 0.0,
            input: 3.0,
        });
        assert_eq!((out.x1_hat, out.x2_hat, out.error), (1.0, 2.0, 1.0));
        let s = obs.state();
        assert!((s.x1_hat - (1.0 + 0.01 * (2.0 - 3.7))).abs() < 1e-14);
        assert!((s.x2_hat - (2.0 + 0.01 * (-1.0 + 3.0 - 41.6))).abs() < 1e-14);
    }
}
