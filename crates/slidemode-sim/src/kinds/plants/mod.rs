//! The plants a scenario can name (`[plant] kind = "..."`), one file each.
//!
//! A plant kind is a parameter struct (serde, `deny_unknown_fields`) that implements
//! [`PlantKind`]: its name, one-line summary and per-key documentation (generated from the
//! struct's fields and doc comments, `generated_keys!` of `kinds/registry.rs`), its builder
//! into a [`Plant`] and, for the plants the lockstep runs in lanes, the same plant over lanes
//! ([`crate::lane_blocks::Lane`]) from the same parameter function. The `kinds!` list below is
//! the one line a new kind adds; it generates the module declaration, the catalog rows and the
//! deserializer dispatch. The model itself lives in `slidemode-plants`. See `docs/how-to-add-a-kind.md`.

use std::fmt;

use slidemode_core::dual::Dual;
use slidemode_core::{ParamError, Real};
use slidemode_plants::Plant;

use crate::engine::lanes::Lanes;

use crate::engine::lane_blocks::PlantLanes;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;

/// A built plant, shareable between threads.
pub type BoxedPlant = Box<dyn Plant<f64> + Send + Sync>;

pub use crate::engine::lane_blocks::LanePlant;

/// A plant a program supplies for a `kind = "external"` scenario (see
/// [`crate::build_with_plant`]).
pub type ExternalPlant = BoxedPlant;

/// What a plant kind declares; implemented by its parameter struct.
pub trait PlantKind:
    serde::de::DeserializeOwned + Clone + PartialEq + fmt::Debug + Send + Sync + 'static
{
    /// The `kind` value, e.g. `pendulum`.
    const NAME: &'static str;
    /// One line: what it is, its signals and its source.
    const SUMMARY: &'static str;
    /// Every key of the table besides `kind`.
    const KEYS: &'static [KeyDoc];
    /// What keys cannot say, printed after them by `slidemode list plant.KIND` (default none).
    const GUIDE: &'static str = "";

    /// The plant, its parameters validated (errors name `plant.KEY`).
    fn build(&self) -> Result<BoxedPlant, ScenarioError>;

    /// `plant.initial_state` as written (its length and values are checked against the
    /// built plant's states by the caller).
    fn initial_state(&self) -> &[f64];

    /// The plant and its initial state: [`PlantKind::build`] and [`PlantKind::initial_state`]
    /// by default; a kind whose `x(0)` comes from the model itself (an FMU's initialization)
    /// overrides it.
    fn build_initial(&self) -> Result<(BoxedPlant, Vec<f64>), ScenarioError> {
        Ok((self.build()?, self.initial_state().to_vec()))
    }

    /// What the kind opens once and shares between the runs of a batch (an FMU's unpacked
    /// folder and loaded library): a batch holds it while its runs build their plants, so that
    /// they do not open it again; default none.
    fn shared(&self) -> Result<Option<SharedResource>, ScenarioError> {
        Ok(None)
    }

    /// A plant a program supplies in place of [`PlantKind::build`], checked against the
    /// table (only `external` takes one).
    fn supplied(&self, plant: ExternalPlant) -> Result<BoxedPlant, ScenarioError> {
        let _ = plant;
        Err(ScenarioError::new(
            "plant.kind",
            "a plant was supplied, so the scenario's [plant] must be `kind = \"external\"`",
        ))
    }

    /// Why the plant's output rate is undefined (a feedthrough), for `derivative.kind =
    /// "measured"`; `None` (the default) when it is defined.
    fn output_rate_undefined(&self) -> Option<String> {
        None
    }

    /// Whether `slidemode linearize` may difference the built plant's `rhs` and `output` when
    /// the kind has no generic form: `Ok(())` for a smooth model behind compiled code (an
    /// FMU's model exchange), else why not (the default).
    fn differences(&self) -> Result<(), String> {
        Err("its right-hand side is not one slidemode can difference".into())
    }

    /// The plant over any scalar `T` from the parameters of the runs `each`, each numeric
    /// parameter lifted by `lift` (lanes: lane `j` from `each[j]`, the lockstep's plant; a
    /// dual number's constant from one run, `slidemode linearize`'s), for the kinds whose
    /// model is generic over its scalar; `None` (the default) when the kind has no generic
    /// form or the runs differ in more than numbers.
    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let _ = (each, lift);
        None
    }
}

/// A resource shared by the runs of a batch ([`PlantKind::shared`]).
pub type SharedResource = std::sync::Arc<dyn std::any::Any + Send + Sync>;

/// A plant over the scalar `T`.
pub type GenericPlant<T> = Box<dyn Plant<T> + Send + Sync>;

/// How a numeric parameter of every run becomes one value of `T` ([`PlantKind::generic`]).
pub struct Lift<'a, T>(pub &'a dyn Fn(&[f64]) -> T);

impl<T> Lift<'_, T> {
    /// `f` of every run, lifted.
    pub fn gather<S: ?Sized>(&self, each: &[&S], f: impl Fn(&S) -> f64) -> T {
        let values: Vec<f64> = each.iter().map(|s| f(s)).collect();
        (self.0)(&values)
    }
}

/// [`PlantKind`] without its type, for [`PlantSpec`].
trait AnyPlant: fmt::Debug + Send + Sync {
    crate::kinds::registry::erased_declarations!(AnyPlant);
    fn build_initial(&self) -> Result<(BoxedPlant, Vec<f64>), ScenarioError>;
    fn shared(&self) -> Result<Option<SharedResource>, ScenarioError>;
    fn initial_state(&self) -> &[f64];
    fn supplied(&self, plant: ExternalPlant) -> Result<BoxedPlant, ScenarioError>;
    fn output_rate_undefined(&self) -> Option<String>;
    fn differences(&self) -> Result<(), String>;
    fn lanes(&self, each: &[&PlantSpec]) -> Option<LanePlant>;
    fn dual(&self) -> Option<GenericPlant<Dual>>;
}

impl<K: PlantKind> AnyPlant for K {
    crate::kinds::registry::erased_methods!(AnyPlant);
    fn build_initial(&self) -> Result<(BoxedPlant, Vec<f64>), ScenarioError> {
        PlantKind::build_initial(self)
    }
    fn shared(&self) -> Result<Option<SharedResource>, ScenarioError> {
        PlantKind::shared(self)
    }
    fn initial_state(&self) -> &[f64] {
        PlantKind::initial_state(self)
    }
    fn supplied(&self, plant: ExternalPlant) -> Result<BoxedPlant, ScenarioError> {
        PlantKind::supplied(self, plant)
    }
    fn output_rate_undefined(&self) -> Option<String> {
        PlantKind::output_rate_undefined(self)
    }
    fn differences(&self) -> Result<(), String> {
        PlantKind::differences(self)
    }
    fn lanes(&self, each: &[&PlantSpec]) -> Option<LanePlant> {
        let each: Vec<&K> = each.iter().map(|s| s.get::<K>()).collect::<Option<_>>()?;
        K::generic(
            &each,
            &Lift(&|v: &[f64]| Lanes(core::array::from_fn(|j| v[j]))),
        )
    }
    fn dual(&self) -> Option<GenericPlant<Dual>> {
        K::generic(&[self], &Lift(&|v: &[f64]| Dual::constant(v[0])))
    }
}

/// One catalog line per plant kind, with its keys.
#[derive(Debug, Clone, Copy)]
pub struct PlantEntry {
    /// The `kind` value.
    pub name: &'static str,
    /// One line.
    pub summary: &'static str,
    /// Its keys.
    pub keys: &'static [KeyDoc],
    /// [`PlantKind::GUIDE`].
    pub guide: &'static str,
}

/// A plant's catalog row, from its [`PlantKind`].
macro_rules! plant_entry {
    ($module:ident :: $kind:ident) => {
        PlantEntry {
            name: <$module::$kind as PlantKind>::NAME,
            summary: <$module::$kind as PlantKind>::SUMMARY,
            keys: <$module::$kind as PlantKind>::KEYS,
            guide: <$module::$kind as PlantKind>::GUIDE,
        }
    };
}

pub mod electropneumatic_pre_feedback;
pub mod signal_tables;

crate::kinds::registry::kinds! {
    spec PlantSpec: dyn AnyPlant, trait PlantKind, expecting "a plant table with `kind`";
    names PLANT_NAMES; entries PLANTS: PlantEntry = plant_entry;
    pendulum::PendulumSpec,
    two_link_arm::TwoLinkArmSpec,
    electropneumatic_actuator::ElectropneumaticSpec,
    hydraulic_manipulator::HydraulicManipulatorSpec,
    double_integrator::DoubleIntegratorSpec,
    cart_pole::CartPoleSpec,
    crane::CraneSpec,
    double_pendulum_crane::DoublePendulumCraneSpec,
    quadrotor::QuadrotorSpec,
    pmsm::PmsmSpec,
    surface_vessel::SurfaceVesselSpec,
    state_space::StateSpaceSpec,
    external::ExternalPlantSpec,
    dc_motor_pendulum::DcMotorPendulumSpec,
    van_der_pol::VanDerPolSpec,
    equations::EquationsSpec,
    fmu::FmuSpec,
}

impl PlantSpec {
    /// The plant and its initial state, checked: `supplied` is the plant a program gives for
    /// an `external` table (refused for every other kind).
    pub fn build(
        &self,
        supplied: Option<ExternalPlant>,
    ) -> Result<(BoxedPlant, Vec<f64>), ScenarioError> {
        let (plant, x0) = match supplied {
            None => self.0.build_initial()?,
            Some(p) => (self.0.supplied(p)?, self.0.initial_state().to_vec()),
        };
        let names: Vec<&str> = plant.states().iter().map(|s| s.name).collect();
        if x0.len() != names.len() {
            return Err(ScenarioError::new(
                "plant.initial_state",
                format!(
                    "must have {} entries ({}), got {}",
                    names.len(),
                    names.join(", "),
                    x0.len()
                ),
            ));
        }
        for (i, v) in x0.iter().enumerate() {
            finite(&format!("plant.initial_state[{i}]"), *v)?;
        }
        Ok((plant, x0))
    }

    /// See [`PlantKind::shared`].
    pub fn shared(&self) -> Result<Option<SharedResource>, ScenarioError> {
        self.0.shared()
    }

    /// The plant over dual numbers ([`PlantKind::generic`]), for automatic differentiation;
    /// `None` when the kind has no generic form.
    pub fn dual(&self) -> Option<GenericPlant<Dual>> {
        self.0.dual()
    }

    /// See [`PlantKind::output_rate_undefined`].
    pub fn output_rate_undefined(&self) -> Option<String> {
        self.0.output_rate_undefined()
    }

    /// See [`PlantKind::differences`].
    pub fn differences(&self) -> Result<(), String> {
        self.0.differences()
    }
}

impl PlantLanes for PlantSpec {
    /// See [`PlantKind::generic`] (lifted into lanes); `None` when the runs' plants are of
    /// different kinds.
    fn lanes(&self, each: &[&dyn PlantLanes]) -> Option<LanePlant> {
        let specs: Vec<&PlantSpec> = each
            .iter()
            .map(|p| p.as_any().downcast_ref::<PlantSpec>())
            .collect::<Option<_>>()?;
        self.0.lanes(&specs)
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

// ---- helpers the plant files share ----

use crate::language::values::finite;

/// A constructor's error on a key of the plant table: `plant.NAME`.
pub(crate) fn on_plant(e: ParamError) -> ScenarioError {
    ScenarioError::from_param("plant", e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_plant_kind_has_a_documented_catalog_row_and_a_unique_name() {
        let mut seen = std::collections::BTreeSet::new();
        for p in PLANTS {
            assert!(seen.insert(p.name), "{} is registered twice", p.name);
            assert!(!p.summary.is_empty(), "{} has no summary", p.name);
            assert!(!p.keys.is_empty(), "{} documents no key", p.name);
            let row = crate::scenario::catalog::catalog()
                .iter()
                .find(|e| e.key == "plant.kind" && e.kind == p.name)
                .unwrap_or_else(|| panic!("{} is not in the catalog", p.name));
            assert!(row.documented && row.keys == p.keys, "{}", p.name);
        }
        assert_eq!(PLANT_NAMES.len(), PLANTS.len());
    }
}
