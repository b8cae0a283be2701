//! `kind = "lqr"`: H6, the LQR baseline on each channel's error double integrator, with the
//! reference acceleration fed forward ([`slidemode_core::controllers::lqr`]).

use serde::Deserialize;
use slidemode_core::controllers::lqr::{Lqr as Block, LqrParams};

use super::{on_channel, per_channel, BuiltLaw, Channels, CheckContext, LawContext, LawKind};
use crate::kinds::conditions::{value_row, CheckRow};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, LaneChannel, LaneLaw};

/// `[controller.law] kind = "lqr"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lqr {
    /// `q_e` per channel.
    pub q_error: Vec<f64>,
    /// `q_ė` per channel.
    pub q_rate: Vec<f64>,
    /// `r` per channel.
    pub r: Vec<f64>,
}

impl LawKind for Lqr {
    const NAME: &'static str = "lqr";
    const SUMMARY: &'static str = "H6 LQR baseline nu = r'' - K (e, de) on the error double integrator: CARE (continuous) or DARE of the ZOH model (sampled); nu is an acceleration";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "q_error",
            "list",
            "1/(output unit^2 s)",
            "> 0",
            "Q weight of e",
            "[100.0]",
        ),
        KeyDoc::required(
            "q_rate",
            "list",
            "s/output unit^2",
            ">= 0",
            "Q weight of de",
            "[10.0]",
        ),
        KeyDoc::required(
            "r",
            "list",
            "s^3/output unit^2",
            "> 0",
            "R weight of the acceleration",
            "[1.0]",
        ),
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let qe = per_channel("q_error", &self.q_error, n)?;
        let qd = per_channel("q_rate", &self.q_rate, n)?;
        let r = per_channel("r", &self.r, n)?;
        let blocks = (0..n)
            .map(|i| {
                Block::new(LqrParams {
                    q_error: qe[i],
                    q_rate: qd[i],
                    r: r[i],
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
        for i in 0..self.q_error.len().min(self.q_rate.len()).min(self.r.len()) {
            let p = LqrParams {
                q_error: self.q_error[i],
                q_rate: self.q_rate[i],
                r: self.r[i],
                sample_time: ctx.sample_time.unwrap_or(1e-3),
            };
            let Ok(block) = Block::new(p) else { continue };
            let (kc, kd) = block.gains();
            let b = format!("controller.law[{i}]");
            let (k, which) = if ctx.sample_time.is_some() {
                (kd, "DARE of the ZOH model")
            } else {
                (kc, "CARE")
            };
            out.push(value_row(
                &b,
                "lqr_k_error",
                &format!("K_e of the {which} [1/s^2]"),
                k[0],
                format!("K = ({:.6}, {:.6})", k[0], k[1]),
            ));
            out.push(value_row(
                &b,
                "lqr_k_rate",
                &format!("K_de of the {which} [1/s]"),
                k[1],
                format!("closed loop s^2 + {:.6} s + {:.6}", k[1], k[0]),
            ));
        }
    }
}

/// The law of every run of a lockstep group: the weights in lanes (the Riccati solutions are
/// computed lane by lane; an iteration that ends at different steps leaves lockstep).
fn lanes(each: &[&Block<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: fn(&LqrParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = Block::new(LqrParams {
        q_error: p(|q| q.q_error),
        q_rate: p(|q| q.q_rate),
        r: p(|q| q.r),
        sample_time: p(|q| q.sample_time),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
