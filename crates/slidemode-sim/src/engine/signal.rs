//! Time functions for references, disturbances and test signals, each with its first five
//! derivatives.
//!
//! | kind | value | keys |
//! |---|---|---|
//! | `constant` | `value` | `value` |
//! | `step` | `initial` before `time`, `final` after | `time`, `initial`, `final` |
//! | `ramp` | `slope · max(t − start, 0)` | `slope`, `start` |
//! | `sine` | `offset + amplitude · sin(angular_frequency · t + phase)` | `amplitude`, `angular_frequency` [rad/s], `phase` \[rad\], `offset` |
//! | `square` | `offset ± amplitude`, `+` on the first half of each period after `delay` | `amplitude`, `period` \[s\], `offset`, `delay` \[s\] |
//! | `chirp` | `amplitude · sin(ω0 t + ½ β t² + phase)` | `amplitude`, `initial_angular_frequency` ω0 [rad/s], `sweep_rate` β [rad/s^2], `phase` |
//! | `polynomial` | `Σ c_j t^j` | `coefficients` (c_0 first) |
//! | `piecewise_polynomial` | `Σ c_j (t − start)^j` on each piece, up to the next piece's start | `pieces = [{ start, coefficients }]` |
//! | `sum` | sum of `terms` | `terms` |
//! | `third_order_filter` | `xr''' + 3a xr'' + 3a² xr' + a³ xr = a³ ρ(t)` (aguilar2012 §2) | `pole` a [1/s], `input` ρ, `initial_state` |
//!
//! Every stateless signal gives its value and first five derivatives exactly ([`Derivatives`]),
//! enough to measure a fifth-order differentiator's error. Steps, squares and polynomial pieces
//! are differentiated between their jumps (the jumps themselves are not). The filter has state;
//! the loop integrates it with the plant, so it may only stand at the top of a reference, not
//! inside a sum or a disturbance; it provides derivatives up to the third.

use serde::Deserialize;

use crate::language::error::ScenarioError;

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
    /// A linear chirp: a sinusoid whose angular frequency grows linearly.
    Chirp {
        /// Amplitude [signal unit].
        amplitude: f64,
        /// Angular frequency at t = 0 [rad/s].
        initial_angular_frequency: f64,
        /// Growth of the angular frequency [rad/s^2].
        sweep_rate: f64,
        /// Phase \[rad\].
        #[serde(default)]
        phase: f64,
    },
    /// A polynomial in t.
    Polynomial {
        /// `c_0, c_1, ...` [signal unit/s^j].
        coefficients: Vec<f64>,
    },
    /// Polynomial pieces, each in local time `t − start`, in increasing `start` order.
    PiecewisePolynomial {
        /// The pieces; the first also covers times before its start.
        pieces: Vec<PolynomialPiece>,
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

/// One piece of a `piecewise_polynomial`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolynomialPiece {
    /// Start time \[s\].
    pub start: f64,
    /// Coefficients in local time `t − start`, c_0 first.
    pub coefficients: Vec<f64>,
}

/// Highest derivative every stateless signal provides.
pub const MAX_DERIVATIVE: usize = 5;

/// Value and derivatives `[f, f', f'', f^(3), f^(4), f^(5)]`.
pub type Derivatives = [f64; MAX_DERIVATIVE + 1];

fn constant(v: f64) -> Derivatives {
    let mut out = [0.0; MAX_DERIVATIVE + 1];
    out[0] = v;
    out
}

/// Value and derivatives up to `max_order` of `Σ c_j τ^j` at τ (Horner form for each
/// derivative); higher entries are 0.
fn polynomial(coefficients: &[f64], tau: f64, max_order: usize) -> Derivatives {
    let mut out = [0.0; MAX_DERIVATIVE + 1];
    for (order, o) in out.iter_mut().enumerate().take(max_order + 1) {
        let mut acc = 0.0;
        for j in (order..coefficients.len()).rev() {
            // j! / (j − order)!
            let falling: f64 = ((j - order + 1)..=j).map(|m| m as f64).product();
            acc = acc * tau + coefficients[j] * falling;
        }
        *o = acc;
    }
    out
}

/// Value and derivatives of `A sin(g(t))`, `g = phase + ω0 t + ½ β t²`, by Taylor-mode
/// differentiation: with the Taylor coefficients g_k, s_k, c_k of g, sin g, cos g at t,
/// `s_k = (1/k) Σ_{j=1..k} j g_j c_{k−j}`, `c_k = −(1/k) Σ j g_j s_{k−j}`, and `f^(k) = k! A s_k`.
/// Orders above `max_order` are left 0 (the value alone needs one `sin`, not `sin_cos`).
fn chirp(amplitude: f64, w0: f64, beta: f64, phase: f64, t: f64, max_order: usize) -> Derivatives {
    // One monomorphic copy per order: the recursion unrolls and its divisions by 1 and 2 fold,
    // with the same operations in the same order (the same bits) as the loop over `max_order`.
    match max_order {
        0 => chirp_to::<0>(amplitude, w0, beta, phase, t),
        1 => chirp_to::<1>(amplitude, w0, beta, phase, t),
        2 => chirp_to::<2>(amplitude, w0, beta, phase, t),
        3 => chirp_to::<3>(amplitude, w0, beta, phase, t),
        4 => chirp_to::<4>(amplitude, w0, beta, phase, t),
        _ => chirp_to::<MAX_DERIVATIVE>(amplitude, w0, beta, phase, t),
    }
}

#[inline(always)]
fn chirp_to<const N: usize>(amplitude: f64, w0: f64, beta: f64, phase: f64, t: f64) -> Derivatives {
    let max_order = N;
    let g = [
        phase + w0 * t + 0.5 * beta * t * t,
        w0 + beta * t,
        0.5 * beta,
    ];
    let (mut sc, mut cc) = ([0.0; MAX_DERIVATIVE + 1], [0.0; MAX_DERIVATIVE + 1]);
    if max_order == 0 {
        sc[0] = g[0].sin();
    } else {
        (sc[0], cc[0]) = g[0].sin_cos();
    }
    for k in 1..=max_order {
        let (mut sk, mut ck) = (0.0, 0.0);
        for j in 1..=k.min(2) {
            sk += j as f64 * g[j] * cc[k - j];
            ck -= j as f64 * g[j] * sc[k - j];
        }
        sc[k] = sk / k as f64;
        cc[k] = ck / k as f64;
    }
    let mut out = [0.0; MAX_DERIVATIVE + 1];
    let mut factorial = 1.0;
    for k in 0..=max_order {
        if k > 0 {
            factorial *= k as f64;
        }
        out[k] = amplitude * factorial * sc[k];
    }
    out
}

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

fn coefficients_ok(path: &str, c: &[f64]) -> Result<(), ScenarioError> {
    if c.is_empty() {
        return Err(ScenarioError::new(
            path,
            "needs at least one coefficient (c_0 first)",
        ));
    }
    for (i, v) in c.iter().enumerate() {
        if !v.is_finite() {
            return Err(ScenarioError::new(
                format!("{path}[{i}]"),
                format!("must be a finite number, got {v}"),
            ));
        }
    }
    Ok(())
}

/// The most terms the signals of one scenario may evaluate per step (every leaf of a sum, every
/// polynomial coefficient and piece): a bound on the work of one step, far above any test
/// signal (a Fourier series of a thousand harmonics is 1000 terms).
pub const MAX_TERMS_PER_STEP: usize = 10_000;

/// The terms a step's signals cost, in [`SignalSpec::terms`], per equivalent plain step: a
/// step of a typical loop costs about as much as this many term evaluations.
pub const TERMS_PER_STEP_EQUIVALENT: u64 = 32;

/// Checks the work the scenario's `signals` (path, spec) add to each of `steps` steps: at
/// most [`MAX_TERMS_PER_STEP`] terms, and `steps × (1 + terms / 32)` within `max_steps` (so
/// `simulation.max_steps` bounds the run's work, not only its step count).
pub fn check_work(
    signals: &[(String, &SignalSpec)],
    steps: u64,
    max_steps: u64,
) -> Result<(), ScenarioError> {
    let mut total = 0usize;
    for (path, s) in signals {
        let terms = s.terms();
        total = total.saturating_add(terms);
        if total > MAX_TERMS_PER_STEP {
            return Err(ScenarioError::new(
                path.as_str(),
                format!(
                    "the signals evaluate {} terms per step (this one {terms}); at most \
                     {MAX_TERMS_PER_STEP} (terms of sums, polynomial coefficients and pieces)",
                    if total == usize::MAX {
                        "too many".to_string()
                    } else {
                        total.to_string()
                    }
                ),
            ));
        }
    }
    let work = steps.saturating_add(steps.saturating_mul(total as u64) / TERMS_PER_STEP_EQUIVALENT);
    if work > max_steps {
        return Err(ScenarioError::new(
            "simulation.duration",
            format!(
                "{steps} steps whose signals evaluate {total} terms each are the work of {work} \
                 plain steps (one step ≈ {TERMS_PER_STEP_EQUIVALENT} terms), more than \
                 simulation.max_steps = {max_steps}; shorten the run or the signals, or raise \
                 max_steps if it is meant"
            ),
        ));
    }
    Ok(())
}

impl SignalSpec {
    /// The terms one evaluation costs: 1 for an elementary signal, a polynomial's coefficients,
    /// a piecewise polynomial's pieces (searched) and longest coefficients, a sum's terms'
    /// terms, a filter's input's plus one.
    pub fn terms(&self) -> usize {
        match self {
            SignalSpec::Polynomial { coefficients } => coefficients.len().max(1),
            SignalSpec::PiecewisePolynomial { pieces } => pieces.len().saturating_add(
                pieces
                    .iter()
                    .map(|p| p.coefficients.len())
                    .max()
                    .unwrap_or(0),
            ),
            SignalSpec::Sum { terms } => terms
                .iter()
                .fold(0usize, |n, t| n.saturating_add(t.terms()))
                .max(1),
            SignalSpec::ThirdOrderFilter { input, .. } => input.terms().saturating_add(1),
            _ => 1,
        }
    }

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
            SignalSpec::Chirp {
                amplitude,
                initial_angular_frequency,
                sweep_rate,
                phase,
            } => {
                finite(path, "amplitude", *amplitude)?;
                finite(
                    path,
                    "initial_angular_frequency",
                    *initial_angular_frequency,
                )?;
                finite(path, "sweep_rate", *sweep_rate)?;
                finite(path, "phase", *phase)
            }
            SignalSpec::Polynomial { coefficients } => {
                coefficients_ok(&format!("{path}.coefficients"), coefficients)
            }
            SignalSpec::PiecewisePolynomial { pieces } => {
                if pieces.is_empty() {
                    return Err(ScenarioError::new(
                        format!("{path}.pieces"),
                        "needs at least one piece",
                    ));
                }
                for (i, piece) in pieces.iter().enumerate() {
                    let at = format!("{path}.pieces[{i}]");
                    finite(&at, "start", piece.start)?;
                    coefficients_ok(&format!("{at}.coefficients"), &piece.coefficients)?;
                    if i > 0 && piece.start <= pieces[i - 1].start {
                        return Err(ScenarioError::new(
                            format!("{at}.start"),
                            format!(
                                "pieces must start in increasing order; {} does not follow {}",
                                piece.start,
                                pieces[i - 1].start
                            ),
                        ));
                    }
                }
                Ok(())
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
                         (not a term of a sum, a filter input, a disturbance or a test signal)",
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

    /// Value and derivatives at `t` of a stateless signal (a filter's come from its loop states).
    pub fn eval(&self, t: f64) -> Derivatives {
        self.eval_to(t, MAX_DERIVATIVE)
    }

    /// The value alone at `t`: bit-identical to `self.eval_to(t, 0)[0]` (the same operations
    /// in the same order) without building the derivative arrays (disturbances and filter
    /// inputs read only the value).
    pub fn value(&self, t: f64) -> f64 {
        match self {
            SignalSpec::Constant { value } => *value,
            SignalSpec::Step {
                time,
                initial,
                final_value,
            } => {
                if t < *time {
                    *initial
                } else {
                    *final_value
                }
            }
            SignalSpec::Ramp { slope, start } => {
                if t < *start {
                    0.0
                } else {
                    polynomial(&[0.0, *slope], t - start, 0)[0]
                }
            }
            SignalSpec::Sine {
                amplitude,
                angular_frequency,
                phase,
                offset,
            } => chirp_to::<0>(*amplitude, *angular_frequency, 0.0, *phase, t)[0] + offset,
            SignalSpec::Square { .. } => self.eval_to(t, 0)[0],
            SignalSpec::Chirp {
                amplitude,
                initial_angular_frequency,
                sweep_rate,
                phase,
            } => chirp_to::<0>(
                *amplitude,
                *initial_angular_frequency,
                *sweep_rate,
                *phase,
                t,
            )[0],
            SignalSpec::Polynomial { coefficients } => polynomial(coefficients, t, 0)[0],
            SignalSpec::PiecewisePolynomial { .. } => self.eval_to(t, 0)[0],
            SignalSpec::Sum { terms } => {
                let mut v = 0.0;
                for term in terms {
                    v += term.value(t);
                }
                v
            }
            SignalSpec::ThirdOrderFilter { input, .. } => input.value(t),
        }
    }

    /// Value and derivatives up to `max_order` at `t` (higher entries 0): the loop evaluates
    /// each signal only to the order it reads. Entries up to `max_order` are bit-identical to
    /// [`Self::eval`]'s.
    pub fn eval_to(&self, t: f64, max_order: usize) -> Derivatives {
        let n = max_order.min(MAX_DERIVATIVE);
        match self {
            SignalSpec::Constant { value } => constant(*value),
            SignalSpec::Step {
                time,
                initial,
                final_value,
            } => constant(if t < *time { *initial } else { *final_value }),
            SignalSpec::Ramp { slope, start } => {
                if t < *start {
                    constant(0.0)
                } else {
                    polynomial(&[0.0, *slope], t - start, n)
                }
            }
            SignalSpec::Sine {
                amplitude,
                angular_frequency,
                phase,
                offset,
            } => {
                let mut out = chirp(*amplitude, *angular_frequency, 0.0, *phase, t, n);
                out[0] += offset;
                out
            }
            SignalSpec::Square {
                amplitude,
                period,
                offset,
                delay,
            } => {
                let phase = ((t - delay) / period).rem_euclid(1.0);
                constant(offset + if phase < 0.5 { *amplitude } else { -amplitude })
            }
            SignalSpec::Chirp {
                amplitude,
                initial_angular_frequency,
                sweep_rate,
                phase,
            } => chirp(
                *amplitude,
                *initial_angular_frequency,
                *sweep_rate,
                *phase,
                t,
                n,
            ),
            SignalSpec::Polynomial { coefficients } => polynomial(coefficients, t, n),
            SignalSpec::PiecewisePolynomial { pieces } => {
                let i = pieces.iter().rposition(|p| p.start <= t).unwrap_or(0);
                polynomial(&pieces[i].coefficients, t - pieces[i].start, n)
            }
            SignalSpec::Sum { terms } => {
                let mut out = [0.0; MAX_DERIVATIVE + 1];
                for term in terms {
                    for (o, v) in out.iter_mut().zip(term.eval_to(t, n)) {
                        *o += v;
                    }
                }
                out
            }
            // Validation keeps filters out of stateless positions; their value comes from states.
            SignalSpec::ThirdOrderFilter { input, .. } => input.eval_to(t, n),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn value_is_the_first_entry_of_eval_to_bit_for_bit() {
        let sine = |a: f64, w: f64, p: f64, o: f64| SignalSpec::Sine {
            amplitude: a,
            angular_frequency: w,
            phase: p,
            offset: o,
        };
        let signals = [
            SignalSpec::Constant { value: -0.0 },
            SignalSpec::Step {
                time: 0.3,
                initial: 1.0,
                final_value: -2.0,
            },
            SignalSpec::Ramp {
                slope: 1.7,
                start: 0.2,
            },
            sine(0.5, 5.0, std::f64::consts::FRAC_PI_2, 0.0),
            sine(-1.3, 0.7, 0.1, 0.25),
            SignalSpec::Square {
                amplitude: 0.2,
                period: 0.7,
                offset: 0.1,
                delay: 0.05,
            },
            SignalSpec::Chirp {
                amplitude: 2.0,
                initial_angular_frequency: 1.0,
                sweep_rate: 0.3,
                phase: 0.4,
            },
            SignalSpec::Polynomial {
                coefficients: vec![1.0, -2.0, 0.5, 0.125],
            },
            SignalSpec::PiecewisePolynomial {
                pieces: vec![
                    PolynomialPiece {
                        start: 0.0,
                        coefficients: vec![0.0, 1.0],
                    },
                    PolynomialPiece {
                        start: 0.5,
                        coefficients: vec![0.5, 0.0, -3.0],
                    },
                ],
            },
            SignalSpec::Sum {
                terms: vec![
                    SignalSpec::Constant { value: 0.84 },
                    sine(0.2, 0.2, 0.0, 0.0),
                    sine(0.5, 2.0, 0.0, -0.0),
                ],
            },
        ];
        for s in &signals {
            for k in 0..2000 {
                let t = k as f64 * 1.37e-3 - 0.01;
                assert_eq!(
                    s.value(t).to_bits(),
                    s.eval_to(t, 0)[0].to_bits(),
                    "{s:?} at {t}"
                );
            }
        }
    }

    fn check_against_finite_differences(s: &SignalSpec, times: &[f64]) {
        let h = 1e-4;
        for &t in times {
            let d = s.eval(t);
            for order in 0..MAX_DERIVATIVE {
                let fd = (s.eval(t + h)[order] - s.eval(t - h)[order]) / (2.0 * h);
                assert_relative_eq!(fd, d[order + 1], epsilon = 1e-5, max_relative = 1e-6);
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let signals = [
            SignalSpec::Sine {
                amplitude: 0.5,
                angular_frequency: 2.0,
                phase: 0.3,
                offset: 1.0,
            },
            SignalSpec::Chirp {
                amplitude: 0.3,
                initial_angular_frequency: 1.0,
                sweep_rate: 0.5,
                phase: 0.2,
            },
            SignalSpec::Polynomial {
                coefficients: vec![1.0, -2.0, 0.5, 0.25, -0.1, 0.03, 0.01],
            },
            SignalSpec::PiecewisePolynomial {
                pieces: vec![
                    PolynomialPiece {
                        start: 0.0,
                        coefficients: vec![0.0, 1.0, 0.5],
                    },
                    PolynomialPiece {
                        start: 2.0,
                        coefficients: vec![4.0, 3.0, 0.0, -0.2],
                    },
                ],
            },
        ];
        for s in &signals {
            check_against_finite_differences(s, &[0.6, 1.3, 2.7]);
        }
        // Local time in the second piece: f(2.5) = 4 + 3·0.5 − 0.2·0.125.
        assert_relative_eq!(signals[3].eval(2.5)[0], 4.0 + 1.5 - 0.025, epsilon = 1e-12);
        // Closed forms: the sine's fifth derivative, the chirp's first.
        assert_relative_eq!(
            signals[0].eval(0.7)[5],
            0.5 * 32.0 * (1.4_f64 + 0.3).cos(),
            epsilon = 1e-12
        );
        assert_relative_eq!(
            signals[1].eval(0.0)[1],
            0.3 * (0.2_f64).cos(),
            epsilon = 1e-12
        );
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
    fn sum_adds_and_bad_signals_are_refused_with_paths() {
        let s = SignalSpec::Sum {
            terms: vec![
                SignalSpec::Constant { value: 1.0 },
                SignalSpec::Ramp {
                    slope: 2.0,
                    start: 0.0,
                },
            ],
        };
        assert_eq!(s.eval(0.5), [2.0, 2.0, 0.0, 0.0, 0.0, 0.0]);
        let nested = SignalSpec::Sum {
            terms: vec![SignalSpec::ThirdOrderFilter {
                pole: 20.0,
                input: Box::new(SignalSpec::Constant { value: 1.0 }),
                initial_state: None,
            }],
        };
        assert_eq!(
            nested.validate("reference[0]", true).unwrap_err().path,
            "reference[0].terms[0]"
        );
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
        let unordered = SignalSpec::PiecewisePolynomial {
            pieces: vec![
                PolynomialPiece {
                    start: 1.0,
                    coefficients: vec![0.0],
                },
                PolynomialPiece {
                    start: 1.0,
                    coefficients: vec![1.0],
                },
            ],
        };
        assert_eq!(
            unordered.validate("signal", false).unwrap_err().path,
            "signal.pieces[1].start"
        );
        let empty = SignalSpec::Polynomial {
            coefficients: vec![],
        };
        assert_eq!(
            empty.validate("signal", false).unwrap_err().path,
            "signal.coefficients"
        );
    }
}
