//! Backward difference (spec A4): seed 000's "Euler numerical derivation".
//!
//! `d_k = (f_k − f_{k−1}) / h`, held between samples; `d_0 = 0` (no predecessor yet).
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `h` | `sample_time` | \[s\] | > 0 |
//!
//! Accuracy: for `|f''| ≤ L` the truncation error is `≤ L h / 2`; measurement noise of size ε is
//! amplified to `2ε/h` — the reason the papers compare it with sliding-mode differentiators.
//!
//! Reference: seed 000, I. Salgado et al., ISA Trans. 53 (2014) §4, doi:10.1016/j.isatra.2014.04.003.
//!
//! ```
//! use slidemode_core::differentiators::BackwardDifference;
//! use slidemode_core::DiscreteBlock;
//! let mut d = BackwardDifference::new(0.5_f64).unwrap();
//! assert_eq!(d.step(1.0).derivative, 0.0);
//! assert_eq!(d.step(2.0).derivative, 2.0);
//! ```

use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::error::{ensure_positive, ParamError};
use crate::{DiscreteBlock, Real};

/// The previous sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BackwardDifferenceState<T: Real> {
    /// `f_{k−1}`.
    pub previous: T,
    /// Whether `previous` holds a sample yet.
    pub primed: bool,
}

/// The estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackwardDifferenceOutput<T: Real> {
    /// `d_k` [f/s].
    pub derivative: T,
}

impl<T: Real> Diagnostics for BackwardDifferenceOutput<T> {
    const FIELDS: &'static [Field] = &[Field::new("derivative", Quantity::OutputRate)];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.derivative.as_f64();
    }
}

/// Backward-difference differentiator (A4).
#[derive(Debug, Clone)]
pub struct BackwardDifference<T: Real> {
    sample_time: T,
    state: BackwardDifferenceState<T>,
}

impl<T: Real> BackwardDifference<T> {
    /// `sample_time` \[s\] > 0.
    pub fn new(sample_time: T) -> Result<Self, ParamError> {
        ensure_positive("sample_time", sample_time)?;
        Ok(BackwardDifference {
            sample_time,
            state: BackwardDifferenceState::default(),
        })
    }
}

impl<T: Real> DiscreteBlock<T> for BackwardDifference<T> {
    type Input = T;
    type Output = BackwardDifferenceOutput<T>;
    type State = BackwardDifferenceState<T>;

    fn step(&mut self, f: T) -> BackwardDifferenceOutput<T> {
        let derivative = if self.state.primed {
            (f - self.state.previous) / self.sample_time
        } else {
            T::zero()
        };
        self.state = BackwardDifferenceState {
            previous: f,
            primed: true,
        };
        BackwardDifferenceOutput { derivative }
    }
    fn reset(&mut self) {
        self.state = BackwardDifferenceState::default();
    }
    fn sample_time(&self) -> T {
        self.sample_time
    }
    fn state(&self) -> BackwardDifferenceState<T> {
        self.state
    }
    fn set_state(&mut self, state: BackwardDifferenceState<T>) {
        self.state = state;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn refuses_non_positive_sample_time() {
        assert!(matches!(
            BackwardDifference::new(0.0_f64),
            Err(ParamError::NonPositive {
                name: "sample_time",
                ..
            })
        ));
        assert!(matches!(
            BackwardDifference::new(f64::NAN),
            Err(ParamError::NotFinite {
                name: "sample_time",
                ..
            })
        ));
    }

    #[test]
    fn exact_on_ramps_and_bounded_error_on_parabolas() {
        let h = 1e-3;
        let mut d = BackwardDifference::new(h).unwrap();
        for k in 0..100 {
            let t = k as f64 * h;
            let out = d.step(3.0 * t - 1.0);
            if k > 0 {
                assert_relative_eq!(out.derivative, 3.0, epsilon = 1e-9);
            }
        }
        // f = t², f'' = 2 = L: error of the backward difference is exactly L h / 2.
        let mut d = BackwardDifference::new(h).unwrap();
        for k in 0..100 {
            let t = k as f64 * h;
            let out = d.step(t * t);
            if k > 0 {
                assert_relative_eq!(out.derivative - 2.0 * t, -h, epsilon = 1e-9);
            }
        }
    }
}
