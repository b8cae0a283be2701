//! The figures of a sweep: histograms of the headline metrics over random draws, metrics
//! against a grid axis, heatmaps over two grid axes, and an overlay of the first runs' outputs.

use slidemode_sim::batch::RunStatus;
use slidemode_sim::sweep::Distribution;
use slidemode_sim::sweep_table::SweepTable;

use crate::heatmap::Heatmap;
use crate::{Figure, Panel, Series};

/// A line figure or a heatmap.
#[derive(Debug, Clone, PartialEq)]
pub enum Plot {
    /// Stacked line panels.
    Lines(Figure),
    /// A heatmap.
    Heatmap(Heatmap),
}

impl Plot {
    /// As an RGB PNG file.
    pub fn to_png(&self) -> Result<Vec<u8>, String> {
        match self {
            Plot::Lines(f) => f.to_png(),
            Plot::Heatmap(h) => h.to_png(),
        }
    }

    /// As an SVG document.
    pub fn to_svg(&self) -> String {
        match self {
            Plot::Lines(f) => f.to_svg(),
            Plot::Heatmap(h) => h.to_svg(),
        }
    }
}

/// The metrics drawn: tracking (rms error, steady-state peak error) and effort (energy,
/// total variation per second, the chattering index).
const HEADLINE: [&str; 4] = [
    ".rms",
    ".steady_state_max_abs",
    ".energy",
    ".total_variation_per_second",
];

/// Runs drawn in the overlay.
pub const OVERLAY_RUNS: usize = 20;

fn headline(result: &SweepTable) -> Vec<String> {
    result
        .metric_columns()
        .into_iter()
        .filter(|c| HEADLINE.iter().any(|h| c.ends_with(h)))
        .collect()
}

/// The unit of a metric column (`output.theta.rms`, `output.theta.step_info.peak`), from the
/// unit of its channel in the recorded runs.
pub fn unit(result: &SweepTable, column: &str) -> String {
    let mut parts = column.rsplitn(2, '.');
    let metric = parts.next().unwrap_or_default();
    let channel = parts.next().unwrap_or_default();
    let (channel, step_info) = match channel.strip_suffix(".step_info") {
        Some(c) => (c, true),
        None => (channel, false),
    };
    let base = result
        .records()
        .find_map(|(_, _, r)| {
            r.columns
                .iter()
                .find(|c| c.name == channel)
                .map(|c| c.unit.clone())
        })
        .unwrap_or_else(|| "-".to_string());
    let u = if base.contains(['/', '*', ' ']) {
        format!("({base})")
    } else {
        base
    };
    if step_info {
        return match metric {
            "rise_time" | "peak_time" | "settling_time" => "s".into(),
            "overshoot" => "%".into(),
            _ => u,
        };
    }
    match metric {
        "mse" => format!("{u}^2"),
        "ise" | "energy" => format!("{u}^2 s"),
        "iae" => format!("{u} s"),
        "itae" => format!("{u} s^2"),
        "time_to_band" | "settling_time" => "s".into(),
        "total_variation_per_second" => format!("{u}/s"),
        "high_frequency_power_share" => "-".into(),
        _ => u,
    }
}

fn axis_label(result: &SweepTable, column: &str) -> String {
    format!("{column} [{}]", unit(result, column))
}

fn number_of(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn text_of(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => format!("{f}"),
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// `(file stem, plot)` pairs.
pub fn sweep_figures(result: &SweepTable) -> Vec<(String, Plot)> {
    let mut out = Vec::new();
    let metrics = headline(result);
    let spec = &result.spec;
    let axes = spec.grid_axes();
    if spec.draws() > 1 {
        for m in &metrics {
            if let Some(f) = histogram(result, m) {
                out.push((format!("histogram-{m}"), Plot::Lines(f)));
            }
        }
    }
    // Each drawn parameter against each headline metric, one point per run (runs have no
    // order: points, never a line), one colour per grid point.
    if spec.draws() > 1 && !metrics.is_empty() {
        for (i, p) in spec.parameters.iter().enumerate() {
            if !matches!(p.distribution, Distribution::Values(_)) {
                out.push((
                    format!("scatter-{}", p.key),
                    Plot::Lines(scatter(result, i, &metrics)),
                ));
            }
        }
    }
    if axes.len() == 1 && !metrics.is_empty() {
        out.push((
            format!("metrics-vs-{}", spec.parameters[axes[0].0].key),
            Plot::Lines(against_axis(result, &metrics)),
        ));
    }
    if axes.len() >= 2 {
        for m in &metrics {
            out.push((format!("heatmap-{m}"), Plot::Heatmap(heatmap(result, m))));
        }
    }
    if let Some(f) = overlay(result) {
        out.push(("overlay".to_string(), Plot::Lines(f)));
    }
    out
}

/// Runs of each grid point (all runs when there is no grid).
fn grid_points(result: &SweepTable) -> Vec<(String, Vec<usize>)> {
    let draws = result.spec.draws();
    let points = result.len() / draws.max(1);
    let grid: Vec<usize> = result.spec.grid_axes().iter().map(|(i, _)| *i).collect();
    (0..points)
        .map(|g| {
            let first = result.values(g * draws);
            let label = grid
                .iter()
                .map(|&i| format!("{} = {}", result.spec.parameters[i].key, text_of(&first[i])))
                .collect::<Vec<_>>()
                .join(", ");
            (label, (g * draws..(g + 1) * draws).collect())
        })
        .collect()
}

fn histogram(result: &SweepTable, column: &str) -> Option<Figure> {
    let values = result.metric(column);
    let all: Vec<f64> = values.iter().flatten().copied().collect();
    if all.is_empty() {
        return None;
    }
    let (lo, hi) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let groups = grid_points(result);
    // Up to six grid points get an outline each; more are pooled into one.
    let groups = if groups.len() <= 6 {
        groups
    } else {
        vec![(String::new(), (0..values.len()).collect())]
    };
    let per_group = all.len() / groups.len().max(1);
    let bins = ((per_group as f64).sqrt().ceil() as usize).clamp(5, 50);
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (
            lo - 0.5 * lo.abs().max(1e-12),
            hi + 0.5 * hi.abs().max(1e-12),
        )
    };
    // A span that overflows (values near ±f64::MAX) is divided before it is taken.
    let width = if (hi - lo).is_finite() {
        (hi - lo) / bins as f64
    } else {
        hi / bins as f64 - lo / bins as f64
    };
    let mut series = Vec::new();
    for (label, runs) in &groups {
        let mut counts = vec![0usize; bins];
        for &r in runs {
            if let Some(v) = values[r] {
                let b = (((v - lo) / width).floor() as usize).min(bins - 1);
                counts[b] += 1;
            }
        }
        // The outline of the bars, as a step line starting and ending on zero.
        let (mut x, mut y) = (vec![lo], vec![0.0]);
        for (b, &c) in counts.iter().enumerate() {
            let left = lo + b as f64 * width;
            x.extend([left, left + width]);
            y.extend([c as f64, c as f64]);
        }
        x.push(hi);
        y.push(0.0);
        let label = if label.is_empty() {
            format!("{} runs", runs.len())
        } else {
            label.clone()
        };
        series.push(Series {
            label,
            x,
            y,
            dashed: false,
            colour: None,
            markers: false,
        });
    }
    let failed = result.failures().count();
    Some(Figure {
        title: format!(
            "{}: {column} over {} completed runs{}",
            result.scenario,
            all.len(),
            if failed > 0 {
                format!(" ({failed} diverged or refused)")
            } else {
                String::new()
            }
        ),
        x_label: axis_label(result, column),
        panels: vec![Panel {
            y_label: "runs per bin".into(),
            series,
        }],
        width: 1000,
        height: 520,
        shade: None,
        zoom: None,
    })
}

/// The metrics against drawn parameter `param`, a point per finished run.
fn scatter(result: &SweepTable, param: usize, metrics: &[String]) -> Figure {
    let key = result.spec.parameters[param].key.to_string();
    let points = grid_points(result);
    let x: Vec<Option<f64>> = (0..result.len())
        .map(|run| number_of(&result.values(run)[param]))
        .collect();
    let panels: Vec<Panel> = metrics
        .iter()
        .map(|m| {
            let v = result.metric(m);
            let series = points
                .iter()
                .enumerate()
                .map(|(g, (label, runs))| {
                    let (xs, ys): (Vec<f64>, Vec<f64>) =
                        runs.iter().filter_map(|&run| x[run].zip(v[run])).unzip();
                    Series {
                        label: if points.len() > 1 {
                            label.clone()
                        } else {
                            "run".into()
                        },
                        x: xs,
                        y: ys,
                        dashed: false,
                        colour: Some(g),
                        markers: true,
                    }
                })
                .collect();
            Panel {
                y_label: axis_label(result, m),
                series,
            }
        })
        .collect();
    let x_unit = &result.spec.parameters[param].unit;
    let n = panels.len() as u32;
    Figure {
        title: format!(
            "{}: metrics against the drawn {key}, one point per run",
            result.scenario
        ),
        x_label: format!("{key} [{x_unit}]"),
        panels,
        width: 1000,
        height: 110 + 230 * n,
        shade: None,
        zoom: None,
    }
}

fn against_axis(result: &SweepTable, metrics: &[String]) -> Figure {
    let spec = &result.spec;
    let (param, len) = spec.grid_axes()[0];
    let Distribution::Values(values) = &spec.parameters[param].distribution else {
        unreachable!("a grid axis holds values")
    };
    let numeric: Option<Vec<f64>> = values.iter().map(number_of).collect();
    let x: Vec<f64> = numeric
        .clone()
        .unwrap_or_else(|| (0..len).map(|i| i as f64).collect());
    let draws = spec.draws();
    let panels = metrics
        .iter()
        .map(|m| {
            let v = result.metric(m);
            let stats: Vec<Option<slidemode_sim::sweep::Statistics>> = (0..len)
                .map(|g| {
                    let vals: Vec<f64> = v[g * draws..(g + 1) * draws]
                        .iter()
                        .flatten()
                        .copied()
                        .collect();
                    slidemode_sim::sweep::Statistics::of(&vals)
                })
                .collect();
            let line = |label: &str,
                        f: &dyn Fn(&slidemode_sim::sweep::Statistics) -> f64,
                        dashed| Series {
                label: label.to_string(),
                x: x.clone(),
                y: stats
                    .iter()
                    .map(|s| s.as_ref().map_or(f64::NAN, f))
                    .collect(),
                dashed,
                colour: None,
                markers: false,
            };
            let series = if draws > 1 {
                vec![
                    line("mean over draws", &|s| s.mean, false),
                    line("5th and 95th percentiles", &|s| s.p05, true),
                    line("", &|s| s.p95, true),
                ]
            } else {
                vec![line("value", &|s| s.mean, false)]
            };
            Panel {
                y_label: axis_label(result, m),
                series,
            }
        })
        .collect::<Vec<_>>();
    let key = spec.parameters[param].key.to_string();
    let x_label = match numeric {
        Some(_) => format!("{key} [{}]", spec.parameters[param].unit),
        None => format!(
            "{key} (index: {})",
            values.iter().map(text_of).collect::<Vec<_>>().join(", ")
        ),
    };
    let n = panels.len() as u32;
    Figure {
        title: format!("{}: metrics against {x_label}", result.scenario),
        x_label,
        panels,
        width: 1000,
        height: 110 + 230 * n,
        shade: None,
        zoom: None,
    }
}

fn heatmap(result: &SweepTable, column: &str) -> Heatmap {
    let spec = &result.spec;
    let axes = spec.grid_axes();
    let ((px, nx), (py, ny)) = (axes[0], axes[1]);
    let v = result.metric(column);
    let mut sums = vec![vec![(0.0, 0usize); nx]; ny];
    for (run, value) in v.iter().enumerate() {
        if let Some(value) = value {
            let grid = spec.grid_of(run);
            let cell = &mut sums[grid[1]][grid[0]];
            cell.0 += value;
            cell.1 += 1;
        }
    }
    let z = sums
        .iter()
        .map(|row| {
            row.iter()
                .map(|&(s, n)| (n > 0).then(|| s / n as f64))
                .collect()
        })
        .collect();
    let ticks = |p: usize| match &spec.parameters[p].distribution {
        Distribution::Values(v) => v.iter().map(text_of).collect(),
        _ => Vec::new(),
    };
    let averaged = match (spec.draws() > 1, axes.len() > 2) {
        (true, true) => " (mean over draws and the other grid axes)",
        (true, false) => " (mean over draws)",
        (false, true) => " (mean over the other grid axes)",
        (false, false) => "",
    };
    Heatmap {
        title: format!("{}: {column}{averaged}", result.scenario),
        x_label: format!("{} [{}]", spec.parameters[px].key, spec.parameters[px].unit),
        y_label: format!("{} [{}]", spec.parameters[py].key, spec.parameters[py].unit),
        x_values: ticks(px),
        y_values: ticks(py),
        z,
        colour_label: axis_label(result, column),
        width: 1000,
        height: 640,
    }
}

fn overlay(result: &SweepTable) -> Option<Figure> {
    let recorded: Vec<_> = result
        .records()
        .filter(|(_, status, _)| *status != RunStatus::Refused)
        .map(|(index, _, r)| (index, r))
        .collect();
    let (_, first) = recorded.first()?;
    let outputs: Vec<_> = first
        .columns
        .iter()
        .filter(|c| c.name.starts_with("output."))
        .cloned()
        .collect();
    let panels = outputs
        .iter()
        .map(|col| {
            let channel = col.name.trim_start_matches("output.");
            let mut series: Vec<Series> = Vec::new();
            for (k, (_, r)) in recorded.iter().enumerate() {
                let (Some(t), Some(y)) = (r.column("time"), r.column(&col.name)) else {
                    continue;
                };
                series.push(Series {
                    label: if k == 0 {
                        format!("runs {}", range_text(&recorded))
                    } else {
                        String::new()
                    },
                    x: t,
                    y,
                    dashed: false,
                    colour: Some(0),
                    markers: false,
                });
            }
            if let (Some(t), Some(r)) = (
                first.column("time"),
                first.column(&format!("reference.{channel}")),
            ) {
                series.push(Series {
                    label: format!("reference (run {})", recorded[0].0),
                    x: t,
                    y: r,
                    dashed: true,
                    colour: None,
                    markers: false,
                });
            }
            Panel {
                y_label: format!("{channel} [{}]", col.unit),
                series,
            }
        })
        .collect::<Vec<_>>();
    let n = panels.len().max(1) as u32;
    Some(Figure {
        title: format!(
            "{}: outputs of the first {} runs",
            result.scenario,
            recorded.len()
        ),
        x_label: "time [s]".into(),
        panels,
        width: 1000,
        height: 110 + 260 * n,
        shade: None,
        zoom: None,
    })
}

fn range_text(recorded: &[(usize, &slidemode_sim::recorder::TimeSeries)]) -> String {
    match (recorded.first(), recorded.last()) {
        (Some((a, _)), Some((b, _))) if a != b => format!("{a}-{b}"),
        (Some((a, _)), _) => a.to_string(),
        _ => String::new(),
    }
}
