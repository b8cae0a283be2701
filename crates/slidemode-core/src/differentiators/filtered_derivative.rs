//! A4, the first-order filtered ("dirty") derivative `s/(τ s + 1)`, the linear baseline the
//! sliding-mode differentiators are compared against.
//!
//! Continuous form: `x' = (f − x)/τ`, `d = (f − x)/τ`. Discrete form (Tustin, `s → (2/h)(z−1)/(z+1)`):
//! `d_k = ((2τ − h) d_{k−1} + 2 (f_k − f_{k−1})) / (2τ + h)`, with `d_0 = 0` (the first sample
//! primes it).
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `τ` | `time_constant` | \[s\] | > 0 |
//! | `h` | `sample_time` | \[s\] | > 0 |
//! | `x(0)` | `initial_input` | \[f\] | finite (continuous form: the filter state at rest) |
//!
//! Accuracy: a ramp of slope a gives `d → a` with time constant τ; noise of size ε is amplified
//! by at most `ε/τ`; the phase lag at ω is `atan(ωτ)`.
//!
//! Reference: K. J. Åström, R. M. Murray, *Feedback Systems*, Princeton UP, 2008, §10.5,
//! ISBN 978-0-691-13576-2.
//!
//! ```
//! use slidemode_core::differentiators::FilteredDerivative;
//! use slidemode_core::DiscreteBlock;
//! let mut d = FilteredDerivative::new(0.01_f64, 1e-3, 0.0).unwrap();
//! let mut out = d.step(0.0);
//! for k in 1..1000 { out = d.step(3.0 * k as f64 * 1e-3); }
//! assert!((out.derivative - 3.0).abs() < 1e-9);
//! ```

use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::error::{ensure_finite, ensure_positive, ParamError};
use crate::{ContinuousBlock, DiscreteBlock, Real};

/// The Tustin filter's memory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FilteredDerivativeState<T: Real> {
    /// `f_{k−1}`.
    pub previous_input: T,
    /// `d_{k−1}`.
    pub previous_output: T,
    /// Whether a sample has been seen.
    pub primed: bool,
}

/// The estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilteredDerivativeOutput<T: Real> {
    /// `d` [f/s].
    pub derivative: T,
}

impl<T: Real> Diagnostics for FilteredDerivativeOutput<T> {
    const FIELDS: &'static [Field] = &[Field::new("derivative", Quantity::OutputRate)];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.derivative.as_f64();
    }
}

/// Filtered derivative (A4).
#[derive(Debug, Clone)]
pub struct FilteredDerivative<T: Real> {
    time_constant: T,
    sample_time: T,
    initial_input: T,
    state: FilteredDerivativeState<T>,
}

impl<T: Real> FilteredDerivative<T> {
    /// `time_constant` τ \[s\] > 0, `sample_time` h \[s\] > 0, `initial_input` the continuous
    /// filter's starting state.
    pub fn new(time_constant: T, sample_time: T, initial_input: T) -> Result<Self, ParamError> {
        ensure_positive("time_constant", time_constant)?;
        ensure_positive("sample_time", sample_time)?;
        ensure_finite("initial_input", initial_input)?;
        Ok(FilteredDerivative {
            time_constant,
            sample_time,
            initial_input,
            state: FilteredDerivativeState::default(),
        })
    }
}

impl<T: Real> DiscreteBlock<T> for FilteredDerivative<T> {
    type Input = T;
    type Output = FilteredDerivativeOutput<T>;
    type State = FilteredDerivativeState<T>;

    fn step(&mut self, f: T) -> FilteredDerivativeOutput<T> {
        let (tau, h) = (self.time_constant, self.sample_time);
        let two = T::lit(2.0);
        let d = if self.state.primed {
            ((two * tau - h) * self.state.previous_output + two * (f - self.state.previous_input))
                / (two * tau + h)
        } else {
            T::zero()
        };
        self.state = FilteredDerivativeState {
            previous_input: f,
            previous_output: d,
            primed: true,
        };
        FilteredDerivativeOutput { derivative: d }
    }
    fn reset(&mut self) {
        self.state = FilteredDerivativeState::default();
    }
    fn sample_time(&self) -> T {
        self.sample_time
    }
    fn state(&self) -> FilteredDerivativeState<T> {
        self.state
    }
    fn set_state(&mut self, state: FilteredDerivativeState<T>) {
        self.state = state;
    }
}

impl<T: Real> ContinuousBlock<T> for FilteredDerivative<T> {
    /// The measured signal `f(t)`.
    type Input = T;
    type Output = FilteredDerivativeOutput<T>;

    fn state_dim(&self) -> usize {
        1
    }
    fn initial_state(&self, x: &mut [T]) {
        x[0] = self.initial_input;
    }
    fn derivative(&self, _t: T, x: &[T], f: &T, dx: &mut [T]) {
        dx[0] = (*f - x[0]) / self.time_constant;
    }
    fn output(&self, _t: T, x: &[T], f: &T) -> FilteredDerivativeOutput<T> {
        FilteredDerivativeOutput {
            derivative: (*f - x[0]) / self.time_constant,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_parameters() {
        assert!(matches!(
            FilteredDerivative::new(0.0_f64, 1e-3, 0.0),
            Err(ParamError::NonPositive {
                name: "time_constant",
                ..
            })
        ));
        assert!(matches!(
            FilteredDerivative::new(0.1_f64, 1e-3, f64::NAN),
            Err(ParamError::NotFinite {
                name: "initial_input",
                ..
            })
        ));
    }

    #[test]
    fn tustin_matches_the_bilinear_transform_by_hand() {
        let (tau, h) = (0.02_f64, 1e-2);
        let mut d = FilteredDerivative::new(tau, h, 0.0).unwrap();
        assert_eq!(d.step(1.0).derivative, 0.0);
        // d_1 = (0 + 2·(3 − 1)) / (0.04 + 0.01) = 80.
        assert!((d.step(3.0).derivative - 80.0).abs() < 1e-12);
        // d_2 = ((0.04 − 0.01)·80 + 2·(3 − 3)) / 0.05 = 48.
        assert!((d.step(3.0).derivative - 48.0).abs() < 1e-12);
    }
}
