//! Exercises the no_std crates in f32 and f64 and exits 0 when the results are sane.
#![no_std]
#![no_main]

use core::panic::PanicInfo;

use slidemode_core::controllers::{Pid, PidParams, TrackingInput, Twisting, TwistingParams};
use slidemode_core::differentiators::{
    BackwardDifference, LevantDifferentiator, LevantDifferentiatorParams, SuperTwistingDifferentiator,
};
use slidemode_core::discretization::Discretization;
use slidemode_core::observers::{ObserverInput, SuperTwistingObserver, SuperTwistingObserverParams, ViscousModel};
use slidemode_core::DiscreteBlock;
use slidemode_plants::{Pendulum, Plant};

#[panic_handler]
fn panic(_info: &PanicInfo) -> ! {
    loop {}
}

/// The precompiled `core` references the unwinding personality even under panic = "abort";
/// nothing here unwinds, so an empty one satisfies the linker.
#[no_mangle]
pub extern "C" fn rust_eh_personality() {}

#[link(name = "c")]
extern "C" {}

/// Closes a PD loop around the pendulum with explicit Euler in f32 (as a microcontroller would).
fn pendulum_pd_f32() -> f32 {
    let plant = Pendulum::<f32>::salgado2014();
    let h = 1e-3_f32;
    let mut pd = match Pid::new(PidParams { kp: 110.0, ki: 0.0, kd: 85.0, output_limit: None, sample_time: h }) {
        Ok(pd) => pd,
        Err(_) => return f32::NAN,
    };
    let mut diff = match BackwardDifference::new(h) {
        Ok(d) => d,
        Err(_) => return f32::NAN,
    };
    let mut x = [-1.0_f32, 3.0];
    let mut dx = [0.0_f32; 2];
    for _ in 0..5000 {
        let e = x[0];
        let d = diff.step(e).derivative;
        let u = 1.1 * pd.step(TrackingInput { error: e, error_rate: d }).u;
        plant.rhs(0.0, &x, &[u], &[0.0], &mut dx);
        x[0] += h * dx[0];
        x[1] += h * dx[1];
    }
    x[0]
}

/// The implicit A1 on a ramp (exact slope), A2 order 3 and the B1 observer, in f32.
fn sliding_mode_blocks_f32() -> bool {
    let h = 1e-3_f32;
    let Ok(mut std) = SuperTwistingDifferentiator::from_lipschitz(4.0_f32, h, Discretization::ImplicitEuler, [0.0, 0.0])
    else {
        return false;
    };
    let Ok(mut levant) = LevantDifferentiator::new(LevantDifferentiatorParams {
        order: 3,
        lipschitz: 1.0_f32,
        lambdas: None,
        sample_time: h,
        discretization: Discretization::TaylorAugmented,
        initial_state: [0.0; 6],
    }) else {
        return false;
    };
    let model = ViscousModel { damping: 0.0_f32, input_gain: 1.0 };
    let params = SuperTwistingObserverParams {
        a1: 10.0,
        a2: 20.0,
        sample_time: h,
        discretization: Discretization::ExplicitEuler,
        initial_state: [0.0, 0.0],
    };
    let Ok(mut sto) = SuperTwistingObserver::new(params, model) else {
        return false;
    };
    let (mut slope, mut z2, mut velocity) = (0.0_f32, 0.0_f32, 0.0_f32);
    for k in 0..4000 {
        let t = k as f32 * h;
        slope = std.step(0.5 * t).z1;
        z2 = levant.step(0.5 * t * t).z[2];
        velocity = sto.step(ObserverInput { time: t, measured: 0.5 * t, input: 0.0 }).x2_hat;
    }
    (slope - 0.5).abs() < 1e-3 && (z2 - 1.0).abs() < 0.05 && (velocity - 0.5).abs() < 0.05
}

/// The analysis tools: seed 000's certificate P1 by Lyapunov, and a scalar Riccati equation.
fn analysis_tools() -> bool {
    use slidemode_core::analysis::lyapunov::{lyapunov_residual, solve_lyapunov, LyapunovConvention};
    use slidemode_core::analysis::matrix::Matrix;
    use slidemode_core::analysis::riccati::{riccati_solutions, RiccatiForm};
    let (Some(a), Some(q)) = (
        Matrix::from_rows(2, 2, &[-10.0, 1.0, -18.0, 0.0]),
        Matrix::from_rows(2, 2, &[590.0, -50.0, -50.0, 5.0]),
    ) else {
        return false;
    };
    let Ok(p) = solve_lyapunov(&a, &q, LyapunovConvention::TransposeLast) else { return false };
    let lyapunov_ok = lyapunov_residual(&a, &p, &q, LyapunovConvention::TransposeLast) < 1e-9;
    let one = |v: f64| Matrix::from_rows(1, 1, &[v]);
    let (Some(a1), Some(r1), Some(q1)) = (one(1.0), one(1.0), one(3.0)) else { return false };
    let mut stabilizing = 0.0;
    let Ok(report) = riccati_solutions(&a1, &r1, &q1, RiccatiForm::Standard, |s| {
        if s.stabilizing {
            stabilizing = s.p[(0, 0)];
        }
    }) else {
        return false;
    };
    lyapunov_ok && report.solutions == 2 && (stabilizing - 3.0_f64).abs() < 1e-9
}

/// C9 with PFTOs on the hydraulic manipulator's own model, in f64: a few 5 ms samples at the
/// pressure equilibrium must give finite valve commands within the limit.
fn hydraulic_backstepping() -> bool {
    use slidemode_core::controllers::backstepping_super_twisting::{
        BacksteppingInput, BacksteppingJointParams, BacksteppingParams, BacksteppingSuperTwisting, Compensation,
        HydraulicModel, PftoGains,
    };
    use slidemode_plants::HydraulicManipulator;
    let arm = HydraulicManipulator::<f64>::chen2024();
    let nominal = arm.nominal_parameters();
    let joint = |j: usize| BacksteppingJointParams {
        theta_initial: nominal[j],
        theta_min: [nominal[j][0] * 0.5, nominal[j][1] * 0.5, nominal[j][2] * 0.5],
        theta_max: [nominal[j][0] * 1.5, nominal[j][1] * 1.5, nominal[j][2] * 1.5],
        ..BacksteppingJointParams::example()
    };
    let Ok(mut law) = BacksteppingSuperTwisting::new(
        arm,
        BacksteppingParams {
            joints: [joint(0), joint(1)],
            compensation: Compensation::Pfto([PftoGains::example(); 2]),
            sample_time: 5e-3,
            differentiator_discretization: Discretization::ImplicitEuler,
            sliding_discretization: Discretization::ImplicitEuler,
            input_limit: Some(1.0),
            degenerate_gain: Default::default(),
        },
    ) else {
        return false;
    };
    let mut ok = true;
    for _ in 0..10 {
        let out = law.step(BacksteppingInput {
            position: [0.0, 0.0],
            chamber1: [6.65e6, 6.86e6],
            chamber2: [6.65e6, 6.44e6],
            reference: [[0.0; 3]; 2],
        });
        ok &= out.iter().all(|o| o.u.is_finite() && o.u.abs() <= 1.0);
    }
    ok
}

#[no_mangle]
pub extern "C" fn main(_argc: isize, _argv: *const *const u8) -> isize {
    let final_angle = pendulum_pd_f32();
    let twisting = Twisting::<f64>::new(TwistingParams { r1: 2.0, r2: 1.0, sample_time: 1e-3 });
    let twisting_ok = match twisting {
        Ok(mut t) => t.step(TrackingInput { error: 1.0, error_rate: 1.0 }).u == -3.0,
        Err(_) => false,
    };
    if final_angle.is_finite() && final_angle.abs() < 1e-2 && twisting_ok && sliding_mode_blocks_f32() && analysis_tools() && hydraulic_backstepping() {
        0
    } else {
        1
    }
}
