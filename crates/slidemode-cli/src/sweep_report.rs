//! `report.html` of a sweep: what was varied, how the runs ended, every metric's spread over the
//! finished runs (4 significant digits), the failures, the figures with captions, and the
//! provenance (version, git commit, SHA-256 of the scenario and sweep texts).

use std::fmt::Write;

use serde_json::Value;
use slidemode_studies::html::{page, sha256, Source};

/// `x` with 4 significant digits (the studies' rule, [`slidemode_studies::values::number`]).
pub fn sig4(x: f64) -> String {
    if x.is_finite() {
        slidemode_studies::values::number(x)
    } else {
        "—".into()
    }
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// The page. `summary` is `summary.json`; `figures` the file stems written beside it.
pub fn render(
    summary: &str,
    scenario: (&str, &str),
    sweep: (&str, &str),
    figures: &[String],
) -> String {
    let v: Value = serde_json::from_str(summary).unwrap_or(Value::Null);
    let runs = v["runs"].as_array().cloned().unwrap_or_default();
    let mut md = String::new();
    let _ = writeln!(md, "# Sweep `{}` of `{}`\n", sweep.0, scenario.0);
    let count = |s: &str| runs.iter().filter(|r| r["status"] == s).count();
    let _ = writeln!(
        md,
        "**{} runs** ({} grid points × {} draws): {} ok, {} diverged, {} refused. Every row is in `summary.csv` / `summary.json`.\n",
        runs.len(),
        v["grid_points"],
        v["draws_per_point"],
        count("ok"),
        count("diverged"),
        count("refused")
    );
    // The varied keys, with their range over the runs.
    let _ = writeln!(
        md,
        "## Parameters\n\n| key | min | max | distinct values |\n|---|---|---|---|"
    );
    let keys: Vec<String> = runs
        .first()
        .and_then(|r| r["parameters"].as_object())
        .map(|o| o.keys().cloned().collect())
        .unwrap_or_default();
    for k in &keys {
        let mut xs: Vec<f64> = runs
            .iter()
            .filter_map(|r| r["parameters"][k].as_f64())
            .collect();
        xs.sort_by(f64::total_cmp);
        let mut distinct = xs.clone();
        distinct.dedup();
        if let (Some(lo), Some(hi)) = (xs.first(), xs.last()) {
            let _ = writeln!(
                md,
                "| `{k}` | {} | {} | {} |",
                sig4(*lo),
                sig4(*hi),
                distinct.len()
            );
        }
    }
    // Every metric over the finished runs.
    let _ = writeln!(
        md,
        "\n## Metrics over the finished runs\n\n| metric | min | 5 % | median | 95 % | max | runs with a value |\n|---|---|---|---|---|---|---|"
    );
    let names: Vec<String> = runs
        .iter()
        .find(|r| r["status"] == "ok")
        .and_then(|r| r["metrics"].as_object())
        .map(|o| o.keys().cloned().collect())
        .unwrap_or_default();
    for name in &names {
        let mut xs: Vec<f64> = runs
            .iter()
            .filter(|r| r["status"] == "ok")
            .filter_map(|r| r["metrics"][name].as_f64())
            .collect();
        xs.sort_by(f64::total_cmp);
        if xs.is_empty() {
            let _ = writeln!(
                md,
                "| `{name}` | — | — | — | — | — | 0 (never defined, e.g. a band never reached) |"
            );
            continue;
        }
        let _ = writeln!(
            md,
            "| `{name}` | {} | {} | {} | {} | {} | {} |",
            sig4(xs[0]),
            sig4(quantile(&xs, 0.05)),
            sig4(quantile(&xs, 0.5)),
            sig4(quantile(&xs, 0.95)),
            sig4(xs[xs.len() - 1]),
            xs.len()
        );
    }
    let failures: Vec<&Value> = runs.iter().filter(|r| r["status"] != "ok").collect();
    if !failures.is_empty() {
        let _ = writeln!(
            md,
            "\n## Runs that did not finish\n\n| run | status | message |\n|---|---|---|"
        );
        for r in failures.iter().take(20) {
            let _ = writeln!(
                md,
                "| {} | {} | {} |",
                r["run"],
                r["status"].as_str().unwrap_or(""),
                r["message"].as_str().unwrap_or("").replace('|', "\\|")
            );
        }
        if failures.len() > 20 {
            let _ = writeln!(md, "\n({} more in `summary.csv`.)", failures.len() - 20);
        }
    }
    let _ = writeln!(md, "\n## Figures\n");
    for f in figures {
        let _ = writeln!(md, "![{f}]({f}.png)\n");
    }
    let sources = [
        Source {
            name: "scenario.toml".into(),
            sha256: sha256(scenario.1),
            origin: scenario.0.into(),
            link: Some("scenario.toml".into()),
        },
        Source {
            name: "sweep.toml".into(),
            sha256: sha256(sweep.1),
            origin: sweep.0.into(),
            link: Some("sweep.toml".into()),
        },
    ];
    page(
        &format!("Sweep {} of {}", sweep.0, scenario.0),
        &md,
        &sources,
        "",
    )
}

#[cfg(test)]
mod tests {
    use super::sig4;

    #[test]
    fn four_significant_digits() {
        assert_eq!(sig4(1.234567), "1.235");
        assert_eq!(sig4(123.4567), "123.5");
        assert_eq!(sig4(0.0123456), "0.01235");
        assert_eq!(sig4(1.5e-7), "1.5e-7");
        assert_eq!(sig4(0.0), "0");
        assert_eq!(sig4(f64::NAN), "—");
    }
}
