//! Metrics of spec §E on the tracking error `e(t)` and the applied input `u(t)`, over a window.
//!
//! Samples are taken at every integration step `t_k = k·dt` inside the window (not the
//! decimated record). Integrals use the trapezoidal rule.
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
//! | `overshoot` | `max(0, max_t(−sign(e(t0)) e(t)))`: how far e crosses past zero |
//! | `energy` | `∫ u² dt` |
//! | `peak` | `max |u|` |
//! | `total_variation_per_second` | `Σ |u_{k+1} − u_k| / window length` (chattering index) |
//! | `high_frequency_power_share` | share of u's power (mean removed) above `chattering_cutoff` |

use serde::Serialize;

use crate::fft::fft;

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
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    /// Crossing past zero, in output units.
    pub overshoot: f64,
}

/// Input metrics of one input channel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlMetrics {
    /// `∫u² dt`.
    pub energy: f64,
    /// `max |u|`.
    pub peak: f64,
    /// Total variation per second.
    pub total_variation_per_second: f64,
    /// Power share above the cutoff (only with `chattering_cutoff`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub high_frequency_power_share: Option<f64>,
}

/// Samples collected during a run.
#[derive(Debug, Clone, Default)]
pub(crate) struct MetricsCollector {
    pub time: Vec<f64>,
    pub errors: Vec<Vec<f64>>,
    pub inputs: Vec<Vec<f64>>,
}

impl MetricsCollector {
    pub fn new(outputs: usize, inputs: usize) -> Self {
        MetricsCollector {
            time: Vec::new(),
            errors: vec![Vec::new(); outputs],
            inputs: vec![Vec::new(); inputs],
        }
    }

    pub fn push(&mut self, t: f64, e: &[f64], u: &[f64]) {
        self.time.push(t);
        for (c, v) in self.errors.iter_mut().zip(e) {
            c.push(*v);
        }
        for (c, v) in self.inputs.iter_mut().zip(u) {
            c.push(*v);
        }
    }
}

fn trapezoid(t: &[f64], f: impl Fn(usize) -> f64) -> f64 {
    (1..t.len())
        .map(|i| 0.5 * (f(i) + f(i - 1)) * (t[i] - t[i - 1]))
        .sum()
}

/// Error metrics of one channel.
pub fn error_metrics(t: &[f64], e: &[f64], settings: &MetricsSettings) -> ErrorMetrics {
    let n = e.len() as f64;
    let ame = e.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mean = e.iter().sum::<f64>() / n;
    let mse = e.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    let rms = (e.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    let iae = trapezoid(t, |i| e[i].abs());
    let ise = trapezoid(t, |i| e[i] * e[i]);
    let itae = trapezoid(t, |i| t[i] * e[i].abs());
    let (time_to_band, settling_time) = match settings.band {
        Some(band) => {
            let first = e.iter().position(|v| v.abs() < band).map(|i| t[i]);
            let settling = match e.iter().rposition(|v| v.abs() >= band) {
                None => Some(t[0]),
                Some(last) if last + 1 < e.len() => Some(t[last + 1]),
                Some(_) => None,
            };
            (first, settling)
        }
        None => (None, None),
    };
    let final_start = settings.window[1] - settings.final_window;
    let tail: Vec<f64> = t
        .iter()
        .zip(e)
        .filter(|(ti, _)| **ti >= final_start)
        .map(|(_, v)| v.abs())
        .collect();
    let steady_state_mean_abs = tail.iter().sum::<f64>() / tail.len().max(1) as f64;
    let steady_state_max_abs = tail.iter().fold(0.0_f64, |m, v| m.max(*v));
    let s0 = slidemode_core::functions::sign(e[0]);
    let overshoot = e.iter().fold(0.0_f64, |m, v| m.max(-s0 * v));
    ErrorMetrics {
        ame,
        mean,
        mse,
        sd: mse.sqrt(),
        rms,
        iae,
        ise,
        itae,
        time_to_band,
        settling_time,
        steady_state_mean_abs,
        steady_state_max_abs,
        overshoot,
    }
}

/// Input metrics of one channel.
pub fn control_metrics(t: &[f64], u: &[f64], settings: &MetricsSettings) -> ControlMetrics {
    let energy = trapezoid(t, |i| u[i] * u[i]);
    let peak = u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let length = t[t.len() - 1] - t[0];
    let tv: f64 = u.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    let high_frequency_power_share = settings.chattering_cutoff.map(|fc| {
        let dt = t[1] - t[0];
        high_frequency_share(u, dt, fc)
    });
    ControlMetrics {
        energy,
        peak,
        total_variation_per_second: tv / length,
        high_frequency_power_share,
    }
}

/// Share of the (mean-removed) power of `u` above `cutoff` \[Hz\], from a zero-padded periodogram.
pub fn high_frequency_share(u: &[f64], dt: f64, cutoff: f64) -> f64 {
    let n = u.len().next_power_of_two();
    let mean = u.iter().sum::<f64>() / u.len() as f64;
    let mut re: Vec<f64> = u.iter().map(|v| v - mean).collect();
    re.resize(n, 0.0);
    let mut im = vec![0.0; n];
    fft(&mut re, &mut im);
    let (mut total, mut high) = (0.0, 0.0);
    // One-sided spectrum: bins 1..=n/2, frequency k / (n dt).
    for k in 1..=n / 2 {
        let p = re[k] * re[k] + im[k] * im[k];
        total += p;
        if k as f64 / (n as f64 * dt) > cutoff {
            high += p;
        }
    }
    if total > 0.0 {
        high / total
    } else {
        0.0
    }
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
}
