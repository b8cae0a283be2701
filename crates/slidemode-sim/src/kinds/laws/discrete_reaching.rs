//! `kind = "discrete_reaching"`: H4, Gao–Wang–Homaifa's discrete-time reaching law on each
//! channel's ZOH double integrator ([`slidemode_core::controllers::discrete_reaching`]);
//! discrete by design.

use serde::Deserialize;
use slidemode_core::analysis::Condition;
use slidemode_core::controllers::discrete_reaching::{
    DiscreteReaching as Block, DiscreteReachingParams,
};

use super::{
    on_channel, per_channel, BuiltLaw, CheckContext, DiscreteChannels, LawContext, LawKind,
};
use crate::kinds::conditions::{row, value_row, CheckRow};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, LaneDiscrete, LaneLaw};

/// `[controller.law] kind = "discrete_reaching"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiscreteReaching {
    /// `q` per channel.
    pub q: Vec<f64>,
    /// `ε` per channel.
    pub epsilon: Vec<f64>,
    /// `λ` of `s = λ e + ė` per channel.
    pub lambda: Vec<f64>,
}

impl LawKind for DiscreteReaching {
    const NAME: &'static str = "discrete_reaching";
    const SUMMARY: &'static str = "H4 discrete-time reaching law s+ - s = -q h s - eps h sign(s) on the ZOH double integrator (Gao-Wang-Homaifa 1995); sampled only; nu is an acceleration";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "q",
            "list",
            "1/s",
            "> 0, q h < 1",
            "q, the exponential part",
            "[10.0]",
        ),
        KeyDoc::required(
            "epsilon",
            "list",
            "output unit/s^2",
            "> 0",
            "eps, the switching part; band eps h / (1 - q h)",
            "[1.0]",
        ),
        KeyDoc::required(
            "lambda",
            "list",
            "1/s",
            "> 0",
            "lambda of s = lambda e + de",
            "[2.0]",
        ),
    ];
    const TEMPLATE_SAMPLED: bool = true;

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let q = per_channel("q", &self.q, n)?;
        let eps = per_channel("epsilon", &self.epsilon, n)?;
        let lambda = per_channel("lambda", &self.lambda, n)?;
        let blocks = (0..n)
            .map(|i| {
                Block::new(DiscreteReachingParams {
                    q: q[i],
                    epsilon: eps[i],
                    lambda: lambda[i],
                    sample_time: ctx.sample_time,
                })
                .map_err(on_channel(i))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BuiltLaw::Channels(Box::new(
            DiscreteChannels::new(blocks).with_lanes(lanes),
        )))
    }

    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        let Some(h) = ctx.sample_time else {
            return;
        };
        for (i, (q, eps)) in self.q.iter().zip(&self.epsilon).enumerate() {
            let b = format!("controller.law[{i}]");
            out.push(row(
                &b,
                &Condition::greater(
                    "discrete_reaching_qh",
                    "1 > q h (Gao-Wang-Homaifa 1995)",
                    1.0,
                    q * h,
                ),
                format!("h = {h} s"),
            ));
            out.push(value_row(
                &b,
                "discrete_reaching_band",
                "quasi-sliding band |s| <= eps h / (1 - q h), without disturbance",
                eps * h / (1.0 - q * h),
                format!("2-cycle +-{:.6e}", eps * h / (2.0 - q * h)),
            ));
        }
    }
}

/// The law of every run of a lockstep group: the gains in lanes.
fn lanes(each: &[&Block<f64>], _from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: fn(&DiscreteReachingParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = Block::new(DiscreteReachingParams {
        q: p(|q| q.q),
        epsilon: p(|q| q.epsilon),
        lambda: p(|q| q.lambda),
        sample_time: p(|q| q.sample_time),
    })
    .ok()?;
    Some(Box::new(LaneDiscrete::new(block)))
}
