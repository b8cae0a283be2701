//! `report.html` of a sweep: what was varied, how the runs ended, every metric's spread over the
//! finished runs (4 significant digits), the failures, the figures with captions, and the
//! provenance (version, git commit, SHA-256 of the scenario and sweep texts).

use std::fmt::Write;

use slidemode_sim::batch::RunStatus;
use slidemode_sim::sweep_table::SweepTable;
use slidemode_studies::html::{page, sha256, Source};

/// `x` with 4 significant digits (the studies' rule, [`slidemode_studies::values::number`]).
pub fn sig4(x: f64) -> String {
    if x.is_finite() {
        slidemode_studies::values::number(x)
    } else {
        "—".into()
    }
}

/// Why a metric has no value in any finished run, by what the metric needs.
fn undefined_because(name: &str) -> &'static str {
    if name.contains(".step_info.") {
        "no set-point step: python-control's step_info needs a constant reference over the window"
    } else if name.ends_with(".time_to_band") || name.ends_with(".settling_time") {
        "the error never stays in metrics.band: no band set, or the band below the steady error"
    } else if name.ends_with(".high_frequency_power_share") {
        "no metrics.chattering_cutoff in the scenario"
    } else {
        "never defined"
    }
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// The page, from the sweep's table (what `summary.json` holds); `figures` the file stems
/// written beside it.
pub fn render(
    table: &SweepTable,
    scenario: (&str, &str),
    sweep: (&str, &str),
    figures: &[String],
) -> String {
    let spec = &table.spec;
    let counts = table.counts();
    let mut md = String::new();
    let _ = writeln!(md, "# Sweep `{}` of `{}`\n", sweep.0, scenario.0);
    let _ = writeln!(
        md,
        "**{} runs** ({} grid points × {} draws): {} ok, {} diverged, {} refused. Every row is in `summary.csv` / `summary.json`.\n",
        table.len(),
        spec.run_count() / spec.draws(),
        spec.draws(),
        counts["ok"],
        counts["diverged"],
        counts["refused"]
    );
    // The varied keys (sorted, as summary.json lists them), with their range over the runs.
    let _ = writeln!(
        md,
        "## Parameters\n\n| key | unit | min | max | distinct values |\n|---|---|---|---|---|"
    );
    let mut keys: Vec<(String, usize)> = spec
        .parameters
        .iter()
        .enumerate()
        .map(|(i, p)| (p.key.to_string(), i))
        .collect();
    keys.sort();
    for (k, i) in &keys {
        let mut xs: Vec<f64> = (0..table.len())
            .filter_map(|run| match &table.values(run)[*i] {
                toml::Value::Float(f) => Some(*f),
                toml::Value::Integer(n) => Some(*n as f64),
                _ => None,
            })
            .collect();
        xs.sort_by(f64::total_cmp);
        let mut distinct = xs.clone();
        distinct.dedup();
        let unit = &spec.parameters[*i].unit;
        if let (Some(lo), Some(hi)) = (xs.first(), xs.last()) {
            let _ = writeln!(
                md,
                "| `{k}` | {unit} | {} | {} | {} |",
                sig4(*lo),
                sig4(*hi),
                distinct.len()
            );
        } else {
            // Values that are not numbers (a table, a list, a string): each distinct one, in
            // run order.
            let mut seen: Vec<String> = Vec::new();
            for run in 0..table.len() {
                let text = table.values(run)[*i].to_string();
                if !seen.contains(&text) {
                    seen.push(text);
                }
            }
            let shown: Vec<String> = seen
                .iter()
                .take(6)
                .map(|v| format!("`{}`", v.replace('|', "\\|")))
                .collect();
            let more = if seen.len() > 6 {
                format!(", … ({} more)", seen.len() - 6)
            } else {
                String::new()
            };
            let _ = writeln!(
                md,
                "| `{k}` | {unit} | — | — | {}: {}{more} |",
                seen.len(),
                shown.join(", ")
            );
        }
    }
    // Every metric over the finished runs (the first finished run's, sorted).
    let _ = writeln!(
        md,
        "\n## Metrics over the finished runs\n\n| metric | unit | min | 5 % | median | 95 % | max | runs with a value |\n|---|---|---|---|---|---|---|---|"
    );
    let ok = |run: usize| table.status(run) == RunStatus::Ok;
    let mut names = (0..table.len())
        .find(|&run| ok(run))
        .map(|run| table.metric_names(run).to_vec())
        .unwrap_or_default();
    names.sort();
    for name in &names {
        let mut xs: Vec<f64> = table
            .metric(name)
            .into_iter()
            .enumerate()
            .filter(|(run, _)| ok(*run))
            .filter_map(|(_, v)| v)
            .collect();
        xs.sort_by(f64::total_cmp);
        let unit = slidemode_plot::sweep::unit(table, name);
        if xs.is_empty() {
            let _ = writeln!(
                md,
                "| `{name}` | {unit} | — | — | — | — | — | 0 ({}) |",
                undefined_because(name)
            );
            continue;
        }
        let _ = writeln!(
            md,
            "| `{name}` | {unit} | {} | {} | {} | {} | {} | {} |",
            sig4(xs[0]),
            sig4(quantile(&xs, 0.05)),
            sig4(quantile(&xs, 0.5)),
            sig4(quantile(&xs, 0.95)),
            sig4(xs[xs.len() - 1]),
            xs.len()
        );
    }
    let failed = table.failures().count();
    if failed > 0 {
        let _ = writeln!(
            md,
            "\n## Runs that did not finish\n\n| run | status | message |\n|---|---|---|"
        );
        for f in table.failures().take(20) {
            let _ = writeln!(
                md,
                "| {} | {} | {} |",
                f.index,
                f.status.as_str(),
                f.message.replace('|', "\\|")
            );
        }
        if failed > 20 {
            let _ = writeln!(md, "\n({} more in `summary.csv`.)", failed - 20);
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
