//! `kind = "dynamic"`: H5, Sira-Ramírez's dynamic SMC for an error of relative degree one
//! ([`slidemode_core::controllers::dynamic_smc`]): the switching acts on `u'`.

use serde::Deserialize;
use slidemode_core::analysis::Condition;
use slidemode_core::controllers::dynamic_smc::{DynamicSmc as Block, DynamicSmcParams};

use super::{
    discretization, on_channel, per_channel, BuiltLaw, Channels, CheckContext, LawContext, LawKind,
};
use crate::kinds::conditions::{missing, row, CheckRow};
use crate::kinds::discretization::DiscretizationSpec;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, same, LaneChannel, LaneLaw};

/// `[controller.law] kind = "dynamic"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dynamic {
    /// `λ` per channel.
    pub lambda: Vec<f64>,
    /// `W` per channel.
    pub w: Vec<f64>,
    /// Needed with `controller.sample_time`.
    #[serde(default)]
    pub discretization: Option<DiscretizationSpec>,
}

/// A first-order plant (`x' = u + d`), which the law is written for.
const FIRST_ORDER_SETUP: &str = r#"[simulation]
integrator = "rk4"
dt = 1e-4
duration = 10.0

[plant]
kind = "double_integrator"   # order 1: x' = u + d, the error has relative degree one
order = 1
initial_state = [0.5]

[[disturbance]]
kind = "sine"        # |d'| <= 1
amplitude = 0.5
angular_frequency = 2.0

[[reference]]
kind = "sine"
amplitude = 1.0
angular_frequency = 1.0

# The law needs the actual de, disturbance included: the plant's ideal rate (kind = "measured")
# is the model's x' = u without d. A super-twisting differentiator (A1) of the error gives it.
[derivative]
kind = "super_twisting"
lipschitz = 10.0     # |e''| <= L: e'' = u' + d' - r''

[controller]
# sample_time = 1e-3   # sampled-data controller with ZOH (then set discretization)
"#;

impl LawKind for Dynamic {
    const NAME: &'static str = "dynamic";
    const SUMMARY: &'static str = "H5 dynamic SMC u' = -W sign(de + lambda e) + r'' - lambda de (Sira-Ramirez 1993), relative degree one; u continuous";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "lambda",
            "list",
            "1/s",
            "> 0",
            "lambda of s = de + lambda e",
            "[2.0]",
        ),
        KeyDoc::required(
            "w",
            "list",
            "output unit/s^2",
            "> sup |d'| (slidemode check)",
            "W, the switching gain on u'",
            "[3.0]",
        ),
        KeyDoc::optional(
            "discretization",
            "string",
            "-",
            "required with controller.sample_time",
            "explicit_euler | implicit_euler",
            "the sampled sign(s): explicit, or R1's implicit -W sat(s/(h W))",
            "\"implicit_euler\"",
        ),
    ];
    const TEMPLATE_SETUP: &'static str = FIRST_ORDER_SETUP;

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let lambda = per_channel("lambda", &self.lambda, n)?;
        let w = per_channel("w", &self.w, n)?;
        let discretization =
            discretization(ctx, self.discretization, "explicit_euler, implicit_euler")?;
        let blocks = (0..n)
            .map(|i| {
                Block::new(DynamicSmcParams {
                    lambda: lambda[i],
                    w: w[i],
                    sample_time: ctx.sample_time,
                    discretization,
                    initial_input: 0.0,
                })
                .map_err(on_channel(i))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BuiltLaw::Channels(Box::new(
            Channels::new(blocks).with_lanes(lanes),
        )))
    }

    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        match ctx.assumptions.disturbance_rate_bound {
            Some(c) => {
                for (i, w) in self.w.iter().enumerate() {
                    let cond = Condition::greater(
                        "dynamic_w",
                        "W > sup |d'| (Sira-Ramirez 1993; s' = -W sign s + d')",
                        *w,
                        c,
                    );
                    out.push(row(
                        &format!("controller.law[{i}]"),
                        &cond,
                        format!("|d'| <= {c}"),
                    ));
                }
            }
            None => out.push(missing(
                "controller.law",
                "dynamic_w",
                "W > sup |d'|",
                "disturbance_rate_bound",
            )),
        }
    }
}

/// The law of every run of a lockstep group: the gains in lanes, the discretization shared.
fn lanes(each: &[&Block<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: fn(&DynamicSmcParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = Block::new(DynamicSmcParams {
        lambda: p(|q| q.lambda),
        w: p(|q| q.w),
        sample_time: p(|q| q.sample_time),
        discretization: same(each, |b| b.params().discretization)?,
        initial_input: p(|q| q.initial_input),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
