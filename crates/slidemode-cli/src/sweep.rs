//! `slidemode sweep`: runs a sweep on all cores and writes `summary.csv`, `summary.json`, the
//! figures and, with `--keep-runs`, one folder per run.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use slidemode_sim::batch::{BatchOptions, RunHook, RunOutcome, RunRecorder};
use slidemode_sim::recorder::{Column, RowSink};
use slidemode_sim::sweep::Sweep;

use crate::output::{write_file, CsvSink, Staging};
use crate::progress::Bar;
use crate::Failure;

/// Rows of each run kept for the overlay figure.
const OVERLAY_ROWS: usize = 2000;

pub struct Args<'a> {
    pub scenario: &'a Path,
    pub sweep: &'a Path,
    pub out: &'a Path,
    pub jobs: Option<usize>,
    pub keep_runs: bool,
    pub quiet: bool,
    pub set: &'a [String],
    pub force: bool,
}

fn read(path: &Path) -> Result<String, Failure> {
    crate::read_input(path)
}

/// Progress across the workers, and the per-run folders of `--keep-runs`.
struct Hook {
    done: AtomicU64,
    /// Runs that ran in a lockstep group.
    in_lanes: AtomicU64,
    total: u64,
    bar: Mutex<Bar>,
    keep: Option<PathBuf>,
    digits: usize,
    error: Arc<Mutex<Option<String>>>,
}

impl RunHook for Hook {
    fn start(
        &self,
        index: usize,
        scenario: &toml::Table,
        columns: &[Column],
    ) -> Option<Box<dyn RunRecorder>> {
        let root = self.keep.as_ref()?;
        let dir = root.join(format!("{index:0width$}", width = self.digits));
        match KeptRun::new(&dir, scenario, columns, self.error.clone()) {
            Ok(k) => Some(Box::new(k)),
            Err(e) => {
                keep_first(&self.error, e);
                None
            }
        }
    }

    fn in_lanes(&self, _index: usize) {
        self.in_lanes.fetch_add(1, Ordering::Relaxed);
    }

    fn done(&self, _outcome: &RunOutcome) {
        let k = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Ok(mut bar) = self.bar.lock() {
            bar.update(k, self.total);
        }
    }
}

/// One run's folder in the staged sweep folder: `scenario.toml` (resolved), `timeseries.csv`
/// (streamed) and, when the run completed, `metrics.json`.
struct KeptRun {
    dir: PathBuf,
    csv: Option<CsvSink>,
    error: Arc<Mutex<Option<String>>>,
}

/// Keeps the first error the workers report.
fn keep_first(slot: &Mutex<Option<String>>, e: String) {
    if let Ok(mut g) = slot.lock() {
        g.get_or_insert(e);
    }
}

impl KeptRun {
    fn new(
        dir: &Path,
        scenario: &toml::Table,
        columns: &[Column],
        error: Arc<Mutex<Option<String>>>,
    ) -> Result<KeptRun, String> {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let text = toml::to_string(scenario)
            .map_err(|e| format!("cannot encode the scenario of {}: {e}", dir.display()))?;
        write_file(&dir.join("scenario.toml"), text.as_bytes())?;
        let csv = CsvSink::create(&dir.join("timeseries.csv"), columns)?;
        Ok(KeptRun {
            dir: dir.to_path_buf(),
            csv: Some(csv),
            error,
        })
    }

    fn close(mut self, outcome: &RunOutcome) -> Result<(), String> {
        if let Some(csv) = self.csv.take() {
            csv.finish()?;
        }
        if let Some(m) = &outcome.metrics {
            write_file(&self.dir.join("metrics.json"), m.json().as_bytes())?;
        }
        Ok(())
    }
}

impl RowSink for KeptRun {
    fn row(&mut self, row: &[f64]) {
        if let Some(c) = self.csv.as_mut() {
            c.row(row);
        }
    }
}

impl RunRecorder for KeptRun {
    fn finish(self: Box<Self>, outcome: &RunOutcome) {
        let error = self.error.clone();
        if let Err(e) = self.close(outcome) {
            keep_first(&error, e);
        }
    }
}

pub fn sweep(args: Args) -> Result<(), Failure> {
    let scenario_text = read(args.scenario)?;
    let sweep_text = read(args.sweep)?;
    // scenario.toml records the base as run: with --set, the resolved table.
    let (base, scenario_text) = crate::scenario_with_set(args.scenario, &scenario_text, args.set)?;
    let sweep = Sweep::from_table(base, &sweep_text).map_err(|(in_sweep, e)| {
        if in_sweep {
            Failure::Scenario(format!("{}: invalid sweep: {e}", args.sweep.display()))
        } else {
            Failure::Scenario(format!(
                "{}: invalid scenario: {e}",
                args.scenario.display()
            ))
        }
    })?;
    let threads = match args.jobs {
        Some(0) => {
            return Err(Failure::Scenario(
                "--jobs must be at least 1 (omit it to use every core)".into(),
            ))
        }
        Some(n) => n,
        None => 0,
    };
    let total = sweep.spec.run_count();
    let workers = slidemode_sim::batch::worker_threads(threads, total);
    if threads > workers && !args.quiet {
        eprintln!(
            "--jobs {threads}: {workers} worker threads (at most one per run and {} per core)",
            slidemode_sim::batch::MAX_THREADS_PER_CORE
        );
    }
    // Refused before any run: an existing folder without --force, a held lock.
    let mut staging = Staging::new(args.out, args.force, &[args.scenario, args.sweep])?;
    let hook = Hook {
        done: AtomicU64::new(0),
        in_lanes: AtomicU64::new(0),
        total: total as u64,
        bar: Mutex::new(Bar::counting(!args.quiet, "runs")),
        keep: args.keep_runs.then(|| staging.dir().join("runs")),
        digits: total.saturating_sub(1).to_string().len().max(4),
        error: Arc::new(Mutex::new(None)),
    };
    let options = BatchOptions {
        threads,
        record_runs: slidemode_plot::sweep::OVERLAY_RUNS,
        record_rows: OVERLAY_ROWS,
        ..BatchOptions::default()
    };
    // Each run is reduced to its summary row as it ends: memory grows by about 200 B per run.
    let result = sweep.run_table(&options, &hook).map_err(Failure::Io)?;
    if let Ok(mut bar) = hook.bar.lock() {
        bar.finish();
    }
    if let Some(e) = hook.error.lock().ok().and_then(|mut g| g.take()) {
        return Err(Failure::Io(e));
    }
    staging
        .write_with("summary.csv", |w| result.write_summary_csv(w))
        .map_err(Failure::Io)?;
    staging
        .write_with("summary.json", |w| result.write_summary_json(w))
        .map_err(Failure::Io)?;
    staging
        .write("sweep.toml", sweep_text.as_bytes())
        .map_err(Failure::Io)?;
    staging
        .write("scenario.toml", scenario_text.as_bytes())
        .map_err(Failure::Io)?;
    let mut stems = Vec::new();
    for (stem, plot) in slidemode_plot::sweep::sweep_figures(&result) {
        staging.figure(&stem, plot.to_png(), &plot.to_svg())?;
        stems.push(stem);
    }
    // File names, not paths: the report's bytes do not depend on where the inputs lie.
    let name = |p: &Path| {
        p.file_name().map_or_else(
            || p.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    };
    let page = crate::sweep_report::render(
        &result,
        (&name(args.scenario), &scenario_text),
        (&name(args.sweep), &sweep_text),
        &stems,
    );
    staging
        .write("report.html", page.as_bytes())
        .map_err(Failure::Io)?;
    let count = staging.len();
    staging.commit().map_err(Failure::Io)?;
    let counts = result.counts();
    if !args.quiet {
        let in_lanes = hook.in_lanes.load(Ordering::Relaxed);
        eprintln!(
            "{total} runs: {} ok, {} diverged, {} refused{}; wrote {count} files to {}{}",
            counts["ok"],
            counts["diverged"],
            counts["refused"],
            if in_lanes > 0 {
                format!(" ({in_lanes} of them in SIMD lanes, 8 runs per group)")
            } else {
                String::new()
            },
            slidemode_sim::printable::printable(&args.out.display().to_string()),
            if args.keep_runs {
                " and a folder per run to runs/"
            } else {
                ""
            }
        );
        for o in result.failures().take(5) {
            eprintln!(
                "  run {}: {}: {}",
                o.index,
                o.status.as_str(),
                slidemode_sim::printable::printable(o.message)
            );
        }
        if counts["diverged"] + counts["refused"] > 5 {
            eprintln!("  (every run's status and message: summary.csv)");
        }
    }
    Ok(())
}
