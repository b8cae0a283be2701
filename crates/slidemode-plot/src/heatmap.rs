//! A heatmap: one value per cell of a two-axis grid, with a colour bar (PNG and SVG).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::render::err;

const FAMILY: &str = "sans-serif";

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

const MISSING: [u8; 3] = [200, 200, 200];

struct Layout {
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
            .map(|(lo, hi)| {
                let d = crate::axis::drawable(lo, hi);
                (d.lo, d.hi)
            })
            .unwrap_or((0.0, 1.0));
        Layout { cols, rows, range }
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
        let mut rgb = vec![255u8; (self.width * self.height * 3) as usize];
        {
            let root =
                BitMapBackend::with_buffer(&mut rgb, (self.width, self.height)).into_drawing_area();
            self.draw(&root)?;
        }
        crate::render::png(self.width, self.height, &rgb)
    }

    /// The heatmap as an SVG document.
    pub fn to_svg(&self) -> String {
        let mut out = String::new();
        {
            let root =
                SVGBackend::with_string(&mut out, (self.width, self.height)).into_drawing_area();
            if let Err(e) = self.draw(&root) {
                return format!("<svg xmlns=\"http://www.w3.org/2000/svg\"><text>{e}</text></svg>");
            }
        }
        out
    }

    /// Cells coloured by value (viridis; a missing cell grey, marked "no run"; each value written
    /// where it fits), the grid axes' values at the cell centres, and a colour bar.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        crate::render::fonts();
        root.fill(&WHITE).map_err(err)?;
        let l = self.layout();
        let (cols, rows) = (l.cols as f64, l.rows as f64);
        let (main, bar) = root.split_horizontally(self.width.saturating_sub(170));
        let mut chart = ChartBuilder::on(&main)
            .caption(&self.title, (FAMILY, 19))
            .margin(12)
            .x_label_area_size(56)
            .y_label_area_size(110)
            .build_cartesian_2d(0.0..cols, 0.0..rows)
            .map_err(err)?;
        // Axis descriptions only; the tick labels are the grid values at the cell centres.
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(0)
            .y_labels(0)
            .axis_desc_style((FAMILY, 15))
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .draw()
            .map_err(err)?;
        let (plot_w, plot_h) = chart.plotting_area().dim_in_pixel();
        let (cell_w, cell_h) = (plot_w as f64 / cols, plot_h as f64 / rows);
        for row in 0..l.rows {
            for col in 0..l.cols {
                let v = self.cell(row, col);
                let [r, g, b] = self.colour(&l, v);
                let (x, y) = (col as f64, row as f64);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x, y), (x + 1.0, y + 1.0)],
                        RGBColor(r, g, b).filled(),
                    )))
                    .map_err(err)?;
                let text = match v {
                    None => "no run".to_string(),
                    Some(v) => crate::render::tick(v),
                };
                let ink = match v {
                    Some(v) if (v - l.range.0) / (l.range.1 - l.range.0) > 0.6 => BLACK,
                    None => RGBColor(90, 90, 90),
                    _ => WHITE,
                };
                if cell_w > 9.0 * text.len() as f64 && cell_h > 22.0 {
                    let style = TextStyle::from((FAMILY, 13).into_font())
                        .color(&ink)
                        .pos(Pos::new(HPos::Center, VPos::Center));
                    chart
                        .draw_series(std::iter::once(Text::new(text, (x + 0.5, y + 0.5), style)))
                        .map_err(err)?;
                }
            }
        }
        // The grid values under and beside the cells.
        let label = TextStyle::from((FAMILY, 14).into_font());
        for (col, text) in self.x_values.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(col as f64 + 0.5, 0.0));
            root.draw_text(
                text,
                &label.pos(Pos::new(HPos::Center, VPos::Top)),
                (px, py + 8),
            )
            .map_err(err)?;
        }
        for (row, text) in self.y_values.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(0.0, row as f64 + 0.5));
            root.draw_text(
                text,
                &label.pos(Pos::new(HPos::Right, VPos::Center)),
                (px - 8, py),
            )
            .map_err(err)?;
        }
        // The colour bar: the value range, bottom to top, its ticks on the right.
        let (lo, hi) = l.range;
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(46)
            .margin_bottom(68)
            .margin_left(10)
            .margin_right(18)
            .right_y_label_area_size(96)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(err)?;
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(6)
            .y_label_formatter(&|v| crate::render::tick(*v))
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 14))
            .y_desc(self.colour_label.as_str())
            .draw()
            .map_err(err)?;
        let steps = 120;
        scale
            .draw_series((0..steps).map(|k| {
                let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
                let [r, g, bl] = viridis(0.5 * (a + b));
                Rectangle::new(
                    [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
                    RGBColor(r, g, bl).filled(),
                )
            }))
            .map_err(err)?;
        root.present().map_err(err)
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
        // The six cells, each value written (the missing one as such), the colour label.
        assert!(svg.contains("no run") && svg.contains("rms [rad]") && svg.contains("\n4\n"));
        // Six cells and the colour bar's 120 steps.
        assert!(svg.matches("<rect").count() >= 6 + 120);
        assert_eq!(viridis(0.0), [68, 1, 84]);
        assert_eq!(viridis(1.0), [253, 231, 37]);
    }
}
