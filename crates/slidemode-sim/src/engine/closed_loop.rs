//! The closed loop: plant, reference, sensor, derivative source, controller and actuator wired
//! in a fixed pipeline, integrated as one ODE.
//!
//! ```text
//! r(t) ─┐
//! x ─ plant.output ─ y ─ sensor ─ y_m ─(−r)─ e ─ derivative ─ ė
//!                                            └──────────── controller(e, ė) ─ ν ─ input gain ─ u_c
//! u_c ─ actuator ─ u_a ─ plant.rhs(t, x, u_a, w(t))
//! ```
//!
//! Continuous states are stacked as `[plant | reference filters | derivative | controller |
//! actuator]` and
//! integrated together, every stage evaluated at every integrator stage. Discrete parts (noise,
//! sampled sensor, backward difference, sampled controller, rate limiter) update at the start of
//! the steps that are their sample instants, in pipeline order, and hold their values over the
//! step: the integrator never steps over a sample instant because every sample time is an
//! integer multiple of `dt`.

use std::ops::Range;

use slidemode_plants::Plant;

use crate::engine::actuator::Actuator;
use crate::engine::controller::Controller;
use crate::engine::derivative::DerivativeSource;
use crate::engine::integrator::OdeSystem;
use crate::engine::pre_feedback::PreFeedbackStage;
use crate::engine::sensor::Sensor;
use crate::engine::signal::{Derivatives, Signal, MAX_DERIVATIVE};
use crate::engine::time_cache::TimeCache;

/// One reference channel.
#[derive(Debug, Clone)]
pub(crate) enum ReferenceChannel {
    /// A stateless time function.
    Signal(Signal),
    /// The aguilar2012 third-order filter; its three states sit at `offset` in the reference block.
    Filter {
        pole: f64,
        input: Signal,
        offset: usize,
    },
}

/// Every signal of the loop at one instant.
#[derive(Debug, Clone)]
pub(crate) struct Signals {
    pub r: Vec<Derivatives>,
    pub y: Vec<f64>,
    pub y_rate: Vec<f64>,
    pub y_m: Vec<f64>,
    pub e: Vec<f64>,
    pub d: Vec<f64>,
    pub u_c: Vec<f64>,
    pub u_cmd: Vec<f64>,
    pub u_a: Vec<f64>,
    pub w: Vec<f64>,
    /// The plant's measured states besides the outputs (pressures), read at controller samples.
    pub measured_states: Vec<f64>,
    /// The pre-feedback's `(s, ṡ)` for a continuous law (sampled laws compute it at their
    /// instants only).
    pub sliding: Option<(f64, f64)>,
}

impl Signals {
    fn new(outputs: usize, inputs: usize, disturbances: usize) -> Self {
        Signals {
            r: vec![[0.0; MAX_DERIVATIVE + 1]; outputs],
            y: vec![0.0; outputs],
            y_rate: vec![0.0; outputs],
            y_m: vec![0.0; outputs],
            e: vec![0.0; outputs],
            d: vec![0.0; outputs],
            u_c: vec![0.0; inputs],
            u_cmd: vec![0.0; inputs],
            u_a: vec![0.0; inputs],
            w: vec![0.0; disturbances],
            measured_states: Vec::new(),
            sliding: None,
        }
    }
}

/// Where each block's continuous states sit in the stacked state vector.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Layout {
    pub plant: Range<usize>,
    pub reference: Range<usize>,
    pub derivative: Range<usize>,
    pub controller: Range<usize>,
    pub actuator: Range<usize>,
}

impl Layout {
    /// Consecutive ranges of the given sizes.
    pub fn new(sizes: [usize; 5]) -> Self {
        let [plant, reference, derivative, controller, actuator] = sizes;
        let p = 0..plant;
        let r = p.end..p.end + reference;
        let d = r.end..r.end + derivative;
        let c = d.end..d.end + controller;
        let a = c.end..c.end + actuator;
        Layout {
            plant: p,
            reference: r,
            derivative: d,
            controller: c,
            actuator: a,
        }
    }
    pub fn total(&self) -> usize {
        self.actuator.end
    }
}

/// The time-only terms of the loop at one instant (cached, see [`TimeCache`]): each reference
/// channel's stateless part (the signal, or a filter's input ρ) and each disturbance.
#[derive(Debug, Clone)]
struct TimeTerms {
    r: Vec<Derivatives>,
    w: Vec<f64>,
}

/// The wired loop.
pub(crate) struct ClosedLoop {
    pub plant: Box<dyn Plant<f64> + Send + Sync>,
    pub references: Vec<ReferenceChannel>,
    pub disturbances: Vec<Signal>,
    pub sensor: Sensor,
    pub derivative: DerivativeSource,
    pub controller: Controller,
    pub actuator: Actuator,
    /// The pneumatic pre-feedback, when the scenario names one.
    pub pre_feedback: Option<Box<dyn PreFeedbackStage>>,
    pub layout: Layout,
    pub sig: Signals,
    /// Highest reference derivative any stage reads (see [`ClosedLoop::set_reference_order`]).
    pub reference_order: usize,
    time_terms: TimeCache<TimeTerms>,
    /// `sig` holds the evaluation at the last sampled `(t, x)`: the first integrator stage, which
    /// evaluates at that same point, reuses it.
    fresh: bool,
    /// `start` took the sensor's sample of step 0 (see [`ClosedLoop::start`]).
    sensor_sampled: bool,
}

impl ClosedLoop {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        plant: Box<dyn Plant<f64> + Send + Sync>,
        references: Vec<ReferenceChannel>,
        disturbances: Vec<Signal>,
        sensor: Sensor,
        derivative: DerivativeSource,
        controller: Controller,
        actuator: Actuator,
        reference_states: usize,
    ) -> Self {
        let (nx, nu, ny, nw) = (
            plant.states().len(),
            plant.inputs().len(),
            plant.outputs().len(),
            plant.disturbances().len(),
        );
        let plant_measured = plant.measured_states().len();
        let layout = Layout::new([
            nx,
            reference_states,
            derivative.state_dim(),
            controller.state_dim(),
            actuator.state_dim(nu),
        ]);
        let empty = TimeTerms {
            r: vec![[0.0; MAX_DERIVATIVE + 1]; references.len()],
            w: vec![0.0; disturbances.len()],
        };
        ClosedLoop {
            reference_order: MAX_DERIVATIVE,
            time_terms: TimeCache::new(empty),
            fresh: false,
            sensor_sampled: false,
            plant,
            references,
            disturbances,
            sensor,
            derivative,
            controller,
            actuator,
            pre_feedback: None,
            layout,
            sig: Signals {
                measured_states: vec![0.0; plant_measured],
                ..Signals::new(ny, nu, nw)
            },
        }
    }

    /// Initial stacked state from the plant's initial state.
    pub fn initial_state(&self, plant_x0: &[f64], reference_x0: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.layout.total()];
        x[self.layout.plant.clone()].copy_from_slice(plant_x0);
        x[self.layout.reference.clone()].copy_from_slice(reference_x0);
        self.derivative
            .initial_state(&mut x[self.layout.derivative.clone()]);
        self.controller
            .initial_state(&mut x[self.layout.controller.clone()]);
        x
    }

    /// Reference derivatives above `order` are not evaluated (they read as 0): the build sets
    /// the highest order any stage of this loop reads.
    pub fn set_reference_order(&mut self, order: usize) {
        self.reference_order = order.min(MAX_DERIVATIVE);
    }

    /// The cache slot holding the time-only terms at `t`, computing them if `t` is new.
    fn time_terms(&mut self, t: f64) -> usize {
        let (references, disturbances) = (&self.references, &self.disturbances);
        let order = self.reference_order;
        self.time_terms.slot(t, |slot| {
            for (r, ch) in slot.r.iter_mut().zip(references) {
                *r = match ch {
                    ReferenceChannel::Signal(s) => s.eval_to(t, order),
                    ReferenceChannel::Filter { input, .. } => {
                        let mut rho = [0.0; MAX_DERIVATIVE + 1];
                        rho[0] = input.value(t);
                        rho
                    }
                };
            }
            for (w, s) in slot.w.iter_mut().zip(disturbances) {
                *w = s.value(t);
            }
        })
    }

    /// Fills `self.sig` at `(t, x)` with the held discrete values.
    pub fn evaluate(&mut self, t: f64, x: &[f64]) {
        let slot = self.time_terms(t);
        let terms = self.time_terms.get(slot);
        let l = &self.layout;
        let xp = &x[l.plant.clone()];
        let xr = &x[l.reference.clone()];
        let sig = &mut self.sig;
        for ((r, ch), timed) in sig.r.iter_mut().zip(&self.references).zip(&terms.r) {
            *r = match ch {
                ReferenceChannel::Signal(_) => *timed,
                ReferenceChannel::Filter {
                    pole: a, offset, ..
                } => {
                    let z = &xr[*offset..offset + 3];
                    let rho = timed[0];
                    let jerk = a * a * a * (rho - z[0]) - 3.0 * a * a * z[1] - 3.0 * a * z[2];
                    // The filter's states stop at the third derivative; higher ones are not defined.
                    [z[0], z[1], z[2], jerk, 0.0, 0.0]
                }
            };
        }
        self.plant.output(t, xp, &sig.u_a, &mut sig.y);
        // Only the ideal velocity sensor and the disturbance observer read the output rate.
        if self.derivative.reads_output_rate() {
            self.plant.output_rate(t, xp, &sig.u_a, &mut sig.y_rate);
        }
        self.sensor.measure(&sig.y, &mut sig.y_m);
        for i in 0..sig.e.len() {
            sig.e[i] = sig.y_m[i] - sig.r[i][0];
        }
        self.derivative.rate(
            t,
            &x[l.derivative.clone()],
            &sig.e,
            &sig.y_m,
            &sig.u_a,
            &sig.y_rate,
            &sig.r,
            &mut sig.d,
        );
        let xp = &x[l.plant.clone()];
        // A continuous law reads the error and its rate, or the pre-feedback's sliding variable;
        // a sampled law holds its output and reads the sliding variable at its instants.
        let continuous = self.controller.mode == crate::engine::controller::Mode::Continuous;
        sig.sliding = match &self.pre_feedback {
            Some(pf) if continuous => Some(pf.sliding(xp, &sig.r[0])),
            _ => None,
        };
        if let Some(d_hat) = &mut self.controller.compensation {
            self.derivative.disturbance_estimates(d_hat);
        }
        self.derivative
            .second_derivatives(&mut self.controller.second);
        let (law_e, law_d): (&[f64], &[f64]) = match &sig.sliding {
            Some((s0, s1)) => (core::slice::from_ref(s0), core::slice::from_ref(s1)),
            None => (&sig.e, &sig.d),
        };
        self.controller.output(
            t,
            &x[l.controller.clone()],
            law_e,
            law_d,
            &sig.r,
            self.plant.as_ref(),
            &sig.y_m,
            &mut sig.u_c,
        );
        // Continuous laws: the pre-feedback acts on the current state; sampled laws hold the
        // input computed at their instant (see `sample`).
        if let (Some(pf), Some(sliding)) = (&mut self.pre_feedback, sig.sliding) {
            sig.u_c[0] = pf.apply(xp, &sig.r[0], sliding, sig.u_c[0]);
        }
        self.actuator.command(&sig.u_c, &mut sig.u_cmd);
        self.actuator
            .output(&x[l.actuator.clone()], &sig.u_cmd, &mut sig.u_a);
        crate::engine::short_copy::copy(&mut sig.w, &terms.w);
    }

    /// At `t = 0`, before the first [`Self::sample`]: blocks whose continuous state starts from
    /// the first sample (a surface that starts on `σ = 0`, the disturbance observer's `d̂(0)`)
    /// take it now, derivative sources first.
    pub fn start(&mut self, t: f64, x: &mut [f64]) {
        if self.derivative.starts_from_sample() {
            // The first sample is the measurement at step 0: the sensor takes it now (its noise
            // and hold included) and `sample(0)` does not take it again.
            if self.sensor.is_instant(0) {
                self.evaluate(t, x);
                self.sensor.sample(0, &self.sig.y);
                self.sensor_sampled = true;
            }
            self.evaluate(t, x);
            let sig = &self.sig;
            let range = self.layout.derivative.clone();
            self.derivative
                .start(t, &mut x[range], &sig.e, &sig.y_m, &sig.u_a, &sig.y_rate);
        }
        if self.controller.starts_from_sample() {
            // `evaluate` also reads the derivative source's `ë` into the controller.
            self.evaluate(t, x);
            let sig = &self.sig;
            let range = self.layout.controller.clone();
            self.controller.start(&sig.e, &sig.d, &sig.r, &mut x[range]);
        }
    }

    /// Whether a sensor, derivative source or controller samples at step `k` (where the
    /// signals downstream may jump).
    pub fn is_instant(&self, k: u64) -> bool {
        self.sensor.is_instant(k) || self.derivative.is_instant(k) || self.controller.is_instant(k)
    }

    /// Updates every discrete part whose instant is step `k`, in pipeline order.
    pub fn sample(&mut self, k: u64, t: f64, x: &[f64]) {
        if self.sensor.is_instant(k) && !std::mem::take(&mut self.sensor_sampled) {
            self.evaluate(t, x);
            self.sensor.sample(k, &self.sig.y);
        }
        if self.derivative.is_instant(k) {
            self.evaluate(t, x);
            let sig = &self.sig;
            self.derivative
                .sample(k, t, &sig.e, &sig.y_m, &sig.u_a, &sig.y_rate);
        }
        if self.controller.is_instant(k) {
            self.evaluate(t, x);
            let sig = &self.sig;
            match &mut self.pre_feedback {
                Some(pf) => {
                    let xp = &x[self.layout.plant.clone()];
                    pf.observe(xp);
                    let sliding = pf.sliding(xp, &sig.r[0]);
                    self.controller.sample(
                        k,
                        t,
                        &[sliding.0],
                        &[sliding.1],
                        &sig.r,
                        self.plant.as_ref(),
                        &sig.y_m,
                        &[],
                    );
                    let nu = self.controller.held_diag[0];
                    self.controller.held_u[0] = pf.apply(xp, &sig.r[0], sliding, nu);
                }
                None => {
                    if let Some(d_hat) = &mut self.controller.compensation {
                        self.derivative.disturbance_estimates(d_hat);
                    }
                    self.plant.measure_states(
                        &x[self.layout.plant.clone()],
                        &mut self.sig.measured_states,
                    );
                    let sig = &self.sig;
                    self.controller.sample(
                        k,
                        t,
                        &sig.e,
                        &sig.d,
                        &sig.r,
                        self.plant.as_ref(),
                        &sig.y_m,
                        &sig.measured_states,
                    );
                }
            }
        }
        if self.actuator.rate_limit.is_some() {
            self.evaluate(t, x);
            self.actuator.sample(&self.sig.u_c);
        }
        self.evaluate(t, x);
        self.fresh = true;
    }
}

impl OdeSystem for ClosedLoop {
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        // The first stage of a step evaluates where `sample` just did (evaluation depends only
        // on (t, x) and the held values, which nothing changed since).
        if !std::mem::take(&mut self.fresh) {
            self.evaluate(t, x);
        }
        let l = &self.layout;
        let sig = &self.sig;
        self.plant.rhs(
            t,
            &x[l.plant.clone()],
            &sig.u_a,
            &sig.w,
            &mut dx[l.plant.clone()],
        );
        let xr = &x[l.reference.clone()];
        let dxr = &mut dx[l.reference.clone()];
        for (ch, r) in self.references.iter().zip(&sig.r) {
            if let ReferenceChannel::Filter { offset, .. } = ch {
                dxr[*offset] = xr[offset + 1];
                dxr[offset + 1] = xr[offset + 2];
                dxr[offset + 2] = r[3];
            }
        }
        self.derivative.derivative(
            t,
            &x[l.derivative.clone()],
            &sig.e,
            &sig.y_m,
            &sig.u_a,
            &sig.y_rate,
            &mut dx[l.derivative.clone()],
        );
        // `evaluate` computed the laws' derivatives with their outputs (sampled laws have no
        // continuous state to integrate).
        self.controller.derivative(&mut dx[l.controller.clone()]);
        self.actuator.derivative(
            &x[l.actuator.clone()],
            &sig.u_cmd,
            &mut dx[l.actuator.clone()],
        );
    }
}

impl crate::engine::pipeline::Pipeline for ClosedLoop {
    fn start(&mut self, t: f64, x: &mut [f64]) {
        ClosedLoop::start(self, t, x);
    }
    fn is_instant(&self, k: u64) -> bool {
        ClosedLoop::is_instant(self, k)
    }
    fn evaluate(&mut self, t: f64, x: &[f64]) {
        ClosedLoop::evaluate(self, t, x);
    }
    fn sample(&mut self, k: u64, t: f64, x: &[f64]) {
        ClosedLoop::sample(self, k, t, x);
    }
    fn errors(&self) -> &[f64] {
        &self.sig.e
    }
    fn applied_inputs(&self) -> &[f64] {
        &self.sig.u_a
    }
    fn outputs(&self) -> &[f64] {
        &self.sig.y
    }
    fn reference(&self, i: usize) -> f64 {
        self.sig.r[i][0]
    }
    fn record_row(&self, t: f64, x: &[f64], out: &mut Vec<f64>) {
        out.clear();
        let sig = &self.sig;
        out.push(t);
        out.extend_from_slice(&x[self.layout.plant.clone()]);
        out.extend_from_slice(&sig.u_a);
        out.extend_from_slice(&sig.y);
        out.extend(sig.r.iter().map(|r| r[0]));
        out.extend_from_slice(&sig.y_m);
        out.extend_from_slice(&sig.e);
        out.extend_from_slice(&sig.d);
        out.extend_from_slice(&sig.u_c);
        out.extend_from_slice(self.derivative.diagnostics());
        out.extend_from_slice(&self.controller.held_diag);
        if let Some(pf) = &self.pre_feedback {
            out.extend_from_slice(pf.record());
        }
        out.extend_from_slice(&sig.w);
    }

    /// Whether every recorded signal besides the state (references, outputs, measurements,
    /// errors, rates, commands, applied inputs, the blocks' internals, disturbances) is finite:
    /// `v · 0` is NaN exactly when `v` is NaN or infinite (else ±0), so one sum tells.
    fn signals_finite(&self) -> bool {
        let sig = &self.sig;
        let pieces: [&[f64]; 10] = [
            &sig.u_a,
            &sig.y,
            &sig.y_m,
            &sig.e,
            &sig.d,
            &sig.u_c,
            &sig.u_cmd,
            self.derivative.diagnostics(),
            &self.controller.held_diag,
            &sig.w,
        ];
        let mut acc = 0.0;
        for piece in pieces {
            for v in piece {
                acc += v * 0.0;
            }
        }
        for r in &sig.r {
            acc += r[0] * 0.0;
        }
        if let Some(pf) = &self.pre_feedback {
            for v in pf.record() {
                acc += v * 0.0;
            }
        }
        acc == 0.0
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
        self.controller
            .project(&mut x[self.layout.controller.clone()]);
        projected
    }
}
