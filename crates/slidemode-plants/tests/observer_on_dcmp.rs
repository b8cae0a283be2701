//! B1 (super-twisting observer) on the DC motor–pendulum P3: finite-time convergence and the
//! post-convergence accuracy its explicit discretization predicts (|x̂2 − x2| = O(a2 h)).

use slidemode_core::discretization::Discretization;
use slidemode_core::observers::{
    ObserverInput, SuperTwistingObserver, SuperTwistingObserverParams, ViscousModel,
};
use slidemode_core::DiscreteBlock;
use slidemode_plants::{DcMotorPendulum, Plant};

struct Run {
    /// First time after which |x̂2 − x2| stays below `band`.
    settle: Option<f64>,
    /// Max |x̂2 − x2| and |e1| over t ∈ [3, 10].
    late_velocity_error: f64,
    late_position_error: f64,
}

/// Plant by RK4 at h/10, observer stepped at h on the exact position; seed 001 §4.1 set,
/// open-loop voltage τ = 1.5 sin 2t, load Z/J = 0.84 + 0.2 sin(t/5).
fn run(a1: f64, a2: f64, h: f64, band: f64) -> Run {
    let plant = DcMotorPendulum::<f64>::aguilar2012_simulation();
    let model = ViscousModel {
        damping: 0.1,
        input_gain: 5.4,
    };
    let mut obs = SuperTwistingObserver::new(
        SuperTwistingObserverParams {
            a1,
            a2,
            sample_time: h,
            discretization: Discretization::ExplicitEuler,
            initial_state: [0.0, 0.0],
        },
        model,
    )
    .unwrap();
    let sub = 10;
    let dt = h / sub as f64;
    let mut x = [-1.57, 0.0];
    let (mut settle, mut late_v, mut late_p) = (None, 0.0_f64, 0.0_f64);
    let n = (10.0 / h).round() as usize;
    for k in 0..=n {
        let t = k as f64 * h;
        let tau = 1.5 * (2.0 * t).sin();
        let out = obs.step(ObserverInput {
            time: t,
            measured: x[0],
            input: tau,
        });
        let ev = (out.x2_hat - x[1]).abs();
        if ev >= band {
            settle = None;
        } else if settle.is_none() {
            settle = Some(t);
        }
        if t >= 3.0 {
            late_v = late_v.max(ev);
            late_p = late_p.max(out.error.abs());
        }
        // Plant over [t, t + h] with the input held (zero-order hold), RK4 substeps.
        for j in 0..sub {
            let s = t + j as f64 * dt;
            let f = |x: &[f64; 2], s: f64| {
                let mut dx = [0.0; 2];
                plant.rhs(s, x, &[tau], &[0.84 + 0.2 * (s / 5.0).sin()], &mut dx);
                dx
            };
            let k1 = f(&x, s);
            let k2 = f(
                &[x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]],
                s + 0.5 * dt,
            );
            let k3 = f(
                &[x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]],
                s + 0.5 * dt,
            );
            let k4 = f(&[x[0] + dt * k3[0], x[1] + dt * k3[1]], s + dt);
            for i in 0..2 {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
    Run {
        settle,
        late_velocity_error: late_v,
        late_position_error: late_p,
    }
}

#[test]
fn converges_in_finite_time_with_discretization_accuracy() {
    // Gains satisfying the DFL 2005 rule for d0 = 17.4, p = 0.5: a2 = 41.6, a1 = 55 (> 50.9).
    let (a1, a2) = (55.0, 41.6);
    let coarse = run(a1, a2, 2e-4, 20.0 * a2 * 2e-4);
    let fine = run(a1, a2, 1e-4, 20.0 * a2 * 1e-4);
    println!(
        "h = 2e-4: settle {:?}, |ev| {:.3e}, |e1| {:.3e}; h = 1e-4: settle {:?}, |ev| {:.3e}, |e1| {:.3e}",
        coarse.settle, coarse.late_velocity_error, coarse.late_position_error,
        fine.settle, fine.late_velocity_error, fine.late_position_error
    );
    // Finite time: inside a band of 20 a2 h well before the end and for good.
    assert!(fine.settle.is_some_and(|t| t < 2.0), "{:?}", fine.settle);
    assert!(
        coarse.settle.is_some_and(|t| t < 2.0),
        "{:?}",
        coarse.settle
    );
    // Accuracy O(a2 h) in velocity and O(a2 h²) in position: halving h halves / quarters them.
    let rv = coarse.late_velocity_error / fine.late_velocity_error;
    let rp = coarse.late_position_error / fine.late_position_error;
    assert!((1.5..2.7).contains(&rv), "velocity error ratio {rv}");
    assert!((2.8..5.5).contains(&rp), "position error ratio {rp}");
    // The constant: of order ten with this a1 (measured ≈ 19 a2 h); an order-of-magnitude check.
    assert!(
        fine.late_velocity_error < 50.0 * a2 * 1e-4,
        "{}",
        fine.late_velocity_error
    );
}

#[test]
fn seed_001_gains_converge_too_despite_violating_the_rule() {
    // Seed 001 §4.1 uses a1 = 3.7, a2 = 41.6, which violate the DFL bound (a1 > 50.9); on this
    // trajectory the observer still converges (the rule is sufficient, not necessary).
    let r = run(3.7, 41.6, 1e-4, 0.05);
    println!(
        "seed 001 gains: settle {:?}, late |ev| {:.3e}",
        r.settle, r.late_velocity_error
    );
    assert!(r.settle.is_some_and(|t| t < 5.0), "{:?}", r.settle);
}
