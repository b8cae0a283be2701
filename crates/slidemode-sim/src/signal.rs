//! Time functions for references and disturbances, each with its first three derivatives.
//!
//! | kind | value | keys |
//! |---|---|---|
//! | `constant` | `value` | `value` |
//! | `step` | `initial` before `time`, `final` after | `time`, `initial`, `final` |
//! | `ramp` | `slope · max(t − start, 0)` | `slope`, `start` |
//! | `sine` | `offset + amplitude · sin(angular_frequency · t + phase)` | `amplitude`, `angular_frequency` [rad/s], `phase` \[rad\], `offset` |
//! | `square` | `offset ± amplitude`, `+` on the first half of each period after `delay` | `amplitude`, `period` \[s\], `offset`, `delay` \[s\] |
//! | `sum` | sum of `terms` | `terms` |
//! | `third_order_filter` | `xr''' + 3a xr'' + 3a² xr' + a³ xr = a³ ρ(t)` (aguilar2012 §2) | `pole` a [1/s], `input` ρ, `initial_state` |
//!
//! Derivatives of steps and squares are zero between jumps (the jumps are not differentiated).
//! The filter has state; the loop integrates it with the plant, so it may only stand at the top
//! of a reference, not inside a sum or a disturbance.

use serde::Deserialize;

use crate::error::ScenarioError;

/// A signal as written in a scenario (`kind = "sine"`, ...).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SignalSpec {
    /// A constant.
    Constant {
        /// The value [signal unit].
        value: f64,
    },
    /// A step at `time`.
    Step {
        /// Step instant \[s\].
        time: f64,
        /// Value before the step.
        initial: f64,
        /// Value from the step on.
        #[serde(rename = "final")]
        final_value: f64,
    },
    /// A ramp starting at `start`.
    Ramp {
        /// Slope [signal unit/s].
        slope: f64,
        /// Start time \[s\].
        #[serde(default)]
        start: f64,
    },
    /// A sinusoid.
    Sine {
        /// Amplitude [signal unit].
        amplitude: f64,
        /// Angular frequency [rad/s].
        angular_frequency: f64,
        /// Phase \[rad\].
        #[serde(default)]
        phase: f64,
        /// Offset [signal unit].
        #[serde(default)]
        offset: f64,
    },
    /// A square wave.
    Square {
        /// Half peak-to-peak [signal unit].
        amplitude: f64,
        /// Period \[s\].
        period: f64,
        /// Offset [signal unit].
        #[serde(default)]
        offset: f64,
        /// Start of the first positive half period \[s\].
        #[serde(default)]
        delay: f64,
    },
    /// A sum of signals.
    Sum {
        /// The terms.
        terms: Vec<SignalSpec>,
    },
    /// The third-order reference filter of aguilar2012 §2 (stateful; top level of a reference only).
    ThirdOrderFilter {
        /// Triple pole `a` [1/s], > 0.
        pole: f64,
        /// The filtered signal ρ(t).
        input: Box<SignalSpec>,
        /// `(xr, xr', xr'')` at t = 0; default rest at zero.
        #[serde(default)]
        initial_state: Option<[f64; 3]>,
    },
}

/// `[value, first, second, third derivative]`.
pub type Derivatives = [f64; 4];

fn finite(path: &str, key: &str, v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ScenarioError::new(
            format!("{path}.{key}"),
            format!("must be a finite number, got {v}"),
        ))
    }
}

fn positive(path: &str, key: &str, v: f64) -> Result<(), ScenarioError> {
    finite(path, key, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::new(
            format!("{path}.{key}"),
            format!("must be positive (> 0), got {v}"),
        ))
    }
}

impl SignalSpec {
    /// Checks every number; `allow_filter` says whether a `third_order_filter` may stand here.
    pub fn validate(&self, path: &str, allow_filter: bool) -> Result<(), ScenarioError> {
        match self {
            SignalSpec::Constant { value } => finite(path, "value", *value),
            SignalSpec::Step {
                time,
                initial,
                final_value,
            } => {
                finite(path, "time", *time)?;
                finite(path, "initial", *initial)?;
                finite(path, "final", *final_value)
            }
            SignalSpec::Ramp { slope, start } => {
                finite(path, "slope", *slope)?;
                finite(path, "start", *start)
            }
            SignalSpec::Sine {
                amplitude,
                angular_frequency,
                phase,
                offset,
            } => {
                finite(path, "amplitude", *amplitude)?;
                finite(path, "angular_frequency", *angular_frequency)?;
                finite(path, "phase", *phase)?;
                finite(path, "offset", *offset)
            }
            SignalSpec::Square {
                amplitude,
                period,
                offset,
                delay,
            } => {
                finite(path, "amplitude", *amplitude)?;
                positive(path, "period", *period)?;
                finite(path, "offset", *offset)?;
                finite(path, "delay", *delay)
            }
            SignalSpec::Sum { terms } => {
                if terms.is_empty() {
                    return Err(ScenarioError::new(
                        format!("{path}.terms"),
                        "a sum needs at least one term",
                    ));
                }
                for (i, term) in terms.iter().enumerate() {
                    term.validate(&format!("{path}.terms[{i}]"), false)?;
                }
                Ok(())
            }
            SignalSpec::ThirdOrderFilter {
                pole,
                input,
                initial_state,
            } => {
                if !allow_filter {
                    return Err(ScenarioError::new(
                        path,
                        "a third_order_filter has state and may only be a whole reference channel \
                         (not a term of a sum, a filter input, or a disturbance)",
                    ));
                }
                positive(path, "pole", *pole)?;
                input.validate(&format!("{path}.input"), false)?;
                if let Some(x0) = initial_state {
                    for (i, v) in x0.iter().enumerate() {
                        finite(path, &format!("initial_state[{i}]"), *v)?;
                    }
                }
                Ok(())
            }
        }
    }

    /// Value and derivatives at `t` of a stateless signal (a filter's are its loop states).
    pub fn eval(&self, t: f64) -> Derivatives {
        match self {
            SignalSpec::Constant { value } => [*value, 0.0, 0.0, 0.0],
            SignalSpec::Step {
                time,
                initial,
                final_value,
            } => [
                if t < *time { *initial } else { *final_value },
                0.0,
                0.0,
                0.0,
            ],
            SignalSpec::Ramp { slope, start } => {
                if t < *start {
                    [0.0; 4]
                } else {
                    [slope * (t - start), *slope, 0.0, 0.0]
                }
            }
            SignalSpec::Sine {
                amplitude: a,
                angular_frequency: w,
                phase,
                offset,
            } => {
                let (s, c) = (w * t + phase).sin_cos();
                [
                    offset + a * s,
                    a * w * c,
                    -a * w * w * s,
                    -a * w * w * w * c,
                ]
            }
            SignalSpec::Square {
                amplitude,
                period,
                offset,
                delay,
            } => {
                let phase = ((t - delay) / period).rem_euclid(1.0);
                let v = if phase < 0.5 { *amplitude } else { -amplitude };
                [offset + v, 0.0, 0.0, 0.0]
            }
            SignalSpec::Sum { terms } => {
                let mut out = [0.0; 4];
                for term in terms {
                    let d = term.eval(t);
                    for (o, v) in out.iter_mut().zip(d) {
                        *o += v;
                    }
                }
                out
            }
            // Validation keeps filters out of stateless positions; their value comes from states.
            SignalSpec::ThirdOrderFilter { input, .. } => input.eval(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn sine_derivatives_match_finite_differences() {
        let s = SignalSpec::Sine {
            amplitude: 0.5,
            angular_frequency: 2.0,
            phase: 0.3,
            offset: 1.0,
        };
        let h = 1e-5;
        for &t in &[0.0, 0.7, 3.1] {
            let d = s.eval(t);
            for order in 0..3 {
                let fd = (s.eval(t + h)[order] - s.eval(t - h)[order]) / (2.0 * h);
                assert_relative_eq!(fd, d[order + 1], epsilon = 1e-6);
            }
        }
    }

    #[test]
    fn square_and_step_levels() {
        let sq = SignalSpec::Square {
            amplitude: 0.03,
            period: 4.0,
            offset: 0.0,
            delay: 0.0,
        };
        assert_eq!(sq.eval(1.0)[0], 0.03);
        assert_eq!(sq.eval(3.0)[0], -0.03);
        assert_eq!(sq.eval(5.0)[0], 0.03);
        let st = SignalSpec::Step {
            time: 1.0,
            initial: 0.0,
            final_value: 2.0,
        };
        assert_eq!(st.eval(0.999)[0], 0.0);
        assert_eq!(st.eval(1.0)[0], 2.0);
    }

    #[test]
    fn sum_adds_and_filters_are_refused_inside() {
        let s = SignalSpec::Sum {
            terms: vec![
                SignalSpec::Constant { value: 1.0 },
                SignalSpec::Ramp {
                    slope: 2.0,
                    start: 0.0,
                },
            ],
        };
        assert_eq!(s.eval(0.5), [2.0, 2.0, 0.0, 0.0]);
        let nested = SignalSpec::Sum {
            terms: vec![SignalSpec::ThirdOrderFilter {
                pole: 20.0,
                input: Box::new(SignalSpec::Constant { value: 1.0 }),
                initial_state: None,
            }],
        };
        let err = nested.validate("reference[0]", true).unwrap_err();
        assert_eq!(err.path, "reference[0].terms[0]");
        let bad = SignalSpec::Square {
            amplitude: 1.0,
            period: -1.0,
            offset: 0.0,
            delay: 0.0,
        };
        assert_eq!(
            bad.validate("reference[1]", true).unwrap_err().path,
            "reference[1].period"
        );
    }
}
