//! Conventions a study's verdicts may rest on: choices the paper does not state (a
//! differentiator's start, a modelling detail), each with the reading the study uses and an
//! alternative. The study runs the affected scenarios both ways, evaluates every claim on both
//! run sets and reports, per claim, which conventions change its verdict.

use serde::Serialize;

use crate::claims::{Claim, Verdict};
use crate::runner::{run_all, Options, Run};

/// A choice the paper leaves open, run both ways.
#[derive(Debug, Clone, Copy)]
pub struct Convention {
    /// Identifier (file names, `claims.json`), e.g. `differentiator_start`.
    pub id: &'static str,
    /// What the choice is about, in words.
    pub name: &'static str,
    /// The reading the study's runs use.
    pub used: &'static str,
    /// The alternative that is run too.
    pub alternative: &'static str,
    /// `(key path, TOML value)` assignments that turn an affected scenario into its
    /// alternative (the same syntax as `slidemode run --set`).
    pub overrides: &'static [(&'static str, &'static str)],
    /// Whether the convention concerns the scenario of this name.
    pub applies: fn(&str) -> bool,
}

/// What one convention's alternative does to one claim (`claims.json`, `conventions`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConventionOutcome {
    /// The convention's id.
    pub convention: String,
    /// The claim's verdict under the alternative.
    pub verdict: Verdict,
    /// Whether that verdict differs from the claim's own.
    pub changes_verdict: bool,
    /// The claim's value under the alternative.
    pub value: serde_json::Value,
}

/// The alternative runs of one convention, for the report and the files.
pub struct AlternativeRuns {
    /// The convention.
    pub convention: Convention,
    /// The runs of the affected scenarios under the alternative.
    pub runs: Vec<Run>,
}

/// The scenario text with the convention's assignments applied.
fn alternative_text(text: &str, c: &Convention) -> Result<String, String> {
    let mut table: toml::Table = text.parse().map_err(|e| format!("{e}"))?;
    let assignments: Vec<String> = c
        .overrides
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect();
    slidemode_sim::overrides::apply_assignments(&mut table, &assignments)
        .map_err(|e| e.to_string())?;
    toml::to_string(&table).map_err(|e| e.to_string())
}

/// Runs every convention's alternative, re-evaluates the claims with those runs in place of
/// the originals and records each outcome in `claims[i].conventions`.
pub fn evaluate_conventions(
    conventions: &[Convention],
    runs: &mut [Run],
    claims: &mut [Claim],
    options: &Options,
    def: &crate::registry::StudyDef,
    progress: crate::runner::Progress,
) -> Result<Vec<AlternativeRuns>, String> {
    let evaluate = def.evaluate;
    let mut out = Vec::new();
    let count = conventions.len();
    for (k, c) in conventions.iter().enumerate() {
        let scenarios: Vec<(String, String)> = runs
            .iter()
            .filter(|r| (c.applies)(&r.name))
            .map(|r| {
                alternative_text(&r.text, c)
                    .map(|t| (r.name.clone(), t))
                    .map_err(|e| format!("convention {}: {}.toml: {e}", c.id, r.name))
            })
            .collect::<Result<_, _>>()?;
        // The phase in the progress line: these runs repeat the paper's under the convention.
        let mut phase = |name: &str, i: usize, n: usize| {
            progress(
                &format!("convention {} ({} of {count}): {name}", c.id, k + 1),
                i,
                n,
            )
        };
        let mut alternative = run_all(&scenarios, options, def.full_resolution, &mut phase)
            .map_err(|e| format!("convention {} ({}): {e}", c.id, c.alternative))?;
        let swap = |runs: &mut [Run], alternative: &mut [Run]| {
            for a in alternative.iter_mut() {
                if let Some(r) = runs.iter_mut().find(|r| r.name == a.name) {
                    std::mem::swap(r, a);
                }
            }
        };
        swap(runs, &mut alternative);
        let under = evaluate(runs, options);
        swap(runs, &mut alternative);
        for claim in claims.iter_mut() {
            let other = under.iter().find(|o| o.id == claim.id);
            claim.conventions.push(ConventionOutcome {
                convention: c.id.to_string(),
                verdict: other.map_or(Verdict::NotTestable, |o| o.verdict),
                changes_verdict: other.map_or(Verdict::NotTestable, |o| o.verdict) != claim.verdict,
                value: other.map_or(serde_json::Value::Null, |o| o.value.clone()),
            });
        }
        out.push(AlternativeRuns {
            convention: *c,
            runs: alternative,
        });
    }
    Ok(out)
}

/// The ids of the conventions whose alternative changes the claim's verdict.
pub fn verdict_depends_on(claim: &Claim) -> Vec<&str> {
    claim
        .conventions
        .iter()
        .filter(|o| o.changes_verdict)
        .map(|o| o.convention.as_str())
        .collect()
}

/// Every number in a JSON value, in document order.
fn numbers(v: &serde_json::Value, out: &mut Vec<f64>) {
    match v {
        serde_json::Value::Number(n) => out.extend(n.as_f64()),
        serde_json::Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
        serde_json::Value::Object(o) => o.values().for_each(|x| numbers(x, out)),
        _ => {}
    }
}

/// The largest relative change of a claim's numbers under the convention's alternative:
/// `(claim id, relative change)` (`None`: no claim's numbers moved or none compare).
pub fn largest_change<'a>(claims: &'a [Claim], convention: &str) -> Option<(&'a str, f64)> {
    let mut best: Option<(&str, f64)> = None;
    for c in claims {
        let Some(o) = c.conventions.iter().find(|o| o.convention == convention) else {
            continue;
        };
        let (mut a, mut b) = (Vec::new(), Vec::new());
        numbers(&c.value, &mut a);
        numbers(&o.value, &mut b);
        if a.len() != b.len() {
            continue;
        }
        for (x, y) in a.iter().zip(&b) {
            let r = (y - x).abs() / x.abs().max(y.abs()).max(1e-300);
            if r > 0.0 && r.is_finite() && best.is_none_or(|(_, m)| r > m) {
                best = Some((c.id.as_str(), r));
            }
        }
    }
    best
}
