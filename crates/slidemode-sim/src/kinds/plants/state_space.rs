//! `kind = "state_space"`: P7, the linear plant `ẋ = A x + B u + E d`, `y = C x + D u` from its
//! matrices, given as arrays of rows ([`slidemode_plants::StateSpace`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use crate::engine::lane_blocks::same;
use super::equations::syntax::is_name;
use super::signal_tables::intern;
use slidemode_plants::state_space::Channels;
use slidemode_plants::{SignalInfo, StateSpace, StateSpaceParams};

/// `[plant] kind = "state_space"`: P7, `ẋ = A x + B u + E d`, `y = C x + D u`; matrices as
/// arrays of rows.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateSpaceSpec {
    /// `A`, n × n.
    pub a: Vec<Vec<f64>>,
    /// `B`, n × m.
    pub b: Vec<Vec<f64>>,
    /// `E`, n × q (default `B`: matched).
    #[serde(default)]
    pub e: Option<Vec<Vec<f64>>>,
    /// `C`, p × n.
    pub c: Vec<Vec<f64>>,
    /// `D`, p × m (default zero).
    #[serde(default)]
    pub d: Option<Vec<Vec<f64>>>,
    /// `x(0)`, n entries.
    pub initial_state: Vec<f64>,
    /// Names of the n states: a letter or `_`, then letters, digits or `_` (default `x1 …`).
    #[serde(default)]
    pub states: Option<Vec<String>>,
    /// Units of the n states, e.g. `"m/s"` (default `-`).
    #[serde(default)]
    pub state_units: Option<Vec<String>>,
    /// Names of the m inputs (default `u1 …`).
    #[serde(default)]
    pub inputs: Option<Vec<String>>,
    /// Units of the m inputs (default `-`).
    #[serde(default)]
    pub input_units: Option<Vec<String>>,
    /// Names of the p outputs (default `y1 …`).
    #[serde(default)]
    pub outputs: Option<Vec<String>>,
    /// Units of the p outputs (default `-`).
    #[serde(default)]
    pub output_units: Option<Vec<String>>,
    /// Names of the q disturbances (default `d1 …`).
    #[serde(default)]
    pub disturbances: Option<Vec<String>>,
    /// Units of the q disturbances (default `-`).
    #[serde(default)]
    pub disturbance_units: Option<Vec<String>>,
}

/// The names and units of one group of channels (`states`/`state_units`, ...), `count` of
/// them, checked: names are identifiers and distinct, units printable ASCII without `[`, `]`,
/// `,` or `"` (they land in CSV headers `x [m]`). `None` when neither key is given.
fn channel_table(
    (names_key, units_key, prefix): (&str, &str, &str),
    names: Option<&[String]>,
    units: Option<&[String]>,
    count: usize,
) -> Result<Option<&'static [SignalInfo]>, ScenarioError> {
    if names.is_none() && units.is_none() {
        return Ok(None);
    }
    for (key, list) in [(names_key, names), (units_key, units)] {
        if let Some(list) = list.filter(|l| l.len() != count) {
            return Err(ScenarioError::new(
                format!("plant.{key}"),
                format!("has {} entries; the matrices give {count} {names_key}", list.len()),
            ));
        }
    }
    let names: Vec<String> = match names {
        Some(given) => {
            for (i, name) in given.iter().enumerate() {
                if !is_name(name) {
                    return Err(ScenarioError::new(
                        format!("plant.{names_key}[{i}]"),
                        format!("'{name}' is not a name: a letter or `_`, then letters, digits or `_`"),
                    ));
                }
                if let Some(j) = given[..i].iter().position(|n| n == name) {
                    return Err(ScenarioError::new(
                        format!("plant.{names_key}[{i}]"),
                        format!("'{name}' is already {names_key}[{j}]; every name must be unique"),
                    ));
                }
            }
            given.to_vec()
        }
        None => (1..=count).map(|i| format!("{prefix}{i}")).collect(),
    };
    let units: Vec<String> = match units {
        Some(given) => {
            for (i, unit) in given.iter().enumerate() {
                let printable = unit.bytes().all(|b| (b' '..=b'~').contains(&b))
                    && !unit.contains(['[', ']', ',', '"']);
                if unit.trim().is_empty() || !printable {
                    return Err(ScenarioError::new(
                        format!("plant.{units_key}[{i}]"),
                        format!("'{unit}' is not a unit: printable ASCII without [ ] , or \" (e.g. \"m/s\", \"N m\"; \"-\" for none)"),
                    ));
                }
            }
            given.to_vec()
        }
        None => Vec::new(),
    };
    Ok(Some(intern(&names, &units)))
}

/// A matrix given as rows, flattened row-major after checking its shape: `rows` rows (when
/// known) of `cols` entries each (when known); returns `(entries, rows, cols)`.
fn matrix(
    key: &str,
    rows_of: &[Vec<f64>],
    rows: Option<usize>,
    cols: Option<usize>,
    shape: &str,
) -> Result<(Vec<f64>, usize, usize), ScenarioError> {
    let path = format!("plant.{key}");
    if rows_of.is_empty() {
        return Err(ScenarioError::new(
            &path,
            format!("needs at least one row ({shape})"),
        ));
    }
    if let Some(r) = rows.filter(|r| *r != rows_of.len()) {
        return Err(ScenarioError::new(
            &path,
            format!("has {} rows; {shape} needs {r}", rows_of.len()),
        ));
    }
    let width = cols.unwrap_or(rows_of[0].len());
    let mut flat = Vec::with_capacity(rows_of.len() * width);
    for (i, row) in rows_of.iter().enumerate() {
        if row.len() != width {
            return Err(ScenarioError::new(
                format!("{path}[{i}]"),
                format!("has {} entries; {shape} needs {width} per row", row.len()),
            ));
        }
        for (j, v) in row.iter().enumerate() {
            crate::language::values::finite(&format!("{path}[{i}][{j}]"), *v)?;
        }
        flat.extend_from_slice(row);
    }
    Ok((flat, rows_of.len(), width))
}

/// The matrices of one table, each flattened row-major and its shape checked, with the
/// dimensions `(n, m, p, q)`.
#[derive(Debug, Clone, PartialEq)]
struct Flat {
    a: Vec<f64>,
    b: Vec<f64>,
    e: Option<Vec<f64>>,
    c: Vec<f64>,
    d: Option<Vec<f64>>,
    dims: (usize, usize, usize, usize),
}

fn flat(
    a: &[Vec<f64>],
    b: &[Vec<f64>],
    e: Option<&[Vec<f64>]>,
    c: &[Vec<f64>],
    d: Option<&[Vec<f64>]>,
) -> Result<Flat, ScenarioError> {
    let (a, n, _) = matrix("a", a, None, Some(a.len()), "A (n × n)")?;
    let (b, _, m) = matrix("b", b, Some(n), None, "B (n × m)")?;
    let e = e
        .map(|e| matrix("e", e, Some(n), None, "E (n × q)"))
        .transpose()?;
    let (c, p, _) = matrix("c", c, None, Some(n), "C (p × n)")?;
    let d = d
        .map(|d| matrix("d", d, Some(p), Some(m), "D (p × m)"))
        .transpose()?;
    let q = e.as_ref().map_or(m, |(_, _, q)| *q);
    Ok(Flat {
        a,
        b,
        e: e.map(|(v, _, _)| v),
        c,
        d: d.map(|(v, _, _)| v),
        dims: (n, m, p, q),
    })
}

/// The plant of flattened matrices over `T` (each entry `T` of its `f64`).
fn model<T: Real>(
    f: &Flat,
    a: &[T],
    b: &[T],
    e: Option<&[T]>,
    c: &[T],
    d: Option<&[T]>,
) -> Result<StateSpace<T>, slidemode_core::ParamError> {
    let (n, m, p, q) = f.dims;
    StateSpace::new(StateSpaceParams {
        a,
        b,
        e,
        c,
        d,
        states: n,
        inputs: m,
        outputs: p,
        disturbances: q,
    })
}

impl StateSpaceSpec {
    /// The channels' names and units, for the dimensions of `f`.
    fn channels(&self, f: &Flat) -> Result<Channels, ScenarioError> {
        let (n, m, p, q) = f.dims;
        let [states, inputs, outputs, disturbances] = [
            (("states", "state_units", "x"), &self.states, &self.state_units, n),
            (("inputs", "input_units", "u"), &self.inputs, &self.input_units, m),
            (("outputs", "output_units", "y"), &self.outputs, &self.output_units, p),
            (
                ("disturbances", "disturbance_units", "d"),
                &self.disturbances,
                &self.disturbance_units,
                q,
            ),
        ]
        .map(|(keys, names, units, count)| {
            channel_table(keys, names.as_deref(), units.as_deref(), count)
        });
        Ok(Channels {
            states: states?,
            inputs: inputs?,
            outputs: outputs?,
            disturbances: disturbances?,
        })
    }

    /// The matrices, flattened and checked.
    fn flat(&self) -> Result<Flat, ScenarioError> {
        flat(
            &self.a,
            &self.b,
            self.e.as_deref(),
            &self.c,
            self.d.as_deref(),
        )
    }
}

impl PlantKind for StateSpaceSpec {
    const NAME: &'static str = "state_space";
    const SUMMARY: &'static str = "P7 linear plant x' = Ax + Bu + Ed, y = Cx + Du from matrices (rows); up to 12 states, 6 inputs/outputs/disturbances";
    const KEYS: &'static [KeyDoc] = generated_keys!(StateSpaceSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        let f = self.flat()?;
        let channels = self.channels(&f)?;
        Ok(Box::new(
            model(&f, &f.a, &f.b, f.e.as_deref(), &f.c, f.d.as_deref())
                .and_then(|plant| plant.with_channels(channels))
                .map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn output_rate_undefined(&self) -> Option<String> {
        let feedthrough = self.d.iter().flatten().flatten().any(|v| *v != 0.0);
        feedthrough.then(|| {
            "`measured` reads the plant's output rate, which a feedthrough D ≠ 0 leaves \
             undefined (it needs u'); use a differentiator (backward_difference, levant, ...)"
                .to_string()
        })
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let fs: Vec<Flat> = each
            .iter()
            .map(|s| s.flat().ok())
            .collect::<Option<_>>()?;
        let f: Vec<&Flat> = fs.iter().collect();
        // The same shapes (and the same E and D given or not) and channels in every run.
        same(&f, |f| (f.dims, f.e.is_some(), f.d.is_some()))?;
        same(each, |s| {
            [
                &s.states, &s.state_units, &s.inputs, &s.input_units, &s.outputs,
                &s.output_units, &s.disturbances, &s.disturbance_units,
            ]
            .map(Clone::clone)
        })?;
        let channels = each[0].channels(f[0]).ok()?;
        let lifted = |entries: fn(&Flat) -> &[f64]| -> Vec<T> {
            (0..entries(f[0]).len())
                .map(|i| lift.gather(&f, |f| entries(f)[i]))
                .collect()
        };
        let a = lifted(|f| &f.a);
        let b = lifted(|f| &f.b);
        let e = f[0].e.is_some().then(|| lifted(|f| f.e.as_deref().unwrap_or(&[])));
        let c = lifted(|f| &f.c);
        let d = f[0].d.is_some().then(|| lifted(|f| f.d.as_deref().unwrap_or(&[])));
        Some(Box::new(
            model(f[0], &a, &b, e.as_deref(), &c, d.as_deref())
                .and_then(|plant| plant.with_channels(channels))
                .ok()?,
        ))
    }
}
