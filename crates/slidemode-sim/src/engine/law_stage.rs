//! The controller law as the loop holds it: on every channel, [`LawStage`] and its two adapters
//! for the core's blocks, [`Channels`] (continuous and discrete forms) and [`DiscreteChannels`]
//! (discrete by design); on the whole plant, [`WholePlantLaw`]; on the measured plant state,
//! [`MeasuredStateLaw`]. The law kinds (`crate::kinds::laws`) build them.

use std::any::Any;
use std::fmt;

use slidemode_core::controllers::{ReferenceTrackingInput, TrackingInput};
use slidemode_core::diagnostics::{Diagnostics, Field};
use slidemode_core::{ContinuousBlock, DiscreteBlock, Real};

use crate::engine::lane_blocks::LaneLaw;
use crate::engine::signal::Derivatives;

/// Everything a channel's law may read: the error, its rate and the reference's derivatives
/// (`T`: `f64`, or [`Lanes`](crate::engine::lanes::Lanes) of several runs in the lockstep).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawInput<T = f64> {
    /// `e = y − r`.
    pub error: T,
    /// `ė` from the derivative source.
    pub error_rate: T,
    /// `ë` from the derivative source where it estimates one (Levant A2 of order ≥ 2), else 0.
    pub error_acceleration: T,
    /// `ṙ`.
    pub reference_rate: T,
    /// `r̈`.
    pub reference_acceleration: T,
}

impl LawInput {
    pub(crate) fn new(e: f64, d: f64, dd: f64, r: &Derivatives) -> Self {
        LawInput {
            error: e,
            error_rate: d,
            error_acceleration: dd,
            reference_rate: r[1],
            reference_acceleration: r[2],
        }
    }
}

/// The input type a core block reads, made from a [`LawInput`].
pub trait FromLawInput<T = f64>: Copy {
    /// The block's view of the channel.
    fn from_law_input(input: &LawInput<T>) -> Self;
}

impl<T: Real> FromLawInput<T> for TrackingInput<T> {
    fn from_law_input(i: &LawInput<T>) -> Self {
        TrackingInput {
            error: i.error,
            error_rate: i.error_rate,
        }
    }
}

impl<T: Real> FromLawInput<T> for ReferenceTrackingInput<T> {
    fn from_law_input(i: &LawInput<T>) -> Self {
        ReferenceTrackingInput {
            error: i.error,
            error_rate: i.error_rate,
            reference_rate: i.reference_rate,
            reference_acceleration: i.reference_acceleration,
        }
    }
}

impl<T: Real> FromLawInput<T> for slidemode_core::controllers::hosm::SigmaDerivatives<T> {
    /// `σ = e`, `σ' = ė`, `σ'' = ë` (where the derivative source estimates it).
    fn from_law_input(i: &LawInput<T>) -> Self {
        slidemode_core::controllers::hosm::SigmaDerivatives {
            values: [i.error, i.error_rate, i.error_acceleration, T::zero()],
        }
    }
}

/// The laws of every channel. `e`, `d`, `r`: per-channel error, error rate and reference
/// derivatives; `diag`: `channels × fields().len()`, field 0 of each channel is `ν`.
pub trait LawStage: fmt::Debug + Send + Sync {
    /// The diagnostics of one channel (the same law on every channel).
    fn fields(&self) -> &'static [Field];
    /// Whether the law has a continuous form.
    fn has_continuous_form(&self) -> bool;
    /// Continuous states of every channel.
    fn state_dim(&self) -> usize;
    /// Writes the initial continuous state.
    fn initial_state(&self, x: &mut [f64]);
    /// Continuous mode: the outputs into `diag` and the state derivative into `dx`.
    #[allow(clippy::too_many_arguments)]
    fn output_and_derivative(
        &self,
        t: f64,
        x: &[f64],
        e: &[f64],
        d: &[f64],
        dd: &[f64],
        r: &[Derivatives],
        diag: &mut [f64],
        dx: &mut [f64],
    );
    /// After an integration step: each channel's state back into its admissible set.
    fn project(&self, x: &mut [f64]);
    /// Whether the continuous state starts from the first sample ([`LawStage::start`]).
    fn starts_from_sample(&self) -> bool {
        false
    }
    /// Continuous mode, at `t = 0`: the initial state from the first sample.
    fn start(&self, e: &[f64], d: &[f64], dd: &[f64], r: &[Derivatives], x: &mut [f64]) {
        let _ = (e, d, dd, r, x);
    }
    /// Sampled mode, at an instant: steps every channel.
    fn step(&mut self, e: &[f64], d: &[f64], dd: &[f64], r: &[Derivatives], diag: &mut [f64]);
    /// A copy (the loop is cloned for batches).
    fn clone_box(&self) -> Box<dyn LawStage>;
    /// The stage as `Any`, so that a lockstep group can find the same stage type in each run.
    fn as_any(&self) -> &dyn Any;
    /// The law of every run of a lockstep group ([`crate::engine::lockstep`]), gathered from `group`
    /// (this stage's twins, one per run, this one first); `None` when the law has no lane form
    /// or the runs differ in more than numbers.
    fn lanes(&self, group: &[&dyn LawStage]) -> Option<Box<dyn LaneLaw>> {
        let _ = group;
        None
    }
    /// Runs a single-channel loop as the compiled loop, monomorphic in this stage's type
    /// ([`crate::engine::compiled`]).
    fn run_single(
        self: Box<Self>,
        run: crate::engine::compiled::CompiledRun<'_>,
    ) -> Result<crate::Metrics, crate::engine::divergence::DivergenceError>;
}

impl Clone for Box<dyn LawStage> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Sampled mode: steps every channel's block on its input, its diagnostics into its row.
fn step_each<B, I, O>(
    blocks: &mut [B],
    e: &[f64],
    d: &[f64],
    dd: &[f64],
    r: &[Derivatives],
    diag: &mut [f64],
) where
    B: DiscreteBlock<f64, Input = I, Output = O>,
    I: FromLawInput,
    O: Diagnostics,
{
    let w = O::FIELDS.len();
    for (i, b) in blocks.iter_mut().enumerate() {
        let input = I::from_law_input(&LawInput::new(e[i], d[i], dd[i], &r[i]));
        b.step(input).write(&mut diag[i * w..(i + 1) * w]);
    }
}

/// Builds the lanes' law from one block of each run of a group, and the stage's
/// `starts_from_sample`.
pub type LaneBuilder<B> = fn(&[&B], bool) -> Option<Box<dyn LaneLaw>>;

/// The one block of each stage of `group`, when every stage is an `S` with a single channel
/// (`blocks` gives its blocks, or `None` when it does not match the first stage).
fn one_block_each<'a, S: 'static, B>(
    group: &[&'a dyn LawStage],
    blocks: impl Fn(&'a S) -> Option<&'a [B]>,
) -> Option<Vec<&'a B>> {
    group
        .iter()
        .map(|stage| match blocks(stage.as_any().downcast_ref::<S>()?)? {
            [b] => Some(b),
            _ => None,
        })
        .collect()
}

/// One core block per channel, with a continuous and a discrete form.
#[derive(Debug, Clone)]
pub struct Channels<B> {
    blocks: Vec<B>,
    dims: Vec<usize>,
    from_sample: bool,
    lanes: Option<LaneBuilder<B>>,
}

impl<B, I, O> Channels<B>
where
    B: ContinuousBlock<f64, Input = I, Output = O>,
{
    /// Wraps one block per channel.
    pub fn new(blocks: Vec<B>) -> Self {
        let dims = blocks.iter().map(ContinuousBlock::state_dim).collect();
        Channels {
            blocks,
            dims,
            from_sample: false,
            lanes: None,
        }
    }

    /// With a lane form: a single-channel loop of this law can run in a lockstep group.
    pub fn with_lanes(self, lanes: LaneBuilder<B>) -> Self {
        Channels {
            lanes: Some(lanes),
            ..self
        }
    }

    /// Wraps one block per channel whose continuous state starts from the first sample
    /// ([`ContinuousBlock::initial_state_from`]).
    pub fn starting_from_sample(blocks: Vec<B>) -> Self {
        Channels {
            from_sample: true,
            ..Self::new(blocks)
        }
    }
}

impl<B, I, O> LawStage for Channels<B>
where
    B: ContinuousBlock<f64, Input = I, Output = O>
        + DiscreteBlock<f64, Input = I, Output = O>
        + Clone
        + fmt::Debug
        + Send
        + Sync
        + 'static,
    I: FromLawInput,
    O: Diagnostics,
{
    fn fields(&self) -> &'static [Field] {
        O::FIELDS
    }
    fn has_continuous_form(&self) -> bool {
        true
    }
    fn state_dim(&self) -> usize {
        self.dims.iter().sum()
    }
    fn initial_state(&self, x: &mut [f64]) {
        let mut off = 0;
        for (b, &n) in self.blocks.iter().zip(&self.dims) {
            b.initial_state(&mut x[off..off + n]);
            off += n;
        }
    }
    #[inline(always)]
    fn output_and_derivative(
        &self,
        t: f64,
        x: &[f64],
        e: &[f64],
        d: &[f64],
        dd: &[f64],
        r: &[Derivatives],
        diag: &mut [f64],
        dx: &mut [f64],
    ) {
        let w = O::FIELDS.len();
        let mut off = 0;
        for (i, (b, &n)) in self.blocks.iter().zip(&self.dims).enumerate() {
            let input = I::from_law_input(&LawInput::new(e[i], d[i], dd[i], &r[i]));
            b.output_and_derivative(t, &x[off..off + n], &input, &mut dx[off..off + n])
                .write(&mut diag[i * w..(i + 1) * w]);
            off += n;
        }
    }
    fn project(&self, x: &mut [f64]) {
        let mut off = 0;
        for (b, &n) in self.blocks.iter().zip(&self.dims) {
            b.project(&mut x[off..off + n]);
            off += n;
        }
    }
    fn starts_from_sample(&self) -> bool {
        self.from_sample
    }
    fn start(&self, e: &[f64], d: &[f64], dd: &[f64], r: &[Derivatives], x: &mut [f64]) {
        let mut off = 0;
        for (i, (b, &n)) in self.blocks.iter().zip(&self.dims).enumerate() {
            let input = I::from_law_input(&LawInput::new(e[i], d[i], dd[i], &r[i]));
            b.initial_state_from(&input, &mut x[off..off + n]);
            off += n;
        }
    }
    fn step(&mut self, e: &[f64], d: &[f64], dd: &[f64], r: &[Derivatives], diag: &mut [f64]) {
        step_each(&mut self.blocks, e, d, dd, r, diag);
    }
    fn clone_box(&self) -> Box<dyn LawStage> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn lanes(&self, group: &[&dyn LawStage]) -> Option<Box<dyn LaneLaw>> {
        let each = one_block_each(group, |c: &Self| {
            (c.from_sample == self.from_sample).then_some(c.blocks.as_slice())
        })?;
        (self.lanes?)(&each, self.from_sample)
    }
    fn run_single(
        self: Box<Self>,
        run: crate::engine::compiled::CompiledRun<'_>,
    ) -> Result<crate::Metrics, crate::engine::divergence::DivergenceError> {
        crate::engine::compiled::run_with(*self, run)
    }
}

/// One core block per channel that is discrete by design (the build refuses it without
/// `controller.sample_time`).
#[derive(Debug, Clone)]
pub struct DiscreteChannels<B> {
    blocks: Vec<B>,
    lanes: Option<LaneBuilder<B>>,
}

impl<B> DiscreteChannels<B> {
    /// Wraps one block per channel.
    pub fn new(blocks: Vec<B>) -> Self {
        DiscreteChannels {
            blocks,
            lanes: None,
        }
    }

    /// With a lane form (see [`Channels::with_lanes`]).
    pub fn with_lanes(self, lanes: LaneBuilder<B>) -> Self {
        DiscreteChannels {
            lanes: Some(lanes),
            ..self
        }
    }
}

impl<B, I, O> LawStage for DiscreteChannels<B>
where
    B: DiscreteBlock<f64, Input = I, Output = O> + Clone + fmt::Debug + Send + Sync + 'static,
    I: FromLawInput,
    O: Diagnostics,
{
    fn fields(&self) -> &'static [Field] {
        O::FIELDS
    }
    fn has_continuous_form(&self) -> bool {
        false
    }
    fn state_dim(&self) -> usize {
        0
    }
    fn initial_state(&self, _x: &mut [f64]) {}
    fn output_and_derivative(
        &self,
        _t: f64,
        _x: &[f64],
        _e: &[f64],
        _d: &[f64],
        _dd: &[f64],
        _r: &[Derivatives],
        _diag: &mut [f64],
        _dx: &mut [f64],
    ) {
    }
    fn project(&self, _x: &mut [f64]) {}
    fn step(&mut self, e: &[f64], d: &[f64], dd: &[f64], r: &[Derivatives], diag: &mut [f64]) {
        step_each(&mut self.blocks, e, d, dd, r, diag);
    }
    fn clone_box(&self) -> Box<dyn LawStage> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn lanes(&self, group: &[&dyn LawStage]) -> Option<Box<dyn LaneLaw>> {
        let each = one_block_each(group, |c: &Self| Some(c.blocks.as_slice()))?;
        (self.lanes?)(&each, false)
    }
    fn run_single(
        self: Box<Self>,
        run: crate::engine::compiled::CompiledRun<'_>,
    ) -> Result<crate::Metrics, crate::engine::divergence::DivergenceError> {
        crate::engine::compiled::run_with(*self, run)
    }
}

/// A law on the whole plant (every output to every input), static, evaluated at every stage
/// (continuous) or at the controller's instants (sampled).
pub trait WholePlantLaw: fmt::Debug + Send + Sync {
    /// The diagnostics recorded per output channel.
    fn fields(&self) -> &'static [slidemode_core::diagnostics::Field];
    /// Refuses a plant the law is not written for.
    fn check_plant(
        &self,
        plant: &dyn slidemode_plants::Plant<f64>,
    ) -> Result<(), crate::language::error::ScenarioError>;
    /// `u` and the diagnostics (`outputs × fields().len()`) at `t` from the errors `e`, their
    /// rates `d`, the references `r`, the measurement `y_m` and the plant's own model.
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &self,
        t: f64,
        e: &[f64],
        d: &[f64],
        r: &[Derivatives],
        y_m: &[f64],
        plant: &dyn slidemode_plants::Plant<f64>,
        u: &mut [f64],
        diag: &mut [f64],
    );
    /// A copy.
    fn clone_box(&self) -> Box<dyn WholePlantLaw>;
}

impl Clone for Box<dyn WholePlantLaw> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// A sampled law that reads the measured plant state besides the outputs (C9 reads the chamber
/// pressures) and writes every input itself (no input gain).
pub trait MeasuredStateLaw: fmt::Debug + Send + Sync {
    /// The diagnostics recorded per output channel.
    fn fields(&self) -> &'static [Field];
    /// One sample: `y_m` the measured outputs, `state` the measured plant state, `r` the
    /// reference per output; writes the inputs into `u` and the diagnostics (channel-major,
    /// [`Self::fields`] each) into `diag`.
    fn step(
        &mut self,
        y_m: &[f64],
        state: &[f64],
        r: &[Derivatives],
        u: &mut [f64],
        diag: &mut [f64],
    );
    /// A copy.
    fn clone_box(&self) -> Box<dyn MeasuredStateLaw>;
}

impl Clone for Box<dyn MeasuredStateLaw> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
