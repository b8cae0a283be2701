//! The loop of `examples/firmware/pendulum_super_twisting.toml`, written for a microcontroller
//! with slidemode's `no_std` crates: seed 000's pendulum integrated on the device (RK4 at
//! 0.1 ms, the simulator's operation order), the first-order Levant differentiator on the
//! error and the super-twisting law, both sampled at 1 kHz, generic over the number type (f64
//! and f32). Each recorded row (every 100 steps and the last: t, θ, ω, torque) goes to
//! `report`. In f64 the rows are the simulator's run of the scenario bit for bit
//! (`scripts/firmware` checks it on the host and under QEMU): the same step order at a sample
//! instant (measure, differentiate the error, step the law, hold), the same integrator, and the
//! same elementary functions (slidemode's own, not the platform's).
// no_std on the device; on the host (`--example host`) the same code links std.
#![cfg_attr(target_os = "none", no_std)]

pub mod probes;

use slidemode_core::controllers::{
    SlidingSurface, SuperTwistingController, SuperTwistingControllerParams, TrackingInput,
};
use slidemode_core::differentiators::{LevantDifferentiator, LevantDifferentiatorParams};
use slidemode_core::discretization::Discretization;
use slidemode_core::{DiscreteBlock, ParamError, Real};
use slidemode_plants::pendulum::{Pendulum, PendulumParams};
use slidemode_plants::Plant;

/// The scenario's numbers.
const DT: f64 = 1e-4;
const STEPS: usize = 20_000;
const PERIOD: usize = 10;
const DECIMATION: usize = 100;
const REFERENCE: f64 = 1.570_796_326_794_896_6;

/// One RK4 step with `u` held, as `slidemode_sim::engine::integrator` writes it.
fn rk4<T: Real>(plant: &Pendulum<T>, t: T, dt: T, u: T, x: &mut [T; 2]) {
    let w = [T::zero()];
    let f = |t: T, x: &[T; 2], dx: &mut [T; 2]| plant.rhs(t, x, &[u], &w, dx);
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = ([T::zero(); 2], [T::zero(); 2], [T::zero(); 2], [T::zero(); 2], [T::zero(); 2]);
    let half = T::lit(0.5) * dt;
    f(t, x, &mut k1);
    for i in 0..2 {
        tmp[i] = x[i] + half * k1[i];
    }
    f(t + half, &tmp, &mut k2);
    for i in 0..2 {
        tmp[i] = x[i] + half * k2[i];
    }
    f(t + half, &tmp, &mut k3);
    for i in 0..2 {
        tmp[i] = x[i] + dt * k3[i];
    }
    f(t + dt, &tmp, &mut k4);
    let sixth = dt / T::lit(6.0);
    for i in 0..2 {
        x[i] = x[i] + sixth * (k1[i] + T::lit(2.0) * k2[i] + T::lit(2.0) * k3[i] + k4[i]);
    }
}

/// Runs the loop in `T`, reporting every recorded row `[t, θ, ω, torque]` (as f64).
pub fn run<T: Real>(report: &mut dyn FnMut(&[f64; 4])) -> Result<(), ParamError> {
    let plant = Pendulum::new(PendulumParams {
        mass: T::lit(1.1),
        length: T::lit(1.0),
        gravity: T::lit(9.81),
        viscous_friction: T::lit(0.18),
        inertia: T::lit(1.1),
    })?;
    let h = T::lit(1e-3);
    let mut levant = LevantDifferentiator::new(LevantDifferentiatorParams {
        order: 1,
        lipschitz: T::lit(400.0),
        lambdas: None,
        sample_time: h,
        discretization: Discretization::ExplicitEuler,
        initial_state: [T::zero(); 6],
    })?;
    let mut law = SuperTwistingController::new(SuperTwistingControllerParams {
        k1: T::lit(30.0),
        k2: T::lit(220.0),
        surface: SlidingSurface {
            error_gain: T::lit(5.0),
            rate_gain: T::lit(1.0),
        },
        sample_time: h,
        discretization: Discretization::ExplicitEuler,
        initial_integral: T::zero(),
    })?;
    let (dt, r) = (T::lit(DT), T::lit(REFERENCE));
    let mut x = [T::lit(-1.0), T::lit(3.0)];
    let mut u = T::zero();
    for k in 0..=STEPS {
        let t = T::lit(k as f64) * dt;
        if k % PERIOD == 0 {
            let mut y = [T::zero()];
            plant.output(t, &x, &[u], &mut y);
            let e = y[0] - r;
            if k == 0 {
                // `start = "first_sample"`: z0 starts at the first sample.
                let mut s = levant.state();
                s.z[0] = e;
                levant.set_state(s);
            }
            let rate = levant.step(e).z[1];
            u = law
                .step(TrackingInput {
                    error: e,
                    error_rate: rate,
                })
                .u;
        }
        if k % DECIMATION == 0 || k == STEPS {
            report(&[t.as_f64(), x[0].as_f64(), x[1].as_f64(), u.as_f64()]);
        }
        if k < STEPS {
            rk4(&plant, t, dt, u, &mut x);
        }
    }
    Ok(())
}

/// What the firmware's C side receives per row: the four values.
pub type Report = extern "C" fn(row: *const f64);

fn run_reporting<T: Real>(report: Report) -> i32 {
    let mut each = |row: &[f64; 4]| report(row.as_ptr());
    match run::<T>(&mut each) {
        Ok(()) => 0,
        Err(_) => 1,
    }
}

/// The loop in f64; 0 on success.
#[no_mangle]
pub extern "C" fn firmware_run_f64(report: Report) -> i32 {
    run_reporting::<f64>(report)
}

/// The loop in f32 (the Cortex-M4F's hardware precision); 0 on success.
#[no_mangle]
pub extern "C" fn firmware_run_f32(report: Report) -> i32 {
    run_reporting::<f32>(report)
}

#[cfg(target_os = "none")]
#[panic_handler]
fn panic(_info: &core::panic::PanicInfo) -> ! {
    loop {}
}
