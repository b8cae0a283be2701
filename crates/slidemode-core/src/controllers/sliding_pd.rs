//! C7, the PD plus sign term of seed 000's SPDSTA (19), (20), (27).
//!
//! ```text
//! u = −(k1 e + k2 d + k3 sign(s)),   s = c1 e + c2 d
//! ```
//!
//! With `d` from the A1 differentiator (`z0'`, seed 000's convention) this is **SPDSTA**; with
//! `k3 = 0` it is **PDSTA**, which is also [`crate::controllers::Pid`] with `ki = 0` fed by A1.
//! Seed 000's numeric laws put the sign on `e` only, `−J(60 e + 20 sign e + 49 d)`: `c1 = 1,
//! c2 = 0`. The premultiplication by `J` or `M(q)` is the loop's input gain.
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `k1` | `kp` | [u/e] | ≥ 0 |
//! | `k2` | `kd` | [u s/e] | ≥ 0 |
//! | `k3` | `k_sign` | \[u\] | ≥ 0 |
//! | `c1, c2` | `surface` | - | finite, not both zero |
//! | `h` | `sample_time` | \[s\] | > 0 |
//!
//! Static law (no state); `step` evaluates it at the sample instant and holds it.
//!
//! Guarantee (seed 000 §3): with the gain conditions of its Lyapunov/Riccati certificates, the
//! sign term rejects a matched bounded disturbance `|η| < k3` that PD alone only attenuates.
//!
//! Reference: I. Salgado et al., ISA Trans. 53 (2014), doi:10.1016/j.isatra.2014.04.003.
//!
//! ```
//! use slidemode_core::controllers::{SlidingPd, SlidingPdParams, SlidingSurface, TrackingInput};
//! use slidemode_core::DiscreteBlock;
//! // seed 000 (43): 60 e + 20 sign e + 49 d
//! let mut c = SlidingPd::new(SlidingPdParams { kp: 60.0_f64, kd: 49.0, k_sign: 20.0, surface: SlidingSurface::error(), sample_time: 1e-3 }).unwrap();
//! let out = c.step(TrackingInput { error: 0.1, error_rate: -0.2 });
//! assert!((out.u - -(6.0 + 20.0 - 9.8)).abs() < 1e-12);
//! ```

use crate::controllers::{SlidingSurface, TrackingInput};
use crate::diagnostics::{Diagnostics, Field, Quantity};
use crate::error::{ensure_non_negative, ensure_positive, ParamError};
use crate::functions::sign;
use crate::Real;

/// Parameters of [`SlidingPd`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingPdParams<T: Real> {
    /// `k1`, ≥ 0.
    pub kp: T,
    /// `k2`, ≥ 0.
    pub kd: T,
    /// `k3`, ≥ 0.
    pub k_sign: T,
    /// `s = c1 e + c2 d`.
    pub surface: SlidingSurface<T>,
    /// Period `h` \[s\], > 0.
    pub sample_time: T,
}

/// Control and its terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingPdOutput<T: Real> {
    /// `u` \[u\].
    pub u: T,
    /// `−k1 e − k2 d` \[u\].
    pub pd_term: T,
    /// `−k3 sign(s)` \[u\].
    pub sign_term: T,
    /// `s`.
    pub sliding_variable: T,
}

impl<T: Real> Diagnostics for SlidingPdOutput<T> {
    const FIELDS: &'static [Field] = &[
        Field::new("u", Quantity::Input),
        Field::new("pd_term", Quantity::Input),
        Field::new("sign_term", Quantity::Input),
        Field::new("sliding_variable", Quantity::Output),
    ];
    fn write(&self, out: &mut [f64]) {
        out[0] = self.u.as_f64();
        out[1] = self.pd_term.as_f64();
        out[2] = self.sign_term.as_f64();
        out[3] = self.sliding_variable.as_f64();
    }
}

/// The C7 law.
#[derive(Debug, Clone)]
pub struct SlidingPd<T: Real> {
    params: SlidingPdParams<T>,
}

impl<T: Real> SlidingPd<T> {
    /// Validates the parameters.
    pub fn new(params: SlidingPdParams<T>) -> Result<Self, ParamError> {
        ensure_non_negative("kp", params.kp)?;
        ensure_non_negative("kd", params.kd)?;
        ensure_non_negative("k_sign", params.k_sign)?;
        params.surface.validate()?;
        ensure_positive("sample_time", params.sample_time)?;
        Ok(SlidingPd { params })
    }

    /// The parameters.
    pub fn params(&self) -> &SlidingPdParams<T> {
        &self.params
    }

    fn law(&self, input: &TrackingInput<T>) -> SlidingPdOutput<T> {
        let p = &self.params;
        let pd_term = -(p.kp * input.error + p.kd * input.error_rate);
        let s = p.surface.evaluate(input);
        let sign_term = -p.k_sign * sign(s);
        SlidingPdOutput {
            u: pd_term + sign_term,
            pd_term,
            sign_term,
            sliding_variable: s,
        }
    }
}

crate::block::impl_static_law!(SlidingPd, TrackingInput, SlidingPdOutput);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_parameters() {
        let p = SlidingPdParams {
            kp: 1.0_f64,
            kd: 1.0,
            k_sign: 1.0,
            surface: SlidingSurface::error(),
            sample_time: 1e-3,
        };
        assert!(matches!(
            SlidingPd::new(SlidingPdParams { k_sign: -1.0, ..p }),
            Err(ParamError::Negative { name: "k_sign", .. })
        ));
        assert!(matches!(
            SlidingPd::new(SlidingPdParams { kd: f64::NAN, ..p }),
            Err(ParamError::NotFinite { name: "kd", .. })
        ));
    }
}
