//! The actuator chain: `u_a = dynamics(rate_limit(saturate(u_c)))`, per input channel.
//!
//! Saturation is static. The rate limit acts once per integration step (the command is then
//! held over the step): a continuous rate limiter would need its own fast state, and per-step
//! limiting is what a digital drive does. The dynamics have unit DC gain and start at rest.

use slidemode_core::functions::clamp_symmetric;

/// Actuator dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Dynamics {
    /// `1/(τ s + 1)`, one state.
    FirstOrder { time_constant: f64 },
    /// `ωn²/(s² + 2ζωn s + ωn²)`, two states (position, rate).
    SecondOrder {
        natural_frequency: f64,
        damping: f64,
    },
}

impl Dynamics {
    pub fn states_per_channel(&self) -> usize {
        match self {
            Dynamics::FirstOrder { .. } => 1,
            Dynamics::SecondOrder { .. } => 2,
        }
    }
}

/// The actuator stage.
#[derive(Debug, Clone)]
pub(crate) struct Actuator {
    pub saturation: Option<f64>,
    pub rate_limit: Option<f64>,
    pub dynamics: Option<Dynamics>,
    /// The rate-limited command, held over the current step.
    pub held: Vec<f64>,
    pub dt: f64,
}

impl Actuator {
    pub fn state_dim(&self, channels: usize) -> usize {
        self.dynamics
            .map_or(0, |d| d.states_per_channel() * channels)
    }

    #[inline(always)]
    fn saturate(&self, v: f64) -> f64 {
        match self.saturation {
            Some(limit) => clamp_symmetric(v, limit),
            None => v,
        }
    }

    /// The command entering the dynamics.
    #[inline(always)]
    pub fn command(&self, u_c: &[f64], u_cmd: &mut [f64]) {
        if self.rate_limit.is_some() {
            crate::engine::short_copy::copy(u_cmd, &self.held);
        } else {
            for (c, u) in u_cmd.iter_mut().zip(u_c) {
                *c = self.saturate(*u);
            }
        }
    }

    /// The input applied to the plant.
    #[inline(always)]
    pub fn output(&self, xa: &[f64], u_cmd: &[f64], u_a: &mut [f64]) {
        match self.dynamics {
            None => crate::engine::short_copy::copy(u_a, u_cmd),
            Some(d) => {
                let per = d.states_per_channel();
                for (i, u) in u_a.iter_mut().enumerate() {
                    *u = xa[per * i];
                }
            }
        }
    }

    #[inline(always)]
    pub fn derivative(&self, xa: &[f64], u_cmd: &[f64], dxa: &mut [f64]) {
        match self.dynamics {
            None => {}
            Some(Dynamics::FirstOrder { time_constant }) => {
                for i in 0..u_cmd.len() {
                    dxa[i] = (u_cmd[i] - xa[i]) / time_constant;
                }
            }
            Some(Dynamics::SecondOrder {
                natural_frequency: wn,
                damping: z,
            }) => {
                for i in 0..u_cmd.len() {
                    let (p, v) = (xa[2 * i], xa[2 * i + 1]);
                    dxa[2 * i] = v;
                    dxa[2 * i + 1] = wn * wn * (u_cmd[i] - p) - 2.0 * z * wn * v;
                }
            }
        }
    }

    /// Once per step: moves the held command toward the saturated `u_c` by at most `R·dt`.
    pub fn sample(&mut self, u_c: &[f64]) {
        let Some(rate) = self.rate_limit else { return };
        let max_change = rate * self.dt;
        for i in 0..u_c.len() {
            let target = self.saturate(u_c[i]);
            self.held[i] += clamp_symmetric(target - self.held[i], max_change);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation_then_rate_limit() {
        let mut a = Actuator {
            saturation: Some(2.0),
            rate_limit: Some(10.0),
            dynamics: None,
            held: vec![0.0],
            dt: 0.05,
        };
        let mut cmd = [0.0];
        for expected in [0.5, 1.0, 1.5, 2.0, 2.0] {
            a.sample(&[100.0]);
            a.command(&[100.0], &mut cmd);
            assert!((cmd[0] - expected).abs() < 1e-12);
        }
    }

    #[test]
    fn second_order_has_unit_dc_gain() {
        let a = Actuator {
            saturation: None,
            rate_limit: None,
            dynamics: Some(Dynamics::SecondOrder {
                natural_frequency: 10.0,
                damping: 0.7,
            }),
            held: vec![0.0],
            dt: 1e-3,
        };
        let mut dx = [0.0; 2];
        a.derivative(&[3.0, 0.0], &[3.0], &mut dx);
        assert_eq!(dx, [0.0, 0.0]);
    }
}
