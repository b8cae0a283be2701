//! The controller laws a scenario can name (`[controller.law] kind = "..."`), one file each.
//!
//! A law kind is a parameter struct (serde, `deny_unknown_fields`) that implements [`LawKind`]:
//! its name, one-line summary and per-key documentation (what `slidemode list KIND` prints and
//! `slidemode new KIND` turns into a template), its builder into the loop and its `slidemode
//! check` conditions. The `registry!` list below is the one line a new kind adds; it generates
//! the module declaration, the catalog and the deserializer dispatch. See
//! `docs/how-to-add-a-kind.md`.
//!
//! The loop holds the built law as one [`LawStage`] (all channels of one law type, monomorphic
//! inside): one dynamic call per stage evaluation for every channel, where the per-channel
//! `match` used to be.

use std::fmt;

use crate::kinds::conditions::AssumptionsSpec;
use crate::kinds::conditions::CheckRow;
use crate::kinds::discretization::DiscretizationSpec;
use crate::kinds::plants::PlantSpec;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;

pub use crate::engine::law_stage::{
    Channels, DiscreteChannels, FromLawInput, LawInput, LawStage, MeasuredStateLaw, WholePlantLaw,
};

/// What a law kind declares; implemented by its parameter struct.
pub trait LawKind:
    serde::de::DeserializeOwned + Clone + PartialEq + fmt::Debug + Send + Sync + 'static
{
    /// The `kind` value, e.g. `super_twisting`.
    const NAME: &'static str;
    /// One line: what it is, with its source.
    const SUMMARY: &'static str;
    /// Every key of the table besides `kind`.
    const KEYS: &'static [KeyDoc];
    /// Tagged sub-tables and their kinds (`surface = { kind = .. }` of `smc`).
    const NESTED: &'static [Nested] = &[];
    /// The scenario `slidemode new` puts the law in, without `[controller.law]` (ends in the
    /// `[controller]` table).
    const TEMPLATE_SETUP: &'static str = DOUBLE_INTEGRATOR_SETUP;
    /// Whether the template samples the controller (laws that are discrete by design).
    const TEMPLATE_SAMPLED: bool = false;

    /// One law per channel (or the whole-plant stage), validated.
    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError>;

    /// The gain conditions of `slidemode check` (default: none).
    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        let _ = (ctx, out);
    }
}

/// The closed loop a law template sits in by default: the benchmark double integrator tracking
/// `sin t` under a matched `0.5 sin 2t`, measured velocity, continuous controller.
pub const DOUBLE_INTEGRATOR_SETUP: &str = r#"[simulation]
integrator = "rk4"   # rk4 | euler
dt = 1e-4            # [s]
duration = 10.0      # [s]

[plant]
kind = "double_integrator"   # x'' = u + d (plants-m2 P6); `slidemode list plant.kind` for others
order = 2
initial_state = [0.5, 0.0]

[[disturbance]]
kind = "sine"        # matched, |d| <= 0.5, |d'| <= 1
amplitude = 0.5
angular_frequency = 2.0

[[reference]]
kind = "sine"
amplitude = 1.0
angular_frequency = 1.0

[derivative]
kind = "measured"    # ideal velocity; or backward_difference, super_twisting, levant, ...

[controller]
# sample_time = 1e-3   # sampled-data controller with ZOH (then set discretization where asked)
"#;

/// What a builder may read besides its own parameters.
pub struct LawContext<'a> {
    /// Plant outputs = law channels.
    pub channels: usize,
    /// `controller.sample_time`, or `simulation.dt` for a continuous law.
    pub sample_time: f64,
    /// Whether `controller.sample_time` is set.
    pub sampled: bool,
    /// The plant (for laws written for one plant, such as C9); `None` outside a scenario.
    pub plant: Option<&'a PlantSpec>,
    /// Whether the derivative source also estimates `ë` (a Levant differentiator of order ≥ 2),
    /// which laws of relative degree 3 read.
    pub second_derivative: bool,
}

/// What a check may read besides the law's own parameters.
pub struct CheckContext<'a> {
    /// `controller.sample_time`.
    pub sample_time: Option<f64>,
    /// The scenario's stated bounds.
    pub assumptions: &'a AssumptionsSpec,
    /// `(e(0), ė(0))` per channel as the built loop first sees them (`None`: it does not build).
    pub initial_errors: Option<&'a [(f64, f64)]>,
}

/// A built law.
pub enum BuiltLaw {
    /// One law per channel.
    Channels(Box<dyn LawStage>),
    /// One law for the whole plant.
    Whole(Box<dyn WholePlantLaw>),
    /// A sampled law on the measured plant state (C9: the whole manipulator).
    MeasuredState(Box<dyn MeasuredStateLaw>),
}

impl LawSpec {
    pub(crate) fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        self.0.build(ctx)
    }
    pub(crate) fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        self.0.conditions(ctx, out)
    }
}

/// [`LawKind`] without its type, for [`LawSpec`].
trait AnyLaw: fmt::Debug + Send + Sync {
    crate::kinds::registry::erased_declarations!(AnyLaw);
    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError>;
    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>);
}

impl<K: LawKind> AnyLaw for K {
    crate::kinds::registry::erased_methods!(AnyLaw);
    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        LawKind::build(self, ctx)
    }
    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        LawKind::conditions(self, ctx, out)
    }
}

/// A tagged sub-table of a law (`controller.law.smc.surface`) and its kinds: `(kind, summary,
/// keys)`.
#[derive(Debug, Clone, Copy)]
pub struct Nested {
    /// The key of the sub-table, e.g. `surface`.
    pub key: &'static str,
    /// Its kinds.
    pub kinds: &'static [(&'static str, &'static str, &'static [KeyDoc])],
}

/// One catalog line per kind, with its keys.
#[derive(Debug, Clone, Copy)]
pub struct LawEntry {
    /// The `kind` value.
    pub name: &'static str,
    /// One line.
    pub summary: &'static str,
    /// Its keys.
    pub keys: &'static [KeyDoc],
    /// Its tagged sub-tables.
    pub nested: &'static [Nested],
    /// The rest of its `slidemode new` template.
    pub setup: &'static str,
    /// Whether its template samples the controller.
    pub sampled: bool,
}

/// A law's catalog row, from its [`LawKind`].
macro_rules! law_entry {
    ($module:ident :: $kind:ident) => {
        LawEntry {
            name: <$module::$kind as LawKind>::NAME,
            summary: <$module::$kind as LawKind>::SUMMARY,
            keys: <$module::$kind as LawKind>::KEYS,
            nested: <$module::$kind as LawKind>::NESTED,
            setup: <$module::$kind as LawKind>::TEMPLATE_SETUP,
            sampled: <$module::$kind as LawKind>::TEMPLATE_SAMPLED,
        }
    };
}

crate::kinds::registry::kinds! {
    spec LawSpec: dyn AnyLaw, trait LawKind, expecting "a law table with `kind`";
    names LAW_NAMES; entries LAWS: LawEntry = law_entry;
    pid::Pid,
    sliding_mode::SlidingMode,
    twisting::Twisting,
    super_twisting::SuperTwisting,
    adaptive_super_twisting::AdaptiveSuperTwisting,
    adaptive_twisting::AdaptiveTwisting,
    sliding_pd::SlidingPd,
    pd_uncertainty_estimator::PdUncertaintyEstimator,
    backstepping_super_twisting::BacksteppingSuperTwisting,
    smc::Smc,
    quasi_continuous::QuasiContinuous,
    nested::Nested,
    fixed_time::FixedTime,
    discrete_reaching::DiscreteReaching,
    dynamic::Dynamic,
    lqr::Lqr,
    hierarchical::Hierarchical,
}

/// One channel of any law outside a scenario (the Python package's `Law` block): `text` is the
/// law's table as TOML (`kind = "smc"`, its keys; a plain number where the key takes a
/// per-channel list), sampled at `sample_time`. Errors name the key without the
/// `controller.law.` prefix.
pub fn single_channel(text: &str, sample_time: f64) -> Result<Box<dyn LawStage>, ScenarioError> {
    let strip = |e: ScenarioError| {
        let path = e
            .path
            .strip_prefix("controller.law.")
            .unwrap_or(&e.path)
            .to_string();
        let path = if path == "controller.law" {
            String::new()
        } else {
            path
        };
        ScenarioError::new(path, e.message)
    };
    let mut table = crate::language::parse::parse_table(text)?;
    let kind = table
        .get("kind")
        .and_then(|k| k.as_str())
        .unwrap_or_default()
        .to_string();
    if let Some(law) = LAWS.iter().find(|l| l.name == kind) {
        as_lists(&mut table, law.keys);
        for nested in law.nested {
            if let Some(toml::Value::Table(t)) = table.get_mut(nested.key) {
                let sub = t
                    .get("kind")
                    .and_then(|k| k.as_str())
                    .unwrap_or_default()
                    .to_string();
                if let Some((_, _, keys)) = nested.kinds.iter().find(|(k, ..)| *k == sub) {
                    as_lists(t, keys);
                }
            }
        }
    }
    let mut wrapper = toml::Table::new();
    let mut controller = toml::Table::new();
    controller.insert("law".into(), toml::Value::Table(table));
    wrapper.insert("controller".into(), toml::Value::Table(controller));
    #[derive(serde::Deserialize)]
    struct Controller {
        law: LawSpec,
    }
    #[derive(serde::Deserialize)]
    struct Wrapper {
        controller: Controller,
    }
    let w: Wrapper = crate::language::parse::deserialize_table(wrapper).map_err(strip)?;
    let ctx = LawContext {
        channels: 1,
        sample_time,
        sampled: true,
        plant: None,
        second_derivative: true,
    };
    if !(sample_time.is_finite() && sample_time > 0.0) {
        return Err(ScenarioError::new(
            "sample_time",
            format!("must be a positive number of seconds, got {sample_time}"),
        ));
    }
    match w.controller.law.build(&ctx).map_err(strip)? {
        BuiltLaw::Channels(stage) => Ok(stage),
        BuiltLaw::MeasuredState(_) | BuiltLaw::Whole(_) => Err(ScenarioError::new(
            "kind",
            "this law acts on a whole plant, not on one channel",
        )),
    }
}

/// Wraps the plain numbers of the keys documented as per-channel lists into one-element lists.
fn as_lists(table: &mut toml::Table, keys: &[KeyDoc]) {
    for k in keys.iter().filter(|k| k.ty == "list") {
        if let Some(v) = table.get_mut(k.name) {
            if v.is_float() || v.is_integer() {
                *v = toml::Value::Array(vec![v.clone()]);
            }
        }
    }
}

// ---- helpers the law files share ----

/// `controller.law.KEY`.
pub(crate) fn law_key(name: &str) -> String {
    format!("controller.law.{name}")
}

/// A per-channel list of the right length.
pub(crate) fn per_channel<'a>(
    name: &str,
    values: &'a [f64],
    n: usize,
) -> Result<&'a [f64], ScenarioError> {
    if values.len() != n {
        return Err(ScenarioError::new(
            law_key(name),
            format!(
                "must have {n} entries (one per plant output), got {}",
                values.len()
            ),
        ));
    }
    Ok(values)
}

/// A constructor's error on channel `i`: `controller.law.NAME[i]`.
pub(crate) fn on_channel(i: usize) -> impl Fn(slidemode_core::ParamError) -> ScenarioError {
    move |e| {
        ScenarioError::new(
            format!("controller.law.{}[{i}]", e.name()),
            e.describe().to_string(),
        )
    }
}

/// A constructor's error on a shared (scalar) key: `controller.law.NAME`.
pub(crate) fn on_law(e: slidemode_core::ParamError) -> ScenarioError {
    ScenarioError::from_param("controller.law", e)
}

/// The named scheme of a law that has more than one discrete form: required when sampled,
/// refused when continuous.
pub(crate) fn discretization(
    ctx: &LawContext,
    d: Option<DiscretizationSpec>,
    valid: &str,
) -> Result<slidemode_core::discretization::Discretization, ScenarioError> {
    use slidemode_core::discretization::Discretization;
    let path = "controller.law.discretization";
    match (ctx.sampled, d) {
        (true, Some(d)) => Ok(Discretization::from(d)),
        (true, None) => Err(ScenarioError::new(
            path,
            format!("needed with controller.sample_time; valid: {valid}"),
        )),
        (false, Some(_)) => Err(ScenarioError::new(
            path,
            "applies only with controller.sample_time (a continuous law is integrated with the plant)",
        )),
        (false, None) => Ok(Discretization::ExplicitEuler),
    }
}
