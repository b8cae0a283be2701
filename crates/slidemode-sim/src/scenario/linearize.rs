//! The linear model of a scenario's plant at an operating point, by automatic differentiation
//! (`slidemode linearize`):
//!
//! `δẋ = A δx + B δu + E δw`, `δy = C δx + D δu`, with `A = ∂f/∂x`, `B = ∂f/∂u`, `E = ∂f/∂w`,
//! `C = ∂h/∂x`, `D = ∂h/∂u` at `(t, x, u, w)`, and the eigenvalues of `A`.
//!
//! Each column is one evaluation of the plant over dual numbers
//! ([`slidemode_core::dual::Dual`]) with that input seeded: the plant's own generic code
//! (built-in or compiled equations) differentiated exactly, not by finite differences. A
//! plant kind without a generic form (`external`) is refused with the reason.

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

/// The linear model at a point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Linearization {
    /// The plant kind.
    pub plant: String,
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
    let Some(dual) = scenario.plant.dual() else {
        return Err(ScenarioError::new(
            "plant.kind",
            format!(
                "`{}` has no model over a generic scalar, so it cannot be differentiated automatically",
                scenario.plant.kind()
            ),
        ));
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
    let t = Dual::constant(0.0);

    // One evaluation per direction: seed entry `j` of `x`, `u` or `w`.
    let seeded = |v: &[f64], j: Option<usize>| -> Vec<Dual> {
        v.iter()
            .enumerate()
            .map(|(i, r)| {
                if Some(i) == j {
                    Dual::variable(*r)
                } else {
                    Dual::constant(*r)
                }
            })
            .collect()
    };
    let mut a = vec![vec![0.0; n]; n];
    let mut b = vec![vec![0.0; m]; n];
    let mut e = vec![vec![0.0; q]; n];
    let mut c = vec![vec![0.0; n]; p];
    let mut d = vec![vec![0.0; m]; p];
    let mut f = vec![0.0; n];
    let mut dx = vec![Dual::constant(0.0); n];
    let mut dy = vec![Dual::constant(0.0); p];
    let directions = (0..n)
        .map(|j| (0, j))
        .chain((0..m).map(|j| (1, j)))
        .chain((0..q).map(|j| (2, j)));
    for (which, j) in directions {
        let pick = |k: usize| (which == k).then_some(j);
        let (xs, us, ws) = (
            seeded(&x, pick(0)),
            seeded(&u, pick(1)),
            seeded(&w, pick(2)),
        );
        dual.rhs(t, &xs, &us, &ws, &mut dx);
        let into = match which {
            0 => &mut a,
            1 => &mut b,
            _ => &mut e,
        };
        for i in 0..n {
            into[i][j] = dx[i].du;
            f[i] = dx[i].re;
        }
        if which < 2 {
            dual.output(t, &xs, &us, &mut dy);
            let into = if which == 0 { &mut c } else { &mut d };
            for i in 0..p {
                into[i][j] = dy[i].du;
            }
        }
    }
    if n == 0 {
        return Err(ScenarioError::new("plant", "has no state to linearize"));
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
