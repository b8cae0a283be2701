//! The lockstep: [`LANES`] runs of one loop structure advanced together, one run per lane of
//! every number ([`Lanes`]), so that each block's arithmetic serves all of
//! them at once and the time-only terms (reference, disturbances), the stage glue and the run
//! loop's bookkeeping are paid once per group instead of once per run.
//!
//! Which runs: a group of runs that the compiled loop covers ([`crate::engine::compiled`]) and that
//! differ in numbers only — the same plant kind, derivative source, law, reference,
//! disturbances, integrator, step, duration and metric settings, with the plant, derivative
//! source and law on the lane shortlist ([`crate::engine::lane_blocks`]). Sensors (noise, quantization,
//! sampling) stay one per run, lane by lane; the controller and the derivative source may be
//! sampled. Batches try every group of
//! [`LANES`] consecutive variants ([`crate::runs::batch`]).
//!
//! Bytes: every stage makes the same operations on each lane as [`crate::engine::compiled`]'s loop on
//! the run (the lanes' operations are `f64`'s own, lane by lane), so each run's metrics are its
//! scalar metrics, bit for bit; `tests/lockstep.rs` checks it. A run whose lanes leave lockstep
//! (a branch that goes both ways, see [`crate::engine::lanes`]), diverges or overflows a metric makes
//! the whole group run again one run at a time, so every outcome, including a divergence's
//! message, is the scalar one.
//!
//! The state of the group is one `f64` vector with run `j`'s state `i` at `i · LANES + j`: the
//! integrators act element by element, so each run is integrated exactly as alone. The run
//! loop sees the group as a loop with `LANES` output and input channels and
//! keeps one set of metric accumulators per run.

use core::slice::{from_mut, from_ref};

use num_traits::Zero;
use slidemode_core::functions::clamp_symmetric;
use slidemode_plants::Plant;

use crate::engine::closed_loop::{ClosedLoop, Layout, ReferenceChannel};
use crate::engine::compiled::compilable;
use crate::engine::controller::{InputGain, Mode};
use crate::engine::derivative::DerivativeSource;
use crate::engine::integrator::{Integrator, OdeSystem};
use crate::engine::lane_blocks::{gather, same, Lane, LaneLaw, PlantLanes, LANES};
use crate::engine::lanes::{take_divergence, Lanes};
use crate::engine::law_stage::LawInput;
use crate::engine::pipeline::Pipeline;
use crate::engine::recorder::{NullSink, RowSink};
use crate::engine::sensor::Sensor;
use crate::engine::signal::{Derivatives, Signal};
use crate::engine::simulation::{accumulate, Metrics, RunPlan, Simulation};
use crate::engine::time_cache::{SignalTerms, TimeCache};

/// Runs `sims` (exactly [`LANES`] of them) in lockstep and returns each run's metrics, or
/// `None` when the group cannot run in lanes or did not stay in lockstep to the end (diverged,
/// left lockstep, overflowed a metric): the caller then runs each alone.
pub fn run_group(sims: Vec<Simulation>) -> Option<Vec<Metrics>> {
    run_group_polled(sims, &mut NullSink)
}

/// As [`run_group`], polling `sink` for a stop ([`RowSink::stop_requested`]; it also gets the
/// group's rows, which it should drop): a stopped group returns `None`.
pub(crate) fn run_group_polled(
    sims: Vec<Simulation>,
    sink: &mut dyn RowSink,
) -> Option<Vec<Metrics>> {
    if sims.len() != LANES || !sims.iter().all(|s| compilable(&s.lp)) {
        return None;
    }
    // Decisions from here on, the gathered blocks' constructors included (parameter checks,
    // a Riccati iteration), must agree in every lane.
    take_divergence();
    let each: Vec<&dyn PlantLanes> = sims.iter().map(|s| &*s.plant_lanes).collect();
    let plant = each[0].lanes(&each)?;
    let (plans, loops): (Vec<RunPlan>, Vec<ClosedLoop>) =
        sims.into_iter().map(Simulation::into_plan).unzip();
    let mut group = LaneLoop::gather(&loops, plant)?;
    let mut plan = group_plan(&plans)?;
    if take_divergence() {
        return None;
    }
    let acc = accumulate(&mut group, &mut plan, sink, &mut |_, _| {}).ok()?;
    if take_divergence() {
        return None;
    }
    plans
        .iter()
        .enumerate()
        .map(|(j, p)| {
            p.metrics_of(
                &acc.errors[j..=j],
                &acc.inputs[j..=j],
                &acc.steps_info[j..=j],
                acc.plant_projections,
            )
            .ok()
        })
        .collect()
}

/// The group's plan: the runs' common settings, their states interleaved, one output and one
/// input channel per run.
fn group_plan(plans: &[RunPlan]) -> Option<RunPlan> {
    let each: Vec<&RunPlan> = plans.iter().collect();
    same(&each, |p| {
        (
            p.dt.to_bits(),
            p.steps,
            p.decimation,
            p.divergence_bound.to_bits(),
            p.integrator.kind(),
            p.x0.len(),
        )
    })?;
    same(&each, |p| p.metrics.clone())?;
    let p0 = &plans[0];
    let (output, input) = match (p0.outputs.as_slice(), p0.inputs.as_slice()) {
        ([o], [i]) => (*o, *i),
        _ => return None,
    };
    let n = p0.x0.len() * LANES;
    Some(RunPlan {
        name: p0.name.clone(),
        integrator: Integrator::new(p0.integrator.kind(), n),
        x0: (0..n).map(|k| plans[k % LANES].x0[k / LANES]).collect(),
        dt: p0.dt,
        steps: p0.steps,
        decimation: p0.decimation,
        divergence_bound: p0.divergence_bound,
        state_names: (0..n)
            .map(|k| format!("run {} {}", k % LANES, p0.state_names[k / LANES]))
            .collect(),
        metrics: p0.metrics.clone(),
        columns: p0.columns.clone(),
        outputs: vec![output; LANES],
        inputs: vec![input; LANES],
    })
}

/// `InputGain` with the runs' gains in lanes.
enum LaneGain {
    Identity,
    Diagonal(Lane),
    Plant,
}

/// The group's loop: `SingleLoop` of [`crate::engine::compiled`] with every signal in lanes.
struct LaneLoop {
    plant: Box<dyn Plant<Lane> + Send + Sync>,
    derivative: DerivativeSource<Lane>,
    /// `ë` where the derivative source estimates it, else 0.
    second: [Lane; 1],
    law: Box<dyn LaneLaw>,
    /// The controller's mode (the same in every run).
    mode: Mode,
    /// `u_c` held in sampled mode.
    held_u: Lane,
    gain: LaneGain,
    saturation: Option<Lane>,
    /// Each run's sensor.
    sensors: Vec<Sensor>,
    /// `start` took the sensors' samples of step 0 (see `SingleLoop::start`).
    sensor_sampled: bool,
    reference: Signal,
    disturbances: Vec<Signal>,
    layout: Layout,
    reference_order: usize,
    reads_output_rate: bool,
    time_terms: TimeCache<SignalTerms>,
    fresh: bool,
    /// The group's state and its derivative, per state index.
    x: Vec<Lane>,
    dx: Vec<Lane>,
    law_diag: Vec<Lane>,
    law_dx: Vec<Lane>,
    matrix: [Lane; 1],
    r: Derivatives,
    y: Lane,
    y_rate: Lane,
    y_m: Lane,
    e: Lane,
    d: Lane,
    u_c: Lane,
    u_cmd: Lane,
    u_a: Lane,
    w: Vec<f64>,
    w_lanes: Vec<Lane>,
}

impl LaneLoop {
    /// The group's loop from each run's loop, when they differ in numbers only and every part
    /// has a lane form.
    fn gather(loops: &[ClosedLoop], plant: Box<dyn Plant<Lane> + Send + Sync>) -> Option<Self> {
        let each: Vec<&ClosedLoop> = loops.iter().collect();
        let lp = &loops[0];
        let layout = same(&each, |l| l.layout.clone())?;
        same(&each, |l| l.reference_order)?;
        let reference = same(&each, |l| match l.references.as_slice() {
            [ReferenceChannel::Signal(s)] => Some(s.clone()),
            _ => None,
        })??;
        let disturbances = same(&each, |l| l.disturbances.clone())?;
        // Each run keeps its own sensor (its noise streams, holds and delays), run lane by
        // lane with the scalar code; their instants must coincide.
        same(&each, |l| {
            (
                l.sensor.noise.as_ref().map(|n| n.period_steps),
                l.sensor.sampling.as_ref().map(|s| s.period_steps),
            )
        })?;
        let sensors = each.iter().map(|l| l.sensor.clone()).collect();
        let mode = same(&each, |l| l.controller.mode)?;
        let saturation = match same(&each, |l| l.actuator.saturation.is_some())? {
            true => Some(gather(&each, |l| l.actuator.saturation.unwrap_or(f64::NAN))),
            false => None,
        };
        same(&each, |l| std::mem::discriminant(&l.controller.gain))?;
        let gain = match &lp.controller.gain {
            InputGain::Identity => LaneGain::Identity,
            InputGain::Plant => LaneGain::Plant,
            InputGain::Diagonal(_) => {
                LaneGain::Diagonal(gather(&each, |l| match &l.controller.gain {
                    InputGain::Diagonal(g) => g.first().copied().unwrap_or(f64::NAN),
                    _ => f64::NAN,
                }))
            }
        };
        let sources: Vec<_> = each.iter().map(|l| &l.derivative).collect();
        let derivative = DerivativeSource::<Lane>::gather(&sources)?;
        let stages = each
            .iter()
            .map(|l| l.controller.laws.as_deref())
            .collect::<Option<Vec<_>>>()?;
        let law = stages[0].lanes(&stages)?;
        let signal = |f: fn(&ClosedLoop) -> f64| gather(&each, f);
        let n = lp.layout.actuator.end;
        let mut group = LaneLoop {
            reads_output_rate: derivative.reads_output_rate(),
            second: [Lane::zero()],
            law_diag: vec![Lane::zero(); law.width()],
            law_dx: match mode {
                Mode::Continuous => vec![Lane::zero(); law.state_dim()],
                Mode::Sampled { .. } => Vec::new(),
            },
            mode,
            held_u: Lane::zero(),
            x: vec![Lane::zero(); n],
            dx: vec![Lane::zero(); n],
            matrix: [Lane::zero()],
            r: lp.sig.r[0],
            y: signal(|l| l.sig.y[0]),
            y_rate: signal(|l| l.sig.y_rate[0]),
            y_m: signal(|l| l.sig.y_m[0]),
            e: signal(|l| l.sig.e[0]),
            d: signal(|l| l.sig.d[0]),
            u_c: signal(|l| l.sig.u_c[0]),
            u_cmd: signal(|l| l.sig.u_cmd[0]),
            u_a: signal(|l| l.sig.u_a[0]),
            w: lp.sig.w.clone(),
            w_lanes: vec![Lane::zero(); disturbances.len()],
            time_terms: TimeCache::new(SignalTerms::new(disturbances.len())),
            fresh: false,
            reference_order: lp.reference_order,
            plant,
            derivative,
            law,
            gain,
            saturation,
            sensors,
            sensor_sampled: false,
            reference,
            disturbances,
            layout,
        };
        // The parts' state sizes must be the scalar ones (the layout is shared).
        let l = &group.layout;
        (group.derivative.state_dim() == l.derivative.len()
            && group.law_dx.len() == l.controller.len()
            && l.reference.is_empty()
            && l.actuator.is_empty())
        .then_some(())?;
        group.w_lanes = group.w.iter().map(|&v| Lane::splat(v)).collect();
        Some(group)
    }

    /// The group's `f64` state (run `j`'s state `i` at `i · LANES + j`) into `self.x`.
    fn load(&mut self, x: &[f64]) {
        for (lane, chunk) in self.x.iter_mut().zip(x.chunks_exact(LANES)) {
            *lane = Lanes(core::array::from_fn(|j| chunk[j]));
        }
    }

    fn store(from: &[Lane], x: &mut [f64]) {
        for (lane, chunk) in from.iter().zip(x.chunks_exact_mut(LANES)) {
            chunk.copy_from_slice(&lane.0);
        }
    }

    fn time_terms(&mut self, t: f64) -> usize {
        let (reference, disturbances) = (&self.reference, &self.disturbances);
        let order = self.reference_order;
        self.time_terms
            .slot(t, |slot| slot.fill(reference, disturbances, order, t))
    }

    /// Each run's sensor samples its true output at step `k`.
    fn sample_sensors(&mut self, k: u64) {
        for (j, sensor) in self.sensors.iter_mut().enumerate() {
            sensor.sample(k, from_ref(&self.y.0[j]));
        }
    }

    /// `Controller::is_instant`.
    fn controller_instant(&self, k: u64) -> bool {
        matches!(self.mode, Mode::Sampled { period_steps } if k % period_steps == 0)
    }

    fn law_input(&self) -> LawInput<Lane> {
        LawInput {
            error: self.e,
            error_rate: self.d,
            error_acceleration: self.second[0],
            reference_rate: Lane::splat(self.r[1]),
            reference_acceleration: Lane::splat(self.r[2]),
        }
    }

    /// `Controller::apply_gain` for one channel, lane by lane.
    fn apply_gain(&mut self) -> Lane {
        let nu = self.law_diag[0];
        match self.gain {
            LaneGain::Identity => nu,
            LaneGain::Diagonal(g) => g * nu,
            LaneGain::Plant => {
                self.plant
                    .input_matrix(from_ref(&self.y_m), &mut self.matrix);
                // The scalar loop's one-term sum, per lane.
                let m = self.matrix[0];
                Lanes(core::array::from_fn(|j| {
                    [m.0[j] * nu.0[j]].into_iter().sum::<f64>()
                }))
            }
        }
    }

    /// `SingleLoop::evaluate_at` on the loaded state.
    fn evaluate_at(&mut self, t: f64) {
        let slot = self.time_terms(t);
        self.r = self.time_terms.get(slot).r;
        let tl = Lane::splat(t);
        let l = &self.layout;
        let xp = &self.x[l.plant.clone()];
        self.plant
            .output(tl, xp, from_ref(&self.u_a), from_mut(&mut self.y));
        if self.reads_output_rate {
            self.plant
                .output_rate(tl, xp, from_ref(&self.u_a), from_mut(&mut self.y_rate));
        }
        for (j, sensor) in self.sensors.iter().enumerate() {
            sensor.measure(from_ref(&self.y.0[j]), from_mut(&mut self.y_m.0[j]));
        }
        self.e = self.y_m - Lane::splat(self.r[0]);
        self.derivative.rate(
            tl,
            &self.x[l.derivative.clone()],
            from_ref(&self.e),
            from_ref(&self.y_m),
            from_ref(&self.u_a),
            from_ref(&self.y_rate),
            from_ref(&self.r),
            from_mut(&mut self.d),
        );
        self.derivative.second_derivatives(&mut self.second);
        self.u_c = match self.mode {
            Mode::Sampled { .. } => self.held_u,
            Mode::Continuous => {
                let input = self.law_input();
                self.law.output_and_derivative(
                    tl,
                    &self.x[l.controller.clone()],
                    &input,
                    &mut self.law_diag,
                    &mut self.law_dx,
                );
                self.apply_gain()
            }
        };
        self.u_cmd = match self.saturation {
            Some(limit) => clamp_symmetric(self.u_c, limit),
            None => self.u_c,
        };
        self.u_a = self.u_cmd;
        let w = &self.time_terms.get(slot).w;
        crate::engine::short_copy::copy(&mut self.w, w);
        for (lane, &v) in self.w_lanes.iter_mut().zip(w) {
            *lane = Lane::splat(v);
        }
    }
}

impl Pipeline for LaneLoop {
    fn start(&mut self, t: f64, x: &mut [f64]) {
        self.load(x);
        if self.derivative.starts_from_sample() {
            if self.sensors[0].is_instant(0) {
                self.evaluate_at(t);
                self.sample_sensors(0);
                self.sensor_sampled = true;
            }
            self.evaluate_at(t);
            let range = self.layout.derivative.clone();
            self.derivative.start(
                Lane::splat(t),
                &mut self.x[range],
                from_ref(&self.e),
                from_ref(&self.y_m),
                from_ref(&self.u_a),
                from_ref(&self.y_rate),
            );
        }
        if self.mode == Mode::Continuous && self.law.starts_from_sample() {
            self.evaluate_at(t);
            let range = self.layout.controller.clone();
            let input = self.law_input();
            self.law.start(&input, &mut self.x[range]);
        }
        Self::store(&self.x, x);
    }

    /// The sensors', the derivative source's and the controller's instants.
    fn is_instant(&self, k: u64) -> bool {
        self.sensors[0].is_instant(k) || self.derivative.is_instant(k) || self.controller_instant(k)
    }

    fn evaluate(&mut self, t: f64, x: &[f64]) {
        self.load(x);
        self.evaluate_at(t);
    }

    fn sample(&mut self, k: u64, t: f64, x: &[f64]) {
        self.load(x);
        if self.sensors[0].is_instant(k) && !std::mem::take(&mut self.sensor_sampled) {
            self.evaluate_at(t);
            self.sample_sensors(k);
        }
        if self.derivative.is_instant(k) {
            self.evaluate_at(t);
            self.derivative.sample(
                k,
                Lane::splat(t),
                from_ref(&self.e),
                from_ref(&self.y_m),
                from_ref(&self.u_a),
                from_ref(&self.y_rate),
            );
        }
        if self.controller_instant(k) {
            self.evaluate_at(t);
            let input = self.law_input();
            self.law.step(&input, &mut self.law_diag);
            self.held_u = self.apply_gain();
        }
        self.evaluate_at(t);
        self.fresh = true;
    }

    fn errors(&self) -> &[f64] {
        &self.e.0
    }
    fn applied_inputs(&self) -> &[f64] {
        &self.u_a.0
    }
    fn outputs(&self) -> &[f64] {
        &self.y.0
    }
    fn reference(&self, _i: usize) -> f64 {
        self.r[0]
    }

    fn signals_finite(&self) -> bool {
        // `v · 0` is NaN exactly when `v` is not finite (see `ClosedLoop`).
        let zero = Lane::zero();
        let mut acc = zero;
        for v in [
            self.u_a, self.y, self.y_m, self.e, self.d, self.u_c, self.u_cmd,
        ] {
            acc = acc + v * zero;
        }
        for v in self.derivative.diagnostics().iter().chain(&self.law_diag) {
            acc = acc + *v * zero;
        }
        let mut shared = self.r[0] * 0.0;
        for v in &self.w {
            shared += v * 0.0;
        }
        shared == 0.0 && acc.0.iter().all(|v| *v == 0.0)
    }

    /// A group is run for its metrics only: the row holds the time alone.
    fn record_row(&self, t: f64, _x: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.push(t);
    }

    fn project(&mut self, _t: f64, _dt: f64, x: &mut [f64]) -> bool {
        self.load(x);
        let projected = self.plant.project(&mut self.x[self.layout.plant.clone()]);
        if self.mode == Mode::Continuous {
            self.law
                .project(&mut self.x[self.layout.controller.clone()]);
        }
        Self::store(&self.x, x);
        projected
    }
}

impl OdeSystem for LaneLoop {
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.load(x);
        if !std::mem::take(&mut self.fresh) {
            self.evaluate_at(t);
        }
        let tl = Lane::splat(t);
        let l = &self.layout;
        self.plant.rhs(
            tl,
            &self.x[l.plant.clone()],
            from_ref(&self.u_a),
            &self.w_lanes,
            &mut self.dx[l.plant.clone()],
        );
        self.derivative.derivative(
            tl,
            &self.x[l.derivative.clone()],
            from_ref(&self.e),
            from_ref(&self.y_m),
            from_ref(&self.u_a),
            from_ref(&self.y_rate),
            &mut self.dx[l.derivative.clone()],
        );
        self.dx[l.controller.clone()].copy_from_slice(&self.law_dx);
        Self::store(&self.dx, dx);
    }
}
