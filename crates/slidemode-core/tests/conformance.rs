//! The conformance suite every discrete block runs: reset restores behaviour, two runs are
//! bit-identical, the state round-trips (checkpoint and resume), f32 and f64 agree within a
//! stated tolerance, and finite inputs give finite outputs.
//!
//! Adding a block = one `impl Subject` and one line in `every_subject!`. The same subjects are
//! fuzzed (`fuzz_every_block`): arbitrary finite and non-finite inputs, no panic, reset recovers.

use slidemode_core::controllers::discrete_reaching::{DiscreteReaching, DiscreteReachingParams};
use slidemode_core::controllers::dynamic_smc::{DynamicSmc, DynamicSmcParams};
use slidemode_core::controllers::fixed_time::{FixedTime, FixedTimeParams};
use slidemode_core::controllers::hierarchical::{
    Hierarchical, HierarchicalInput, HierarchicalParams,
};
use slidemode_core::controllers::hosm::{
    default_betas, Nested, NestedParams, QuasiContinuous, QuasiContinuousParams, SigmaDerivatives,
};
use slidemode_core::controllers::lqr::{Lqr, LqrParams};
use slidemode_core::controllers::smc::{Reaching, Smc, SmcParams, Surface};
use slidemode_core::controllers::{
    AdaptiveSuperTwisting, AdaptiveSuperTwistingParams, AdaptiveTwisting, AdaptiveTwistingParams,
    BoundaryLayer, PdUncertaintyEstimator, PdUncertaintyEstimatorParams, Pid, PidParams,
    RateSignSource, ReferenceTrackingInput, SlidingModeController, SlidingModeParams, SlidingPd,
    SlidingPdParams, SlidingSurface, SuperTwistingController, SuperTwistingControllerParams,
    TrackingInput, Twisting, TwistingParams,
};
use slidemode_core::diagnostics::Diagnostics;
use slidemode_core::differentiators::{
    BackwardDifference, FilteredDerivative, HomogeneousDifferentiator,
    HomogeneousDifferentiatorParams, HomogeneousGains, KalmanDifferentiator,
    KalmanDifferentiatorParams, LevantDifferentiator, LevantDifferentiatorParams,
    SavitzkyGolayDifferentiator, SavitzkyGolayParams, SuperTwistingDifferentiator,
};
use slidemode_core::discretization::Discretization;
use slidemode_core::observers::{
    DisturbanceEstimator, DisturbanceEstimatorParams, DisturbanceObserverInput,
    ExtendedStateObserver, ExtendedStateObserverParams, HighGainObserver, HighGainObserverParams,
    ObserverInput, PracticalFiniteTimeObserver, PracticalFiniteTimeObserverParams,
    SuperTwistingObserver, SuperTwistingObserverParams, ViscousModel,
};
use slidemode_core::{DiscreteBlock, Real};

/// A block under test: how to build it for any `Real`, and a deterministic input sequence.
trait Subject {
    type Block<T: Real>: DiscreteBlock<T, Output: Diagnostics>;
    const NAME: &'static str;
    /// f32/f64 agreement, relative to the output's scale. 1e-4 for smooth blocks (f32 has ~6e-8
    /// resolution; derivative blocks amplify rounding by 1/h); relay blocks whose sign decisions
    /// near zero may differ get the size of one relay step relative to the scale.
    const F32_TOLERANCE: f64 = 1e-4;
    /// Plus an absolute allowance: one increment of the block's relay (`h λ0 L`, `h k2`), by
    /// which a single sign decision taken differently near zero moves the top state.
    const RELAY_STEP: f64 = 0.0;
    /// Samples averaged before comparing f32 with f64 (1: every sample).
    const F32_WINDOW: usize = 1;
    /// The largest input scale at which outputs must stay finite (the blocks of issue 30 hold
    /// up to 1e300; the fuzzer checks every block for no panic at any scale).
    const FINITE_UP_TO: f64 = 1e12;
    /// Allowed |f64 − f32| for output field `field`.
    fn f32_allowance(_field: usize, scale: f64) -> f64 {
        Self::F32_TOLERANCE * scale + Self::RELAY_STEP
    }
    fn make<T: Real>() -> Self::Block<T>;
    /// Input at step k, scaled by `scale` (for the finite-in → finite-out sweep).
    fn input<T: Real>(k: usize, scale: f64) -> <Self::Block<T> as DiscreteBlock<T>>::Input;
}

/// A test signal with both signs and no exact zeros, so relays agree between f32 and f64.
fn wave(k: usize) -> f64 {
    let t = k as f64 * 1e-3;
    0.7 * (3.0 * t).sin() + 0.2 * (11.0 * t).cos() + 0.013
}

fn tracking<T: Real>(k: usize, scale: f64) -> TrackingInput<T> {
    TrackingInput {
        error: T::lit(scale * wave(k)),
        error_rate: T::lit(scale * wave(k + 37) * 3.0),
    }
}

fn run<T: Real, B: DiscreteBlock<T, Output: Diagnostics>>(
    block: &mut B,
    inputs: impl Iterator<Item = B::Input>,
) -> Vec<f64> {
    let width = <B::Output as Diagnostics>::FIELDS.len();
    let mut out = Vec::new();
    for input in inputs {
        let mut row = vec![0.0; width];
        block.step(input).write(&mut row);
        out.extend(row);
    }
    out
}

fn conforms<S: Subject>() {
    let n = 2000;
    let inputs64 = || (0..n).map(|k| S::input::<f64>(k, 1.0));
    // Two fresh runs are bit-identical.
    let a = run(&mut S::make::<f64>(), inputs64());
    let b = run(&mut S::make::<f64>(), inputs64());
    assert_eq!(a, b, "{}: two runs differ", S::NAME);
    // Reset restores the initial behaviour.
    let mut block = S::make::<f64>();
    run(&mut block, inputs64());
    block.reset();
    assert_eq!(
        run(&mut block, inputs64()),
        a,
        "{}: reset does not restore behaviour",
        S::NAME
    );
    // Checkpoint at n/2 and resume in a fresh block.
    let mut first = S::make::<f64>();
    run(&mut first, (0..n / 2).map(|k| S::input::<f64>(k, 1.0)));
    let checkpoint = first.state();
    let rest = run(&mut first, (n / 2..n).map(|k| S::input::<f64>(k, 1.0)));
    let mut resumed = S::make::<f64>();
    resumed.set_state(checkpoint);
    assert_eq!(
        resumed.state(),
        checkpoint,
        "{}: state does not round-trip",
        S::NAME
    );
    let again = run(&mut resumed, (n / 2..n).map(|k| S::input::<f64>(k, 1.0)));
    assert_eq!(rest, again, "{}: resumed run differs", S::NAME);
    // f32 agrees with f64 within the subject's tolerance, relative to the output's scale. Relay
    // blocks are compared on means over `F32_WINDOW` samples: their chattering is a sequence of
    // sign decisions that f32 and f64 take differently once |e| is below f32 resolution.
    let c = run(
        &mut S::make::<f32>(),
        (0..n).map(|k| S::input::<f32>(k, 1.0)),
    );
    let scale = a.iter().fold(1e-12_f64, |m, v| m.max(v.abs()));
    let width = a.len() / n;
    let window = S::F32_WINDOW;
    for start in (0..n - window + 1).step_by(window) {
        for field in 0..width {
            let mean = |v: &[f64]| {
                (start..start + window)
                    .map(|k| v[k * width + field])
                    .sum::<f64>()
                    / window as f64
            };
            let (x, y) = (mean(&a), mean(&c));
            assert!(
                (x - y).abs() <= S::f32_allowance(field, scale),
                "{}: f32/f64 differ at step {start}, field {field}: {x} vs {y}",
                S::NAME
            );
        }
    }
    // Finite in, finite out, across magnitudes.
    for scale in [0.0, 1e-300, 1e-30, 1e-6, 1e6, 1e12, S::FINITE_UP_TO] {
        let out = run(
            &mut S::make::<f64>(),
            (0..200).map(|k| S::input::<f64>(k, scale)),
        );
        assert!(
            out.iter().all(|v| v.is_finite()),
            "{}: non-finite output at scale {scale}",
            S::NAME
        );
    }
}

struct PidSubject;
impl Subject for PidSubject {
    type Block<T: Real> = Pid<T>;
    const NAME: &'static str = "Pid";
    fn make<T: Real>() -> Pid<T> {
        Pid::new(PidParams {
            kp: T::lit(3.0),
            ki: T::lit(1.5),
            kd: T::lit(0.4),
            output_limit: Some(T::lit(2.0)),
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> TrackingInput<T> {
        tracking(k, scale)
    }
}

struct SmcSubject<const LAYER: u8>;
impl<const LAYER: u8> Subject for SmcSubject<LAYER> {
    type Block<T: Real> = SlidingModeController<T>;
    const NAME: &'static str = "SlidingModeController";
    fn make<T: Real>() -> SlidingModeController<T> {
        let boundary_layer = match LAYER {
            0 => BoundaryLayer::None,
            1 => BoundaryLayer::Saturation { width: T::lit(0.1) },
            _ => BoundaryLayer::Tanh { width: T::lit(0.1) },
        };
        SlidingModeController::new(SlidingModeParams {
            gain: T::lit(5.0),
            surface_slope: T::lit(2.0),
            boundary_layer,
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> TrackingInput<T> {
        tracking(k, scale)
    }
}

struct TwistingSubject;
impl Subject for TwistingSubject {
    type Block<T: Real> = Twisting<T>;
    const NAME: &'static str = "Twisting";
    fn make<T: Real>() -> Twisting<T> {
        Twisting::new(TwistingParams {
            r1: T::lit(90.0),
            r2: T::lit(75.0),
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> TrackingInput<T> {
        tracking(k, scale)
    }
}

struct BackwardDifferenceSubject;
impl Subject for BackwardDifferenceSubject {
    type Block<T: Real> = BackwardDifference<T>;
    const NAME: &'static str = "BackwardDifference";
    fn make<T: Real>() -> BackwardDifference<T> {
        BackwardDifference::new(T::lit(1e-3)).unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> T {
        T::lit(scale * wave(k))
    }
}

/// A smooth signal for the differentiators (f = wave).
fn signal<T: Real>(k: usize, scale: f64) -> T {
    T::lit(scale * wave(k))
}

struct StdSubject<const IMPLICIT: bool>;
impl<const IMPLICIT: bool> Subject for StdSubject<IMPLICIT> {
    type Block<T: Real> = SuperTwistingDifferentiator<T>;
    const NAME: &'static str = "SuperTwistingDifferentiator";
    const F32_TOLERANCE: f64 = 1e-3;
    const RELAY_STEP: f64 = 1e-3 * 1.1 * 60.0;
    const F32_WINDOW: usize = 50;
    /// Field 4 is the relay value in \[−1, 1\]: see the observer's note.
    fn f32_allowance(field: usize, scale: f64) -> f64 {
        if field == 4 {
            0.25 * 2.0
        } else {
            Self::F32_TOLERANCE * scale + Self::RELAY_STEP
        }
    }
    fn make<T: Real>() -> SuperTwistingDifferentiator<T> {
        let d = if IMPLICIT {
            Discretization::ImplicitEuler
        } else {
            Discretization::ExplicitEuler
        };
        SuperTwistingDifferentiator::from_lipschitz(T::lit(60.0), T::lit(1e-3), d, [T::zero(); 2])
            .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> T {
        signal(k, scale)
    }
}

struct LevantSubject<const ORDER: usize, const TAYLOR: bool>;
impl<const ORDER: usize, const TAYLOR: bool> Subject for LevantSubject<ORDER, TAYLOR> {
    type Block<T: Real> = LevantDifferentiator<T>;
    const NAME: &'static str = "LevantDifferentiator";
    const F32_TOLERANCE: f64 = 1e-3;
    /// A few relay increments `h λ0 L`: near convergence f32 and f64 take some sign decisions
    /// differently.
    const RELAY_STEP: f64 = 1e-3 * 1.1 * 600.0;
    const F32_WINDOW: usize = 50;
    /// f32 rounds the samples by ε32 |f| ≈ 6e-8 · 0.71; the differentiator turns that into an
    /// error of Levant's noise law `L^(i/(n+1)) ε^((n+1−i)/(n+1))` in `z_i` (field 0 is z0 − f,
    /// field i + 1 is z_i).
    fn f32_allowance(field: usize, scale: f64) -> f64 {
        Self::F32_TOLERANCE * scale + Self::RELAY_STEP + noise_law_allowance(ORDER, field)
    }
    fn make<T: Real>() -> LevantDifferentiator<T> {
        let discretization = if TAYLOR {
            Discretization::TaylorAugmented
        } else {
            Discretization::ExplicitEuler
        };
        LevantDifferentiator::new(LevantDifferentiatorParams {
            order: ORDER,
            lipschitz: T::lit(600.0),
            lambdas: None,
            sample_time: T::lit(1e-3),
            discretization,
            initial_state: [T::zero(); 6],
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> T {
        slow_sine(k, scale)
    }
}

/// Four times Levant's noise law `L^(i/(n+1)) ε^((n+1−i)/(n+1))` for `L = 600` and ε the f32
/// rounding of the samples (ε32 |f| ≈ 6e-8 · 0.71), in field `field` of a differentiator of
/// order `order` (field 0 is z0 − f, field i + 1 is z_i).
fn noise_law_allowance(order: usize, field: usize) -> f64 {
    let i = if field == 0 || field > order + 1 {
        0
    } else {
        field - 1
    };
    let (n1, eps) = ((order + 1) as f64, f32::EPSILON as f64 * 0.713);
    4.0 * 600.0_f64.powf(i as f64 / n1) * eps.powf((n1 - i as f64) / n1)
}

/// f = 0.7 sin 3t + 0.013 sampled at 1 ms: |f^(k)| ≤ 0.7 · 3^k, so |f^(6)| ≤ 510 ≤ L = 600 for
/// every order the differentiators' subjects use.
fn slow_sine<T: Real>(k: usize, scale: f64) -> T {
    T::lit(scale * (0.7 * (3e-3 * k as f64).sin() + 0.013))
}

struct FilteredDerivativeSubject;
impl Subject for FilteredDerivativeSubject {
    type Block<T: Real> = FilteredDerivative<T>;
    const NAME: &'static str = "FilteredDerivative";
    fn make<T: Real>() -> FilteredDerivative<T> {
        FilteredDerivative::new(T::lit(0.02), T::lit(1e-3), T::zero()).unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> T {
        signal(k, scale)
    }
}

struct StoSubject;
impl Subject for StoSubject {
    type Block<T: Real> = SuperTwistingObserver<T, ViscousModel<T>>;
    const NAME: &'static str = "SuperTwistingObserver";
    const F32_TOLERANCE: f64 = 1e-3;
    const RELAY_STEP: f64 = 1e-3 * 60.0;
    const F32_WINDOW: usize = 50;
    /// Field 4 is the relay `−a2 sign(e1)` itself: up to a quarter of the decisions in a window
    /// may differ once |e1| is below f32 resolution.
    fn f32_allowance(field: usize, scale: f64) -> f64 {
        if field == 4 {
            0.25 * 2.0 * 60.0
        } else {
            Self::F32_TOLERANCE * scale + Self::RELAY_STEP
        }
    }
    fn make<T: Real>() -> SuperTwistingObserver<T, ViscousModel<T>> {
        SuperTwistingObserver::new(
            SuperTwistingObserverParams {
                a1: T::lit(20.0),
                a2: T::lit(60.0),
                sample_time: T::lit(1e-3),
                discretization: Discretization::ExplicitEuler,
                initial_state: [T::zero(); 2],
            },
            ViscousModel {
                damping: T::lit(0.1),
                input_gain: T::lit(5.4),
            },
        )
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> ObserverInput<T> {
        ObserverInput {
            time: T::lit(k as f64 * 1e-3),
            measured: signal(k, scale),
            input: signal(k + 11, scale),
        }
    }
}

struct EsoSubject;
impl Subject for EsoSubject {
    type Block<T: Real> = ExtendedStateObserver<T>;
    const NAME: &'static str = "ExtendedStateObserver";
    fn make<T: Real>() -> ExtendedStateObserver<T> {
        ExtendedStateObserver::new(ExtendedStateObserverParams {
            bandwidth: T::lit(150.0),
            sample_time: T::lit(1e-3),
            initial_state: [T::zero(); 2],
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> DisturbanceObserverInput<T> {
        DisturbanceObserverInput {
            measured: signal(k, scale),
            known: signal(k + 5, scale),
        }
    }
}

struct PftoSubject;
impl Subject for PftoSubject {
    type Block<T: Real> = PracticalFiniteTimeObserver<T>;
    const NAME: &'static str = "PracticalFiniteTimeObserver";
    const F32_TOLERANCE: f64 = 1e-3;
    fn make<T: Real>() -> PracticalFiniteTimeObserver<T> {
        PracticalFiniteTimeObserver::new(PracticalFiniteTimeObserverParams {
            kf1: T::lit(100.0),
            kf2: T::lit(50.0),
            r: T::lit(3.0),
            omega1: T::lit(110.0),
            omega2: T::lit(225.0),
            sample_time: T::lit(1e-3),
            initial_state: [T::zero(); 2],
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> DisturbanceObserverInput<T> {
        DisturbanceObserverInput {
            measured: signal(k, scale),
            known: signal(k + 5, scale),
        }
    }
}

struct StaSubject<const IMPLICIT: bool>;
impl<const IMPLICIT: bool> Subject for StaSubject<IMPLICIT> {
    type Block<T: Real> = SuperTwistingController<T>;
    const NAME: &'static str = "SuperTwistingController";
    const F32_TOLERANCE: f64 = 1e-3;
    const RELAY_STEP: f64 = 1e-3 * 1.1 * 10.0;
    const F32_WINDOW: usize = 50;
    /// Field 4 is the relay value in \[−1, 1\]: see the observer's note.
    fn f32_allowance(field: usize, scale: f64) -> f64 {
        if field == 4 {
            0.5
        } else {
            Self::F32_TOLERANCE * scale + Self::RELAY_STEP
        }
    }
    fn make<T: Real>() -> SuperTwistingController<T> {
        let d = if IMPLICIT {
            Discretization::ImplicitEuler
        } else {
            Discretization::ExplicitEuler
        };
        let surface = SlidingSurface {
            error_gain: T::lit(2.0),
            rate_gain: T::one(),
        };
        SuperTwistingController::new(
            SuperTwistingControllerParams::from_bound(T::lit(10.0), surface, T::lit(1e-3), d)
                .unwrap(),
        )
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> TrackingInput<T> {
        tracking(k, scale)
    }
}

struct AstwSubject;
impl Subject for AstwSubject {
    type Block<T: Real> = AdaptiveSuperTwisting<T>;
    const NAME: &'static str = "AdaptiveSuperTwisting";
    const F32_TOLERANCE: f64 = 1e-3;
    fn make<T: Real>() -> AdaptiveSuperTwisting<T> {
        AdaptiveSuperTwisting::new(AdaptiveSuperTwistingParams::shtessel2012(
            T::lit(1e-3),
            SlidingSurface::error(),
        ))
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> TrackingInput<T> {
        tracking(k, scale)
    }
}

struct AdaptiveTwistingSubject<const DIFFERENCE: bool>;
impl<const DIFFERENCE: bool> Subject for AdaptiveTwistingSubject<DIFFERENCE> {
    type Block<T: Real> = AdaptiveTwisting<T>;
    const NAME: &'static str = "AdaptiveTwisting";
    const F32_TOLERANCE: f64 = 1e-3;
    fn make<T: Real>() -> AdaptiveTwisting<T> {
        let rate_sign = if DIFFERENCE {
            RateSignSource::Difference
        } else {
            RateSignSource::Rate
        };
        AdaptiveTwisting::new(AdaptiveTwistingParams {
            rate_sign,
            ..AdaptiveTwistingParams::taleb2013(T::lit(1e-3))
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> TrackingInput<T> {
        tracking(k, scale)
    }
}

struct SlidingPdSubject;
impl Subject for SlidingPdSubject {
    type Block<T: Real> = SlidingPd<T>;
    const NAME: &'static str = "SlidingPd";
    fn make<T: Real>() -> SlidingPd<T> {
        SlidingPd::new(SlidingPdParams {
            kp: T::lit(60.0),
            kd: T::lit(49.0),
            k_sign: T::lit(20.0),
            surface: SlidingSurface::error(),
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> TrackingInput<T> {
        tracking(k, scale)
    }
}

struct PdEstimatorSubject;
impl Subject for PdEstimatorSubject {
    type Block<T: Real> = PdUncertaintyEstimator<T>;
    const NAME: &'static str = "PdUncertaintyEstimator";
    const F32_TOLERANCE: f64 = 1e-3;
    fn make<T: Real>() -> PdUncertaintyEstimator<T> {
        PdUncertaintyEstimator::new(PdUncertaintyEstimatorParams::aguilar2012_simulation(
            T::lit(1e-5),
        ))
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> ReferenceTrackingInput<T> {
        let t = tracking::<T>(k, scale);
        ReferenceTrackingInput {
            error: t.error * T::lit(1e-2),
            error_rate: t.error_rate * T::lit(1e-2),
            reference_rate: T::lit(0.5 * scale),
            reference_acceleration: T::lit(-0.1 * scale),
        }
    }
}

/// The composable SMC: each surface once, each reaching law in both discrete forms.
struct ComposedSmcSubject<const I: usize>;
impl<const I: usize> ComposedSmcSubject<I> {
    fn combination<T: Real>() -> (Surface<T>, Reaching<T>, Discretization) {
        let l = T::lit;
        let surfaces = [
            Surface::Linear { lambda: l(2.0) },
            Surface::Integral {
                lambda: l(2.0),
                kp: l(4.0),
                kd: l(4.0),
            },
            Surface::Terminal {
                beta: l(1.0),
                gamma: l(0.6),
                e_min: l(1e-6),
            },
            Surface::NonsingularTerminal {
                beta: l(2.0),
                gamma: l(5.0 / 3.0),
            },
            Surface::FastTerminal {
                alpha: l(1.0),
                beta: l(1.0),
                gamma: l(0.5),
                e_min: l(1e-6),
            },
            Surface::IntegralTerminal {
                k1: l(1.0),
                k2: l(1.0),
                a2: l(0.5),
            },
            Surface::Pid {
                kp: l(3.0),
                ki: l(2.0),
                start_on_surface: true,
                freeze_above: T::infinity(),
            },
            Surface::Global {
                lambda: l(2.0),
                decay: l(5.0),
            },
            Surface::PredefinedTime {
                settling_time: l(1.0),
                p: l(0.5),
                e_min: l(1e-6),
                exp_cap: l(20.0),
            },
        ];
        let reaching = [
            Reaching::ConstantRate { gain: l(2.0) },
            Reaching::Exponential {
                gain: l(2.0),
                rate: l(5.0),
            },
            Reaching::PowerRate {
                gain: l(2.0),
                exponent: l(0.5),
            },
            Reaching::Saturation {
                gain: l(2.0),
                width: l(0.1),
            },
            Reaching::SuperTwisting {
                k1: l(1.5),
                k2: l(1.1),
            },
        ];
        let d = if I % 2 == 0 {
            Discretization::ExplicitEuler
        } else {
            Discretization::ImplicitEuler
        };
        (surfaces[I % 9], reaching[I % 5], d)
    }
}
impl<const I: usize> Subject for ComposedSmcSubject<I> {
    type Block<T: Real> = Smc<T>;
    const NAME: &'static str = "Smc";
    const F32_TOLERANCE: f64 = 1e-3;
    // One relay decision taken differently near σ = 0 moves u by 2ε.
    const RELAY_STEP: f64 = 4.0;
    fn make<T: Real>() -> Smc<T> {
        let (surface, reaching, discretization) = Self::combination::<T>();
        Smc::new(SmcParams {
            surface,
            reaching,
            equivalent_control: true,
            sample_time: T::lit(1e-3),
            discretization,
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> ReferenceTrackingInput<T> {
        let t = tracking::<T>(k, scale);
        ReferenceTrackingInput {
            error: t.error,
            error_rate: t.error_rate,
            reference_rate: T::lit(0.5 * scale),
            reference_acceleration: T::lit(-0.1 * scale),
        }
    }
}

/// H1/H2 at r = 2 on (e, ė).
struct HosmSubject<const NESTED: bool>;
impl Subject for HosmSubject<false> {
    type Block<T: Real> = QuasiContinuous<T>;
    const NAME: &'static str = "QuasiContinuous";
    fn make<T: Real>() -> QuasiContinuous<T> {
        QuasiContinuous::new(QuasiContinuousParams {
            order: 2,
            alpha: T::lit(3.0),
            betas: default_betas(2),
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> SigmaDerivatives<T> {
        let t = tracking::<T>(k, scale);
        SigmaDerivatives {
            values: [t.error, t.error_rate, T::zero(), T::zero()],
        }
    }
}
impl Subject for HosmSubject<true> {
    type Block<T: Real> = Nested<T>;
    const NAME: &'static str = "Nested";
    const RELAY_STEP: f64 = 6.0;
    fn make<T: Real>() -> Nested<T> {
        Nested::new(NestedParams {
            order: 2,
            alpha: T::lit(3.0),
            betas: default_betas(2),
            q: T::lit(2.0),
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> SigmaDerivatives<T> {
        HosmSubject::<false>::input(k, scale)
    }
}

/// H3 in both variants and both sampled forms.
struct FixedTimeSubject<const UNIFORM: bool>;
impl<const UNIFORM: bool> Subject for FixedTimeSubject<UNIFORM> {
    type Block<T: Real> = FixedTime<T>;
    const NAME: &'static str = "FixedTime";
    const F32_TOLERANCE: f64 = 1e-3;
    const RELAY_STEP: f64 = 2.0;
    fn make<T: Real>() -> FixedTime<T> {
        let l = T::lit;
        let (law, discretization) = if UNIFORM {
            (
                Reaching::UniformSuperTwisting {
                    k1: l(1.5),
                    k2: l(2.2),
                    mu: l(0.5),
                },
                Discretization::ExplicitEuler,
            )
        } else {
            (
                Reaching::FixedTime {
                    k1: l(1.0),
                    k2: l(1.0),
                    p: l(0.5),
                    q: l(1.5),
                    gain: l(0.5),
                },
                Discretization::ImplicitEuler,
            )
        };
        FixedTime::new(FixedTimeParams {
            law,
            surface: SlidingSurface {
                error_gain: l(2.0),
                rate_gain: l(1.0),
            },
            sample_time: l(1e-3),
            discretization,
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> TrackingInput<T> {
        tracking(k, scale)
    }
}

/// H4, H5, H6.
struct DiscreteReachingSubject;
impl Subject for DiscreteReachingSubject {
    type Block<T: Real> = DiscreteReaching<T>;
    const NAME: &'static str = "DiscreteReaching";
    const F32_TOLERANCE: f64 = 1e-3;
    const RELAY_STEP: f64 = 2.0;
    fn make<T: Real>() -> DiscreteReaching<T> {
        DiscreteReaching::new(DiscreteReachingParams {
            q: T::lit(10.0),
            epsilon: T::lit(1.0),
            lambda: T::lit(2.0),
            sample_time: T::lit(1e-2),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> ReferenceTrackingInput<T> {
        ComposedSmcSubject::<0>::input(k, scale)
    }
}
struct DynamicSmcSubject;
impl Subject for DynamicSmcSubject {
    type Block<T: Real> = DynamicSmc<T>;
    const NAME: &'static str = "DynamicSmc";
    const F32_TOLERANCE: f64 = 1e-3;
    const RELAY_STEP: f64 = 1e-2;
    fn make<T: Real>() -> DynamicSmc<T> {
        DynamicSmc::new(DynamicSmcParams {
            lambda: T::lit(1.0),
            w: T::lit(2.0),
            sample_time: T::lit(1e-3),
            discretization: Discretization::ImplicitEuler,
            initial_input: T::zero(),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> ReferenceTrackingInput<T> {
        ComposedSmcSubject::<0>::input(k, scale)
    }
}
struct LqrSubject;
impl Subject for LqrSubject {
    type Block<T: Real> = Lqr<T>;
    const NAME: &'static str = "Lqr";
    fn make<T: Real>() -> Lqr<T> {
        Lqr::new(LqrParams {
            q_error: T::lit(4.0),
            q_rate: T::lit(1.0),
            r: T::lit(0.5),
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> ReferenceTrackingInput<T> {
        ComposedSmcSubject::<0>::input(k, scale)
    }
}

/// O2 in its Tustin form.
struct HighGainSubject;
impl Subject for HighGainSubject {
    type Block<T: Real> = HighGainObserver<T>;
    const NAME: &'static str = "HighGainObserver";
    const F32_TOLERANCE: f64 = 1e-3;
    fn make<T: Real>() -> HighGainObserver<T> {
        HighGainObserver::new(HighGainObserverParams {
            epsilon: T::lit(0.01),
            alpha: [T::lit(2.0), T::lit(1.0)],
            input_gain: T::lit(0.5),
            estimate_limit: T::lit(50.0),
            sample_time: T::lit(1e-3),
            initial_state: [T::zero(), T::zero()],
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> ObserverInput<T> {
        let t = tracking::<T>(k, scale);
        ObserverInput {
            time: T::lit(k as f64 * 1e-3),
            measured: t.error,
            input: t.error_rate,
        }
    }
}

/// S10 on a crane-like model (b1 > 0 > b2).
struct HierarchicalSubject;
impl Subject for HierarchicalSubject {
    type Block<T: Real> = Hierarchical<T>;
    const NAME: &'static str = "Hierarchical";
    const F32_TOLERANCE: f64 = 1e-3;
    const RELAY_STEP: f64 = 2.0;
    fn make<T: Real>() -> Hierarchical<T> {
        Hierarchical::new(HierarchicalParams {
            variant: Default::default(),
            c1: T::lit(1.0),
            c2: T::lit(12.0),
            alpha: T::lit(-3.0),
            kappa: T::lit(2.0),
            eta: T::lit(0.5),
            denominator_floor: T::lit(1e-9),
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> HierarchicalInput<T> {
        let a = tracking::<T>(k, scale);
        let b = tracking::<T>(k + 500, scale);
        HierarchicalInput {
            x: [a.error, a.error_rate, b.error, b.error_rate],
            f: [T::lit(0.3 * scale), T::lit(-0.2 * scale)],
            b: [T::lit(0.5), T::lit(-0.4)],
        }
    }
}

/// O1, exact-exponential sampled form.
struct DisturbanceEstimatorSubject;
impl Subject for DisturbanceEstimatorSubject {
    type Block<T: Real> = DisturbanceEstimator<T, ViscousModel<T>>;
    const NAME: &'static str = "DisturbanceEstimator";
    fn make<T: Real>() -> DisturbanceEstimator<T, ViscousModel<T>> {
        DisturbanceEstimator::new(
            DisturbanceEstimatorParams {
                bandwidth: T::lit(20.0),
                sample_time: T::lit(1e-3),
                initial_state: T::zero(),
            },
            ViscousModel {
                damping: T::lit(0.1),
                input_gain: T::lit(2.0),
            },
        )
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> ObserverInput<T> {
        HighGainSubject::input(k, scale)
    }
}

/// Calls `$f::<S>()` for every block under test: adding a block = one line here.
macro_rules! every_subject {
    ($f:ident) => {
        $f::<StaSubject<false>>();
        $f::<StaSubject<true>>();
        $f::<AstwSubject>();
        $f::<AdaptiveTwistingSubject<false>>();
        $f::<AdaptiveTwistingSubject<true>>();
        $f::<SlidingPdSubject>();
        $f::<PdEstimatorSubject>();
        $f::<StdSubject<false>>();
        $f::<StdSubject<true>>();
        $f::<LevantSubject<1, false>>();
        $f::<LevantSubject<3, false>>();
        $f::<LevantSubject<2, true>>();
        $f::<LevantSubject<5, true>>();
        $f::<FilteredDerivativeSubject>();
        $f::<StoSubject>();
        $f::<EsoSubject>();
        $f::<PftoSubject>();
        $f::<PidSubject>();
        $f::<SmcSubject<0>>();
        $f::<SmcSubject<1>>();
        $f::<SmcSubject<2>>();
        $f::<TwistingSubject>();
        $f::<BackwardDifferenceSubject>();
        $f::<ComposedSmcSubject<0>>();
        $f::<ComposedSmcSubject<1>>();
        $f::<ComposedSmcSubject<2>>();
        $f::<ComposedSmcSubject<3>>();
        $f::<ComposedSmcSubject<4>>();
        $f::<ComposedSmcSubject<5>>();
        $f::<ComposedSmcSubject<6>>();
        $f::<ComposedSmcSubject<7>>();
        $f::<ComposedSmcSubject<8>>();
        $f::<ComposedSmcSubject<9>>();
        $f::<HosmSubject<false>>();
        $f::<HosmSubject<true>>();
        $f::<FixedTimeSubject<false>>();
        $f::<FixedTimeSubject<true>>();
        $f::<DiscreteReachingSubject>();
        $f::<DynamicSmcSubject>();
        $f::<LqrSubject>();
        $f::<HighGainSubject>();
        $f::<HierarchicalSubject>();
        $f::<DisturbanceEstimatorSubject>();
        $f::<HomogeneousSubject<0>>();
        $f::<HomogeneousSubject<1>>();
        $f::<HomogeneousSubject<2>>();
        $f::<HomogeneousSubject<3>>();
        $f::<HomogeneousSubject<4>>();
        $f::<SavitzkyGolaySubject>();
        $f::<KalmanSubject>();
    };
}

/// The homogeneous family in five configurations: (order, filter order, degree, gains,
/// discretization).
struct HomogeneousSubject<const CASE: usize>;
impl<const CASE: usize> HomogeneousSubject<CASE> {
    fn config<T: Real>() -> (usize, usize, f64, HomogeneousGains<T>, Discretization) {
        let levant = HomogeneousGains::Levant {
            lipschitz: T::lit(600.0),
            lambdas: None,
        };
        let eigen = HomogeneousGains::Eigenvalue { r: T::lit(10.0) };
        match CASE {
            0 => (3, 0, -0.5, levant, Discretization::TaylorAugmented),
            1 => (2, 2, -1.0, levant, Discretization::TaylorAugmented),
            2 => (2, 0, -1.0, levant, Discretization::ImplicitEuler),
            3 => (3, 1, -0.25, eigen, Discretization::Exact),
            _ => (2, 0, 0.0, eigen, Discretization::ExplicitEuler),
        }
    }
}
impl<const CASE: usize> Subject for HomogeneousSubject<CASE> {
    type Block<T: Real> = HomogeneousDifferentiator<T>;
    const NAME: &'static str = "HomogeneousDifferentiator";
    const F32_TOLERANCE: f64 = 1e-3;
    /// A few relay increments `h λ̃_0 L` (the configurations with d = −1).
    const RELAY_STEP: f64 = 1e-3 * 1.1 * 600.0;
    const F32_WINDOW: usize = 50;
    const FINITE_UP_TO: f64 = 1e300;
    /// As Levant's: f32's rounding of the samples, ε32 |f|, reaches z_i by the noise law.
    fn f32_allowance(field: usize, scale: f64) -> f64 {
        let order = Self::config::<f64>().0;
        Self::F32_TOLERANCE * scale + Self::RELAY_STEP + noise_law_allowance(order, field)
    }
    fn make<T: Real>() -> HomogeneousDifferentiator<T> {
        let (order, filter_order, degree, gains, discretization) = Self::config::<T>();
        HomogeneousDifferentiator::new(HomogeneousDifferentiatorParams {
            order,
            filter_order,
            degree: T::lit(degree),
            gains,
            sample_time: T::lit(1e-3),
            discretization,
            initial_state: [T::zero(); 8],
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> T {
        slow_sine(k, scale)
    }
}

struct SavitzkyGolaySubject;
impl Subject for SavitzkyGolaySubject {
    type Block<T: Real> = SavitzkyGolayDifferentiator<T>;
    const NAME: &'static str = "SavitzkyGolayDifferentiator";
    /// f32 rounds the samples by ε32 |f| ≈ 4e-8 and the second derivative's weights (of
    /// size 1/(h·(M−1)/2)² ≈ 4e3 each, 31 of them) amplify it: 1e-2 of the output's scale.
    const F32_TOLERANCE: f64 = 1e-2;
    const FINITE_UP_TO: f64 = 1e300;
    fn make<T: Real>() -> SavitzkyGolayDifferentiator<T> {
        SavitzkyGolayDifferentiator::new(SavitzkyGolayParams {
            window: 31,
            degree: 3,
            order: 2,
            lag: 0,
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> T {
        signal(k, scale)
    }
}

struct KalmanSubject;
impl Subject for KalmanSubject {
    type Block<T: Real> = KalmanDifferentiator<T>;
    const NAME: &'static str = "KalmanDifferentiator";
    const F32_TOLERANCE: f64 = 1e-3;
    const FINITE_UP_TO: f64 = 1e300;
    fn make<T: Real>() -> KalmanDifferentiator<T> {
        KalmanDifferentiator::new(KalmanDifferentiatorParams {
            order: 2,
            process_noise: T::lit(1e3),
            measurement_noise: T::lit(1e-6),
            initial_variance: T::lit(1e2),
            sample_time: T::lit(1e-3),
        })
        .unwrap()
    }
    fn input<T: Real>(k: usize, scale: f64) -> T {
        signal(k, scale)
    }
}

#[test]
fn every_block_conforms() {
    every_subject!(conforms);
}

/// A small deterministic generator (SplitMix64) for the fuzzer's inputs.
struct Mix(u64);
impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// A scale for one input: log-uniform over 1e-300..1e300 with either sign, or 0, or
    /// NaN or ±inf (one step in eight).
    fn scale(&mut self) -> f64 {
        match self.next() % 16 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 0.0,
            _ => {
                let e = (self.next() % 601) as i32 - 300;
                let sign = if self.next() % 2 == 0 { 1.0 } else { -1.0 };
                sign * 10f64.powi(e) * (1.0 + (self.next() % 1000) as f64 / 1000.0)
            }
        }
    }
}

/// Block fuzzing: arbitrary finite and non-finite inputs never panic; a non-finite input may
/// poison the state (the documented behaviour: NaN in, NaN out, which the simulator reports as
/// a divergence), and `reset` always recovers the fresh behaviour exactly.
fn fuzz<S: Subject>() {
    let sequences: u64 = std::env::var("SLIDEMODE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .map_or(40, |n: u64| (n / 20).max(1));
    let seed: u64 = std::env::var("SLIDEMODE_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    let mut rng = Mix(seed ^ (S::NAME.len() as u64 * 0x1234_5678));
    let fresh = run(
        &mut S::make::<f64>(),
        (0..100).map(|k| S::input::<f64>(k, 1.0)),
    );
    for sequence in 0..sequences {
        let inputs: Vec<_> = (0..50)
            .map(|_| {
                let k = (rng.next() % 100_000) as usize;
                S::input::<f64>(k, rng.scale())
            })
            .collect();
        let mut block = S::make::<f64>();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run(&mut block, inputs.iter().copied());
        }));
        assert!(
            outcome.is_ok(),
            "{}: panicked on fuzz sequence {sequence}",
            S::NAME
        );
        block.reset();
        let again = run(&mut block, (0..100).map(|k| S::input::<f64>(k, 1.0)));
        assert_eq!(
            again,
            fresh,
            "{}: reset does not recover after sequence {sequence}",
            S::NAME
        );
    }
}

#[test]
fn fuzz_every_block() {
    every_subject!(fuzz);
}
