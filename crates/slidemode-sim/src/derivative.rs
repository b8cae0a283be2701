//! Derivative sources: where the controller's error rate `ė` comes from.

use slidemode_core::differentiators::BackwardDifference;
use slidemode_core::DiscreteBlock;

use crate::signal::Derivatives;

/// The derivative stage.
#[derive(Debug, Clone)]
pub(crate) enum DerivativeSource {
    /// `ė = ẏ − ṙ` from the plant state: an ideal velocity sensor (an idealization).
    Measured,
    /// A4 on the measured error, held between its samples.
    BackwardDifference {
        blocks: Vec<BackwardDifference<f64>>,
        period_steps: u64,
        held: Vec<f64>,
    },
}

impl DerivativeSource {
    /// The error rate now.
    pub fn rate(&self, y_rate: &[f64], r: &[Derivatives], d: &mut [f64]) {
        match self {
            DerivativeSource::Measured => {
                for i in 0..d.len() {
                    d[i] = y_rate[i] - r[i][1];
                }
            }
            DerivativeSource::BackwardDifference { held, .. } => d.copy_from_slice(held),
        }
    }

    pub fn is_instant(&self, k: u64) -> bool {
        matches!(self, DerivativeSource::BackwardDifference { period_steps, .. } if k % period_steps == 0)
    }

    /// Steps the discrete differentiators on the error `e(t_k)`.
    pub fn sample(&mut self, k: u64, e: &[f64]) {
        if let DerivativeSource::BackwardDifference {
            blocks,
            period_steps,
            held,
        } = self
        {
            if k % *period_steps == 0 {
                for i in 0..e.len() {
                    held[i] = blocks[i].step(e[i]).derivative;
                }
            }
        }
    }
}
