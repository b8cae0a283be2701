//! The plant session (a plant stepped one control period at a time) for `slidemode.gym`.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use slidemode_sim::session::{PlantSession, Step};
use slidemode_sim::ScenarioError;

use crate::Failure;

/// A scenario's plant advanced from Python, one control period per `step`.
#[pyclass(module = "slidemode._native")]
pub struct Session {
    inner: PlantSession,
}

fn to_dict<'py>(py: Python<'py>, s: Step) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", s.time)?;
    d.set_item("outputs", s.outputs)?;
    d.set_item("references", s.references)?;
    d.set_item("errors", s.errors)?;
    d.set_item("error_rates", s.error_rates)?;
    d.set_item("error_energy", s.error_energy)?;
    d.set_item("input", s.input)?;
    d.set_item("done", s.done)?;
    d.set_item("diverged", s.diverged)?;
    Ok(d)
}

#[pymethods]
impl Session {
    #[new]
    fn new(scenario: &str, control_period: f64) -> PyResult<Session> {
        let inner = PlantSession::from_toml(scenario, control_period).map_err(Failure::from)?;
        Ok(Session { inner })
    }

    /// `(inputs, outputs, output units)`.
    #[getter]
    fn signals(&self) -> (Vec<String>, Vec<String>, Vec<String>) {
        self.inner.signals()
    }

    /// The actuator saturation, if any.
    #[getter]
    fn saturation(&self) -> Option<f64> {
        self.inner.saturation()
    }

    /// Control periods in the horizon.
    #[getter]
    fn periods(&self) -> u64 {
        self.inner.periods()
    }

    /// Back to t = 0, from the scenario's state or `initial_state` (finite, one per state).
    #[pyo3(signature = (initial_state=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        initial_state: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        // The plant session copies the state as it is: a NaN would start a diverged episode.
        if let Some((i, v)) = initial_state
            .iter()
            .flatten()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            let e = ScenarioError::new(
                format!("initial_state[{i}]"),
                format!("must be finite, got {v}"),
            );
            return Err(Failure::from(e).into());
        }
        let s = self
            .inner
            .reset(initial_state.as_deref())
            .map_err(Failure::from)?;
        to_dict(py, s)
    }

    fn step<'py>(&mut self, py: Python<'py>, u: Vec<f64>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.inner.step(&u).map_err(Failure::from)?;
        to_dict(py, s)
    }
}
