//! Runs a study's scenarios: the embedded copies, or a user's edited folder.

use std::path::Path;

use slidemode_sim::scenario::ScenarioFile;
use slidemode_sim::{DivergenceError, Job, JobOutput, ScenarioError};

/// One scenario's outcome: a finished run or a divergence (which a claim may be about).
pub struct Run {
    /// File stem, e.g. `sim_printed`.
    pub name: String,
    /// The scenario text actually run.
    pub text: String,
    /// The result.
    pub outcome: Result<JobOutput, DivergenceError>,
    /// `time` and the study's full-resolution columns at every integration step (closed loops
    /// that finished), for extrema and integrals the decimated record would miss.
    pub full: Option<slidemode_sim::recorder::TimeSeries>,
}

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Shorten every run to this horizon \[s\] (metric windows are clipped) — for CI.
    pub fast_duration: Option<f64>,
    /// Every run's full files (the whole record, its own plots); default: lean run folders
    /// ([`crate::outputs::lean_run_files`]).
    pub full: bool,
}

/// Told before each run: `(run name, its index from 1, how many runs)`.
pub type Progress<'a> = &'a mut dyn FnMut(&str, usize, usize);

/// Reads `DIR/NAME.toml` for every expected name, instead of the embedded copies. The folder
/// must hold exactly the study's scenarios: a missing one, or a `.toml` the study does not know
/// (a renamed copy that would silently not run), is an error listing them all.
pub fn read_folder(dir: &Path, names: &[&str]) -> Result<Vec<(String, String)>, String> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| {
            format!(
            "--scenarios {}: cannot read the folder: {e}; it must hold the study's scenarios: {}",
            dir.display(),
            names.iter().map(|n| format!("{n}.toml")).collect::<Vec<_>>().join(", ")
        )
        })?;
    let mut unknown: Vec<String> = entries
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let stem = name.strip_suffix(".toml")?.to_string();
            (!names.contains(&stem.as_str())).then_some(name)
        })
        .collect();
    unknown.sort();
    let missing: Vec<String> = names
        .iter()
        .filter(|n| !dir.join(format!("{n}.toml")).is_file())
        .map(|n| format!("{n}.toml"))
        .collect();
    if !missing.is_empty() || !unknown.is_empty() {
        let mut why = Vec::new();
        if !missing.is_empty() {
            why.push(format!("missing: {}", missing.join(", ")));
        }
        if !unknown.is_empty() {
            why.push(format!(
                "not scenarios of this study (they would not run): {}",
                unknown.join(", ")
            ));
        }
        return Err(format!(
            "--scenarios {}: {}; the study runs exactly: {}",
            dir.display(),
            why.join("; "),
            names
                .iter()
                .map(|n| format!("{n}.toml"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    // Every file must be the folder's own: a link that leads out of it (to /etc/passwd, to
    // another study's copy) is refused by name, and its content never read or echoed.
    let real_dir = std::fs::canonicalize(dir).map_err(|e| {
        format!(
            "--scenarios {}: cannot resolve the folder: {e}",
            dir.display()
        )
    })?;
    names
        .iter()
        .map(|n| {
            let p = dir.join(format!("{n}.toml"));
            let real = std::fs::canonicalize(&p)
                .map_err(|e| format!("cannot read {}: {e}", p.display()))?;
            if real.parent() != Some(real_dir.as_path()) {
                return Err(format!(
                    "--scenarios {}: {n}.toml is a link to a file outside the folder; copy the \
                     scenario into the folder instead",
                    dir.display()
                ));
            }
            slidemode_sim::input::read_text(&p)
                .map(|t| (n.to_string(), t))
                .map_err(|e| e.to_string())
        })
        .collect()
}

/// A metric window `[a, b]` cut to a run ending at `end`: it starts by half the run at the latest.
fn clip_window(window: &mut Option<[f64; 2]>, end: f64) {
    if let Some([a, b]) = *window {
        *window = Some([a.min(0.5 * end), b.min(end)]);
    }
}

/// Shortens a scenario for a fast run: duration, metric window and final window.
fn shorten(text: &str, duration: f64) -> Result<Job, ScenarioError> {
    let mut file = ScenarioFile::from_toml(text)?;
    match &mut file {
        ScenarioFile::ClosedLoop(s) => {
            let end = s.simulation.duration.min(duration);
            s.simulation.duration = end;
            clip_window(&mut s.metrics.window, end);
            let window = s.metrics.window.map_or(end, |[a, b]| b - a);
            if let Some(f) = s.metrics.final_window {
                s.metrics.final_window = Some(f.min(0.5 * window));
            }
            Ok(Job::ClosedLoop(Box::new(slidemode_sim::build(s)?)))
        }
        ScenarioFile::Differentiation(s) => {
            let end = s.simulation.duration.min(duration);
            s.simulation.duration = end;
            clip_window(&mut s.metrics.window, end);
            Ok(Job::Differentiation(Box::new(
                slidemode_sim::differentiation::DifferentiationStudy::build(s)?,
            )))
        }
    }
}

/// Runs every scenario; a refused scenario is an error (naming the file), a divergence a result.
/// `full_columns` are kept at every integration step ([`Run::full`]).
pub fn run_all(
    scenarios: &[(String, String)],
    options: &Options,
    full_columns: &[&str],
    progress: Progress,
) -> Result<Vec<Run>, String> {
    let total = scenarios.len();
    scenarios
        .iter()
        .enumerate()
        .map(|(i, (name, text))| {
            progress(name, i + 1, total);
            let job = match options.fast_duration {
                Some(d) => shorten(text, d),
                None => Job::from_toml(text),
            }
            .map_err(|e| format!("{name}.toml: invalid scenario: {e}"))?;
            let (outcome, full) = if full_columns.is_empty() {
                (job.run(&mut |_, _| {}), None)
            } else {
                match job.run_full_resolution(full_columns, &mut |_, _| {}) {
                    Ok((out, full)) => (Ok(out), full),
                    Err(e) => (Err(e), None),
                }
            };
            Ok(Run {
                name: name.clone(),
                text: text.clone(),
                outcome,
                full,
            })
        })
        .collect()
}
