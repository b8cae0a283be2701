//! `slidemode`: parsing and I/O only; the work is done by slidemode-sim and slidemode-plot.

/// `println!` that ends the program quietly when stdout is a closed pipe
/// (`slidemode list | head`), instead of panicking; control characters are escaped
/// (`printable`).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let line = slidemode_sim::printable::printable(&format!($($arg)*));
        if let Err(e) = writeln!(std::io::stdout().lock(), "{line}") {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            eprintln!("error: cannot write to stdout: {e}");
            std::process::exit(1);
        }
    }};
}

mod fmu;
mod output;
mod progress;
mod sweep;
mod sweep_report;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use slidemode_sim::catalog::{catalog, Entry};
use slidemode_sim::check::{check, CheckRow};
use slidemode_sim::printable::{printable, printable_line};
use slidemode_sim::template;
use slidemode_sim::{Job, JobOutput, ScenarioError, ScenarioFile};

/// Closed-loop simulation of sliding-mode control.
#[derive(Debug, Parser)]
#[command(name = "slidemode", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario; write timeseries.csv, metrics.json and plots (PNG and SVG) into DIR.
    Run {
        /// The scenario file (TOML; `-` reads stdin).
        file: PathBuf,
        /// Output folder, written whole or not at all (an existing one needs --force).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Replace an existing output folder whole.
        #[arg(long)]
        force: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// What to write, a comma list of: timeseries, metrics, plots, scenario (default all).
        /// A long run or a sweep need not draw: `--outputs metrics`.
        #[arg(
            long,
            value_name = "LIST",
            value_delimiter = ',',
            default_value = "timeseries,metrics,plots,scenario"
        )]
        outputs: Vec<OutputKind>,
        /// Override a value: `key.path=VALUE` in TOML syntax (repeatable), e.g.
        /// `--set controller.law.kp[0]=55.0 --set simulation.integrator='"euler"'`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Check a scenario without running it.
    Validate {
        /// The scenario file (TOML; `-` reads stdin).
        file: PathBuf,
        /// Override a value, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Evaluate every gain condition that applies to the scenario's blocks, against the bounds
    /// in its assumptions table.
    Check {
        /// The scenario file (TOML; `-` reads stdin).
        file: PathBuf,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
        /// Exit with status 4 when a condition is violated.
        #[arg(long)]
        strict: bool,
    },
    /// The plant's linear model at an operating point, by automatic differentiation: A, B, E,
    /// C, D and the eigenvalues of A (default point: t = 0, plant.initial_state, u = 0, w = 0).
    Linearize {
        /// The scenario file (TOML; `-` reads stdin).
        file: PathBuf,
        /// The state, one value per state, comma-separated (default plant.initial_state).
        #[arg(
            long,
            value_name = "X",
            value_delimiter = ',',
            allow_hyphen_values = true
        )]
        at: Option<Vec<f64>>,
        /// The input, one value per input (default 0).
        #[arg(
            long,
            value_name = "U",
            value_delimiter = ',',
            allow_hyphen_values = true
        )]
        input: Option<Vec<f64>>,
        /// The disturbance, one value per channel (default 0).
        #[arg(
            long,
            value_name = "W",
            value_delimiter = ',',
            allow_hyphen_values = true
        )]
        disturbance: Option<Vec<f64>>,
        /// Print JSON instead of tables.
        #[arg(long)]
        json: bool,
        /// Override a value, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Export the scenario's derivative source and controller law as an FMI 2.0 co-simulation
    /// FMU (one channel; inputs the measurement and the reference, outputs the command and the
    /// law's diagnostics, parameters the law's numbers).
    Fmu {
        /// The scenario file (TOML; `-` reads stdin).
        file: PathBuf,
        /// The FMU to write (`law.fmu`).
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
        /// The period of a continuous law in seconds (default: the derivative source's sample_time).
        #[arg(long, value_name = "SECONDS")]
        sample_time: Option<f64>,
        /// The FMU's binary (default: libslidemode_fmu.so beside this executable).
        #[arg(long, value_name = "FILE")]
        binary: Option<PathBuf>,
        /// Override a value, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Reproduce a paper: run its scenarios, evaluate its claims, write report.md, claims.json,
    /// figures and one folder per run into DIR.
    Study {
        /// The study (see --list).
        name: Option<String>,
        /// Output folder, written whole or not at all (an existing one needs --force).
        #[arg(long, value_name = "DIR", required_unless_present = "list")]
        out: Option<PathBuf>,
        /// Replace an existing output folder whole.
        #[arg(long)]
        force: bool,
        /// List the studies.
        #[arg(long)]
        list: bool,
        /// A fast variant: every run cut to 4 s (for CI; values are not the paper's horizon).
        #[arg(long)]
        fast: bool,
        /// Run an edited copy of the study's scenario folder instead of the built-in one.
        #[arg(long, value_name = "DIR")]
        scenarios: Option<PathBuf>,
        /// Every run's whole record and its own plots (default: lean run folders, a thinned
        /// timeseries.csv and metrics.json; the report's figures are drawn in full either way).
        #[arg(long)]
        full: bool,
        /// No progress and no verdict list (errors only).
        #[arg(long)]
        quiet: bool,
    },
    /// Run many variants of a scenario on all cores (grids and Monte-Carlo draws of any key
    /// path); write summary.csv (one row per run), summary.json and figures into DIR.
    Sweep {
        /// The base scenario (TOML).
        scenario: PathBuf,
        /// The sweep file (TOML): runs, seed, a set table and parameter tables; see docs/sweep.md.
        #[arg(long, value_name = "SWEEP.toml")]
        sweep: PathBuf,
        /// Output folder, written whole or not at all (an existing one needs --force).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Replace an existing output folder whole.
        #[arg(long)]
        force: bool,
        /// Worker threads (default: every core; at most one per run and 4 per core); results
        /// do not depend on it.
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Keep each run's folder (runs/NNNN: scenario.toml, timeseries.csv, metrics.json).
        #[arg(long)]
        keep_runs: bool,
        /// No progress bar and no summary on stderr.
        #[arg(long)]
        quiet: bool,
        /// Override a value of the base scenario, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// List every plant, controller, derivative source, signal and option a scenario can name;
    /// with KIND, the keys of that kind.
    List {
        /// A kind (`super_twisting`: every table that has one), `TABLE.KIND`
        /// (`controller.law.super_twisting`, `controller.law.smc.surface.terminal`) or a table
        /// (`controller.law`).
        kind: Option<String>,
        /// Print as JSON (`[{key, kind, summary, keys: [{name, type, unit, default, required,
        /// range, doc, example}]}]`).
        #[arg(long)]
        json: bool,
    },
    /// Write a commented scenario around a controller law or a plant that validates as
    /// written: `slidemode new smc > my.toml`, `slidemode new crane > my.toml`.
    New {
        /// A law (`super_twisting`, `controller.law.smc`), a kind nested in one
        /// (`controller.law.smc.surface.terminal`), or a plant (`pendulum`: its shipped example).
        kind: String,
    },
}

/// The files `run` can write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum OutputKind {
    /// `timeseries.csv`, streamed to disk while the run computes it.
    Timeseries,
    /// `metrics.json`.
    Metrics,
    /// The figures (PNG and SVG).
    Plots,
    /// `scenario.toml`, the exact input.
    Scenario,
}

/// Rows kept in memory for the figures of a streamed run (beyond that, every other one).
const PLOT_ROWS: usize = 100_000;

/// Exit codes: 2 for a refused scenario, 3 for a diverged run, 4 for a violated condition
/// under `check --strict`, 1 for I/O.
#[derive(Debug)]
pub(crate) enum Failure {
    Scenario(String),
    Diverged(String),
    Violated(String),
    Io(String),
}

fn read_job(file: &Path) -> Result<(String, Job), Failure> {
    read_job_with(file, &[])
}

/// Reads a scenario and applies `--set` overrides; the text returned is the scenario as run
/// (the file's own bytes when nothing is overridden).
fn read_job_with(file: &Path, set: &[String]) -> Result<(String, Job), Failure> {
    let text = read_input(file)?;
    let (table, resolved) = scenario_with_set(file, &text, set)?;
    let job =
        Job::from_table(table.clone()).map_err(|e| scenario_failures(file, e, Some(table)))?;
    Ok((resolved, job))
}

/// The error that stopped the scenario, and every other structural error of its table
/// (unknown and missing keys; [`slidemode_sim::schema`]) listed after it.
fn scenario_failures(file: &Path, e: ScenarioError, table: Option<toml::Table>) -> Failure {
    let others: Vec<ScenarioError> = table
        .map(|t| slidemode_sim::schema::structural_errors(&t))
        .unwrap_or_default()
        .into_iter()
        .filter(|o| o.path != e.path)
        .collect();
    if others.is_empty() {
        return scenario_failure(file, e);
    }
    let mut text = format!("{}: invalid scenario: {e}", file.display());
    text.push_str(&format!("\nand {} more:", others.len()));
    for o in &others {
        text.push_str(&format!("\n  {o}"));
    }
    Failure::Scenario(text)
}

/// A scenario's table with `--set` overrides applied and its file paths anchored at the
/// file's folder ([`slidemode_sim::files`]), and its text as run: the file's own bytes without
/// overrides, else the resolved table (paths as written) under a header listing them.
pub(crate) fn scenario_with_set(
    file: &Path,
    text: &str,
    set: &[String],
) -> Result<(toml::Table, String), Failure> {
    let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        Failure::Scenario(format!(
            "{}: invalid scenario: TOML syntax error: {}",
            file.display(),
            e.to_string().trim_end()
        ))
    })?;
    let folder = file.parent().unwrap_or(Path::new(""));
    if set.is_empty() {
        slidemode_sim::files::anchor_paths(&mut table, folder);
        return Ok((table, text.to_string()));
    }
    apply_set(&mut table, set)?;
    let resolved = toml::to_string(&table)
        .map_err(|e| Failure::Io(format!("cannot encode the scenario: {e}")))?;
    let overridden = set
        .iter()
        .map(|a| format!("#   --set {}\n", printable_line(a)))
        .collect::<String>();
    let text = format!(
        "# {} with overrides:\n{overridden}{resolved}",
        file.display()
    );
    slidemode_sim::files::anchor_paths(&mut table, folder);
    Ok((table, text))
}

/// A file's text (at most 16 MiB, UTF-8; `slidemode_sim::input`); `-` reads standard input.
pub(crate) fn read_input(file: &Path) -> Result<String, Failure> {
    let read = if file == Path::new("-") {
        slidemode_sim::input::read_text_from(std::io::stdin(), "standard input")
    } else {
        slidemode_sim::input::read_text(file)
    };
    // Too large, binary or not UTF-8 is a refused input (2); a failed read is I/O (1).
    read.map_err(|e| match e {
        slidemode_sim::input::InputError::Io(m) => Failure::Io(m),
        slidemode_sim::input::InputError::Refused(m) => Failure::Scenario(m),
    })
}

/// Applies `--set key.path=VALUE` overrides in order.
pub(crate) fn apply_set(table: &mut toml::Table, set: &[String]) -> Result<(), Failure> {
    slidemode_sim::overrides::apply_assignments(table, set)
        .map_err(|e| Failure::Scenario(format!("--set: {e}")))
}

fn scenario_failure(file: &Path, e: ScenarioError) -> Failure {
    Failure::Scenario(format!("{}: invalid scenario: {e}", file.display()))
}

fn run(
    file: &Path,
    out: &Path,
    quiet: bool,
    outputs: &[OutputKind],
    set: &[String],
    force: bool,
) -> Result<(), Failure> {
    let (text, job) = read_job_with(file, set)?;
    let name = job.name().to_string();
    let mut bar = progress::Bar::new(!quiet);
    // The whole folder is staged and renamed into place: a refusal or an I/O failure leaves no
    // folder; a diverged closed loop is committed with its files up to the divergence
    // (metrics.json says so) for the user to inspect.
    let staging = output::Staging::new(out, force, &[file])?;
    let (count, summary) =
        run_into_folder(file, out, staging, &text, &name, job, &mut bar, outputs)?;
    if !quiet {
        for line in summary {
            eprintln!("{}", printable(&line));
        }
        eprintln!(
            "wrote {count} files to {}",
            printable(&out.display().to_string())
        );
    }
    Ok(())
}

/// `metrics.json` of a diverged run: where it stopped, then the metrics of the samples before.
#[derive(serde::Serialize)]
struct DivergedMetrics<'a, M: serde::Serialize> {
    diverged: Divergence<'a>,
    #[serde(flatten)]
    metrics: &'a M,
}

/// `metrics.json` of a run stopped by `e` (`message`): the divergence, then `metrics`.
fn diverged_json<M: serde::Serialize>(
    message: &str,
    e: &slidemode_sim::DivergenceError,
    metrics: &M,
) -> Result<String, Failure> {
    let doc = DivergedMetrics {
        diverged: Divergence {
            message: message.to_string(),
            time: e.time,
            step: e.step,
            channel: &e.state,
            value: slidemode_sim::error::number(e.value),
        },
        metrics,
    };
    let mut json = serde_json::to_string_pretty(&doc)
        .map_err(|e| Failure::Io(format!("cannot encode metrics: {e}")))?;
    json.push('\n');
    Ok(json)
}

#[derive(serde::Serialize)]
struct Divergence<'a> {
    message: String,
    time: f64,
    step: u64,
    channel: &'a str,
    /// As text: JSON has no NaN or infinity.
    value: String,
}

/// Runs `job`, stages its files and commits them to `out`; returns how many were written.
#[allow(clippy::too_many_arguments)]
fn run_into_folder(
    file: &Path,
    out: &Path,
    mut staging: output::Staging,
    text: &str,
    name: &str,
    job: Job,
    bar: &mut progress::Bar,
    outputs: &[OutputKind],
) -> Result<(usize, Vec<String>), Failure> {
    let wants = |k: OutputKind| outputs.contains(&k);
    let mut diverged: Option<(String, slidemode_sim::DivergenceError)> = None;
    let result = match job {
        // A closed loop streams its record: the CSV to disk, a bounded copy for the figures.
        Job::ClosedLoop(sim) => {
            let columns = sim.columns();
            let mut csv = if wants(OutputKind::Timeseries) {
                Some(
                    staging
                        .csv("timeseries.csv", &columns)
                        .map_err(Failure::Io)?,
                )
            } else {
                None
            };
            let mut thinned = wants(OutputKind::Plots)
                .then(|| slidemode_sim::recorder::ThinnedSeries::new(columns.clone(), PLOT_ROWS));
            let mut sinks: Vec<&mut dyn slidemode_sim::recorder::RowSink> = Vec::new();
            if let Some(c) = csv.as_mut() {
                sinks.push(c);
            }
            if let Some(t) = thinned.as_mut() {
                sinks.push(t);
            }
            let metrics = sim.run_into(&mut output::Tee(sinks), &mut |k, n| bar.update(k, n));
            bar.finish();
            if let Some(c) = csv {
                c.finish().map_err(Failure::Io)?;
            }
            let series = thinned.map_or_else(
                || slidemode_sim::recorder::TimeSeries::new(columns),
                |t| t.into_series(),
            );
            match metrics {
                Ok(metrics) => {
                    JobOutput::ClosedLoop(slidemode_sim::SimulationResult { series, metrics })
                }
                Err(e) => {
                    let message = format!("{}: {e}", file.display());
                    let Some(partial) = e.partial.as_deref() else {
                        return Err(Failure::Diverged(message));
                    };
                    diverged = Some((message, e.clone()));
                    JobOutput::ClosedLoop(slidemode_sim::SimulationResult {
                        series,
                        metrics: partial.clone(),
                    })
                }
            }
        }
        // A differentiation study that diverges keeps its record and metrics up to the
        // divergence, like a closed loop.
        Job::Differentiation(study) => {
            let (result, stopped) =
                study.run_keeping_partial(&mut |k, n| bar.update(k, n), &|| false);
            bar.finish();
            if let Some(e) = stopped {
                diverged = Some((format!("{}: {e}", file.display()), e));
            }
            let result = JobOutput::Differentiation(result);
            if wants(OutputKind::Timeseries) {
                staging
                    .write("timeseries.csv", result.series().to_csv().as_bytes())
                    .map_err(Failure::Io)?;
            }
            result
        }
    };
    if wants(OutputKind::Scenario) {
        staging
            .write("scenario.toml", text.as_bytes())
            .map_err(Failure::Io)?;
    }
    if wants(OutputKind::Metrics) {
        let json = match (&diverged, &result) {
            (Some((message, e)), JobOutput::ClosedLoop(r)) => {
                diverged_json(message, e, &r.metrics)?
            }
            (Some((message, e)), JobOutput::Differentiation(r)) => {
                diverged_json(message, e, &r.metrics)?
            }
            _ => result.metrics_json(),
        };
        staging
            .write("metrics.json", json.as_bytes())
            .map_err(Failure::Io)?;
    }
    if wants(OutputKind::Plots) {
        for (stem, fig) in slidemode_plot::figures(&result, name) {
            staging.figure(&stem, fig.to_png(), &fig.to_svg())?;
        }
    }
    let count = staging.len();
    staging.commit().map_err(Failure::Io)?;
    let summary = match &result {
        JobOutput::ClosedLoop(r) => r.metrics.summary_lines(),
        _ => Vec::new(),
    };
    match diverged {
        Some((message, _)) => Err(Failure::Diverged(format!(
            "{message}\n(wrote {count} files up to the divergence to {})",
            out.display()
        ))),
        None => Ok((count, summary)),
    }
}

/// `slidemode study`'s arguments.
struct StudyArgs {
    name: Option<String>,
    out: Option<PathBuf>,
    list: bool,
    fast: bool,
    folder: Option<PathBuf>,
    force: bool,
    full: bool,
    quiet: bool,
}

fn study(args: StudyArgs) -> Result<(), Failure> {
    let StudyArgs {
        name,
        out,
        list,
        fast,
        folder,
        force,
        full,
        quiet,
    } = args;
    if list {
        for s in slidemode_studies::STUDIES {
            say!("{:<14} {}", s.name, s.title);
        }
        return Ok(());
    }
    let valid = || {
        slidemode_studies::STUDIES
            .iter()
            .map(|s| s.name)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let name =
        name.ok_or_else(|| Failure::Scenario(format!("name a study; valid: {}", valid())))?;
    let def = slidemode_studies::find(&name)
        .ok_or_else(|| Failure::Scenario(format!("no study `{name}`; valid: {}", valid())))?;
    let out = out.ok_or_else(|| Failure::Scenario("--out DIR is required".into()))?;
    let options = slidemode_studies::Options {
        fast_duration: fast.then_some(4.0),
        full,
    };
    // Refused before the study runs: an existing folder without --force, a held lock.
    let inputs: Vec<&Path> = folder.as_deref().into_iter().collect();
    let mut staging = output::Staging::new(&out, force, &inputs)?;
    // Progress per run on a terminal: which run, how many, the time so far.
    use std::io::IsTerminal as _;
    let terminal = !quiet && std::io::stderr().is_terminal();
    let started = std::time::Instant::now();
    let mut progress = |run: &str, i: usize, n: usize| {
        if terminal {
            // `run` names the phase when it is not the paper's runs ("convention ID (k of K): ").
            eprint!(
                "\r\x1b[2K{}: {run}, run {i} of {n} ({:.1} s)",
                def.name,
                started.elapsed().as_secs_f64()
            );
        }
    };
    let result =
        slidemode_studies::run_study_with_progress(def, &options, folder.as_deref(), &mut progress);
    if terminal {
        eprint!("\r\x1b[2K");
    }
    let (files, claims) = result.map_err(Failure::Scenario)?;
    for (name, bytes) in &files {
        staging.write(name, bytes).map_err(Failure::Io)?;
    }
    staging.commit().map_err(Failure::Io)?;
    if quiet {
        return Ok(());
    }
    for c in &claims {
        say!("{:<14} {}", c.verdict.as_str(), c.id);
    }
    let bytes: usize = files.iter().map(|(_, b)| b.len()).sum();
    eprintln!(
        "wrote {} files ({}) to {} (report.md, report.html, claims.json) in {:.1} s",
        files.len(),
        human_bytes(bytes as f64),
        printable(&out.display().to_string()),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

fn validate(file: &Path, set: &[String]) -> Result<(), Failure> {
    let (_, job) = read_job_with(file, set)?;
    let (rows, columns) = job.record_size();
    // About 20 bytes a CSV number (shortest round-trip digits and a comma).
    let bytes = rows as f64 * columns as f64 * 20.0;
    say!(
        "{}: valid ({} steps; timeseries.csv: {rows} rows × {columns} columns, about {})",
        file.display(),
        job.steps(),
        human_bytes(bytes)
    );
    Ok(())
}

fn human_bytes(b: f64) -> String {
    match b {
        b if b < 1e3 => format!("{b:.0} B"),
        b if b < 1e6 => format!("{:.0} kB", b / 1e3),
        b if b < 1e9 => format!("{:.0} MB", b / 1e6),
        b => format!("{:.1} GB", b / 1e9),
    }
}

fn number(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |v| format!("{v:.6}"))
}

fn print_table(rows: &[CheckRow]) {
    let widths = [
        rows.iter().map(|r| r.block.len()).max().unwrap_or(5).max(5),
        rows.iter().map(|r| r.id.len()).max().unwrap_or(9).max(9),
        13,
    ];
    say!(
        "{:<w0$}  {:<w1$}  {:<10}  {:<w2$}  {:>14}  {:>14}  {:>14}  inequality",
        "block",
        "condition",
        "kind",
        "verdict",
        "lhs",
        "rhs",
        "margin",
        w0 = widths[0],
        w1 = widths[1],
        w2 = widths[2]
    );
    for r in rows {
        say!(
            "{:<w0$}  {:<w1$}  {:<10}  {:<w2$}  {:>14}  {:>14}  {:>14}  {}{}",
            r.block,
            r.id,
            r.kind,
            r.verdict,
            number(r.lhs),
            number(r.rhs),
            number(r.margin),
            r.inequality,
            if r.note.is_empty() {
                String::new()
            } else {
                format!(" [{}]", r.note)
            },
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2]
        );
    }
    if rows.is_empty() {
        say!("(no gain condition applies to these blocks)");
    }
}

fn check_file(file: &Path, json: bool, strict: bool) -> Result<(), Failure> {
    let (text, job) = read_job(file)?;
    drop(job); // its plant (an FMU instance) is not needed for the checks
    let (table, _) = scenario_with_set(file, &text, &[])?;
    let parsed = ScenarioFile::from_table(table).map_err(|e| scenario_failure(file, e))?;
    let rows = check(&parsed);
    if json {
        let out = serde_json::to_string_pretty(&rows)
            .map_err(|e| Failure::Io(format!("cannot encode: {e}")))?;
        say!("{out}");
    } else {
        print_table(&rows);
    }
    let violated: Vec<&str> = rows
        .iter()
        .filter(|r| r.verdict == "violated")
        .map(|r| r.id.as_str())
        .collect();
    if strict && !violated.is_empty() {
        return Err(Failure::Violated(format!(
            "{}: {} condition(s) violated: {}",
            file.display(),
            violated.len(),
            violated.join(", ")
        )));
    }
    Ok(())
}

fn linearize_file(
    file: &Path,
    x: Option<Vec<f64>>,
    u: Option<Vec<f64>>,
    w: Option<Vec<f64>>,
    json: bool,
    set: &[String],
) -> Result<(), Failure> {
    let text = read_input(file)?;
    let parsed = ScenarioFile::from_table(scenario_with_set(file, &text, set)?.0);
    let scenario = match parsed.map_err(|e| scenario_failure(file, e))? {
        ScenarioFile::ClosedLoop(s) => s,
        ScenarioFile::Differentiation(_) => {
            return Err(Failure::Scenario(format!(
                "{}: a differentiation scenario has no plant to linearize",
                file.display()
            )))
        }
    };
    let at = slidemode_sim::linearize::OperatingPoint { x, u, w };
    let lin = slidemode_sim::linearize::linearize(&scenario, &at)
        .map_err(|e| scenario_failure(file, e))?;
    if json {
        let out = serde_json::to_string_pretty(&lin)
            .map_err(|e| Failure::Io(format!("cannot encode: {e}")))?;
        say!("{out}");
    } else {
        say!("{}", output::linearization_text(&lin));
    }
    Ok(())
}

fn entry_json(e: &Entry) -> serde_json::Value {
    let keys: Vec<serde_json::Value> = e
        .keys
        .iter()
        .map(|k| {
            serde_json::json!({
                "name": k.name, "type": k.ty, "unit": k.unit, "default": k.default,
                "required": k.default.is_none(), "range": k.range, "doc": k.doc,
                "example": k.example,
            })
        })
        .collect();
    serde_json::json!({
        "key": e.key, "kind": e.kind, "summary": e.summary, "keys": keys,
        "documented": e.documented, "guide": e.guide,
    })
}

fn list(kind: Option<&str>, json: bool) -> Result<(), Failure> {
    let entries: Vec<&Entry> = match kind {
        None => catalog().iter().collect(),
        Some(name) => {
            let found = template::find(name);
            if found.is_empty() {
                return Err(Failure::Scenario(format!(
                    "unknown kind `{name}`; `slidemode list` names them all"
                )));
            }
            found
        }
    };
    if json {
        let values: Vec<_> = entries.iter().map(|e| entry_json(e)).collect();
        let text = serde_json::to_string_pretty(&values).unwrap_or_default();
        say!("{text}");
        return Ok(());
    }
    if kind.is_none() {
        let mut key = "";
        for e in entries {
            if e.key != key {
                say!("{}:", e.key);
                key = e.key;
            }
            say!("  {:<22} {}", e.kind, e.summary);
        }
        return Ok(());
    }
    for e in entries {
        say!("{} = \"{}\": {}", e.key, e.kind, e.summary);
        if !e.documented {
            say!("  (its keys are not documented per key yet; the shipped scenarios show them)");
        } else if e.keys.is_empty() {
            say!("  (no keys besides `kind`)");
        }
        for k in e.keys {
            let default = match k.default {
                None => "required".to_string(),
                Some("optional") => "optional".to_string(),
                Some(d) => format!("default {d}"),
            };
            let range = if k.range.is_empty() {
                String::new()
            } else {
                format!(", {}", k.range)
            };
            say!("  {:<22} {} [{}]{range}; {}", k.name, k.ty, k.unit, default);
            say!("  {:<22} {}", "", k.doc);
        }
        if !e.guide.is_empty() {
            say!("\n{}", e.guide.trim_end());
        }
        say!("");
    }
    Ok(())
}

fn new_template(kind: &str) -> Result<(), Failure> {
    let text = template::template(kind).map_err(Failure::Scenario)?;
    say!("{}", text.trim_end());
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            file,
            out,
            quiet,
            outputs,
            set,
            force,
        } => run(&file, &out, quiet, &outputs, &set, force),
        Command::Validate { file, set } => validate(&file, &set),
        Command::Check { file, json, strict } => check_file(&file, json, strict),
        Command::Linearize {
            file,
            at,
            input,
            disturbance,
            json,
            set,
        } => linearize_file(&file, at, input, disturbance, json, &set),
        Command::Study {
            name,
            out,
            list,
            fast,
            scenarios,
            force,
            full,
            quiet,
        } => study(StudyArgs {
            name,
            out,
            list,
            fast,
            folder: scenarios,
            force,
            full,
            quiet,
        }),
        Command::Sweep {
            scenario,
            sweep,
            out,
            jobs,
            keep_runs,
            quiet,
            set,
            force,
        } => sweep::sweep(sweep::Args {
            scenario: &scenario,
            sweep: &sweep,
            out: &out,
            jobs,
            keep_runs,
            quiet,
            set: &set,
            force,
        }),
        Command::List { kind, json } => list(kind.as_deref(), json),
        Command::Fmu {
            file,
            out,
            sample_time,
            binary,
            set,
        } => fmu::export(&file, &out, &set, sample_time, binary.as_deref()),
        Command::New { kind } => new_template(&kind),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Scenario(m)) => {
            eprintln!("error: {}", printable(&m));
            ExitCode::from(2)
        }
        Err(Failure::Diverged(m)) => {
            eprintln!("error: {}", printable(&m));
            ExitCode::from(3)
        }
        Err(Failure::Violated(m)) => {
            eprintln!("error: {}", printable(&m));
            ExitCode::from(4)
        }
        Err(Failure::Io(m)) => {
            eprintln!("error: {}", printable(&m));
            ExitCode::from(1)
        }
    }
}
