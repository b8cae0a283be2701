//! SVG back end: the same layout as the PNG, with real text.

use std::fmt::Write;

use crate::figure::{colours, envelope, Figure};
use crate::ticks::{label, ticks};

pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub(crate) fn rgb(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// Renders the figure as an SVG document.
pub(crate) fn render_svg(fig: &Figure) -> String {
    let mut s = String::new();
    let (w, h) = (fig.width, fig.height);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Arial, sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="26" text-anchor="middle" font-size="16">{}</text>"#,
        w / 2,
        esc(&fig.title)
    );
    let frames = fig.frames();
    let last = frames.len().saturating_sub(1);
    for (i, (panel, f)) in fig.panels.iter().zip(&frames).enumerate() {
        let (l, t, r, b) = (f.left, f.top, f.left + f.width, f.top + f.height);
        let (xt, xs) = ticks(f.x_range.0, f.x_range.1, 8);
        for v in &xt {
            let x = f.px(*v);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.1}" y1="{t:.1}" x2="{x:.1}" y2="{b:.1}" stroke="#e6e6e6"/>"##
            );
            let _ = writeln!(
                s,
                r#"<line x1="{x:.1}" y1="{b:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/>"#,
                b + 5.0
            );
            if i == last {
                let _ = writeln!(
                    s,
                    r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                    b + 20.0,
                    esc(&label(*v, xs))
                );
            }
        }
        let (yt, ys) = ticks(f.y_range.0, f.y_range.1, 5);
        for v in &yt {
            let y = f.py(*v);
            let _ = writeln!(
                s,
                r##"<line x1="{l:.1}" y1="{y:.1}" x2="{r:.1}" y2="{y:.1}" stroke="#e6e6e6"/>"##
            );
            let _ = writeln!(
                s,
                r#"<line x1="{:.1}" y1="{y:.1}" x2="{l:.1}" y2="{y:.1}" stroke="black"/>"#,
                l - 5.0
            );
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
                l - 8.0,
                y + 4.5,
                esc(&label(*v, ys))
            );
        }
        let _ = writeln!(
            s,
            r#"<rect x="{l:.1}" y="{t:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="black"/>"#,
            f.width, f.height
        );
        let cy = (t + b) / 2.0;
        let _ = writeln!(
            s,
            r#"<text x="20" y="{cy:.1}" text-anchor="middle" transform="rotate(-90 20 {cy:.1})">{}</text>"#,
            esc(&panel.y_label)
        );
        if i == last {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                (l + r) / 2.0,
                b + 44.0,
                esc(&fig.x_label)
            );
        }
        let _ = writeln!(
            s,
            r#"<clipPath id="clip{i}"><rect x="{l:.1}" y="{t:.1}" width="{:.1}" height="{:.1}"/></clipPath>"#,
            f.width, f.height
        );
        let mut legend = Vec::new();
        for (series, &c) in panel.series.iter().zip(&colours(panel)) {
            let mut pts = String::new();
            for (x, y) in envelope(series, f) {
                let _ = write!(pts, "{:.1},{:.1} ", f.px(x), f.py(y));
            }
            let dash = if series.dashed {
                r#" stroke-dasharray="7,5""#
            } else {
                ""
            };
            let _ = writeln!(
                s,
                r#"<polyline clip-path="url(#clip{i})" fill="none" stroke="{}" stroke-width="1.6"{dash} points="{}"/>"#,
                rgb(c),
                pts.trim_end()
            );
            if !series.label.is_empty() {
                legend.push((c, dash, &series.label));
            }
        }
        let lx = r - 190.0;
        for (k, (c, dash, text)) in legend.iter().enumerate() {
            let y = t + 16.0 + 17.0 * k as f64;
            let _ = writeln!(
                s,
                r#"<line x1="{lx:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}">{}</text>"#,
                lx + 28.0,
                rgb(*c),
                lx + 34.0,
                y + 4.5,
                esc(text)
            );
        }
    }
    s.push_str("</svg>\n");
    s
}
