//! P6, the n-th order chain of integrators with a matched disturbance (`plants-m2.md` P6).
//!
//! ```text
//! x1' = x2,  x2' = x3,  …,  x_{n−1}' = x_n,  x_n' = u + d        (1 ≤ n ≤ 8)
//! ```
//!
//! | symbol | field | unit | constraint | source |
//! |---|---|---|---|---|
//! | `n` | `order` | - | 1 … 8 (default 2) | the standard benchmark (e.g. Shtessel et al., *Sliding Mode Control and Observation*, Birkhäuser 2014, doi:10.1007/978-0-8176-4893-0) |
//! | output | `output` | - | `Position` (`y = x1`) or `Full` (`y = x`) | |
//!
//! States `x1 … xn` carry the unit of `x1` times `s^−(i−1)` (written `-`: the chain is unitless
//! here); the disturbance `d` enters with the input (matched). Equilibria: `x2 = … = xn = 0`,
//! any `x1`, `u + d = 0`. The linearization is the plant itself (`A` the shift matrix,
//! `B = E = e_n`, `C = e_1ᵀ`). Reference solution: [`DoubleIntegrator::exact_solution`] for a
//! constant `u + d`.

use slidemode_core::error::ParamError;
use slidemode_core::Real;

use crate::plant::{Plant, SignalInfo};

/// The longest chain offered.
pub const MAX_ORDER: usize = 8;

/// What the plant measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegratorOutput {
    /// `y = x1`.
    Position,
    /// `y = x` (every state).
    Full,
}

/// Parameters of [`DoubleIntegrator`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DoubleIntegratorParams {
    /// Chain length `n`, 1 … [`MAX_ORDER`].
    pub order: usize,
    /// The measured output.
    pub output: IntegratorOutput,
}

/// P6.
#[derive(Debug, Clone)]
pub struct DoubleIntegrator {
    params: DoubleIntegratorParams,
}

const STATES: &[SignalInfo] = &[
    SignalInfo::new("x1", "-"),
    SignalInfo::new("x2", "-"),
    SignalInfo::new("x3", "-"),
    SignalInfo::new("x4", "-"),
    SignalInfo::new("x5", "-"),
    SignalInfo::new("x6", "-"),
    SignalInfo::new("x7", "-"),
    SignalInfo::new("x8", "-"),
];
const INPUTS: &[SignalInfo] = &[SignalInfo::new("u", "-")];
const DISTURBANCES: &[SignalInfo] = &[SignalInfo::new("d", "-")];

impl DoubleIntegrator {
    /// Refuses a chain length outside 1 … 8.
    pub fn new(params: DoubleIntegratorParams) -> Result<Self, ParamError> {
        if !(1..=MAX_ORDER).contains(&params.order) {
            return Err(ParamError::OutOfRange {
                name: "order",
                min: 1.0,
                max: MAX_ORDER as f64,
                value: params.order as f64,
            });
        }
        Ok(DoubleIntegrator { params })
    }

    /// The parameters.
    pub fn params(&self) -> &DoubleIntegratorParams {
        &self.params
    }

    /// `x_i(t) = Σ_{k=i}^{n} x_k(0) t^{k−i}/(k−i)! + w t^{n−i+1}/(n−i+1)!` for a constant
    /// `u + d = w` (entries above n are zero).
    pub fn exact_solution<T: Real>(&self, x0: &[T], w: T, t: T) -> [T; MAX_ORDER] {
        let n = self.params.order;
        let mut x = [T::zero(); MAX_ORDER];
        for (i, xi) in x.iter_mut().enumerate().take(n) {
            let mut term = T::one(); // t^(k−i)/(k−i)!
            let mut sum = T::zero();
            for (j, x0k) in x0.iter().enumerate().take(n).skip(i) {
                if j > i {
                    term = term * t / T::lit((j - i) as f64);
                }
                sum = sum + *x0k * term;
            }
            term = term * t / T::lit((n - i) as f64);
            *xi = sum + w * term;
        }
        x
    }
}

impl<T: Real> Plant<T> for DoubleIntegrator {
    fn states(&self) -> &'static [SignalInfo] {
        &STATES[..self.params.order]
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        INPUTS
    }
    fn outputs(&self) -> &'static [SignalInfo] {
        match self.params.output {
            IntegratorOutput::Position => &STATES[..1],
            IntegratorOutput::Full => &STATES[..self.params.order],
        }
    }
    fn disturbances(&self) -> &'static [SignalInfo] {
        DISTURBANCES
    }
    fn rhs(&self, _t: T, x: &[T], u: &[T], w: &[T], dx: &mut [T]) {
        let n = self.params.order;
        dx[..n - 1].copy_from_slice(&x[1..n]);
        dx[n - 1] = u[0] + w[0];
    }
    fn output(&self, _t: T, x: &[T], _u: &[T], y: &mut [T]) {
        let p = y.len();
        y.copy_from_slice(&x[..p]);
    }
    /// The disturbance-free rate (`u` for the last state; a sensor of `ẋ_n` would add `d`).
    fn output_rate(&self, _t: T, x: &[T], u: &[T], dy: &mut [T]) {
        let n = self.params.order;
        for (i, d) in dy.iter_mut().enumerate() {
            *d = if i + 1 < n { x[i + 1] } else { u[0] };
        }
    }
    /// `ÿ = u` for the chain of two measured by position: the input matrix is 1.
    fn input_matrix(&self, _y: &[T], b: &mut [T]) -> bool {
        if self.params.order == 2 && self.params.output == IntegratorOutput::Position {
            b[0] = T::one();
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::integrate_held;

    fn rk4(p: &DoubleIntegrator, x: &mut [f64], w: f64, h: f64, steps: usize) {
        let end = integrate_held(p, x, &[w], &[0.0], h * steps as f64, h);
        x.copy_from_slice(&end);
    }

    fn chain(order: usize) -> DoubleIntegrator {
        DoubleIntegrator::new(DoubleIntegratorParams {
            order,
            output: IntegratorOutput::Position,
        })
        .unwrap()
    }

    #[test]
    fn reference_test_1_rk4_is_exact_on_the_chain_of_three() {
        let p = chain(3);
        let mut x = [1.0, 2.0, 3.0];
        rk4(&p, &mut x, 1.0, 0.25, 4);
        for (a, b) in x.iter().zip([14.0 / 3.0, 5.5, 4.0]) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        let exact = p.exact_solution::<f64>(&[1.0, 2.0, 3.0], 1.0, 1.0);
        assert!((exact[0] - 14.0 / 3.0).abs() < 1e-12 && (exact[1] - 5.5).abs() < 1e-12);
    }

    #[test]
    fn reference_test_2_the_chain_of_five_is_five_long() {
        let p = chain(5);
        let mut x = [0.0; 5];
        rk4(&p, &mut x, 1.0, 0.25, 4);
        assert!((x[0] - 0.008_300_78).abs() < 1e-8, "{}", x[0]);
        assert!((p.exact_solution::<f64>(&[0.0; 5], 1.0, 1.0)[0] - 1.0 / 120.0).abs() < 1e-15);
    }

    #[test]
    fn reference_test_3_free_velocity_is_constant_and_equilibria_rest() {
        let p = chain(2);
        let mut x = [0.3, -1.7];
        rk4(&p, &mut x, 0.0, 1e-2, 1000);
        assert_eq!(x[1], -1.7);
        let mut dx = [1.0; 2];
        p.rhs(0.0, &[5.0, 0.0], &[2.0], &[-2.0], &mut dx);
        assert_eq!(dx, [0.0, 0.0]);
        let mut b = [0.0];
        assert!(Plant::<f64>::input_matrix(&p, &[0.0], &mut b) && b[0] == 1.0);
    }

    #[test]
    fn refuses_chains_outside_one_to_eight() {
        for order in [0, 9] {
            let e = DoubleIntegrator::new(DoubleIntegratorParams {
                order,
                output: IntegratorOutput::Full,
            })
            .unwrap_err();
            assert_eq!(e.name(), "order");
        }
        let full = DoubleIntegrator::new(DoubleIntegratorParams {
            order: 4,
            output: IntegratorOutput::Full,
        })
        .unwrap();
        assert_eq!(Plant::<f64>::outputs(&full).len(), 4);
    }
}
