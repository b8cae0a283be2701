//! A scenario's plant as a model Python evaluates: `f(t, x, u, w)`, `h(t, x, u)`, the state
//! advanced over a hold interval with the scenario's own integrator (the numbers of slidemode's
//! sampled loop), and its linearization by automatic differentiation. For
//! `slidemode.to_control`, which wraps it in a python-control system.

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use slidemode_plants::Plant;
use slidemode_sim::engine::integrator::{Integrator, Method, OdeSystem};
use slidemode_sim::engine::signal::Signal;
use slidemode_sim::kinds::plants::BoxedPlant;
use slidemode_sim::linearize::{linearize, OperatingPoint};
use slidemode_sim::scenario::{Scenario, ScenarioFile};
use slidemode_sim::ScenarioError as SimScenarioError;

use crate::Failure;

/// A closed-loop scenario's plant, built from the scenario (overrides applied).
#[pyclass(module = "slidemode._native")]
pub struct PlantModel {
    plant: BoxedPlant,
    scenario: Scenario,
    initial_state: Vec<f64>,
    method: Method,
    dt: f64,
    /// The scenario's `[[disturbance]]` signals (zeros where it has none).
    disturbances: Vec<Signal>,
}

/// The plant with `u` held and `w` held or the scenario's signals, as the integrator sees it.
struct Held<'a> {
    plant: &'a dyn Plant<f64>,
    u: &'a [f64],
    w: Vec<f64>,
    signals: Option<&'a [Signal]>,
}

impl OdeSystem for Held<'_> {
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        if let Some(signals) = self.signals {
            for (w, s) in self.w.iter_mut().zip(signals) {
                *w = s.value(t);
            }
        }
        self.plant.rhs(t, x, self.u, &self.w, dx);
    }
}

/// `(states, inputs, disturbances, outputs)` of `plant`, each mapped by `f`.
fn each(
    plant: &dyn Plant<f64>,
    f: fn(&slidemode_plants::SignalInfo) -> String,
) -> (Vec<String>, Vec<String>, Vec<String>, Vec<String>) {
    let all = |info: &[slidemode_plants::SignalInfo]| info.iter().map(f).collect();
    (
        all(plant.states()),
        all(plant.inputs()),
        all(plant.disturbances()),
        all(plant.outputs()),
    )
}

impl PlantModel {
    /// `values` as a vector of the `what` channels' length, each finite.
    fn vector(values: &PyReadonlyArray1<'_, f64>, what: &str, len: usize) -> PyResult<Vec<f64>> {
        let v = values.as_slice()?.to_vec();
        if v.len() != len {
            return Err(PyValueError::new_err(format!(
                "{what}: needs {len} values, got {}",
                v.len()
            )));
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "{what}[{i}] must be finite, got {}",
                v[i]
            )));
        }
        Ok(v)
    }

    fn xuw(
        &self,
        x: &PyReadonlyArray1<'_, f64>,
        u: &PyReadonlyArray1<'_, f64>,
        w: Option<&PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        let x = Self::vector(x, "x", self.plant.states().len())?;
        let u = Self::vector(u, "u", self.plant.inputs().len())?;
        let nw = self.plant.disturbances().len();
        let w = match w {
            Some(w) => Self::vector(w, "w", nw)?,
            None => vec![0.0; nw],
        };
        Ok((x, u, w))
    }
}

#[pymethods]
impl PlantModel {
    #[new]
    fn new(scenario: &str, sets: Vec<String>) -> PyResult<PlantModel> {
        let t = crate::table(scenario, &sets)?;
        let s = match ScenarioFile::from_table(t).map_err(Failure::from)? {
            ScenarioFile::ClosedLoop(s) => *s,
            ScenarioFile::Differentiation(_) => {
                return Err(Failure::Scenario(SimScenarioError::new(
                    "type",
                    "a plant needs a closed-loop scenario; this is a differentiation study",
                ))
                .into())
            }
        };
        let (plant, initial_state) = s.plant.build(None).map_err(Failure::from)?;
        let nw = plant.disturbances().len();
        let mut disturbances = (s.disturbance.iter().enumerate())
            .map(|(i, d)| d.stateless(&format!("disturbance[{i}]")))
            .collect::<Result<Vec<_>, _>>()
            .map_err(Failure::from)?;
        if disturbances.is_empty() {
            disturbances = vec![Signal::Constant { value: 0.0 }; nw];
        }
        if disturbances.len() != nw {
            return Err(Failure::Scenario(SimScenarioError::new(
                "disturbance",
                format!(
                    "the plant has {nw} disturbance channel(s), the scenario {}",
                    disturbances.len()
                ),
            ))
            .into());
        }
        Ok(PlantModel {
            disturbances,
            plant,
            initial_state,
            method: s.simulation.integrator.into(),
            dt: s.simulation.dt,
            scenario: s,
        })
    }

    /// `(states, inputs, disturbances, outputs)`: each a list of names.
    #[getter]
    fn signals(&self) -> (Vec<String>, Vec<String>, Vec<String>, Vec<String>) {
        each(self.plant.as_ref(), |s| s.name.to_string())
    }

    /// Their units, in the same order.
    #[getter]
    fn units(&self) -> (Vec<String>, Vec<String>, Vec<String>, Vec<String>) {
        each(self.plant.as_ref(), |s| s.unit.to_string())
    }

    /// `plant.initial_state`.
    #[getter]
    fn initial_state(&self) -> Vec<f64> {
        self.initial_state.clone()
    }

    /// `simulation.dt` \[s\].
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }

    /// `x' = f(t, x, u, w)` (`w` zeros when omitted).
    #[pyo3(signature = (t, x, u, w=None))]
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        w: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (x, u, w) = self.xuw(&x, &u, w.as_ref())?;
        let mut dx = vec![0.0; x.len()];
        self.plant.rhs(t, &x, &u, &w, &mut dx);
        // (`rhs` takes `w` as given: zeros when omitted.)
        Ok(PyArray1::from_vec(py, dx))
    }

    /// `y = h(t, x, u)`.
    fn output<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (x, u, _) = self.xuw(&x, &u, None)?;
        let mut y = vec![0.0; self.plant.outputs().len()];
        self.plant.output(t, &x, &u, &mut y);
        Ok(PyArray1::from_vec(py, y))
    }

    /// The state after `steps` integrator steps of `simulation.dt` from step index `start`
    /// (time `start · dt`, as the loop counts it) with `u` held and `w` held, or without `w`
    /// the scenario's disturbances at each stage's time: one hold interval of slidemode's
    /// sampled loop, the same operations.
    #[pyo3(signature = (start, x, u, steps, w=None))]
    fn advance<'py>(
        &self,
        py: Python<'py>,
        start: u64,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        steps: u64,
        w: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let signals = w.is_none().then_some(&self.disturbances[..]);
        let (mut x, u, w) = self.xuw(&x, &u, w.as_ref())?;
        let mut integrator = Integrator::new(self.method, x.len());
        let mut held = Held {
            plant: self.plant.as_ref(),
            u: &u,
            w,
            signals,
        };
        for k in start..start.saturating_add(steps) {
            integrator.step(&mut held, k as f64 * self.dt, self.dt, &mut x);
        }
        Ok(PyArray1::from_vec(py, x))
    }

    /// The linearization at `(x, u, w)` (each defaulting to the scenario's point) as the JSON
    /// of `slidemode linearize --json`.
    #[pyo3(signature = (x=None, u=None, w=None))]
    fn linearize(
        &self,
        x: Option<Vec<f64>>,
        u: Option<Vec<f64>>,
        w: Option<Vec<f64>>,
    ) -> PyResult<String> {
        let l = linearize(&self.scenario, &OperatingPoint { x, u, w }).map_err(Failure::from)?;
        serde_json::to_string(&l).map_err(|e| Failure::Other(e.to_string()).into())
    }
}
