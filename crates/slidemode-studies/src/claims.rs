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
    /// The verdict under each of the study's conventions' alternatives (absent when the study
    /// has none; see [`crate::conventions`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub conventions: Vec<crate::conventions::ConventionOutcome>,
    /// For a `beyond_` row: the id of the paper's claim it extends (the report says when the
    /// row holds while that claim does not).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extends: Option<String>,
    /// The unit of every number in `value`, when they share one (the report prints it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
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
            conventions: Vec::new(),
            extends: None,
            unit: None,
        }
    }

    /// The same row, marked as extending the paper's claim `id`.
    pub fn extending(mut self, id: &str) -> Self {
        self.extends = Some(id.to_string());
        self
    }
}

/// Sets the unit of the claims whose id starts with one of `prefixes` (`(prefix, unit)`).
pub fn set_units(claims: &mut [Claim], prefixes: &[(&str, &str)]) {
    for c in claims.iter_mut() {
        if let Some((_, unit)) = prefixes.iter().find(|(p, _)| c.id.starts_with(p)) {
            c.unit = Some(unit.to_string());
        }
    }
}

/// For every row that extends another: when it holds while the claim it extends does not,
/// its details say so (a "beyond" result that rests on a failed premise).
pub fn note_failed_premises(claims: &mut [Claim]) {
    let verdicts: Vec<(String, Verdict)> =
        claims.iter().map(|c| (c.id.clone(), c.verdict)).collect();
    for c in claims.iter_mut() {
        let Some(base) = &c.extends else { continue };
        let premise = verdicts.iter().find(|(id, _)| id == base).map(|(_, v)| *v);
        if c.verdict == Verdict::Holds && premise != Some(Verdict::Holds) {
            c.details.push_str(&format!(
                "; note: this row holds while the claim it extends, `{base}`, {}",
                premise.map_or("is missing".to_string(), |v| format!(
                    "has verdict {}",
                    v.as_str()
                ))
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(id: &str, verdict: Verdict) -> Claim {
        Claim::new(
            id,
            "c",
            "s",
            "m",
            serde_json::json!(1.0),
            verdict,
            "d".into(),
        )
    }

    #[test]
    fn a_beyond_row_on_a_failed_premise_says_so() {
        let mut claims = vec![
            row("base", Verdict::DoesNotHold),
            row("beyond_x", Verdict::Holds).extending("base"),
            row("beyond_y", Verdict::DoesNotHold).extending("base"),
            row("good", Verdict::Holds),
            row("beyond_z", Verdict::Holds).extending("good"),
        ];
        note_failed_premises(&mut claims);
        assert!(claims[1]
            .details
            .contains("`base`, has verdict does_not_hold"));
        assert_eq!(claims[2].details, "d");
        assert_eq!(claims[4].details, "d");
    }
}
