//! The controller stage: one law per output channel, continuous or sampled-data, and the input
//! gain that turns the channel laws `ν` into the plant input `u_c`.
//!
//! Continuous mode integrates the laws' states with the plant and evaluates them at every
//! integrator stage (the papers' convention). Sampled mode steps each law's discrete form at its
//! sample instants and holds `ν` and `u_c` in between (zero-order hold).

use slidemode_core::diagnostics::Field;
use slidemode_plants::Plant;

use crate::engine::law_stage::{LawStage, MeasuredStateLaw, WholePlantLaw};
use crate::engine::signal::Derivatives;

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
    /// `None` when `state_law` or `whole` is set.
    pub laws: Option<Box<dyn LawStage>>,
    /// A law on the measured plant state (seed 004's C9), sampled only.
    pub state_law: Option<Box<dyn MeasuredStateLaw>>,
    /// A law on the whole plant (hierarchical SMC), continuous or sampled.
    pub whole: Option<Box<dyn WholePlantLaw>>,
    /// `ë` per channel where the derivative source estimates it (set by the loop), else zeros.
    pub second: Vec<f64>,
    /// Composite control: `d̂` per channel, subtracted from `ν` (set by the loop before each
    /// evaluation from the disturbance observer).
    pub compensation: Option<Vec<f64>>,
    pub mode: Mode,
    pub gain: InputGain,
    /// Diagnostics per channel (`fields().len()`).
    pub width: usize,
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
    /// `n` channels of `laws`.
    pub fn new(
        laws: Box<dyn LawStage>,
        n: usize,
        mode: Mode,
        gain: InputGain,
        inputs: usize,
    ) -> Self {
        let width = laws.fields().len();
        let states = match mode {
            Mode::Continuous => laws.state_dim(),
            Mode::Sampled { .. } => 0,
        };
        Controller {
            laws: Some(laws),
            width,
            state_law: None,
            whole: None,
            compensation: None,
            second: vec![0.0; n],
            mode,
            gain,
            held_diag: vec![0.0; n * width],
            held_u: vec![0.0; inputs],
            nu: vec![0.0; n],
            matrix: vec![0.0; n * inputs],
            dx: vec![0.0; states],
        }
    }

    /// A law on the measured plant state (C9): sampled, no input gain.
    pub fn measured_state(
        law: Box<dyn MeasuredStateLaw>,
        period_steps: u64,
        inputs: usize,
    ) -> Self {
        let width = law.fields().len();
        Controller {
            laws: None,
            width,
            state_law: Some(law),
            whole: None,
            compensation: None,
            second: vec![0.0; inputs],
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

    /// A law on the whole plant: `outputs` channels of diagnostics, `inputs` commands.
    pub fn whole(law: Box<dyn WholePlantLaw>, mode: Mode, inputs: usize, outputs: usize) -> Self {
        let width = law.fields().len();
        Controller {
            laws: None,
            width,
            state_law: None,
            whole: Some(law),
            compensation: None,
            second: vec![0.0; outputs],
            mode,
            gain: InputGain::Identity,
            held_diag: vec![0.0; outputs * width],
            held_u: vec![0.0; inputs],
            nu: Vec::new(),
            matrix: Vec::new(),
            dx: Vec::new(),
        }
    }

    /// The diagnostics of each channel.
    pub fn fields(&self) -> &'static [Field] {
        match (&self.laws, &self.whole, &self.state_law) {
            (Some(laws), _, _) => laws.fields(),
            (None, Some(whole), _) => whole.fields(),
            (None, None, Some(law)) => law.fields(),
            (None, None, None) => &[],
        }
    }

    /// Continuous states (none in sampled mode: the laws keep their own discrete state).
    pub fn state_dim(&self) -> usize {
        match (&self.laws, self.mode) {
            (Some(laws), Mode::Continuous) => laws.state_dim(),
            _ => 0,
        }
    }

    pub fn initial_state(&self, x: &mut [f64]) {
        if let (Some(laws), Mode::Continuous) = (&self.laws, self.mode) {
            laws.initial_state(x);
        }
    }

    fn apply_gain(&mut self, plant: &dyn Plant<f64>, y_m: &[f64], u: &mut [f64]) {
        let w = self.width;
        for (i, nu) in self.nu.iter_mut().enumerate() {
            *nu = self.held_diag[i * w];
        }
        if let Some(d_hat) = &self.compensation {
            for (nu, d) in self.nu.iter_mut().zip(d_hat) {
                *nu -= d;
            }
        }
        match &self.gain {
            InputGain::Identity => crate::engine::short_copy::copy(u, &self.nu),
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
            Mode::Sampled { .. } => crate::engine::short_copy::copy(u_c, &self.held_u),
            Mode::Continuous => {
                if let Some(whole) = &self.whole {
                    whole.evaluate(t, e, d, r, y_m, plant, u_c, &mut self.held_diag);
                    return;
                }
                if let Some(laws) = &self.laws {
                    laws.output_and_derivative(
                        t,
                        xc,
                        e,
                        d,
                        &self.second,
                        r,
                        &mut self.held_diag,
                        &mut self.dx,
                    );
                }
                self.apply_gain(plant, y_m, u_c);
            }
        }
    }

    /// The laws' state derivatives at the point of the last [`Self::output`] (continuous mode
    /// computes them together; the loop integrates where it evaluated).
    pub fn derivative(&self, dxc: &mut [f64]) {
        if self.mode == Mode::Continuous {
            crate::engine::short_copy::copy(dxc, &self.dx);
        }
    }

    /// Whether the laws' continuous state starts from the first sample.
    pub fn starts_from_sample(&self) -> bool {
        self.mode == Mode::Continuous && self.laws.as_ref().is_some_and(|l| l.starts_from_sample())
    }

    /// Continuous mode, at `t = 0`: the laws' initial state from the first sample.
    pub fn start(&self, e: &[f64], d: &[f64], r: &[Derivatives], xc: &mut [f64]) {
        if let (Some(laws), true) = (&self.laws, self.starts_from_sample()) {
            laws.start(e, d, &self.second, r, xc);
        }
    }

    pub fn is_instant(&self, k: u64) -> bool {
        matches!(self.mode, Mode::Sampled { period_steps } if k % period_steps == 0)
    }

    /// After an integration step: puts each law's continuous state back into its admissible set.
    pub fn project(&self, xc: &mut [f64]) {
        if let (Some(laws), Mode::Continuous) = (&self.laws, self.mode) {
            laws.project(xc);
        }
    }

    /// Sampled mode, at an instant: steps every law and holds `u_c`; `measured` are the
    /// plant's [`Plant::measured_states`] (read by C9 only).
    #[allow(clippy::too_many_arguments)]
    pub fn sample(
        &mut self,
        k: u64,
        t: f64,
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
        if let Some(h) = &mut self.state_law {
            h.step(y_m, measured, r, &mut self.held_u, &mut self.held_diag);
            return;
        }
        if let Some(whole) = &self.whole {
            whole.evaluate(
                t,
                e,
                d,
                r,
                y_m,
                plant,
                &mut self.held_u,
                &mut self.held_diag,
            );
            return;
        }
        if let Some(laws) = &mut self.laws {
            laws.step(e, d, &self.second, r, &mut self.held_diag);
        }
        let mut u = std::mem::take(&mut self.held_u);
        self.apply_gain(plant, y_m, &mut u);
        self.held_u = u;
    }
}
