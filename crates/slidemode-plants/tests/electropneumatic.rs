//! P4: static equilibrium, mass conservation in closed chambers, ISO 6358 flow continuity at the
//! choked/unchoked boundary, the control model's fit of ψ, and its nominal terms against finite
//! differences of the model they come from.

use slidemode_plants::{
    ElectropneumaticActuator, FrictionParams, Plant, PneumaticControlModel, PneumaticParams,
};

fn rk4(
    plant: &ElectropneumaticActuator<f64>,
    x: &mut [f64; 6],
    u: f64,
    f: f64,
    dt: f64,
    steps: usize,
) {
    let rhs = |x: &[f64; 6]| {
        let mut dx = [0.0; 6];
        plant.rhs(0.0, x, &[u], &[f], &mut dx);
        dx
    };
    for _ in 0..steps {
        let k1 = rhs(x);
        let mut t = *x;
        for i in 0..6 {
            t[i] = x[i] + 0.5 * dt * k1[i];
        }
        let k2 = rhs(&t);
        for i in 0..6 {
            t[i] = x[i] + 0.5 * dt * k2[i];
        }
        let k3 = rhs(&t);
        for i in 0..6 {
            t[i] = x[i] + dt * k3[i];
        }
        let k4 = rhs(&t);
        for i in 0..6 {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

#[test]
fn static_equilibrium_and_stiction() {
    let plant = ElectropneumaticActuator::<f64>::shtessel2012();
    let s = plant.params().area;
    // ΔP S balances an external force of 500 N: nothing moves.
    let (pn, f) = (3e5, 500.0);
    let x = ElectropneumaticActuator::rest_state(pn + f / s, pn, 0.01);
    let mut dx = [1.0; 6];
    plant.rhs(0.0, &x, &[0.0], &[f], &mut dx);
    assert!(dx.iter().all(|v| v.abs() < 1e-9), "{dx:?}");
    // An imbalance below stiction (60 N < 70 N) does not move it; above (100 N) it does.
    plant.rhs(0.0, &x, &[0.0], &[f - 60.0], &mut dx);
    assert_eq!(dx[2], 0.0);
    plant.rhs(0.0, &x, &[0.0], &[f - 100.0], &mut dx);
    assert!(
        (dx[2] - 30.0 / 17.0).abs() < 1e-9,
        "breakaway acceleration {}",
        dx[2]
    );
}

#[test]
fn closed_chambers_conserve_mass() {
    // Valve closed, no friction: an air spring. Each chamber's p V^k is invariant.
    let params = PneumaticParams::<f64>::shtessel2012();
    let friction = FrictionParams {
        coulomb: 0.0,
        stiction: 0.0,
        ..FrictionParams::shtessel2012()
    };
    let plant = ElectropneumaticActuator::new(
        PneumaticParams {
            viscous_friction: 0.0,
            ..params
        },
        friction,
        246.0,
        0.707,
    )
    .unwrap();
    let mut x = ElectropneumaticActuator::rest_state(4e5, 3e5, 0.0);
    let k = params.polytropic_index;
    let invariant = |x: &[f64; 6]| {
        let (vp, vn) = params.volumes(x[3]);
        (x[0] * vp.powf(k), x[1] * vn.powf(k))
    };
    let before = invariant(&x);
    rk4(&plant, &mut x, 0.0, 0.0, 1e-5, 20_000);
    let after = invariant(&x);
    assert!(x[3].abs() > 1e-3, "the piston moved: y = {}", x[3]);
    assert!(
        ((after.0 - before.0) / before.0).abs() < 1e-9,
        "{before:?} {after:?}"
    );
    assert!(((after.1 - before.1) / before.1).abs() < 1e-9);
}

#[test]
fn iso_flow_is_continuous_at_the_critical_ratio() {
    let p = PneumaticParams::<f64>::shtessel2012();
    let (c, up) = (3e-8, 7e5);
    let b = p.critical_ratio;
    let below = p.iso_flow(c, up, up * (b - 1e-9));
    let above = p.iso_flow(c, up, up * (b + 1e-9));
    assert!((below - above).abs() <= 1e-6 * below, "{below} vs {above}");
    // Choked flow: C ρ0 p_up sqrt(T0/T) with T = T0.
    assert!((below - c * 1.185 * up).abs() < 1e-12);
    // No flow at equal pressures, and the flow reverses with the pressures.
    assert_eq!(p.iso_flow(c, up, up), 0.0);
    assert!(
        p.chamber_flow(10.0, 7e5) == 0.0
            && p.chamber_flow(10.0, 3e5) > 0.0
            && p.chamber_flow(-10.0, 3e5) < 0.0
    );
}

#[test]
fn psi_fit_follows_the_iso_flow() {
    let params = PneumaticParams::<f64>::shtessel2012();
    let model = PneumaticControlModel::new(params).unwrap();
    let (mut worst, mut sum2, mut n) = (0.0_f64, 0.0_f64, 0);
    let scale = params.chamber_flow(10.0, 1e5).abs() / 10.0;
    for k in 1..40 {
        let p = 1e5 + 6e5 * k as f64 / 40.0;
        for u in [10.0, -10.0] {
            let exact = (params.chamber_flow(u, p) / u).abs();
            let err = (model.psi(p, u) - exact).abs() / scale;
            worst = worst.max(err);
            sum2 += err * err;
            n += 1;
        }
    }
    let rms = (sum2 / n as f64).sqrt();
    println!("psi fit error relative to the largest psi: worst {worst:.3e}, rms {rms:.3e}");
    // The exact ψ has an infinite slope where the chamber pressure reaches the upstream pressure
    // (the subsonic branch's square root), which a quintic cannot follow: the worst error sits
    // there; elsewhere the fit is close.
    assert!(worst < 0.06, "{worst}");
    assert!(rms < 0.02, "{rms}");
}

#[test]
fn nominal_terms_match_finite_differences_of_the_control_model() {
    let params = PneumaticParams::<f64>::shtessel2012();
    let model = PneumaticControlModel::new(params).unwrap();
    // The control model's own dynamics, for the finite difference.
    let accel =
        |x: &[f64; 4]| (params.area * (x[0] - x[1]) - params.viscous_friction * x[2]) / params.mass;
    let advance = |x: &[f64; 4], u: f64, h: f64| {
        let (vp, vn) = params.volumes(x[3]);
        let krt = params.polytropic_index * params.gas_constant * params.temperature;
        let s_rt = params.area / (params.gas_constant * params.temperature);
        let dpp = krt / vp * (model.psi(x[0], u) * u - s_rt * x[0] * x[2]);
        let dpn = krt / vn * (-model.psi(x[1], -u) * u + s_rt * x[1] * x[2]);
        [
            x[0] + h * dpp,
            x[1] + h * dpn,
            x[2] + h * accel(x),
            x[3] + h * x[2],
        ]
    };
    let x = [4.2e5, 3.1e5, 0.12, 0.02];
    let h = 1e-9;
    for u in [3.0, -2.0] {
        let jerk_fd = (accel(&advance(&x, u, h)) - accel(&advance(&x, u, -h))) / (2.0 * h);
        let (drift, gain) = model.jerk_affine(&x, u.signum());
        let jerk = drift + gain * u;
        assert!(
            (jerk - jerk_fd).abs() <= 1e-5 * jerk.abs().max(1.0),
            "u = {u}: {jerk} vs {jerk_fd}"
        );
        // b0 and F_nom are ∂(σ', s'')/∂u: the same gain.
        let r = [0.01, 0.05, -0.2, 1.0];
        let (a0, b0) = model.astw_nominal(&x, model.acceleration(&x), &r, 0.7, 50.0, u.signum());
        let (c0, f0) = model.twisting_nominal(&x, model.acceleration(&x), &r, 30.0, u.signum());
        assert_eq!(b0, gain);
        assert_eq!(f0, gain);
        let ddy = accel(&x);
        assert!(
            (a0 - (drift - r[3] + 2.0 * 0.7 * 50.0 * (ddy - r[2]) + 2500.0 * (x[2] - r[1]))).abs()
                < 1e-9 * a0.abs().max(1.0)
        );
        assert!((c0 - (drift - r[3] + 30.0 * (ddy - r[2]))).abs() < 1e-9 * c0.abs().max(1.0));
    }
}

#[test]
fn pressures_are_projected_into_the_physical_range() {
    let plant = ElectropneumaticActuator::<f64>::shtessel2012();
    let mut x = ElectropneumaticActuator::rest_state(8e5, 0.5e5, 0.0);
    assert!(plant.project(&mut x));
    assert_eq!((x[0], x[1]), (7e5, 1e5));
    assert!(!plant.project(&mut x));
    // Full command for a while: pressures stay within [exhaust, supply], finite.
    let mut x = ElectropneumaticActuator::rest_state(4e5, 4e5, 0.0);
    for _ in 0..100 {
        rk4(&plant, &mut x, 10.0, 0.0, 1e-5, 100);
        plant.project(&mut x);
        assert!(x.iter().all(|v| v.is_finite()));
        assert!(x[0] >= 1e5 && x[0] <= 7e5 && x[1] >= 1e5 && x[1] <= 7e5);
    }
    assert!(
        x[2] > 0.0,
        "full positive command drives the piston forward: v = {}",
        x[2]
    );
}

#[test]
fn refuses_bad_parameters() {
    let p = PneumaticParams::<f64>::shtessel2012();
    assert!(PneumaticControlModel::new(PneumaticParams {
        supply_pressure: 0.5e5,
        ..p
    })
    .is_err());
    assert!(PneumaticControlModel::new(PneumaticParams {
        polytropic_index: 2.0,
        ..p
    })
    .is_err());
    assert!(ElectropneumaticActuator::new(
        p,
        FrictionParams {
            stiction: 10.0,
            ..FrictionParams::shtessel2012()
        },
        246.0,
        0.7
    )
    .is_err());
    assert!(
        ElectropneumaticActuator::new(p, FrictionParams::shtessel2012(), f64::NAN, 0.7).is_err()
    );
}

#[test]
fn end_stops_hold_the_piston_in_its_stroke() {
    let plant = ElectropneumaticActuator::<f64>::shtessel2012();
    let h = plant.params().half_stroke;
    // At the lower stop, pushed further down by 2000 N: no acceleration through the wall.
    let x = [3e5, 3e5, 0.0, -h, 0.0, 0.0];
    let mut dx = [0.0; 6];
    plant.rhs(0.0, &x, &[0.0], &[2000.0], &mut dx);
    assert_eq!(dx[2], 0.0);
    // Past the stop and moving out: projected back with the velocity removed.
    let mut x = [3e5, 3e5, -0.5, -h - 1e-4, 0.0, 0.0];
    assert!(plant.project(&mut x));
    assert_eq!((x[2], x[3]), (0.0, -h));
    // Both chamber volumes stay positive over the whole stroke.
    let (vp, vn) = plant.params().volumes(-h);
    assert!(vp > 0.0 && vn > 0.0);
}
