//! The input gains a scenario can name (`[controller] input_gain = { kind = "..." }`): how the
//! per-channel laws' `ν` become the plant input `u`, one file each (see [`crate::kinds::laws`] for the
//! pattern).

use std::fmt;

use slidemode_plants::Plant;

use crate::engine::controller::InputGain;
use crate::language::error::ScenarioError;
use crate::language::keys::{Entry, KeyDoc};

/// What an input-gain kind declares; implemented by its parameter struct.
pub trait InputGainKind:
    serde::de::DeserializeOwned + Clone + PartialEq + fmt::Debug + Send + Sync + 'static
{
    /// The `kind` value, e.g. `plant`.
    const NAME: &'static str;
    /// One line: what it is, with its source.
    const SUMMARY: &'static str;
    /// Every key of the table besides `kind`.
    const KEYS: &'static [KeyDoc];

    /// The premultiplication, validated against the plant.
    fn build(&self, ctx: &InputGainContext) -> Result<BuiltInputGain, ScenarioError>;
}

/// What an input-gain builder may read besides its own parameters.
pub struct InputGainContext<'a> {
    /// The plant the gain premultiplies the input of.
    pub plant: &'a dyn Plant<f64>,
    /// Plant outputs = law channels.
    pub channels: usize,
    /// Plant inputs.
    pub inputs: usize,
}

/// An input-gain kind's premultiplication, as the controller applies it.
pub struct BuiltInputGain(pub(crate) InputGain);

impl InputGainSpec {
    pub(crate) fn build(&self, ctx: &InputGainContext) -> Result<BuiltInputGain, ScenarioError> {
        self.0.build(ctx)
    }
}

/// [`InputGainKind`] without its type, for [`InputGainSpec`].
trait AnyInputGain: fmt::Debug + Send + Sync {
    crate::kinds::registry::erased_declarations!(AnyInputGain);
    fn build(&self, ctx: &InputGainContext) -> Result<BuiltInputGain, ScenarioError>;
}

impl<K: InputGainKind> AnyInputGain for K {
    crate::kinds::registry::erased_methods!(AnyInputGain);
    fn build(&self, ctx: &InputGainContext) -> Result<BuiltInputGain, ScenarioError> {
        InputGainKind::build(self, ctx)
    }
}

/// An input-gain kind's catalog row.
macro_rules! input_gain_entry {
    ($module:ident :: $kind:ident) => {
        Entry {
            key: "controller.input_gain.kind",
            kind: <$module::$kind as InputGainKind>::NAME,
            summary: <$module::$kind as InputGainKind>::SUMMARY,
            keys: <$module::$kind as InputGainKind>::KEYS,
            documented: true,
            guide: "",
        }
    };
}

crate::kinds::registry::kinds! {
    spec InputGainSpec: dyn AnyInputGain, trait InputGainKind,
        expecting "an input gain table with `kind`";
    names INPUT_GAIN_NAMES; entries INPUT_GAINS: Entry = input_gain_entry;
    constant::ConstantInputGain,
    plant::PlantInputGain,
}

/// The catalog rows in `slidemode list`'s order, the plant's matrix first. (The registry keeps
/// the order in which serde's errors name the kinds: `constant` or `plant`.)
pub const LISTED: [Entry; 2] = [INPUT_GAINS[1], INPUT_GAINS[0]];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_input_gain_kind_has_a_catalog_row_with_documented_keys() {
        for name in INPUT_GAIN_NAMES {
            let row = crate::scenario::catalog::catalog()
                .iter()
                .find(|e| e.key == "controller.input_gain.kind" && e.kind == *name)
                .unwrap_or_else(|| panic!("no catalog row for input gain {name}"));
            assert!(row.documented, "{name}: keys undocumented");
            assert_eq!(
                row.keys,
                INPUT_GAINS.iter().find(|e| e.kind == *name).unwrap().keys
            );
            assert!(
                row.keys.iter().all(|k| !k.doc.is_empty()),
                "{name}: a key without a doc"
            );
        }
    }
}
