//! Fixed-step integrators: classic RK4 and explicit Euler. Time is always `k · dt`, never an
//! accumulated sum, so step `k` starts at exactly the same time in every run.

/// The integration method (`simulation.integrator` of a scenario).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Classic fourth-order Runge–Kutta.
    Rk4,
    /// Explicit (forward) Euler.
    Euler,
}

/// A system `x' = f(t, x)` (the closed loop). `&mut self` lets it reuse scratch buffers.
pub trait OdeSystem {
    /// Writes `f(t, x)` into `dx`.
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]);
}

/// A fixed-step integrator with preallocated stage buffers.
#[derive(Debug, Clone)]
pub struct Integrator {
    kind: Method,
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
}

impl Integrator {
    /// For a state of dimension `n`.
    pub fn new(kind: Method, n: usize) -> Self {
        Integrator {
            kind,
            k: [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            tmp: vec![0.0; n],
        }
    }

    /// The method.
    pub fn kind(&self) -> Method {
        self.kind
    }

    /// Advances `x` from `t` to `t + dt` in place.
    pub fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, dt: f64, x: &mut [f64]) {
        let [k1, k2, k3, k4] = &mut self.k;
        let tmp = &mut self.tmp;
        match self.kind {
            Method::Euler => {
                sys.rhs(t, x, k1);
                for (xi, ki) in x.iter_mut().zip(k1.iter()) {
                    *xi += dt * ki;
                }
            }
            Method::Rk4 => {
                let half = 0.5 * dt;
                sys.rhs(t, x, k1);
                for i in 0..x.len() {
                    tmp[i] = x[i] + half * k1[i];
                }
                sys.rhs(t + half, tmp, k2);
                for i in 0..x.len() {
                    tmp[i] = x[i] + half * k2[i];
                }
                sys.rhs(t + half, tmp, k3);
                for i in 0..x.len() {
                    tmp[i] = x[i] + dt * k3[i];
                }
                sys.rhs(t + dt, tmp, k4);
                let sixth = dt / 6.0;
                for i in 0..x.len() {
                    x[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Decay;
    impl OdeSystem for Decay {
        fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
            dx[0] = -x[0];
        }
    }

    fn error_at_one(kind: Method, dt: f64) -> f64 {
        let mut integ = Integrator::new(kind, 1);
        let mut x = [1.0];
        let n = (1.0 / dt).round() as u64;
        for k in 0..n {
            integ.step(&mut Decay, k as f64 * dt, dt, &mut x);
        }
        (x[0] - (-1.0_f64).exp()).abs()
    }

    #[test]
    fn convergence_orders() {
        // Halving dt divides the error by 2^p: p = 4 for RK4, 1 for Euler.
        let r4 = error_at_one(Method::Rk4, 0.02) / error_at_one(Method::Rk4, 0.01);
        assert!((r4 - 16.0).abs() < 0.5, "RK4 ratio {r4}");
        let r1 = error_at_one(Method::Euler, 0.002) / error_at_one(Method::Euler, 0.001);
        assert!((r1 - 2.0).abs() < 0.01, "Euler ratio {r1}");
    }
}
