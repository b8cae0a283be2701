//! One block per probe, for docs/embedded.md's table (`scripts/firmware --measure`): each probe
//! `probe_NAME_init()` builds its block into a static of its own and returns the block's size in
//! bytes (its RAM); `probe_NAME_step(e, de)` steps it once on `(e, ė)` in the probe's number
//! type (the differentiators read `e`) and returns its main output. A firmware that calls one probe links only that block
//! (`--gc-sections`), so its flash minus the probe-less firmware's is the block's.

use core::mem::{size_of, MaybeUninit};

use slidemode_core::controllers::smc::{Reaching, Smc, SmcParams, Surface};
use slidemode_core::controllers::{
    BoundaryLayer, Pid, PidParams, ReferenceTrackingInput, SlidingModeController,
    SlidingModeParams, SlidingSurface, SuperTwistingController, SuperTwistingControllerParams,
    TrackingInput, Twisting, TwistingParams,
};
use slidemode_core::differentiators::{
    BackwardDifference, LevantDifferentiator, LevantDifferentiatorParams,
    SuperTwistingDifferentiator, SuperTwistingDifferentiatorParams,
};
use slidemode_core::discretization::Discretization;
use slidemode_core::{DiscreteBlock, Real};

// `$run` names the block's output field; `Real::as_f64` is not needed.

const H: f64 = 1e-3;

fn tracking<T: Real>(e: T, de: T) -> TrackingInput<T> {
    TrackingInput {
        error: e,
        error_rate: de,
    }
}

macro_rules! probe {
    ($init:ident, $step:ident, $t:ty, $block:ty, $make:expr, |$b:ident, $e:ident, $de:ident| $run:expr) => {
        #[no_mangle]
        pub extern "C" fn $init() -> u32 {
            static mut BLOCK: MaybeUninit<$block> = MaybeUninit::uninit();
            let block: $block = match $make {
                Ok(b) => b,
                Err(_) => return 0,
            };
            // SAFETY: one thread; the probe's own static.
            unsafe { (*core::ptr::addr_of_mut!(BLOCK)).write(block) };
            #[no_mangle]
            #[inline(never)]
            pub extern "C" fn $step($e: $t, $de: $t) -> $t {
                // SAFETY: written by the init above before any step.
                let $b = unsafe { (*core::ptr::addr_of_mut!(BLOCK)).assume_init_mut() };
                $run
            }
            size_of::<$block>() as u32
        }
    };
}

macro_rules! probes_for {
    ($t:ty, $suffix:ident) => {
        paste_probes!($t, $suffix);
    };
}

/// The probes of one number type (names end in `_f64` / `_f32`).
macro_rules! paste_probes {
    ($t:ty, f64) => {
        all_probes!($t,
            probe_pid_f64_init, probe_pid_f64_step,
            probe_twisting_f64_init, probe_twisting_f64_step,
            probe_super_twisting_f64_init, probe_super_twisting_f64_step,
            probe_super_twisting_implicit_f64_init, probe_super_twisting_implicit_f64_step,
            probe_sliding_mode_f64_init, probe_sliding_mode_f64_step,
            probe_smc_f64_init, probe_smc_f64_step,
            probe_backward_difference_f64_init, probe_backward_difference_f64_step,
            probe_super_twisting_differentiator_f64_init, probe_super_twisting_differentiator_f64_step,
            probe_levant1_f64_init, probe_levant1_f64_step,
            probe_levant2_f64_init, probe_levant2_f64_step,
            probe_levant2_taylor_f64_init, probe_levant2_taylor_f64_step,
            probe_levant3_f64_init, probe_levant3_f64_step);
    };
    ($t:ty, f32) => {
        all_probes!($t,
            probe_pid_f32_init, probe_pid_f32_step,
            probe_twisting_f32_init, probe_twisting_f32_step,
            probe_super_twisting_f32_init, probe_super_twisting_f32_step,
            probe_super_twisting_implicit_f32_init, probe_super_twisting_implicit_f32_step,
            probe_sliding_mode_f32_init, probe_sliding_mode_f32_step,
            probe_smc_f32_init, probe_smc_f32_step,
            probe_backward_difference_f32_init, probe_backward_difference_f32_step,
            probe_super_twisting_differentiator_f32_init, probe_super_twisting_differentiator_f32_step,
            probe_levant1_f32_init, probe_levant1_f32_step,
            probe_levant2_f32_init, probe_levant2_f32_step,
            probe_levant2_taylor_f32_init, probe_levant2_taylor_f32_step,
            probe_levant3_f32_init, probe_levant3_f32_step);
    };
}

macro_rules! all_probes {
    ($t:ty,
     $pid_i:ident, $pid_s:ident, $tw_i:ident, $tw_s:ident, $st_i:ident, $st_s:ident,
     $sti_i:ident, $sti_s:ident, $sm_i:ident, $sm_s:ident, $smc_i:ident, $smc_s:ident,
     $bd_i:ident, $bd_s:ident, $std_i:ident, $std_s:ident, $l1_i:ident, $l1_s:ident,
     $l2_i:ident, $l2_s:ident, $l2t_i:ident, $l2t_s:ident, $l3_i:ident, $l3_s:ident) => {
        probe!($pid_i, $pid_s, $t, Pid<$t>,
            Pid::new(PidParams { kp: <$t>::lit(110.0), ki: <$t>::lit(4.0), kd: <$t>::lit(85.0), output_limit: Some(<$t>::lit(50.0)), sample_time: <$t>::lit(H) }),
            |b, e, de| b.step(tracking(e, de)).u);
        probe!($tw_i, $tw_s, $t, Twisting<$t>,
            Twisting::new(TwistingParams { r1: <$t>::lit(3.0), r2: <$t>::lit(1.5), sample_time: <$t>::lit(H) }),
            |b, e, de| b.step(tracking(e, de)).u);
        probe!($st_i, $st_s, $t, SuperTwistingController<$t>,
            SuperTwistingController::new(SuperTwistingControllerParams { k1: <$t>::lit(30.0), k2: <$t>::lit(220.0),
                surface: SlidingSurface { error_gain: <$t>::lit(5.0), rate_gain: <$t>::lit(1.0) }, sample_time: <$t>::lit(H),
                discretization: Discretization::ExplicitEuler, initial_integral: <$t>::lit(0.0) }),
            |b, e, de| b.step(tracking(e, de)).u);
        probe!($sti_i, $sti_s, $t, SuperTwistingController<$t>,
            SuperTwistingController::new(SuperTwistingControllerParams { k1: <$t>::lit(30.0), k2: <$t>::lit(220.0),
                surface: SlidingSurface { error_gain: <$t>::lit(5.0), rate_gain: <$t>::lit(1.0) }, sample_time: <$t>::lit(H),
                discretization: Discretization::ImplicitEuler, initial_integral: <$t>::lit(0.0) }),
            |b, e, de| b.step(tracking(e, de)).u);
        probe!($sm_i, $sm_s, $t, SlidingModeController<$t>,
            SlidingModeController::new(SlidingModeParams { gain: <$t>::lit(5.0), surface_slope: <$t>::lit(2.0),
                boundary_layer: BoundaryLayer::Tanh { width: <$t>::lit(0.05) }, sample_time: <$t>::lit(H) }),
            |b, e, de| b.step(tracking(e, de)).u);
        probe!($smc_i, $smc_s, $t, Smc<$t>,
            Smc::new(SmcParams { surface: Surface::Linear { lambda: <$t>::lit(2.0) },
                reaching: Reaching::Exponential { gain: <$t>::lit(2.0), rate: <$t>::lit(3.0) }, equivalent_control: true,
                sample_time: <$t>::lit(H), discretization: Discretization::ImplicitEuler }),
            |b, e, de| b.step(ReferenceTrackingInput { error: e, error_rate: de, reference_rate: <$t>::lit(0.0), reference_acceleration: <$t>::lit(0.0) }).u);
        probe!($bd_i, $bd_s, $t, BackwardDifference<$t>, BackwardDifference::new(<$t>::lit(H)),
            |b, e, de| { let _ = de; b.step(e).derivative });
        probe!($std_i, $std_s, $t, SuperTwistingDifferentiator<$t>,
            SuperTwistingDifferentiator::new(SuperTwistingDifferentiatorParams { k1: <$t>::lit(6.0), k2: <$t>::lit(11.0),
                sample_time: <$t>::lit(H), discretization: Discretization::ExplicitEuler, initial_state: [<$t>::lit(0.0); 2] }),
            |b, e, de| { let _ = de; b.step(e).z1 });
        probe!($l1_i, $l1_s, $t, LevantDifferentiator<$t>, levant::<$t>(1, Discretization::ExplicitEuler),
            |b, e, de| { let _ = de; b.step(e).z[1] });
        probe!($l2_i, $l2_s, $t, LevantDifferentiator<$t>, levant::<$t>(2, Discretization::ExplicitEuler),
            |b, e, de| { let _ = de; b.step(e).z[1] });
        probe!($l2t_i, $l2t_s, $t, LevantDifferentiator<$t>, levant::<$t>(2, Discretization::TaylorAugmented),
            |b, e, de| { let _ = de; b.step(e).z[1] });
        probe!($l3_i, $l3_s, $t, LevantDifferentiator<$t>, levant::<$t>(3, Discretization::ExplicitEuler),
            |b, e, de| { let _ = de; b.step(e).z[1] });
    };
}

fn levant<T: Real>(order: usize, discretization: Discretization) -> Result<LevantDifferentiator<T>, slidemode_core::ParamError> {
    LevantDifferentiator::new(LevantDifferentiatorParams {
        order,
        lipschitz: T::lit(400.0),
        lambdas: None,
        sample_time: T::lit(H),
        discretization,
        initial_state: [T::zero(); 6],
    })
}

probes_for!(f64, f64);
probes_for!(f32, f32);

/// The probe-less firmware's "block": nothing.
#[no_mangle]
pub extern "C" fn probe_none_init() -> u32 {
    0
}

/// Returns its input: the cost of a call and its loop (f64 arguments).
#[no_mangle]
#[inline(never)]
pub extern "C" fn probe_none_step(e: f64, de: f64) -> f64 {
    let _ = de;
    e
}

/// The same for f32 arguments.
#[no_mangle]
pub extern "C" fn probe_none_f32_init() -> u32 {
    0
}

/// Returns its input (f32 arguments).
#[no_mangle]
#[inline(never)]
pub extern "C" fn probe_none_f32_step(e: f32, de: f32) -> f32 {
    let _ = de;
    e
}
