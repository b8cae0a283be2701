//! The figure model and its layout, shared by the PNG and SVG back ends.

use crate::axis::{self, Drawable};

/// One line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae (time \[s\]).
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Drawn dashed (references).
    pub dashed: bool,
    /// Palette index, to keep one colour per quantity across panels; `None`: next in turn.
    pub colour: Option<usize>,
    /// Drawn as points, not joined (a scatter: runs of a sweep have no order).
    pub markers: bool,
}

/// One stacked panel with its own y axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Y-axis label with unit, e.g. `theta \[rad\]`.
    pub y_label: String,
    /// Lines, drawn in order.
    pub series: Vec<Series>,
}

/// Stacked panels sharing the x axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title above the first panel.
    pub title: String,
    /// X-axis label with unit, e.g. `time \[s\]`.
    pub x_label: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// A time window shaded in every panel, e.g. the metric or steady-state window.
    pub shade: Option<Shade>,
    /// A zoom inset on a short time window (where chattering is the point).
    pub zoom: Option<Zoom>,
}

/// A zoom inset: the time window `[from, to]`, drawn in panel `panel` (`None`: every panel).
#[derive(Debug, Clone, PartialEq)]
pub struct Zoom {
    /// Start \[s\].
    pub from: f64,
    /// End \[s\].
    pub to: f64,
    /// The panel (top is 0) that gets the inset; `None`: every panel.
    pub panel: Option<usize>,
}

/// A shaded time window and what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Shade {
    /// Start \[s\].
    pub from: f64,
    /// End \[s\].
    pub to: f64,
    /// Legend text, e.g. `final window`.
    pub label: String,
}

/// Line colours (colour-blind-friendly tab10 subset).
pub(crate) const PALETTE: [[u8; 3]; 6] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
];
/// Dashed lines (references) are drawn in dark grey.
pub(crate) const DASHED: [u8; 3] = [60, 60, 60];

/// The colour of each series of a panel: its own index, dark grey when dashed, else the next
/// palette colour in turn.
pub(crate) fn colours(panel: &Panel) -> Vec<[u8; 3]> {
    let mut next = 0;
    panel
        .series
        .iter()
        .map(|s| match (s.colour, s.dashed) {
            (Some(i), _) => PALETTE[i % PALETTE.len()],
            (None, true) => DASHED,
            (None, false) => {
                next += 1;
                PALETTE[(next - 1) % PALETTE.len()]
            }
        })
        .collect()
}

pub(crate) const MARGIN_LEFT: f64 = 118.0;
pub(crate) const MARGIN_RIGHT: f64 = 24.0;
pub(crate) const MARGIN_TOP: f64 = 44.0;
pub(crate) const MARGIN_BOTTOM: f64 = 64.0;
pub(crate) const PANEL_GAP: f64 = 34.0;

/// A panel's plotting rectangle and data ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    pub left: f64,
    pub top: f64,
    pub width: f64,
    pub height: f64,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    /// Some data lie beyond the drawable range and are drawn at its edge (`axis`).
    pub clipped: bool,
}

impl Frame {
    pub fn px(&self, x: f64) -> f64 {
        self.left + (x - self.x_range.0) / (self.x_range.1 - self.x_range.0) * self.width
    }
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Widens a degenerate range and pads it by 5 %, within the drawable limits (`axis`).
fn padded(range: Option<(f64, f64)>) -> Drawable {
    let (lo, hi) = range.unwrap_or((0.0, 1.0));
    let clipped = lo < -axis::LIMIT || hi > axis::LIMIT;
    let (lo, hi) = (lo.max(-axis::LIMIT), hi.min(axis::LIMIT));
    let (lo, hi) = if hi - lo <= f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - d, hi + d)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    };
    let d = axis::drawable(lo, hi);
    Drawable {
        clipped: clipped || d.clipped,
        ..d
    }
}

impl Figure {
    /// The frames of the panels, top to bottom.
    pub(crate) fn frames(&self) -> Vec<Frame> {
        let n = self.panels.len().max(1) as f64;
        let x_range = finite_range(
            self.panels
                .iter()
                .flat_map(|p| p.series.iter())
                .flat_map(|s| s.x.iter().copied()),
        )
        .map(|(a, b)| if b > a { (a, b) } else { (a, a + 1.0) })
        .map(|(a, b)| axis::drawable(a, b))
        .unwrap_or(axis::drawable(0.0, 1.0));
        let width = self.width as f64 - MARGIN_LEFT - MARGIN_RIGHT;
        let height = (self.height as f64 - MARGIN_TOP - MARGIN_BOTTOM - PANEL_GAP * (n - 1.0)) / n;
        self.panels
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let y = padded(finite_range(
                    p.series.iter().flat_map(|s| s.y.iter().copied()),
                ));
                Frame {
                    left: MARGIN_LEFT,
                    top: MARGIN_TOP + i as f64 * (height + PANEL_GAP),
                    width,
                    height,
                    x_range: (x_range.lo, x_range.hi),
                    y_range: (y.lo, y.hi),
                    clipped: x_range.clipped || y.clipped,
                }
            })
            .collect()
    }
}

/// Points of a series reduced to at most four per pixel column (first, min, max, last, in time
/// order): the drawn line keeps every extreme, so chattering stays visible at any length.
pub(crate) fn envelope(series: &Series, frame: &Frame) -> Vec<(f64, f64)> {
    let columns = frame.width.max(1.0) as usize;
    if series.x.len() <= 4 * columns {
        return series
            .x
            .iter()
            .zip(&series.y)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(x, y)| (*x, *y))
            .collect();
    }
    let mut out = Vec::with_capacity(4 * columns);
    let mut bucket: Option<(usize, Vec<(f64, f64)>)> = None;
    let flush = |b: &mut Vec<(f64, f64)>, out: &mut Vec<(f64, f64)>| {
        if b.is_empty() {
            return;
        }
        let first = 0;
        let last = b.len() - 1;
        let (mut imin, mut imax) = (0, 0);
        for (i, p) in b.iter().enumerate() {
            if p.1 < b[imin].1 {
                imin = i;
            }
            if p.1 > b[imax].1 {
                imax = i;
            }
        }
        let mut idx = vec![first, imin, imax, last];
        idx.sort_unstable();
        idx.dedup();
        out.extend(idx.into_iter().map(|i| b[i]));
        b.clear();
    };
    for (x, y) in series.x.iter().zip(&series.y) {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        let col = ((frame.px(*x) - frame.left).max(0.0) as usize).min(columns);
        match &mut bucket {
            Some((c, b)) if *c == col => b.push((*x, *y)),
            Some((c, b)) => {
                flush(b, &mut out);
                *c = col;
                b.push((*x, *y));
            }
            None => bucket = Some((col, vec![(*x, *y)])),
        }
    }
    if let Some((_, mut b)) = bucket {
        flush(&mut b, &mut out);
    }
    out
}
