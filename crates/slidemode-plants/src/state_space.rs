//! P7, a linear time-invariant plant from its matrices (`plants-m2.md` P7).
//!
//! ```text
//! ẋ = A x + B u + E d,        y = C x + D u
//! ```
//!
//! | matrix | shape | default |
//! |---|---|---|
//! | `A` | n × n | required |
//! | `B` | n × m | required |
//! | `E` | n × q | `B` (q = m, matched) |
//! | `C` | p × n | required |
//! | `D` | p × m | zero |
//!
//! Row-major slices; at most [`MAX_STATES`] states and [`MAX_CHANNELS`] inputs, outputs and
//! disturbances (fixed storage: the crate allocates nothing). Signals are named `x1 …`,
//! `u1 …`, `y1 …`, `d1 …` and unitless unless [`StateSpace::with_channels`] names them. Equilibria solve `A x* + B u* + E d* = 0`; the
//! linearization is the plant itself. The output rate is `C (A x + B u)`: it leaves out `C E d`
//! (the trait's rate does not see the disturbance) and is not defined with a feedthrough `D ≠ 0`
//! (it would need `u̇`), which [`StateSpace::has_feedthrough`] reports so that a simulator can
//! refuse an ideal rate sensor there. References: any linear-systems text, e.g. C.-T. Chen,
//! *Linear System Theory and Design*, Oxford University Press 1999, ISBN 0-19-511777-8.

use slidemode_core::error::ParamError;
use slidemode_core::Real;

use crate::plant::{Plant, SignalInfo};

/// Most states.
pub const MAX_STATES: usize = 12;
/// Most inputs, outputs and disturbances (each).
pub const MAX_CHANNELS: usize = 6;

/// The matrices, row-major.
#[derive(Debug, Clone, Copy)]
pub struct StateSpaceParams<'a, T: Real> {
    /// `A`, n × n.
    pub a: &'a [T],
    /// `B`, n × m.
    pub b: &'a [T],
    /// `E`, n × q; `None` = `B`.
    pub e: Option<&'a [T]>,
    /// `C`, p × n.
    pub c: &'a [T],
    /// `D`, p × m; `None` = zero.
    pub d: Option<&'a [T]>,
    /// `n`.
    pub states: usize,
    /// `m`.
    pub inputs: usize,
    /// `p`.
    pub outputs: usize,
    /// `q` (ignored when `e` is `None`).
    pub disturbances: usize,
}

/// P7.
#[derive(Debug, Clone)]
pub struct StateSpace<T: Real> {
    n: usize,
    m: usize,
    p: usize,
    q: usize,
    a: [T; MAX_STATES * MAX_STATES],
    b: [T; MAX_STATES * MAX_CHANNELS],
    e: [T; MAX_STATES * MAX_CHANNELS],
    c: [T; MAX_CHANNELS * MAX_STATES],
    d: [T; MAX_CHANNELS * MAX_CHANNELS],
    feedthrough: bool,
    /// The channels' names and units: states, inputs, outputs, disturbances.
    channels: [&'static [SignalInfo]; 4],
}

/// Names and units of a [`StateSpace`]'s channels; `None` keeps `x1 …`, `u1 …`, `y1 …`, `d1 …`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Channels {
    /// `n` entries.
    pub states: Option<&'static [SignalInfo]>,
    /// `m` entries.
    pub inputs: Option<&'static [SignalInfo]>,
    /// `p` entries.
    pub outputs: Option<&'static [SignalInfo]>,
    /// `q` entries.
    pub disturbances: Option<&'static [SignalInfo]>,
}

macro_rules! names {
    ($($n:literal),*) => { &[$(SignalInfo::new($n, "-")),*] };
}
const X: &[SignalInfo] =
    names!("x1", "x2", "x3", "x4", "x5", "x6", "x7", "x8", "x9", "x10", "x11", "x12");
const U: &[SignalInfo] = names!("u1", "u2", "u3", "u4", "u5", "u6");
const Y: &[SignalInfo] = names!("y1", "y2", "y3", "y4", "y5", "y6");
const D: &[SignalInfo] = names!("d1", "d2", "d3", "d4", "d5", "d6");

fn copy<T: Real>(
    name: &'static str,
    from: &[T],
    expected: usize,
    to: &mut [T],
) -> Result<(), ParamError> {
    if from.len() != expected {
        return Err(ParamError::WrongLength {
            name,
            expected,
            found: from.len(),
        });
    }
    for (t, v) in to.iter_mut().zip(from) {
        *t = slidemode_core::error::ensure_finite(name, *v)?;
    }
    Ok(())
}

fn dimension(
    name: &'static str,
    value: usize,
    min: usize,
    max: usize,
) -> Result<usize, ParamError> {
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(ParamError::OutOfRange {
            name,
            min: min as f64,
            max: max as f64,
            value: value as f64,
        })
    }
}

impl<T: Real> StateSpace<T> {
    /// Checks every dimension and entry.
    pub fn new(p: StateSpaceParams<'_, T>) -> Result<Self, ParamError> {
        let n = dimension("states", p.states, 1, MAX_STATES)?;
        let m = dimension("inputs", p.inputs, 1, MAX_CHANNELS)?;
        let outputs = dimension("outputs", p.outputs, 1, MAX_CHANNELS)?;
        let q = match p.e {
            None => m,
            Some(_) => dimension("disturbances", p.disturbances, 0, MAX_CHANNELS)?,
        };
        let zero = T::zero();
        let mut s = StateSpace {
            n,
            m,
            p: outputs,
            q,
            a: [zero; MAX_STATES * MAX_STATES],
            b: [zero; MAX_STATES * MAX_CHANNELS],
            e: [zero; MAX_STATES * MAX_CHANNELS],
            c: [zero; MAX_CHANNELS * MAX_STATES],
            d: [zero; MAX_CHANNELS * MAX_CHANNELS],
            feedthrough: false,
            channels: [&X[..n], &U[..m], &Y[..outputs], &D[..q]],
        };
        copy("a", p.a, n * n, &mut s.a)?;
        copy("b", p.b, n * m, &mut s.b)?;
        copy("e", p.e.unwrap_or(p.b), n * q, &mut s.e)?;
        copy("c", p.c, outputs * n, &mut s.c)?;
        if let Some(d) = p.d {
            copy("d", d, outputs * m, &mut s.d)?;
            s.feedthrough = s.d[..outputs * m].iter().any(|v| *v != zero);
        }
        Ok(s)
    }

    /// Names the channels (each table as long as its dimension).
    pub fn with_channels(mut self, channels: Channels) -> Result<Self, ParamError> {
        let given = [
            ("states", channels.states, self.n),
            ("inputs", channels.inputs, self.m),
            ("outputs", channels.outputs, self.p),
            ("disturbances", channels.disturbances, self.q),
        ];
        for (slot, (name, table, expected)) in self.channels.iter_mut().zip(given) {
            if let Some(table) = table {
                if table.len() != expected {
                    return Err(ParamError::WrongLength {
                        name,
                        expected,
                        found: table.len(),
                    });
                }
                *slot = table;
            }
        }
        Ok(self)
    }

    /// Whether `D ≠ 0` (the output rate then needs `u̇`, which the plant does not have).
    pub fn has_feedthrough(&self) -> bool {
        self.feedthrough
    }

    /// `(n, m, p, q)`.
    pub fn dimensions(&self) -> (usize, usize, usize, usize) {
        (self.n, self.m, self.p, self.q)
    }
}

impl<T: Real> Plant<T> for StateSpace<T> {
    fn states(&self) -> &'static [SignalInfo] {
        self.channels[0]
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        self.channels[1]
    }
    fn outputs(&self) -> &'static [SignalInfo] {
        self.channels[2]
    }
    fn disturbances(&self) -> &'static [SignalInfo] {
        self.channels[3]
    }
    fn rhs(&self, _t: T, x: &[T], u: &[T], w: &[T], dx: &mut [T]) {
        let (n, m, q) = (self.n, self.m, self.q);
        for i in 0..n {
            let mut acc = T::zero();
            for j in 0..n {
                acc = acc + self.a[i * n + j] * x[j];
            }
            for j in 0..m {
                acc = acc + self.b[i * m + j] * u[j];
            }
            for j in 0..q {
                acc = acc + self.e[i * q + j] * w[j];
            }
            dx[i] = acc;
        }
    }
    fn output(&self, _t: T, x: &[T], u: &[T], y: &mut [T]) {
        let (n, m) = (self.n, self.m);
        for (i, yi) in y.iter_mut().enumerate().take(self.p) {
            let mut acc = T::zero();
            for j in 0..n {
                acc = acc + self.c[i * n + j] * x[j];
            }
            for j in 0..m {
                acc = acc + self.d[i * m + j] * u[j];
            }
            *yi = acc;
        }
    }
    /// `C (A x + B u)` (see the module doc for what it leaves out).
    fn output_rate(&self, t: T, x: &[T], u: &[T], dy: &mut [T]) {
        let mut dx = [T::zero(); MAX_STATES];
        let w = [T::zero(); MAX_CHANNELS];
        self.rhs(t, x, u, &w[..self.q], &mut dx[..self.n]);
        let n = self.n;
        for (i, d) in dy.iter_mut().enumerate().take(self.p) {
            let mut acc = T::zero();
            for j in 0..n {
                acc = acc + self.c[i * n + j] * dx[j];
            }
            *d = acc;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::double_integrator::{DoubleIntegrator, DoubleIntegratorParams, IntegratorOutput};
    use crate::test_support::integrate_held;

    fn oscillator(e: Option<&[f64]>, d: Option<&[f64]>) -> StateSpace<f64> {
        StateSpace::new(StateSpaceParams {
            a: &[0.0, 1.0, -4.0, -0.4],
            b: &[0.0, 1.0],
            e,
            c: &[1.0, 0.0],
            d,
            states: 2,
            inputs: 1,
            outputs: 1,
            disturbances: 1,
        })
        .unwrap()
    }

    fn rk4(p: &StateSpace<f64>, x: &mut [f64; 2], u: f64, h: f64, steps: usize) {
        let w = [0.0; MAX_CHANNELS];
        let q = Plant::<f64>::disturbances(p).len();
        let end = integrate_held(p, x, &[u], &w[..q], h * steps as f64, h);
        x.copy_from_slice(&end);
    }

    #[test]
    fn reference_test_2_the_held_step_response() {
        let p = oscillator(None, None);
        let mut x = [1.0, 0.0];
        rk4(&p, &mut x, 1.0, 1e-5, 10_000);
        assert!((x[0] - 0.985_247_16).abs() < 1e-8, "{}", x[0]);
        assert!((x[1] + 0.292_122_65).abs() < 1e-8, "{}", x[1]);
    }

    #[test]
    fn reference_tests_3_and_4_equilibrium_and_output_rate() {
        let p = oscillator(None, None);
        let mut dx = [1.0; 2];
        p.rhs(0.0, &[0.25, 0.0], &[1.0], &[0.0], &mut dx);
        assert_eq!(dx, [0.0, 0.0]);
        let mut dy = [0.0];
        p.output_rate(0.0, &[0.3, -0.7], &[2.0], &mut dy);
        assert_eq!(dy, [-0.7]);
        assert!(!p.has_feedthrough());
        assert!(oscillator(Some(&[1.0, 0.0]), Some(&[1.0])).has_feedthrough());
        let unmatched = oscillator(Some(&[1.0, 0.0]), None);
        unmatched.rhs(0.0, &[0.0, 0.0], &[0.0], &[1.0], &mut dx);
        assert_eq!(dx, [1.0, 0.0]);
    }

    #[test]
    fn reference_test_5_the_undamped_oscillator_conserves_its_energy() {
        let p = StateSpace::new(StateSpaceParams {
            a: &[0.0, 1.0, -4.0, 0.0],
            b: &[0.0, 1.0],
            e: None,
            c: &[1.0, 0.0],
            d: None,
            states: 2,
            inputs: 1,
            outputs: 1,
            disturbances: 0,
        })
        .unwrap();
        let mut x = [0.5, 1.0];
        let energy = |x: &[f64; 2]| 4.0 * x[0] * x[0] + x[1] * x[1];
        let e0 = energy(&x);
        rk4(&p, &mut x, 0.0, 1e-3, 3000);
        assert!((energy(&x) - e0).abs() < 1e-9);
        let exact = 0.5 * (2.0f64 * 3.0).cos() + 0.5 * (2.0f64 * 3.0).sin();
        assert!((x[0] - exact).abs() < 1e-9);
    }

    #[test]
    fn a_state_space_built_from_the_chains_jacobians_is_the_chain() {
        // The double integrator's linearization (central differences of its rhs) as a
        // state-space plant gives the same rhs everywhere: the chain is linear.
        let chain = DoubleIntegrator::new(DoubleIntegratorParams {
            order: 3,
            output: IntegratorOutput::Position,
        })
        .unwrap();
        let (n, eps) = (3, 1e-6);
        let mut a = [0.0; 9];
        let mut b = [0.0; 3];
        let f =
            |x: &[f64], u: f64, dx: &mut [f64]| Plant::<f64>::rhs(&chain, 0.0, x, &[u], &[0.0], dx);
        for j in 0..n {
            let (mut xp, mut xm) = ([0.2, -0.1, 0.4], [0.2, -0.1, 0.4]);
            xp[j] += eps;
            xm[j] -= eps;
            let (mut fp, mut fm) = ([0.0; 3], [0.0; 3]);
            f(&xp, 0.3, &mut fp);
            f(&xm, 0.3, &mut fm);
            for i in 0..n {
                a[i * n + j] = (fp[i] - fm[i]) / (2.0 * eps);
            }
        }
        let (mut fp, mut fm) = ([0.0; 3], [0.0; 3]);
        f(&[0.2, -0.1, 0.4], 0.3 + eps, &mut fp);
        f(&[0.2, -0.1, 0.4], 0.3 - eps, &mut fm);
        for i in 0..n {
            b[i] = (fp[i] - fm[i]) / (2.0 * eps);
        }
        let ss = StateSpace::new(StateSpaceParams {
            a: &a,
            b: &b,
            e: None,
            c: &[1.0, 0.0, 0.0],
            d: None,
            states: 3,
            inputs: 1,
            outputs: 1,
            disturbances: 0,
        })
        .unwrap();
        for (x, u, w) in [([1.0, 2.0, 3.0], 0.5, 0.25), ([-4.0, 0.1, 7.0], -2.0, 1.0)] {
            let (mut d1, mut d2) = ([0.0; 3], [0.0; 3]);
            Plant::<f64>::rhs(&chain, 0.0, &x, &[u], &[w], &mut d1);
            ss.rhs(0.0, &x, &[u], &[w], &mut d2);
            for i in 0..3 {
                assert!((d1[i] - d2[i]).abs() < 1e-9, "{d1:?} vs {d2:?}");
            }
        }
    }

    #[test]
    fn dimensions_and_entries_are_checked() {
        let e = StateSpace::new(StateSpaceParams {
            a: &[0.0, 1.0, -4.0],
            b: &[0.0, 1.0],
            e: None,
            c: &[1.0, 0.0],
            d: None,
            states: 2,
            inputs: 1,
            outputs: 1,
            disturbances: 0,
        })
        .unwrap_err();
        assert_eq!(
            e,
            ParamError::WrongLength {
                name: "a",
                expected: 4,
                found: 3
            }
        );
        let e = StateSpace::new(StateSpaceParams {
            a: &[0.0, 1.0, -4.0, f64::NAN],
            b: &[0.0, 1.0],
            e: None,
            c: &[1.0, 0.0],
            d: None,
            states: 2,
            inputs: 1,
            outputs: 1,
            disturbances: 0,
        })
        .unwrap_err();
        assert_eq!(e.name(), "a");
        let e = StateSpace::<f64>::new(StateSpaceParams {
            a: &[],
            b: &[],
            e: None,
            c: &[],
            d: None,
            states: 13,
            inputs: 1,
            outputs: 1,
            disturbances: 0,
        })
        .unwrap_err();
        assert_eq!(e.name(), "states");
    }
}
