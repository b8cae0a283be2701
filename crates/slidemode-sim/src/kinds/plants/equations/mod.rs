//! `kind = "equations"`: a plant written in the scenario as expressions,
//! `ẋ = f(t, x, u, w)`, `y = h(t, x, u)`, compiled when the scenario is built.
//!
//! ```toml
//! [plant]
//! kind = "equations"
//! states = ["x", "v"]
//! state_units = ["m", "m/s"]
//! inputs = ["u"]
//! input_units = ["N"]
//! disturbances = ["w"]
//! parameters = { m = 1.0, k = 20.0, c = 0.5 }
//! rhs = ["v", "(u + w - k*x - c*v)/m"]
//! outputs = ["x"]
//! input_matrix = ["m"]
//! initial_state = [0.0, 0.0]
//! ```
//!
//! The grammar is in [`syntax`] (`slidemode list plant.equations` prints it). A name is a
//! state, an input, a disturbance, a parameter, `t` or `pi`; every parameter is a key path
//! (`plant.parameters.m`) for `--set`, sweeps and Python overrides. Checks, each with the key
//! path and the column: the grammar, unknown names (the known ones listed), arity, a name
//! declared twice or reserved, `rhs` not one per state, division by the constant 0, a
//! constant part that is not finite, an output reading a disturbance, `input_matrix` reading
//! more than parameters and the states the outputs are, and a parameter, input or disturbance
//! that no expression reads (a sweep over it, or a command into it, would change nothing).
//!
//! `input_matrix` is the toolkit's `B(y)` (the `external` plant's and the built-in plants'):
//! the gain `u = B(y)·a` that turns a desired output acceleration `a` into the input, as
//! `controller.input_gain = { kind = "plant" }` applies it: `m` for a mass (`J` for the
//! pendulum), row-major inputs × outputs. It may read the parameters and the states that are
//! outputs.
//!
//! The compiled form ([`program`]) runs in the lockstep's lanes: the runs of a sweep that
//! differ only in parameter values share their instructions and get one constant pool per
//! lane.

mod compile;
mod model;
pub mod program;
pub mod syntax;

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use serde::Deserialize;

use super::signal_tables::intern;
use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use slidemode_core::Real;
use crate::kinds::registry::generated_keys;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use compile::{compile, CompileError, Scope, Symbol};
pub use model::{EquationsPlant, Model};
use syntax::{is_name, parse, reserved, NodeKind, Tree};

/// `[plant] kind = "equations"`: a plant written as expressions in the scenario.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquationsSpec {
    /// State names: a letter or `_`, then letters, digits, `_`; not `t`, `pi` or a function
    /// name (e.g. ["x", "v"]).
    pub states: Vec<String>,
    /// Their units, one per state (default `-`) (e.g. ["m", "m/s"]).
    #[serde(default)]
    pub state_units: Option<Vec<String>>,
    /// Input names (e.g. ["u"]).
    pub inputs: Vec<String>,
    /// Their units (default `-`).
    #[serde(default)]
    pub input_units: Option<Vec<String>>,
    /// Disturbance channel names (default none); each is a `[[disturbance]]` signal.
    #[serde(default)]
    pub disturbances: Vec<String>,
    /// Their units (default `-`).
    #[serde(default)]
    pub disturbance_units: Option<Vec<String>>,
    /// Named constants, each a key path (`plant.parameters.m`) for `--set` and sweeps; every
    /// one must be read by an expression (e.g. { m = 1.0, k = 20.0 }).
    #[serde(default)]
    pub parameters: BTreeMap<String, f64>,
    /// `f`: one expression per state, its time derivative (e.g. ["v", "(u - k*x)/m"]).
    pub rhs: Vec<String>,
    /// `h`: the measured outputs as expressions of `t`, the states and the inputs; an output
    /// that is a state keeps its name (default the first state).
    #[serde(default)]
    pub outputs: Option<Vec<String>>,
    /// Units of the outputs that are expressions (default `-`; an output that is a state has
    /// the state's unit).
    #[serde(default)]
    pub output_units: Option<Vec<String>>,
    /// The nominal gain `B(y)` with `u = B(y)·a`, row-major inputs × outputs, as
    /// expressions of the parameters and the output states; absent: the plant has none
    /// (e.g. ["m"]).
    #[serde(default)]
    pub input_matrix: Option<Vec<String>>,
    /// `x(0)`, one per state.
    pub initial_state: Vec<f64>,
}

/// The grammar, for `slidemode list plant.equations`.
const GRAMMAR: &str = "\
Expressions (rhs, outputs, input_matrix):
  names      the states, inputs, disturbances and parameters declared, time `t`, the constant `pi`
  numbers    TOML floats: 1, 0.5, 1e-3, 1_000.0 (finite; no .5, 1., inf, nan)
  operators  + - * / ^ (power, right-associative: -x^2 = -(x^2), 2^-x), brackets
  compare    < <= > >= == != give 1 or 0 (they do not chain: write if(a < b, ...))
  functions  sin cos tan asin acos atan atan2(y, x) sinh cosh tanh exp ln log10 sqrt abs
             sign (sign(0) = 0) sat (clip to [-1, 1]) sig(x, p) = |x|^p sign(x) min(a, b)
             max(a, b) clamp(x, lo, hi) if(cond, a, b) (a where cond is non-zero, else b)
  rules      outputs read t, states and inputs (no disturbance); input_matrix reads the
             parameters and the states that are outputs; every parameter, input and
             disturbance must be read; parts of parameters and numbers alone are computed
             once when the scenario is built and must be finite; at most 200 nested levels
             and 256 KiB per expression
  example    rhs = [\"v\", \"(u + w - k*x - c*v)/m\"], outputs = [\"x\"], input_matrix = [\"m\"]
  see also   slidemode new equations (a commented scenario); slidemode linearize SCENARIO
";

/// The compiled plant of one run: the shared model and its constant pools.
struct Compiled {
    model: Arc<Model>,
    pools: [Vec<f64>; 3],
}

/// `message` with its column after the cause, before any hint (`unknown symbol 'kk' at
/// column 9; known: …`).
fn located(message: &str, column: usize) -> String {
    match message.split_once("; ") {
        Some((cause, hint)) => format!("{cause} at column {column}; {hint}"),
        None => format!("{message} at column {column}"),
    }
}

fn at(path: &str, error: syntax::SyntaxError) -> ScenarioError {
    ScenarioError::new(path, located(&error.message, error.column))
}

/// The parsed expressions of `key` (`plant.rhs[0]`, …).
fn parse_all(key: &str, texts: &[String]) -> Result<Vec<Tree>, ScenarioError> {
    texts
        .iter()
        .enumerate()
        .map(|(i, text)| parse(text).map_err(|e| at(&format!("plant.{key}[{i}]"), e)))
        .collect()
}

fn compiled_at(
    key: &str,
    trees: &[Tree],
    scope: &Scope,
    dims: [usize; 3],
) -> Result<(program::Program, Vec<f64>), ScenarioError> {
    compile(trees, scope, dims).map_err(|e: CompileError| {
        ScenarioError::new(
            format!("plant.{key}[{}]", e.expression),
            located(&e.message, e.column),
        )
    })
}

/// The names `tree` reads.
fn names_in(tree: &Tree, into: &mut BTreeSet<String>) {
    for node in &tree.nodes {
        if let NodeKind::Name(n) = &node.kind {
            into.insert(n.clone());
        }
    }
}

impl EquationsSpec {
    fn units(&self, key: &str, units: &Option<Vec<String>>, names: &[String]) -> Result<Vec<String>, ScenarioError> {
        let Some(units) = units else {
            return Ok(Vec::new());
        };
        if units.len() != names.len() {
            return Err(ScenarioError::new(
                format!("plant.{key}"),
                format!("has {} units for {} names", units.len(), names.len()),
            ));
        }
        Ok(units.clone())
    }

    fn check_names(&self) -> Result<(), ScenarioError> {
        if self.states.is_empty() {
            return Err(ScenarioError::new("plant.states", "needs at least one state"));
        }
        if self.inputs.is_empty() {
            return Err(ScenarioError::new("plant.inputs", "needs at least one input"));
        }
        let mut seen: BTreeMap<&str, String> = BTreeMap::new();
        let groups: [(&str, Vec<&String>); 4] = [
            ("states", self.states.iter().collect()),
            ("inputs", self.inputs.iter().collect()),
            ("disturbances", self.disturbances.iter().collect()),
            ("parameters", self.parameters.keys().collect()),
        ];
        for (key, names) in groups {
            for (i, name) in names.iter().enumerate() {
                let path = if key == "parameters" {
                    format!("plant.parameters.{name}")
                } else {
                    format!("plant.{key}[{i}]")
                };
                if !is_name(name) {
                    return Err(ScenarioError::new(
                        path,
                        format!("'{name}' is not a name: a letter or `_`, then letters, digits or `_`"),
                    ));
                }
                if reserved(name) {
                    return Err(ScenarioError::new(
                        path,
                        format!("'{name}' is reserved (time `t`, the constant `pi` or a function); pick another name"),
                    ));
                }
                if let Some(first) = seen.insert(name, path.clone()) {
                    return Err(ScenarioError::new(
                        path,
                        format!("'{name}' is already declared at {first}; every name must be unique"),
                    ));
                }
            }
        }
        for (name, v) in &self.parameters {
            crate::language::values::finite(&format!("plant.parameters.{name}"), *v)?;
        }
        Ok(())
    }

    fn compiled(&self) -> Result<Compiled, ScenarioError> {
        self.check_names()?;
        let (n, m, q) = (self.states.len(), self.inputs.len(), self.disturbances.len());
        if self.rhs.len() != n {
            return Err(ScenarioError::new(
                "plant.rhs",
                format!("has {} expressions for {n} states ({}); write one per state", self.rhs.len(), self.states.join(", ")),
            ));
        }
        let state_units = self.units("state_units", &self.state_units, &self.states)?;
        let input_units = self.units("input_units", &self.input_units, &self.inputs)?;
        let disturbance_units = self.units("disturbance_units", &self.disturbance_units, &self.disturbances)?;
        let default_output = vec![self.states[0].clone()];
        let outputs = self.outputs.as_ref().unwrap_or(&default_output);
        if outputs.is_empty() {
            return Err(ScenarioError::new("plant.outputs", "needs at least one output"));
        }
        let output_units = self.units("output_units", &self.output_units, outputs)?;

        let rhs_trees = parse_all("rhs", &self.rhs)?;
        let output_trees = parse_all("outputs", outputs)?;
        let matrix_trees = self.input_matrix.as_ref().map(|b| parse_all("input_matrix", b)).transpose()?;

        // The names, in the order errors list them.
        let constants = self.parameters.iter().map(|(k, v)| (k.clone(), Symbol::Constant(*v)));
        let states = self.states.iter().enumerate().map(|(i, s)| (s.clone(), Symbol::State(i)));
        let inputs = self.inputs.iter().enumerate().map(|(i, s)| (s.clone(), Symbol::Input(i)));
        let disturbances = self.disturbances.iter().enumerate().map(|(i, s)| (s.clone(), Symbol::Disturbance(i)));
        let fixed = [("t".to_string(), Symbol::Time), ("pi".to_string(), Symbol::Constant(core::f64::consts::PI))];
        let rhs_scope = Scope {
            names: constants.clone().chain(states.clone()).chain(inputs.clone()).chain(disturbances.clone()).chain(fixed.clone()).collect(),
            refused: Vec::new(),
        };
        let output_scope = Scope {
            names: constants.clone().chain(states.clone()).chain(inputs.clone()).chain(fixed.clone()).collect(),
            refused: disturbances
                .clone()
                .map(|(d, _)| (d, "an output y = h(t, x, u) does not read a disturbance".to_string()))
                .collect(),
        };
        let (rhs, rhs_pool) = compiled_at("rhs", &rhs_trees, &rhs_scope, [n, m, q])?;
        let (output, output_pool) = compiled_at("outputs", &output_trees, &output_scope, [n, m, 0])?;

        // An output that is a bare state: its name and unit, and what B(y) reads.
        let output_state: Vec<Option<usize>> = outputs
            .iter()
            .map(|o| self.states.iter().position(|s| s == o.trim()))
            .collect();
        let output_names: Vec<String> = outputs
            .iter()
            .zip(&output_state)
            .enumerate()
            .map(|(i, (o, k))| k.map_or_else(|| format!("y{}", i + 1), |_| o.trim().to_string()))
            .collect();
        let output_unit_list: Vec<String> = output_state
            .iter()
            .enumerate()
            .map(|(i, k)| match (k, output_units.get(i)) {
                (_, Some(u)) if self.output_units.is_some() => u.clone(),
                (Some(k), _) => state_units.get(*k).cloned().unwrap_or_else(|| "-".into()),
                (None, _) => "-".into(),
            })
            .collect();

        let (input_matrix, matrix_pool) = match &matrix_trees {
            None => (None, Vec::new()),
            Some(trees) => {
                if trees.len() != m * outputs.len() {
                    return Err(ScenarioError::new(
                        "plant.input_matrix",
                        format!(
                            "has {} entries; B(y) is inputs × outputs = {m} × {} (row-major)",
                            trees.len(),
                            outputs.len()
                        ),
                    ));
                }
                let readable: Vec<(String, Symbol)> = output_state
                    .iter()
                    .flatten()
                    .map(|k| (self.states[*k].clone(), Symbol::State(*k)))
                    .collect();
                let why = "B(y) reads the parameters and the states that are outputs only";
                let scope = Scope {
                    names: constants.clone().chain(readable.iter().cloned()).chain([fixed[1].clone()]).collect(),
                    refused: states
                        .clone()
                        .filter(|(s, _)| !readable.iter().any(|(r, _)| r == s))
                        .chain(inputs.clone())
                        .chain(disturbances.clone())
                        .chain([fixed[0].clone()])
                        .map(|(s, _)| (s, why.to_string()))
                        .collect(),
                };
                let (p, pool) = compiled_at("input_matrix", trees, &scope, [n, m, 0])?;
                (Some(p), pool)
            }
        };

        // Every declared parameter, input and disturbance must be read somewhere.
        let mut used = BTreeSet::new();
        for tree in rhs_trees.iter().chain(&output_trees).chain(matrix_trees.iter().flatten()) {
            names_in(tree, &mut used);
        }
        if let Some(p) = self.parameters.keys().find(|p| !used.contains(*p)) {
            return Err(ScenarioError::new(
                format!("plant.parameters.{p}"),
                "no expression reads it (rhs, outputs, input_matrix): remove it or use it; a sweep over it would change nothing",
            ));
        }
        let mut rhs_used = BTreeSet::new();
        for tree in &rhs_trees {
            names_in(tree, &mut rhs_used);
        }
        for (key, names) in [("inputs", &self.inputs), ("disturbances", &self.disturbances)] {
            if let Some((i, name)) = names.iter().enumerate().find(|(_, s)| !rhs_used.contains(*s)) {
                return Err(ScenarioError::new(
                    format!("plant.{key}[{i}]"),
                    format!("no rhs expression reads '{name}': it would have no effect on the plant"),
                ));
            }
        }

        let model = Model {
            states: intern(&self.states, &state_units),
            inputs: intern(&self.inputs, &input_units),
            outputs: intern(&output_names, &output_unit_list),
            disturbances: intern(&self.disturbances, &disturbance_units),
            rhs,
            output,
            input_matrix,
            outputs_are_states: output_state.iter().all(Option::is_some),
            rhs_labels: (0..n)
                .map(|i| super::signal_tables::intern_str(&format!("plant.rhs[{i}]")))
                .collect(),
            output_state,
        };
        Ok(Compiled {
            model: Arc::new(model),
            pools: [rhs_pool, output_pool, matrix_pool],
        })
    }

    /// Why `dy/dt` is not a function of `(t, x, u)`, if it is not.
    fn rate_undefined(&self) -> Option<String> {
        let outputs = self.outputs.clone().unwrap_or_else(|| vec![self.states[0].clone()]);
        let output_trees = parse_all("outputs", &outputs).ok()?;
        let rhs_trees = parse_all("rhs", &self.rhs).ok()?;
        for (i, tree) in output_trees.iter().enumerate() {
            let mut read = BTreeSet::new();
            names_in(tree, &mut read);
            if let Some(u) = self.inputs.iter().find(|u| read.contains(*u)) {
                return Some(format!(
                    "`measured` reads the plant's output rate, and plant.outputs[{i}] reads the input '{u}' (a feedthrough: its rate needs u'); use a differentiator (backward_difference, levant, ...)"
                ));
            }
            for (k, state) in self.states.iter().enumerate() {
                if !read.contains(state) {
                    continue;
                }
                let mut by_state = BTreeSet::new();
                names_in(&rhs_trees[k], &mut by_state);
                if let Some(w) = self.disturbances.iter().find(|w| by_state.contains(*w)) {
                    return Some(format!(
                        "`measured` reads the plant's output rate, and plant.outputs[{i}] reads '{state}', whose rhs reads the disturbance '{w}' (the rate would need it); use a differentiator (backward_difference, levant, ...)"
                    ));
                }
            }
        }
        None
    }
}

impl PlantKind for EquationsSpec {
    const NAME: &'static str = "equations";
    const SUMMARY: &'static str = "a plant written as expressions: states, inputs, disturbances, parameters, rhs (x' = f(t, x, u, w)), outputs (y = h(t, x, u)), input_matrix; compiled, runs in lanes";
    const KEYS: &'static [KeyDoc] = generated_keys!(EquationsSpec);
    const GUIDE: &'static str = GRAMMAR;

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        let c = self.compiled()?;
        Ok(Box::new(EquationsPlant::new(c.model, c.pools)))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn output_rate_undefined(&self) -> Option<String> {
        self.rate_undefined()
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let runs: Vec<Compiled> = each.iter().map(|s| s.compiled().ok()).collect::<Option<_>>()?;
        let first = &runs[0].model;
        let same_program = |r: &Compiled| {
            let m = &r.model;
            m.rhs == first.rhs
                && m.output == first.output
                && m.input_matrix == first.input_matrix
                && std::ptr::eq(m.states, first.states)
                && std::ptr::eq(m.inputs, first.inputs)
                && std::ptr::eq(m.outputs, first.outputs)
                && std::ptr::eq(m.disturbances, first.disturbances)
        };
        if !runs.iter().all(same_program) {
            return None;
        }
        let each_run: Vec<&Compiled> = runs.iter().collect();
        let pool = |p: usize| -> Vec<T> {
            (0..runs[0].pools[p].len())
                .map(|k| lift.gather(&each_run, |r| r.pools[p][k]))
                .collect()
        };
        Some(Box::new(EquationsPlant::new(first.clone(), [pool(0), pool(1), pool(2)])))
    }
}
