//! A study's files: `report.md`, `claims.json`, `figures/*`, and one folder per run.

use std::fmt::Write;
use std::path::Path;

use crate::claims::{Claim, Verdict};
use crate::conventions::{evaluate_conventions, verdict_depends_on, AlternativeRuns};
use crate::outputs::{lean_run_files, run_files};
use crate::registry::StudyDef;
use crate::runner::{read_folder, run_all, Options, Run};

/// `(relative path, bytes)` of every file of the study.
pub type Files = Vec<(String, Vec<u8>)>;

fn value_text(v: &serde_json::Value) -> String {
    crate::values::compact(v, 6)
}

/// A claim's value with its unit, when its numbers share one.
fn claim_value(c: &Claim) -> String {
    match &c.unit {
        Some(u) if crate::values::is_composite(&c.value) => {
            format!("{} [{u}]", value_text(&c.value))
        }
        Some(u) => format!("{} {u}", value_text(&c.value)),
        None => value_text(&c.value),
    }
}

/// Rows of a composite value's own table before the rest is left to `claims.json`.
const VALUE_ROWS: usize = 40;

fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The summary's number: a scalar value with its unit, or a composite value's first entry.
fn key_number(c: &Claim) -> String {
    if crate::values::is_composite(&c.value) {
        let text = crate::values::compact(&c.value, 1);
        match &c.unit {
            Some(u) => format!("{text} [{u}]"),
            None => text,
        }
    } else {
        claim_value(c)
    }
}

/// A claim's collapsible detail: source, criterion, value (a table for a composite one), the
/// study's details, and its verdict under each convention.
fn claim_detail(md: &mut String, c: &Claim, with_conventions: bool) {
    let _ = writeln!(
        md,
        "<details><summary><code>{}</code>: {}</summary>\n\n| | |\n|---|---|",
        c.id,
        c.verdict.as_str()
    );
    let _ = writeln!(md, "| claim | {} |", cell(&c.claim));
    let _ = writeln!(md, "| source | {} |", cell(&c.source));
    let _ = writeln!(md, "| criterion | {} |", cell(&c.metric));
    if !crate::values::is_composite(&c.value) {
        let _ = writeln!(md, "| value | {} |", cell(&claim_value(c)));
    }
    if !c.details.is_empty() {
        let _ = writeln!(md, "| details | {} |", cell(&c.details));
    }
    if with_conventions {
        for o in &c.conventions {
            let _ = writeln!(
                md,
                "| under the alternative of `{}` | {}{} |",
                o.convention,
                o.verdict.as_str(),
                if o.changes_verdict {
                    " (the verdict changes)"
                } else {
                    ""
                }
            );
        }
    }
    if crate::values::is_composite(&c.value) {
        let leaves = crate::values::flatten(&c.value);
        let unit = c.unit.as_ref().map_or(String::new(), |u| format!(" [{u}]"));
        let _ = writeln!(md, "\n| quantity | value{unit} |\n|---|---|");
        for (k, v) in leaves.iter().take(VALUE_ROWS) {
            let _ = writeln!(md, "| {} | {} |", cell(k), cell(v));
        }
        if leaves.len() > VALUE_ROWS {
            let _ = writeln!(
                md,
                "| … | {} more in `claims.json` |",
                leaves.len() - VALUE_ROWS
            );
        }
    }
    let _ = writeln!(md, "\n</details>\n");
}

/// Runs the study and renders its files. `folder`: a user's copy of the scenarios instead of the
/// embedded ones.
pub fn run_study(
    def: &StudyDef,
    options: &Options,
    folder: Option<&Path>,
) -> Result<(Files, Vec<Claim>), String> {
    run_study_with_progress(def, options, folder, &mut |_, _, _| {})
}

/// [`run_study`], telling `progress` before each run (the alternatives of conventions too).
pub fn run_study_with_progress(
    def: &StudyDef,
    options: &Options,
    folder: Option<&Path>,
    progress: crate::runner::Progress,
) -> Result<(Files, Vec<Claim>), String> {
    let scenarios: Vec<(String, String)> = match folder {
        Some(dir) => read_folder(
            dir,
            &def.scenarios.iter().map(|(n, _)| *n).collect::<Vec<_>>(),
        )?,
        None => def
            .scenarios
            .iter()
            .map(|(n, t)| (n.to_string(), t.to_string()))
            .collect(),
    };
    let mut runs = run_all(&scenarios, options, def.full_resolution, &mut *progress)?;
    let mut claims = (def.evaluate)(&runs, options);
    let alternatives = evaluate_conventions(
        def.conventions,
        &mut runs,
        &mut claims,
        options,
        def,
        &mut *progress,
    )?;
    crate::claims::note_failed_premises(&mut claims);
    let mut files: Files = Vec::new();
    for alt in &alternatives {
        for run in &alt.runs {
            let folder = format!("conventions/{}/{}", alt.convention.id, run.name);
            files.push((
                format!("{folder}/scenario.toml"),
                run.text.clone().into_bytes(),
            ));
            if let Ok(out) = &run.outcome {
                files.push((
                    format!("{folder}/metrics.json"),
                    out.metrics_json().into_bytes(),
                ));
            }
        }
    }
    for run in &runs {
        if let Ok(out) = &run.outcome {
            let run_files = if options.full {
                run_files(&run.text, out, &run.name)?
            } else {
                lean_run_files(&run.text, out)
            };
            for (name, bytes) in run_files {
                files.push((format!("runs/{}/{name}", run.name), bytes));
            }
        } else {
            files.push((
                format!("runs/{}/scenario.toml", run.name),
                run.text.clone().into_bytes(),
            ));
        }
    }
    let mut figure_names = Vec::new();
    // The metrics' final window, shaded on every time plot that sets no window of its own,
    // when all the study's closed loops share it.
    let mut windows: Vec<[f64; 2]> = runs
        .iter()
        .filter_map(|r| match &r.outcome {
            Ok(slidemode_sim::JobOutput::ClosedLoop(o)) => Some(o.metrics.final_window),
            _ => None,
        })
        .collect();
    windows.dedup();
    let shared = (windows.len() == 1).then(|| windows[0]);
    for (stem, mut fig) in (def.figures)(&runs) {
        if let (None, Some([a, b]), true) = (&fig.shade, shared, fig.x_label.starts_with("time")) {
            fig.shade = Some(slidemode_plot::Shade {
                from: a,
                to: b,
                label: "final window (metrics)".into(),
            });
        }
        files.push((format!("figures/{stem}.png"), fig.to_png()?));
        files.push((format!("figures/{stem}.svg"), fig.to_svg().into_bytes()));
        figure_names.push(stem);
    }
    let mut json = serde_json::to_string_pretty(&claims).map_err(|e| e.to_string())?;
    json.push('\n');
    files.push(("claims.json".into(), json.into_bytes()));
    let md = report(def, options, &runs, &claims, &figure_names, &alternatives);
    let page = crate::html::render(
        &format!("Study {}: {}", def.name, def.title),
        &md,
        &crate::html::Provenance {
            scenarios: &scenarios,
            shipped: def.scenarios,
            folder: folder.map(|d| d.display().to_string()),
        },
    );
    files.push(("report.md".into(), md.into_bytes()));
    files.push(("report.html".into(), page.into_bytes()));
    Ok((files, claims))
}

fn report(
    def: &StudyDef,
    options: &Options,
    runs: &[Run],
    claims: &[Claim],
    figures: &[String],
    alternatives: &[AlternativeRuns],
) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Study `{}`: {}\n", def.name, def.title);
    let _ = writeln!(md, "{}\n", def.citation);
    let _ = writeln!(md, "{}\n", def.introduction);
    if let Some(d) = options.fast_duration {
        let _ = writeln!(md, "> **Fast variant**: every run was cut to {d} s and its metric windows clipped; the values below are not {}'s horizon.\n", def.source);
    }
    let count = |v: Verdict| claims.iter().filter(|c| c.verdict == v).count();
    let _ = writeln!(
        md,
        "**{} claims**: {} hold, {} do not hold, {} not testable. Every value below was computed by this run; \
         claims whose id starts with `beyond_` go beyond {}.\n",
        claims.len(),
        count(Verdict::Holds),
        count(Verdict::DoesNotHold),
        count(Verdict::NotTestable),
        def.source
    );
    let with_conventions = !alternatives.is_empty();
    // The summary: one short line per claim (the whole row fits a 1280 px page); what each row
    // rests on (source, criterion, every number, the conventions) is in its detail below.
    let _ = writeln!(
        md,
        "## Claims\n\n| id | claim | key number | verdict |\n|---|---|---|---|"
    );
    for c in claims {
        let depends = verdict_depends_on(c);
        let rests = if depends.is_empty() {
            String::new()
        } else {
            format!(
                " (rests on {})",
                depends
                    .iter()
                    .map(|d| format!("`{d}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | **{}**{rests} |",
            c.id,
            cell(&c.claim),
            cell(&key_number(c)),
            c.verdict.as_str()
        );
    }
    let _ = writeln!(
        md,
        "\nNumbers at 4 significant digits (`claims.json` has them in full). Each claim's source, \
         criterion, values{} are in its detail:\n",
        if with_conventions {
            " and verdicts under each convention"
        } else {
            ""
        }
    );
    for c in claims {
        claim_detail(&mut md, c, with_conventions);
    }
    // Why each failing claim fails, in one line: its criterion against what was measured.
    let failing: Vec<&Claim> = claims
        .iter()
        .filter(|c| c.verdict == Verdict::DoesNotHold)
        .collect();
    if !failing.is_empty() {
        let _ = writeln!(md, "\n### Why these claims do not hold\n");
        for c in failing {
            let _ = writeln!(
                md,
                "- `{}`: the criterion is \"{}\"; measured: {}.",
                c.id,
                c.metric.replace('\n', " "),
                claim_value(c)
            );
        }
    }
    let _ = writeln!(md);
    if !with_conventions {
        let _ = writeln!(
            md,
            "This study runs no convention both ways: where {} leaves a reading open, the readings are \
             separate runs or rows, and the substitutes it rests on are listed under Substitutes and readings.\n",
            def.source
        );
    }
    if with_conventions {
        let _ = writeln!(
            md,
            "## Conventions\n\nChoices {} does not state. Each was run both ways: the affected scenarios again \
             with the alternative (their files are in `conventions/ID/`), every claim evaluated again; \
             `claims.json` gives each claim's verdict and value under each alternative.\n",
            def.source
        );
        let _ = writeln!(md, "| convention | used | alternative | runs | verdicts that change | largest change of a claim's number |\n|---|---|---|---|---|---|");
        for alt in alternatives {
            let c = &alt.convention;
            let changed: Vec<String> = claims
                .iter()
                .filter(|cl| {
                    cl.conventions
                        .iter()
                        .any(|o| o.convention == c.id && o.changes_verdict)
                })
                .map(|cl| format!("`{}`", cl.id))
                .collect();
            let change = crate::conventions::largest_change(claims, c.id)
                .map_or("none".to_string(), |(id, r)| {
                    format!("{:.3} % (`{id}`)", 100.0 * r)
                });
            let _ = writeln!(
                md,
                "| `{}`: {} | {} | {} | {} | {} | {change} |",
                c.id,
                cell(c.name),
                cell(c.used),
                cell(c.alternative),
                alt.runs.len(),
                if changed.is_empty() {
                    "none".to_string()
                } else {
                    changed.join(", ")
                }
            );
        }
        let _ = writeln!(md);
    }
    let beyond: Vec<&Claim> = claims
        .iter()
        .filter(|c| c.id.starts_with("beyond_"))
        .collect();
    if !beyond.is_empty() {
        let _ = writeln!(md, "## Beyond the paper: how the conclusions change\n");
        for c in beyond {
            let _ = writeln!(
                md,
                "- **{}**: {}: {} ({}; {}).",
                c.verdict.as_str(),
                c.claim,
                claim_value(c),
                c.metric,
                c.details
            );
        }
        let _ = writeln!(md);
    }
    let tables = (def.tables)(runs);
    if !tables.is_empty() {
        let _ = writeln!(md, "{tables}");
    }
    let _ = writeln!(md, "## Substitutes and readings\n\n{}\n", def.substitutes);
    let _ = writeln!(md, "## Runs\n");
    for r in runs {
        match &r.outcome {
            Ok(_) => {
                let what = if options.full {
                    "`timeseries.csv`, `metrics.json` and plots"
                } else {
                    "`metrics.json` and a thinned `timeseries.csv` (`--full`: the whole record and plots)"
                };
                let _ = writeln!(
                    md,
                    "- [`{0}`](runs/{0}/): finished; {what} in its folder",
                    r.name
                );
            }
            Err(e) => {
                let _ = writeln!(md, "- `{}`: **{e}**", r.name);
            }
        }
    }
    let _ = writeln!(md, "\n## Figures\n");
    for f in figures {
        let _ = writeln!(md, "![{f}](figures/{f}.png)\n");
    }
    md
}
