//! Shared helpers for the studies' figures.

use slidemode_plot::{Figure, Panel};

/// Stacked panels over time, 1000 px wide, 230 px per panel.
pub fn figure(title: &str, panels: Vec<Panel>) -> Figure {
    let n = panels.len() as u32;
    Figure {
        title: title.into(),
        x_label: "time [s]".into(),
        height: 110 + 230 * n,
        panels,
        width: 1000,
    }
}
