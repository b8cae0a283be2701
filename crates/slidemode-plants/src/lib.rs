#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod cart_pole;
pub mod crane;
pub mod dc_motor_pendulum;
pub mod double_integrator;
pub mod double_pendulum_crane;
pub mod electropneumatic;
pub mod hydraulic_manipulator;
pub mod pendulum;
pub mod plant;
pub mod pmsm;
pub mod quadrotor;
pub mod state_space;
pub mod surface_vessel;
pub mod two_link_arm;
pub mod van_der_pol;

pub use cart_pole::{CartFriction, CartPole, CartPoleOutput, CartPoleParams};
pub use crane::{Crane, CraneOutput, CraneParams};
pub use dc_motor_pendulum::{DcMotorPendulum, DcMotorPendulumParams};
pub use double_integrator::{DoubleIntegrator, DoubleIntegratorParams, IntegratorOutput};
pub use double_pendulum_crane::{
    DoublePendulumCrane, DoublePendulumCraneOutput, DoublePendulumCraneParams,
};
pub use electropneumatic::{
    ElectropneumaticActuator, FrictionParams, PneumaticControlModel, PneumaticParams,
    StagePressures,
};
pub use hydraulic_manipulator::{HydraulicManipulator, HydraulicManipulatorParams, Linkage};
pub use pendulum::{Pendulum, PendulumParams};
pub use plant::{Plant, SignalInfo};
pub use pmsm::{Pmsm, PmsmOutput, PmsmParams};
pub use quadrotor::{QuadInput, QuadOutput, Quadrotor, QuadrotorParams};
pub use state_space::{StateSpace, StateSpaceParams};
pub use surface_vessel::{SurfaceVessel, VesselParams};
pub use two_link_arm::{TwoLinkArm, TwoLinkArmParams};
pub use van_der_pol::{VanDerPol, VanDerPolParams};

#[cfg(test)]
mod test_support {
    //! A plain RK4 for the plants' own tests (the simulator's integrators live in slidemode-sim).
    extern crate std;
    use std::vec;

    use crate::Plant;

    /// Integrates `x' = f(t, x, 0, 0)` from `x0` over `[0, duration]` with classic RK4.
    pub fn integrate<P: Plant<f64>>(
        plant: &P,
        x0: &[f64],
        duration: f64,
        dt: f64,
    ) -> std::vec::Vec<f64> {
        let u = vec![0.0; plant.inputs().len()];
        let w = vec![0.0; plant.disturbances().len()];
        integrate_held(plant, x0, &u, &w, duration, dt)
    }

    /// Integrates `x' = f(t, x, u, w)` with `u` and `w` held, from `x0` over `[0, duration]`
    /// with classic RK4.
    pub fn integrate_held<P: Plant<f64>>(
        plant: &P,
        x0: &[f64],
        u: &[f64],
        w: &[f64],
        duration: f64,
        dt: f64,
    ) -> std::vec::Vec<f64> {
        let n = x0.len();
        let (u, w) = (u.to_vec(), w.to_vec());
        let mut x = x0.to_vec();
        let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
        );
        let steps = (duration / dt).round() as usize;
        for k in 0..steps {
            let t = k as f64 * dt;
            plant.rhs(t, &x, &u, &w, &mut k1);
            for i in 0..n {
                tmp[i] = x[i] + 0.5 * dt * k1[i];
            }
            plant.rhs(t + 0.5 * dt, &tmp, &u, &w, &mut k2);
            for i in 0..n {
                tmp[i] = x[i] + 0.5 * dt * k2[i];
            }
            plant.rhs(t + 0.5 * dt, &tmp, &u, &w, &mut k3);
            for i in 0..n {
                tmp[i] = x[i] + dt * k3[i];
            }
            plant.rhs(t + dt, &tmp, &u, &w, &mut k4);
            for i in 0..n {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        x
    }
}
