//! The figures drawn by `plotters`, with a vector font (DejaVu Sans, shipped in `fonts/` under its
//! free license) for PNG and the viewer's sans-serif for SVG: one panel per quantity with its
//! unit, a light grid, a translucent legend, and the series with the smallest range drawn last
//! so that a small series is never hidden under a large one.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use crate::axis;
use crate::figure::{colours, envelope, Figure, Frame, Series};

/// The font every PNG text is drawn with.
const FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Registers the shipped font once (plotters' `ab_glyph` back end draws only registered fonts).
pub(crate) fn fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font (a test draws with them).
        let _ = register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

pub(crate) fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("cannot draw the figure: {e:?}")
}

/// A tick or cell label: at most 4 significant digits, scientific outside [1e-3, 1e4).
pub(crate) fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e4).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.2e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            None => s,
        }
    }
}

/// A tick value that is zero but for rounding (3.47e-18 on a 0.05-wide axis) as 0.
pub(crate) fn snap(v: f64, span: f64) -> f64 {
    if v.abs() < 1e-9 * span.abs() {
        0.0
    } else {
        v
    }
}

fn range(ys: &[f64]) -> f64 {
    let (lo, hi) = ys
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if hi >= lo {
        hi - lo
    } else {
        0.0
    }
}

/// The legend's corner: the one whose box (a third of the width, 40 % of the height) holds the
/// fewest data points, so that the translucent legend covers as little as possible.
/// The four corners (upper right, upper left, lower right, lower left) from the emptiest.
fn emptiest_corner(panel: &crate::figure::Panel, frame: &Frame) -> [usize; 4] {
    let ((x0, x1), (y0, y1)) = (frame.x_range, frame.y_range);
    let (wx, wy) = ((x1 - x0) / 3.0, 0.4 * (y1 - y0));
    let mut counts = [0usize; 4]; // upper right, upper left, lower right, lower left
    for s in &panel.series {
        let stride = (s.x.len() / 4000).max(1);
        for (x, y) in s.x.iter().zip(&s.y).step_by(stride) {
            let (right, left) = (*x >= x1 - wx, *x <= x0 + wx);
            let (upper, lower) = (*y >= y1 - wy, *y <= y0 + wy);
            for (k, inside) in [right && upper, left && upper, right && lower, left && lower]
                .into_iter()
                .enumerate()
            {
                counts[k] += usize::from(inside);
            }
        }
    }
    let mut ranked = [0usize, 1, 2, 3];
    ranked.sort_by_key(|k| (counts[*k], *k));
    ranked
}

const CORNERS: [SeriesLabelPosition; 4] = [
    SeriesLabelPosition::UpperRight,
    SeriesLabelPosition::UpperLeft,
    SeriesLabelPosition::LowerRight,
    SeriesLabelPosition::LowerLeft,
];

/// Draws `fig` on `root`.
pub(crate) fn draw<DB: DrawingBackend>(
    fig: &Figure,
    root: &DrawingArea<DB, Shift>,
) -> Result<(), String> {
    fonts();
    root.fill(&WHITE).map_err(err)?;
    let (w, _) = root.dim_in_pixel();
    let (title, body) = root.split_vertically(36);
    title
        .draw_text(
            &fig.title,
            &TextStyle::from((FAMILY, 19).into_font()).pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            )),
            (w as i32 / 2, 20),
        )
        .map_err(err)?;
    let frames = fig.frames();
    let n = fig.panels.len().max(1);
    let areas = body.split_evenly((n, 1));
    for (i, ((area, panel), frame)) in areas.iter().zip(&fig.panels).zip(&frames).enumerate() {
        let last = i + 1 == n;
        let (x0, x1) = frame.x_range;
        let (y0, y1) = frame.y_range;
        let mut chart = ChartBuilder::on(area)
            .margin_left(10)
            .margin_right(24)
            .margin_top(6)
            .margin_bottom(if last { 4 } else { 10 })
            .x_label_area_size(if last { 46 } else { 24 })
            .y_label_area_size(84)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(TRANSPARENT)
            .axis_style(RGBColor(90, 90, 90))
            .x_labels(10)
            .y_labels(6)
            .x_label_formatter(&|v| tick(snap(*v, x1 - x0)))
            .y_label_formatter(&|v| tick(snap(*v, y1 - y0)))
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 15))
            .x_desc(if last { fig.x_label.as_str() } else { "" })
            .y_desc(panel.y_label.as_str())
            .draw()
            .map_err(err)?;
        let (plot_w, plot_h) = chart.plotting_area().dim_in_pixel();
        let pixel_frame = Frame {
            left: 0.0,
            top: 0.0,
            width: plot_w as f64,
            height: plot_h as f64,
            x_range: frame.x_range,
            y_range: frame.y_range,
            clipped: frame.clipped,
        };
        if let Some(sh) = &fig.shade {
            let (a, b) = (sh.from.max(x0), sh.to.min(x1));
            if b > a {
                let grey = RGBColor(110, 110, 110).mix(0.13);
                let anno = chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(a, y0), (b, y1)],
                        grey.filled(),
                    )))
                    .map_err(err)?;
                if i == 0 {
                    anno.label(sh.label.as_str()).legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 22, y + 5)], grey.filled())
                    });
                }
            }
        }
        let palette = colours(panel);
        let corners = emptiest_corner(panel, frame);
        // Largest range first: the smallest series is drawn last, on top.
        let mut order: Vec<usize> = (0..panel.series.len()).collect();
        order.sort_by(|a, b| {
            range(&panel.series[*b].y)
                .total_cmp(&range(&panel.series[*a].y))
                .then(a.cmp(b))
        });
        for k in order {
            let s = &panel.series[k];
            let [r, g, b] = palette[k];
            let colour = RGBColor(r, g, b);
            let points: Vec<(f64, f64)> = envelope(s, &pixel_frame)
                .into_iter()
                .map(|(x, y)| (axis::clamp((x0, x1), x), axis::clamp((y0, y1), y)))
                .collect();
            // 2 px lines drawn as two 1 px polylines a pixel apart: a wide polyline's miter
            // joins spike at the acute turns of a chattering envelope.
            let style = colour.stroke_width(1);
            let dy = (y1 - y0) / plot_h.max(1) as f64;
            let legend = move |(x, y): (i32, i32)| {
                PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(3))
            };
            let anno = if s.markers {
                chart
                    .draw_series(
                        markers(s, (x0, x1), (y0, y1))
                            .map(|p| Circle::new(p, 2, colour.mix(0.7).filled())),
                    )
                    .map_err(err)?
            } else if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(points, 7, 5, colour.stroke_width(2)))
                    .map_err(err)?
            } else {
                let shifted: Vec<(f64, f64)> = points.iter().map(|(x, y)| (*x, y + dy)).collect();
                chart
                    .draw_series(LineSeries::new(shifted, style))
                    .map_err(err)?;
                chart
                    .draw_series(LineSeries::new(points, style))
                    .map_err(err)?
            };
            // Unlabelled series (the overlay's many runs) stay out of the legend.
            if !s.label.is_empty() && s.markers {
                anno.label(s.label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 11, y), 3, colour.filled()));
            } else if !s.label.is_empty() {
                anno.label(s.label.as_str()).legend(legend);
            }
        }
        if let Some(z) = fig.zoom.as_ref().filter(|z| z.panel.is_none_or(|p| p == i)) {
            let window = (z.from, z.to);
            let (px, py) = chart.plotting_area().get_pixel_range();
            let (ax, ay) = area.get_pixel_range();
            inset(
                area,
                panel,
                &palette,
                window,
                (px, py),
                (ax.start, ay.start),
                corners[1],
            )?;
        }
        if frame.clipped {
            // At the top centre, on a white box: the legend takes a corner.
            let note = format!("values beyond ±{} drawn at the edge", tick(axis::LIMIT));
            let half = 3 * note.chars().count() as i32 + 6;
            let style = TextStyle::from((FAMILY, 12).into_font())
                .color(&RGBColor(160, 30, 30))
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Top,
                ));
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((0.5 * x0 + 0.5 * x1, y1))
                        + Rectangle::new([(-half, 2), (half, 19)], WHITE.mix(0.85).filled())
                        + Text::new(note, (0, 5), style),
                ))
                .map_err(err)?;
        }
        if panel.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .position(CORNERS[corners[0]].clone())
                .background_style(WHITE.mix(0.72))
                .border_style(RGBColor(190, 190, 190))
                .label_font((FAMILY, 13))
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// A zoom inset of `panel` on the time `window`, in `corner` of the plotting area (pixel
/// ranges `plot`, the panel area's origin `origin`): the same series, their own y range.
fn inset<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &crate::figure::Panel,
    palette: &[[u8; 3]],
    (t0, t1): (f64, f64),
    (px, py): (std::ops::Range<i32>, std::ops::Range<i32>),
    (ox, oy): (i32, i32),
    corner: usize,
) -> Result<(), String> {
    let (w, h) = (
        (px.end - px.start) * 32 / 100,
        (py.end - py.start) * 44 / 100,
    );
    if w < 120 || h < 70 || t1 <= t0 {
        return Ok(());
    }
    let right = corner % 2 == 0;
    let upper = corner < 2;
    let x = if right { px.end - w - 8 } else { px.start + 56 };
    let y = if upper { py.start + 6 } else { py.end - h - 26 };
    let sub = area
        .clone()
        .shrink(((x - ox) as u32, (y - oy) as u32), (w as u32, h as u32));
    sub.fill(&WHITE).map_err(err)?;
    let inside = |s: &crate::figure::Series| -> Vec<(f64, f64)> {
        s.x.iter()
            .zip(&s.y)
            .filter(|(t, v)| **t >= t0 && **t <= t1 && v.is_finite())
            .map(|(t, v)| (*t, *v))
            .collect()
    };
    let ys: Vec<f64> = panel
        .series
        .iter()
        .flat_map(|s| inside(s).into_iter().map(|p| p.1))
        .collect();
    let (lo, hi) = ys
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if hi < lo {
        return Ok(());
    }
    let (lo, hi) = (lo.max(-axis::LIMIT), hi.min(axis::LIMIT));
    let pad = if hi > lo {
        0.08 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-12)
    };
    let y = axis::drawable(lo - pad, hi + pad);
    let t = axis::drawable(t0, t1);
    let mut chart = ChartBuilder::on(&sub)
        .margin(4)
        .margin_top(16)
        .x_label_area_size(18)
        .y_label_area_size(52)
        .build_cartesian_2d(t.lo..t.hi, y.lo..y.hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .bold_line_style(RGBColor(225, 225, 225))
        .light_line_style(TRANSPARENT)
        .x_labels(3)
        .y_labels(3)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .label_style((FAMILY, 11))
        .draw()
        .map_err(err)?;
    for (k, s) in panel.series.iter().enumerate() {
        let [r, g, b] = palette[k];
        let style = RGBColor(r, g, b).stroke_width(1);
        let points: Vec<(f64, f64)> = inside(s)
            .into_iter()
            .map(|(t, v)| (t, axis::clamp((y.lo, y.hi), v)))
            .collect();
        if s.markers {
            let colour = RGBColor(r, g, b);
            chart
                .draw_series(
                    markers(s, (t.lo, t.hi), (y.lo, y.hi))
                        .map(|p| Circle::new(p, 2, colour.filled())),
                )
                .map_err(err)?;
        } else if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(points, 5, 4, style))
                .map_err(err)?;
        } else {
            chart
                .draw_series(LineSeries::new(points, style))
                .map_err(err)?;
        }
    }
    sub.draw(&Rectangle::new(
        [(0, 0), (w - 1, h - 1)],
        RGBColor(120, 120, 120).stroke_width(1),
    ))
    .map_err(err)?;
    sub.draw_text(
        &format!("zoom {} to {} s", tick(t0), tick(t1)),
        &TextStyle::from((FAMILY, 11).into_font()),
        (56, 3),
    )
    .map_err(err)
}

/// An RGB buffer as a PNG file.
pub(crate) fn png(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// The figure as a PNG file.
pub(crate) fn render_png(fig: &Figure) -> Result<Vec<u8>, String> {
    let mut rgb = vec![255u8; (fig.width * fig.height * 3) as usize];
    {
        let root =
            BitMapBackend::with_buffer(&mut rgb, (fig.width, fig.height)).into_drawing_area();
        draw(fig, &root)?;
    }
    png(fig.width, fig.height, &rgb)
}

/// The figure as an SVG document.
pub(crate) fn render_svg(fig: &Figure) -> String {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (fig.width, fig.height)).into_drawing_area();
        if let Err(e) = draw(fig, &root) {
            return format!("<svg xmlns=\"http://www.w3.org/2000/svg\"><text>{e}</text></svg>");
        }
    }
    out
}

/// Most points a scatter draws; a larger one is thinned evenly (every k-th point).
const MAX_MARKERS: usize = 20_000;

/// A scatter's finite points inside (clamped to) the axes' ranges, thinned to [`MAX_MARKERS`].
fn markers(s: &Series, x: (f64, f64), y: (f64, f64)) -> impl Iterator<Item = (f64, f64)> + '_ {
    let step = s.x.len().div_ceil(MAX_MARKERS).max(1);
    s.x.iter()
        .zip(&s.y)
        .step_by(step)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(move |(a, b)| (axis::clamp(x, *a), axis::clamp(y, *b)))
}

#[cfg(test)]
mod tests {
    use super::tick;

    #[test]
    fn labels_have_four_significant_digits() {
        assert_eq!(tick(0.412_37), "0.4124");
        assert_eq!(tick(1234.6), "1235");
        assert_eq!(tick(-2e-6), "-2e-6");
        assert_eq!(tick(1.5e5), "1.5e5");
        assert_eq!(tick(2.0), "2");
    }
}
