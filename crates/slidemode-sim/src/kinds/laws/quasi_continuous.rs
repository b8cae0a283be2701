//! `kind = "quasi_continuous"`: H1, Levant's quasi-continuous r-sliding controller on `σ = e`
//! ([`slidemode_core::controllers::hosm::QuasiContinuous`]).

use serde::Deserialize;
use slidemode_core::controllers::hosm::{QuasiContinuous as Block, QuasiContinuousParams};

use super::nested::{hosm_order, hosm_rows, HOSM_KEYS};
use super::{on_channel, per_channel, BuiltLaw, Channels, CheckContext, LawContext, LawKind};
use crate::kinds::conditions::CheckRow;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, same, LaneChannel, LaneLaw};

/// `[controller.law] kind = "quasi_continuous"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuasiContinuous {
    /// r (default 2).
    #[serde(default)]
    pub order: Option<usize>,
    /// α per channel.
    pub alpha: Vec<f64>,
    /// β1 … β_{r−1} (default Levant's).
    #[serde(default)]
    pub betas: Option<Vec<f64>>,
}

impl LawKind for QuasiContinuous {
    const NAME: &'static str = "quasi_continuous";
    const SUMMARY: &'static str = "H1 quasi-continuous r-sliding u = -alpha Psi_{r-1,r}(sigma, ..) on sigma = e (Levant 2005); continuous except at the origin";
    const KEYS: &'static [KeyDoc] = &HOSM_KEYS;

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let (order, betas) = hosm_order(self.order, &self.betas, ctx)?;
        let alpha = per_channel("alpha", &self.alpha, n)?;
        let blocks = (0..n)
            .map(|i| {
                Block::new(QuasiContinuousParams {
                    order,
                    alpha: alpha[i],
                    betas,
                    sample_time: ctx.sample_time,
                })
                .map_err(|e| {
                    if e.name() == "alpha" {
                        on_channel(i)(e)
                    } else {
                        super::on_law(e)
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BuiltLaw::Channels(Box::new(
            Channels::new(blocks).with_lanes(lanes),
        )))
    }

    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        hosm_rows(&self.alpha, ctx, out, |_, _, _| None);
    }
}

/// The law of every run of a lockstep group: `α` and the `β`s in lanes, the order shared.
fn lanes(each: &[&Block<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: &dyn Fn(&QuasiContinuousParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = Block::new(QuasiContinuousParams {
        order: same(each, |b| b.params().order)?,
        alpha: p(&|q| q.alpha),
        betas: core::array::from_fn(|i| p(&|q| q.betas[i])),
        sample_time: p(&|q| q.sample_time),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
