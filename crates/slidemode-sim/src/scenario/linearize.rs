//! The linear model of a scenario's plant at an operating point, by automatic differentiation
//! (`slidemode linearize`):
//!
//! `δẋ = A δx + B δu + E δw`, `δy = C δx + D δu`, with `A = ∂f/∂x`, `B = ∂f/∂u`, `E = ∂f/∂w`,
//! `C = ∂h/∂x`, `D = ∂h/∂u` at `(t, x, u, w)`, and the eigenvalues of `A`.
//!
//! Each column is one evaluation of the plant over dual numbers
//! ([`slidemode_core::dual::Dual`]) with that input seeded: the plant's own generic code
//! (built-in or compiled equations) differentiated exactly, not by finite differences. A plant
//! whose model is compiled code behind a C interface (a model-exchange FMU) is differenced
//! instead: central differences with the step `ε^(1/3)·max(1, |v|)` (relative error about
//! `ε^(2/3)` ≈ 4·10⁻¹¹ for a smooth model), and `method` says so. A plant kind with neither
//! (`external`, a co-simulation FMU) is refused with the reason.

use serde::Serialize;
use slidemode_core::analysis::eigen::eigenvalues;
use slidemode_core::analysis::matrix::{Complex, Matrix, MAX_DIM};
use slidemode_core::dual::Dual;

use crate::language::error::ScenarioError;
use crate::scenario::Scenario;

/// A channel's name and unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Channel {
    /// Its name.
    pub name: String,
    /// Its unit.
    pub unit: String,
}

/// An eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Eigenvalue {
    /// Real part \[1/s\].
    pub re: f64,
    /// Imaginary part \[rad/s\].
    pub im: f64,
}

/// `ε^(1/3)` of `f64` (a constant: the run-computing crates call no platform function).
const CUBE_ROOT_EPSILON: f64 = 6.055_454_452_393_339_5e-6;

/// How the columns are computed.
enum Method {
    /// Exactly, over dual numbers.
    Dual(crate::kinds::plants::GenericPlant<Dual>),
    /// By central differences of the scalar plant.
    Differences,
}

/// The linear model at a point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Linearization {
    /// The plant kind.
    pub plant: String,
    /// `automatic differentiation`, or `central differences` for a plant whose model is
    /// compiled code (an FMU).
    pub method: String,
    /// `x`'s channels.
    pub states: Vec<Channel>,
    /// `u`'s.
    pub inputs: Vec<Channel>,
    /// `w`'s.
    pub disturbances: Vec<Channel>,
    /// `y`'s.
    pub outputs: Vec<Channel>,
    /// The point: time \[s\].
    pub t: f64,
    /// The point: state.
    pub x: Vec<f64>,
    /// The point: input.
    pub u: Vec<f64>,
    /// The point: disturbance.
    pub w: Vec<f64>,
    /// `f(t, x, u, w)` (zero at an equilibrium).
    pub f: Vec<f64>,
    /// `∂f/∂x`, rows × columns = states × states.
    pub a: Vec<Vec<f64>>,
    /// `∂f/∂u`, states × inputs.
    pub b: Vec<Vec<f64>>,
    /// `∂f/∂w`, states × disturbances.
    pub e: Vec<Vec<f64>>,
    /// `∂h/∂x`, outputs × states.
    pub c: Vec<Vec<f64>>,
    /// `∂h/∂u`, outputs × inputs.
    pub d: Vec<Vec<f64>>,
    /// The eigenvalues of `A` (empty when it has more than 20 states).
    pub eigenvalues: Vec<Eigenvalue>,
}

/// Where to linearize: each part defaults to the scenario's `t = 0`, `plant.initial_state`,
/// `u = 0`, `w = 0`.
#[derive(Debug, Clone, Default)]
pub struct OperatingPoint {
    /// `x`.
    pub x: Option<Vec<f64>>,
    /// `u`.
    pub u: Option<Vec<f64>>,
    /// `w`.
    pub w: Option<Vec<f64>>,
}

fn channels(info: &[slidemode_plants::SignalInfo]) -> Vec<Channel> {
    info.iter()
        .map(|s| Channel {
            name: s.name.to_string(),
            unit: s.unit.to_string(),
        })
        .collect()
}

fn point(
    key: &str,
    given: Option<&Vec<f64>>,
    default: Vec<f64>,
    names: &[Channel],
) -> Result<Vec<f64>, ScenarioError> {
    let Some(v) = given else {
        return Ok(default);
    };
    if v.len() != names.len() {
        let list: Vec<&str> = names.iter().map(|c| c.name.as_str()).collect();
        return Err(ScenarioError::new(
            key,
            format!(
                "needs {} values ({}), got {}",
                names.len(),
                list.join(", "),
                v.len()
            ),
        ));
    }
    for (i, x) in v.iter().enumerate() {
        crate::language::values::finite(&format!("{key}[{i}]"), *x)?;
    }
    Ok(v.clone())
}

/// The linear model of `scenario`'s plant at `at`.
pub fn linearize(scenario: &Scenario, at: &OperatingPoint) -> Result<Linearization, ScenarioError> {
    let (plant, x0) = scenario.plant.build(None)?;
    let method = match scenario.plant.dual() {
        Some(dual) => Method::Dual(dual),
        None => {
            scenario.plant.differences().map_err(|why| {
                ScenarioError::new(
                    "plant.kind",
                    format!(
                        "`{}` has no model over a generic scalar, so it cannot be differentiated \
                         automatically, and {why}",
                        scenario.plant.kind()
                    ),
                )
            })?;
            Method::Differences
        }
    };
    let states = channels(plant.states());
    let inputs = channels(plant.inputs());
    let disturbances = channels(plant.disturbances());
    let outputs = channels(plant.outputs());
    let (n, m, q, p) = (
        states.len(),
        inputs.len(),
        disturbances.len(),
        outputs.len(),
    );
    let x = point("--at", at.x.as_ref(), x0, &states)?;
    let u = point("--input", at.u.as_ref(), vec![0.0; m], &inputs)?;
    let w = point("--disturbance", at.w.as_ref(), vec![0.0; q], &disturbances)?;
    let mut a = vec![vec![0.0; n]; n];
    let mut b = vec![vec![0.0; m]; n];
    let mut e = vec![vec![0.0; q]; n];
    let mut c = vec![vec![0.0; n]; p];
    let mut d = vec![vec![0.0; m]; p];
    let mut f = vec![0.0; n];
    if matches!(method, Method::Differences) {
        plant.rhs(0.0, &x, &u, &w, &mut f);
    }
    // One column per direction: entry `j` of `x` (0), `u` (1) or `w` (2).
    let directions = (0..n)
        .map(|j| (0, j))
        .chain((0..m).map(|j| (1, j)))
        .chain((0..q).map(|j| (2, j)));
    let (mut dx_col, mut dy_col) = (vec![0.0; n], vec![0.0; p]);
    for (which, j) in directions {
        match &method {
            Method::Dual(dual) => {
                let seeded = |v: &[f64], k: usize| -> Vec<Dual> {
                    v.iter()
                        .enumerate()
                        .map(|(i, r)| {
                            if k == which && i == j {
                                Dual::variable(*r)
                            } else {
                                Dual::constant(*r)
                            }
                        })
                        .collect()
                };
                let (xs, us, ws) = (seeded(&x, 0), seeded(&u, 1), seeded(&w, 2));
                let t = Dual::constant(0.0);
                let mut dx = vec![Dual::constant(0.0); n];
                let mut dy = vec![Dual::constant(0.0); p];
                dual.rhs(t, &xs, &us, &ws, &mut dx);
                dual.output(t, &xs, &us, &mut dy);
                for i in 0..n {
                    dx_col[i] = dx[i].du;
                    f[i] = dx[i].re;
                }
                for i in 0..p {
                    dy_col[i] = dy[i].du;
                }
            }
            Method::Differences => {
                // Central differences with the step ε^(1/3)·max(1, |v|), which balances
                // truncation (h²) and rounding (ε/h); the divisor is the step as represented.
                let shifted = |delta: f64| {
                    let (mut xs, mut us, mut ws) = (x.clone(), u.clone(), w.clone());
                    let v = match which {
                        0 => &mut xs,
                        1 => &mut us,
                        _ => &mut ws,
                    };
                    v[j] += delta;
                    let value = v[j];
                    let (mut dx, mut dy) = (vec![0.0; n], vec![0.0; p]);
                    plant.rhs(0.0, &xs, &us, &ws, &mut dx);
                    plant.output(0.0, &xs, &us, &mut dy);
                    (value, dx, dy)
                };
                let v = [&x, &u, &w][which][j];
                let h = CUBE_ROOT_EPSILON * v.abs().max(1.0);
                let (hi, dx_hi, dy_hi) = shifted(h);
                let (lo, dx_lo, dy_lo) = shifted(-h);
                let span = hi - lo;
                for i in 0..n {
                    dx_col[i] = (dx_hi[i] - dx_lo[i]) / span;
                }
                for i in 0..p {
                    dy_col[i] = (dy_hi[i] - dy_lo[i]) / span;
                }
            }
        }
        let into = match which {
            0 => &mut a,
            1 => &mut b,
            _ => &mut e,
        };
        for i in 0..n {
            into[i][j] = dx_col[i];
        }
        if which < 2 {
            let into = if which == 0 { &mut c } else { &mut d };
            for i in 0..p {
                into[i][j] = dy_col[i];
            }
        }
    }
    if n == 0 {
        return Err(ScenarioError::new("plant", "has no state to linearize"));
    }
    let mut failure = String::new();
    if plant.failure(&mut failure) {
        return Err(ScenarioError::new("plant", failure));
    }
    if f.iter().any(|v| !v.is_finite()) {
        return Err(ScenarioError::new(
            "--at",
            "f(t, x, u, w) is not finite at this point; pick another point",
        ));
    }
    for (name, rows) in [("A", &a), ("B", &b), ("E", &e), ("C", &c), ("D", &d)] {
        if rows.iter().flatten().any(|v| !v.is_finite()) {
            return Err(ScenarioError::new(
                "--at",
                format!("{name} has a non-finite entry at this point (a kink such as |x|^p with p < 1 at 0?); pick another point"),
            ));
        }
    }
    let mut values = Vec::new();
    if n <= MAX_DIM {
        let flat: Vec<f64> = a.iter().flatten().copied().collect();
        let matrix = Matrix::from_rows(n, n, &flat).expect("n ≤ MAX_DIM");
        let mut out = [Complex { re: 0.0, im: 0.0 }; MAX_DIM];
        if let Ok(k) = eigenvalues(&matrix, &mut out) {
            values = out[..k]
                .iter()
                .map(|z| Eigenvalue { re: z.re, im: z.im })
                .collect();
        }
    }
    Ok(Linearization {
        plant: scenario.plant.kind().to_string(),
        method: match method {
            Method::Dual(_) => "automatic differentiation",
            Method::Differences => "central differences",
        }
        .to_string(),
        states,
        inputs,
        disturbances,
        outputs,
        t: 0.0,
        x,
        u,
        w,
        f,
        a,
        b,
        e,
        c,
        d,
        eigenvalues: values,
    })
}
