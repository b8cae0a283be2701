//! `kind = "pid"`: C1, `u = −kp e − kd ė − ki ∫e` with clamping anti-windup
//! ([`slidemode_core::controllers::Pid`]).

use serde::Deserialize;
use slidemode_core::controllers::{Pid as PidBlock, PidParams};

use super::{on_channel, per_channel, BuiltLaw, Channels, LawContext, LawKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, same, LaneChannel, LaneLaw};

/// `[controller.law] kind = "pid"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pid {
    /// `kp`.
    pub kp: Vec<f64>,
    /// `ki` (absent: no integral action).
    #[serde(default)]
    pub ki: Option<Vec<f64>>,
    /// `kd`.
    pub kd: Vec<f64>,
    /// Symmetric output limit with clamping anti-windup.
    #[serde(default)]
    pub output_limit: Option<Vec<f64>>,
}

impl LawKind for Pid {
    const NAME: &'static str = "pid";
    const SUMMARY: &'static str = "C1 PID u = -kp e - kd de - ki int(e), clamping anti-windup";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "kp",
            "list",
            "input/output",
            "finite",
            "proportional gain kp, per channel",
            "[4.0]",
        ),
        KeyDoc::optional(
            "ki",
            "list",
            "input/(output s)",
            "no integral action",
            "finite",
            "integral gain ki, per channel",
            "[1.0]",
        ),
        KeyDoc::required(
            "kd",
            "list",
            "input s/output",
            "finite",
            "derivative gain kd, per channel",
            "[2.0]",
        ),
        KeyDoc::optional(
            "output_limit",
            "list",
            "input",
            "no limit",
            "> 0",
            "symmetric limit |u| <= output_limit; the integral is clamped while saturated",
            "[10.0]",
        ),
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let kp = per_channel("kp", &self.kp, n)?;
        let kd = per_channel("kd", &self.kd, n)?;
        let ki = self
            .ki
            .as_deref()
            .map(|v| per_channel("ki", v, n))
            .transpose()?;
        let limit = self
            .output_limit
            .as_deref()
            .map(|v| per_channel("output_limit", v, n))
            .transpose()?;
        let blocks = (0..n)
            .map(|i| {
                PidBlock::new(PidParams {
                    kp: kp[i],
                    ki: ki.map_or(0.0, |v| v[i]),
                    kd: kd[i],
                    output_limit: limit.map(|v| v[i]),
                    sample_time: ctx.sample_time,
                })
                .map_err(on_channel(i))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BuiltLaw::Channels(Box::new(
            Channels::new(blocks).with_lanes(lanes),
        )))
    }
}

/// The law of every run of a lockstep group: the gains (and limits) in lanes.
fn lanes(each: &[&PidBlock<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: fn(&PidParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let output_limit = match same(each, |b| b.params().output_limit.is_some())? {
        true => Some(p(|q| q.output_limit.unwrap_or(f64::NAN))),
        false => None,
    };
    let block = PidBlock::new(PidParams {
        kp: p(|q| q.kp),
        ki: p(|q| q.ki),
        kd: p(|q| q.kd),
        output_limit,
        sample_time: p(|q| q.sample_time),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
