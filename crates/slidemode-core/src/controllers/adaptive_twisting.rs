//! C6, the adaptive twisting controller of Taleb, Levant, Plestan 2013; seed 003 (5), (6),
//! (9)–(12). Discrete by design at its period τ.
//!
//! ```text
//! u(t) = −K(t_i) (sign s(t_i) + β sign ṡ(t_i)),   t ∈ [t_i, t_{i+1})              (5)
//! variant (12): sign ṡ(t_i) → sign(s(t_i) − s(t_{i−1}))
//! detector (6): α(t_i) = +1 if |s(t_j)| ≤ μ K(t_j) τ² for every t_j ∈ [t_i − N_T τ, t_i], else −1
//! K' = −α λ K  if K > K_m;   −α λ_m  if K_mm < K ≤ K_m;   +λ  if K ≤ K_mm          (10)
//! leap (11): K(t_i) = q K(t_i⁻) when α(t_i⁻) = +1 and α(t_i) = −1
//! ```
//!
//! **\[R\]** the minus signs of (10) and the condition (9) `q > max{(1+β)/(1−β), (1+β)/β}` were
//! lost in the extraction (spec C6); `analysis::conditions::adaptive_twisting_q_condition` checks (9).
//!
//! | symbol | field | unit | constraint | seed 003 (36) |
//! |---|---|---|---|---|
//! | `τ` | `sample_time` | \[s\] | > 0 | 1 ms |
//! | `N_T` | `window` | samples | 1 … 64 | 10 |
//! | `μ` | `mu` | - | > 0 | 50 |
//! | `λ` | `lambda` | [1/s] | > 0 | 20 |
//! | `λ_m` | `lambda_m` | [u/s] | > 0 | 20 |
//! | `q` | `q` | - | > 1 | 8 |
//! | `K_m` | `k_m` | \[u\] | > K_mm | 50 |
//! | `K_mm` | `k_mm` | \[u\] | > 0 | 1 |
//! | `β` | `beta` | - | [0.5, 1) | 2/3 |
//! | `K(0)` | `k_initial` | \[u\] | > 0 | K_mm |
//!
//! K is integrated by explicit Euler at τ: `K(t_{i+1}) = K(t_i) + τ K'(t_i)`, after the leap.
//!
//! Guarantee (seed 003 Theorem 1): for `s'' = c + φ u` with bounded unknown `c`, `φ`, the gain
//! converges to a neighbourhood of the minimal twisting gain `|c|/((1−β) φ)`, its local maxima
//! stay below `q |c| / φ`, and real sliding `|s| ≤ μ K τ²` is kept most of the time.
//!
//! Reference: M. Taleb, A. Levant, F. Plestan, Control Eng. Practice 21 (2013) 727–736,
//! doi:10.1016/j.conengprac.2012.06.011.
//!
//! ```
//! use slidemode_core::controllers::{AdaptiveTwisting, AdaptiveTwistingParams, TrackingInput};
//! use slidemode_core::DiscreteBlock;
//! let mut at = AdaptiveTwisting::new(AdaptiveTwistingParams::<f64>::taleb2013(1e-3)).unwrap();
//! let out = at.step(TrackingInput { error: 0.5, error_rate: -1.0 });
//! assert!((out.u - (-1.0 * (1.0 - 2.0 / 3.0))).abs() < 1e-12); // K = K_mm = 1
//! ```

use crate::controllers::TrackingInput;
use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::error::{ensure_in_range, ensure_positive, ParamError};
use crate::functions::sign;
use crate::{DiscreteBlock, Real};

/// Longest detector window `N_T`.
pub const MAX_WINDOW: usize = 64;

/// Where the second relay's sign comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RateSignSource {
    /// `sign ṡ(t_i)` from the input's rate (5).
    Rate,
    /// `sign(s(t_i) − s(t_{i−1}))`, variant (12), needing no ṡ.
    Difference,
}

/// Parameters of [`AdaptiveTwisting`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveTwistingParams<T: Real> {
    /// Period τ \[s\], > 0.
    pub sample_time: T,
    /// Detector window `N_T` \[samples\], 1 … 64.
    pub window: usize,
    /// Detector constant μ, > 0.
    pub mu: T,
    /// λ \[1/s\], > 0.
    pub lambda: T,
    /// λ_m [u/s], > 0.
    pub lambda_m: T,
    /// Leap factor q, > 1.
    pub q: T,
    /// K_m \[u\], > K_mm.
    pub k_m: T,
    /// K_mm \[u\], > 0.
    pub k_mm: T,
    /// β in [0.5, 1).
    pub beta: T,
    /// K(0) \[u\], > 0.
    pub k_initial: T,
    /// (5) or variant (12).
    pub rate_sign: RateSignSource,
}

impl<T: Real> AdaptiveTwistingParams<T> {
    /// Seed 003's tuning (36), starting at K = K_mm.
    pub fn taleb2013(sample_time: T) -> Self {
        AdaptiveTwistingParams {
            sample_time,
            window: 10,
            mu: T::lit(50.0),
            lambda: T::lit(20.0),
            lambda_m: T::lit(20.0),
            q: T::lit(8.0),
            k_m: T::lit(50.0),
            k_mm: T::one(),
            beta: T::lit(2.0 / 3.0),
            k_initial: T::one(),
            rate_sign: RateSignSource::Rate,
        }
    }
}

/// Gain, detector memory and the previous sample.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AdaptiveTwistingState<T: Real> {
    /// `K`.
    pub gain: T,
    /// Whether `|s(t_j)| ≤ μ K(t_j) τ²` held, for the last samples (bit j = j samples ago).
    pub band_history: u64,
    /// How many samples the history holds (≤ 64).
    pub samples: u32,
    /// `α(t_{i−1})`: +1 sliding, −1 not.
    pub previous_alpha: i8,
    /// `s(t_{i−1})` (variant (12)).
    pub previous_s: T,
}

/// Control and internals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveTwistingOutput<T: Real> {
    /// `u` \[u\].
    pub u: T,
    /// `s(t_i)`.
    pub sliding_variable: T,
    /// `K(t_i)` after the leap.
    pub gain: T,
    /// `α(t_i)`: +1 when the detector reports real sliding.
    pub detector: T,
    /// Whether the leap (11) fired at this sample.
    pub leap: bool,
}

impl<T: Real> Diagnostics for AdaptiveTwistingOutput<T> {
    const FIELDS: &'static [Field] = &[
        Field::new("u", Quantity::Input),
        Field::new("sliding_variable", Quantity::Output),
        Field::new("gain", Quantity::Input),
        Field::new("detector", Quantity::Dimensionless),
        Field::new("leap", Quantity::Dimensionless),
    ];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.u.as_f64();
        out[1] = self.sliding_variable.as_f64();
        out[2] = self.gain.as_f64();
        out[3] = self.detector.as_f64();
        out[4] = if self.leap { 1.0 } else { 0.0 };
    }
}

/// The C6 controller.
#[derive(Debug, Clone)]
pub struct AdaptiveTwisting<T: Real> {
    params: AdaptiveTwistingParams<T>,
    state: AdaptiveTwistingState<T>,
}

impl<T: Real> AdaptiveTwisting<T> {
    /// Validates the parameters.
    pub fn new(params: AdaptiveTwistingParams<T>) -> Result<Self, ParamError> {
        ensure_positive("sample_time", params.sample_time)?;
        if params.window == 0 || params.window > MAX_WINDOW {
            return Err(ParamError::OutOfRange {
                name: "window",
                min: 1.0,
                max: MAX_WINDOW as f64,
                value: params.window as f64,
            });
        }
        ensure_positive("mu", params.mu)?;
        ensure_positive("lambda", params.lambda)?;
        ensure_positive("lambda_m", params.lambda_m)?;
        ensure_positive("q", params.q)?;
        if params.q <= T::one() {
            return Err(ParamError::NotGreaterThan {
                name: "q",
                value: params.q.as_f64(),
                other: "1",
                other_value: 1.0,
            });
        }
        ensure_positive("k_mm", params.k_mm)?;
        ensure_positive("k_m", params.k_m)?;
        if params.k_m <= params.k_mm {
            return Err(ParamError::NotGreaterThan {
                name: "k_m",
                value: params.k_m.as_f64(),
                other: "k_mm",
                other_value: params.k_mm.as_f64(),
            });
        }
        ensure_in_range("beta", params.beta, 0.5, 1.0 - f64::EPSILON / 2.0)?;
        ensure_positive("k_initial", params.k_initial)?;
        Ok(AdaptiveTwisting {
            state: Self::initial(&params),
            params,
        })
    }

    fn initial(p: &AdaptiveTwistingParams<T>) -> AdaptiveTwistingState<T> {
        AdaptiveTwistingState {
            gain: p.k_initial,
            band_history: 0,
            samples: 0,
            previous_alpha: -1,
            previous_s: T::zero(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &AdaptiveTwistingParams<T> {
        &self.params
    }

    /// `K'` for detector value `alpha` at gain `k`, law (10).
    fn gain_rate(&self, alpha: T, k: T) -> T {
        let p = &self.params;
        if k > p.k_m {
            -alpha * p.lambda * k
        } else if k > p.k_mm {
            -alpha * p.lambda_m
        } else {
            p.lambda
        }
    }
}

impl<T: Real> DiscreteBlock<T> for AdaptiveTwisting<T> {
    type Input = TrackingInput<T>;
    type Output = AdaptiveTwistingOutput<T>;
    type State = AdaptiveTwistingState<T>;

    fn step(&mut self, input: TrackingInput<T>) -> AdaptiveTwistingOutput<T> {
        let p = self.params;
        let st = &mut self.state;
        let s = input.error;
        // Detector (6): the band test of this sample with the gain in force, then the window.
        let tau2 = p.sample_time * p.sample_time;
        let inside = s.abs() <= p.mu * st.gain * tau2;
        st.band_history = (st.band_history << 1) | inside as u64;
        st.samples = (st.samples + 1).min(MAX_WINDOW as u32);
        let needed = (p.window + 1).min(MAX_WINDOW); // samples in [t_i − N_T τ, t_i]
        let mask = if needed == 64 {
            u64::MAX
        } else {
            (1u64 << needed) - 1
        };
        let sliding = st.samples as usize >= needed && st.band_history & mask == mask;
        let alpha: i8 = if sliding { 1 } else { -1 };
        // Leap (11) when sliding is lost.
        let leap = st.previous_alpha == 1 && alpha == -1;
        if leap {
            st.gain = p.q * st.gain;
        }
        let k = st.gain;
        let rate_sign = match p.rate_sign {
            RateSignSource::Rate => sign(input.error_rate),
            RateSignSource::Difference => {
                if st.samples > 1 {
                    sign(s - st.previous_s)
                } else {
                    T::zero()
                }
            }
        };
        let u = -k * (sign(s) + p.beta * rate_sign);
        let alpha_t = if sliding { T::one() } else { -T::one() };
        let next = k + p.sample_time * self.gain_rate(alpha_t, k);
        let st = &mut self.state;
        st.gain = next.max(T::min_positive_value());
        st.previous_alpha = alpha;
        st.previous_s = s;
        AdaptiveTwistingOutput {
            u,
            sliding_variable: s,
            gain: k,
            detector: alpha_t,
            leap,
        }
    }
    fn reset(&mut self) {
        self.state = Self::initial(&self.params);
    }
    fn sample_time(&self) -> T {
        self.params.sample_time
    }
    fn state(&self) -> AdaptiveTwistingState<T> {
        self.state
    }
    fn set_state(&mut self, state: AdaptiveTwistingState<T>) {
        self.state = state;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_parameters() {
        let p = AdaptiveTwistingParams::<f64>::taleb2013(1e-3);
        assert!(matches!(
            AdaptiveTwisting::new(AdaptiveTwistingParams { beta: 1.0, ..p }),
            Err(ParamError::OutOfRange { name: "beta", .. })
        ));
        assert!(matches!(
            AdaptiveTwisting::new(AdaptiveTwistingParams { beta: 0.4, ..p }),
            Err(ParamError::OutOfRange { name: "beta", .. })
        ));
        assert!(matches!(
            AdaptiveTwisting::new(AdaptiveTwistingParams { q: 1.0, ..p }),
            Err(ParamError::NotGreaterThan { name: "q", .. })
        ));
        assert!(matches!(
            AdaptiveTwisting::new(AdaptiveTwistingParams { window: 0, ..p }),
            Err(ParamError::OutOfRange { name: "window", .. })
        ));
        assert!(matches!(
            AdaptiveTwisting::new(AdaptiveTwistingParams { k_m: 0.5, ..p }),
            Err(ParamError::NotGreaterThan { name: "k_m", .. })
        ));
        assert!(matches!(
            AdaptiveTwisting::new(AdaptiveTwistingParams { mu: f64::NAN, ..p }),
            Err(ParamError::NotFinite { name: "mu", .. })
        ));
    }

    #[test]
    fn gain_law_branches() {
        let a = AdaptiveTwisting::new(AdaptiveTwistingParams::<f64>::taleb2013(1e-3)).unwrap();
        assert_eq!(a.gain_rate(-1.0, 100.0), 20.0 * 100.0); // not sliding, K > K_m: grows ∝ K
        assert_eq!(a.gain_rate(1.0, 100.0), -2000.0); // sliding: decreases ∝ K
        assert_eq!(a.gain_rate(1.0, 10.0), -20.0); // K_mm < K ≤ K_m: linear
        assert_eq!(a.gain_rate(1.0, 0.5), 20.0); // floor: grows
    }

    #[test]
    fn difference_variant_and_leap() {
        let mut a = AdaptiveTwisting::new(AdaptiveTwistingParams {
            rate_sign: RateSignSource::Difference,
            window: 2,
            k_initial: 10.0,
            ..AdaptiveTwistingParams::<f64>::taleb2013(1e-3)
        })
        .unwrap();
        // |s| ≤ μ K τ² = 50·10·1e-6 = 5e-4: three samples inside → sliding; then outside → leap.
        for _ in 0..3 {
            a.step(TrackingInput {
                error: 1e-5,
                error_rate: 0.0,
            });
        }
        assert_eq!(a.state().previous_alpha, 1);
        let k_before = a.state().gain;
        let out = a.step(TrackingInput {
            error: 1.0,
            error_rate: 0.0,
        });
        assert!(out.leap);
        assert!((out.gain - 8.0 * k_before).abs() < 1e-9);
        // Variant (12): the rate sign is sign(s_i − s_{i−1}) = +1 here.
        assert!((out.u + out.gain * (1.0 + 2.0 / 3.0)).abs() < 1e-9);
    }
}
