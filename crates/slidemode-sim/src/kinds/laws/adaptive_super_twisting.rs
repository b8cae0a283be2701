//! `kind = "adaptive_super_twisting"`: C5, the adaptive-gain super-twisting of Shtessel et al.
//! 2012 (seed 002), with the detector or as Corollary 1
//! ([`slidemode_core::controllers::AdaptiveSuperTwisting`]).

use serde::Deserialize;
use slidemode_core::controllers::{
    AdaptiveSuperTwisting as Block, AdaptiveSuperTwistingParams, GainAdaptation,
};
use slidemode_core::ParamError;

use super::super_twisting::{surface, SURFACE_KEYS};
use super::{on_channel, on_law, BuiltLaw, Channels, LawContext, LawKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;

/// `[controller.law] kind = "adaptive_super_twisting"`; one tuning for every channel.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSuperTwisting {
    /// `ε` (β = 2εα).
    pub epsilon: f64,
    /// `γ1`.
    pub gamma1: f64,
    /// `ω1`.
    pub omega1: f64,
    /// `α_m`.
    pub alpha_min: f64,
    /// `η`.
    pub eta: f64,
    /// Band `μ`.
    pub mu: f64,
    /// `α(0)`.
    pub alpha_initial: f64,
    /// `false`: Corollary 1 (no detector). Default true.
    #[serde(default)]
    pub detector: Option<bool>,
    /// Weight of e in σ, per channel.
    pub error_gain: Vec<f64>,
    /// Weight of ė in σ, per channel.
    pub rate_gain: Vec<f64>,
}

impl LawKind for AdaptiveSuperTwisting {
    const NAME: &'static str = "adaptive_super_twisting";
    const SUMMARY: &'static str =
        "C5 adaptive-gain super-twisting (Shtessel 2012), detector or Corollary 1";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "epsilon",
            "number",
            "-",
            "> 0",
            "epsilon of beta = 2 epsilon alpha (seed 002 (16))",
            "1.0",
        ),
        KeyDoc::required(
            "gamma1",
            "number",
            "-",
            "> 0",
            "gamma1 of the gain law (seed 002 (17))",
            "2.0",
        ),
        KeyDoc::required(
            "omega1",
            "number",
            "-",
            "> 0",
            "omega1 of the gain law (seed 002 (17))",
            "200.0",
        ),
        KeyDoc::required(
            "alpha_min",
            "number",
            "input/sqrt(sigma unit)",
            "> 0",
            "floor alpha_m of the adapted gain",
            "0.01",
        ),
        KeyDoc::required("eta", "number", "-", "> 0", "eta of the gain law", "0.01"),
        KeyDoc::required(
            "mu",
            "number",
            "sigma unit",
            ">= 0",
            "band mu of the real-sliding detector |sigma| <= mu",
            "0.7",
        ),
        KeyDoc::required(
            "alpha_initial",
            "number",
            "input/sqrt(sigma unit)",
            ">= alpha_min",
            "alpha(0)",
            "0.01",
        ),
        KeyDoc::optional(
            "detector",
            "boolean",
            "-",
            "true",
            "true | false",
            "false: Corollary 1 (the gain law without the band detector)",
            "true",
        ),
        SURFACE_KEYS[0],
        SURFACE_KEYS[1],
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let adaptation = if self.detector.unwrap_or(true) {
            GainAdaptation::Detector
        } else {
            GainAdaptation::NoDetector
        };
        let blocks = (0..n)
            .map(|i| {
                let params = AdaptiveSuperTwistingParams {
                    epsilon: self.epsilon,
                    gamma1: self.gamma1,
                    omega1: self.omega1,
                    alpha_min: self.alpha_min,
                    eta: self.eta,
                    mu: self.mu,
                    alpha_initial: self.alpha_initial,
                    adaptation,
                    surface: surface(&self.error_gain, &self.rate_gain, n, i)?,
                    sample_time: ctx.sample_time,
                };
                Block::new(params).map_err(|e: ParamError| {
                    if matches!(e.name(), "error_gain" | "rate_gain") {
                        on_channel(i)(e)
                    } else {
                        on_law(e)
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BuiltLaw::Channels(Box::new(Channels::new(blocks))))
    }
}
