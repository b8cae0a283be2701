//! PNG back end: a tiny RGB rasterizer with an 8×8 bitmap font drawn at 2× (16 px glyphs).

use font8x8::legacy::BASIC_LEGACY;

use crate::figure::{colours, envelope, Figure, Frame};
use crate::ticks::{label, ticks};

const SCALE: i64 = 2;
pub(crate) const GLYPH: i64 = 8 * SCALE;

pub(crate) struct Canvas {
    w: i64,
    h: i64,
    px: Vec<u8>,
}

impl Canvas {
    pub(crate) fn new(w: u32, h: u32) -> Self {
        Canvas {
            w: w as i64,
            h: h as i64,
            px: vec![255; (w * h * 3) as usize],
        }
    }

    pub(crate) fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && x < self.w && y < self.h {
            let i = ((y * self.w + x) * 3) as usize;
            self.px[i..i + 3].copy_from_slice(&c);
        }
    }

    pub(crate) fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: [u8; 3]) {
        for y in y0..=y1 {
            for x in x0..=x1 {
                self.set(x, y, c);
            }
        }
    }

    /// A line of width ~2 px, optionally dashed, clipped to `clip` (x0, y0, x1, y1).
    #[allow(clippy::too_many_arguments)]
    fn line(
        &mut self,
        a: (f64, f64),
        b: (f64, f64),
        c: [u8; 3],
        dashed: bool,
        phase: &mut f64,
        clip: (i64, i64, i64, i64),
    ) {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt();
        let n = (len * 2.0).ceil().max(1.0) as usize;
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let d = *phase + s * len;
            if dashed && (d % 12.0) > 7.0 {
                continue;
            }
            let x = (a.0 + s * dx).round() as i64;
            let y = (a.1 + s * dy).round() as i64;
            if x < clip.0 || x > clip.2 || y < clip.1 || y > clip.3 {
                continue;
            }
            self.set(x, y, c);
            self.set(x + 1, y, c);
            self.set(x, y + 1, c);
        }
        *phase += len;
    }

    pub(crate) fn text(&mut self, x: i64, y: i64, s: &str, c: [u8; 3]) {
        for (k, ch) in s.chars().enumerate() {
            let glyph = BASIC_LEGACY[(ch as usize).min(127)];
            for (gy, row) in glyph.iter().enumerate() {
                for gx in 0..8 {
                    if row >> gx & 1 == 1 {
                        let (px, py) = (x + k as i64 * GLYPH + gx * SCALE, y + gy as i64 * SCALE);
                        self.rect(px, py, px + SCALE - 1, py + SCALE - 1, c);
                    }
                }
            }
        }
    }

    /// Text rotated 90° counter-clockwise, starting at the bottom (x, y) and reading upwards,
    /// with glyphs `scale` times 8 px.
    pub(crate) fn text_up(&mut self, x: i64, y: i64, s: &str, c: [u8; 3], scale: i64) {
        let advance = 8 * scale;
        for (k, ch) in s.chars().enumerate() {
            let glyph = BASIC_LEGACY[(ch as usize).min(127)];
            for (gy, row) in glyph.iter().enumerate() {
                for gx in 0..8 {
                    if row >> gx & 1 == 1 {
                        let px = x + gy as i64 * scale;
                        let py = y - k as i64 * advance - gx * scale;
                        self.rect(px, py - scale + 1, px + scale - 1, py, c);
                    }
                }
            }
        }
    }
}

pub(crate) fn text_width(s: &str) -> i64 {
    s.chars().count() as i64 * GLYPH
}

pub(crate) fn ascii(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_ascii() { c } else { '?' })
        .collect()
}

fn draw_frame(cv: &mut Canvas, f: &Frame, y_label: &str, x_label: Option<&str>) {
    let (l, t) = (f.left.round() as i64, f.top.round() as i64);
    let (r, b) = (
        (f.left + f.width).round() as i64,
        (f.top + f.height).round() as i64,
    );
    let grid = [230, 230, 230];
    let axis = [0, 0, 0];
    let (xt, xs) = ticks(f.x_range.0, f.x_range.1, 8);
    for v in &xt {
        let x = f.px(*v).round() as i64;
        cv.rect(x, t, x, b, grid);
        cv.rect(x, b, x, b + 5, axis);
        if x_label.is_some() {
            let s = label(*v, xs);
            cv.text(x - text_width(&s) / 2, b + 9, &s, axis);
        }
    }
    let (yt, ys) = ticks(f.y_range.0, f.y_range.1, 5);
    for v in &yt {
        let y = f.py(*v).round() as i64;
        cv.rect(l, y, r, y, grid);
        cv.rect(l - 5, y, l, y, axis);
        let s = label(*v, ys);
        cv.text(l - 9 - text_width(&s), y - GLYPH / 2, &s, axis);
    }
    cv.rect(l, t, r, t, axis);
    cv.rect(l, b, r, b, axis);
    cv.rect(l, t, l, b, axis);
    cv.rect(r, t, r, b, axis);
    let yl = ascii(y_label);
    // Full-size glyphs when the label fits the panel's height, half-size otherwise.
    let scale = if text_width(&yl) <= b - t { SCALE } else { 1 };
    let length = yl.chars().count() as i64 * 8 * scale;
    cv.text_up(6, (t + b) / 2 + length / 2, &yl, axis, scale);
    if let Some(xl) = x_label {
        let xl = ascii(xl);
        cv.text((l + r) / 2 - text_width(&xl) / 2, b + 32, &xl, axis);
    }
}

/// Renders the figure as an RGB PNG.
pub(crate) fn render_png(fig: &Figure) -> Result<Vec<u8>, String> {
    let mut cv = Canvas::new(fig.width, fig.height);
    let frames = fig.frames();
    let last = frames.len().saturating_sub(1);
    let title = ascii(&fig.title);
    cv.text(
        (fig.width as i64 - text_width(&title)) / 2,
        12,
        &title,
        [0, 0, 0],
    );
    for (i, (panel, f)) in fig.panels.iter().zip(&frames).enumerate() {
        draw_frame(
            &mut cv,
            f,
            &panel.y_label,
            (i == last).then_some(fig.x_label.as_str()),
        );
        let clip = (
            f.left.round() as i64 + 1,
            f.top.round() as i64 + 1,
            (f.left + f.width).round() as i64 - 1,
            (f.top + f.height).round() as i64 - 1,
        );
        let palette = colours(panel);
        for (s, &c) in panel.series.iter().zip(&palette) {
            let pts = envelope(s, f);
            let mut phase = 0.0;
            for w in pts.windows(2) {
                let a = (f.px(w[0].0), f.py(w[0].1));
                let b = (f.px(w[1].0), f.py(w[1].1));
                cv.line(a, b, c, s.dashed, &mut phase, clip);
            }
        }
        // Legend, top right inside the panel.
        // Series without a label (e.g. the 2nd..20th run of an overlay) stay out of the legend.
        let labelled = panel.series.iter().filter(|s| !s.label.is_empty()).count() as i64;
        let widest = panel
            .series
            .iter()
            .map(|s| text_width(&ascii(&s.label)))
            .max()
            .unwrap_or(0);
        let lx = (f.left + f.width) as i64 - widest - 56;
        let mut ly = f.top as i64 + 6;
        if labelled > 0 {
            let h = labelled * (GLYPH + 4) + 4;
            cv.rect(
                lx - 6,
                ly - 2,
                (f.left + f.width) as i64 - 4,
                ly + h - 2,
                [250, 250, 250],
            );
        }
        for (s, &c) in panel.series.iter().zip(&palette) {
            if s.label.is_empty() {
                continue;
            }
            let mut phase = 0.0;
            let y = (ly + GLYPH / 2) as f64;
            cv.line(
                (lx as f64, y),
                (lx as f64 + 30.0, y),
                c,
                s.dashed,
                &mut phase,
                (0, 0, i64::MAX, i64::MAX),
            );
            cv.text(lx + 36, ly, &ascii(&s.label), [0, 0, 0]);
            ly += GLYPH + 4;
        }
    }
    encode_png(&cv)
}

/// The canvas as an RGB PNG file.
pub(crate) fn encode_png(cv: &Canvas) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, cv.w as u32, cv.h as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(&cv.px).map_err(|e| e.to_string())?;
    }
    Ok(out)
}
