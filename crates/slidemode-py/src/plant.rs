//! A plant whose right-hand side is a Python callable (the slow path: one Python call per
//! integrator stage), for `slidemode.run(..., plant=slidemode.CallablePlant(...))`; a compiled
//! function is [`crate::native_plant`]'s.

use std::sync::{Arc, Mutex};

use pyo3::prelude::*;
use slidemode_plants::{Plant, SignalInfo};
use slidemode_sim::kinds::plants::signal_tables::intern;
use slidemode_sim::scenario::ExternalPlantSpec;

pub struct PyPlant {
    rhs: Py<PyAny>,
    declared: Declared,
    /// The parameters' values, passed as the fifth argument (`None`: the plant has none).
    parameters: Option<Vec<f64>>,
    /// The first exception the callable raised (the run then diverges on NaN; the caller keeps
    /// a clone of this slot and re-raises it instead).
    pub error: Arc<Mutex<Option<PyErr>>>,
}

/// What an `external` declaration gives a supplied plant, checked: its signals, the states it
/// measures and its nominal input matrix (shared by the Python and the compiled plants).
pub struct Declared {
    pub states: &'static [SignalInfo],
    pub inputs: &'static [SignalInfo],
    pub outputs: &'static [SignalInfo],
    pub disturbances: &'static [SignalInfo],
    output_index: Vec<usize>,
    input_matrix: Option<Vec<f64>>,
}

impl Declared {
    pub fn new(spec: &ExternalPlantSpec) -> Result<Declared, String> {
        let units = spec.state_units.clone().unwrap_or_default();
        if !units.is_empty() && units.len() != spec.states.len() {
            return Err(format!(
                "state_units: {} units for {} states",
                units.len(),
                spec.states.len()
            ));
        }
        if let Some(b) = &spec.input_matrix {
            if b.len() != spec.outputs.len() * spec.inputs.len() || b.iter().any(|v| !v.is_finite())
            {
                return Err(format!(
                    "input_matrix: needs {} finite values (outputs × inputs), got {}",
                    spec.outputs.len() * spec.inputs.len(),
                    b.len()
                ));
            }
        }
        if let Some(i) = spec.outputs.iter().find(|i| **i >= spec.states.len()) {
            return Err(format!(
                "outputs: state index {i} out of range (0..{})",
                spec.states.len()
            ));
        }
        let output_names: Vec<String> = spec
            .outputs
            .iter()
            .map(|i| spec.states[*i].clone())
            .collect();
        let output_units: Vec<String> = spec
            .outputs
            .iter()
            .map(|i| units.get(*i).cloned().unwrap_or_else(|| "-".into()))
            .collect();
        Ok(Declared {
            states: intern(&spec.states, &units),
            inputs: intern(&spec.inputs, &[]),
            outputs: intern(&output_names, &output_units),
            disturbances: intern(&spec.disturbances, &[]),
            output_index: spec.outputs.clone(),
            input_matrix: spec.input_matrix.clone(),
        })
    }

    /// The values of the parameters named in `order`, from the run's table.
    pub fn parameters(spec: &ExternalPlantSpec, order: &[String]) -> Result<Vec<f64>, String> {
        order
            .iter()
            .map(|name| {
                spec.parameters
                    .get(name)
                    .copied()
                    .ok_or_else(|| format!("parameters: `{name}` is missing"))
            })
            .collect()
    }

    /// `y_i = x[outputs[i]]`.
    pub fn output(&self, x: &[f64], y: &mut [f64]) {
        for (y, i) in y.iter_mut().zip(&self.output_index) {
            *y = x[*i];
        }
    }

    /// The measured states' entries of `dx`.
    pub fn output_rate(&self, dx: &[f64], dy: &mut [f64]) {
        self.output(dx, dy);
    }

    /// The nominal input matrix, when the declaration has one.
    pub fn input_matrix(&self, b: &mut [f64]) -> bool {
        match &self.input_matrix {
            Some(m) => {
                b.copy_from_slice(m);
                true
            }
            None => false,
        }
    }
}

impl PyPlant {
    /// `order`: the parameters the callable receives as its fifth argument (a list in this
    /// order); empty: it is called without them.
    pub fn new(
        rhs: Py<PyAny>,
        spec: &ExternalPlantSpec,
        order: &[String],
    ) -> Result<PyPlant, String> {
        let declared = Declared::new(spec)?;
        let parameters = Declared::parameters(spec, order)?;
        Ok(PyPlant {
            rhs,
            declared,
            parameters: (!order.is_empty()).then_some(parameters),
            error: Arc::new(Mutex::new(None)),
        })
    }

    fn call(&self, t: f64, x: &[f64], u: &[f64], w: &[f64], dx: &mut [f64]) {
        let result = Python::attach(|py| -> PyResult<Vec<f64>> {
            let out = if let Some(p) = &self.parameters {
                self.rhs
                    .call1(py, (t, x.to_vec(), u.to_vec(), w.to_vec(), p.clone()))?
            } else if self.declared.disturbances.is_empty() {
                self.rhs.call1(py, (t, x.to_vec(), u.to_vec()))?
            } else {
                self.rhs
                    .call1(py, (t, x.to_vec(), u.to_vec(), w.to_vec()))?
            };
            out.extract(py)
        });
        match result {
            Ok(v) if v.len() == dx.len() => dx.copy_from_slice(&v),
            Ok(v) => {
                self.fail(pyo3::exceptions::PyValueError::new_err(format!(
                    "the plant's rhs returned {} values for {} states",
                    v.len(),
                    dx.len()
                )));
                dx.fill(f64::NAN);
            }
            Err(e) => {
                self.fail(e);
                dx.fill(f64::NAN);
            }
        }
    }

    fn fail(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock() {
            slot.get_or_insert(e);
        }
    }
}

impl Plant<f64> for PyPlant {
    fn states(&self) -> &'static [SignalInfo] {
        self.declared.states
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        self.declared.inputs
    }
    fn outputs(&self) -> &'static [SignalInfo] {
        self.declared.outputs
    }
    fn disturbances(&self) -> &'static [SignalInfo] {
        self.declared.disturbances
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], w: &[f64], dx: &mut [f64]) {
        self.call(t, x, u, w, dx);
    }
    fn output(&self, _t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
        self.declared.output(x, y);
    }
    fn input_matrix(&self, _y: &[f64], b: &mut [f64]) -> bool {
        self.declared.input_matrix(b)
    }
    fn output_rate(&self, t: f64, x: &[f64], u: &[f64], dy: &mut [f64]) {
        let mut dx = vec![0.0; x.len()];
        let w = vec![0.0; self.declared.disturbances.len()];
        self.call(t, x, u, &w, &mut dx);
        self.declared.output_rate(&dx, dy);
    }
}
