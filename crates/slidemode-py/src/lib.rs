//! `slidemode._native`: the Rust side of the Python package. Every function takes scenarios and
//! sweeps as TOML text (the Python layer converts dicts and values), releases the GIL while the
//! simulator works, and raises `ScenarioError` (a `ValueError`: key path, message) for a refused
//! input and `DivergedError` (time, step, state, message) for a diverged run or a non-finite
//! result. Long calls (`run`, `sweep`, `sweep_chunk`, `differentiate`, `Block.run`) stop on
//! Ctrl-C with `KeyboardInterrupt` within about 50 ms ([`interrupt`]).

mod blocks;
mod interrupt;
mod native_plant;
mod plant;
mod plant_model;
mod session;

use std::sync::atomic::{AtomicBool, Ordering};

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use slidemode_sim::batch::{BatchOptions, PlantSupplier};
use slidemode_sim::divergence::DivergenceKind;
use slidemode_sim::overrides::apply_assignments;
use slidemode_sim::recorder::TimeSeries;
use slidemode_sim::sweep::{outcomes_from_json, outcomes_to_json, Sweep};
use slidemode_sim::{DivergenceError, Job, ScenarioError as SimScenarioError};

create_exception!(
    _native,
    ScenarioError,
    PyValueError,
    "A refused scenario or sweep: args (path, message, text)."
);
create_exception!(
    _native,
    DivergedError,
    PyRuntimeError,
    "A diverged run: args (time, step, state, text)."
);

/// Why a call failed, carried out of the GIL-free section.
enum Failure {
    Scenario(SimScenarioError),
    Diverged(DivergenceError),
    Other(String),
}

impl From<SimScenarioError> for Failure {
    fn from(e: SimScenarioError) -> Self {
        Failure::Scenario(e)
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> PyErr {
        match f {
            Failure::Scenario(e) => {
                let text = e.to_string();
                ScenarioError::new_err((e.path, e.message, text))
            }
            Failure::Diverged(e) => {
                let text = e.to_string();
                DivergedError::new_err((e.time, e.step, e.state, text))
            }
            Failure::Other(m) => PyValueError::new_err(m),
        }
    }
}

/// The scenario table with `key=VALUE` overrides applied.
fn table(scenario: &str, sets: &[String]) -> Result<toml::Table, Failure> {
    slidemode_sim::input::check_size(scenario, "the scenario")
        .map_err(|m| SimScenarioError::new("", m))?;
    let mut t: toml::Table = scenario.parse().map_err(|e: toml::de::Error| {
        SimScenarioError::new(
            "",
            format!("TOML syntax error: {}", e.to_string().trim_end()),
        )
    })?;
    apply_assignments(&mut t, sets)?;
    Ok(t)
}

/// What `run` returns to Python: `(columns, units, data (rows × columns), metrics.json,
/// resolved TOML)`.
type RunResult<'py> = (
    Vec<String>,
    Vec<String>,
    Bound<'py, PyArray2<f64>>,
    String,
    String,
);

/// A finished run for Python: the record as one array, the metrics as their JSON text.
fn run_result<'py>(
    py: Python<'py>,
    ts: TimeSeries,
    metrics: String,
    resolved: String,
) -> PyResult<RunResult<'py>> {
    let names: Vec<String> = ts.columns.iter().map(|c| c.name.clone()).collect();
    let units = ts.columns.iter().map(|c| c.unit.clone()).collect();
    let rows = ts.rows();
    let width = if rows == 0 { 0 } else { names.len() };
    let array = PyArray1::from_vec(py, ts.data).reshape([rows, width])?;
    Ok((names, units, array, metrics, resolved))
}

/// A closed loop's run: the record (empty when `series` is false) and the metrics; it stops
/// when `stop` is set.
fn run_loop(
    sim: slidemode_sim::Simulation,
    series: bool,
    stop: &AtomicBool,
) -> Result<(TimeSeries, slidemode_sim::Metrics), Failure> {
    let mut sink = interrupt::StopSink {
        series: series.then(|| TimeSeries::new(sim.columns())),
        stop,
    };
    let metrics = sim
        .run_into(&mut sink, &mut |_, _| {})
        .map_err(Failure::Diverged)?;
    let ts = sink.series.unwrap_or_else(|| TimeSeries::new(Vec::new()));
    Ok((ts, metrics))
}

/// Runs a scenario: `(columns, units, data (rows × columns), metrics.json, resolved TOML)`.
#[pyfunction]
#[pyo3(signature = (scenario, sets, series=true))]
fn run<'py>(
    py: Python<'py>,
    scenario: &str,
    sets: Vec<String>,
    series: bool,
) -> PyResult<RunResult<'py>> {
    let built = py.detach(|| -> Result<_, Failure> {
        let t = table(scenario, &sets)?;
        let resolved = toml::to_string(&t).map_err(|e| Failure::Other(e.to_string()))?;
        Ok((Job::from_table(t)?, resolved))
    });
    let (job, resolved) = built?;
    let long = job.steps() >= interrupt::INLINE_STEPS;
    let parts = interrupt::interruptible(py, long, |stop| -> Result<_, Failure> {
        match job {
            Job::ClosedLoop(sim) => {
                let (ts, metrics) = run_loop(*sim, series, stop)?;
                Ok((ts, metrics.json(), resolved))
            }
            Job::Differentiation(study) => {
                let result = study
                    .run_until(&mut |_, _| {}, &|| stop.load(Ordering::Relaxed))
                    .map_err(Failure::Diverged)?;
                let output = slidemode_sim::JobOutput::Differentiation(result);
                let metrics = output.metrics_json();
                Ok((output.series().clone(), metrics, resolved))
            }
        }
    })?;
    let (ts, metrics, resolved) = parts?;
    run_result(py, ts, metrics, resolved)
}

/// A `kind = "external"` closed-loop scenario with `key=VALUE` overrides, and its resolved text.
fn external_scenario(
    scenario: &str,
    sets: &[String],
) -> Result<(slidemode_sim::scenario::Scenario, String), Failure> {
    use slidemode_sim::scenario::{ExternalPlantSpec, ScenarioFile};
    let t = table(scenario, sets)?;
    let resolved = toml::to_string(&t).map_err(|e| Failure::Other(e.to_string()))?;
    let s = match ScenarioFile::from_table(t)? {
        ScenarioFile::ClosedLoop(s) => s,
        ScenarioFile::Differentiation(_) => {
            return Err(Failure::Other(
                "a plant needs a closed-loop scenario".into(),
            ))
        }
    };
    if s.plant.get::<ExternalPlantSpec>().is_none() {
        return Err(Failure::Scenario(SimScenarioError::new(
            "plant.kind",
            "a plant from Python needs `kind = \"external\"`",
        )));
    }
    Ok((*s, resolved))
}

/// Runs a `kind = "external"` scenario whose plant's right-hand side is the callable `rhs`
/// (given the parameters named in `order` when it is not empty).
#[pyfunction]
#[pyo3(signature = (scenario, sets, rhs, order, series=true))]
fn run_with_plant<'py>(
    py: Python<'py>,
    scenario: &str,
    sets: Vec<String>,
    rhs: Py<PyAny>,
    order: Vec<String>,
    series: bool,
) -> PyResult<RunResult<'py>> {
    use slidemode_sim::scenario::ExternalPlantSpec;
    let (s, resolved) = external_scenario(scenario, &sets)?;
    let spec = s.plant.get::<ExternalPlantSpec>().expect("checked above");
    let pyplant = plant::PyPlant::new(rhs, spec, &order)
        .map_err(|m| Failure::Scenario(SimScenarioError::new("plant", m)))?;
    let error = pyplant.error.clone();
    let sim = slidemode_sim::build_with_plant(&s, Box::new(pyplant)).map_err(Failure::from)?;
    // Its plant calls Python at every stage, where a pending Ctrl-C raises `KeyboardInterrupt`
    // (kept in `error` and re-raised below): this run needs no flag.
    let outcome = py.detach(move || run_loop(sim, series, &AtomicBool::new(false)));
    if let Some(e) = error.lock().ok().and_then(|mut g| g.take()) {
        return Err(e);
    }
    let (ts, metrics) = outcome?;
    run_result(py, ts, metrics.json(), resolved)
}

/// A compiled right-hand side from Python: `(address, arguments, parameter order)`.
type NativeArgs = (usize, usize, Vec<String>);

/// The supplier of a compiled plant for every run of a batch: each run's plant reads that
/// run's `plant.parameters`.
fn native_supplier((address, arguments, order): NativeArgs) -> Result<PlantSupplier, Failure> {
    use slidemode_sim::scenario::ExternalPlantSpec;
    // SAFETY: the Python layer passes the address of a compiled function of this arity whose
    // owner it keeps alive until the call returns (`CallablePlant._native`).
    let rhs = unsafe { native_plant::NativeRhs::from_address(address, arguments) }
        .map_err(|m| Failure::Scenario(SimScenarioError::new("plant", m)))?;
    Ok(PlantSupplier(std::sync::Arc::new(move |s| {
        let spec = s.plant.get::<ExternalPlantSpec>().ok_or_else(|| {
            SimScenarioError::new("plant.kind", "a compiled plant needs `kind = \"external\"`")
        })?;
        let p = native_plant::NativePlant::new(rhs, spec, &order)
            .map_err(|m| SimScenarioError::new("plant", m))?;
        Ok(Box::new(p) as slidemode_sim::ExternalPlant)
    })))
}

/// Runs a `kind = "external"` scenario whose plant's right-hand side is the compiled function
/// `native` (no interpreter in the loop; see [`native_plant`]).
#[pyfunction]
#[pyo3(signature = (scenario, sets, native, series=true))]
fn run_with_native_plant<'py>(
    py: Python<'py>,
    scenario: &str,
    sets: Vec<String>,
    native: NativeArgs,
    series: bool,
) -> PyResult<RunResult<'py>> {
    let (s, resolved) = external_scenario(scenario, &sets)?;
    let supply = native_supplier(native)?;
    let plant = (supply.0)(&s).map_err(Failure::from)?;
    let sim = slidemode_sim::build_with_plant(&s, plant).map_err(Failure::from)?;
    let long = sim.steps() >= interrupt::INLINE_STEPS;
    let outcome = interrupt::interruptible(py, long, |stop| run_loop(sim, series, stop))?;
    let (ts, metrics) = outcome?;
    run_result(py, ts, metrics.json(), resolved)
}

fn sweep_of(
    scenario: &str,
    sets: &[String],
    sweep: &str,
    native: Option<NativeArgs>,
) -> Result<Sweep, Failure> {
    slidemode_sim::input::check_size(sweep, "the sweep")
        .map_err(|m| SimScenarioError::new("", m))?;
    let t = table(scenario, sets)?;
    let supplier = native.map(native_supplier).transpose()?;
    Sweep::with_supplier(t, sweep, supplier).map_err(|(in_sweep, e)| {
        if in_sweep {
            Failure::Scenario(SimScenarioError::new(
                format!("sweep.{}", e.path).trim_end_matches('.'),
                e.message,
            ))
        } else {
            Failure::Scenario(e)
        }
    })
}

/// Runs a whole sweep on `threads` threads (0: every core); returns `summary.csv`. `native`:
/// the compiled right-hand side of a `kind = "external"` scenario's plant.
#[pyfunction]
#[pyo3(signature = (scenario, sets, sweep, threads, native=None))]
fn sweep(
    py: Python<'_>,
    scenario: &str,
    sets: Vec<String>,
    sweep: &str,
    threads: usize,
    native: Option<NativeArgs>,
) -> PyResult<String> {
    // A sweep starts a pool of threads anyway: always on a helper thread.
    let csv = interrupt::interruptible(py, true, |stop| -> Result<String, Failure> {
        let s = sweep_of(scenario, &sets, sweep, native)?;
        let options = BatchOptions {
            threads,
            ..BatchOptions::default()
        };
        let r = s
            .run_table(&options, &interrupt::StopHook(stop))
            .map_err(Failure::Other)?;
        Ok(r.summary_csv())
    })?;
    Ok(csv?)
}

/// The number of runs of a sweep (validating it).
#[pyfunction]
#[pyo3(signature = (scenario, sets, sweep, native=None))]
fn sweep_count(
    scenario: &str,
    sets: Vec<String>,
    sweep: &str,
    native: Option<NativeArgs>,
) -> PyResult<usize> {
    Ok(sweep_of(scenario, &sets, sweep, native)?.spec.run_count())
}

/// Runs `start..stop` of a sweep; returns the outcomes as JSON (a chunk for a cluster task).
#[pyfunction]
#[pyo3(signature = (scenario, sets, sweep, start, stop, threads, native=None))]
#[allow(clippy::too_many_arguments)]
fn sweep_chunk(
    py: Python<'_>,
    scenario: &str,
    sets: Vec<String>,
    sweep: &str,
    start: usize,
    stop: usize,
    threads: usize,
    native: Option<NativeArgs>,
) -> PyResult<String> {
    let json = interrupt::interruptible(py, true, |flag| -> Result<String, Failure> {
        let s = sweep_of(scenario, &sets, sweep, native)?;
        let options = BatchOptions {
            threads,
            ..BatchOptions::default()
        };
        let outcomes = s
            .run_range(start..stop, &options, &interrupt::StopHook(flag))
            .map_err(Failure::Other)?;
        Ok(outcomes_to_json(&outcomes))
    })?;
    Ok(json?)
}

/// `summary.csv` from every chunk's outcomes.
#[pyfunction]
#[pyo3(signature = (scenario, sets, sweep, chunks, native=None))]
fn sweep_assemble(
    scenario: &str,
    sets: Vec<String>,
    sweep: &str,
    chunks: Vec<String>,
    native: Option<NativeArgs>,
) -> PyResult<String> {
    let s = sweep_of(scenario, &sets, sweep, native)?;
    let mut outcomes = Vec::new();
    for c in &chunks {
        outcomes.extend(outcomes_from_json(c).map_err(Failure::Other)?);
    }
    Ok(s.assemble(outcomes).map_err(Failure::Other)?.summary_csv())
}

/// One differentiator over samples `y` at step `dt`: `(orders, estimates (n × orders))`. A
/// non-finite estimate raises `DivergedError` at its sample (the CLI's divergence of a study).
#[pyfunction]
fn differentiate<'py>(
    py: Python<'py>,
    y: PyReadonlyArray1<'py, f64>,
    dt: f64,
    spec: &str,
) -> PyResult<(Vec<usize>, Bound<'py, PyArray2<f64>>)> {
    let samples = y.as_slice()?.to_vec();
    let spec: toml::Table = spec
        .parse()
        .map_err(|e: toml::de::Error| Failure::Other(format!("differentiator spec: {e}")))?;
    let n = samples.len();
    let long = n as u64 >= interrupt::INLINE_STEPS;
    let result = interrupt::interruptible(py, long, |stop| {
        slidemode_sim::differentiation::differentiate_samples_until(&spec, &samples, dt, &|| {
            stop.load(Ordering::Relaxed)
        })
    })?;
    let (orders, data) = result.map_err(Failure::from)?;
    let width = orders.len();
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        let k = i / width.max(1);
        return Err(Failure::Diverged(DivergenceError {
            time: k as f64 * dt,
            step: k as u64,
            state: format!("estimate.d{}", orders[i % width]),
            value: data[i],
            bound: slidemode_sim::DEFAULT_DIVERGENCE_BOUND,
            kind: DivergenceKind::Signal,
            partial: None,
            origin: None,
        })
        .into());
    }
    let array = PyArray1::from_vec(py, data).reshape([n, width])?;
    Ok((orders, array))
}

/// The shipped scenarios the Gymnasium environments start from (embedded: a wheel carries no
/// repository files).
const BUILTIN: [(&str, &str); 3] = [
    (
        "pendulum_pd",
        include_str!("../../../scenarios/pendulum_pd.toml"),
    ),
    (
        "dc_motor_pendulum_pd",
        include_str!("../../../scenarios/dc_motor_pendulum_pd.toml"),
    ),
    (
        "electropneumatic_pd",
        include_str!("../../../scenarios/electropneumatic_pd.toml"),
    ),
];

/// A shipped scenario's text by name.
#[pyfunction]
fn builtin_scenario(name: &str) -> PyResult<&'static str> {
    BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| {
            let valid: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
            PyValueError::new_err(format!(
                "no built-in scenario `{name}`; valid: {}",
                valid.join(", ")
            ))
        })
}

/// The scenario text with `key=VALUE` overrides applied (checked by the parser, not built).
#[pyfunction]
fn resolve(scenario: &str, sets: Vec<String>) -> PyResult<String> {
    let t = table(scenario, &sets)?;
    Ok(toml::to_string(&t).map_err(|e| Failure::Other(e.to_string()))?)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add("DivergedError", m.py().get_type::<DivergedError>())?;
    m.add_class::<blocks::Block>()?;
    m.add_class::<session::Session>()?;
    m.add_class::<plant_model::PlantModel>()?;
    m.add_function(wrap_pyfunction!(builtin_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(resolve, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_with_plant, m)?)?;
    m.add_function(wrap_pyfunction!(run_with_native_plant, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_count, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_assemble, m)?)?;
    m.add_function(wrap_pyfunction!(differentiate, m)?)?;
    Ok(())
}
