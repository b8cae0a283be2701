//! Core blocks as Python objects: a law or a differentiator stepped sample by sample
//! (`step`), or over whole arrays without the GIL (`run`), with its named internals.

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use slidemode_core::controllers::{
    BoundaryLayer, Pid, PidParams, SlidingModeController, SlidingModeParams, SlidingSurface,
    SuperTwistingController, SuperTwistingControllerParams, TrackingInput, Twisting,
    TwistingParams,
};
use slidemode_core::diagnostics::Diagnostics;
use slidemode_core::differentiators::{
    LevantDifferentiator, LevantDifferentiatorParams, SuperTwistingDifferentiator,
    SuperTwistingDifferentiatorParams,
};
use slidemode_core::discretization::Discretization;
use slidemode_core::observers::{
    DisturbanceObserverInput, ExtendedStateObserver, ExtendedStateObserverParams, ObserverInput,
    PracticalFiniteTimeObserver, PracticalFiniteTimeObserverParams, SuperTwistingObserver,
    SuperTwistingObserverParams, SuperTwistingObserverState, ViscousModel,
};
use slidemode_core::{DiscreteBlock, ParamError};

use crate::ScenarioError;

/// A block behind one interface: inputs in, its diagnostics out.
trait Steppable: Send + Sync {
    fn inputs(&self) -> &'static [&'static str];
    fn fields(&self) -> Vec<&'static str>;
    fn step(&mut self, input: &[f64], out: &mut [f64]);
    fn reset(&mut self);
}

/// A block whose input is built from the sample's values by `input` (named by `inputs`).
struct Adapter<B: DiscreteBlock<f64>> {
    block: B,
    inputs: &'static [&'static str],
    input: fn(&[f64]) -> B::Input,
    /// `start = "first_sample"`: sets the signal's estimate to the first sample before the
    /// first step (and again after a reset).
    prime: Option<fn(&mut B, f64)>,
    primed: bool,
}

impl<B> Steppable for Adapter<B>
where
    B: DiscreteBlock<f64> + Send + Sync,
    B::Output: Diagnostics,
{
    fn inputs(&self) -> &'static [&'static str] {
        self.inputs
    }
    fn fields(&self) -> Vec<&'static str> {
        B::Output::FIELDS.iter().map(|f| f.name).collect()
    }
    fn step(&mut self, input: &[f64], out: &mut [f64]) {
        if let (Some(prime), false) = (self.prime, self.primed) {
            prime(&mut self.block, input[0]);
        }
        self.primed = true;
        self.block.step((self.input)(input)).write(out);
    }
    fn reset(&mut self) {
        self.block.reset();
        self.primed = false;
    }
}

/// Whether a differentiator or observer starts on its first sample: `start` is
/// `"first_sample"` (the default without `initial_state`) or `"zero"`; an explicit
/// `initial_state` excludes `start`.
fn first_sample(start: Option<&str>, given: bool) -> PyResult<bool> {
    let refuse = |m: String| {
        ScenarioError::new_err(("start".to_string(), m.clone(), format!("`start`: {m}")))
    };
    match (start, given) {
        (Some(_), true) => Err(refuse(
            "give start or initial_state, not both: initial_state is an explicit start".into(),
        )),
        (None, true) => Ok(false),
        (None | Some("first_sample"), false) => Ok(true),
        (Some("zero"), false) => Ok(false),
        (Some(other), false) => Err(refuse(format!(
            "`{other}` is not a start; valid: \"first_sample\" (the estimate of the signal starts at its first sample, derivatives at 0) or \"zero\""
        ))),
    }
}

/// Any registered law on one channel (`slidemode_sim::laws::single_channel`), reading
/// `(error, error_rate, reference_rate, reference_acceleration)`.
struct AnyLaw {
    fresh: Box<dyn slidemode_sim::laws::LawStage>,
    stage: Box<dyn slidemode_sim::laws::LawStage>,
}

impl Steppable for AnyLaw {
    fn inputs(&self) -> &'static [&'static str] {
        &[
            "error",
            "error_rate",
            "reference_rate",
            "reference_acceleration",
        ]
    }
    fn fields(&self) -> Vec<&'static str> {
        self.stage.fields().iter().map(|f| f.name).collect()
    }
    fn step(&mut self, input: &[f64], out: &mut [f64]) {
        let r = [0.0, input[2], input[3], 0.0, 0.0, 0.0];
        self.stage
            .step(&input[..1], &input[1..2], &[0.0], &[r], out);
    }
    fn reset(&mut self) {
        self.stage = self.fresh.clone();
    }
}

/// A law reading `(error, error_rate)`.
fn law<B>(block: B) -> Box<dyn Steppable>
where
    B: DiscreteBlock<f64, Input = TrackingInput<f64>> + Send + Sync + 'static,
    B::Output: Diagnostics,
{
    Box::new(Adapter {
        block,
        inputs: &["error", "error_rate"],
        input: |v| TrackingInput {
            error: v[0],
            error_rate: v[1],
        },
        prime: None,
        primed: false,
    })
}

/// A differentiator that may start on its first sample (`prime` sets its `z0`).
fn differentiator<B>(block: B, prime: Option<fn(&mut B, f64)>) -> Box<dyn Steppable>
where
    B: DiscreteBlock<f64, Input = f64> + Send + Sync + 'static,
    B::Output: Diagnostics,
{
    Box::new(Adapter {
        block,
        inputs: &["signal"],
        input: |v| v[0],
        prime,
        primed: false,
    })
}

/// B2 and B3, reading `(measured state, known part of its derivative)`.
fn disturbance_observer<B>(block: B) -> Box<dyn Steppable>
where
    B: DiscreteBlock<f64, Input = DisturbanceObserverInput<f64>> + Send + Sync + 'static,
    B::Output: Diagnostics,
{
    Box::new(Adapter {
        block,
        inputs: &["measured", "known"],
        input: |v| DisturbanceObserverInput {
            measured: v[0],
            known: v[1],
        },
        prime: None,
        primed: false,
    })
}

/// B1, reading `(measured position, input)` (time is the sample count times `h`).
struct Observer<B> {
    block: B,
    h: f64,
    k: u64,
    /// `start = "first_sample"`: `x̂1` takes the first measurement before the first step.
    first_sample: bool,
}
impl<B> Steppable for Observer<B>
where
    B: DiscreteBlock<f64, Input = ObserverInput<f64>, State = SuperTwistingObserverState<f64>>
        + Send
        + Sync,
    B::Output: Diagnostics,
{
    fn inputs(&self) -> &'static [&'static str] {
        &["measured", "input"]
    }
    fn fields(&self) -> Vec<&'static str> {
        B::Output::FIELDS.iter().map(|f| f.name).collect()
    }
    fn step(&mut self, input: &[f64], out: &mut [f64]) {
        if self.k == 0 && self.first_sample {
            let mut st = self.block.state();
            st.x1_hat = input[0];
            self.block.set_state(st);
        }
        let o = self.block.step(ObserverInput {
            time: self.k as f64 * self.h,
            measured: input[0],
            input: input[1],
        });
        self.k += 1;
        o.write(out);
    }
    fn reset(&mut self) {
        self.block.reset();
        self.k = 0;
    }
}

fn refused(e: ParamError) -> PyErr {
    let text = format!("`{}`: {}", e.name(), e.describe());
    ScenarioError::new_err((e.name().to_string(), e.describe().to_string(), text))
}

fn discretization(name: &str) -> PyResult<Discretization> {
    match name {
        "explicit" | "explicit_euler" => Ok(Discretization::ExplicitEuler),
        "implicit" | "implicit_euler" => Ok(Discretization::ImplicitEuler),
        "taylor" | "taylor_augmented" => Ok(Discretization::TaylorAugmented),
        other => Err(ScenarioError::new_err((
            "discretization".to_string(),
            format!("unknown `{other}`; valid: explicit, implicit, taylor"),
            format!("`discretization`: unknown `{other}`; valid: explicit, implicit, taylor"),
        ))),
    }
}

/// A core block stepped at its sample time.
#[pyclass(module = "slidemode._native")]
pub struct Block {
    inner: Box<dyn Steppable>,
    kind: &'static str,
}

impl Block {
    fn new(kind: &'static str, inner: Box<dyn Steppable>) -> Self {
        Block { inner, kind }
    }
}

#[pymethods]
impl Block {
    /// Any controller law a scenario can name (`kind`, e.g. `smc`), its other keys as TOML,
    /// sampled at `sample_time`, on one channel.
    #[staticmethod]
    fn law(kind: &str, params: &str, sample_time: f64) -> PyResult<Block> {
        let text = format!("kind = {}\n{params}", toml::Value::String(kind.to_string()));
        let stage = slidemode_sim::laws::single_channel(&text, sample_time).map_err(|e| {
            let text = e.to_string();
            ScenarioError::new_err((e.path.clone(), e.message.clone(), text))
        })?;
        let kind: &'static str = slidemode_sim::laws::LAWS
            .iter()
            .find(|l| l.name == kind)
            .map_or("law", |l| l.name);
        Ok(Block::new(
            kind,
            Box::new(AnyLaw {
                fresh: stage.clone(),
                stage,
            }),
        ))
    }

    /// The twisting law `u = −(r1 sign e + r2 sign ė)`.
    #[staticmethod]
    fn twisting(r1: f64, r2: f64, sample_time: f64) -> PyResult<Block> {
        let b = Twisting::new(TwistingParams {
            r1,
            r2,
            sample_time,
        })
        .map_err(refused)?;
        Ok(Block::new("twisting", law(b)))
    }

    /// The super-twisting law on `σ = error_gain e + rate_gain ė`.
    #[staticmethod]
    #[pyo3(signature = (k1, k2, sample_time, error_gain=1.0, rate_gain=0.0, discretization="explicit", initial_integral=0.0))]
    fn super_twisting(
        k1: f64,
        k2: f64,
        sample_time: f64,
        error_gain: f64,
        rate_gain: f64,
        discretization: &str,
        initial_integral: f64,
    ) -> PyResult<Block> {
        let b = SuperTwistingController::new(SuperTwistingControllerParams {
            k1,
            k2,
            surface: SlidingSurface {
                error_gain,
                rate_gain,
            },
            sample_time,
            discretization: self::discretization(discretization)?,
            initial_integral,
        })
        .map_err(refused)?;
        Ok(Block::new("super_twisting", law(b)))
    }

    /// First-order SMC `u = −K sign(ė + c e)` (or a saturated/tanh boundary layer).
    #[staticmethod]
    #[pyo3(signature = (gain, surface_slope, sample_time, boundary_layer="none", width=None))]
    fn sliding_mode(
        gain: f64,
        surface_slope: f64,
        sample_time: f64,
        boundary_layer: &str,
        width: Option<f64>,
    ) -> PyResult<Block> {
        let layer = match (boundary_layer, width) {
            ("none", _) => BoundaryLayer::None,
            ("saturation", Some(width)) => BoundaryLayer::Saturation { width },
            ("tanh", Some(width)) => BoundaryLayer::Tanh { width },
            (other, w) => {
                let m = format!(
                    "`{other}` (width {w:?}); valid: \"none\", or \"saturation\"/\"tanh\" with a width"
                );
                return Err(ScenarioError::new_err((
                    "boundary_layer".to_string(),
                    m.clone(),
                    m,
                )));
            }
        };
        let b = SlidingModeController::new(SlidingModeParams {
            gain,
            surface_slope,
            boundary_layer: layer,
            sample_time,
        })
        .map_err(refused)?;
        Ok(Block::new("sliding_mode", law(b)))
    }

    /// Discrete PID on `(e, ė)`.
    #[staticmethod]
    #[pyo3(signature = (kp, ki, kd, sample_time, output_limit=None))]
    fn pid(
        kp: f64,
        ki: f64,
        kd: f64,
        sample_time: f64,
        output_limit: Option<f64>,
    ) -> PyResult<Block> {
        let b = Pid::new(PidParams {
            kp,
            ki,
            kd,
            output_limit,
            sample_time,
        })
        .map_err(refused)?;
        Ok(Block::new("pid", law(b)))
    }

    /// Levant's arbitrary-order differentiator (A2), sampled.
    #[staticmethod]
    #[pyo3(signature = (order, lipschitz, sample_time, discretization="explicit", lambdas=None, initial_state=None, start=None))]
    fn levant(
        order: usize,
        lipschitz: f64,
        sample_time: f64,
        discretization: &str,
        lambdas: Option<Vec<f64>>,
        initial_state: Option<Vec<f64>>,
        start: Option<&str>,
    ) -> PyResult<Block> {
        let first = first_sample(start, initial_state.is_some())?;
        let fixed = |v: Option<Vec<f64>>, name: &str| -> PyResult<Option<[f64; 6]>> {
            match v {
                None => Ok(None),
                Some(v) if v.len() == order + 1 => {
                    let mut a = [0.0; 6];
                    a[..v.len()].copy_from_slice(&v);
                    Ok(Some(a))
                }
                Some(v) => {
                    let m = format!("needs order + 1 = {} values, got {}", order + 1, v.len());
                    Err(ScenarioError::new_err((
                        name.to_string(),
                        m.clone(),
                        format!("`{name}`: {m}"),
                    )))
                }
            }
        };
        if !(1..=5).contains(&order) {
            let m = format!("must be 1 … 5, got {order}");
            return Err(ScenarioError::new_err((
                "order".to_string(),
                m.clone(),
                format!("`order`: {m}"),
            )));
        }
        let b = LevantDifferentiator::new(LevantDifferentiatorParams {
            order,
            lipschitz,
            lambdas: fixed(lambdas, "lambdas")?,
            sample_time,
            discretization: self::discretization(discretization)?,
            initial_state: fixed(initial_state, "initial_state")?.unwrap_or([0.0; 6]),
        })
        .map_err(refused)?;
        let prime: fn(&mut LevantDifferentiator<f64>, f64) = |b, f| {
            let mut st = b.state();
            st.z[0] = f;
            b.set_state(st);
        };
        Ok(Block::new(
            "levant",
            differentiator(b, first.then_some(prime)),
        ))
    }

    /// The super-twisting differentiator (A1), sampled.
    #[staticmethod]
    #[pyo3(signature = (k1, k2, sample_time, discretization="explicit", initial_state=None, start=None))]
    fn super_twisting_differentiator(
        k1: f64,
        k2: f64,
        sample_time: f64,
        discretization: &str,
        initial_state: Option<(f64, f64)>,
        start: Option<&str>,
    ) -> PyResult<Block> {
        let first = first_sample(start, initial_state.is_some())?;
        let initial_state = initial_state.unwrap_or((0.0, 0.0));
        let b = SuperTwistingDifferentiator::new(SuperTwistingDifferentiatorParams {
            k1,
            k2,
            sample_time,
            discretization: self::discretization(discretization)?,
            initial_state: [initial_state.0, initial_state.1],
        })
        .map_err(refused)?;
        let prime: fn(&mut SuperTwistingDifferentiator<f64>, f64) = |b, f| {
            let mut st = b.state();
            st.z0 = f;
            b.set_state(st);
        };
        Ok(Block::new(
            "super_twisting_differentiator",
            differentiator(b, first.then_some(prime)),
        ))
    }

    /// The super-twisting observer (B1) with the viscous nominal model
    /// `f_n = −damping x̂2 + input_gain u`, explicit Euler.
    #[staticmethod]
    #[pyo3(signature = (a1, a2, damping, input_gain, sample_time, initial_state=None, start=None))]
    #[allow(clippy::too_many_arguments)]
    fn super_twisting_observer(
        a1: f64,
        a2: f64,
        damping: f64,
        input_gain: f64,
        sample_time: f64,
        initial_state: Option<(f64, f64)>,
        start: Option<&str>,
    ) -> PyResult<Block> {
        let first = first_sample(start, initial_state.is_some())?;
        let initial_state = initial_state.unwrap_or((0.0, 0.0));
        let b = SuperTwistingObserver::new(
            SuperTwistingObserverParams {
                a1,
                a2,
                sample_time,
                discretization: Discretization::ExplicitEuler,
                initial_state: [initial_state.0, initial_state.1],
            },
            ViscousModel {
                damping,
                input_gain,
            },
        )
        .map_err(refused)?;
        Ok(Block::new(
            "super_twisting_observer",
            Box::new(Observer {
                block: b,
                h: sample_time,
                k: 0,
                first_sample: first,
            }),
        ))
    }

    /// The linear extended-state observer (B2) of bandwidth `ω0`, explicit Euler.
    #[staticmethod]
    #[pyo3(signature = (bandwidth, sample_time, initial_state=(0.0, 0.0)))]
    fn extended_state_observer(
        bandwidth: f64,
        sample_time: f64,
        initial_state: (f64, f64),
    ) -> PyResult<Block> {
        let b = ExtendedStateObserver::new(ExtendedStateObserverParams {
            bandwidth,
            sample_time,
            initial_state: [initial_state.0, initial_state.1],
        })
        .map_err(refused)?;
        Ok(Block::new(
            "extended_state_observer",
            disturbance_observer(b),
        ))
    }

    /// The practical finite-time observer (B3), explicit Euler.
    #[staticmethod]
    #[pyo3(signature = (kf1, kf2, r, omega1, omega2, sample_time, initial_state=(0.0, 0.0)))]
    #[allow(clippy::too_many_arguments)]
    fn practical_finite_time_observer(
        kf1: f64,
        kf2: f64,
        r: f64,
        omega1: f64,
        omega2: f64,
        sample_time: f64,
        initial_state: (f64, f64),
    ) -> PyResult<Block> {
        let b = PracticalFiniteTimeObserver::new(PracticalFiniteTimeObserverParams {
            kf1,
            kf2,
            r,
            omega1,
            omega2,
            sample_time,
            initial_state: [initial_state.0, initial_state.1],
        })
        .map_err(refused)?;
        Ok(Block::new(
            "practical_finite_time_observer",
            disturbance_observer(b),
        ))
    }

    /// Which block.
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind
    }

    /// The inputs `step` and `run` take, in order.
    #[getter]
    fn inputs(&self) -> Vec<&'static str> {
        self.inner.inputs().to_vec()
    }

    /// The outputs, in order (the law's `u` and internals; a differentiator's `z_i`).
    #[getter]
    fn fields(&self) -> Vec<&'static str> {
        self.inner.fields()
    }

    /// Back to the initial state.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// One sample: the inputs in order; returns `{field: value}`.
    #[pyo3(signature = (*values))]
    fn step<'py>(&mut self, py: Python<'py>, values: Vec<f64>) -> PyResult<Bound<'py, PyDict>> {
        let names = self.inner.inputs();
        if values.len() != names.len() {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "step takes {} ({}), got {} values",
                names.len(),
                names.join(", "),
                values.len()
            )));
        }
        let fields = self.inner.fields();
        let mut out = vec![0.0; fields.len()];
        self.inner.step(&values, &mut out);
        let d = PyDict::new(py);
        for (f, v) in fields.iter().zip(out) {
            d.set_item(*f, v)?;
        }
        Ok(d)
    }

    /// Every sample of equally long input arrays (without the GIL); returns `{field: array}`.
    #[pyo3(signature = (*arrays))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        arrays: Vec<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let names = self.inner.inputs();
        if arrays.len() != names.len() {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "run takes {} arrays ({}), got {}",
                names.len(),
                names.join(", "),
                arrays.len()
            )));
        }
        let columns: Vec<Vec<f64>> = arrays
            .iter()
            .map(|a| a.as_array().iter().copied().collect())
            .collect();
        let n = columns[0].len();
        if columns.iter().any(|c| c.len() != n) {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "the input arrays must have the same length",
            ));
        }
        let fields = self.inner.fields();
        let width = fields.len();
        let inner = &mut self.inner;
        let data: Vec<f64> = py.detach(|| {
            let mut data = vec![0.0; n * width];
            let mut input = vec![0.0; columns.len()];
            for k in 0..n {
                for (slot, c) in input.iter_mut().zip(&columns) {
                    *slot = c[k];
                }
                inner.step(&input, &mut data[k * width..(k + 1) * width]);
            }
            data
        });
        let d = PyDict::new(py);
        for (j, f) in fields.iter().enumerate() {
            let column: Vec<f64> = (0..n).map(|k| data[k * width + j]).collect();
            d.set_item(*f, PyArray1::from_vec(py, column))?;
        }
        Ok(d)
    }
}
