//! `kind = "filtered_derivative"`: A4 `s/(τ s + 1)`, continuous or Tustin
//! ([`slidemode_core::differentiators::FilteredDerivative`]).

use serde::Deserialize;
use slidemode_core::differentiators::FilteredDerivative as FilteredDerivativeBlock;

use super::DerivativeStart;
use super::{BuiltDerivative, DerivativeContext, DerivativeKind, SAMPLE_TIME};
use crate::engine::derivative::DerivativeBlock;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;

/// A4 filtered derivative `s/(τ s + 1)`; Tustin when sampled.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilteredDerivative {
    /// `τ` \[s\].
    pub time_constant: f64,
    /// \[s\]; absent: continuous.
    #[serde(default)]
    pub sample_time: Option<f64>,
    /// Continuous form: the filter state at rest on the first sample (default) or at zero.
    #[serde(default)]
    pub start: Option<DerivativeStart>,
}

impl DerivativeKind for FilteredDerivative {
    const NAME: &'static str = "filtered_derivative";
    const SUMMARY: &'static str =
        "A4 filtered derivative s/(tau s + 1); continuous, or Tustin with sample_time";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required("time_constant", "number", "s", "> 0", "tau of s/(tau s + 1) (A4); Tustin when sampled", "0.01"),
        SAMPLE_TIME,
        KeyDoc::optional("start", "string", "-", "\"first_sample\"", "first_sample | zero (continuous form only)", "first_sample: the filter state at rest on the first sample (no start-up kick); zero: at 0", "\"zero\""),
    ];

    fn sample_time(&self) -> Option<f64> {
        self.sample_time
    }

    fn build(&self, ctx: &DerivativeContext) -> Result<Option<BuiltDerivative>, ScenarioError> {
        let (mode, ts) = ctx.timing(self.sample_time)?;
        if self.sample_time.is_some() && self.start.is_some() {
            return Err(ScenarioError::new(
                ctx.at("start"),
                "applies to the continuous form only: the sampled (Tustin) form primes itself \
                 on the first sample (d_0 = 0)",
            ));
        }
        let first_sample = self.start != Some(DerivativeStart::Zero) && self.sample_time.is_none();
        let block = FilteredDerivativeBlock::new(self.time_constant, ts, 0.0)
            .map_err(|e| ctx.in_section(e))?;
        Ok(Some(
            BuiltDerivative::new(DerivativeBlock::Filtered(block), mode).first_sample(first_sample),
        ))
    }
}
