//! `kind = "plant"`: `u = B(y_m) ν` with the plant's nominal input matrix.

use serde::Deserialize;

use super::{BuiltInputGain, InputGainContext, InputGainKind};
use crate::engine::controller::InputGain;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;

/// `[controller] input_gain = { kind = "plant" }`: `u = B(y_m) ν` with the plant's nominal
/// input matrix (J, M(q), J/ku): seed 000's "−J(...)" and "M(q)(...)".
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantInputGain {}

impl InputGainKind for PlantInputGain {
    const NAME: &'static str = "plant";
    const SUMMARY: &'static str =
        "premultiply by the plant's nominal input matrix (J, M(q), J/ku), seed 000";
    const KEYS: &'static [KeyDoc] = crate::kinds::registry::generated_keys!(PlantInputGain);

    fn build(&self, ctx: &InputGainContext) -> Result<BuiltInputGain, ScenarioError> {
        let mut probe = vec![0.0; ctx.inputs * ctx.channels];
        let y0 = vec![0.0; ctx.channels];
        if !ctx.plant.input_matrix(&y0, &mut probe) {
            return Err(ScenarioError::new(
                "controller.input_gain",
                "this plant has no nominal input matrix; use kind = \"constant\"",
            ));
        }
        Ok(BuiltInputGain(InputGain::Plant))
    }
}
