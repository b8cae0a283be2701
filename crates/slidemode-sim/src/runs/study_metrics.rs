//! The metrics of a differentiation study (`metrics.json`): per differentiator and derivative
//! order, the criteria of differentiation studies, and the running sums they come from.

use std::collections::BTreeMap;

use serde::Serialize;

/// Error of one estimate over the window: the criteria of differentiation studies (the L∞
/// and L2 norms of the error, its mean and variance), the convergence time to a band and, for
/// a sinusoid, the total harmonic distortion of the estimate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EstimateError {
    /// `max |ẑ − f^(i)|`: the L∞ norm.
    pub max_abs_error: f64,
    /// `sqrt(mean (ẑ − f^(i))²)`.
    pub rms_error: f64,
    /// `mean (ẑ − f^(i))`.
    pub mean_error: f64,
    /// `sqrt(Σ (ẑ − f^(i))² τ)` over the judged instants (τ: `dt`, or the block's period):
    /// the L2 norm of the error over the window.
    pub l2_error: f64,
    /// `mean e² − (mean e)²`: the error's variance over the window.
    pub error_variance: f64,
    /// With `metrics.convergence_band`: the first instant after which `|ẑ − f^(i)|` stays
    /// within the order's band up to the window's end, when that is no later than the window's
    /// start (`null`: the error leaves the band inside the window).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub convergence_time: Option<Option<f64>>,
    /// With `metrics.fundamental = ω`: `sqrt(Σ_{k=2}^{K} c_k²) / c_1`, `c_k` the amplitude of
    /// the estimate's k-th harmonic over the window's whole periods (Hann-windowed, so the
    /// window's misfit with the sample instants does not leak into the harmonics),
    /// `K = min(20, ⌊π/(ωτ)⌋)` (`null` when K < 2: the sampling holds no second harmonic).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thd: Option<Option<f64>>,
    /// With `metrics.fundamental`: THD plus noise, the rms of the estimate's residual from its
    /// least-squares fit by a constant and the fundamental, over the fit's rms, over the same
    /// whole periods: every harmonic, the noise and the discretization chattering up to the
    /// sampling's Nyquist.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thd_n: Option<Option<f64>>,
}

/// The highest harmonic counted in `thd`.
pub(crate) const MAX_HARMONIC: usize = 20;

/// The running sums of one estimate.
#[derive(Debug, Clone)]
pub(crate) struct Accumulator {
    pub(crate) sum: f64,
    pub(crate) squares: f64,
    pub(crate) max: f64,
    pub(crate) count: u64,
    /// Whether the error is inside its band since `since` (judged up to the window's end).
    pub(crate) since: Option<f64>,
    /// `(Σ w ẑ cos kθ, Σ w ẑ sin kθ)`, `k = 1 … harmonics`, `w` the Hann window.
    pub(crate) harmonics: Vec<(f64, f64)>,
    /// The normal equations of the fit `ẑ ≈ β_0 + β_1 cos θ + β_2 sin θ` (`gram`, lower
    /// triangle) with `Σ ẑ x` and `Σ ẑ²`, over the whole periods (for `thd_n`).
    pub(crate) gram: [f64; 6],
    pub(crate) projections: [f64; 3],
    pub(crate) squares_in_periods: f64,
}

impl Accumulator {
    /// THD plus noise from the fit's normal equations (`None`: no fundamental in the estimate).
    pub(crate) fn thd_n(&self) -> Option<f64> {
        let [g00, g10, g11, g20, g21, g22] = self.gram;
        let mut m = [g00, g10, g20, g10, g11, g21, g20, g21, g22];
        let mut beta = self.projections;
        if !slidemode_core::analysis::real_solve(&mut m, &mut beta, 3) {
            return None;
        }
        let fitted: f64 = beta.iter().zip(&self.projections).map(|(b, p)| b * p).sum();
        let n = g00;
        let residual = (self.squares_in_periods - fitted).max(0.0) / n;
        let fundamental = 0.5 * (beta[1] * beta[1] + beta[2] * beta[2]);
        (fundamental > 0.0).then(|| (residual / fundamental).sqrt())
    }
}

/// One differentiator's errors, per derivative order (`d0` = the signal itself, `d1`, ...).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DifferentiatorMetrics {
    /// The scenario label.
    pub label: String,
    /// Continuous or its sample time \[s\].
    pub sample_time: Option<f64>,
    /// Per order `d<i>`.
    pub orders: BTreeMap<String, EstimateError>,
}

/// `metrics.json` of a differentiation study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DifferentiationMetrics {
    /// Scenario name.
    pub scenario: String,
    /// `[start, end]` \[s\].
    pub window: [f64; 2],
    /// In scenario order.
    pub differentiators: Vec<DifferentiatorMetrics>,
    /// Integration steps taken.
    pub steps: u64,
}
