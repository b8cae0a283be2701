//! A heatmap: one value per cell of a two-axis grid, with a colour bar (PNG and SVG).

use std::fmt::Write;

use crate::raster::{ascii, encode_png, text_width, Canvas, GLYPH};
use crate::svg::{esc, rgb};
use crate::ticks::{label, ticks};

/// Values on a grid of `x_values.len()` columns × `y_values.len()` rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Title above the grid.
    pub title: String,
    /// X-axis label (the first grid axis).
    pub x_label: String,
    /// Y-axis label (the second grid axis).
    pub y_label: String,
    /// Tick text of each column.
    pub x_values: Vec<String>,
    /// Tick text of each row, bottom to top.
    pub y_values: Vec<String>,
    /// `z[row][column]`; `None` (no completed run) is drawn hatched grey.
    pub z: Vec<Vec<Option<f64>>>,
    /// Label of the colour bar (the metric and its unit).
    pub colour_label: String,
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
}

/// Viridis, sampled at nine stops and interpolated linearly (perceptually uniform, readable
/// in grey and by colour-blind readers).
const VIRIDIS: [[f64; 3]; 9] = [
    [68.0, 1.0, 84.0],
    [71.0, 44.0, 122.0],
    [59.0, 81.0, 139.0],
    [44.0, 113.0, 142.0],
    [33.0, 144.0, 141.0],
    [39.0, 173.0, 129.0],
    [92.0, 200.0, 99.0],
    [170.0, 220.0, 50.0],
    [253.0, 231.0, 37.0],
];

fn viridis(t: f64) -> [u8; 3] {
    let t = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (t.floor() as usize).min(VIRIDIS.len() - 2);
    let f = t - i as f64;
    let mut c = [0u8; 3];
    for k in 0..3 {
        c[k] = (VIRIDIS[i][k] + f * (VIRIDIS[i + 1][k] - VIRIDIS[i][k])).round() as u8;
    }
    c
}

/// Four significant digits, in plain form between 1e-3 and 1e5, scientific outside.
fn significant(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

const MISSING: [u8; 3] = [200, 200, 200];
const LEFT: f64 = 150.0;
const RIGHT: f64 = 170.0;
const TOP: f64 = 50.0;
const BOTTOM: f64 = 80.0;

struct Layout {
    left: f64,
    top: f64,
    cell_w: f64,
    cell_h: f64,
    cols: usize,
    rows: usize,
    range: (f64, f64),
}

impl Heatmap {
    fn layout(&self) -> Layout {
        let cols = self.x_values.len().max(1);
        let rows = self.y_values.len().max(1);
        let range = self
            .z
            .iter()
            .flatten()
            .flatten()
            .filter(|v| v.is_finite())
            .fold(None, |acc: Option<(f64, f64)>, &v| {
                Some(acc.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
            })
            .map(|(lo, hi)| {
                if hi > lo {
                    (lo, hi)
                } else {
                    (lo - 0.5, hi + 0.5)
                }
            })
            .unwrap_or((0.0, 1.0));
        Layout {
            left: LEFT,
            top: TOP,
            cell_w: (self.width as f64 - LEFT - RIGHT) / cols as f64,
            cell_h: (self.height as f64 - TOP - BOTTOM) / rows as f64,
            cols,
            rows,
            range,
        }
    }

    fn colour(&self, l: &Layout, v: Option<f64>) -> [u8; 3] {
        match v {
            Some(v) if v.is_finite() => viridis((v - l.range.0) / (l.range.1 - l.range.0)),
            _ => MISSING,
        }
    }

    fn cell(&self, row: usize, col: usize) -> Option<f64> {
        self.z.get(row).and_then(|r| r.get(col)).copied().flatten()
    }

    /// The heatmap as an RGB PNG file.
    pub fn to_png(&self) -> Result<Vec<u8>, String> {
        let l = self.layout();
        let mut cv = Canvas::new(self.width, self.height);
        let black = [0, 0, 0];
        let title = ascii(&self.title);
        cv.text(
            (self.width as i64 - text_width(&title)) / 2,
            14,
            &title,
            black,
        );
        for row in 0..l.rows {
            for col in 0..l.cols {
                let x0 = (l.left + col as f64 * l.cell_w).round() as i64;
                let x1 = (l.left + (col + 1) as f64 * l.cell_w).round() as i64 - 1;
                // Row 0 at the bottom.
                let y1 = (l.top + (l.rows - row) as f64 * l.cell_h).round() as i64 - 1;
                let y0 = (l.top + (l.rows - row - 1) as f64 * l.cell_h).round() as i64;
                let v = self.cell(row, col);
                cv.rect(x0, y0, x1, y1, self.colour(&l, v));
                if v.is_none() {
                    for d in (0..(x1 - x0 + y1 - y0)).step_by(8) {
                        for k in 0..=(y1 - y0) {
                            let x = x0 + d - k;
                            if x >= x0 && x <= x1 {
                                cv.set(x, y0 + k, [150, 150, 150]);
                            }
                        }
                    }
                }
                if let Some(v) = v {
                    let s = significant(v);
                    if text_width(&s) + 8 < x1 - x0 && GLYPH + 4 < y1 - y0 {
                        let t = (v - l.range.0) / (l.range.1 - l.range.0);
                        let ink = if t > 0.6 { black } else { [255, 255, 255] };
                        cv.text(
                            (x0 + x1) / 2 - text_width(&s) / 2,
                            (y0 + y1) / 2 - GLYPH / 2,
                            &s,
                            ink,
                        );
                    }
                }
            }
        }
        let bottom = (l.top + l.rows as f64 * l.cell_h).round() as i64;
        for (col, text) in self.x_values.iter().enumerate() {
            let x = (l.left + (col as f64 + 0.5) * l.cell_w).round() as i64;
            let t = ascii(text);
            cv.text(x - text_width(&t) / 2, bottom + 8, &t, black);
        }
        for (row, text) in self.y_values.iter().enumerate() {
            let y = (l.top + (l.rows as f64 - row as f64 - 0.5) * l.cell_h).round() as i64;
            let t = ascii(text);
            cv.text(l.left as i64 - 8 - text_width(&t), y - GLYPH / 2, &t, black);
        }
        let xl = ascii(&self.x_label);
        let mid = (l.left + l.cols as f64 * l.cell_w / 2.0).round() as i64;
        cv.text(mid - text_width(&xl) / 2, bottom + 40, &xl, black);
        let yl = ascii(&self.y_label);
        let height = bottom - l.top as i64;
        let scale = if text_width(&yl) <= height { 2 } else { 1 };
        let len = yl.chars().count() as i64 * 8 * scale;
        cv.text_up(8, (l.top as i64 + bottom) / 2 + len / 2, &yl, black, scale);
        // Colour bar.
        let bx0 = self.width as i64 - RIGHT as i64 + 24;
        let bx1 = bx0 + 22;
        let (by0, by1) = (l.top as i64, bottom);
        for y in by0..=by1 {
            let t = (by1 - y) as f64 / (by1 - by0).max(1) as f64;
            cv.rect(bx0, y, bx1, y, viridis(t));
        }
        let (bt, bs) = ticks(l.range.0, l.range.1, 5);
        for v in bt {
            let y = by1 - ((v - l.range.0) / (l.range.1 - l.range.0) * (by1 - by0) as f64) as i64;
            cv.rect(bx1, y, bx1 + 4, y, black);
            cv.text(bx1 + 8, y - GLYPH / 2, &label(v, bs), black);
        }
        let cl = ascii(&self.colour_label);
        let scale = if text_width(&cl) <= by1 - by0 { 2 } else { 1 };
        let len = cl.chars().count() as i64 * 8 * scale;
        cv.text_up(
            self.width as i64 - 22,
            (by0 + by1) / 2 + len / 2,
            &cl,
            black,
            scale,
        );
        encode_png(&cv)
    }

    /// The heatmap as an SVG document.
    pub fn to_svg(&self) -> String {
        let l = self.layout();
        let (w, h) = (self.width, self.height);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Arial, sans-serif" font-size="13">"#
        );
        let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        let _ = writeln!(
            s,
            r##"<defs><pattern id="missing" width="8" height="8" patternUnits="userSpaceOnUse" patternTransform="rotate(45)"><rect width="8" height="8" fill="#c8c8c8"/><line x1="0" y1="0" x2="0" y2="8" stroke="#969696" stroke-width="2"/></pattern></defs>"##
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="28" text-anchor="middle" font-size="16">{}</text>"#,
            w / 2,
            esc(&self.title)
        );
        for row in 0..l.rows {
            for col in 0..l.cols {
                let x = l.left + col as f64 * l.cell_w;
                let y = l.top + (l.rows - row - 1) as f64 * l.cell_h;
                let v = self.cell(row, col);
                let fill = match v {
                    Some(_) => rgb(self.colour(&l, v)),
                    None => "url(#missing)".to_string(),
                };
                let title = v.map_or("no completed run".to_string(), |v| format!("{v}"));
                let _ = writeln!(
                    s,
                    r#"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{fill}"><title>{}</title></rect>"#,
                    l.cell_w,
                    l.cell_h,
                    esc(&title)
                );
                if let Some(v) = v {
                    if l.cell_w > 80.0 && l.cell_h > 20.0 {
                        let t = (v - l.range.0) / (l.range.1 - l.range.0);
                        let ink = if t > 0.6 { "black" } else { "white" };
                        let _ = writeln!(
                            s,
                            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="{ink}">{}</text>"#,
                            x + l.cell_w / 2.0,
                            y + l.cell_h / 2.0 + 4.5,
                            significant(v)
                        );
                    }
                }
            }
        }
        let bottom = l.top + l.rows as f64 * l.cell_h;
        for (col, text) in self.x_values.iter().enumerate() {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                l.left + (col as f64 + 0.5) * l.cell_w,
                bottom + 20.0,
                esc(text)
            );
        }
        for (row, text) in self.y_values.iter().enumerate() {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
                l.left - 8.0,
                l.top + (l.rows as f64 - row as f64 - 0.5) * l.cell_h + 4.5,
                esc(text)
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            l.left + l.cols as f64 * l.cell_w / 2.0,
            bottom + 48.0,
            esc(&self.x_label)
        );
        let cy = (l.top + bottom) / 2.0;
        let _ = writeln!(
            s,
            r#"<text x="20" y="{cy:.1}" text-anchor="middle" transform="rotate(-90 20 {cy:.1})">{}</text>"#,
            esc(&self.y_label)
        );
        let bx = w as f64 - RIGHT + 24.0;
        let _ = writeln!(
            s,
            r#"<defs><linearGradient id="bar" x1="0" y1="1" x2="0" y2="0">{}</linearGradient></defs>"#,
            (0..VIRIDIS.len())
                .map(|k| {
                    let t = k as f64 / (VIRIDIS.len() - 1) as f64;
                    format!(
                        r#"<stop offset="{t:.3}" stop-color="{}"/>"#,
                        rgb(viridis(t))
                    )
                })
                .collect::<String>()
        );
        let _ = writeln!(
            s,
            r#"<rect x="{bx:.1}" y="{:.1}" width="22" height="{:.1}" fill="url(#bar)"/>"#,
            l.top,
            bottom - l.top
        );
        let (bt, bs) = ticks(l.range.0, l.range.1, 5);
        for v in bt {
            let y = bottom - (v - l.range.0) / (l.range.1 - l.range.0) * (bottom - l.top);
            let _ = writeln!(
                s,
                r#"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="black"/><text x="{:.1}" y="{:.1}">{}</text>"#,
                bx + 22.0,
                bx + 26.0,
                bx + 30.0,
                y + 4.5,
                esc(&label(v, bs))
            );
        }
        let cx = w as f64 - 16.0;
        let _ = writeln!(
            s,
            r#"<text x="{cx:.1}" y="{cy:.1}" text-anchor="middle" transform="rotate(-90 {cx:.1} {cy:.1})">{}</text>"#,
            esc(&self.colour_label)
        );
        s.push_str("</svg>\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_cells_and_missing_ones() {
        let h = Heatmap {
            title: "t".into(),
            x_label: "kp".into(),
            y_label: "kd".into(),
            x_values: vec!["1".into(), "2".into(), "3".into()],
            y_values: vec!["a".into(), "b".into()],
            z: vec![
                vec![Some(1.0), Some(2.0), None],
                vec![Some(3.0), Some(4.0), Some(5.0)],
            ],
            colour_label: "rms [rad]".into(),
            width: 800,
            height: 500,
        };
        let png = h.to_png().unwrap();
        assert_eq!(&png[..4], b"\x89PNG");
        assert_eq!(png, h.to_png().unwrap());
        let svg = h.to_svg();
        assert_eq!(
            svg.matches("<rect x=").count(),
            6 + 1,
            "six cells and the colour bar"
        );
        assert!(svg.contains("url(#missing)") && svg.contains("rms [rad]"));
        assert_eq!(viridis(0.0), [68, 1, 84]);
        assert_eq!(significant(0.412_37), "0.4124");
        assert_eq!(significant(1234.5), "1234");
        assert_eq!(significant(-2e-6), "-2.000e-6");
        assert_eq!(viridis(1.0), [253, 231, 37]);
    }
}
