//! The chattering index `high_frequency_power_share` in bounded memory: the share of the
//! mean-removed input's power above a cutoff frequency, from a periodogram of at most
//! [`SEGMENT`] samples at a time.
//!
//! A window of `n ≤ SEGMENT` samples is one periodogram, exactly as before this was online: the
//! samples minus their mean, zero-padded to the next power of two, a real-input FFT (the
//! maintained `realfft`/`rustfft` crates), and the power of bins `1..=N/2` (frequency
//! `k / (N dt)`) above the cutoff over the power of all of them.
//! A longer window is cut into consecutive segments of `SEGMENT` samples (Bartlett's method):
//! each segment has its own mean removed and is transformed alone (the last one zero-padded to
//! `SEGMENT`), and the share is Σ high-band power / Σ power over all segments. Memory is one
//! segment (4 MiB per input channel, 8 MiB more while it is transformed) whatever the duration;
//! the frequency resolution is `1 / (SEGMENT dt)` (0.02 Hz at dt = 1e-4 s), far finer than any
//! cutoff in use. Removing each segment's mean instead of the window's only drops power below
//! that resolution.

use realfft::RealFftPlanner;

/// Samples per periodogram segment: 2^19 (52 s at dt = 1e-4 s, 5.2 s at 1e-5 s), so that the
/// window of every shipped scenario is a single periodogram.
pub const SEGMENT: usize = 1 << 19;

/// Accumulates the share of power above `cutoff`.
#[derive(Debug, Clone)]
pub struct HighFrequencyShare {
    dt: f64,
    cutoff: f64,
    buffer: Vec<f64>,
    segments: u64,
    total: f64,
    high: f64,
}

impl HighFrequencyShare {
    /// For samples `dt` apart and a cutoff in Hz.
    pub fn new(dt: f64, cutoff: f64) -> Self {
        HighFrequencyShare {
            dt,
            cutoff,
            buffer: Vec::new(),
            segments: 0,
            total: 0.0,
            high: 0.0,
        }
    }

    /// Reserves room for `samples` (at most one segment), so that pushing does not allocate.
    pub fn reserve(&mut self, samples: usize) {
        self.buffer.reserve(samples.min(SEGMENT));
    }

    /// Adds one sample.
    #[inline]
    pub fn push(&mut self, u: f64) {
        self.buffer.push(u);
        if self.buffer.len() == SEGMENT {
            let (total, high) = periodogram(&self.buffer, SEGMENT, self.dt, self.cutoff);
            self.total += total;
            self.high += high;
            self.segments += 1;
            self.buffer.clear();
        }
    }

    /// The share so far (0 when the input has no power).
    pub fn finish(&self) -> f64 {
        let (mut total, mut high) = (self.total, self.high);
        if !self.buffer.is_empty() {
            // A window shorter than a segment is one periodogram padded to a power of two;
            // the tail of a longer one is padded to a whole segment, like the others.
            let n = if self.segments == 0 {
                self.buffer.len().next_power_of_two()
            } else {
                SEGMENT
            };
            let (t, h) = periodogram(&self.buffer, n, self.dt, self.cutoff);
            total += t;
            high += h;
        }
        if total > 0.0 {
            high / total
        } else {
            0.0
        }
    }
}

/// Total and above-cutoff power of the one-sided periodogram of `u` (mean removed) padded to `n`,
/// from a real-input FFT (realfft on rustfft).
fn periodogram(u: &[f64], n: usize, dt: f64, cutoff: f64) -> (f64, f64) {
    let mean = u.iter().sum::<f64>() / u.len() as f64;
    let mut input: Vec<f64> = u.iter().map(|v| v - mean).collect();
    input.resize(n, 0.0);
    if n < 2 {
        // One sample: no bin above 0 Hz.
        return (0.0, 0.0);
    }
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut spectrum = fft.make_output_vec();
    // The buffers have the lengths the plan asks for: the transform cannot fail.
    fft.process(&mut input, &mut spectrum)
        .expect("buffers sized by the plan");
    let (mut total, mut high) = (0.0, 0.0);
    for (k, c) in spectrum.iter().enumerate().skip(1) {
        let p = c.re * c.re + c.im * c.im;
        total += p;
        if k as f64 / (n as f64 * dt) > cutoff {
            high += p;
        }
    }
    (total, high)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(hz: f64, dt: f64, n: usize) -> impl Iterator<Item = f64> {
        (0..n).map(move |k| (std::f64::consts::TAU * hz * k as f64 * dt).sin())
    }

    #[test]
    fn long_windows_are_split_into_segments() {
        // 2.5 segments of a 1 Hz tone plus a 100 Hz tone of half the amplitude: a quarter of the
        // power lies above 50 Hz (0.125 / 0.625), whatever the segmentation.
        let dt = 1e-3;
        let n = SEGMENT * 5 / 2;
        let mut s = HighFrequencyShare::new(dt, 50.0);
        for (a, b) in tone(1.0, dt, n).zip(tone(100.0, dt, n)) {
            s.push(3.0 + a + 0.5 * b);
        }
        assert_eq!(s.segments, 2);
        assert!(s.buffer.len() < SEGMENT, "memory stays within one segment");
        let share = s.finish();
        assert!((share - 0.2).abs() < 2e-3, "share {share}");
    }

    #[test]
    fn a_short_window_is_one_periodogram() {
        let dt = 1e-3;
        let u: Vec<f64> = tone(200.0, dt, 3000).collect();
        let mut s = HighFrequencyShare::new(dt, 50.0);
        u.iter().for_each(|v| s.push(*v));
        let (total, high) = periodogram(&u, 4096, dt, 50.0);
        assert_eq!(s.finish(), high / total);
    }
}
