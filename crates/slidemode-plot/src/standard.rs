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
        colour: None,
        markers: false,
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
        shade: None,
        zoom: None,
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

    // Controller internals, one panel per (channel, unit), `u` left out (it is in control), and
    // every quantity zero throughout.
    let mut by_panel: BTreeMap<(String, String), Vec<Series>> = BTreeMap::new();
    for c in group("controller") {
        let rest = channel(&c.name);
        let Some((ch, field)) = rest.split_once('.') else {
            continue;
        };
        if field == "u" {
            continue;
        }
        // A quantity that is zero throughout (a PD's integral term, a flag never raised) says
        // nothing a reader needs from a panel: left out.
        if let Some(s) =
            series(ts, &time, &c.name, field, false).filter(|s| s.y.iter().any(|v| *v != 0.0))
        {
            by_panel
                .entry((ch.to_string(), c.unit.clone()))
                .or_default()
                .push(s);
        }
    }
    // One quantity per panel (a gain, its rate and a flag do not share an axis) while that
    // stays readable; beyond 8 panels, the fields of one unit share one.
    if by_panel.values().map(Vec::len).sum::<usize>() <= 8 {
        by_panel = by_panel
            .into_iter()
            .flat_map(|((ch, unit), series)| {
                series
                    .into_iter()
                    .map(move |s| ((format!("{ch}\u{0}{}", s.label), unit.clone()), vec![s]))
            })
            .collect();
    }
    if !by_panel.is_empty() {
        let panels = by_panel
            .into_iter()
            .map(|((key, unit), series)| {
                let ch = key.split('\u{0}').next().unwrap_or_default().to_string();
                // Name the quantities, not just the channel: `sliding_variable [rad]`.
                let names: Vec<&str> = series.iter().map(|s| s.label.as_str()).collect();
                let what = if names.len() <= 2 {
                    names.join(", ")
                } else {
                    format!("{ch} internals")
                };
                let channel = if names.len() <= 2 {
                    format!(" ({ch})")
                } else {
                    String::new()
                };
                Panel {
                    y_label: format!("{what}{channel} [{unit}]"),
                    series,
                }
            })
            .collect();
        out.push((
            "controller".to_string(),
            figure(&format!("{scenario}: controller internals"), panels),
        ));
    }
    out
}

/// The figures of a differentiation study: `estimates` (per derivative order, the exact
/// derivative dashed and every differentiator's estimate) and `estimation_errors`.
pub fn differentiation_figures(ts: &TimeSeries, scenario: &str) -> Vec<(String, Figure)> {
    let Some(time) = ts.column("time") else {
        return Vec::new();
    };
    let order_of = |name: &str| {
        name.rsplit_once(".d")
            .and_then(|(_, o)| o.parse::<usize>().ok())
    };
    let mut estimates: BTreeMap<usize, Vec<Series>> = BTreeMap::new();
    let mut errors: BTreeMap<usize, Vec<Series>> = BTreeMap::new();
    let mut units: BTreeMap<usize, String> = BTreeMap::new();
    // One colour per differentiator in every panel, by order of appearance.
    let mut labels: Vec<String> = Vec::new();
    for c in &ts.columns {
        let Some(order) = order_of(&c.name) else {
            continue;
        };
        // `estimate.LABEL.dN`: a label may hold dots itself.
        let label = c
            .name
            .split_once('.')
            .and_then(|(_, rest)| rest.rsplit_once(".d"))
            .map_or("", |(label, _)| label)
            .to_string();
        if !c.name.starts_with("signal.") && !labels.contains(&label) {
            labels.push(label.clone());
        }
        let colour = labels.iter().position(|l| *l == label);
        let series = |ts: &TimeSeries, time: &[f64], name: &str, label: &str, dashed: bool| {
            series(ts, time, name, label, dashed).map(|s| Series { colour, ..s })
        };
        if c.name.starts_with("estimate.") {
            estimates
                .entry(order)
                .or_default()
                .extend(series(ts, &time, &c.name, &label, false));
            units.insert(order, c.unit.clone());
        } else if c.name.starts_with("error.") {
            errors
                .entry(order)
                .or_default()
                .extend(series(ts, &time, &c.name, &label, false));
        }
    }
    let name = |order: usize| match order {
        0 => "f".to_string(),
        1 => "f'".to_string(),
        k => format!("f^({k})"),
    };
    let panels = estimates
        .into_iter()
        .map(|(order, mut s)| {
            s.extend(series(
                ts,
                &time,
                &format!("signal.d{order}"),
                "exact",
                true,
            ));
            Panel {
                y_label: format!("{} [{}]", name(order), units[&order]),
                series: s,
            }
        })
        .collect();
    let error_panels = errors
        .into_iter()
        .map(|(order, s)| Panel {
            y_label: format!("error {} [{}]", name(order), units[&order]),
            series: s,
        })
        .collect();
    vec![
        (
            "estimates".to_string(),
            figure(
                &format!("{scenario}: estimates and exact derivatives"),
                panels,
            ),
        ),
        (
            "estimation_errors".to_string(),
            figure(&format!("{scenario}: estimation errors"), error_panels),
        ),
    ]
}

/// The figures of any job's output.
pub fn figures(output: &slidemode_sim::JobOutput, scenario: &str) -> Vec<(String, Figure)> {
    match output {
        slidemode_sim::JobOutput::ClosedLoop(r) => {
            let mut figs = standard_figures(&r.series, scenario);
            // The steady-state window of the metrics, shaded; the control input zoomed on the
            // run's last 1 % (at least 0.05 s), where chattering shows.
            let [a, b] = r.metrics.final_window;
            for (stem, fig) in &mut figs {
                if b > a {
                    fig.shade = Some(crate::Shade {
                        from: a,
                        to: b,
                        label: "final window".into(),
                    });
                }
                if stem == "control" {
                    let [w0, w1] = r.metrics.window;
                    let span = (0.01 * (w1 - w0)).max(0.05).min(w1 - w0);
                    fig.zoom = Some(crate::Zoom {
                        from: w1 - span,
                        to: w1,
                        panel: None,
                    });
                }
            }
            figs
        }
        slidemode_sim::JobOutput::Differentiation(r) => {
            differentiation_figures(&r.series, scenario)
        }
    }
}
