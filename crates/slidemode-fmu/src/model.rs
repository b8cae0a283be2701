//! The law an FMU holds: its description (`resources/law.toml`, written by `slidemode fmu`),
//! its variables (the same list for the modelDescription and for the binary, so the two agree
//! by construction) and the sampled blocks stepped at the FMU's sample instants.
//!
//! Timing: sample instants are `k · sample_time`. The sample at an instant uses the inputs set
//! for it: it is taken when an output is read at that time, or at the start of the `doStep`
//! that leaves it, whichever comes first (outputs depend directly on the inputs, as in
//! slidemode's loop, where `u_k = law(y_k)` acts from `t_k` on). Instants strictly inside a
//! longer communication step use the inputs held from its start.

use serde::{Deserialize, Serialize};
use slidemode_sim::laws::LawStage;
use slidemode_sim::standalone::SampledDifferentiator;

/// `resources/law.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Description {
    /// The scenario's name.
    pub scenario: String,
    /// The law's period \[s\].
    pub sample_time: f64,
    /// `u = gain · ν`: the scenario's input gain (1 for identity).
    pub gain: f64,
    /// The unit of the measurement `y`.
    pub output_unit: String,
    /// The unit of `u`.
    pub input_unit: String,
    /// The scenario's `[controller.law]` table (one channel).
    pub law: toml::Table,
    /// Its `[derivative]` table; absent: the error's rate is an input (`measured`).
    pub derivative: Option<toml::Table>,
}

/// A variable's role.
#[derive(Debug, Clone, PartialEq)]
pub enum Role {
    /// Inputs: the measurement, the reference and its derivatives, the measured rate.
    Measurement,
    Reference,
    ReferenceRate,
    ReferenceAcceleration,
    MeasuredRate,
    /// `u = gain · ν`.
    Command,
    /// Field `index` of the law's outputs.
    Law(usize),
    /// Field `index` of the derivative source's outputs.
    Derivative(usize),
    /// A number of a table: `(law?, key path inside it, list index)`.
    Parameter {
        law: bool,
        path: Vec<String>,
        index: Option<usize>,
    },
}

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Causality {
    Input,
    Output,
    Parameter,
}

/// One scalar variable; its value reference is its index.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub causality: Causality,
    pub start: f64,
    pub unit: String,
    pub description: String,
    pub role: Role,
}

/// The built blocks.
struct Blocks {
    law: Box<dyn LawStage>,
    derivative: Option<SampledDifferentiator>,
}

/// The law of an FMU with its variables' values.
pub struct Model {
    description: Description,
    pub variables: Vec<Variable>,
    values: Vec<f64>,
    blocks: Blocks,
    law_out: Vec<f64>,
    /// Index of the next sample instant not yet taken.
    next: u64,
    /// Current time \[s\].
    time: f64,
    /// A sample's output was not finite: the blocks' state is lost until a reset.
    diverged: bool,
}

fn law_text(description: &Description) -> String {
    toml::to_string(&description.law).unwrap_or_default()
}

fn build(description: &Description) -> Result<Blocks, String> {
    let law = slidemode_sim::laws::single_channel(&law_text(description), description.sample_time)
        .map_err(|e| format!("the law: {e}"))?;
    let derivative = match &description.derivative {
        None => None,
        Some(t) => Some(
            SampledDifferentiator::from_toml(&toml::to_string(t).unwrap_or_default())
                .map_err(|e| format!("the derivative source: {e}"))?,
        ),
    };
    Ok(Blocks { law, derivative })
}

/// The numbers of `table` as parameters (`prefix.key`, `prefix.key.sub` for nested tables; a
/// one-entry list is its entry).
fn parameters(table: &toml::Table, law: bool, path: &mut Vec<String>, out: &mut Vec<Variable>) {
    for (key, value) in table {
        if key == "kind" || key == "sample_time" {
            continue;
        }
        path.push(key.clone());
        let number = match value {
            toml::Value::Float(v) => Some((*v, None)),
            toml::Value::Integer(v) if key != "order" => Some((*v as f64, None)),
            toml::Value::Array(a) if a.len() == 1 => match &a[0] {
                toml::Value::Float(v) => Some((*v, Some(0))),
                toml::Value::Integer(v) => Some((*v as f64, Some(0))),
                _ => None,
            },
            _ => None,
        };
        if let Some((start, index)) = number {
            let prefix = if law { "law" } else { "derivative" };
            out.push(Variable {
                name: format!("{prefix}.{}", path.join(".")),
                causality: Causality::Parameter,
                start,
                unit: String::new(),
                description: format!(
                    "`{}` of the {}",
                    path.join("."),
                    if law { "law" } else { "derivative source" }
                ),
                role: Role::Parameter {
                    law,
                    path: path.clone(),
                    index,
                },
            });
        } else if let toml::Value::Table(t) = value {
            parameters(t, law, path, out);
        }
        path.pop();
    }
}

impl Model {
    /// The model of `description`, its blocks built (errors say which table and key).
    pub fn new(description: Description) -> Result<Model, String> {
        if !(description.sample_time.is_finite() && description.sample_time > 0.0) {
            return Err(format!(
                "sample_time: must be > 0, got {}",
                description.sample_time
            ));
        }
        let blocks = build(&description)?;
        let (y, u) = (
            description.output_unit.clone(),
            description.input_unit.clone(),
        );
        let rate = format!("{y}/s");
        let input = |name: &str, unit: &str, description: &str, role| Variable {
            name: name.into(),
            causality: Causality::Input,
            start: 0.0,
            unit: unit.into(),
            description: description.into(),
            role,
        };
        let mut v = vec![
            input("y", &y, "the measurement", Role::Measurement),
            input("r", &y, "the reference", Role::Reference),
            input(
                "reference_rate",
                &rate,
                "the reference's rate (laws with an equivalent control)",
                Role::ReferenceRate,
            ),
            input(
                "reference_acceleration",
                &format!("{y}/s^2"),
                "the reference's acceleration (laws with an equivalent control)",
                Role::ReferenceAcceleration,
            ),
        ];
        if blocks.derivative.is_none() {
            v.push(input(
                "y_rate",
                &rate,
                "the measured rate of y (derivative source `measured`)",
                Role::MeasuredRate,
            ));
        }
        v.push(Variable {
            name: "u".into(),
            causality: Causality::Output,
            start: 0.0,
            unit: u,
            description: format!(
                "the command u = {} nu (the scenario's input gain)",
                description.gain
            ),
            role: Role::Command,
        });
        if let Some(d) = &blocks.derivative {
            for (i, f) in d.fields().iter().enumerate() {
                v.push(Variable {
                    name: format!("derivative.{}", f.name),
                    causality: Causality::Output,
                    start: 0.0,
                    unit: String::new(),
                    description: format!("the derivative source's `{}`", f.name),
                    role: Role::Derivative(i),
                });
            }
        }
        for (i, f) in blocks.law.fields().iter().enumerate() {
            v.push(Variable {
                name: format!("law.{}", f.name),
                causality: Causality::Output,
                start: 0.0,
                unit: String::new(),
                description: format!(
                    "the law's `{}`{}",
                    f.name,
                    if i == 0 { " (nu)" } else { "" }
                ),
                role: Role::Law(i),
            });
        }
        let mut path = Vec::new();
        parameters(&description.law, true, &mut path, &mut v);
        if let Some(d) = &description.derivative {
            parameters(d, false, &mut path, &mut v);
        }
        let values = v.iter().map(|x| x.start).collect();
        let width = blocks.law.fields().len();
        Ok(Model {
            description,
            variables: v,
            values,
            blocks,
            law_out: vec![0.0; width],
            next: 0,
            time: 0.0,
            diverged: false,
        })
    }

    /// The description.
    pub fn description(&self) -> &Description {
        &self.description
    }

    /// Whether a sample's output was not finite (the FMU then refuses further calls).
    pub fn diverged(&self) -> bool {
        self.diverged
    }

    /// The current time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets variable `vr` (inputs any time; parameters before `start`).
    pub fn set(&mut self, vr: usize, value: f64) -> Result<(), String> {
        let Some(var) = self.variables.get(vr) else {
            return Err(format!("no variable with value reference {vr}"));
        };
        if var.causality == Causality::Output {
            return Err(format!("`{}` is an output", var.name));
        }
        if !value.is_finite() {
            return Err(format!("`{}` must be finite, got {value}", var.name));
        }
        self.values[vr] = value;
        Ok(())
    }

    /// Variable `vr`'s value (an output read at a sample instant takes that sample first).
    pub fn get(&mut self, vr: usize) -> Result<f64, String> {
        let Some(var) = self.variables.get(vr) else {
            return Err(format!("no variable with value reference {vr}"));
        };
        if var.causality == Causality::Output {
            self.sample_due()?;
        }
        Ok(self.values[vr])
    }

    /// Rebuilds the blocks with the parameters' values (the end of initialization or a reset).
    pub fn start(&mut self, time: f64) -> Result<(), String> {
        let mut description = self.description.clone();
        for (var, value) in self.variables.iter().zip(&self.values) {
            if let Role::Parameter { law, path, index } = &var.role {
                let table = if *law {
                    Some(&mut description.law)
                } else {
                    description.derivative.as_mut()
                };
                if let Some(t) = table {
                    set_number(t, path, *index, *value);
                }
            }
        }
        self.blocks = build(&description)?;
        self.time = time;
        self.next = (time / self.description.sample_time).ceil() as u64;
        Ok(())
    }

    fn input(&self, role: Role) -> f64 {
        self.variables
            .iter()
            .position(|v| v.role == role)
            .map_or(0.0, |i| self.values[i])
    }

    /// Takes the sample at `next · sample_time` with the current inputs.
    fn sample(&mut self) -> Result<(), String> {
        let (y, r) = (self.input(Role::Measurement), self.input(Role::Reference));
        let e = y - r;
        let (rr, ra) = (
            self.input(Role::ReferenceRate),
            self.input(Role::ReferenceAcceleration),
        );
        let rate = match &mut self.blocks.derivative {
            Some(d) => {
                let rate_field = d
                    .estimates()
                    .iter()
                    .find(|(order, _)| *order == 1)
                    .map(|(_, j)| *j);
                let diag: Vec<f64> = d.step(e).to_vec();
                let n = diag.len();
                let rate = rate_field.map_or(f64::NAN, |j| diag[j]);
                for (i, var) in self.variables.iter().enumerate() {
                    if let Role::Derivative(j) = var.role {
                        if j < n {
                            self.values[i] = diag[j];
                        }
                    }
                }
                rate
            }
            None => self.input(Role::MeasuredRate) - rr,
        };
        let reference = [0.0, rr, ra, 0.0, 0.0, 0.0];
        self.blocks
            .law
            .step(&[e], &[rate], &[0.0], &[reference], &mut self.law_out);
        let nu = self.law_out[0];
        let gain = self.description.gain;
        for (i, var) in self.variables.iter().enumerate() {
            match var.role {
                Role::Command => self.values[i] = gain * nu,
                Role::Law(j) => self.values[i] = self.law_out[j],
                _ => {}
            }
        }
        self.next += 1;
        let t = self.time;
        if let Some((i, v)) = self
            .variables
            .iter()
            .enumerate()
            .find(|(i, v)| v.causality == Causality::Output && !self.values[*i].is_finite())
        {
            self.diverged = true;
            return Err(format!(
                "output `{}` = {} is not finite after the sample at t = {t} s",
                v.name, self.values[i]
            ));
        }
        Ok(())
    }

    /// Takes the sample of the current time when it is due.
    fn sample_due(&mut self) -> Result<(), String> {
        let ts = self.description.sample_time;
        if (self.next as f64) * ts <= self.time + 1e-9 * ts {
            self.sample()?;
        }
        Ok(())
    }

    /// Advances from `t` to `t + h`: the sample at `t` if not yet taken, those inside the step
    /// with the held inputs; the one at `t + h` waits for its inputs.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communicationStepSize must be > 0, got {h}"));
        }
        let ts = self.description.sample_time;
        if (t - self.time).abs() > 1e-9 * ts.max(t.abs()) {
            return Err(format!(
                "currentCommunicationPoint = {t} s, but the FMU is at {} s",
                self.time
            ));
        }
        self.sample_due()?;
        let end = t + h;
        while (self.next as f64) * ts < end - 1e-9 * ts {
            self.sample()?;
        }
        self.time = end;
        Ok(())
    }
}

/// Sets the number at `path` (and list `index`) of `table` to `value`.
fn set_number(table: &mut toml::Table, path: &[String], index: Option<usize>, value: f64) {
    let Some((last, parents)) = path.split_last() else {
        return;
    };
    let mut t = table;
    for p in parents {
        match t.get_mut(p) {
            Some(toml::Value::Table(inner)) => t = inner,
            _ => return,
        }
    }
    let v = toml::Value::Float(value);
    match index {
        Some(i) => {
            if let Some(toml::Value::Array(a)) = t.get_mut(last) {
                if i < a.len() {
                    a[i] = v;
                }
            }
        }
        None => {
            t.insert(last.clone(), v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn twisting() -> Model {
        let description: Description = toml::from_str(
            r#"
scenario = "test"
sample_time = 0.001
gain = 2.0
output_unit = "rad"
input_unit = "N m"
[law]
kind = "twisting"
r1 = [3.0]
r2 = [1.0]
[derivative]
kind = "backward_difference"
sample_time = 0.001
"#,
        )
        .unwrap();
        let mut m = Model::new(description).unwrap();
        m.start(0.0).unwrap();
        m
    }

    fn vr(m: &Model, name: &str) -> usize {
        m.variables.iter().position(|v| v.name == name).unwrap()
    }

    #[test]
    fn the_sample_at_an_instant_takes_the_inputs_set_for_it() {
        let mut m = twisting();
        let (y, u) = (vr(&m, "y"), vr(&m, "u"));
        m.set(y, 0.5).unwrap();
        // u = 2 · −(3 sign 0.5 + 1 sign 0): read at t = 0, the sample uses y = 0.5.
        assert_eq!(m.get(u).unwrap(), -6.0);
        // A later input at the same instant does not take the sample again.
        m.set(y, -0.5).unwrap();
        assert_eq!(m.get(u).unwrap(), -6.0);
        m.do_step(0.0, 0.001).unwrap();
        // The instant at t = 1 ms waits for its input: y = -0.5 now.
        m.set(y, -0.5).unwrap();
        // u = 2 · −(3 sign(−0.5) + 1 sign(−1000)) = 8 (the rate (−0.5 − 0.5)/1 ms).
        assert_eq!(m.get(u).unwrap(), 8.0);
        // A 3 ms step takes the two instants inside with the held input; the third waits.
        m.do_step(0.001, 0.003).unwrap();
        assert!((m.time() - 0.004).abs() < 1e-15);
        assert_eq!(m.next, 4);
    }

    #[test]
    fn parameters_are_found_in_nested_tables_and_bad_steps_are_refused() {
        let description: Description = toml::from_str(
            r#"
scenario = "smc"
sample_time = 0.001
gain = 1.0
output_unit = "m"
input_unit = "N"
[law]
kind = "smc"
surface = { kind = "linear", lambda = [2.0] }
reaching = { kind = "constant_rate", gain = [5.0] }
discretization = "implicit_euler"
"#,
        )
        .unwrap();
        let mut m = Model::new(description).unwrap();
        let names: Vec<&str> = m.variables.iter().map(|v| v.name.as_str()).collect();
        assert!(
            names.contains(&"law.surface.lambda") && names.contains(&"law.reaching.gain"),
            "{names:?}"
        );
        assert!(
            names.contains(&"y_rate"),
            "the measured rate is an input: {names:?}"
        );
        let lambda = vr(&m, "law.surface.lambda");
        m.set(lambda, 0.0).unwrap();
        assert!(m.start(0.0).unwrap_err().contains("lambda"));
        m.set(lambda, 3.0).unwrap();
        m.start(0.0).unwrap();
        assert!(m
            .do_step(0.5, 0.001)
            .unwrap_err()
            .contains("currentCommunicationPoint"));
        assert!(m.set(vr(&m, "u"), 1.0).unwrap_err().contains("output"));
        assert!(m.set(vr(&m, "y"), f64::NAN).unwrap_err().contains("finite"));
    }
}
