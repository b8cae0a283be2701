//! `slidemode check`: every gain condition that applies to a scenario's blocks, evaluated
//! against the bounds its `[assumptions]` state.
//!
//! A condition whose bound is not stated is listed as not checkable, with the key to add.

use serde::Serialize;
use slidemode_core::analysis::Condition;

use crate::scenario::{AssumptionsSpec, DerivativeSpec, Scenario, ScenarioFile};

/// One row of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckRow {
    /// The scenario key of the block, e.g. `controller.law`, `derivative`.
    pub block: String,
    /// The condition's identifier.
    pub id: String,
    /// The inequality in words, with its source.
    pub inequality: String,
    /// `holds`, `violated`, `not_checkable` or `value` (a computed quantity, such as a bound).
    pub verdict: String,
    /// Left-hand side.
    pub lhs: Option<f64>,
    /// Right-hand side.
    pub rhs: Option<f64>,
    /// `lhs − rhs`.
    pub margin: Option<f64>,
    /// What is missing, or what a value means.
    pub note: String,
    /// `sufficient` (the result follows when it holds; violated, it may still follow),
    /// `necessary` (violated, the result cannot follow), `assumption` (a bound the design
    /// assumed, compared with the scenario's actual signal) or `value`.
    pub kind: String,
}

/// Whether condition `id` is necessary or sufficient for the result it guards (the gain rules
/// of Levant, Davila–Fridman–Levant, Gao–Hung and the papers' theorems are sufficient).
pub fn kind_of(id: &str) -> &'static str {
    match id {
        // α K_m > C: otherwise the disturbance can hold σ away from 0 (Levant 2003/2005).
        "hosm_alpha" => "necessary",
        // q h < 1: otherwise the discrete reaching law overshoots σ = 0 every sample.
        "discrete_reaching_qh" => "necessary",
        "signal_bound" => "assumption",
        _ => "sufficient",
    }
}

pub(crate) fn row(block: &str, c: &Condition, note: impl Into<String>) -> CheckRow {
    let mut note = note.into();
    if !c.rhs.is_finite() {
        note.push_str("; the bound is undefined here (the square root of a negative number), so it cannot hold");
    }
    CheckRow {
        block: block.to_string(),
        id: c.id.to_string(),
        inequality: c.inequality.to_string(),
        verdict: if c.holds { "holds" } else { "violated" }.to_string(),
        lhs: Some(c.lhs).filter(|v| v.is_finite()),
        rhs: Some(c.rhs).filter(|v| v.is_finite()),
        margin: Some(c.margin).filter(|v| v.is_finite()),
        note,
        kind: kind_of(c.id).to_string(),
    }
}

/// A computed quantity (a bound, a gain) rather than an inequality.
pub(crate) fn value_row(
    block: &str,
    id: &str,
    what: &str,
    value: f64,
    note: impl Into<String>,
) -> CheckRow {
    CheckRow {
        block: block.to_string(),
        id: id.to_string(),
        inequality: what.to_string(),
        verdict: "value".to_string(),
        lhs: None,
        rhs: Some(value).filter(|v| v.is_finite()),
        margin: None,
        note: note.into(),
        kind: "value".to_string(),
    }
}

pub(crate) fn missing(block: &str, id: &str, inequality: &str, keys: &str) -> CheckRow {
    CheckRow {
        block: block.to_string(),
        id: id.to_string(),
        inequality: inequality.to_string(),
        verdict: "not_checkable".to_string(),
        lhs: None,
        rhs: None,
        margin: None,
        note: format!("state {keys} in [assumptions]"),
        kind: kind_of(id).to_string(),
    }
}

/// The report for any scenario file.
pub fn check(file: &ScenarioFile) -> Vec<CheckRow> {
    let mut out = Vec::new();
    match file {
        ScenarioFile::ClosedLoop(s) => check_closed_loop(s, &mut out),
        ScenarioFile::Differentiation(s) => {
            let none = AssumptionsSpec::default();
            for (i, d) in s.differentiator.iter().enumerate() {
                let block = format!("differentiator[{i}] ({})", d.label);
                d.spec.conditions(&block, &none, &mut out);
                signal_bound_row(&block, &d.spec, s, &mut out);
            }
        }
    }
    out
}

/// A differentiator's assumed bound `L ≥ sup |f^(n+1)|` against the test signal's actual one,
/// sampled at every step of the run (the derivatives are the signal's exact ones).
fn signal_bound_row(
    block: &str,
    spec: &DerivativeSpec,
    s: &crate::scenario::DifferentiationScenario,
    out: &mut Vec<CheckRow>,
) {
    let Some((order, assumed)) = spec.signal_bound() else {
        return;
    };
    if order > crate::signal::MAX_DERIVATIVE {
        out.push(CheckRow {
            block: block.to_string(),
            id: "signal_bound".into(),
            inequality: format!("L >= sup |f^({order})| of the test signal"),
            verdict: "not_checkable".into(),
            lhs: Some(assumed),
            rhs: None,
            margin: None,
            note: format!(
                "the signals' derivatives are known up to order {}",
                crate::signal::MAX_DERIVATIVE
            ),
            kind: kind_of("signal_bound").to_string(),
        });
        return;
    }
    let dt = s.simulation.dt;
    let steps = (s.simulation.duration / dt).round() as u64;
    let actual = (0..=steps.min(50_000_000))
        .map(|k| s.signal.eval_to(k as f64 * dt, order)[order].abs())
        .fold(0.0_f64, f64::max);
    let c = Condition::at_least(
        "signal_bound",
        "L >= sup |f^(n+1)| of the test signal (the bound the gains assume, against the signal's exact derivative)",
        assumed,
        actual,
    );
    out.push(row(
        block,
        &c,
        format!("L = {assumed}, sup |f^({order})| = {actual:.6} over the run, sampled every dt"),
    ));
}

fn check_closed_loop(s: &Scenario, out: &mut Vec<CheckRow>) {
    s.derivative.conditions("derivative", &s.assumptions, out);
    // The loop's first errors, for the bounds that depend on the start (a scenario that does
    // not build has none).
    let initial = crate::build(s).ok().map(|sim| sim.initial_errors());
    let ctx = crate::laws::CheckContext {
        sample_time: s.controller.sample_time,
        assumptions: &s.assumptions,
        initial_errors: initial.as_deref(),
    };
    s.controller.law.conditions(&ctx, out);
}
