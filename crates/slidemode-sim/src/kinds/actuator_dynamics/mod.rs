//! The actuator dynamics a scenario can name (`[actuator] dynamics = { kind = "..." }`), one
//! file each: its parameters, summary, per-key docs and the dynamics it builds (unit DC gain;
//! see [`crate::kinds::laws`] for the pattern).

use std::fmt;

use crate::engine::actuator::Dynamics;
use crate::language::error::ScenarioError;
use crate::language::keys::{Entry, KeyDoc};

/// What an actuator-dynamics kind declares; implemented by its parameter struct.
pub trait ActuatorDynamicsKind:
    serde::de::DeserializeOwned + Clone + PartialEq + fmt::Debug + Send + Sync + 'static
{
    /// The `kind` value, e.g. `first_order`.
    const NAME: &'static str;
    /// One line: what it is.
    const SUMMARY: &'static str;
    /// Every key of the table besides `kind`.
    const KEYS: &'static [KeyDoc];

    /// The dynamics of every input channel, validated.
    fn build(&self) -> Result<BuiltDynamics, ScenarioError>;
}

/// An actuator-dynamics kind's transfer function, as the actuator stage integrates it.
pub struct BuiltDynamics(pub(crate) Dynamics);

impl DynamicsSpec {
    pub(crate) fn build(&self) -> Result<BuiltDynamics, ScenarioError> {
        self.0.build()
    }
}

/// [`ActuatorDynamicsKind`] without its type, for [`DynamicsSpec`].
trait AnyActuatorDynamics: fmt::Debug + Send + Sync {
    crate::kinds::registry::erased_declarations!(AnyActuatorDynamics);
    fn build(&self) -> Result<BuiltDynamics, ScenarioError>;
}

impl<K: ActuatorDynamicsKind> AnyActuatorDynamics for K {
    crate::kinds::registry::erased_methods!(AnyActuatorDynamics);
    fn build(&self) -> Result<BuiltDynamics, ScenarioError> {
        ActuatorDynamicsKind::build(self)
    }
}

/// An actuator-dynamics kind's catalog row.
macro_rules! dynamics_entry {
    ($module:ident :: $kind:ident) => {
        Entry {
            key: "actuator.dynamics.kind",
            kind: <$module::$kind as ActuatorDynamicsKind>::NAME,
            summary: <$module::$kind as ActuatorDynamicsKind>::SUMMARY,
            keys: <$module::$kind as ActuatorDynamicsKind>::KEYS,
            documented: true,
            guide: "",
        }
    };
}

crate::kinds::registry::kinds! {
    spec DynamicsSpec: dyn AnyActuatorDynamics, trait ActuatorDynamicsKind,
        expecting "an actuator dynamics table with `kind`";
    names DYNAMICS_NAMES; entries DYNAMICS: Entry = dynamics_entry;
    first_order::FirstOrderDynamics,
    second_order::SecondOrderDynamics,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_dynamics_kind_has_a_catalog_row_with_documented_keys() {
        for name in DYNAMICS_NAMES {
            let row = crate::scenario::catalog::catalog()
                .iter()
                .find(|e| e.key == "actuator.dynamics.kind" && e.kind == *name)
                .unwrap_or_else(|| panic!("no catalog row for actuator dynamics {name}"));
            assert!(
                row.documented && !row.keys.is_empty(),
                "{name}: keys undocumented"
            );
            assert!(
                row.keys.iter().all(|k| !k.doc.is_empty()),
                "{name}: a key without a doc"
            );
        }
    }
}
