//! C8 (PD + smooth uncertainty estimator) on the DC motor–pendulum P3, seed 001 §4.1 with the
//! exact velocity (the separation principle the paper invokes once the observer has converged):
//! the measured |s| stays within the root m of the bound (25) once converged.

use slidemode_core::analysis::conditions::pd_estimator_bound;
use slidemode_core::controllers::{
    EstimatorSign, PdUncertaintyEstimator, PdUncertaintyEstimatorParams, ReferenceTrackingInput,
};
use slidemode_core::DiscreteBlock;
use slidemode_plants::{DcMotorPendulum, Plant};

/// Max |s| and |x1 − xr| over t ∈ [5, 20] s.
fn run(sign: EstimatorSign) -> (f64, f64) {
    let h = 1e-5;
    let params = PdUncertaintyEstimatorParams {
        sign,
        ..PdUncertaintyEstimatorParams::aguilar2012_simulation(h)
    };
    let mut c = PdUncertaintyEstimator::new(params).unwrap();
    let plant = DcMotorPendulum::<f64>::aguilar2012_simulation();
    let mut x = [-1.57_f64, 0.0];
    let (mut worst_s, mut worst_e) = (0.0_f64, 0.0_f64);
    for k in 0..(20.0 / h) as usize {
        let t = k as f64 * h;
        let (xr, dxr, ddxr) = (
            (t / 2.0).sin(),
            0.5 * (t / 2.0).cos(),
            -0.25 * (t / 2.0).sin(),
        );
        let out = c.step(ReferenceTrackingInput {
            error: x[0] - xr,
            error_rate: x[1] - dxr,
            reference_rate: dxr,
            reference_acceleration: ddxr,
        });
        if t >= 5.0 {
            worst_s = worst_s.max(out.sliding_variable.abs());
            worst_e = worst_e.max((x[0] - xr).abs());
        }
        // u is an acceleration: the voltage is u / (ku/J). Explicit Euler is enough at 1e-5.
        let voltage = out.u / 5.4;
        let mut dx = [0.0; 2];
        plant.rhs(t, &x, &[voltage], &[0.84 + 0.2 * (t / 5.0).sin()], &mut dx);
        x[0] += h * dx[0];
        x[1] += h * dx[1];
    }
    (worst_s, worst_e)
}

#[test]
fn sliding_variable_stays_within_the_bound_25() {
    let c = PdUncertaintyEstimator::new(
        PdUncertaintyEstimatorParams::<f64>::aguilar2012_simulation(1e-5),
    )
    .unwrap();
    let m = pd_estimator_bound(c.ki(), 4.0, 15.32, 40.0, 12000.0).unwrap();
    let (s_printed, e_printed) = run(EstimatorSign::Printed);
    let (s_lemma, e_lemma) = run(EstimatorSign::Lemma1);
    println!("m = {m:.4e}; printed sign: |s| {s_printed:.3e}, |e| {e_printed:.3e}; Lemma-1 sign: |s| {s_lemma:.3e}, |e| {e_lemma:.3e}");
    assert!(
        s_printed <= m,
        "printed reading: |s| = {s_printed} > m = {m}"
    );
    assert!(s_lemma <= m, "Lemma-1 reading: |s| = {s_lemma} > m = {m}");
}
