//! `kind = "measured"`: the plant's exact output rate minus the reference rate.

use serde::Deserialize;

use super::{BuiltDerivative, DerivativeContext, DerivativeKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;

/// The plant's exact output rate minus the reference rate (an idealization: no sensor).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measured {}

impl DerivativeKind for Measured {
    const NAME: &'static str = "measured";
    const SUMMARY: &'static str =
        "exact output rate from the plant state (idealized velocity sensor)";
    const KEYS: &'static [KeyDoc] = &[];
    const EXACT_RATE: bool = true;
    const NEEDS_PLANT: bool = true;

    fn sample_time(&self) -> Option<f64> {
        None
    }

    fn build(&self, _ctx: &DerivativeContext) -> Result<Option<BuiltDerivative>, ScenarioError> {
        Ok(None)
    }
}
