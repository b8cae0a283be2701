//! Every benchmark plant at an equilibrium and against its linearization: the Jacobians there (central
//! differences) built into a `StateSpace` plant follow the nonlinear plant from a small
//! perturbation, to second order in its size (plants-m2 "reference-solution tests").

use slidemode_plants::{
    CartPole, CartPoleParams, Crane, CraneParams, DoubleIntegrator, DoubleIntegratorParams,
    DoublePendulumCrane, DoublePendulumCraneParams, IntegratorOutput, Plant, Pmsm, PmsmParams,
    Quadrotor, QuadrotorParams, StateSpace, StateSpaceParams, SurfaceVessel, VesselParams,
};

/// RK4 with `u` held, no disturbance.
fn run(p: &dyn Plant<f64>, x0: &[f64], u: &[f64], duration: f64, h: f64) -> Vec<f64> {
    let n = x0.len();
    let w = vec![0.0; p.disturbances().len()];
    let f = |x: &[f64]| {
        let mut dx = vec![0.0; n];
        p.rhs(0.0, x, u, &w, &mut dx);
        dx
    };
    let mut x = x0.to_vec();
    for _ in 0..(duration / h).round() as usize {
        let k1 = f(&x);
        let k2 = f(&x
            .iter()
            .zip(&k1)
            .map(|(a, k)| a + 0.5 * h * k)
            .collect::<Vec<_>>());
        let k3 = f(&x
            .iter()
            .zip(&k2)
            .map(|(a, k)| a + 0.5 * h * k)
            .collect::<Vec<_>>());
        let k4 = f(&x
            .iter()
            .zip(&k3)
            .map(|(a, k)| a + h * k)
            .collect::<Vec<_>>());
        for i in 0..n {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    x
}

/// `(A, B)` by central differences at `(x0, u0)`.
fn jacobians(p: &dyn Plant<f64>, x0: &[f64], u0: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (n, m) = (x0.len(), u0.len());
    let w = vec![0.0; p.disturbances().len()];
    let eps = 1e-6;
    let f = |x: &[f64], u: &[f64]| {
        let mut dx = vec![0.0; n];
        p.rhs(0.0, x, u, &w, &mut dx);
        dx
    };
    let mut a = vec![0.0; n * n];
    for j in 0..n {
        let (mut xp, mut xm) = (x0.to_vec(), x0.to_vec());
        xp[j] += eps;
        xm[j] -= eps;
        let (fp, fm) = (f(&xp, u0), f(&xm, u0));
        for i in 0..n {
            a[i * n + j] = (fp[i] - fm[i]) / (2.0 * eps);
        }
    }
    let mut b = vec![0.0; n * m];
    for j in 0..m {
        let (mut up, mut um) = (u0.to_vec(), u0.to_vec());
        up[j] += eps;
        um[j] -= eps;
        let (fp, fm) = (f(x0, &up), f(x0, &um));
        for i in 0..n {
            b[i * m + j] = (fp[i] - fm[i]) / (2.0 * eps);
        }
    }
    (a, b)
}

/// The nonlinear plant and its linearization from `x0 + δ`, `u0 + δu`, over `duration`: the
/// deviations agree to `tolerance` relative to their size.
fn follows(
    name: &str,
    p: &dyn Plant<f64>,
    x0: &[f64],
    u0: &[f64],
    delta: &[f64],
    du: &[f64],
    duration: f64,
) {
    let (n, m) = (x0.len(), u0.len());
    // (x0, u0) is an equilibrium.
    let mut dx = vec![1.0; n];
    p.rhs(0.0, x0, u0, &vec![0.0; p.disturbances().len()], &mut dx);
    assert!(
        dx.iter().all(|v| v.abs() < 1e-12),
        "{name}: not an equilibrium: {dx:?}"
    );
    let (a, b) = jacobians(p, x0, u0);
    let lin = StateSpace::new(StateSpaceParams {
        a: &a,
        b: &b,
        e: Some(&[]),
        c: &{
            let mut c = vec![0.0; n];
            c[0] = 1.0;
            c
        },
        d: None,
        states: n,
        inputs: m,
        outputs: 1,
        disturbances: 0,
    })
    .unwrap();
    let start: Vec<f64> = x0.iter().zip(delta).map(|(x, d)| x + d).collect();
    let u: Vec<f64> = u0.iter().zip(du).map(|(u, d)| u + d).collect();
    let nonlinear = run(p, &start, &u, duration, 1e-4);
    let linear = run(&lin, delta, du, duration, 1e-4);
    let size = linear.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let gap = nonlinear
        .iter()
        .zip(x0)
        .zip(&linear)
        .map(|((xn, x0), xl)| (xn - x0 - xl).abs())
        .fold(0.0, f64::max);
    assert!(size > 0.0, "{name}: the perturbation did not move");
    assert!(
        gap < 0.02 * size,
        "{name}: linearization gap {gap:.3e} for a deviation of {size:.3e}"
    );
}

#[test]
fn every_benchmark_plant_follows_its_linearization_near_an_equilibrium() {
    let chain = DoubleIntegrator::new(DoubleIntegratorParams {
        order: 3,
        output: IntegratorOutput::Position,
    })
    .unwrap();
    follows(
        "double_integrator",
        &chain,
        &[0.0; 3],
        &[0.0],
        &[1e-3, 0.0, 0.0],
        &[1e-3],
        1.0,
    );
    let cart = CartPole::new(CartPoleParams::gymnasium()).unwrap();
    // Hanging (stable) equilibrium.
    follows(
        "cart_pole",
        &cart,
        &[0.0, 0.0, std::f64::consts::PI, 0.0],
        &[0.0],
        &[0.0, 0.0, 1e-3, 0.0],
        &[1e-3],
        1.0,
    );
    let crane = Crane::new(CraneParams::lab()).unwrap();
    follows(
        "crane",
        &crane,
        &[0.0; 4],
        &[0.0],
        &[0.0, 0.0, 1e-3, 0.0],
        &[1e-2],
        1.0,
    );
    let dpc = DoublePendulumCrane::new(DoublePendulumCraneParams::lab()).unwrap();
    follows(
        "double_pendulum_crane",
        &dpc,
        &[0.0; 6],
        &[0.0],
        &[0.0, 0.0, 1e-3, 0.0, -1e-3, 0.0],
        &[1e-2],
        1.0,
    );
    let quad = Quadrotor::new(QuadrotorParams::luukkonen()).unwrap();
    let hover = [0.468 * 9.81, 0.0, 0.0, 0.0];
    let mut dq = [0.0; 12];
    dq[6] = 1e-3;
    follows(
        "quadrotor",
        &quad,
        &[0.0; 12],
        &hover,
        &dq,
        &[1e-3, 1e-5, 0.0, 0.0],
        0.5,
    );
    let motor = Pmsm::new(PmsmParams::bly171d()).unwrap();
    follows(
        "pmsm",
        &motor,
        &[0.0; 3],
        &[0.0, 0.0],
        &[1e-3, 1e-3, 1.0],
        &[1e-2, 1e-2],
        0.02,
    );
    let vessel = SurfaceVessel::new(VesselParams::cybership2()).unwrap();
    follows(
        "surface_vessel",
        &vessel,
        &[0.0; 6],
        &[0.0; 3],
        &[0.0, 0.0, 0.0, 1e-3, 1e-3, 1e-3],
        &[1e-3, 0.0, 1e-4],
        5.0,
    );
}
