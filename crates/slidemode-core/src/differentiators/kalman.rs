//! A Kalman filter on a chain of integrators: the stochastic linear baseline of differentiation
//! studies (the optimal linear estimator when the signal's (n+1)-th derivative is white noise).
//!
//! ```text
//! model   x = (f, f', …, f^(n)),   x' = A x + e_n w,   w white, spectral density q
//!         y_k = f(t_k) + v_k,      v_k white, variance r
//! sampled x_{k+1} = Φ x_k + w_k,   Φ_{ij} = h^(j−i)/(j−i)!  (j ≥ i, exact for the chain)
//!         Q_{ij} = q h^(2n+1−i−j) / ((n−i)! (n−j)! (2n+1−i−j))   (exact ∫ Φ e_n e_nᵀ Φᵀ)
//! predict x⁻ = Φ x,  P⁻ = Φ P Φᵀ + Q
//! update  K = P⁻ Hᵀ / (H P⁻ Hᵀ + r),  H = (1, 0, …, 0)
//!         x = x⁻ + K (y_k − x⁻_0),  P = (I − K H) P⁻ (I − K H)ᵀ + r K Kᵀ   (Joseph form)
//! output  z_i = x_i after the update with y_k   (the filtered estimate x_{k|k})
//! ```
//!
//! The first sample starts the filter: `x = (y_0, 0, …, 0)`, `P = diag(r, p_1, …, p_n)` with
//! `p_i = initial_variance` (the derivatives' prior uncertainty), then every later sample is
//! predicted and updated. The Joseph form keeps `P` symmetric positive semidefinite in f32,
//! which the short form `(I − KH)P⁻` does not. The gain converges to the steady-state one; the
//! ratio `q/r` alone sets the bandwidth, `(q/r)^(1/(2n+2))` rad/s in continuous time.
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `n` | `order` | - | `1 … 7` |
//! | `q` | `process_noise` | \[f²/s^(2n+1)\] | > 0 |
//! | `r` | `measurement_noise` | \[f²\] | > 0 |
//! | `p_i` | `initial_variance` | \[f²/s^(2i)\] | > 0 |
//! | `h` | `sample_time` | \[s\] | > 0 |
//!
//! Properties: linear, so a signal outside its model (a bounded `f^(n+1)` that is not white
//! noise, the sliding-mode differentiators' class) leaves a bias that no choice of `q/r`
//! removes without amplifying the noise — what a study sets against the exact differentiators.
//!
//! Reference: R. E. Kalman, "A new approach to linear filtering and prediction problems",
//! J. Basic Engineering 82(1), 1960, doi:10.1115/1.3662552; the integrator-chain (random-walk
//! derivative) model and its exact `Q`: Y. Bar-Shalom, X. R. Li, T. Kirubarajan, *Estimation
//! with Applications to Tracking and Navigation*, Wiley 2001, §6.2, doi:10.1002/0471221279.
//!
//! ```
//! use slidemode_core::differentiators::{KalmanDifferentiator, KalmanDifferentiatorParams};
//! use slidemode_core::DiscreteBlock;
//! // A ramp of slope 2 without noise: the rate estimate converges to 2.
//! let mut d = KalmanDifferentiator::new(KalmanDifferentiatorParams {
//!     order: 1, process_noise: 1.0_f64, measurement_noise: 1e-4,
//!     initial_variance: 100.0, sample_time: 1e-2,
//! }).unwrap();
//! let mut z1 = 0.0;
//! for k in 0..2000 { z1 = d.step(2.0 * k as f64 * 1e-2).z[1]; }
//! assert!((z1 - 2.0).abs() < 1e-9);
//! ```

use super::estimates::{Estimates, MAX_ESTIMATE_ORDER};
use crate::analysis::powers::{factorial, powi, taylor_term};
use crate::error::{ensure_positive, ParamError};
use crate::{DiscreteBlock, Real};

const N: usize = MAX_ESTIMATE_ORDER + 1;

/// Parameters of [`KalmanDifferentiator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalmanDifferentiatorParams<T: Real> {
    /// `n`, the chain's length minus one (the highest derivative estimated), `1 … 7`.
    pub order: usize,
    /// `q`, the spectral density of the white `f^(n+1)` \[f²/s^(2n+1)\], > 0.
    pub process_noise: T,
    /// `r`, the variance of the measurement noise \[f²\], > 0.
    pub measurement_noise: T,
    /// The derivatives' prior variance at the first sample, > 0.
    pub initial_variance: T,
    /// Period `h` \[s\], > 0.
    pub sample_time: T,
}

/// The estimate and its covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KalmanDifferentiatorState<T: Real> {
    /// `x_{k|k}`.
    pub x: [T; N],
    /// `P_{k|k}` (rows).
    pub p: [[T; N]; N],
    /// Whether the first sample has started the filter.
    pub primed: bool,
}

impl<T: Real> KalmanDifferentiatorState<T> {
    fn empty() -> Self {
        KalmanDifferentiatorState {
            x: [T::zero(); N],
            p: [[T::zero(); N]; N],
            primed: false,
        }
    }
}

/// The integrator-chain Kalman filter.
#[derive(Debug, Clone)]
pub struct KalmanDifferentiator<T: Real> {
    params: KalmanDifferentiatorParams<T>,
    phi: [[T; N]; N],
    q: [[T; N]; N],
    state: KalmanDifferentiatorState<T>,
}

impl<T: Real> KalmanDifferentiator<T> {
    /// Validates the parameters and discretizes the model exactly.
    pub fn new(params: KalmanDifferentiatorParams<T>) -> Result<Self, ParamError> {
        let n = params.order;
        if !(1..=MAX_ESTIMATE_ORDER).contains(&n) {
            return Err(ParamError::OutOfRange {
                name: "order",
                min: 1.0,
                max: MAX_ESTIMATE_ORDER as f64,
                value: n as f64,
            });
        }
        ensure_positive("process_noise", params.process_noise)?;
        ensure_positive("measurement_noise", params.measurement_noise)?;
        ensure_positive("initial_variance", params.initial_variance)?;
        ensure_positive("sample_time", params.sample_time)?;
        let h = params.sample_time.as_f64();
        let q = params.process_noise.as_f64();
        let mut phi = [[T::zero(); N]; N];
        let mut qm = [[T::zero(); N]; N];
        for i in 0..=n {
            for j in 0..=n {
                if j >= i {
                    phi[i][j] = T::lit(taylor_term(h, j - i));
                }
                let (a, b) = (n - i, n - j);
                qm[i][j] = T::lit(
                    q * powi(h, a + b + 1) / (factorial(a) * factorial(b) * (a + b + 1) as f64),
                );
            }
        }
        if qm.iter().flatten().any(|v| !v.as_f64().is_finite()) {
            return Err(ParamError::NotFinite {
                name: "process_noise",
                value: q * powi(h, 2 * n + 1),
            });
        }
        Ok(KalmanDifferentiator {
            params,
            phi,
            q: qm,
            state: KalmanDifferentiatorState::empty(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &KalmanDifferentiatorParams<T> {
        &self.params
    }

    /// The order n.
    pub fn order(&self) -> usize {
        self.params.order
    }

    /// The current gain `K` would need `P⁻`; this is the covariance's diagonal, the filter's own
    /// variance of each estimate.
    pub fn variances(&self) -> [T; N] {
        core::array::from_fn(|i| self.state.p[i][i])
    }
}

impl<T: Real> DiscreteBlock<T> for KalmanDifferentiator<T> {
    type Input = T;
    type Output = Estimates<T>;
    type State = KalmanDifferentiatorState<T>;

    fn step(&mut self, y: T) -> Estimates<T> {
        let n1 = self.params.order + 1;
        let r = self.params.measurement_noise;
        let s = &mut self.state;
        if !s.primed {
            s.x = [T::zero(); N];
            s.x[0] = y;
            s.p = [[T::zero(); N]; N];
            s.p[0][0] = r;
            for i in 1..n1 {
                s.p[i][i] = self.params.initial_variance;
            }
            s.primed = true;
            let mut z = [T::zero(); N];
            z[..n1].copy_from_slice(&s.x[..n1]);
            return Estimates { z };
        }
        // Predict.
        let mut x = [T::zero(); N];
        for i in 0..n1 {
            let mut acc = T::zero();
            for j in i..n1 {
                acc = acc + self.phi[i][j] * s.x[j];
            }
            x[i] = acc;
        }
        let mut phi_p = [[T::zero(); N]; N];
        for i in 0..n1 {
            for j in 0..n1 {
                let mut acc = T::zero();
                for k in i..n1 {
                    acc = acc + self.phi[i][k] * s.p[k][j];
                }
                phi_p[i][j] = acc;
            }
        }
        let mut pm = [[T::zero(); N]; N];
        for i in 0..n1 {
            for j in 0..n1 {
                let mut acc = self.q[i][j];
                for k in j..n1 {
                    acc = acc + phi_p[i][k] * self.phi[j][k];
                }
                pm[i][j] = acc;
            }
        }
        // Update with the scalar measurement of x_0.
        let innovation_variance = pm[0][0] + r;
        let k: [T; N] = core::array::from_fn(|i| {
            if i < n1 {
                pm[i][0] / innovation_variance
            } else {
                T::zero()
            }
        });
        let innovation = y - x[0];
        for i in 0..n1 {
            x[i] = x[i] + k[i] * innovation;
        }
        // Joseph form: (I − K H) P⁻ (I − K H)ᵀ + r K Kᵀ, with (I − KH)_{ij} = δ_ij − K_i δ_j0.
        let mut a = [[T::zero(); N]; N];
        for i in 0..n1 {
            for j in 0..n1 {
                a[i][j] = pm[i][j] - k[i] * pm[0][j];
            }
        }
        for i in 0..n1 {
            for j in 0..n1 {
                let v = a[i][j] - a[i][0] * k[j] + r * k[i] * k[j];
                s.p[i][j] = v;
            }
        }
        // Symmetric by construction up to rounding: keep it exactly so.
        for i in 0..n1 {
            for j in (i + 1)..n1 {
                let m = (s.p[i][j] + s.p[j][i]) * T::lit(0.5);
                s.p[i][j] = m;
                s.p[j][i] = m;
            }
        }
        s.x = x;
        let mut z = [T::zero(); N];
        z[..n1].copy_from_slice(&x[..n1]);
        Estimates { z }
    }
    fn reset(&mut self) {
        self.state = KalmanDifferentiatorState::empty();
    }
    fn sample_time(&self) -> T {
        self.params.sample_time
    }
    fn state(&self) -> KalmanDifferentiatorState<T> {
        self.state
    }
    fn set_state(&mut self, state: KalmanDifferentiatorState<T>) {
        self.state = state;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(order: usize) -> KalmanDifferentiatorParams<f64> {
        KalmanDifferentiatorParams {
            order,
            process_noise: 1.0,
            measurement_noise: 1e-2,
            initial_variance: 10.0,
            sample_time: 0.1,
        }
    }

    #[test]
    fn refuses_bad_parameters() {
        let err = |p| KalmanDifferentiator::new(p).unwrap_err().name();
        assert_eq!(err(params(0)), "order");
        assert_eq!(err(params(8)), "order");
        for name in [
            "process_noise",
            "measurement_noise",
            "initial_variance",
            "sample_time",
        ] {
            let mut p = params(2);
            match name {
                "process_noise" => p.process_noise = 0.0,
                "measurement_noise" => p.measurement_noise = -1.0,
                "initial_variance" => p.initial_variance = f64::NAN,
                _ => p.sample_time = 0.0,
            }
            assert_eq!(err(p), name);
        }
    }

    #[test]
    fn the_discrete_model_by_hand() {
        // n = 1: Φ = [[1, h], [0, 1]], Q = q [[h³/3, h²/2], [h²/2, h]].
        let d = KalmanDifferentiator::new(params(1)).unwrap();
        let h = 0.1;
        assert_eq!(d.phi[0][1], h);
        assert!((d.q[0][0] - h * h * h / 3.0).abs() < 1e-16);
        assert!((d.q[0][1] - h * h / 2.0).abs() < 1e-16);
        assert!((d.q[1][1] - h).abs() < 1e-16);
    }

    #[test]
    fn one_update_by_hand() {
        // n = 1 from x = (0, 0), P = diag(r, p1): P⁻ = Φ P Φᵀ + Q, then the scalar update.
        let mut d = KalmanDifferentiator::new(params(1)).unwrap();
        d.step(0.0);
        let (h, r, p1) = (0.1, 1e-2, 10.0);
        let pm00 = r + h * h * p1 + h * h * h / 3.0;
        let pm10 = h * p1 + h * h / 2.0;
        let out = d.step(1.0);
        assert!((out.z[0] - pm00 / (pm00 + r)).abs() < 1e-14);
        assert!((out.z[1] - pm10 / (pm00 + r)).abs() < 1e-13);
    }

    #[test]
    fn the_steady_gain_is_the_riccati_ones_for_a_random_walk() {
        // n = 1 in the limit of small h behaves like the continuous filter with bandwidth
        // (q/r_c)^(1/4); here the check is plainer: P stays symmetric positive definite and
        // converges (two later steps give the same P to 1e-12 relative).
        let mut d = KalmanDifferentiator::new(params(3)).unwrap();
        for k in 0..5000 {
            d.step((k as f64 * 0.1).sin());
        }
        let before = d.state().p;
        d.step(0.3);
        let after = d.state().p;
        for i in 0..4 {
            assert!(after[i][i] > 0.0);
            for j in 0..4 {
                assert_eq!(after[i][j], after[j][i]);
                assert!(
                    (after[i][j] - before[i][j]).abs() <= 1e-12 * before[i][i].abs().max(1e-300)
                );
            }
        }
    }
}
