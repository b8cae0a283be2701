//! Shared helpers for the studies' figures.

use slidemode_plot::{Figure, Panel, Series, Zoom};
use slidemode_sim::recorder::TimeSeries;

/// Stacked panels over time, 1000 px wide, 230 px per panel.
pub fn figure(title: &str, panels: Vec<Panel>) -> Figure {
    let n = panels.len() as u32;
    Figure {
        title: title.into(),
        x_label: "time [s]".into(),
        height: 110 + 230 * n,
        panels,
        width: 1000,
        shade: None,
        zoom: None,
    }
}

/// A zoom inset on the last `seconds` of a run ending at `end`, in `panel` (`None`: every
/// panel).
pub fn zoom_on_last(end: f64, seconds: f64, panel: Option<usize>) -> Zoom {
    Zoom {
        from: end - seconds,
        to: end,
        panel,
    }
}

/// One recorded column as a series from `from` on (`None`: the column is missing).
pub fn line(
    ts: &TimeSeries,
    column: &str,
    label: &str,
    dashed: bool,
    colour: usize,
    from: f64,
) -> Option<Series> {
    let (t, v) = crate::measure::column(ts, column)?;
    let (x, y): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(&v)
        .filter(|(t, _)| **t >= from)
        .map(|(t, v)| (*t, *v))
        .unzip();
    Some(Series {
        label: label.into(),
        x,
        y,
        dashed,
        colour: Some(colour),
        markers: false,
    })
}

/// A panel of the series that exist (a missing column leaves its line out).
pub fn panel(y_label: &str, series: impl IntoIterator<Item = Option<Series>>) -> Panel {
    Panel {
        y_label: y_label.into(),
        series: series.into_iter().flatten().collect(),
    }
}
