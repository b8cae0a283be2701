//! The parts of the lockstep loop ([`crate::engine::lockstep`]) that hold one block for `LANES` runs:
//! the plant, the derivative source and the channel law, each a core block over
//! [`Lanes`] whose lane `j` carries run `j`'s parameters.
//!
//! A part is *gathered* from the runs' own built (scalar) parts, so that it holds exactly what
//! they would use: numeric parameters become lanes, everything else (a sign convention, a
//! discretization, a start rule) must be the same in every run, or the group is not run in
//! lanes. Which blocks can be gathered is a shortlist that grows block by block: the plant
//! kinds in `lane_plant`, the derivative kinds whose build calls `BuiltDerivative::with_lanes`,
//! and the laws whose build calls [`Channels::with_lanes`].

use num_traits::Zero;
use slidemode_core::diagnostics::Diagnostics;
use slidemode_core::{ContinuousBlock, DiscreteBlock};

use crate::engine::derivative::{DerivativeBlock, DerivativeSource};
use crate::engine::field_values::FieldValues;
use crate::engine::lanes::Lanes;
#[cfg(doc)]
use crate::engine::law_stage::Channels;
use crate::engine::law_stage::{FromLawInput, LawInput};

/// Runs per lockstep group: one AVX-512 vector of `f64`.
pub const LANES: usize = 8;

/// A value of every run of a group.
pub type Lane = Lanes<LANES>;

/// The same plant for every run of a lockstep group.
pub type LanePlant = Box<dyn slidemode_plants::Plant<Lane> + Send + Sync>;

/// What builds a lockstep group's plant from its runs: the plant kind's parameters, which each
/// run's [`Simulation`](crate::engine::simulation::Simulation) keeps (the engine knows them only
/// through this).
pub trait PlantLanes: Send + Sync {
    /// The plant of every run of the group (`each[j]` for lane `j`, `self` among them); `None`
    /// when the kind is not run in lanes or the runs differ in more than numbers.
    fn lanes(&self, each: &[&dyn PlantLanes]) -> Option<LanePlant>;
    /// The parameters, for downcasting the other runs'.
    fn as_any(&self) -> &dyn std::any::Any;
}

/// Lane `j` is `f(each[j])`.
pub(crate) fn gather<S: ?Sized>(each: &[&S], f: impl Fn(&S) -> f64) -> Lane {
    Lanes(core::array::from_fn(|j| f(each[j])))
}

/// `f`'s value when it is the same for every run, else `None`.
pub(crate) fn same<S: ?Sized, V: PartialEq>(each: &[&S], f: impl Fn(&S) -> V) -> Option<V> {
    let first = f(each[0]);
    each[1..].iter().all(|s| f(s) == first).then_some(first)
}

/// The enum value of every run as one value of lanes: `$E::$V` with each numeric field
/// `$f` gathered and each other field `$b` shared (the variant must be the same in every run,
/// else the caller gets `None`). Every variant must be listed (the match is exhaustive).
macro_rules! gather_enum {
    ($each:expr, $E:ident { $($V:ident { $($f:ident),* $(; $($b:ident),*)? }),* $(,)? }) => {{
        let each = $each;
        crate::engine::lane_blocks::same(each, |v| std::mem::discriminant(v))?;
        match each[0] {
            $(
                $E::$V { .. } => $E::$V {
                    $(
                        $f: crate::engine::lane_blocks::gather(each, |v| match v {
                            $E::$V { $f, .. } => *$f,
                            _ => f64::NAN,
                        }),
                    )*
                    $($(
                        $b: crate::engine::lane_blocks::same(each, |v| match v {
                            $E::$V { $b, .. } => Some(*$b),
                            _ => None,
                        })??,
                    )*)?
                },
            )*
        }
    }};
}
pub(crate) use gather_enum;

/// A channel law for every run of a group (continuous or sampled), the lanes' twin of
/// [`LawStage`](crate::engine::law_stage::LawStage) on one channel.
pub trait LaneLaw: Send + Sync {
    /// Diagnostics per run (`fields().len()` of the scalar law); field 0 is `ν`.
    fn width(&self) -> usize;
    /// Continuous states per run.
    fn state_dim(&self) -> usize;
    /// Whether the state starts from the first sample ([`LaneLaw::start`]).
    fn starts_from_sample(&self) -> bool;
    /// At `t = 0`: the state from the first sample.
    fn start(&self, input: &LawInput<Lane>, x: &mut [Lane]);
    /// The outputs into `diag` and the state derivative into `dx`.
    fn output_and_derivative(
        &self,
        t: Lane,
        x: &[Lane],
        input: &LawInput<Lane>,
        diag: &mut [Lane],
        dx: &mut [Lane],
    );
    /// After an integration step: the state back into its admissible set.
    fn project(&self, x: &mut [Lane]);
    /// Sampled mode, at an instant: one step on the input, its diagnostics into `diag`.
    fn step(&mut self, input: &LawInput<Lane>, diag: &mut [Lane]);
}

/// A core block over lanes as a [`LaneLaw`] (the twin of [`Channels`]).
pub struct LaneChannel<B> {
    block: B,
    from_sample: bool,
}

impl<B> LaneChannel<B> {
    /// `from_sample`: the scalar stage's `starts_from_sample`.
    pub fn new(block: B, from_sample: bool) -> Self {
        LaneChannel { block, from_sample }
    }
}

impl<B, I, O> LaneLaw for LaneChannel<B>
where
    B: ContinuousBlock<Lane, Input = I, Output = O>
        + DiscreteBlock<Lane, Input = I, Output = O>
        + Send
        + Sync,
    I: FromLawInput<Lane>,
    O: Diagnostics + FieldValues<Lane>,
{
    fn width(&self) -> usize {
        O::FIELDS.len()
    }
    fn state_dim(&self) -> usize {
        self.block.state_dim()
    }
    fn starts_from_sample(&self) -> bool {
        self.from_sample
    }
    fn start(&self, input: &LawInput<Lane>, x: &mut [Lane]) {
        self.block.initial_state_from(&I::from_law_input(input), x);
    }
    #[inline(always)]
    fn output_and_derivative(
        &self,
        t: Lane,
        x: &[Lane],
        input: &LawInput<Lane>,
        diag: &mut [Lane],
        dx: &mut [Lane],
    ) {
        self.block
            .output_and_derivative(t, x, &I::from_law_input(input), dx)
            .values(diag);
    }
    fn project(&self, x: &mut [Lane]) {
        self.block.project(x);
    }
    fn step(&mut self, input: &LawInput<Lane>, diag: &mut [Lane]) {
        self.block.step(I::from_law_input(input)).values(diag);
    }
}

/// A block that is discrete by design over lanes as a [`LaneLaw`] (the twin of
/// [`DiscreteChannels`](crate::engine::law_stage::DiscreteChannels)): sampled mode only.
pub struct LaneDiscrete<B> {
    block: B,
}

impl<B> LaneDiscrete<B> {
    /// Wraps the lanes' block.
    pub fn new(block: B) -> Self {
        LaneDiscrete { block }
    }
}

impl<B, I, O> LaneLaw for LaneDiscrete<B>
where
    B: DiscreteBlock<Lane, Input = I, Output = O> + Send + Sync,
    I: FromLawInput<Lane>,
    O: Diagnostics + FieldValues<Lane>,
{
    fn width(&self) -> usize {
        O::FIELDS.len()
    }
    fn state_dim(&self) -> usize {
        0
    }
    fn starts_from_sample(&self) -> bool {
        false
    }
    fn start(&self, _input: &LawInput<Lane>, _x: &mut [Lane]) {}
    /// Never called: the build refuses these laws without `controller.sample_time`.
    fn output_and_derivative(
        &self,
        _t: Lane,
        _x: &[Lane],
        _input: &LawInput<Lane>,
        _diag: &mut [Lane],
        _dx: &mut [Lane],
    ) {
    }
    fn project(&self, _x: &mut [Lane]) {}
    fn step(&mut self, input: &LawInput<Lane>, diag: &mut [Lane]) {
        self.block.step(I::from_law_input(input)).values(diag);
    }
}

/// The blocks of each run that are variant `$pat` (binding `$b`), or `None` from the caller.
macro_rules! each_of {
    ($each:expr, $pat:pat => $b:expr) => {
        $each
            .iter()
            .map(|d| match d {
                $pat => Some($b),
                _ => None,
            })
            .collect::<Option<Vec<_>>>()?
    };
}
pub(crate) use each_of;

impl DerivativeSource<Lane> {
    /// The derivative source of every run (one channel), when each is on the shortlist and
    /// they differ in numbers only.
    pub(crate) fn gather(each: &[&DerivativeSource]) -> Option<Self> {
        if each.iter().all(|s| matches!(s, DerivativeSource::Measured)) {
            return Some(DerivativeSource::Measured);
        }
        let parts = each_of!(each, DerivativeSource::Blocks {
            blocks,
            mode,
            width,
            first_sample,
            lanes,
            ..
        } => (blocks, *mode, *width, first_sample, *lanes));
        let parts: Vec<_> = parts
            .into_iter()
            .map(|(blocks, mode, width, first, lanes)| {
                match (blocks.as_slice(), first.as_slice()) {
                    ([b], [f]) => Some((b, mode, width, *f, lanes)),
                    _ => None,
                }
            })
            .collect::<Option<_>>()?;
        let each_part: Vec<_> = parts.iter().collect();
        let (mode, width, first_sample) = same(&each_part, |(_, m, w, f, _)| (*m, *w, *f))?;
        let blocks: Vec<&DerivativeBlock> = parts.iter().map(|(b, ..)| *b).collect();
        // The blocks are of one kind (the first run's lane form checks each block's variant).
        same(&blocks, std::mem::discriminant)?;
        let lanes = parts[0].4?;
        Some(DerivativeSource::Blocks {
            blocks: vec![lanes(&blocks)?],
            mode,
            // As the scalar source before its first sample.
            held: vec![Lane::zero(); width],
            width,
            first_sample: vec![first_sample],
            lanes: None,
        })
    }
}
