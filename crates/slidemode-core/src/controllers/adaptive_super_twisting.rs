//! C5, the adaptive-gain super-twisting controller (ASTW) of Shtessel, Taleb, Plestan 2012;
//! seed 002 (8), (14), (51), (61)–(63).
//!
//! ```text
//! ν  = −α(t) sig(σ)^(1/2) + v,        v' = −β(t) sign(σ),      β = 2 ε α
//! α' = ω1 sqrt(γ1/2) · sign(|σ| − μ)   if α > α_m
//! α' = η                               if α ≤ α_m
//! ```
//!
//! The control applied to `σ' = a(x) + b(x) u` is the pre-feedback
//! `u = b0(x)⁻¹ (−a0(x) + ν)` with a nominal model ([`pre_feedback`]). The Corollary 1 variant
//! has no detector (μ = 0): `α' = ω1 sqrt(γ1/2)` while `σ ≠ 0`, which overestimates the gain.
//!
//! **\[R\]** the Greek letters of seed 002 are lost in the extraction; the reconstruction is
//! `ε = 1, γ1 = 2, ω1 = 200, α_m = 0.01, η = α_m, μ = 0.7` (spec C5).
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `ε` | `epsilon` | - | > 0 |
//! | `γ1` | `gamma1` | - | > 0 |
//! | `ω1` | `omega1` | [u/(s σ^(1/2))] | > 0 |
//! | `α_m` | `alpha_min` | [u/σ^(1/2)] | > 0 |
//! | `η` | `eta` | [u/(s σ^(1/2))] | > 0 |
//! | `μ` | `mu` | [σ] | ≥ 0 (0 with the Corollary 1 variant) |
//! | `α(0)` | `alpha_initial` | [u/σ^(1/2)] | ≥ α_m |
//! | `h` | `sample_time` | \[s\] | > 0 |
//!
//! Discretization: explicit Euler on `(v, α)`; `step` returns ν_k and then advances. The
//! decrease stops at `α_m` (α⁺ = max(α + h α', α_m)), as in continuous time where α' switches
//! to η there; the continuous form projects α onto `α ≥ α_m` after each integrator step
//! (`ContinuousBlock::project`), for the same reason.
//!
//! Guarantee (seed 002 Theorem 1): for bounded `|δ|`, `|δ'|` with unknown bounds, σ reaches the
//! real sliding band `|σ| ≤ μ` in finite time and α stays bounded, decreasing while in the band.
//!
//! Reference: Y. Shtessel, M. Taleb, F. Plestan, Automatica 48 (2012) 759–769,
//! doi:10.1016/j.automatica.2012.02.024.
//!
//! ```
//! use slidemode_core::controllers::{AdaptiveSuperTwisting, AdaptiveSuperTwistingParams, SlidingSurface, TrackingInput};
//! use slidemode_core::DiscreteBlock;
//! let mut astw = AdaptiveSuperTwisting::new(AdaptiveSuperTwistingParams::<f64>::shtessel2012(1e-3, SlidingSurface::error())).unwrap();
//! let out = astw.step(TrackingInput { error: 2.0, error_rate: 0.0 });
//! assert!(out.alpha_rate > 0.0); // outside the band |σ| ≤ 0.7: the gain grows
//! ```

use crate::controllers::{SlidingSurface, TrackingInput};
use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::error::{ensure_finite, ensure_non_negative, ensure_positive, ParamError};
use crate::functions::{sig, sign};
use crate::{ContinuousBlock, DiscreteBlock, Real};

/// The pre-feedback `u = b0⁻¹ (−a0 + ν)` with nominal drift `a0` and gain `b0 ≠ 0`.
pub fn pre_feedback<T: Real>(a0: T, b0: T, nu: T) -> T {
    (nu - a0) / b0
}

/// A nominal model of the sliding dynamics `σ' = a(t, x) + b(t, x) u`, as the pre-feedback
/// believes it (seed 002 (61), seed 003 (26)).
pub trait AffineNominalModel<T: Real> {
    /// `a0(t, x)`.
    fn drift(&self, t: T, x: &[T]) -> T;
    /// `b0(t, x)`, nonzero on the operating domain.
    fn gain(&self, t: T, x: &[T]) -> T;

    /// `u = b0⁻¹ (−a0 + ν)` at `(t, x)`.
    fn pre_feedback(&self, t: T, x: &[T], nu: T) -> T {
        pre_feedback(self.drift(t, x), self.gain(t, x), nu)
    }
}

/// Gain adaptation law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainAdaptation {
    /// (14): grows outside `|σ| ≤ μ`, decreases inside.
    Detector,
    /// Corollary 1: grows while `σ ≠ 0` (no decrease).
    NoDetector,
}

/// Parameters of [`AdaptiveSuperTwisting`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveSuperTwistingParams<T: Real> {
    /// `ε` in `β = 2εα`, > 0.
    pub epsilon: T,
    /// `γ1`, > 0.
    pub gamma1: T,
    /// `ω1`, > 0.
    pub omega1: T,
    /// `α_m`, > 0.
    pub alpha_min: T,
    /// `η`, > 0.
    pub eta: T,
    /// Band `μ` of the detector, ≥ 0.
    pub mu: T,
    /// `α(0)`, ≥ α_m.
    pub alpha_initial: T,
    /// Detector (14) or Corollary 1.
    pub adaptation: GainAdaptation,
    /// The sliding variable.
    pub surface: SlidingSurface<T>,
    /// Period `h` \[s\] (explicit Euler), > 0.
    pub sample_time: T,
}

impl<T: Real> AdaptiveSuperTwistingParams<T> {
    /// Seed 002's reconstructed tuning **\[R\]**: ε = 1, γ1 = 2, ω1 = 200, α_m = 0.01, η = α_m,
    /// μ = 0.7, starting at α = α_m.
    pub fn shtessel2012(sample_time: T, surface: SlidingSurface<T>) -> Self {
        AdaptiveSuperTwistingParams {
            epsilon: T::one(),
            gamma1: T::lit(2.0),
            omega1: T::lit(200.0),
            alpha_min: T::lit(0.01),
            eta: T::lit(0.01),
            mu: T::lit(0.7),
            alpha_initial: T::lit(0.01),
            adaptation: GainAdaptation::Detector,
            surface,
            sample_time,
        }
    }
}

/// `(v, α)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AdaptiveSuperTwistingState<T: Real> {
    /// `v`.
    pub integral: T,
    /// `α`.
    pub alpha: T,
}

/// Control and internals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveSuperTwistingOutput<T: Real> {
    /// `ν` \[u\] (before the pre-feedback).
    pub u: T,
    /// `σ`.
    pub sliding_variable: T,
    /// `α`.
    pub alpha: T,
    /// `β = 2εα`.
    pub beta: T,
    /// `v`.
    pub integral: T,
    /// `α'`.
    pub alpha_rate: T,
    /// 1 inside the band `|σ| ≤ μ` (detector reports sliding), 0 outside.
    pub in_band: bool,
}

impl<T: Real> Diagnostics for AdaptiveSuperTwistingOutput<T> {
    const FIELDS: &'static [Field] = &[
        Field::new("u", Quantity::Input),
        Field::new("sliding_variable", Quantity::OutputRate),
        Field::new("alpha", Quantity::Dimensionless),
        Field::new("beta", Quantity::Dimensionless),
        Field::new("integral_term", Quantity::Input),
        Field::new("alpha_rate", Quantity::Dimensionless),
        Field::new("in_band", Quantity::Dimensionless),
    ];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.u.as_f64();
        out[1] = self.sliding_variable.as_f64();
        out[2] = self.alpha.as_f64();
        out[3] = self.beta.as_f64();
        out[4] = self.integral.as_f64();
        out[5] = self.alpha_rate.as_f64();
        out[6] = if self.in_band { 1.0 } else { 0.0 };
    }
}

/// The C5 controller.
#[derive(Debug, Clone)]
pub struct AdaptiveSuperTwisting<T: Real> {
    params: AdaptiveSuperTwistingParams<T>,
    state: AdaptiveSuperTwistingState<T>,
}

impl<T: Real> AdaptiveSuperTwisting<T> {
    /// Validates the parameters.
    pub fn new(params: AdaptiveSuperTwistingParams<T>) -> Result<Self, ParamError> {
        ensure_positive("epsilon", params.epsilon)?;
        ensure_positive("gamma1", params.gamma1)?;
        ensure_positive("omega1", params.omega1)?;
        ensure_positive("alpha_min", params.alpha_min)?;
        ensure_positive("eta", params.eta)?;
        ensure_non_negative("mu", params.mu)?;
        ensure_finite("alpha_initial", params.alpha_initial)?;
        if params.alpha_initial < params.alpha_min {
            return Err(ParamError::NotGreaterThan {
                name: "alpha_initial",
                value: params.alpha_initial.as_f64(),
                other: "alpha_min",
                other_value: params.alpha_min.as_f64(),
            });
        }
        params.surface.validate()?;
        ensure_positive("sample_time", params.sample_time)?;
        let state = AdaptiveSuperTwistingState {
            integral: T::zero(),
            alpha: params.alpha_initial,
        };
        Ok(AdaptiveSuperTwisting { params, state })
    }

    /// The parameters.
    pub fn params(&self) -> &AdaptiveSuperTwistingParams<T> {
        &self.params
    }

    fn law(&self, sigma: T, v: T, alpha: T) -> AdaptiveSuperTwistingOutput<T> {
        let p = &self.params;
        let in_band = sigma.abs() <= p.mu;
        let growth = p.omega1 * (p.gamma1 * T::lit(0.5)).sqrt();
        let alpha_rate = match p.adaptation {
            _ if alpha <= p.alpha_min => p.eta,
            GainAdaptation::Detector => growth * sign(sigma.abs() - p.mu),
            GainAdaptation::NoDetector => {
                if sigma != T::zero() {
                    growth
                } else {
                    T::zero()
                }
            }
        };
        AdaptiveSuperTwistingOutput {
            u: -alpha * sig(sigma, T::lit(0.5)) + v,
            sliding_variable: sigma,
            alpha,
            beta: T::lit(2.0) * p.epsilon * alpha,
            integral: v,
            alpha_rate,
            in_band,
        }
    }
}

impl<T: Real> DiscreteBlock<T> for AdaptiveSuperTwisting<T> {
    type Input = TrackingInput<T>;
    type Output = AdaptiveSuperTwistingOutput<T>;
    type State = AdaptiveSuperTwistingState<T>;

    fn step(&mut self, input: TrackingInput<T>) -> AdaptiveSuperTwistingOutput<T> {
        let h = self.params.sample_time;
        let sigma = self.params.surface.evaluate(&input);
        let out = self.law(sigma, self.state.integral, self.state.alpha);
        self.state = AdaptiveSuperTwistingState {
            integral: self.state.integral - h * out.beta * sign(sigma),
            // The decrease stops at α_m, as in continuous time (where α' switches to η there).
            alpha: (self.state.alpha + h * out.alpha_rate).max(self.params.alpha_min),
        };
        out
    }
    fn reset(&mut self) {
        self.state = AdaptiveSuperTwistingState {
            integral: T::zero(),
            alpha: self.params.alpha_initial,
        };
    }
    fn sample_time(&self) -> T {
        self.params.sample_time
    }
    fn state(&self) -> AdaptiveSuperTwistingState<T> {
        self.state
    }
    fn set_state(&mut self, state: AdaptiveSuperTwistingState<T>) {
        self.state = state;
    }
}

impl<T: Real> ContinuousBlock<T> for AdaptiveSuperTwisting<T> {
    type Input = TrackingInput<T>;
    type Output = AdaptiveSuperTwistingOutput<T>;

    fn state_dim(&self) -> usize {
        2
    }
    fn initial_state(&self, x: &mut [T]) {
        x[0] = T::zero();
        x[1] = self.params.alpha_initial;
    }
    fn derivative(&self, _t: T, x: &[T], input: &TrackingInput<T>, dx: &mut [T]) {
        let sigma = self.params.surface.evaluate(input);
        let out = self.law(sigma, x[0], x[1]);
        dx[0] = -out.beta * sign(sigma);
        dx[1] = out.alpha_rate;
    }
    fn output(&self, _t: T, x: &[T], input: &TrackingInput<T>) -> AdaptiveSuperTwistingOutput<T> {
        self.law(self.params.surface.evaluate(input), x[0], x[1])
    }
    /// `α ≥ α_m`: the decrease (−ω1 sqrt(γ1/2)) switches to η at α_m.
    fn project(&self, x: &mut [T]) {
        x[1] = x[1].max(self.params.alpha_min);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_parameters() {
        let p = AdaptiveSuperTwistingParams::<f64>::shtessel2012(1e-3, SlidingSurface::error());
        assert!(matches!(
            AdaptiveSuperTwisting::new(AdaptiveSuperTwistingParams { omega1: -1.0, ..p }),
            Err(ParamError::NonPositive { name: "omega1", .. })
        ));
        assert!(matches!(
            AdaptiveSuperTwisting::new(AdaptiveSuperTwistingParams {
                alpha_initial: 0.001,
                ..p
            }),
            Err(ParamError::NotGreaterThan {
                name: "alpha_initial",
                ..
            })
        ));
        assert!(matches!(
            AdaptiveSuperTwisting::new(AdaptiveSuperTwistingParams { mu: f64::NAN, ..p }),
            Err(ParamError::NotFinite { name: "mu", .. })
        ));
    }

    #[test]
    fn alpha_never_falls_below_its_floor() {
        let p = AdaptiveSuperTwistingParams::<f64>::shtessel2012(1e-2, SlidingSurface::error());
        let mut a = AdaptiveSuperTwisting::new(AdaptiveSuperTwistingParams {
            alpha_initial: 0.5,
            ..p
        })
        .unwrap();
        // Inside the band the gain falls at 200/s: 2 per step of 1e-2, far past α_m = 0.01.
        for _ in 0..5 {
            a.step(TrackingInput {
                error: 0.1,
                error_rate: 0.0,
            });
            assert!(a.state().alpha >= 0.01);
        }
        assert_eq!(a.state().alpha, 0.01);
        let mut x = [0.0, -3.0];
        a.project(&mut x);
        assert_eq!(x[1], 0.01);
    }

    #[test]
    fn adaptation_law_by_hand() {
        let p = AdaptiveSuperTwistingParams::<f64>::shtessel2012(1e-3, SlidingSurface::error());
        let a = AdaptiveSuperTwisting::new(AdaptiveSuperTwistingParams {
            alpha_initial: 5.0,
            ..p
        })
        .unwrap();
        // ω1 sqrt(γ1/2) = 200: +200 outside the band, −200 inside, η at the floor.
        assert_eq!(a.law(1.0, 0.0, 5.0).alpha_rate, 200.0);
        assert_eq!(a.law(0.1, 0.0, 5.0).alpha_rate, -200.0);
        assert_eq!(a.law(0.1, 0.0, 0.01).alpha_rate, 0.01);
        assert_eq!(a.law(0.1, 0.0, 5.0).beta, 10.0);
        assert_eq!(pre_feedback(2.0, 4.0, 10.0), 2.0);
        struct Linear;
        impl AffineNominalModel<f64> for Linear {
            fn drift(&self, _t: f64, x: &[f64]) -> f64 {
                -x[0]
            }
            fn gain(&self, _t: f64, _x: &[f64]) -> f64 {
                2.0
            }
        }
        // u = (ν + x)/2.
        assert_eq!(Linear.pre_feedback(0.0, &[3.0], 1.0), 2.0);
    }
}
