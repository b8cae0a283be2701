//! The measurement chain: `y_m = delay(hold(quantize(y + noise)))`.
//!
//! Noise is drawn at its own sample instants and held in between (band-limited in the sense of
//! the papers' "noise held at 1 kHz"); each output channel has its own seeded stream. Without a
//! sensor `sample_time` the measurement is continuous (re-evaluated at every integrator stage);
//! with one it is sampled and held, and may be delayed by whole samples (before enough samples
//! exist, the first sample is repeated).

use std::collections::VecDeque;

use crate::engine::rng::Rng;

/// Noise distribution, scaled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum NoiseKind {
    /// Uniform in `[−a, a)`.
    Uniform(f64),
    /// Gaussian with standard deviation σ.
    Gaussian(f64),
    /// `+a, −a, +a, …` at the noise's instants: zero mean over every two.
    Alternating(f64),
}

#[derive(Debug, Clone)]
pub(crate) struct Noise {
    pub kind: NoiseKind,
    pub period_steps: u64,
    pub streams: Vec<Rng>,
    pub held: Vec<f64>,
}

#[derive(Debug, Clone)]
pub(crate) struct Sampling {
    pub period_steps: u64,
    pub delay: usize,
    pub buffers: Vec<VecDeque<f64>>,
    pub held: Vec<f64>,
}

/// The sensor stage.
#[derive(Debug, Clone)]
pub(crate) struct Sensor {
    pub noise: Option<Noise>,
    pub quantization: Option<f64>,
    pub sampling: Option<Sampling>,
}

impl Sensor {
    fn quantize(&self, v: f64) -> f64 {
        match self.quantization {
            Some(q) => q * (v / q).round(),
            None => v,
        }
    }

    #[inline(always)]
    fn noisy(&self, i: usize, y: f64) -> f64 {
        let n = self.noise.as_ref().map_or(0.0, |n| n.held[i]);
        self.quantize(y + n)
    }

    /// The measurement at the current time, from the true output `y`.
    #[inline(always)]
    pub fn measure(&self, y: &[f64], y_m: &mut [f64]) {
        match &self.sampling {
            Some(s) => crate::engine::short_copy::copy(y_m, &s.held),
            None => {
                for (i, (m, v)) in y_m.iter_mut().zip(y).enumerate() {
                    *m = self.noisy(i, *v);
                }
            }
        }
    }

    /// Whether anything happens at step `k`.
    #[inline(always)]
    pub fn is_instant(&self, k: u64) -> bool {
        self.noise.as_ref().is_some_and(|n| k % n.period_steps == 0)
            || self
                .sampling
                .as_ref()
                .is_some_and(|s| k % s.period_steps == 0)
    }

    /// Updates noise and samples at step `k`, given the true output `y(t_k)`.
    pub fn sample(&mut self, k: u64, y: &[f64]) {
        if let Some(noise) = &mut self.noise {
            if k % noise.period_steps == 0 {
                for (held, rng) in noise.held.iter_mut().zip(noise.streams.iter_mut()) {
                    *held = match noise.kind {
                        NoiseKind::Uniform(a) => a * rng.symmetric(),
                        NoiseKind::Gaussian(s) => s * rng.gaussian(),
                        // +a on even updates, −a on odd ones: zero mean over every two.
                        NoiseKind::Alternating(a) if (k / noise.period_steps) % 2 == 0 => a,
                        NoiseKind::Alternating(a) => -a,
                    };
                }
            }
        }
        let Some(period) = self.sampling.as_ref().map(|s| s.period_steps) else {
            return;
        };
        if k % period != 0 {
            return;
        }
        for (i, y) in y.iter().enumerate() {
            let v = self.noisy(i, *y);
            let s = self.sampling.as_mut().expect("checked above");
            let buf = &mut s.buffers[i];
            if buf.is_empty() {
                buf.extend(std::iter::repeat_n(v, s.delay + 1));
            } else {
                // Oldest out first, so the buffer never outgrows its delay (no allocation).
                buf.pop_front();
                buf.push_back(v);
            }
            s.held[i] = buf[0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantization_delay_and_hold() {
        let mut s = Sensor {
            noise: None,
            quantization: Some(0.5),
            sampling: Some(Sampling {
                period_steps: 2,
                delay: 1,
                buffers: vec![VecDeque::new()],
                held: vec![0.0],
            }),
        };
        let mut out = [0.0];
        let ys = [0.1, 0.9, 1.2, 1.8, 2.6];
        let mut seen = vec![];
        for (k, y) in ys.iter().enumerate() {
            s.sample(k as u64, &[*y]);
            s.measure(&[*y], &mut out);
            seen.push(out[0]);
        }
        // Samples at k = 0, 2, 4: q(0.1) = 0, q(1.2) = 1, q(2.6) = 2.5; delayed by one sample.
        assert_eq!(seen, vec![0.0, 0.0, 0.0, 0.0, 1.0]);
    }
}
