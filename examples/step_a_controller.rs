//! Step slidemode's blocks in your own loop, without the simulator: a double integrator
//! `x'' = u + d(t)` with an unknown disturbance, its position measured every millisecond, the
//! velocity estimated by Levant's differentiator (A2, order 1, Taylor-augmented) and the input
//! computed by the super-twisting controller on σ = ė + 2e (implicit Euler). Everything here is `no_std`
//! core code: the same calls run on a microcontroller.
//!
//! `cargo run -p slidemode-sim --example step_a_controller`

use slidemode_core::controllers::{
    SlidingSurface, SuperTwistingController, SuperTwistingControllerParams, TrackingInput,
};
use slidemode_core::differentiators::{LevantDifferentiator, LevantDifferentiatorParams};
use slidemode_core::discretization::Discretization;
use slidemode_core::DiscreteBlock;

fn main() {
    let h = 1e-3; // the controller's and the differentiator's period [s]
    let mut differentiator = LevantDifferentiator::new(LevantDifferentiatorParams {
        order: 1,
        lipschitz: 20.0, // ≥ |e''| while tracking
        lambdas: None,
        sample_time: h,
        discretization: Discretization::TaylorAugmented,
        initial_state: [0.0; 6],
    })
    .expect("valid differentiator");
    let mut controller = SuperTwistingController::new(SuperTwistingControllerParams {
        k1: 6.0,
        k2: 8.0,
        surface: SlidingSurface {
            error_gain: 2.0, // σ = ė + 2 e
            rate_gain: 1.0,
        },
        sample_time: h,
        discretization: Discretization::ImplicitEuler,
        initial_integral: 0.0,
    })
    .expect("valid controller");

    // Your plant: explicit Euler at 0.1 ms, the input held over each 1 ms period.
    let (mut x, mut v, dt) = (1.0_f64, 0.0_f64, 1e-4);
    let mut late = 0.0_f64; // max |x| over the last second
    for k in 0..5000 {
        let t = k as f64 * h;
        // Start the differentiator on its first sample (the usual practice).
        if k == 0 {
            let mut state = differentiator.state();
            state.z[0] = x;
            differentiator.set_state(state);
        }
        let estimate = differentiator.step(x); // z0 ≈ e, z1 ≈ ė (the reference is 0)
        let u = controller
            .step(TrackingInput {
                error: x,
                error_rate: estimate.z[1],
            })
            .u;
        for j in 0..10 {
            let d = 0.5 * (3.0 * (t + j as f64 * dt)).sin(); // unknown to the controller
            let a = u + d;
            x += dt * v;
            v += dt * a;
        }
        if k >= 4000 {
            late = late.max(x.abs());
        }
        if k % 1000 == 0 {
            println!("t = {t:4.1} s   x = {x:+.6}   v = {v:+.6}   u = {u:+.4}");
        }
    }
    println!("max |x| over the last second: {late:.2e} (the disturbance is rejected without a model of it)");
    assert!(late < 1e-2);
}
