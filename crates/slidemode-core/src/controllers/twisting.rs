//! Twisting controller (spec C3), seed 000 (27) "TWT", seed 003 (5).
//!
//! Law: `u = −r1 sign(e) − r2 sign(ė)`, `r1 > r2 > 0`; equivalently seed 003's
//! `u = −K (sign s + β sign ṡ)` with `r1 = K`, `r2 = β K`, `0.5 ≤ β < 1`
//! ([`TwistingParams::from_gain_and_beta`]).
//!
//! Static law: `step` evaluates it at the sample instant and holds it; the continuous form has no
//! state. Seed 000 feeds it a 1 ms backward difference of `e` as `ė`.
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `r1` | `r1` | \[u\] | > r2 |
//! | `r2` | `r2` | \[u\] | > 0 |
//! | `h` | `sample_time` | \[s\] | > 0 |
//!
//! Guarantee (Levant 1993): for `ë = c + φ u` with `|c| ≤ C`, `0 < φ_m ≤ φ ≤ φ_M`, the conditions
//! `φ_m (r1 + r2) − C > φ_M (r1 − r2) + C` and `φ_m (r1 − r2) > C` give `e = ė = 0` in finite
//! time; sampling at `h` leaves `|e| = O(h²)`, `|ė| = O(h)` (second-order real sliding).
//!
//! Reference: A. Levant, "Sliding order and sliding accuracy in sliding mode control",
//! Int. J. Control 58(6), 1993, doi:10.1080/00207179308923053.
//!
//! ```
//! use slidemode_core::controllers::{Twisting, TwistingParams, TrackingInput};
//! use slidemode_core::DiscreteBlock;
//! let mut twt = Twisting::new(TwistingParams { r1: 90.0, r2: 75.0, sample_time: 1e-3 }).unwrap();
//! let out = twt.step(TrackingInput { error: 0.3, error_rate: -1.0 });
//! assert_eq!(out.u, -90.0 + 75.0);
//! ```

use crate::controllers::TrackingInput;
use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::error::{ensure_in_range, ensure_positive, ParamError};
use crate::functions::sign;
use crate::Real;

/// Parameters of [`Twisting`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistingParams<T: Real> {
    /// Gain on `sign(e)`, `r1` \[u\], > r2.
    pub r1: T,
    /// Gain on `sign(ė)`, `r2` \[u\], > 0.
    pub r2: T,
    /// Period `h` \[s\] of `step`, > 0.
    pub sample_time: T,
}

impl<T: Real> TwistingParams<T> {
    /// Seed 003's form `K (sign s + β sign ṡ)`: `r1 = K`, `r2 = βK`; refuses β outside [0.5, 1).
    pub fn from_gain_and_beta(gain: T, beta: T, sample_time: T) -> Result<Self, ParamError> {
        ensure_positive("gain", gain)?;
        // [0.5, 1): the largest f64 below 1 as the inclusive upper end.
        ensure_in_range("beta", beta, 0.5, 1.0 - f64::EPSILON / 2.0)?;
        Ok(TwistingParams {
            r1: gain,
            r2: beta * gain,
            sample_time,
        })
    }
}

/// The control and its two relay terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistingOutput<T: Real> {
    /// Control `u` \[u\].
    pub u: T,
    /// `−r1 sign(e)` \[u\].
    pub position_term: T,
    /// `−r2 sign(ė)` \[u\].
    pub rate_term: T,
}

impl<T: Real> Diagnostics for TwistingOutput<T> {
    const FIELDS: &'static [Field] = &[
        Field::new("u", Quantity::Input),
        Field::new("position_term", Quantity::Input),
        Field::new("rate_term", Quantity::Input),
    ];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.u.as_f64();
        out[1] = self.position_term.as_f64();
        out[2] = self.rate_term.as_f64();
    }
}

/// Twisting controller (C3).
#[derive(Debug, Clone)]
pub struct Twisting<T: Real> {
    params: TwistingParams<T>,
}

impl<T: Real> Twisting<T> {
    /// Validates `r1 > r2 > 0`.
    pub fn new(params: TwistingParams<T>) -> Result<Self, ParamError> {
        ensure_positive("r2", params.r2)?;
        ensure_positive("r1", params.r1)?;
        if params.r1 <= params.r2 {
            return Err(ParamError::NotGreaterThan {
                name: "r1",
                value: params.r1.as_f64(),
                other: "r2",
                other_value: params.r2.as_f64(),
            });
        }
        ensure_positive("sample_time", params.sample_time)?;
        Ok(Twisting { params })
    }

    /// The parameters.
    pub fn params(&self) -> &TwistingParams<T> {
        &self.params
    }

    fn law(&self, input: &TrackingInput<T>) -> TwistingOutput<T> {
        let position_term = -self.params.r1 * sign(input.error);
        let rate_term = -self.params.r2 * sign(input.error_rate);
        TwistingOutput {
            u: position_term + rate_term,
            position_term,
            rate_term,
        }
    }
}

crate::block::impl_static_law!(Twisting, TrackingInput, TwistingOutput);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DiscreteBlock;

    #[test]
    fn refuses_r1_not_above_r2() {
        let e = Twisting::new(TwistingParams {
            r1: 5.0,
            r2: 5.0,
            sample_time: 1e-3,
        })
        .unwrap_err();
        assert_eq!(
            e,
            ParamError::NotGreaterThan {
                name: "r1",
                value: 5.0,
                other: "r2",
                other_value: 5.0
            }
        );
        let e = Twisting::new(TwistingParams {
            r1: 5.0,
            r2: -1.0,
            sample_time: 1e-3,
        });
        assert!(matches!(e, Err(ParamError::NonPositive { name: "r2", .. })));
    }

    #[test]
    fn beta_form_and_range() {
        let p = TwistingParams::<f64>::from_gain_and_beta(30.0, 2.0 / 3.0, 1e-3).unwrap();
        assert_eq!(p.r1, 30.0);
        assert!((p.r2 - 20.0).abs() < 1e-12);
        assert!(matches!(
            TwistingParams::from_gain_and_beta(30.0, 1.0, 1e-3),
            Err(ParamError::OutOfRange { name: "beta", .. })
        ));
        assert!(TwistingParams::from_gain_and_beta(30.0, 0.49, 1e-3).is_err());
    }

    #[test]
    fn law_is_odd() {
        let mut t = Twisting::new(TwistingParams {
            r1: 3.0,
            r2: 1.0,
            sample_time: 1e-3,
        })
        .unwrap();
        for &(e, d) in &[(1.0, 1.0), (1.0, -1.0), (-0.5, 2.0), (0.0, 1.0)] {
            let a = t
                .step(TrackingInput {
                    error: e,
                    error_rate: d,
                })
                .u;
            let b = t
                .step(TrackingInput {
                    error: -e,
                    error_rate: -d,
                })
                .u;
            assert_eq!(a, -b);
        }
    }
}
