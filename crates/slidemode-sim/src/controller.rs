//! The controller stage: one law per output channel, continuous or sampled-data, and the input
//! gain that turns the channel laws `ν` into the plant input `u_c`.
//!
//! Continuous mode integrates the laws' states with the plant and evaluates them at every
//! integrator stage (the papers' convention). Sampled mode steps each law's discrete form at its
//! sample instants and holds `ν` and `u_c` in between (zero-order hold).

use slidemode_core::controllers::{
    AdaptiveSuperTwisting, AdaptiveSuperTwistingOutput, AdaptiveTwisting, AdaptiveTwistingOutput,
    PdUncertaintyEstimator, PdUncertaintyEstimatorOutput, Pid, PidOutput, ReferenceTrackingInput,
    SlidingModeController, SlidingModeOutput, SlidingPd, SlidingPdOutput, SuperTwistingController,
    SuperTwistingControllerOutput, TrackingInput, Twisting, TwistingOutput,
};
use slidemode_core::diagnostics::{Diagnostics, Field};
use slidemode_core::{ContinuousBlock, DiscreteBlock};
use slidemode_plants::Plant;

use crate::hydraulic_backstepping::HydraulicBackstepping;
use crate::signal::Derivatives;

/// Everything a channel's law may read: the error, its rate and the reference's derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LawInput {
    pub tracking: TrackingInput<f64>,
    pub reference: ReferenceTrackingInput<f64>,
}

impl LawInput {
    pub fn new(e: f64, d: f64, r: &Derivatives) -> Self {
        LawInput {
            tracking: TrackingInput {
                error: e,
                error_rate: d,
            },
            reference: ReferenceTrackingInput {
                error: e,
                error_rate: d,
                reference_rate: r[1],
                reference_acceleration: r[2],
            },
        }
    }
}

/// One channel's law. By convention field 0 of every law's diagnostics is `u`.
#[derive(Debug, Clone)]
pub(crate) enum Law {
    Pid(Pid<f64>),
    SlidingMode(SlidingModeController<f64>),
    Twisting(Twisting<f64>),
    SuperTwisting(SuperTwistingController<f64>),
    AdaptiveSuperTwisting(AdaptiveSuperTwisting<f64>),
    /// Discrete by design: the build refuses it in continuous mode.
    AdaptiveTwisting(AdaptiveTwisting<f64>),
    SlidingPd(SlidingPd<f64>),
    PdEstimator(PdUncertaintyEstimator<f64>),
}

/// Runs `$body` with `$b` bound to the block and `$i` to the input type it reads, for every law
/// with a continuous form.
macro_rules! continuous {
    ($law:expr, $input:expr, $b:ident, $i:ident => $body:expr, $discrete_only:expr) => {
        match $law {
            Law::Pid($b) => {
                let $i = &$input.tracking;
                $body
            }
            Law::SlidingMode($b) => {
                let $i = &$input.tracking;
                $body
            }
            Law::Twisting($b) => {
                let $i = &$input.tracking;
                $body
            }
            Law::SuperTwisting($b) => {
                let $i = &$input.tracking;
                $body
            }
            Law::AdaptiveSuperTwisting($b) => {
                let $i = &$input.tracking;
                $body
            }
            Law::SlidingPd($b) => {
                let $i = &$input.tracking;
                $body
            }
            Law::PdEstimator($b) => {
                let $i = &$input.reference;
                $body
            }
            Law::AdaptiveTwisting(_) => $discrete_only,
        }
    };
}

impl Law {
    pub fn fields(&self) -> &'static [Field] {
        match self {
            Law::Pid(_) => PidOutput::<f64>::FIELDS,
            Law::SlidingMode(_) => SlidingModeOutput::<f64>::FIELDS,
            Law::Twisting(_) => TwistingOutput::<f64>::FIELDS,
            Law::SuperTwisting(_) => SuperTwistingControllerOutput::<f64>::FIELDS,
            Law::AdaptiveSuperTwisting(_) => AdaptiveSuperTwistingOutput::<f64>::FIELDS,
            Law::AdaptiveTwisting(_) => AdaptiveTwistingOutput::<f64>::FIELDS,
            Law::SlidingPd(_) => SlidingPdOutput::<f64>::FIELDS,
            Law::PdEstimator(_) => PdUncertaintyEstimatorOutput::<f64>::FIELDS,
        }
    }
    /// Whether the law has a continuous form.
    pub fn has_continuous_form(&self) -> bool {
        !matches!(self, Law::AdaptiveTwisting(_))
    }
    fn state_dim(&self) -> usize {
        let none = LawInput::new(0.0, 0.0, &[0.0; 6]);
        continuous!(self, none, b, _i => ContinuousBlock::state_dim(b), 0)
    }
    fn initial_state(&self, x: &mut [f64]) {
        let none = LawInput::new(0.0, 0.0, &[0.0; 6]);
        continuous!(self, none, b, _i => ContinuousBlock::initial_state(b, x), ())
    }
    /// The output into `diag` and the state derivative into `dx`, in one evaluation.
    fn output_and_derivative(
        &self,
        t: f64,
        x: &[f64],
        input: &LawInput,
        diag: &mut [f64],
        dx: &mut [f64],
    ) {
        continuous!(self, input, b, i => ContinuousBlock::output_and_derivative(b, t, x, i, dx).write(diag), ())
    }
    fn project(&self, x: &mut [f64]) {
        let none = LawInput::new(0.0, 0.0, &[0.0; 6]);
        continuous!(self, none, b, _i => ContinuousBlock::project(b, x), ())
    }
    fn step(&mut self, input: &LawInput, diag: &mut [f64]) {
        let (tracking, reference) = (input.tracking, input.reference);
        match self {
            Law::Pid(b) => b.step(tracking).write(diag),
            Law::SlidingMode(b) => b.step(tracking).write(diag),
            Law::Twisting(b) => b.step(tracking).write(diag),
            Law::SuperTwisting(b) => b.step(tracking).write(diag),
            Law::AdaptiveSuperTwisting(b) => b.step(tracking).write(diag),
            Law::AdaptiveTwisting(b) => b.step(tracking).write(diag),
            Law::SlidingPd(b) => b.step(tracking).write(diag),
            Law::PdEstimator(b) => b.step(reference).write(diag),
        }
    }
}

/// How `ν` becomes `u_c`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum InputGain {
    Identity,
    Diagonal(Vec<f64>),
    /// The plant's nominal input matrix at the measured output.
    Plant,
}

/// Continuous or sampled-data evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mode {
    Continuous,
    Sampled { period_steps: u64 },
}

/// The controller stage: per-channel laws, or one law for the whole manipulator (C9).
#[derive(Debug, Clone)]
pub(crate) struct Controller {
    /// Empty when `hydraulic` is set.
    pub laws: Vec<Law>,
    /// Seed 004's C9, sampled only.
    pub hydraulic: Option<Box<HydraulicBackstepping>>,
    pub mode: Mode,
    pub gain: InputGain,
    /// Diagnostics per channel, `laws.len() × fields().len()`; held in sampled mode.
    pub held_diag: Vec<f64>,
    /// `u_c` held in sampled mode.
    pub held_u: Vec<f64>,
    /// Scratch for `ν` and the input matrix.
    nu: Vec<f64>,
    matrix: Vec<f64>,
    /// Continuous mode: the laws' state derivatives, computed with their outputs.
    dx: Vec<f64>,
}

impl Controller {
    pub fn new(laws: Vec<Law>, mode: Mode, gain: InputGain, inputs: usize) -> Self {
        let n = laws.len();
        let width = laws[0].fields().len();
        let states = match mode {
            Mode::Continuous => laws.iter().map(Law::state_dim).sum(),
            Mode::Sampled { .. } => 0,
        };
        Controller {
            laws,
            hydraulic: None,
            mode,
            gain,
            held_diag: vec![0.0; n * width],
            held_u: vec![0.0; inputs],
            nu: vec![0.0; n],
            matrix: vec![0.0; n * inputs],
            dx: vec![0.0; states],
        }
    }

    /// C9 for the whole manipulator: sampled, no input gain.
    pub fn hydraulic(law: HydraulicBackstepping, period_steps: u64, inputs: usize) -> Self {
        let width = HydraulicBackstepping::fields().len();
        Controller {
            laws: Vec::new(),
            hydraulic: Some(Box::new(law)),
            mode: Mode::Sampled { period_steps },
            gain: InputGain::Identity,
            held_diag: vec![0.0; inputs * width],
            held_u: vec![0.0; inputs],
            // The stage writes u itself: no input gain to apply.
            nu: Vec::new(),
            matrix: Vec::new(),
            dx: Vec::new(),
        }
    }

    /// The diagnostics of channel `i`.
    pub fn fields(&self, i: usize) -> &'static [Field] {
        match &self.hydraulic {
            Some(_) => HydraulicBackstepping::fields(),
            None => self.laws[i].fields(),
        }
    }

    pub fn width(&self) -> usize {
        self.fields(0).len()
    }

    /// Continuous states (none in sampled mode: the laws keep their own discrete state).
    pub fn state_dim(&self) -> usize {
        match self.mode {
            Mode::Continuous => self.laws.iter().map(Law::state_dim).sum(),
            Mode::Sampled { .. } => 0,
        }
    }

    pub fn initial_state(&self, x: &mut [f64]) {
        if self.mode == Mode::Continuous {
            let mut off = 0;
            for law in &self.laws {
                let n = law.state_dim();
                law.initial_state(&mut x[off..off + n]);
                off += n;
            }
        }
    }

    fn apply_gain(&mut self, plant: &dyn Plant<f64>, y_m: &[f64], u: &mut [f64]) {
        let w = self.width();
        for (i, nu) in self.nu.iter_mut().enumerate() {
            *nu = self.held_diag[i * w];
        }
        match &self.gain {
            InputGain::Identity => u.copy_from_slice(&self.nu),
            InputGain::Diagonal(g) => {
                for i in 0..u.len() {
                    u[i] = g[i] * self.nu[i];
                }
            }
            InputGain::Plant => {
                // Validated at build time: the plant has a square input matrix.
                plant.input_matrix(y_m, &mut self.matrix);
                let n = self.nu.len();
                for (i, ui) in u.iter_mut().enumerate() {
                    *ui = (0..n).map(|j| self.matrix[i * n + j] * self.nu[j]).sum();
                }
            }
        }
    }

    /// Continuous mode: evaluates the laws into `held_diag` and `u_c`; sampled mode: copies the
    /// held values. `e`, `d`, `r`: per channel error, error rate, reference derivatives.
    #[allow(clippy::too_many_arguments)]
    pub fn output(
        &mut self,
        t: f64,
        xc: &[f64],
        e: &[f64],
        d: &[f64],
        r: &[Derivatives],
        plant: &dyn Plant<f64>,
        y_m: &[f64],
        u_c: &mut [f64],
    ) {
        match self.mode {
            Mode::Sampled { .. } => u_c.copy_from_slice(&self.held_u),
            Mode::Continuous => {
                let w = self.width();
                let mut off = 0;
                for i in 0..self.laws.len() {
                    let n = self.laws[i].state_dim();
                    let input = LawInput::new(e[i], d[i], &r[i]);
                    let (law, diag) = (&self.laws[i], &mut self.held_diag[i * w..(i + 1) * w]);
                    let dx = &mut self.dx[off..off + n];
                    law.output_and_derivative(t, &xc[off..off + n], &input, diag, dx);
                    off += n;
                }
                self.apply_gain(plant, y_m, u_c);
            }
        }
    }

    /// The laws' state derivatives at the point of the last [`Self::output`] (continuous mode
    /// computes them together; the loop integrates where it evaluated).
    pub fn derivative(&self, dxc: &mut [f64]) {
        if self.mode == Mode::Continuous {
            dxc.copy_from_slice(&self.dx);
        }
    }

    pub fn is_instant(&self, k: u64) -> bool {
        matches!(self.mode, Mode::Sampled { period_steps } if k % period_steps == 0)
    }

    /// After an integration step: puts each law's continuous state back into its admissible set.
    pub fn project(&self, xc: &mut [f64]) {
        if self.mode != Mode::Continuous {
            return;
        }
        let mut off = 0;
        for law in &self.laws {
            let n = law.state_dim();
            law.project(&mut xc[off..off + n]);
            off += n;
        }
    }

    /// Sampled mode, at an instant: steps every law and holds `u_c`; `measured` are the
    /// plant's [`Plant::measured_states`] (read by C9 only).
    #[allow(clippy::too_many_arguments)]
    pub fn sample(
        &mut self,
        k: u64,
        e: &[f64],
        d: &[f64],
        r: &[Derivatives],
        plant: &dyn Plant<f64>,
        y_m: &[f64],
        measured: &[f64],
    ) {
        if !self.is_instant(k) {
            return;
        }
        if let Some(h) = &mut self.hydraulic {
            h.step(y_m, measured, r, &mut self.held_u, &mut self.held_diag);
            return;
        }
        let w = self.width();
        for i in 0..self.laws.len() {
            let input = LawInput::new(e[i], d[i], &r[i]);
            self.laws[i].step(&input, &mut self.held_diag[i * w..(i + 1) * w]);
        }
        let mut u = std::mem::take(&mut self.held_u);
        self.apply_gain(plant, y_m, &mut u);
        self.held_u = u;
    }
}
