//! The compiled loop: a single-channel closed loop run as one monomorphic loop.
//!
//! The general pipeline (`ClosedLoop`) pays for its generality at every integrator stage:
//! vectors over channels, a `dyn` call into the law stage, options for the parts a loop may
//! have. Most loops of this field have one output and one input, a stateless reference, no
//! pre-feedback and an actuator without dynamics or rate limit. For those, the law stage picks
//! its own concrete type once per run ([`LawStage::run_single`](crate::engine::law_stage::LawStage)), and
//! the loop below is generic over it: the law's block inlines into the loop, the signals are
//! scalars, and the run loop (`run_loop`) is the same code as the general pipeline's.
//!
//! Bytes: every stage calls the same block methods as `ClosedLoop` with the same operands in
//! the same order (one-element slices where the general code passes one channel's vector), so
//! every output is bit-identical; `tests/compiled.rs` checks it on every shipped scenario the
//! compiled loop covers (78 of them).

use core::slice::{from_mut, from_ref};

use slidemode_plants::Plant;

use crate::engine::actuator::Actuator;
use crate::engine::closed_loop::{ClosedLoop, Layout, ReferenceChannel};
use crate::engine::controller::{Controller, InputGain, Mode};
use crate::engine::derivative::DerivativeSource;
use crate::engine::divergence::DivergenceError;
use crate::engine::integrator::OdeSystem;
use crate::engine::law_stage::LawStage;
use crate::engine::pipeline::Pipeline;
use crate::engine::recorder::RowSink;
use crate::engine::sensor::Sensor;
use crate::engine::signal::{Derivatives, Signal};
use crate::engine::simulation::{run_loop, Metrics, RunPlan};
use crate::engine::time_cache::{SignalTerms, TimeCache};

/// Runs `lp`, which `compilable` accepted, as the compiled loop of its law stage.
pub(crate) fn run(
    mut lp: ClosedLoop,
    plan: &mut RunPlan,
    sink: &mut dyn RowSink,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Metrics, DivergenceError> {
    match lp.controller.laws.take() {
        Some(law) => law.run_single(CompiledRun {
            lp,
            plan,
            sink,
            progress,
        }),
        // `compilable` requires a law stage; without one the general pipeline runs.
        None => run_loop(&mut lp, plan, sink, progress),
    }
}

/// A run handed to a law stage to be run as the compiled loop with the stage's own concrete
/// type ([`LawStage::run_single`]); opaque outside the simulator.
pub struct CompiledRun<'a> {
    pub(crate) lp: ClosedLoop,
    pub(crate) plan: &'a mut RunPlan,
    pub(crate) sink: &'a mut dyn RowSink,
    pub(crate) progress: &'a mut dyn FnMut(u64, u64),
}

/// Whether the compiled loop covers `lp`: one output and one input, a stateless reference, a
/// law stage of channel laws (no whole-plant law, no C9, no disturbance compensation), no
/// pre-feedback, an actuator without dynamics or rate limit.
pub(crate) fn compilable(lp: &ClosedLoop) -> bool {
    let c = &lp.controller;
    lp.plant.outputs().len() == 1
        && lp.plant.inputs().len() == 1
        && matches!(lp.references.as_slice(), [ReferenceChannel::Signal(_)])
        && lp.pre_feedback.is_none()
        && c.laws.is_some()
        && c.state_law.is_none()
        && c.whole.is_none()
        && c.compensation.is_none()
        && lp.actuator.dynamics.is_none()
        && lp.actuator.rate_limit.is_none()
}

/// Builds the compiled loop around the law stage `law` (taken out of `lp.controller`) and runs
/// it. Called by [`LawStage::run_single`] with the stage's own concrete type.
pub(crate) fn run_with<L: LawStage>(
    law: L,
    run: CompiledRun<'_>,
) -> Result<Metrics, DivergenceError> {
    let mut single = SingleLoop::new(law, run.lp);
    run_loop(&mut single, run.plan, run.sink, run.progress)
}

/// One channel's loop, generic over the law stage.
struct SingleLoop<L> {
    law: L,
    plant: Box<dyn Plant<f64> + Send + Sync>,
    reference: Signal,
    disturbances: Vec<Signal>,
    sensor: Sensor,
    derivative: DerivativeSource,
    /// The general controller's state (mode, gain, held values, `ë`); its law stage is `law`.
    controller: Controller,
    actuator: Actuator,
    layout: Layout,
    reference_order: usize,
    time_terms: TimeCache<SignalTerms>,
    fresh: bool,
    sensor_sampled: bool,
    reads_output_rate: bool,
    /// The law's state derivative (continuous mode), computed with its output.
    law_dx: Vec<f64>,
    /// The plant's input matrix (1 × 1).
    matrix: [f64; 1],
    r: Derivatives,
    y: f64,
    y_rate: f64,
    y_m: f64,
    e: f64,
    d: f64,
    u_c: f64,
    u_cmd: f64,
    u_a: f64,
    w: Vec<f64>,
}

impl<L: LawStage> SingleLoop<L> {
    fn new(law: L, lp: ClosedLoop) -> Self {
        let ClosedLoop {
            plant,
            references,
            disturbances,
            sensor,
            derivative,
            controller,
            actuator,
            layout,
            sig,
            reference_order,
            ..
        } = lp;
        let reference = match references.into_iter().next() {
            Some(ReferenceChannel::Signal(s)) => s,
            // `compilable` checked the shape.
            _ => Signal::Constant { value: 0.0 },
        };
        let empty = SignalTerms::new(disturbances.len());
        // The controller's own `state_dim` reads its law stage, which is `law` now.
        let law_dx = match controller.mode {
            Mode::Continuous => vec![0.0; law.state_dim()],
            Mode::Sampled { .. } => Vec::new(),
        };
        SingleLoop {
            law,
            reads_output_rate: derivative.reads_output_rate(),
            reference_order,
            time_terms: TimeCache::new(empty),
            fresh: false,
            sensor_sampled: false,
            law_dx,
            matrix: [0.0],
            r: sig.r[0],
            y: sig.y[0],
            y_rate: sig.y_rate[0],
            y_m: sig.y_m[0],
            e: sig.e[0],
            d: sig.d[0],
            u_c: sig.u_c[0],
            u_cmd: sig.u_cmd[0],
            u_a: sig.u_a[0],
            w: sig.w,
            plant,
            reference,
            disturbances,
            sensor,
            derivative,
            controller,
            actuator,
            layout,
        }
    }

    /// The cache slot of the time-only terms at `t` (`ClosedLoop::time_terms`).
    fn time_terms(&mut self, t: f64) -> usize {
        let (reference, disturbances) = (&self.reference, &self.disturbances);
        let order = self.reference_order;
        self.time_terms
            .slot(t, |slot| slot.fill(reference, disturbances, order, t))
    }

    fn is_continuous(&self) -> bool {
        self.controller.mode == Mode::Continuous
    }

    /// `Controller::apply_gain` for one channel: `ν` from the held diagnostics, times the gain.
    fn apply_gain(&mut self) -> f64 {
        let nu = [self.controller.held_diag[0]];
        match &self.controller.gain {
            InputGain::Identity => nu[0],
            InputGain::Diagonal(g) => g[0] * nu[0],
            InputGain::Plant => {
                self.plant
                    .input_matrix(from_ref(&self.y_m), &mut self.matrix);
                let n = nu.len();
                (0..n).map(|j| self.matrix[j] * nu[j]).sum()
            }
        }
    }

    /// `ClosedLoop::evaluate` for one channel.
    fn evaluate_at(&mut self, t: f64, x: &[f64]) {
        let slot = self.time_terms(t);
        let l = &self.layout;
        let xp = &x[l.plant.clone()];
        self.r = self.time_terms.get(slot).r;
        self.plant
            .output(t, xp, from_ref(&self.u_a), from_mut(&mut self.y));
        if self.reads_output_rate {
            self.plant
                .output_rate(t, xp, from_ref(&self.u_a), from_mut(&mut self.y_rate));
        }
        self.sensor
            .measure(from_ref(&self.y), from_mut(&mut self.y_m));
        self.e = self.y_m - self.r[0];
        self.derivative.rate(
            t,
            &x[l.derivative.clone()],
            from_ref(&self.e),
            from_ref(&self.y_m),
            from_ref(&self.u_a),
            from_ref(&self.y_rate),
            from_ref(&self.r),
            from_mut(&mut self.d),
        );
        self.derivative
            .second_derivatives(&mut self.controller.second);
        self.u_c = match self.controller.mode {
            Mode::Sampled { .. } => self.controller.held_u[0],
            Mode::Continuous => {
                self.law.output_and_derivative(
                    t,
                    &x[l.controller.clone()],
                    from_ref(&self.e),
                    from_ref(&self.d),
                    &self.controller.second,
                    from_ref(&self.r),
                    &mut self.controller.held_diag,
                    &mut self.law_dx,
                );
                self.apply_gain()
            }
        };
        self.actuator
            .command(from_ref(&self.u_c), from_mut(&mut self.u_cmd));
        self.actuator.output(
            &x[self.layout.actuator.clone()],
            from_ref(&self.u_cmd),
            from_mut(&mut self.u_a),
        );
        crate::engine::short_copy::copy(&mut self.w, &self.time_terms.get(slot).w);
    }
}

impl<L: LawStage> Pipeline for SingleLoop<L> {
    fn start(&mut self, t: f64, x: &mut [f64]) {
        if self.derivative.starts_from_sample() {
            if self.sensor.is_instant(0) {
                self.evaluate_at(t, x);
                self.sensor.sample(0, from_ref(&self.y));
                self.sensor_sampled = true;
            }
            self.evaluate_at(t, x);
            let range = self.layout.derivative.clone();
            self.derivative.start(
                t,
                &mut x[range],
                from_ref(&self.e),
                from_ref(&self.y_m),
                from_ref(&self.u_a),
                from_ref(&self.y_rate),
            );
        }
        if self.is_continuous() && self.law.starts_from_sample() {
            // `evaluate_at` also reads the derivative source's `ë` into the controller.
            self.evaluate_at(t, x);
            let range = self.layout.controller.clone();
            self.law.start(
                from_ref(&self.e),
                from_ref(&self.d),
                &self.controller.second,
                from_ref(&self.r),
                &mut x[range],
            );
        }
    }

    fn is_instant(&self, k: u64) -> bool {
        self.sensor.is_instant(k) || self.derivative.is_instant(k) || self.controller.is_instant(k)
    }

    fn evaluate(&mut self, t: f64, x: &[f64]) {
        self.evaluate_at(t, x);
    }

    fn sample(&mut self, k: u64, t: f64, x: &[f64]) {
        if self.sensor.is_instant(k) && !std::mem::take(&mut self.sensor_sampled) {
            self.evaluate_at(t, x);
            self.sensor.sample(k, from_ref(&self.y));
        }
        if self.derivative.is_instant(k) {
            self.evaluate_at(t, x);
            self.derivative.sample(
                k,
                t,
                from_ref(&self.e),
                from_ref(&self.y_m),
                from_ref(&self.u_a),
                from_ref(&self.y_rate),
            );
        }
        if self.controller.is_instant(k) {
            self.evaluate_at(t, x);
            self.law.step(
                from_ref(&self.e),
                from_ref(&self.d),
                &self.controller.second,
                from_ref(&self.r),
                &mut self.controller.held_diag,
            );
            self.controller.held_u[0] = self.apply_gain();
        }
        self.evaluate_at(t, x);
        self.fresh = true;
    }

    fn errors(&self) -> &[f64] {
        from_ref(&self.e)
    }
    fn applied_inputs(&self) -> &[f64] {
        from_ref(&self.u_a)
    }
    fn outputs(&self) -> &[f64] {
        from_ref(&self.y)
    }
    fn reference(&self, _i: usize) -> f64 {
        self.r[0]
    }

    fn signals_finite(&self) -> bool {
        // `v · 0` is NaN exactly when `v` is not finite (see `ClosedLoop`).
        let mut acc = 0.0;
        for v in [
            self.u_a, self.y, self.y_m, self.e, self.d, self.u_c, self.u_cmd, self.r[0],
        ] {
            acc += v * 0.0;
        }
        for piece in [
            self.derivative.diagnostics(),
            &self.controller.held_diag,
            &self.w,
        ] {
            for v in piece {
                acc += v * 0.0;
            }
        }
        acc == 0.0
    }

    fn record_row(&self, t: f64, x: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.push(t);
        out.extend_from_slice(&x[self.layout.plant.clone()]);
        out.extend_from_slice(&[
            self.u_a, self.y, self.r[0], self.y_m, self.e, self.d, self.u_c,
        ]);
        out.extend_from_slice(self.derivative.diagnostics());
        out.extend_from_slice(&self.controller.held_diag);
        out.extend_from_slice(&self.w);
    }

    fn plant_origin(&self) -> Option<(&'static str, usize)> {
        self.plant.non_finite_origin()
    }
    fn plant_failure(&self) -> Option<String> {
        let mut why = String::new();
        self.plant.failure(&mut why).then_some(why)
    }
    fn project(&mut self, t: f64, dt: f64, x: &mut [f64]) -> bool {
        let projected = self
            .plant
            .step_completed(t, dt, &mut x[self.layout.plant.clone()]);
        if self.is_continuous() {
            self.law.project(&mut x[self.layout.controller.clone()]);
        }
        projected
    }
}

impl<L: LawStage> OdeSystem for SingleLoop<L> {
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        if !std::mem::take(&mut self.fresh) {
            self.evaluate_at(t, x);
        }
        let l = &self.layout;
        self.plant.rhs(
            t,
            &x[l.plant.clone()],
            from_ref(&self.u_a),
            &self.w,
            &mut dx[l.plant.clone()],
        );
        self.derivative.derivative(
            t,
            &x[l.derivative.clone()],
            from_ref(&self.e),
            from_ref(&self.y_m),
            from_ref(&self.u_a),
            from_ref(&self.y_rate),
            &mut dx[l.derivative.clone()],
        );
        if self.controller.mode == Mode::Continuous {
            crate::engine::short_copy::copy(&mut dx[l.controller.clone()], &self.law_dx);
        }
    }
}
