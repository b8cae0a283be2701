//! The standard figures of a run, built from its recorded columns:
//! outputs against references, control, errors and error rates, and controller internals.

use std::collections::BTreeMap;

use slidemode_sim::recorder::TimeSeries;

use crate::{Figure, Panel, Series};

const WIDTH: u32 = 1000;
const PANEL_HEIGHT: u32 = 230;

fn channel(name: &str) -> &str {
    name.split_once('.').map_or(name, |(_, c)| c)
}

fn series(ts: &TimeSeries, time: &[f64], name: &str, label: &str, dashed: bool) -> Option<Series> {
    Some(Series {
        label: label.to_string(),
        x: time.to_vec(),
        y: ts.column(name)?,
        dashed,
    })
}

fn figure(title: &str, panels: Vec<Panel>) -> Figure {
    let n = panels.len().max(1) as u32;
    Figure {
        title: title.to_string(),
        x_label: "time [s]".to_string(),
        height: 110 + n * PANEL_HEIGHT,
        panels,
        width: WIDTH,
    }
}

/// `(file stem, figure)` pairs: `outputs`, `control`, `errors`, and `controller` when the law
/// records internals besides `u`.
pub fn standard_figures(ts: &TimeSeries, scenario: &str) -> Vec<(String, Figure)> {
    let Some(time) = ts.column("time") else {
        return Vec::new();
    };
    let cols = &ts.columns;
    let group = |g: &str| -> Vec<&slidemode_sim::recorder::Column> {
        cols.iter()
            .filter(|c| c.name.starts_with(&format!("{g}.")))
            .collect()
    };
    let mut out = Vec::new();

    let panels = group("output")
        .iter()
        .map(|c| {
            let ch = channel(&c.name);
            let mut s = vec![];
            s.extend(series(ts, &time, &c.name, &format!("{ch} (plant)"), false));
            s.extend(series(
                ts,
                &time,
                &format!("reference.{ch}"),
                "reference",
                true,
            ));
            Panel {
                y_label: format!("{ch} [{}]", c.unit),
                series: s,
            }
        })
        .collect();
    out.push((
        "outputs".to_string(),
        figure(&format!("{scenario}: outputs and references"), panels),
    ));

    let panels = group("input")
        .iter()
        .map(|c| {
            let ch = channel(&c.name);
            // The command (before the actuator) underneath, when the actuator changes it.
            let mut s = vec![];
            let cmd = format!("command.{ch}");
            if ts.column(&cmd) != ts.column(&c.name) {
                s.extend(series(ts, &time, &cmd, "command", false));
            }
            s.extend(series(ts, &time, &c.name, &format!("{ch} applied"), false));
            Panel {
                y_label: format!("{ch} [{}]", c.unit),
                series: s,
            }
        })
        .collect();
    out.push((
        "control".to_string(),
        figure(&format!("{scenario}: control input"), panels),
    ));

    let mut panels = Vec::new();
    for c in group("error") {
        let ch = channel(&c.name);
        panels.push(Panel {
            y_label: format!("e {ch} [{}]", c.unit),
            series: series(ts, &time, &c.name, &format!("error {ch}"), false)
                .into_iter()
                .collect(),
        });
    }
    for c in group("error_rate") {
        let ch = channel(&c.name);
        panels.push(Panel {
            y_label: format!("de {ch} [{}]", c.unit),
            series: series(ts, &time, &c.name, &format!("error rate {ch}"), false)
                .into_iter()
                .collect(),
        });
    }
    out.push((
        "errors".to_string(),
        figure(&format!("{scenario}: tracking errors"), panels),
    ));

    // Controller internals, one panel per (channel, unit), `u` left out (it is in control).
    let mut by_panel: BTreeMap<(String, String), Vec<Series>> = BTreeMap::new();
    for c in group("controller") {
        let rest = channel(&c.name);
        let Some((ch, field)) = rest.split_once('.') else {
            continue;
        };
        if field == "u" {
            continue;
        }
        if let Some(s) = series(ts, &time, &c.name, field, false) {
            by_panel
                .entry((ch.to_string(), c.unit.clone()))
                .or_default()
                .push(s);
        }
    }
    if !by_panel.is_empty() {
        let panels = by_panel
            .into_iter()
            .map(|((ch, unit), series)| Panel {
                y_label: format!("{ch} [{unit}]"),
                series,
            })
            .collect();
        out.push((
            "controller".to_string(),
            figure(&format!("{scenario}: controller internals"), panels),
        ));
    }
    out
}
