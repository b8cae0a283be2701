//! The parts of the lockstep loop ([`crate::lockstep`]) that hold one block for `LANES` runs:
//! the plant, the derivative source and the channel law, each a core block over
//! [`Lanes`] whose lane `j` carries run `j`'s parameters.
//!
//! A part is *gathered* from the runs' own built (scalar) parts, so that it holds exactly what
//! they would use: numeric parameters become lanes, everything else (a sign convention, a
//! discretization, a start rule) must be the same in every run, or the group is not run in
//! lanes. Which blocks can be gathered is a shortlist that grows block by block: the plant
//! kinds in `lane_plant`, the derivative sources in `LaneDerivative::gather`, and the
//! laws whose build calls [`Channels::with_lanes`].

use slidemode_core::controllers::PdUncertaintyEstimatorOutput;
use slidemode_core::diagnostics::Diagnostics;
use slidemode_core::observers::{
    ObserverInput, SuperTwistingObserver, SuperTwistingObserverOutput, SuperTwistingObserverParams,
    ViscousModel,
};
use slidemode_core::ContinuousBlock;
use slidemode_plants::{DcMotorPendulum, DcMotorPendulumParams, Pendulum, PendulumParams, Plant};

use crate::controller::Mode;
use crate::derivative::{DerivativeBlock, DerivativeSource};
use crate::lanes::Lanes;
#[cfg(doc)]
use crate::laws::Channels;
use crate::laws::{FromLawInput, LawInput};
use crate::scenario::PlantSpec;

/// Runs per lockstep group: one AVX-512 vector of `f64`.
pub const LANES: usize = 8;

/// A value of every run of a group.
pub type Lane = Lanes<LANES>;

/// Lane `j` is `f(each[j])`.
pub(crate) fn gather<S: ?Sized>(each: &[&S], f: impl Fn(&S) -> f64) -> Lane {
    Lanes(core::array::from_fn(|j| f(each[j])))
}

/// `f`'s value when it is the same for every run, else `None`.
pub(crate) fn same<S: ?Sized, V: PartialEq>(each: &[&S], f: impl Fn(&S) -> V) -> Option<V> {
    let first = f(each[0]);
    each[1..].iter().all(|s| f(s) == first).then_some(first)
}

/// A block output's diagnostics as values of its own number type, in the order of
/// [`Diagnostics::write`] (tested against it).
pub trait LaneFields<T> {
    /// Writes the fields (`out.len() == FIELDS.len()`).
    fn values(&self, out: &mut [T]);
}

macro_rules! lane_fields {
    ($ty:ident { $($field:ident),* $(,)? }) => {
        impl<T: slidemode_core::Real> LaneFields<T> for $ty<T> {
            fn values(&self, out: &mut [T]) {
                let fields = [$(self.$field),*];
                out.copy_from_slice(&fields);
            }
        }
    };
}

lane_fields!(PdUncertaintyEstimatorOutput {
    u,
    sliding_variable,
    estimate,
    pd_term,
    feedforward
});
lane_fields!(SuperTwistingObserverOutput {
    x1_hat,
    x2_hat,
    error,
    root_term,
    sign_term
});

/// A channel law for every run of a group (continuous form), the lanes' twin of
/// [`LawStage`](crate::laws::LawStage) on one channel.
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
    B: ContinuousBlock<Lane, Input = I, Output = O> + Send + Sync,
    I: FromLawInput<Lane>,
    O: Diagnostics + LaneFields<Lane>,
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
}

/// The plant of every run, from the runs' scenario tables (the shortlist: the seed plants of
/// the Monte-Carlo sweeps, DC motor–pendulum and pendulum).
pub(crate) fn lane_plant(specs: &[&PlantSpec]) -> Option<Box<dyn Plant<Lane> + Send + Sync>> {
    macro_rules! lanes {
        ($variant:ident, $field:ident) => {
            gather(specs, |s| match s {
                PlantSpec::$variant { $field, .. } => *$field,
                // `same` below checked that every run has this kind.
                _ => f64::NAN,
            })
        };
    }
    same(specs, std::mem::discriminant)?;
    match specs[0] {
        PlantSpec::DcMotorPendulum { .. } => Some(Box::new(
            DcMotorPendulum::new(DcMotorPendulumParams {
                viscous_coefficient: lanes!(DcMotorPendulum, viscous_coefficient),
                coulomb_coefficient: lanes!(DcMotorPendulum, coulomb_coefficient),
                gravity_coefficient: lanes!(DcMotorPendulum, gravity_coefficient),
                input_gain: lanes!(DcMotorPendulum, input_gain),
            })
            .ok()?,
        )),
        PlantSpec::Pendulum { .. } => {
            let inertia = gather(specs, |s| match s {
                // As the scalar build: `M L²` by default.
                PlantSpec::Pendulum {
                    mass,
                    length,
                    inertia,
                    ..
                } => inertia.unwrap_or(mass * length * length),
                _ => f64::NAN,
            });
            Some(Box::new(
                Pendulum::new(PendulumParams {
                    mass: lanes!(Pendulum, mass),
                    length: lanes!(Pendulum, length),
                    gravity: lanes!(Pendulum, gravity),
                    viscous_friction: lanes!(Pendulum, viscous_friction),
                    inertia,
                })
                .ok()?,
            ))
        }
        _ => None,
    }
}

/// The derivative source of every run (continuous form): the twin of [`DerivativeSource`] on
/// one channel, for the shortlist of sources.
pub(crate) enum LaneDerivative {
    /// `ė = ẏ − ṙ` from the plant state.
    Measured,
    /// The super-twisting observer (B1) on the measurement; `ė = x̂2 − ṙ`.
    Observer {
        block: Box<SuperTwistingObserver<Lane, ViscousModel<Lane>>>,
        first_sample: bool,
    },
}

impl LaneDerivative {
    /// The source of every run, when each is on the shortlist and they differ in numbers only.
    pub fn gather(sources: &[&DerivativeSource]) -> Option<Self> {
        if sources
            .iter()
            .all(|s| matches!(s, DerivativeSource::Measured))
        {
            return Some(LaneDerivative::Measured);
        }
        let observers: Vec<(&SuperTwistingObserver<f64, ViscousModel<f64>>, bool)> = sources
            .iter()
            .map(|s| match s {
                DerivativeSource::Blocks {
                    blocks,
                    mode: Mode::Continuous,
                    first_sample,
                    ..
                } => match (blocks.as_slice(), first_sample.as_slice()) {
                    ([DerivativeBlock::Observer(b)], [f]) => Some((b, *f)),
                    _ => None,
                },
                _ => None,
            })
            .collect::<Option<_>>()?;
        let each: Vec<&SuperTwistingObserver<f64, ViscousModel<f64>>> =
            observers.iter().map(|(b, _)| *b).collect();
        let flags: Vec<&bool> = observers.iter().map(|(_, f)| f).collect();
        let first_sample = same(&flags, |f| *f)?;
        let p = |f: fn(&SuperTwistingObserverParams<f64>) -> f64| gather(&each, |b| f(b.params()));
        let block = SuperTwistingObserver::new(
            SuperTwistingObserverParams {
                a1: p(|q| q.a1),
                a2: p(|q| q.a2),
                sample_time: p(|q| q.sample_time),
                discretization: same(&each, |b| b.params().discretization)?,
                initial_state: [p(|q| q.initial_state[0]), p(|q| q.initial_state[1])],
            },
            ViscousModel {
                damping: gather(&each, |b| b.model().damping),
                input_gain: gather(&each, |b| b.model().input_gain),
            },
        )
        .ok()?;
        Some(LaneDerivative::Observer {
            block: Box::new(block),
            first_sample,
        })
    }

    pub fn state_dim(&self) -> usize {
        match self {
            LaneDerivative::Measured => 0,
            LaneDerivative::Observer { block, .. } => block.state_dim(),
        }
    }

    /// Diagnostics per run.
    pub fn width(&self) -> usize {
        match self {
            LaneDerivative::Measured => 0,
            LaneDerivative::Observer { .. } => SuperTwistingObserverOutput::<f64>::FIELDS.len(),
        }
    }

    /// Whether the state starts from the first sample.
    pub fn starts_from_sample(&self) -> bool {
        matches!(
            self,
            LaneDerivative::Observer {
                first_sample: true,
                ..
            }
        )
    }

    /// At `t = 0`, `start = "first_sample"`: `x̂1` takes the measurement.
    pub fn start(&self, y_m: Lane, x: &mut [Lane]) {
        if self.starts_from_sample() && !x.is_empty() {
            x[0] = y_m;
        }
    }

    /// The diagnostics into `diag` and the error rate (`DerivativeSource::rate`).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn rate(
        &self,
        t: Lane,
        x: &[Lane],
        y_m: Lane,
        u: Lane,
        y_rate: Lane,
        reference_rate: Lane,
        diag: &mut [Lane],
    ) -> Lane {
        match self {
            LaneDerivative::Measured => y_rate - reference_rate,
            LaneDerivative::Observer { block, .. } => {
                let input = ObserverInput {
                    time: t,
                    measured: y_m,
                    input: u,
                };
                let out = block.output(t, x, &input);
                out.values(diag);
                out.x2_hat - reference_rate
            }
        }
    }

    /// The state derivative (`DerivativeSource::derivative`).
    #[inline(always)]
    pub fn derivative(&self, t: Lane, x: &[Lane], y_m: Lane, u: Lane, dx: &mut [Lane]) {
        if let LaneDerivative::Observer { block, .. } = self {
            let input = ObserverInput {
                time: t,
                measured: y_m,
                input: u,
            };
            block.derivative(t, x, &input, dx);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slidemode_core::controllers::PdUncertaintyEstimatorOutput;

    #[test]
    fn lane_fields_follow_the_diagnostics_order() {
        let law = PdUncertaintyEstimatorOutput {
            u: 1.0,
            sliding_variable: 2.0,
            estimate: 3.0,
            pd_term: 4.0,
            feedforward: 5.0,
        };
        let observer = SuperTwistingObserverOutput {
            x1_hat: 1.0,
            x2_hat: 2.0,
            error: 3.0,
            root_term: 4.0,
            sign_term: 5.0,
        };
        let (mut a, mut b) = ([0.0; 5], [0.0; 5]);
        law.write(&mut a);
        law.values(&mut b);
        assert_eq!(a, b);
        observer.write(&mut a);
        observer.values(&mut b);
        assert_eq!(a, b);
    }
}
