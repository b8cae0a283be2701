//! `kind = "super_twisting"`: C4, `u = −k1 sig(σ)^½ + v`, `v' = −k2 sign(σ)` on
//! `σ = error_gain e + rate_gain ė`; explicit or implicit when sampled
//! ([`slidemode_core::controllers::SuperTwistingController`]).

use serde::Deserialize;
use slidemode_core::analysis::conditions::super_twisting_conditions;
use slidemode_core::controllers::{
    SlidingSurface, SuperTwistingController, SuperTwistingControllerParams,
};

use super::{
    discretization, on_channel, per_channel, BuiltLaw, Channels, CheckContext, LawContext, LawKind,
};
use crate::kinds::conditions::{missing, row, CheckRow};
use crate::kinds::discretization::DiscretizationSpec;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, same, Lane, LaneChannel, LaneLaw};

/// `[controller.law] kind = "super_twisting"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuperTwisting {
    /// `k1`.
    pub k1: Vec<f64>,
    /// `k2`.
    pub k2: Vec<f64>,
    /// Weight of e in σ.
    pub error_gain: Vec<f64>,
    /// Weight of ė in σ.
    pub rate_gain: Vec<f64>,
    /// Needed with `controller.sample_time`: `explicit_euler` or `implicit_euler`.
    #[serde(default)]
    pub discretization: Option<DiscretizationSpec>,
}

/// The shared keys of a law on `σ = error_gain e + rate_gain ė`.
pub(crate) const SURFACE_KEYS: [KeyDoc; 2] = [
    KeyDoc::required(
        "error_gain",
        "list",
        "1/s (rate_gain 1)",
        "finite, not both 0",
        "weight of e in sigma = error_gain e + rate_gain de, per channel",
        "[2.0]",
    ),
    KeyDoc::required(
        "rate_gain",
        "list",
        "-",
        "finite, not both 0",
        "weight of de in sigma, per channel (0 for a relative-degree-one loop)",
        "[1.0]",
    ),
];

/// `σ` of channel `i` from the two per-channel lists.
pub(crate) fn surface(
    error_gain: &[f64],
    rate_gain: &[f64],
    n: usize,
    i: usize,
) -> Result<SlidingSurface<f64>, ScenarioError> {
    Ok(SlidingSurface {
        error_gain: per_channel("error_gain", error_gain, n)?[i],
        rate_gain: per_channel("rate_gain", rate_gain, n)?[i],
    })
}

impl LawKind for SuperTwisting {
    const NAME: &'static str = "super_twisting";
    const SUMMARY: &'static str =
        "C4 super-twisting u = -k1 sig(s)^1/2 + v, v' = -k2 sign(s); explicit or implicit when sampled";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required("k1", "list", "input/sqrt(sigma unit)", "> 0", "gain of sig(sigma)^1/2, per channel (Moreno-Osorio: see slidemode check)", "[1.5]"),
        KeyDoc::required("k2", "list", "input/s", "> 0", "gain of the integral of sign(sigma), per channel", "[1.1]"),
        SURFACE_KEYS[0],
        SURFACE_KEYS[1],
        KeyDoc::optional("discretization", "string", "-", "required with controller.sample_time", "explicit_euler | implicit_euler", "the sampled form; implicit_euler is Brogliato-Polyakov-Efimov 2020's closed form (no numerical chattering)", "\"implicit_euler\""),
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let k1 = per_channel("k1", &self.k1, n)?;
        let k2 = per_channel("k2", &self.k2, n)?;
        let discretization =
            discretization(ctx, self.discretization, "explicit_euler, implicit_euler")?;
        let blocks = (0..n)
            .map(|i| {
                SuperTwistingController::new(SuperTwistingControllerParams {
                    k1: k1[i],
                    k2: k2[i],
                    surface: surface(&self.error_gain, &self.rate_gain, n, i)?,
                    sample_time: ctx.sample_time,
                    discretization,
                    initial_integral: 0.0,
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
        match ctx.assumptions.disturbance_rate_bound {
            Some(c) => {
                for (i, (k1, k2)) in self.k1.iter().zip(&self.k2).enumerate() {
                    for cond in super_twisting_conditions(*k1, *k2, c) {
                        out.push(row(&format!("{block}[{i}]"), &cond, format!("C = {c}")));
                    }
                }
            }
            None => out.push(missing(
                block,
                "super_twisting",
                "C4 on s' = u + delta, |delta'| <= C",
                "disturbance_rate_bound",
            )),
        }
    }
}

/// The law of every run of a lockstep group: the gains and the surface in lanes.
fn lanes(each: &[&SuperTwistingController<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: fn(&SuperTwistingControllerParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = SuperTwistingController::new(SuperTwistingControllerParams {
        k1: p(|q| q.k1),
        k2: p(|q| q.k2),
        surface: lane_surface(each, |b| &b.params().surface),
        sample_time: p(|q| q.sample_time),
        discretization: same(each, |b| b.params().discretization)?,
        initial_integral: p(|q| q.initial_integral),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}

/// The sliding surface of every run of a lockstep group, `surface(block)` of each.
pub(crate) fn lane_surface<B>(
    each: &[&B],
    surface: impl Fn(&B) -> &SlidingSurface<f64>,
) -> SlidingSurface<Lane> {
    SlidingSurface {
        error_gain: gather(each, |b| surface(b).error_gain),
        rate_gain: gather(each, |b| surface(b).rate_gain),
    }
}
