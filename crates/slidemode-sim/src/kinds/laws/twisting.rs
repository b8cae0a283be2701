//! `kind = "twisting"`: C3, `u = −r1 sign(e) − r2 sign(ė)`
//! ([`slidemode_core::controllers::Twisting`]).

use serde::Deserialize;
use slidemode_core::analysis::conditions::twisting_conditions;
use slidemode_core::controllers::{Twisting as TwistingBlock, TwistingParams};

use super::{on_channel, per_channel, BuiltLaw, Channels, CheckContext, LawContext, LawKind};
use crate::kinds::conditions::{missing, row, CheckRow};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, LaneChannel, LaneLaw};

/// `[controller.law] kind = "twisting"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Twisting {
    /// `r1` (> r2).
    pub r1: Vec<f64>,
    /// `r2` (> 0).
    pub r2: Vec<f64>,
}

impl LawKind for Twisting {
    const NAME: &'static str = "twisting";
    const SUMMARY: &'static str = "C3 twisting u = -r1 sign(e) - r2 sign(de), r1 > r2 > 0";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "r1",
            "list",
            "input",
            "> r2",
            "gain of sign(e), per channel (Levant 1993)",
            "[7.0]",
        ),
        KeyDoc::required(
            "r2",
            "list",
            "input",
            "> 0",
            "gain of sign(de), per channel",
            "[5.0]",
        ),
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let r1 = per_channel("r1", &self.r1, n)?;
        let r2 = per_channel("r2", &self.r2, n)?;
        let blocks = (0..n)
            .map(|i| {
                TwistingBlock::new(TwistingParams {
                    r1: r1[i],
                    r2: r2[i],
                    sample_time: ctx.sample_time,
                })
                .map_err(on_channel(i))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BuiltLaw::Channels(Box::new(
            Channels::new(blocks).with_lanes(lanes),
        )))
    }

    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        let block = "controller.law";
        let a = ctx.assumptions;
        let (phi_m, phi_max) = (
            a.input_gain_min.unwrap_or(1.0),
            a.input_gain_max.unwrap_or(1.0),
        );
        match a.disturbance_bound {
            Some(c) => {
                for (i, (r1, r2)) in self.r1.iter().zip(&self.r2).enumerate() {
                    for cond in twisting_conditions(*r1, *r2, c, phi_m, phi_max) {
                        out.push(row(
                            &format!("{block}[{i}]"),
                            &cond,
                            format!("C = {c}, phi in [{phi_m}, {phi_max}]"),
                        ));
                    }
                }
            }
            None => out.push(missing(
                block,
                "twisting",
                "C3 on s'' = c + phi u, |c| <= C",
                "disturbance_bound",
            )),
        }
    }
}

/// The law of every run of a lockstep group: the gains in lanes.
fn lanes(each: &[&TwistingBlock<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: fn(&TwistingParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = TwistingBlock::new(TwistingParams {
        r1: p(|q| q.r1),
        r2: p(|q| q.r2),
        sample_time: p(|q| q.sample_time),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
