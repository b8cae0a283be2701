//! `report.html` beside `report.md`: the same report rendered (pulldown-cmark), figures with
//! captions, and a provenance section — slidemode's version, the git commit it was built from
//! when known, the SHA-256 of every scenario text, and a banner when `--scenarios` replaced the
//! shipped files.

use pulldown_cmark::{html, CowStr, Event, Options, Parser, Tag, TagEnd};
use sha2::{Digest, Sha256};

/// Where a study's scenario texts came from.
pub struct Provenance<'a> {
    /// `(name, text)` as run.
    pub scenarios: &'a [(String, String)],
    /// `(name, shipped text)` of the study.
    pub shipped: &'a [(&'static str, &'static str)],
    /// The folder given with `--scenarios`, if any.
    pub folder: Option<String>,
}

/// The hex SHA-256 of a text.
pub fn sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem;line-height:1.45;color:#222}\
table{border-collapse:collapse;font-size:.8rem;margin:1rem 0}td,th{border:1px solid #ccc;padding:.2rem .35rem;vertical-align:top}\
th{background:#f3f3f3}code{background:#f5f5f5;padding:0 .2rem}figure{margin:1.5rem 0}figure img{max-width:100%;border:1px solid #ddd}\
figcaption{font-size:.9rem;color:#555;margin-top:.3rem}.banner{background:#fff3cd;border:1px solid #e0c36a;padding:.6rem 1rem}\
.provenance td:nth-child(2){font-family:monospace}details{margin:.2rem 0}summary{cursor:pointer}details table{margin:.4rem 0 .8rem 1rem}";

/// One input file of a report, for its provenance table.
pub struct Source {
    /// The name shown (a scenario, `sweep.toml`).
    pub name: String,
    /// Its text's SHA-256.
    pub sha256: String,
    /// Where it came from (`shipped`, `edited (--scenarios)`, a path).
    pub origin: String,
    /// A link beside it (a run's folder), if any.
    pub link: Option<String>,
}

/// slidemode's version and the git commit it was built from, when known.
pub fn build_info() -> String {
    format!(
        "slidemode {} (git commit {})",
        env!("CARGO_PKG_VERSION"),
        option_env!("SLIDEMODE_GIT_COMMIT").unwrap_or("unknown")
    )
}

/// The HTML page of a study report (`markdown` is `report.md`).
pub fn render(title: &str, markdown: &str, p: &Provenance) -> String {
    let changed: Vec<&str> = p
        .scenarios
        .iter()
        .filter(|(name, text)| {
            p.shipped
                .iter()
                .find(|(n, _)| n == name)
                .is_none_or(|(_, t)| t != text)
        })
        .map(|(n, _)| n.as_str())
        .collect();
    let banner = match &p.folder {
        None => String::new(),
        Some(dir) if changed.is_empty() => format!(
            "<strong>Scenarios from <code>{}</code></strong> (<code>--scenarios</code>): every file is identical to the shipped one.",
            escape(dir)
        ),
        Some(dir) => format!(
            "<strong>Scenarios from <code>{}</code></strong> (<code>--scenarios</code>): {} of {} differ from the shipped ones ({}); the claims below are about those edited runs, not the study as shipped.",
            escape(dir),
            changed.len(),
            p.scenarios.len(),
            changed.iter().map(|n| format!("<code>{}</code>", escape(n))).collect::<Vec<_>>().join(", ")
        ),
    };
    let sources: Vec<Source> = p
        .scenarios
        .iter()
        .map(|(name, text)| Source {
            name: name.clone(),
            sha256: sha256(text),
            origin: if changed.contains(&name.as_str()) {
                "edited (--scenarios)".into()
            } else if p.folder.is_some() {
                "--scenarios, as shipped".into()
            } else {
                "shipped".into()
            },
            link: Some(format!("runs/{name}/")),
        })
        .collect();
    page(title, markdown, &sources, &banner)
}

/// Any report page: `markdown` rendered (tables; figures with captions and their SVG), a
/// banner above it when not empty, the provenance below.
pub fn page(title: &str, markdown: &str, sources: &[Source], banner: &str) -> String {
    let mut body = String::new();
    let mut figure = 0;
    let mut in_image = false;
    let mut caption = String::new();
    let mut svg = String::new();
    let events = Parser::new_ext(markdown, Options::ENABLE_TABLES).flat_map(|event| {
        let out: Vec<Event> = match event {
            Event::Start(Tag::Image { ref dest_url, .. }) => {
                in_image = true;
                caption.clear();
                svg = dest_url.replace(".png", ".svg");
                vec![Event::Html(CowStr::from("<figure>")), event]
            }
            Event::Text(ref t) if in_image => {
                caption.push_str(t);
                vec![event]
            }
            Event::End(TagEnd::Image) => {
                in_image = false;
                figure += 1;
                let html = format!(
                    "<figcaption>Figure {figure}: {} (<a href=\"{}\">SVG</a>)</figcaption></figure>",
                    escape(&caption),
                    escape(&svg)
                );
                vec![event, Event::Html(CowStr::from(html))]
            }
            other => vec![other],
        };
        out
    });
    html::push_html(&mut body, events);

    let mut prov = format!("<h2>Provenance</h2>\n<p>{}.</p>\n", escape(&build_info()));
    prov.push_str("<table class=\"provenance\"><tr><th>input</th><th>SHA-256 of the text run</th><th>source</th></tr>\n");
    for s in sources {
        let name = match &s.link {
            Some(l) => format!("<a href=\"{}\">{}</a>", escape(l), escape(&s.name)),
            None => escape(&s.name),
        };
        prov.push_str(&format!(
            "<tr><td>{name}</td><td>{}</td><td>{}</td></tr>\n",
            s.sha256,
            escape(&s.origin)
        ));
    }
    prov.push_str("</table>\n");
    let banner = if banner.is_empty() {
        String::new()
    } else {
        format!("<p class=\"banner\">{banner}</p>\n")
    };
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head>\n<body>\n{banner}{body}{prov}</body></html>\n",
        escape(title)
    )
}
