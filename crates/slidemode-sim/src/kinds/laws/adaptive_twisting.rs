//! `kind = "adaptive_twisting"`: C6, the adaptive twisting of Taleb et al. 2013 (seed 003):
//! detector, gradual law and leap, discrete at `controller.sample_time` = τ
//! ([`slidemode_core::controllers::AdaptiveTwisting`]).

use serde::Deserialize;
use slidemode_core::analysis::conditions::adaptive_twisting_q_condition;
use slidemode_core::controllers::{
    AdaptiveTwisting as Block, AdaptiveTwistingParams, RateSignSource,
};

use super::{on_channel, on_law, BuiltLaw, CheckContext, DiscreteChannels, LawContext, LawKind};
use crate::kinds::conditions::{row, CheckRow};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;

/// `[controller.law] kind = "adaptive_twisting"`; one tuning for every channel; `s = e`,
/// `ṡ = ė`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveTwisting {
    /// `N_T` \[samples\].
    pub window: usize,
    /// `μ`.
    pub mu: f64,
    /// `λ`.
    pub lambda: f64,
    /// `λ_m`.
    pub lambda_m: f64,
    /// `q`.
    pub q: f64,
    /// `K_m`.
    pub k_m: f64,
    /// `K_mm`.
    pub k_mm: f64,
    /// `β`.
    pub beta: f64,
    /// `K(0)`.
    pub k_initial: f64,
    /// `rate` (5, default) or `difference` (12).
    #[serde(default)]
    pub rate_sign: Option<RateSignSpec>,
}

/// C6's second relay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RateSignSpec {
    /// `sign ṡ`.
    Rate,
    /// `sign(s_i − s_{i−1})`.
    Difference,
}

impl LawKind for AdaptiveTwisting {
    const NAME: &'static str = "adaptive_twisting";
    const SUMMARY: &'static str =
        "C6 adaptive twisting (Taleb 2013): detector, gradual law, leap; discrete at tau";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "window",
            "integer",
            "samples",
            "1..=64",
            "N_T, the window of the sliding detector (seed 003)",
            "10",
        ),
        KeyDoc::required("mu", "number", "-", "> 0", "detector constant mu", "50.0"),
        KeyDoc::required(
            "lambda",
            "number",
            "1/s",
            "> 0",
            "lambda of the gradual gain law",
            "20.0",
        ),
        KeyDoc::required(
            "lambda_m",
            "number",
            "input/s",
            "> 0",
            "lambda_m of the gradual gain law",
            "20.0",
        ),
        KeyDoc::required(
            "q",
            "number",
            "-",
            "> 1",
            "leap factor q (slidemode check: the q condition)",
            "8.0",
        ),
        KeyDoc::required("k_m", "number", "input", "> k_mm", "K_m", "50.0"),
        KeyDoc::required(
            "k_mm",
            "number",
            "input",
            "> 0",
            "K_mm, the gain floor",
            "1.0",
        ),
        KeyDoc::required(
            "beta",
            "number",
            "-",
            "[0.5, 1)",
            "beta of the gradual law",
            "0.6666666666666666",
        ),
        KeyDoc::required("k_initial", "number", "input", "> 0", "K(0)", "1.0"),
        KeyDoc::optional(
            "rate_sign",
            "string",
            "-",
            "\"rate\"",
            "rate | difference",
            "second relay: sign(ds) (seed 003 (5)) or sign(s_i - s_i-1) (12)",
            "\"rate\"",
        ),
    ];

    const TEMPLATE_SAMPLED: bool = true;

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let rate_sign = match self.rate_sign {
            Some(RateSignSpec::Difference) => RateSignSource::Difference,
            _ => RateSignSource::Rate,
        };
        let blocks = (0..ctx.channels)
            .map(|i| {
                Block::new(AdaptiveTwistingParams {
                    sample_time: ctx.sample_time,
                    window: self.window,
                    mu: self.mu,
                    lambda: self.lambda,
                    lambda_m: self.lambda_m,
                    q: self.q,
                    k_m: self.k_m,
                    k_mm: self.k_mm,
                    beta: self.beta,
                    k_initial: self.k_initial,
                    rate_sign,
                })
                .map_err(|e| {
                    if e.name() == "sample_time" {
                        on_channel(i)(e)
                    } else {
                        on_law(e)
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BuiltLaw::Channels(Box::new(DiscreteChannels::new(blocks))))
    }

    fn conditions(&self, _ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        out.push(row(
            "controller.law",
            &adaptive_twisting_q_condition(self.q, self.beta),
            format!("q = {}, beta = {}", self.q, self.beta),
        ));
    }
}
