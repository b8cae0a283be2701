#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod axis;
mod figure;
mod heatmap;
mod render;
pub mod standard;
pub mod sweep;

pub use figure::{Figure, Panel, Series, Shade, Zoom};
pub use heatmap::Heatmap;
pub use standard::{differentiation_figures, figures, standard_figures};

impl Figure {
    /// The figure as an RGB PNG file.
    pub fn to_png(&self) -> Result<Vec<u8>, String> {
        render::render_png(self)
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> String {
        render::render_svg(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure() -> Figure {
        let x: Vec<f64> = (0..20_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = x.iter().map(|t| (3.0 * t).sin()).collect();
        Figure {
            title: "test".into(),
            x_label: "time [s]".into(),
            panels: vec![Panel {
                y_label: "theta [rad]".into(),
                series: vec![
                    Series {
                        label: "y".into(),
                        x: x.clone(),
                        y,
                        dashed: false,
                        colour: None,
                        markers: false,
                    },
                    Series {
                        label: "r".into(),
                        x,
                        y: vec![0.0; 20_000],
                        dashed: true,
                        colour: None,
                        markers: false,
                    },
                ],
            }],
            width: 900,
            height: 500,
            shade: None,
            zoom: None,
        }
    }

    #[test]
    fn png_is_valid_and_deterministic() {
        let a = figure().to_png().unwrap();
        assert_eq!(&a[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(a, figure().to_png().unwrap());
        // Decode it back: the line colour must appear somewhere.
        let decoder = png::Decoder::new(std::io::Cursor::new(a));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        reader.next_frame(&mut buf).unwrap();
        assert!(buf.chunks(3).any(|p| p == [31, 119, 180]));
    }

    /// Figures whose data would give plotters an infinite or sub-ulp axis (its key-point search
    /// then never ends) are drawn, each within a wall-clock guard that turns a hang into a
    /// failure.
    #[test]
    fn extreme_data_draw_in_bounded_time() {
        let cases: Vec<Vec<f64>> = vec![
            vec![-1.79e308, 1.79e308, 0.0],
            vec![f64::MAX, f64::MAX],
            vec![f64::MAX, -f64::MAX, f64::NAN, f64::INFINITY],
            vec![1e20, 1e20 + 16384.0, 1e20],
            vec![1.0, 1.0 + f64::EPSILON, 1.0],
            vec![5e-324, 1e-323, 0.0],
            vec![1e300, -1e-300],
            vec![f64::NAN, f64::INFINITY],
            vec![2.5],
        ];
        for ys in cases {
            let n = ys.len();
            let mut fig = figure();
            fig.panels[0].series[0].x = (0..n).map(|k| k as f64).collect();
            fig.panels[0].series[0].y = ys.clone();
            fig.panels[0].series[1].x = vec![0.0, 1e308];
            fig.panels[0].series[1].y = vec![0.0, 1.0];
            fig.zoom = Some(Zoom {
                from: 0.0,
                to: 1.0,
                panel: None,
            });
            let (tx, rx) = std::sync::mpsc::channel();
            std::thread::spawn(move || {
                let png = fig.to_png();
                let svg = fig.to_svg();
                let _ = tx.send((png, svg));
            });
            let (png, svg) = rx
                .recv_timeout(std::time::Duration::from_secs(120))
                .unwrap_or_else(|_| panic!("drawing {ys:?} did not end within 120 s"));
            assert!(png.is_ok(), "{ys:?}: {png:?}");
            assert!(
                svg.starts_with("<svg") && !svg.contains("cannot draw"),
                "{ys:?}"
            );
        }
    }

    #[test]
    fn svg_has_labels_and_bounded_size() {
        let s = figure().to_svg();
        assert!(s.starts_with("<svg") && s.contains("theta [rad]") && s.contains("time [s]"));
        // 20 000 points are reduced to at most four per pixel column.
        assert!(s.len() < 200_000, "{} bytes", s.len());
    }
}
