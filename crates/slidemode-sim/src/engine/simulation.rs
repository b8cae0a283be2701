//! A built, validated simulation and its run loop.
//!
//! Building ([`crate::build`]) validates everything; running cannot fail on configuration, only
//! by divergence, which stops the run with the time, the step and the state.

use std::collections::BTreeMap;

use serde::Serialize;
use slidemode_core::diagnostics::Quantity;

use crate::engine::closed_loop::ClosedLoop;
use crate::engine::divergence::{DivergenceError, DivergenceKind};
use crate::engine::integrator::Integrator;
use crate::engine::metrics::{
    ControlAccumulator, ControlMetrics, ErrorAccumulator, ErrorMetrics, MetricsSettings, StepInfo,
    StepInfoAccumulator,
};
use crate::engine::pipeline::Pipeline;
use crate::engine::recorder::{Column, NullSink, RowSink, TimeSeries, STOP_POLL_STEPS};
use slidemode_plants::SignalInfo;

/// Everything a run produces.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationResult {
    /// The decimated record.
    pub series: TimeSeries,
    /// Metrics over the window, at full resolution.
    pub metrics: Metrics,
}

/// `metrics.json`.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Metrics {
    /// Scenario name.
    pub scenario: String,
    /// `[start, end]` \[s\] of the metric window.
    pub window: [f64; 2],
    /// `[start, end]` \[s\] of the final (steady-state) window.
    pub final_window: [f64; 2],
    /// Band used for time-to-band and settling, if any \[output unit\].
    pub band: Option<f64>,
    /// Chattering cutoff, if any \[Hz\].
    pub chattering_cutoff: Option<f64>,
    /// Per output channel, metrics of the tracking error `e = y_m − r`.
    pub errors: BTreeMap<String, ErrorMetrics>,
    /// Per input channel, metrics of the applied input.
    pub inputs: BTreeMap<String, ControlMetrics>,
    /// Integration steps taken.
    pub steps: u64,
    /// Steps after which the plant's state had to be projected back into its physical domain
    /// (e.g. a chamber pressure outside \[exhaust, supply\]); 0 for plants without constraints.
    pub plant_projections: u64,
    /// Per output channel, python-control's `step_info` of the plant output for a set-point
    /// reference (null for a reference that varies over the window, or no step).
    #[serde(default)]
    pub step_info: BTreeMap<String, Option<StepInfo>>,
    /// The unit of every number above, by its `output.<channel>.<metric>` /
    /// `input.<channel>.<metric>` / `output.<channel>.step_info.<field>` name.
    #[serde(default)]
    pub units: BTreeMap<String, String>,
}

impl Metrics {
    /// `metrics.json`: pretty-printed, with a final newline.
    pub fn json(&self) -> String {
        // Plain numbers, strings and maps: encoding cannot fail.
        let mut json = serde_json::to_string_pretty(self).expect("metrics serialize");
        json.push('\n');
        json
    }

    /// One line per output channel for a run's summary: the RMS and steady errors and the time
    /// to the band, or why there is none (no band; the steady error above the band; the error
    /// outside the band at the window's end).
    pub fn summary_lines(&self) -> Vec<String> {
        let unit = |name: &str| {
            self.units
                .get(&format!("output.{name}.rms"))
                .filter(|u| u.as_str() != "-")
                .map_or(String::new(), |u| format!(" {u}"))
        };
        self.errors
            .iter()
            .map(|(name, e)| {
                let u = unit(name);
                let band = match (self.band, e.time_to_band, e.settling_time) {
                    (None, _, _) => "no band (set metrics.band for the time to band)".to_string(),
                    (Some(b), Some(t), Some(s)) => {
                        format!(
                            "in the band ±{b}{u} at {} s, settled from {} s",
                            digits(t),
                            digits(s)
                        )
                    }
                    (Some(b), _, _) if e.steady_state_max_abs > b => format!(
                        "never settles in the band ±{b}{u}: the steady error reaches {}{u} \
                         (metrics.band below the steady error)",
                        digits(e.steady_state_max_abs)
                    ),
                    (Some(b), Some(t), None) => format!(
                        "in the band ±{b}{u} at {} s, outside it again at the window's end",
                        digits(t)
                    ),
                    (Some(b), None, _) => format!("never in the band ±{b}{u}"),
                };
                format!(
                    "{name}: RMS error {}{u}, steady max |e| {}{u}; {band}",
                    digits(e.rms),
                    digits(e.steady_state_max_abs)
                )
            })
            .collect()
    }

    /// Every metric flattened to `output.<channel>.<metric>` / `input.<channel>.<metric>`, in a
    /// fixed order (channel name, then the metric's place in `metrics.json`): the columns of a
    /// sweep's summary.
    pub fn cells(&self) -> Vec<(String, Option<f64>)> {
        let mut out = Vec::new();
        for (name, e) in &self.errors {
            for (metric, v) in e.cells() {
                out.push((format!("output.{name}.{metric}"), v));
            }
        }
        for (name, u) in &self.inputs {
            for (metric, v) in u.cells() {
                out.push((format!("input.{name}.{metric}"), v));
            }
        }
        for (name, s) in &self.step_info {
            for (field, v) in s.iter().flat_map(StepInfo::cells) {
                out.push((format!("output.{name}.step_info.{field}"), v));
            }
        }
        out
    }
}

/// A ready-to-run simulation.
pub struct Simulation {
    pub(crate) name: String,
    pub(crate) lp: ClosedLoop,
    pub(crate) integrator: Integrator,
    pub(crate) x0: Vec<f64>,
    pub(crate) dt: f64,
    pub(crate) steps: u64,
    pub(crate) decimation: u64,
    pub(crate) divergence_bound: f64,
    pub(crate) state_names: Vec<String>,
    pub(crate) metrics: MetricsSettings,
    /// The plant's parameters, from which the lockstep builds its lanes' plant.
    pub(crate) plant_lanes: std::sync::Arc<dyn crate::engine::lane_blocks::PlantLanes>,
}

impl Simulation {
    /// The scenario's `name`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The error and its rate per channel at `t = 0`, as the loop first sees them (for
    /// `slidemode check`'s reaching-time bounds).
    pub(crate) fn initial_errors(mut self) -> Vec<(f64, f64)> {
        let mut x = std::mem::take(&mut self.x0);
        self.lp.start(0.0, &mut x);
        self.lp.sample(0, 0.0, &x);
        let sig = &self.lp.sig;
        sig.e.iter().copied().zip(sig.d.iter().copied()).collect()
    }

    /// Integration steps of the run.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Rows of the record: every `decimation`-th step and the last.
    pub fn rows(&self) -> u64 {
        self.steps / self.decimation + 1 + u64::from(self.steps % self.decimation != 0)
    }

    /// The recorded columns, in order.
    pub fn columns(&self) -> Vec<Column> {
        let p = self.lp.plant.as_ref();
        let col = |name: String, unit: &str| Column {
            name,
            unit: unit.to_string(),
        };
        let mut cols = vec![col("time".into(), "s")];
        cols.extend(
            p.states()
                .iter()
                .map(|s| col(format!("state.{}", s.name), s.unit)),
        );
        cols.extend(
            p.inputs()
                .iter()
                .map(|s| col(format!("input.{}", s.name), s.unit)),
        );
        cols.extend(
            p.outputs()
                .iter()
                .map(|s| col(format!("output.{}", s.name), s.unit)),
        );
        cols.extend(
            p.outputs()
                .iter()
                .map(|s| col(format!("reference.{}", s.name), s.unit)),
        );
        cols.extend(
            p.outputs()
                .iter()
                .map(|s| col(format!("measured.{}", s.name), s.unit)),
        );
        cols.extend(
            p.outputs()
                .iter()
                .map(|s| col(format!("error.{}", s.name), s.unit)),
        );
        cols.extend(
            p.outputs()
                .iter()
                .map(|s| col(format!("error_rate.{}", s.name), &format!("{}/s", s.unit))),
        );
        cols.extend(
            p.inputs()
                .iter()
                .map(|s| col(format!("command.{}", s.name), s.unit)),
        );
        let unit_of = |q: Quantity, out: &str, input: &str| match q {
            Quantity::Input => input.to_string(),
            Quantity::Output => out.to_string(),
            Quantity::OutputRate => format!("{out}/s"),
            Quantity::OutputDerivative(k) => format!("{out}/s^{k}"),
            Quantity::OutputIntegral => format!("{out} s"),
            Quantity::Dimensionless => "-".to_string(),
            Quantity::Unit(u) => u.to_string(),
        };
        for (i, out) in p.outputs().iter().enumerate() {
            let input = p.inputs().get(i).map_or("-", |s| s.unit);
            for f in self.lp.derivative.fields() {
                cols.push(Column {
                    name: format!("derivative.{}.{}", out.name, f.name),
                    unit: unit_of(f.quantity, out.unit, input),
                });
            }
        }
        let law_unit = self.law_unit_suffix();
        for (i, out) in p.outputs().iter().enumerate() {
            let input_unit = law_unit(i);
            for f in self.lp.controller.fields() {
                cols.push(Column {
                    name: format!("controller.{}.{}", out.name, f.name),
                    unit: unit_of(f.quantity, out.unit, &input_unit),
                });
            }
        }
        if let Some(pf) = &self.lp.pre_feedback {
            for (name, unit) in pf.columns() {
                cols.push(col(format!("pre_feedback.{name}"), unit));
            }
        }
        cols.extend(
            p.disturbances()
                .iter()
                .map(|s| col(format!("disturbance.{}", s.name), s.unit)),
        );
        cols
    }

    /// Unit of the channel laws' outputs ν: the input unit, unless an input gain converts them.
    fn law_unit_suffix(&self) -> impl Fn(usize) -> String + '_ {
        use crate::engine::controller::InputGain;
        move |i| {
            let p = self.lp.plant.as_ref();
            let input = p.inputs().get(i).map_or("-", |s| s.unit);
            match self.lp.controller.gain {
                InputGain::Identity => input.to_string(),
                InputGain::Plant => format!("{}/s^2", p.outputs()[i].unit),
                InputGain::Diagonal(_) => format!("({input})/gain"),
            }
        }
    }

    /// Runs without recording a time series; returns the metrics.
    pub fn run_metrics(
        self,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Metrics, DivergenceError> {
        self.run_into(&mut NullSink, progress)
    }

    /// Runs from the initial state and keeps the decimated record in memory.
    pub fn run(
        self,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<SimulationResult, DivergenceError> {
        let mut series = TimeSeries::new(self.columns());
        let metrics = self.run_into(&mut series, progress)?;
        Ok(SimulationResult { series, metrics })
    }

    /// Runs from the initial state, keeping the decimated record and, at every step, `time`
    /// and the columns named in `columns` (see [`FullResolution`](crate::engine::recorder::FullResolution)).
    pub fn run_full_resolution(
        self,
        columns: &[&str],
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<(SimulationResult, TimeSeries), DivergenceError> {
        let mut sink = crate::engine::recorder::FullResolution::new(self.columns(), columns);
        let metrics = self.run_into(&mut sink, progress)?;
        Ok((
            SimulationResult {
                series: sink.record,
                metrics,
            },
            sink.full,
        ))
    }

    /// Runs from the initial state, handing each recorded row (every `decimation`-th step and
    /// the last) to `sink` as it is computed; `progress(k, steps)` is called now and then.
    /// Memory does not grow with the duration: metrics accumulate online. A loop of the shape
    /// [`crate::engine::compiled`] covers runs as one monomorphic loop; the others run the general
    /// pipeline. Both give the same bytes.
    pub fn run_into(
        self,
        sink: &mut dyn RowSink,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Metrics, DivergenceError> {
        self.run_pipeline(sink, progress, true)
    }

    /// Whether [`Self::run_into`] takes the compiled loop ([`crate::engine::compiled`]) for this run.
    pub fn is_compiled(&self) -> bool {
        crate::engine::compiled::compilable(&self.lp)
    }

    /// [`Self::run`] through the general pipeline even where the compiled loop applies: the
    /// reference the compiled loop is tested against (the bytes must agree).
    pub fn run_general(
        self,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<SimulationResult, DivergenceError> {
        let mut series = TimeSeries::new(self.columns());
        let metrics = self.run_pipeline(&mut series, progress, false)?;
        Ok(SimulationResult { series, metrics })
    }

    fn run_pipeline(
        self,
        sink: &mut dyn RowSink,
        progress: &mut dyn FnMut(u64, u64),
        compiled: bool,
    ) -> Result<Metrics, DivergenceError> {
        let (mut plan, mut lp) = self.into_plan();
        if compiled && crate::engine::compiled::compilable(&lp) {
            return crate::engine::compiled::run(lp, &mut plan, sink, progress);
        }
        run_loop(&mut lp, &mut plan, sink, progress)
    }

    /// The run's plan and its loop.
    pub(crate) fn into_plan(self) -> (RunPlan, ClosedLoop) {
        let p = self.lp.plant.as_ref();
        let plan = RunPlan {
            columns: self.columns(),
            outputs: p.outputs().to_vec(),
            inputs: p.inputs().to_vec(),
            name: self.name,
            integrator: self.integrator,
            x0: self.x0,
            dt: self.dt,
            steps: self.steps,
            decimation: self.decimation,
            divergence_bound: self.divergence_bound,
            state_names: self.state_names,
            metrics: self.metrics,
        };
        (plan, self.lp)
    }
}

/// Everything a run needs besides the loop itself.
pub(crate) struct RunPlan {
    pub name: String,
    pub integrator: Integrator,
    pub x0: Vec<f64>,
    pub dt: f64,
    pub steps: u64,
    pub decimation: u64,
    pub divergence_bound: f64,
    pub state_names: Vec<String>,
    pub metrics: MetricsSettings,
    /// The recorded columns (named in a divergence).
    pub columns: Vec<Column>,
    pub outputs: Vec<SignalInfo>,
    pub inputs: Vec<SignalInfo>,
}

/// The metric accumulators of a finished run, one per output and input channel.
pub(crate) struct Accumulated {
    pub errors: Vec<ErrorAccumulator>,
    pub inputs: Vec<ControlAccumulator>,
    pub steps_info: Vec<StepInfoAccumulator>,
    pub plant_projections: u64,
}

impl RunPlan {
    fn check(&self, k: u64, x: &[f64]) -> Result<(), DivergenceError> {
        for (i, v) in x.iter().enumerate() {
            if !v.is_finite() || v.abs() > self.divergence_bound {
                return Err(DivergenceError {
                    time: k as f64 * self.dt,
                    step: k,
                    state: self.state_names[i].clone(),
                    value: *v,
                    bound: self.divergence_bound,
                    kind: DivergenceKind::State,
                    partial: None,
                    origin: None,
                });
            }
        }
        Ok(())
    }

    /// The stop a sink asked for ([`RowSink::stop_requested`]) before step `k`.
    fn interruption(&self, k: u64) -> DivergenceError {
        DivergenceError {
            time: k as f64 * self.dt,
            step: k,
            state: String::new(),
            value: f64::NAN,
            bound: self.divergence_bound,
            kind: DivergenceKind::Interrupted,
            partial: None,
            origin: None,
        }
    }

    /// The first non-finite recorded signal at step `k`, named by its column.
    fn signal_divergence<L: Pipeline>(&self, lp: &L, k: u64, t: f64, x: &[f64]) -> DivergenceError {
        let mut row = Vec::new();
        lp.record_row(t, x, &mut row);
        let (name, value) = row
            .iter()
            .zip(&self.columns)
            .find(|(v, _)| !v.is_finite())
            .map_or_else(
                // `u_cmd` is not recorded when the actuator leaves the command unchanged.
                || ("command".to_string(), f64::NAN),
                |(v, c)| (c.name.clone(), *v),
            );
        DivergenceError {
            time: t,
            step: k,
            state: name,
            value,
            bound: self.divergence_bound,
            kind: DivergenceKind::Signal,
            partial: None,
            origin: None,
        }
    }

    /// The metrics of the samples accumulated over `steps` steps.
    fn finish(
        &self,
        errors: &[ErrorAccumulator],
        inputs: &[ControlAccumulator],
        steps_info: &[StepInfoAccumulator],
        steps: u64,
        plant_projections: u64,
    ) -> Metrics {
        let [_, w1] = self.metrics.window;
        let errors = self
            .outputs
            .iter()
            .zip(errors)
            .map(|(s, e)| (s.name.to_string(), e.finish()))
            .collect();
        let inputs = self
            .inputs
            .iter()
            .zip(inputs)
            .map(|(s, u)| (s.name.to_string(), u.finish()))
            .collect();
        let step_info = self
            .outputs
            .iter()
            .zip(steps_info)
            .map(|(s, a)| (s.name.to_string(), a.finish()))
            .collect();
        let mut units = BTreeMap::new();
        let power = |u: &str, k: &str| {
            // A product or quotient (`N m`, `N.m`, `m/s`) is parenthesized; `-` is unitless.
            if u.contains([' ', '/', '.', '*']) {
                format!("({u}){k}")
            } else {
                format!("{u}{k}")
            }
        };
        for s in &self.outputs {
            let u = s.unit;
            for (metric, unit) in [
                ("ame", u.to_string()),
                ("mean", u.to_string()),
                ("mse", power(u, "^2")),
                ("sd", u.to_string()),
                ("rms", u.to_string()),
                ("iae", format!("{u} s")),
                ("ise", format!("{} s", power(u, "^2"))),
                ("itae", format!("{u} s^2")),
                ("time_to_band", "s".into()),
                ("settling_time", "s".into()),
                ("steady_state_mean_abs", u.to_string()),
                ("steady_state_max_abs", u.to_string()),
                ("overshoot", u.to_string()),
                ("step_info.step", u.to_string()),
                ("step_info.rise_time", "s".into()),
                ("step_info.peak", u.to_string()),
                ("step_info.peak_time", "s".into()),
                ("step_info.overshoot", "%".into()),
                ("step_info.settling_time", "s".into()),
                ("step_info.settling_band", u.to_string()),
            ] {
                units.insert(format!("output.{}.{metric}", s.name), unit);
            }
        }
        for s in &self.inputs {
            let u = s.unit;
            for (metric, unit) in [
                ("energy", format!("{} s", power(u, "^2"))),
                ("peak", u.to_string()),
                ("total_variation_per_second", format!("{u}/s")),
                ("high_frequency_power_share", "-".into()),
            ] {
                units.insert(format!("input.{}.{metric}", s.name), unit);
            }
        }
        Metrics {
            step_info,
            units,
            scenario: self.name.clone(),
            window: self.metrics.window,
            final_window: [w1 - self.metrics.final_window, w1],
            band: self.metrics.band,
            chattering_cutoff: self.metrics.chattering_cutoff,
            errors,
            inputs,
            steps,
            plant_projections,
        }
    }

    /// The metrics of a whole run from its accumulators (one per channel of this plan), or the
    /// divergence of a metric that overflowed.
    pub(crate) fn metrics_of(
        &self,
        errors: &[ErrorAccumulator],
        inputs: &[ControlAccumulator],
        steps_info: &[StepInfoAccumulator],
        plant_projections: u64,
    ) -> Result<Metrics, DivergenceError> {
        let metrics = self.finish(errors, inputs, steps_info, self.steps, plant_projections);
        // Finite samples can still sum past f64's range (a reference of 1e308): a metric that
        // overflows is reported, never written as null.
        let overflow = metrics
            .cells()
            .into_iter()
            .find(|(_, v)| v.is_some_and(|v| !v.is_finite()));
        if let Some((name, value)) = overflow {
            return Err(DivergenceError {
                time: self.steps as f64 * self.dt,
                step: self.steps,
                state: name,
                value: value.unwrap_or(f64::NAN),
                bound: self.divergence_bound,
                kind: DivergenceKind::Metric,
                // Its metrics are the overflowed ones: none to report.
                partial: None,
                origin: None,
            });
        }
        Ok(metrics)
    }
}

/// The run loop over any pipeline: the general [`ClosedLoop`] or a compiled one.
pub(crate) fn run_loop<L: Pipeline>(
    lp: &mut L,
    plan: &mut RunPlan,
    sink: &mut dyn RowSink,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Metrics, DivergenceError> {
    let acc = accumulate(lp, plan, sink, progress)?;
    plan.metrics_of(
        &acc.errors,
        &acc.inputs,
        &acc.steps_info,
        acc.plant_projections,
    )
}

/// The run loop: steps `lp` from `plan.x0` and accumulates the metrics of every channel.
pub(crate) fn accumulate<L: Pipeline>(
    lp: &mut L,
    plan: &mut RunPlan,
    sink: &mut dyn RowSink,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Accumulated, DivergenceError> {
    let mut errors: Vec<ErrorAccumulator> = plan
        .outputs
        .iter()
        .map(|_| ErrorAccumulator::new(&plan.metrics))
        .collect();
    let mut inputs: Vec<ControlAccumulator> = plan
        .inputs
        .iter()
        .map(|_| ControlAccumulator::new(&plan.metrics, plan.dt))
        .collect();
    let mut steps_info: Vec<StepInfoAccumulator> =
        vec![StepInfoAccumulator::default(); errors.len()];
    let [w0, w1] = plan.metrics.window;
    let half = 0.5 * plan.dt;
    let window_samples = ((w1 - w0) / plan.dt).round() as usize + 1;
    for acc in &mut inputs {
        acc.reserve(window_samples);
    }
    let mut x = plan.x0.clone();
    // Left limits e(t⁻), u(t⁻) at sample instants, for the integrals (see `metrics`).
    let mut e_before = vec![0.0; errors.len()];
    let mut u_before = vec![0.0; inputs.len()];
    let mut row = Vec::new(); // sized by the first record, reused after
    let report_every = (plan.steps / 200).max(1);
    let every_step = sink.every_step();
    let mut plant_projections = 0u64;
    // The metrics so far, for a run that stops early (a diverged run still reports them).
    macro_rules! diverged {
        ($error:expr, $k:expr) => {{
            let mut error = $error;
            error.partial = Some(Box::new(plan.finish(
                &errors,
                &inputs,
                &steps_info,
                $k,
                plant_projections,
            )));
            return Err(error);
        }};
    }
    for k in 0..=plan.steps {
        let t = k as f64 * plan.dt;
        if k % STOP_POLL_STEPS == 0 && sink.stop_requested() {
            diverged!(plan.interruption(k), k);
        }
        if k == 0 {
            lp.start(t, &mut x);
        }
        let in_window = t >= w0 - half && t <= w1 + half;
        let jumps = k > 0 && in_window && lp.is_instant(k);
        if jumps {
            lp.evaluate(t, &x);
            crate::engine::short_copy::copy(&mut e_before, lp.errors());
            crate::engine::short_copy::copy(&mut u_before, lp.applied_inputs());
        }
        lp.sample(k, t, &x);
        if !lp.signals_finite() {
            let mut e = plan.signal_divergence(lp, k, t, &x);
            e.origin = lp.plant_failure();
            diverged!(e, k);
        }
        let recorded = k % plan.decimation == 0 || k == plan.steps;
        if recorded || every_step {
            lp.record_row(t, &x, &mut row);
            if every_step {
                sink.step_row(&row);
            }
            if recorded {
                sink.row(&row);
            }
        }
        if in_window {
            for (i, (acc, y)) in steps_info.iter_mut().zip(lp.outputs()).enumerate() {
                acc.push(t, *y, lp.reference(i));
            }
            let (e_now, u_now) = (lp.errors(), lp.applied_inputs());
            if jumps {
                for ((acc, e), b) in errors.iter_mut().zip(e_now).zip(&e_before) {
                    acc.push_held(t, *b, *e);
                }
                for ((acc, u), b) in inputs.iter_mut().zip(u_now).zip(&u_before) {
                    acc.push_held(t, *b, *u);
                }
            } else {
                for (acc, e) in errors.iter_mut().zip(e_now) {
                    acc.push(t, *e);
                }
                for (acc, u) in inputs.iter_mut().zip(u_now) {
                    acc.push(t, *u);
                }
            }
        }
        if k % report_every == 0 {
            progress(k, plan.steps);
        }
        if k == plan.steps {
            break;
        }
        plan.integrator.step(lp, t, plan.dt, &mut x);
        if lp.project((k + 1) as f64 * plan.dt, plan.dt, &mut x) {
            plant_projections += 1;
        }
        if let Err(mut e) = plan.check(k + 1, &x) {
            if !e.value.is_finite() {
                e.origin = lp.plant_failure().or_else(|| {
                    lp.plant_origin()
                        .map(|(at, column)| format!("{at} at column {column}"))
                });
            }
            diverged!(e, k + 1);
        }
    }
    progress(plan.steps, plan.steps);
    Ok(Accumulated {
        errors,
        inputs,
        steps_info,
        plant_projections,
    })
}

/// `x` to four significant digits, in plain notation between 1e-3 and 1e5.
fn digits(x: f64) -> String {
    let magnitude = x.abs();
    if x == 0.0 || !x.is_finite() {
        format!("{x}")
    } else if (1e-3..1e5).contains(&magnitude) {
        // Decimals for four significant digits (no platform log10: the sources that compute a
        // run call none).
        let mut decimals = 3_usize;
        let mut scaled = magnitude;
        while scaled >= 10.0 && decimals > 0 {
            scaled /= 10.0;
            decimals -= 1;
        }
        while scaled < 1.0 {
            scaled *= 10.0;
            decimals += 1;
        }
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}
