//! The Savitzky–Golay differentiator: a least-squares polynomial over a sliding window of
//! samples, differentiated at a fixed point of the window — the linear, model-free baseline
//! that differentiation studies set against the sliding-mode differentiators.
//!
//! ```text
//! window  f_{k−m}, m = 0 … M−1, at times t_k − m h
//! fit     q(τ) = Σ_{j=0}^{p} a_j u^j,   u = (c − m)/s,  c = s = (M−1)/2   (u ∈ [−1, 1])
//!         a = argmin Σ_m (q(u_m) − f_{k−m})²  = (VᵀV)⁻¹ Vᵀ f,   V_{m,j} = u_m^j
//! output  z_i = q^(i) at the point `lag` samples before the newest,  i = 0 … n,
//!         z_i = Σ_m w_{i,m} f_{k−m}   (the weights w computed once, in f64, in `new`)
//! ```
//!
//! `q^(i)` is the i-th derivative in time, `d/dτ = (1/(s h)) d/du`. The weights are the
//! classic convolution coefficients (Savitzky & Golay 1964) for any window, degree and lag:
//! `lag = 0` evaluates at the newest sample (no delay, the real-time use; the noisiest point of
//! the window), `lag = (M−1)/2` at its centre (the original symmetric filter, delayed by
//! `(M−1)h/2`). Scaling the abscissa to [−1, 1] keeps `VᵀV` well conditioned, so the f64
//! Gaussian elimination with partial pivoting (`analysis::real_solve`) loses only a few digits (`M ≤ 256`, `p ≤ 5`).
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `M` | `window` | samples | `p + 1 … 256` |
//! | `p` | `degree` | - | `1 … 5` |
//! | `n` | `order` | - | `1 … p`: `z_0 … z_n` are reported |
//! | lag | `lag` | samples | `0 … M − 1` |
//! | `h` | `sample_time` | \[s\] | > 0 |
//!
//! Properties: exact (up to rounding) on polynomials of degree ≤ p once the window is full;
//! linear and time-invariant, so white noise of variance σ² gives `z_i` the variance
//! `σ² Σ_m w_{i,m}²` (`variance_gain`), and a signal outside the polynomial class a bias that
//! grows with the window. Before the window holds M samples it is filled with the first
//! sample, so the derivative estimates start at 0 (the start every differentiator here
//! shares).
//!
//! Reference: A. Savitzky, M. J. E. Golay, "Smoothing and differentiation of data by
//! simplified least squares procedures", Analytical Chemistry 36(8), 1964,
//! doi:10.1021/ac60214a047.
//!
//! ```
//! use slidemode_core::differentiators::{SavitzkyGolayDifferentiator, SavitzkyGolayParams};
//! use slidemode_core::DiscreteBlock;
//! // Degree 2 over 21 samples is exact on f = 3t² once the window is full: f' = 6t.
//! let mut d = SavitzkyGolayDifferentiator::new(SavitzkyGolayParams {
//!     window: 21, degree: 2, order: 2, lag: 0, sample_time: 1e-2_f64,
//! }).unwrap();
//! let mut out = d.step(0.0);
//! for k in 1..=50 { let t = k as f64 * 1e-2; out = d.step(3.0 * t * t); }
//! assert!((out.z[1] - 6.0 * 0.5).abs() < 1e-9);
//! assert!((out.z[2] - 6.0).abs() < 1e-7);
//! ```

use super::estimates::{Estimates, MAX_ESTIMATE_ORDER};
use crate::analysis::powers::{falling_factorial, powi};
use crate::analysis::real_solve;
use crate::error::{ensure_positive, ParamError};
use crate::{DiscreteBlock, Real};

/// The largest window.
pub const MAX_WINDOW: usize = 256;
/// The largest polynomial degree.
pub const MAX_DEGREE: usize = 5;

/// Parameters of [`SavitzkyGolayDifferentiator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SavitzkyGolayParams<T: Real> {
    /// `M`, the samples fitted, `degree + 1 … 256`.
    pub window: usize,
    /// `p`, the degree of the fitted polynomial, `1 … 5`.
    pub degree: usize,
    /// `n`, the highest derivative reported, `1 … degree`.
    pub order: usize,
    /// Where the fit is differentiated: samples before the newest, `0 … window − 1`.
    pub lag: usize,
    /// Period `h` \[s\], > 0.
    pub sample_time: T,
}

/// The window of samples, newest at `head`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SavitzkyGolayState<T: Real> {
    /// The last `M` samples in a ring, sample `j` at `[j / 32][j % 32]` (arrays of at most 32,
    /// which serde serializes); the newest is sample `head`.
    pub samples: [[T; 32]; MAX_WINDOW / 32],
    /// Index of the newest sample.
    pub head: usize,
    /// Whether a sample has been seen (the first fills the window).
    pub primed: bool,
}

impl<T: Real> SavitzkyGolayState<T> {
    fn empty() -> Self {
        SavitzkyGolayState {
            samples: [[T::zero(); 32]; MAX_WINDOW / 32],
            head: 0,
            primed: false,
        }
    }
    fn at(&self, j: usize) -> T {
        self.samples[j / 32][j % 32]
    }
    fn set(&mut self, j: usize, v: T) {
        self.samples[j / 32][j % 32] = v;
    }
}

/// The sliding-window polynomial differentiator.
#[derive(Debug, Clone)]
pub struct SavitzkyGolayDifferentiator<T: Real> {
    params: SavitzkyGolayParams<T>,
    /// `w[i][m]`: the weight of `f_{k−m}` in `z_i`.
    weights: [[T; MAX_WINDOW]; MAX_DEGREE + 1],
    state: SavitzkyGolayState<T>,
}

impl<T: Real> SavitzkyGolayDifferentiator<T> {
    /// Validates the parameters and computes the weights.
    pub fn new(params: SavitzkyGolayParams<T>) -> Result<Self, ParamError> {
        let SavitzkyGolayParams {
            window,
            degree,
            order,
            lag,
            sample_time,
        } = params;
        let range = |name, min: usize, max: usize, value: usize| {
            if (min..=max).contains(&value) {
                Ok(())
            } else {
                Err(ParamError::OutOfRange {
                    name,
                    min: min as f64,
                    max: max as f64,
                    value: value as f64,
                })
            }
        };
        range("degree", 1, MAX_DEGREE, degree)?;
        range("window", degree + 1, MAX_WINDOW, window)?;
        range("order", 1, degree, order)?;
        range("lag", 0, window - 1, lag)?;
        ensure_positive("sample_time", sample_time)?;
        let h = sample_time.as_f64();
        let w = weights(window, degree, order, lag, h).ok_or(ParamError::Unsupported {
            name: "window",
            value: "this window and degree",
            valid: "a window whose normal matrix is not singular in f64 (fewer samples or a lower degree)",
        })?;
        let mut weights = [[T::zero(); MAX_WINDOW]; MAX_DEGREE + 1];
        for i in 0..=order {
            for m in 0..window {
                weights[i][m] = T::lit(w[i][m]);
            }
        }
        Ok(SavitzkyGolayDifferentiator {
            params,
            weights,
            state: SavitzkyGolayState::empty(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SavitzkyGolayParams<T> {
        &self.params
    }

    /// The order n.
    pub fn order(&self) -> usize {
        self.params.order
    }

    /// `Σ_m w_{i,m}²`: the factor by which white noise's variance reaches `z_i`.
    pub fn variance_gain(&self, i: usize) -> f64 {
        self.weights[i.min(MAX_DEGREE)][..self.params.window]
            .iter()
            .map(|w| w.as_f64() * w.as_f64())
            .sum()
    }
}

/// The weights in f64: rows `i = 0 … n`, columns `m = 0 … M−1` (`None`: the normal matrix is
/// singular to working precision).
fn weights(
    window: usize,
    degree: usize,
    order: usize,
    lag: usize,
    h: f64,
) -> Option<[[f64; MAX_WINDOW]; MAX_DEGREE + 1]> {
    let p1 = degree + 1;
    let half = (window - 1) as f64 / 2.0;
    let u = |m: usize| (half - m as f64) / half;
    // Normal matrix G = VᵀV (p+1 square).
    let mut g = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
    let mut power = [0.0; 2 * MAX_DEGREE + 1];
    for m in 0..window {
        let mut x = 1.0;
        for p in power.iter_mut().take(2 * degree + 1) {
            *p += x;
            x *= u(m);
        }
    }
    for (r, row) in g.iter_mut().enumerate().take(p1) {
        for (c, v) in row.iter_mut().enumerate().take(p1) {
            *v = power[r + c];
        }
    }
    let mut flat = [0.0; (MAX_DEGREE + 1) * (MAX_DEGREE + 1)];
    // z_i = Σ_j a_j d^i/dτ^i u^j at u* = (half − lag)/half, with a = G⁻¹ Vᵀ f: z_i = cᵀ G⁻¹ Vᵀ f,
    // so with G symmetric, y = G⁻¹ c and w_{i,m} = yᵀ v_m, v_m = (1, u_m, …, u_m^p).
    let at = u(lag);
    let mut out = [[0.0; MAX_WINDOW]; MAX_DEGREE + 1];
    for (i, row) in out.iter_mut().enumerate().take(order + 1) {
        // c_j = d^i/du^i u^j at u* = j!/(j−i)! u*^(j−i), then 1/(half h)^i for d/dτ.
        let scale = 1.0 / powi(half * h, i);
        let mut y = [0.0; MAX_DEGREE + 1];
        for (j, yj) in y.iter_mut().enumerate().take(p1).skip(i) {
            *yj = falling_factorial(j, i) * powi(at, j - i) * scale;
        }
        for r in 0..p1 {
            flat[r * p1..(r + 1) * p1].copy_from_slice(&g[r][..p1]);
        }
        if !real_solve(&mut flat[..p1 * p1], &mut y[..p1], p1) {
            return None;
        }
        for (m, w) in row.iter_mut().enumerate().take(window) {
            let mut acc = 0.0;
            let mut x = 1.0;
            for yl in &y[..p1] {
                acc += yl * x;
                x *= u(m);
            }
            *w = acc;
        }
    }
    Some(out)
}

impl<T: Real> DiscreteBlock<T> for SavitzkyGolayDifferentiator<T> {
    type Input = T;
    type Output = Estimates<T>;
    type State = SavitzkyGolayState<T>;

    /// Takes `f_k` into the window and differentiates the fit through it.
    fn step(&mut self, f: T) -> Estimates<T> {
        let window = self.params.window;
        let s = &mut self.state;
        if s.primed {
            s.head = (s.head + 1) % window;
            s.set(s.head, f);
        } else {
            for j in 0..window {
                s.set(j, f);
            }
            s.head = 0;
            s.primed = true;
        }
        let mut z = [T::zero(); MAX_ESTIMATE_ORDER + 1];
        for (i, zi) in z.iter_mut().enumerate().take(self.params.order + 1) {
            let w = &self.weights[i];
            let mut acc = T::zero();
            for (m, wm) in w.iter().enumerate().take(window) {
                acc = acc + *wm * s.at((s.head + window - m) % window);
            }
            *zi = acc;
        }
        Estimates { z }
    }
    fn reset(&mut self) {
        self.state = SavitzkyGolayState::empty();
    }
    fn sample_time(&self) -> T {
        self.params.sample_time
    }
    fn state(&self) -> SavitzkyGolayState<T> {
        self.state
    }
    fn set_state(&mut self, state: SavitzkyGolayState<T>) {
        self.state = state;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(window: usize, degree: usize, order: usize, lag: usize) -> SavitzkyGolayParams<f64> {
        SavitzkyGolayParams {
            window,
            degree,
            order,
            lag,
            sample_time: 0.1,
        }
    }

    #[test]
    fn refuses_bad_parameters() {
        let err = |p| SavitzkyGolayDifferentiator::new(p).unwrap_err().name();
        assert_eq!(err(params(5, 0, 1, 0)), "degree");
        assert_eq!(err(params(5, 6, 1, 0)), "degree");
        assert_eq!(err(params(3, 3, 1, 0)), "window");
        assert_eq!(err(params(257, 2, 1, 0)), "window");
        assert_eq!(err(params(9, 2, 3, 0)), "order");
        assert_eq!(err(params(9, 2, 0, 0)), "order");
        assert_eq!(err(params(9, 2, 1, 9)), "lag");
        assert_eq!(
            err(SavitzkyGolayParams {
                sample_time: 0.0,
                ..params(9, 2, 1, 0)
            }),
            "sample_time"
        );
    }

    #[test]
    fn the_classic_five_point_coefficients() {
        // Window 5, degree 2, centre: smoothing (−3, 12, 17, 12, −3)/35 and first derivative
        // (−2, −1, 0, 1, 2)/(10 h) (Savitzky & Golay 1964, tables I and III), newest first.
        let d = SavitzkyGolayDifferentiator::new(params(5, 2, 2, 2)).unwrap();
        let smooth = [-3.0, 12.0, 17.0, 12.0, -3.0].map(|v| v / 35.0);
        let slope = [2.0, 1.0, 0.0, -1.0, -2.0].map(|v| v / (10.0 * 0.1));
        let curvature = [2.0, -1.0, -2.0, -1.0, 2.0].map(|v| v / (7.0 * 0.01));
        for m in 0..5 {
            assert!((d.weights[0][m] - smooth[m]).abs() < 1e-14, "{m}");
            assert!((d.weights[1][m] - slope[m]).abs() < 1e-13, "{m}");
            assert!((d.weights[2][m] - curvature[m]).abs() < 1e-11, "{m}");
        }
        // White noise of unit variance: Σ w² of the smoother is 17/35.
        assert!((d.variance_gain(0) - 17.0 / 35.0).abs() < 1e-14);
    }

    #[test]
    fn exact_on_polynomials_of_its_degree_at_every_lag() {
        let f = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t * t;
        for lag in [0, 7, 15] {
            let mut d = SavitzkyGolayDifferentiator::new(params(31, 3, 3, lag)).unwrap();
            let mut out = d.step(f(0.0));
            for k in 1..=40 {
                out = d.step(f(k as f64 * 0.1));
            }
            let t = (40 - lag) as f64 * 0.1;
            assert!((out.z[0] - f(t)).abs() < 1e-9, "lag {lag}");
            assert!((out.z[1] - (-2.0 + 1.5 * t * t)).abs() < 1e-9, "lag {lag}");
            assert!((out.z[2] - 3.0 * t).abs() < 1e-8, "lag {lag}");
            assert!((out.z[3] - 3.0).abs() < 1e-7, "lag {lag}");
        }
    }
}
