//! The conformance suite every discrete block runs: reset restores behaviour, two runs are
//! bit-identical, the state round-trips (checkpoint and resume), f32 and f64 agree within a
//! stated tolerance, and finite inputs give finite outputs.
//!
//! Adding a block = one `impl Subject` and one line in `every_block_conforms`.

use slidemode_core::controllers::{
    BoundaryLayer, Pid, PidParams, SlidingModeController, SlidingModeParams, TrackingInput,
    Twisting, TwistingParams,
};
use slidemode_core::diagnostics::Diagnostics;
use slidemode_core::differentiators::BackwardDifference;
use slidemode_core::{DiscreteBlock, Real};

/// A block under test: how to build it for any `Real`, and a deterministic input sequence.
trait Subject {
    type Block<T: Real>: DiscreteBlock<T, Output: Diagnostics>;
    const NAME: &'static str;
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
    // f32 agrees with f64: relative 1e-4 of the output's scale (f32 has ~6e-8 resolution;
    // the derivative blocks amplify rounding by 1/h).
    let c = run(
        &mut S::make::<f32>(),
        (0..n).map(|k| S::input::<f32>(k, 1.0)),
    );
    let scale = a.iter().fold(1e-12_f64, |m, v| m.max(v.abs()));
    for (i, (x, y)) in a.iter().zip(&c).enumerate() {
        assert!(
            (x - y).abs() <= 1e-4 * scale,
            "{}: f32/f64 differ at {i}: {x} vs {y}",
            S::NAME
        );
    }
    // Finite in, finite out, across magnitudes.
    for scale in [0.0, 1e-30, 1e-6, 1e6, 1e12] {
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

#[test]
fn every_block_conforms() {
    conforms::<PidSubject>();
    conforms::<SmcSubject<0>>();
    conforms::<SmcSubject<1>>();
    conforms::<SmcSubject<2>>();
    conforms::<TwistingSubject>();
    conforms::<BackwardDifferenceSubject>();
}
