//! `kind = "sliding_pd"`: C7, `u = −(kp e + kd ė + k_sign sign(error_gain e + rate_gain ė))`,
//! seed 000's SPDSTA with the A1 derivative ([`slidemode_core::controllers::SlidingPd`]).

use serde::Deserialize;
use slidemode_core::controllers::{SlidingPd as Block, SlidingPdParams};

use super::super_twisting::{lane_surface, surface, SURFACE_KEYS};
use super::{on_channel, per_channel, BuiltLaw, Channels, LawContext, LawKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, LaneChannel, LaneLaw};

/// `[controller.law] kind = "sliding_pd"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlidingPd {
    /// `k1`.
    pub kp: Vec<f64>,
    /// `k2`.
    pub kd: Vec<f64>,
    /// `k3`.
    pub k_sign: Vec<f64>,
    /// `c1`.
    pub error_gain: Vec<f64>,
    /// `c2`.
    pub rate_gain: Vec<f64>,
}

impl LawKind for SlidingPd {
    const NAME: &'static str = "sliding_pd";
    const SUMMARY: &'static str =
        "C7 u = -(kp e + kd de + k_sign sign(c1 e + c2 de)): SPDSTA with the A1 derivative";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "kp",
            "list",
            "input/output",
            "finite",
            "k1, proportional gain, per channel (seed 000 (44))",
            "[30.0]",
        ),
        KeyDoc::required(
            "kd",
            "list",
            "input s/output",
            "finite",
            "k2, derivative gain, per channel",
            "[5.0]",
        ),
        KeyDoc::required(
            "k_sign",
            "list",
            "input",
            ">= 0",
            "k3, gain of the relay on the sliding variable, per channel",
            "[0.5]",
        ),
        SURFACE_KEYS[0],
        SURFACE_KEYS[1],
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let blocks = (0..n)
            .map(|i| {
                Block::new(SlidingPdParams {
                    kp: per_channel("kp", &self.kp, n)?[i],
                    kd: per_channel("kd", &self.kd, n)?[i],
                    k_sign: per_channel("k_sign", &self.k_sign, n)?[i],
                    surface: surface(&self.error_gain, &self.rate_gain, n, i)?,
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

/// The law of every run of a lockstep group: the gains and the surface in lanes.
fn lanes(each: &[&Block<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: fn(&SlidingPdParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = Block::new(SlidingPdParams {
        kp: p(|q| q.kp),
        kd: p(|q| q.kd),
        k_sign: p(|q| q.k_sign),
        surface: lane_surface(each, |b| &b.params().surface),
        sample_time: p(|q| q.sample_time),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
