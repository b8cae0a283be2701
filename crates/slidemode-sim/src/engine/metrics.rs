//! Metrics of spec §E on the tracking error `e(t)` and the applied input `u(t)`, over a window.
//!
//! Samples are taken at every integration step `t_k = k·dt` inside the window (not the
//! decimated record) and accumulated online: memory does not grow with the duration. Integrals
//! use the trapezoidal rule on one-sided limits: over a step `[t_k, t_k+1]` the rule reads
//! `v(t_k⁺)`, the value after that instant's discrete updates, and `v(t_k+1⁻)`, the value just
//! before the next ones (the loop evaluates it at steps where a sensor, derivative source or
//! controller samples). For a zero-order-held signal the two are equal and the rule is the
//! exact left sum; for a continuous one it is the ordinary trapezoid; for a mix (a PD on a
//! held derivative estimate) it is exact on the held part. (A rate limiter's updates, at every
//! step and of size at most `rate·dt`, count as continuous.)
//!
//! | metric | definition |
//! |---|---|
//! | `ame` | `max |e|` |
//! | `mean` | `ē = (1/n) Σ e_i` |
//! | `mse` | seed 004's MSE, `(1/n) Σ (e_i − ē)²` (a variance: MSE ≈ SD²) |
//! | `sd` | `sqrt(mse)` |
//! | `rms` | `sqrt((1/n) Σ e_i²)` |
//! | `iae`, `ise`, `itae` | `∫|e| dt`, `∫e² dt`, `∫ t |e| dt` (absolute time t) |
//! | `time_to_band` | first `t` with `|e| < band` (null: never) |
//! | `settling_time` | first `t` after which `|e| < band` holds to the end (null: not settled) |
//! | `steady_state_mean_abs`, `steady_state_max_abs` | mean and max `|e|` over the final window |
//! | `overshoot` | from the step the reference asks at the window start, `Δ = r(t0) − y_m(t0) = −e(t0)`: `max(0, max_t sign(Δ)(y_m(t) − r(t)))`, how far the output crosses past the reference (python-control's `step_info` reading, in output units); 0 when there is no step, i.e. `|Δ| ≤ band` (`Δ = 0` without a band), so a start a hair off the reference does not count its ripple as overshoot. For a tracking (non-step) reference it is how far the output crosses past the moving reference after closing the initial gap |
//! | `energy` | `∫ u² dt` |
//! | `peak` | `max |u|` |
//! | `total_variation_per_second` | `Σ |u_{k+1} − u_k| / window length` (chattering index) |
//! | `high_frequency_power_share` | share of u's power (mean removed) above `chattering_cutoff`, from a fixed-size periodogram ([`crate::engine::chattering`]) |
//! | `step_info` (per output) | python-control's `step_info` of the plant output for a set-point reference ([`StepInfo`]): `step`, `rise_time` (10 → 90 %), `peak`, `peak_time`, `overshoot` \[%\], `settling_time` within `settling_band` = 2 % of the step; null for a reference that varies over the window |
//! | `units` | the unit of every number, by its `output.<channel>.<metric>` name |

use serde::Serialize;

use crate::engine::chattering::HighFrequencyShare;

/// Settings resolved from `[metrics]`.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsSettings {
    /// `[start, end]` \[s\].
    pub window: [f64; 2],
    /// Band for time-to-band and settling [output unit].
    pub band: Option<f64>,
    /// Final window length \[s\].
    pub final_window: f64,
    /// Chattering cutoff \[Hz\].
    pub chattering_cutoff: Option<f64>,
}

/// Error metrics of one output channel.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct ErrorMetrics {
    /// `max |e|`.
    pub ame: f64,
    /// Mean error.
    pub mean: f64,
    /// Variance of e (seed 004's MSE).
    pub mse: f64,
    /// Standard deviation of e.
    pub sd: f64,
    /// Root mean square.
    pub rms: f64,
    /// `∫|e| dt`.
    pub iae: f64,
    /// `∫e² dt`.
    pub ise: f64,
    /// `∫t|e| dt`.
    pub itae: f64,
    /// First time inside the band.
    pub time_to_band: Option<f64>,
    /// Time from which the error stays inside the band.
    pub settling_time: Option<f64>,
    /// Mean `|e|` over the final window.
    pub steady_state_mean_abs: f64,
    /// Max `|e|` over the final window.
    pub steady_state_max_abs: f64,
    /// Crossing past the reference after closing the initial step, in output units (0 without
    /// a step).
    pub overshoot: f64,
}

/// Input metrics of one input channel.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct ControlMetrics {
    /// `∫u² dt`.
    pub energy: f64,
    /// `max |u|`.
    pub peak: f64,
    /// Total variation per second.
    pub total_variation_per_second: f64,
    /// Power share above the cutoff (only with `chattering_cutoff`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub high_frequency_power_share: Option<f64>,
}

impl ErrorMetrics {
    /// Every metric with its `metrics.json` name, in its order (`None`: not reached).
    pub fn cells(&self) -> [(&'static str, Option<f64>); 13] {
        [
            ("ame", Some(self.ame)),
            ("mean", Some(self.mean)),
            ("mse", Some(self.mse)),
            ("sd", Some(self.sd)),
            ("rms", Some(self.rms)),
            ("iae", Some(self.iae)),
            ("ise", Some(self.ise)),
            ("itae", Some(self.itae)),
            ("time_to_band", self.time_to_band),
            ("settling_time", self.settling_time),
            ("steady_state_mean_abs", Some(self.steady_state_mean_abs)),
            ("steady_state_max_abs", Some(self.steady_state_max_abs)),
            ("overshoot", Some(self.overshoot)),
        ]
    }
}

impl ControlMetrics {
    /// Every metric with its `metrics.json` name, in its order (`None`: not computed).
    pub fn cells(&self) -> [(&'static str, Option<f64>); 4] {
        [
            ("energy", Some(self.energy)),
            ("peak", Some(self.peak)),
            (
                "total_variation_per_second",
                Some(self.total_variation_per_second),
            ),
            (
                "high_frequency_power_share",
                self.high_frequency_power_share,
            ),
        ]
    }
}

/// Online accumulation of one channel's error metrics: O(1) memory whatever the duration.
///
/// Every metric but the variance is the same sum, in the same order, as a pass over the stored
/// samples would make (bit-identical to it). The variance uses Welford's update (a two-pass
/// variance would need the samples): it agrees with the two-pass value to rounding.
#[derive(Debug, Clone)]
pub struct ErrorAccumulator {
    band: Option<f64>,
    final_start: f64,
    n: u64,
    sum: f64,
    sum_sq: f64,
    welford_mean: f64,
    welford_m2: f64,
    ame: f64,
    iae: f64,
    ise: f64,
    itae: f64,
    previous: Option<(f64, f64)>,
    was_outside: bool,
    time_to_band: Option<f64>,
    settling_time: Option<f64>,
    tail_n: u64,
    tail_sum: f64,
    tail_max: f64,
    initial_sign: f64,
    overshoot: f64,
}

impl ErrorAccumulator {
    /// For the window and band of `settings`.
    pub fn new(settings: &MetricsSettings) -> Self {
        ErrorAccumulator {
            band: settings.band,
            final_start: settings.window[1] - settings.final_window,
            n: 0,
            sum: -0.0,
            sum_sq: -0.0,
            welford_mean: 0.0,
            welford_m2: 0.0,
            ame: 0.0,
            iae: -0.0,
            ise: -0.0,
            itae: -0.0,
            previous: None,
            was_outside: false,
            time_to_band: None,
            settling_time: None,
            tail_n: 0,
            tail_sum: -0.0,
            tail_max: 0.0,
            initial_sign: 0.0,
            overshoot: 0.0,
        }
    }

    /// Adds the sample `e` at time `t` (times increasing).
    #[inline]
    pub fn push(&mut self, t: f64, e: f64) {
        self.push_held(t, e, e);
    }

    /// Adds the sample at `t` of a signal that may jump there (a sample instant of a held
    /// part): `before` is its left limit `e(t⁻)`, `e` its value `e(t⁺)` after the update. The
    /// integrals over the last step end on `before`; every pointwise metric reads `e`.
    #[inline]
    pub fn push_held(&mut self, t: f64, before: f64, e: f64) {
        let a = e.abs();
        if self.n == 0 {
            // The step the reference asks at the window start is Δ = r − y_m = −e: none when
            // the output starts inside the band (or exactly on the reference without one).
            let no_step = self.band.map_or(e == 0.0, |b| a <= b);
            self.initial_sign = if no_step {
                0.0
            } else {
                slidemode_core::functions::sign(e)
            };
        }
        self.n += 1;
        self.sum += e;
        self.sum_sq += e * e;
        let delta = e - self.welford_mean;
        self.welford_mean += delta / self.n as f64;
        self.welford_m2 += delta * (e - self.welford_mean);
        self.ame = self.ame.max(a);
        if let Some((t0, e0)) = self.previous {
            let dt = t - t0;
            let b = before.abs();
            self.iae += 0.5 * (b + e0.abs()) * dt;
            self.ise += 0.5 * (before * before + e0 * e0) * dt;
            self.itae += 0.5 * (t * b + t0 * e0.abs()) * dt;
        }
        self.previous = Some((t, e));
        if let Some(band) = self.band {
            if self.time_to_band.is_none() && a < band {
                self.time_to_band = Some(t);
            }
            if a >= band {
                self.settling_time = None;
            } else if self.settling_time.is_none() && (self.n == 1 || self.was_outside) {
                self.settling_time = Some(t);
            }
            self.was_outside = a >= band;
        }
        if t >= self.final_start {
            self.tail_n += 1;
            self.tail_sum += a;
            self.tail_max = self.tail_max.max(a);
        }
        self.overshoot = self.overshoot.max(-self.initial_sign * e);
    }

    /// The metrics of the samples pushed so far (at least one).
    pub fn finish(&self) -> ErrorMetrics {
        let n = self.n as f64;
        let mse = self.welford_m2 / n;
        ErrorMetrics {
            ame: self.ame,
            mean: self.sum / n,
            mse,
            sd: mse.sqrt(),
            rms: (self.sum_sq / n).sqrt(),
            iae: self.iae,
            ise: self.ise,
            itae: self.itae,
            time_to_band: self.time_to_band,
            settling_time: self.settling_time,
            steady_state_mean_abs: self.tail_sum / self.tail_n.max(1) as f64,
            steady_state_max_abs: self.tail_max,
            overshoot: self.overshoot,
        }
    }
}

/// Online accumulation of one input channel's metrics; the chattering share comes from the
/// bounded-memory spectral estimate of [`crate::engine::chattering`].
#[derive(Debug, Clone)]
pub struct ControlAccumulator {
    energy: f64,
    peak: f64,
    variation: f64,
    first_time: Option<f64>,
    previous: Option<(f64, f64)>,
    spectrum: Option<HighFrequencyShare>,
}

impl ControlAccumulator {
    /// For `settings`; `dt` is the spacing of the samples.
    pub fn new(settings: &MetricsSettings, dt: f64) -> Self {
        ControlAccumulator {
            energy: -0.0,
            peak: 0.0,
            variation: -0.0,
            first_time: None,
            previous: None,
            spectrum: settings
                .chattering_cutoff
                .map(|fc| HighFrequencyShare::new(dt, fc)),
        }
    }

    /// Adds the sample `u` at time `t`.
    #[inline]
    pub fn push(&mut self, t: f64, u: f64) {
        self.push_held(t, u, u);
    }

    /// Adds the sample at `t` of an input that may jump there: `before = u(t⁻)`, `u = u(t⁺)`
    /// (see [`ErrorAccumulator::push_held`]). The energy over the last step ends on `before`;
    /// the total variation counts the increments between consecutive `u(t⁺)`.
    #[inline]
    pub fn push_held(&mut self, t: f64, before: f64, u: f64) {
        if let Some((t0, u0)) = self.previous {
            self.energy += 0.5 * (before * before + u0 * u0) * (t - t0);
            self.variation += (u - u0).abs();
        } else {
            self.first_time = Some(t);
        }
        self.previous = Some((t, u));
        self.peak = self.peak.max(u.abs());
        if let Some(s) = &mut self.spectrum {
            s.push(u);
        }
    }

    /// Reserves room for `samples` pushes, so that pushing does not allocate.
    pub fn reserve(&mut self, samples: usize) {
        if let Some(s) = &mut self.spectrum {
            s.reserve(samples);
        }
    }

    /// The metrics of the samples pushed so far (at least one).
    pub fn finish(&self) -> ControlMetrics {
        let length = match (self.first_time, self.previous) {
            (Some(t0), Some((t1, _))) => t1 - t0,
            _ => 0.0,
        };
        ControlMetrics {
            energy: self.energy,
            peak: self.peak,
            total_variation_per_second: self.variation / length,
            high_frequency_power_share: self.spectrum.as_ref().map(HighFrequencyShare::finish),
        }
    }
}

/// python-control's `step_info` of one output channel, for a set-point (step) reference: the
/// response of the plant output `y` to the step `Δ = r − y(t0)` the reference asks at the window
/// start, with `step_info`'s conventions (rise from 10 % to 90 % of the step, settling within
/// 2 % of it, overshoot in percent). Absent (null) when the reference varies over the window or
/// there is no step (`Δ = 0`): a tracking reference is judged by the error metrics instead.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct StepInfo {
    /// `Δ = r − y(t0)` [output unit].
    pub step: f64,
    /// From the first time `sign(Δ)(y − y0) ≥ 0.1|Δ|` to the first time it is `≥ 0.9|Δ|` \[s\]
    /// (null: 90 % never reached).
    pub rise_time: Option<f64>,
    /// `max |y − y(t0)|`, the response's peak [output unit].
    pub peak: f64,
    /// When the peak is first reached \[s\].
    pub peak_time: f64,
    /// `100 · max(0, max sign(Δ)(y − y0) − |Δ|) / |Δ|` \[%\].
    pub overshoot: f64,
    /// First time after which `|y − r| ≤ settling_band` holds to the end \[s\] (null: never).
    pub settling_time: Option<f64>,
    /// `0.02 |Δ|` [output unit].
    pub settling_band: f64,
}

impl StepInfo {
    /// Every field with its `metrics.json` name, in order (`None`: not reached).
    pub fn cells(&self) -> [(&'static str, Option<f64>); 7] {
        [
            ("step", Some(self.step)),
            ("rise_time", self.rise_time),
            ("peak", Some(self.peak)),
            ("peak_time", Some(self.peak_time)),
            ("overshoot", Some(self.overshoot)),
            ("settling_time", self.settling_time),
            ("settling_band", Some(self.settling_band)),
        ]
    }
}

/// Online accumulation of [`StepInfo`] from `(t, y, r)` samples.
#[derive(Debug, Clone, Default)]
pub struct StepInfoAccumulator {
    start: Option<(f64, f64, f64)>,
    varies: bool,
    t10: Option<f64>,
    t90: Option<f64>,
    peak: f64,
    peak_time: f64,
    furthest: f64,
    settling_time: Option<f64>,
}

impl StepInfoAccumulator {
    /// Adds the output `y` and the reference `r` at `t` (times increasing).
    #[inline]
    pub fn push(&mut self, t: f64, y: f64, r: f64) {
        let (t0, y0, r0) = *self.start.get_or_insert((t, y, r));
        if r != r0 {
            self.varies = true;
        }
        if self.varies {
            // A reference that varied has no step info (`finish`): nothing more to track.
            return;
        }
        let step = r0 - y0;
        let (size, dir) = (step.abs(), slidemode_core::functions::sign(step));
        let rise = dir * (y - y0);
        if self.t10.is_none() && rise >= 0.1 * size {
            self.t10 = Some(t);
        }
        if self.t90.is_none() && rise >= 0.9 * size {
            self.t90 = Some(t);
        }
        let a = (y - y0).abs();
        if a > self.peak || t == t0 {
            self.peak = a;
            self.peak_time = t;
        }
        self.furthest = self.furthest.max(rise);
        if (y - r0).abs() > 0.02 * size {
            self.settling_time = None;
        } else if self.settling_time.is_none() {
            self.settling_time = Some(t);
        }
    }

    /// The step info (`None`: the reference varied, there was no step, or no sample).
    pub fn finish(&self) -> Option<StepInfo> {
        let (_, y0, r0) = self.start?;
        let step = r0 - y0;
        if self.varies || step == 0.0 {
            return None;
        }
        let size = step.abs();
        Some(StepInfo {
            step,
            rise_time: self.t10.zip(self.t90).map(|(a, b)| b - a),
            peak: self.peak,
            peak_time: self.peak_time,
            overshoot: 100.0 * (self.furthest - size).max(0.0) / size,
            settling_time: self.settling_time,
            settling_band: 0.02 * size,
        })
    }
}

/// Error metrics of one channel from stored samples (the online accumulator, fed in order).
pub fn error_metrics(t: &[f64], e: &[f64], settings: &MetricsSettings) -> ErrorMetrics {
    let mut acc = ErrorAccumulator::new(settings);
    for (ti, ei) in t.iter().zip(e) {
        acc.push(*ti, *ei);
    }
    acc.finish()
}

/// Input metrics of one channel from stored samples (uniformly spaced).
pub fn control_metrics(t: &[f64], u: &[f64], settings: &MetricsSettings) -> ControlMetrics {
    let dt = if t.len() > 1 { t[1] - t[0] } else { 0.0 };
    let mut acc = ControlAccumulator::new(settings, dt);
    for (ti, ui) in t.iter().zip(u) {
        acc.push(*ti, *ui);
    }
    acc.finish()
}

/// Share of the (mean-removed) power of `u` above `cutoff` \[Hz\] (see [`crate::engine::chattering`]).
pub fn high_frequency_share(u: &[f64], dt: f64, cutoff: f64) -> f64 {
    let mut s = HighFrequencyShare::new(dt, cutoff);
    for v in u {
        s.push(*v);
    }
    s.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn settings(band: Option<f64>) -> MetricsSettings {
        MetricsSettings {
            window: [0.0, 1.0],
            band,
            final_window: 0.1,
            chattering_cutoff: Some(50.0),
        }
    }

    #[test]
    fn exponential_decay_metrics() {
        // e = exp(−5t) on [0, 1]: IAE = (1 − e^−5)/5, ISE = (1 − e^−10)/10.
        let dt = 1e-4;
        let t: Vec<f64> = (0..=10_000).map(|k| k as f64 * dt).collect();
        let e: Vec<f64> = t.iter().map(|t| (-5.0 * t).exp()).collect();
        let m = error_metrics(&t, &e, &settings(Some(0.01)));
        assert_relative_eq!(m.ame, 1.0);
        assert_relative_eq!(m.iae, (1.0 - (-5.0_f64).exp()) / 5.0, max_relative = 1e-7);
        assert_relative_eq!(m.ise, (1.0 - (-10.0_f64).exp()) / 10.0, max_relative = 1e-7);
        // |e| < 0.01 from t = ln(100)/5 = 0.92103 on, and it stays there.
        let expected = 100.0_f64.ln() / 5.0;
        assert!((m.time_to_band.unwrap() - expected).abs() <= dt);
        assert_eq!(m.time_to_band, m.settling_time);
        assert_eq!(m.overshoot, 0.0);
        assert_relative_eq!(m.sd * m.sd, m.mse, max_relative = 1e-12);
    }

    #[test]
    fn chattering_share_separates_frequencies() {
        let dt = 1e-3;
        let t: Vec<f64> = (0..4096).map(|k| k as f64 * dt).collect();
        let slow: Vec<f64> = t
            .iter()
            .map(|t| (std::f64::consts::TAU * 2.0 * t).sin())
            .collect();
        let fast: Vec<f64> = t
            .iter()
            .map(|t| (std::f64::consts::TAU * 200.0 * t).sin())
            .collect();
        assert!(high_frequency_share(&slow, dt, 50.0) < 0.01);
        assert!(high_frequency_share(&fast, dt, 50.0) > 0.99);
        // Total variation of a unit sine: 4 per period; 10 Hz sampled 100 times a period.
        let medium: Vec<f64> = t
            .iter()
            .map(|t| (std::f64::consts::TAU * 10.0 * t).sin())
            .collect();
        let c = control_metrics(&t, &medium, &settings(None));
        assert_relative_eq!(c.total_variation_per_second, 40.0, max_relative = 1e-2);
    }

    #[test]
    fn overshoot_and_unsettled() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let e = [1.0, -0.3, 0.2, 0.5];
        let m = error_metrics(
            &t,
            &e,
            &MetricsSettings {
                window: [0.0, 3.0],
                ..settings(Some(0.25))
            },
        );
        assert_relative_eq!(m.overshoot, 0.3);
        assert_eq!(m.time_to_band, Some(2.0));
        assert_eq!(m.settling_time, None);
    }

    #[test]
    fn overshoot_needs_a_step() {
        // The same one-sided ripple after a start 1e-12 either side of the reference: no step
        // (inside the band), so no overshoot on either side (it was 0 on one, 0.4 on the other).
        let t = [0.0, 1.0, 2.0, 3.0];
        let s = MetricsSettings {
            window: [0.0, 3.0],
            ..settings(Some(0.01))
        };
        for start in [1e-12, -1e-12] {
            let e = [start, 0.4, 0.1, 0.3];
            assert_eq!(error_metrics(&t, &e, &s).overshoot, 0.0);
        }
        // A real step (e0 = -2: the reference is 2 above the output) crossed by 0.4.
        let e = [-2.0, 0.4, 0.1, 0.3];
        assert_relative_eq!(error_metrics(&t, &e, &s).overshoot, 0.4);
        // Without a band only an exact start on the reference is "no step".
        let exact = MetricsSettings { band: None, ..s };
        assert_eq!(
            error_metrics(&t, &[0.0, 0.4, 0.1, 0.3], &exact).overshoot,
            0.0
        );
        assert_relative_eq!(
            error_metrics(&t, &[-1e-12, 0.4, 0.1, 0.3], &exact).overshoot,
            0.4
        );
    }

    #[test]
    fn held_signal_integrals_are_exact() {
        // u held over 1 ms holds, sampled every 0.1 ms: u(t) = k on [k ms, (k+1) ms).
        let dt = 1e-4;
        let settings = MetricsSettings {
            window: [0.0, 0.01],
            ..settings(None)
        };
        let (mut held, mut trapezoid) = (
            ControlAccumulator::new(&settings, dt),
            ControlAccumulator::new(&settings, dt),
        );
        let value = |k: usize| (k / 10) as f64;
        // `(u(t_k⁻), u(t_k⁺))`: the value jumps at every tenth step.
        let limits = |k: usize| {
            let before = if k % 10 == 0 && k > 0 {
                value(k - 1)
            } else {
                value(k)
            };
            (before, value(k))
        };
        for k in 0..=100 {
            let (before, after) = limits(k);
            held.push_held(k as f64 * dt, before, after);
            trapezoid.push(k as f64 * dt, after);
        }
        // Exact: Σ_k k² · 1 ms over the ten holds = 285e-3.
        let exact: f64 = (0..10).map(|k| (k * k) as f64 * 1e-3).sum();
        assert_relative_eq!(held.finish().energy, exact, max_relative = 1e-12);
        // The plain trapezoid counts half of every jump into the hold before it.
        assert!((trapezoid.finish().energy - exact).abs() > 1e-3);
        // The error integrals follow the same rule.
        let mut e = ErrorAccumulator::new(&settings);
        for k in 0..=100 {
            let (before, after) = limits(k);
            e.push_held(k as f64 * dt, before, after);
        }
        assert_relative_eq!(e.finish().ise, exact, max_relative = 1e-12);
    }

    #[test]
    fn step_info_follows_python_control() {
        // y = 2 (1 − e^{−t}) (1 + 0.2 e^{−t} sin 5t)-ish: a step of 2 from rest with an overshoot.
        let (mut acc, dt) = (StepInfoAccumulator::default(), 1e-3);
        let y = |t: f64| 2.0 * (1.0 - (-2.0 * t).exp() * ((4.0 * t).cos() + 0.5 * (4.0 * t).sin()));
        for k in 0..=10_000 {
            let t = k as f64 * dt;
            acc.push(t, y(t), 2.0);
        }
        let s = acc.finish().unwrap();
        assert_eq!(s.step, 2.0);
        // Peak of the underdamped response at t = pi/4 (y' = 0): overshoot e^{-pi/2} = 20.79 %.
        assert!(
            (s.peak_time - std::f64::consts::FRAC_PI_4).abs() <= dt,
            "{s:?}"
        );
        assert_relative_eq!(
            s.overshoot,
            100.0 * (-std::f64::consts::FRAC_PI_2).exp(),
            max_relative = 1e-5
        );
        assert_relative_eq!(s.settling_band, 0.04);
        let rise = s.rise_time.unwrap();
        assert!(rise > 0.0 && rise < 0.5, "{rise}");
        assert!(s.settling_time.unwrap() > s.peak_time);
        // A moving reference has no step info; neither has a start on the reference.
        let mut moving = StepInfoAccumulator::default();
        moving.push(0.0, 0.0, 1.0);
        moving.push(1.0, 0.5, 1.1);
        assert!(moving.finish().is_none());
        let mut none = StepInfoAccumulator::default();
        none.push(0.0, 1.0, 1.0);
        assert!(none.finish().is_none());
    }
}
