//! `kind = "pd_uncertainty_estimator"`: C8, PD + smooth uncertainty estimator of
//! Aguilar-Ibáñez et al. 2012 (seed 001), printed or Lemma-1 sign
//! ([`slidemode_core::controllers::PdUncertaintyEstimator`]).

use serde::Deserialize;
use slidemode_core::analysis::conditions::{pd_estimator_bound, pd_estimator_conditions};
use slidemode_core::controllers::{
    EstimatorSign, PdUncertaintyEstimator as Block, PdUncertaintyEstimatorParams,
};

use super::{
    discretization, on_channel, per_channel, BuiltLaw, Channels, CheckContext, LawContext, LawKind,
};
use crate::kinds::conditions::{missing, row, CheckRow};
use crate::kinds::discretization::DiscretizationSpec;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, same, LaneChannel, LaneLaw};

/// `[controller.law] kind = "pd_uncertainty_estimator"`; `u` is an acceleration.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdUncertaintyEstimator {
    /// `kp`.
    pub kp: Vec<f64>,
    /// `kd`.
    pub kd: Vec<f64>,
    /// `f0`.
    pub f0: Vec<f64>,
    /// `L`.
    pub tanh_slope: Vec<f64>,
    /// `KM`.
    pub km: Vec<f64>,
    /// `k = b r`.
    pub k: Vec<f64>,
    /// `printed` (default) or `lemma1`.
    #[serde(default)]
    pub sign: Option<EstimatorSignSpec>,
    /// Needed with `controller.sample_time`: `explicit_euler` or `implicit_euler`.
    #[serde(default)]
    pub discretization: Option<DiscretizationSpec>,
}

/// C8's sech² sign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorSignSpec {
    /// As printed in seed 001 (24)/(26).
    Printed,
    /// As Lemma 1 derives.
    Lemma1,
}

impl LawKind for PdUncertaintyEstimator {
    const NAME: &'static str = "pd_uncertainty_estimator";
    const SUMMARY: &'static str =
        "C8 PD + smooth uncertainty estimator (Aguilar-Ibanez 2012), printed or Lemma-1 sign";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "kp",
            "list",
            "1/s^2",
            "> 0",
            "kp of the PD part, per channel (seed 001 (21))",
            "[16.0]",
        ),
        KeyDoc::required(
            "kd",
            "list",
            "1/s",
            "> 0",
            "kd of the PD part, per channel",
            "[8.4]",
        ),
        KeyDoc::required(
            "f0",
            "list",
            "1/s",
            ">= 0",
            "f0, the nominal viscous term of the plant model",
            "[0.1]",
        ),
        KeyDoc::required(
            "tanh_slope",
            "list",
            "1/(output unit/s)",
            "> 0",
            "L, the slope of tanh(L s) in the estimator",
            "[40.0]",
        ),
        KeyDoc::required(
            "km",
            "list",
            "-",
            "> 0",
            "KM of the estimator gain (Lemma 1: KM > L b r^2)",
            "[12000.0]",
        ),
        KeyDoc::required(
            "k",
            "list",
            "output unit/s^2",
            "> 0",
            "k = b r, the estimator amplitude",
            "[61.28]",
        ),
        KeyDoc::optional(
            "sign",
            "string",
            "-",
            "\"printed\"",
            "printed | lemma1",
            "the sign of the sech^2 term: as printed in (24)/(26) or as Lemma 1 derives",
            "\"printed\"",
        ),
        KeyDoc::optional(
            "discretization",
            "string",
            "-",
            "required with controller.sample_time",
            "explicit_euler | implicit_euler",
            "the sampled form of the estimator (implicit_euler is unconditionally stable)",
            "\"implicit_euler\"",
        ),
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let discretization =
            discretization(ctx, self.discretization, "explicit_euler, implicit_euler")?;
        let sign = match self.sign {
            Some(EstimatorSignSpec::Lemma1) => EstimatorSign::Lemma1,
            _ => EstimatorSign::Printed,
        };
        let blocks = (0..n)
            .map(|i| {
                Block::new(PdUncertaintyEstimatorParams {
                    kp: per_channel("kp", &self.kp, n)?[i],
                    kd: per_channel("kd", &self.kd, n)?[i],
                    f0: per_channel("f0", &self.f0, n)?[i],
                    tanh_slope: per_channel("tanh_slope", &self.tanh_slope, n)?[i],
                    km: per_channel("km", &self.km, n)?[i],
                    k: per_channel("k", &self.k, n)?[i],
                    sign,
                    sample_time: ctx.sample_time,
                    discretization,
                    initial_estimate: 0.0,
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
        for i in 0..self.kp.len() {
            let b = format!("{block}[{i}]");
            let (kp, kd, f0, l, km, k) = (
                self.kp[i],
                self.kd[i],
                self.f0[i],
                self.tanh_slope[i],
                self.km[i],
                self.k[i],
            );
            match a.uncertainty_bound.or(a.disturbance_bound) {
                Some(r) => {
                    let bb = k / r;
                    for c in pd_estimator_conditions(kp, kd, f0, bb, r, l, km) {
                        out.push(row(&b, &c, format!("r = {r}, b = k/r = {bb}")));
                    }
                    let disc = (kd + f0) * (kd + f0) - 4.0 * kp;
                    if disc > 0.0 {
                        let ki = 0.5 * (kd + f0) + 0.5 * disc.sqrt();
                        if let Some(m) = pd_estimator_bound(ki, bb, r, l, km) {
                            out.push(CheckRow {
                                block: b.clone(),
                                id: "c8_bound_25".into(),
                                inequality: "|s| <= m, m the root of ki|x| + b r tanh(L|x|) - r - L b r^2/KM (seed 001 (25))"
                                    .into(),
                                verdict: "value".into(),
                                lhs: None,
                                rhs: Some(m),
                                margin: None,
                                note: format!("m = {m:.6e}; |x1 - xr| <= m / l with l = {:.6}", 0.5 * (kd + f0) - 0.5 * disc.sqrt()),
                                kind: "value".into(),
                            });
                        }
                    }
                }
                None => {
                    let c = pd_estimator_conditions(kp, kd, f0, 2.0, 1.0, l, km)[0];
                    out.push(row(&b, &c, ""));
                    out.push(missing(
                        &b,
                        "c8_km",
                        "KM > L b r^2 and the bound (25)",
                        "disturbance_bound (r)",
                    ));
                }
            }
        }
    }
}

/// The law of every run of a lockstep group: the gains in lanes, the sign and discretization
/// shared.
fn lanes(each: &[&Block<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: fn(&PdUncertaintyEstimatorParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = Block::new(PdUncertaintyEstimatorParams {
        kp: p(|q| q.kp),
        kd: p(|q| q.kd),
        f0: p(|q| q.f0),
        tanh_slope: p(|q| q.tanh_slope),
        km: p(|q| q.km),
        k: p(|q| q.k),
        sign: same(each, |b| b.params().sign)?,
        sample_time: p(|q| q.sample_time),
        discretization: same(each, |b| b.params().discretization)?,
        initial_estimate: p(|q| q.initial_estimate),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
