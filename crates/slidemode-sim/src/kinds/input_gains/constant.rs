//! `kind = "constant"`: `u_i = values_i ν_i`.

use serde::Deserialize;

use super::{BuiltInputGain, InputGainContext, InputGainKind};
use crate::engine::controller::InputGain;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::language::values::{finite, per_channel};

/// `[controller] input_gain = { kind = "constant" }`: `u_i = values_i ν_i`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantInputGain {
    /// One gain per channel \[-\] (e.g. [1.0]).
    pub values: Vec<f64>,
}

impl InputGainKind for ConstantInputGain {
    const NAME: &'static str = "constant";
    const SUMMARY: &'static str = "premultiply each channel by a constant gain";
    const KEYS: &'static [KeyDoc] = crate::kinds::registry::generated_keys!(ConstantInputGain);

    fn build(&self, ctx: &InputGainContext) -> Result<BuiltInputGain, ScenarioError> {
        let v = per_channel("controller.input_gain.values", &self.values, ctx.channels)?;
        for (i, g) in v.iter().enumerate() {
            finite(&format!("controller.input_gain.values[{i}]"), *g)?;
        }
        Ok(BuiltInputGain(InputGain::Diagonal(v.to_vec())))
    }
}
