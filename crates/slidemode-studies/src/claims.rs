//! A paper's claim, evaluated from the runs.

use serde::Serialize;
use serde_json::Value;

/// The outcome of a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The runs support it.
    Holds,
    /// The runs contradict it.
    DoesNotHold,
    /// It cannot be tested with what is simulated (the reason is in `details`).
    NotTestable,
}

impl Verdict {
    /// `holds` when `condition`, else `does_not_hold`.
    pub fn from(condition: bool) -> Self {
        if condition {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        }
    }

    /// `not_testable` when the measurement is missing (a run too short or diverged), else the
    /// predicate's verdict.
    pub fn judge<T>(value: Option<T>, predicate: impl FnOnce(&T) -> bool) -> Self {
        match value {
            None => Verdict::NotTestable,
            Some(v) => Verdict::from(predicate(&v)),
        }
    }

    /// The spelling of `claims.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::DoesNotHold => "does_not_hold",
            Verdict::NotTestable => "not_testable",
        }
    }
}

/// One row of `claims.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// Short identifier, e.g. `sim_steady_state_error`.
    pub id: String,
    /// The claim in words.
    pub claim: String,
    /// Where the paper makes it (equation, figure, section).
    pub source: String,
    /// What was measured, over which window, and the threshold used.
    pub metric: String,
    /// The number (or object of numbers) computed in this run.
    pub value: Value,
    /// Holds, does not hold, not testable.
    pub verdict: Verdict,
    /// Run names, substitutes, and anything a reader needs to judge the row.
    pub details: String,
}

impl Claim {
    /// A row (the field order of `claims.json`).
    pub fn new(
        id: &str,
        claim: &str,
        source: &str,
        metric: &str,
        value: Value,
        verdict: Verdict,
        details: String,
    ) -> Self {
        Claim {
            id: id.into(),
            claim: claim.into(),
            source: source.into(),
            metric: metric.into(),
            value,
            verdict,
            details,
        }
    }
}
