//! A sweep's results in the form its files need: one compact row per run (seed, status,
//! message, the metric values), written out as `summary.csv` and `summary.json` as streams.
//!
//! A run's whole outcome ([`RunOutcome`]: every metric with its windows and units, about 22 KB)
//! is reduced to its row on the worker that ran it, as soon as it ends
//! ([`Sweep::run_table`](crate::runs::sweep::Sweep::run_table)), and the variants are made in blocks,
//! so a sweep holds about 60 B plus 8 B per metric per run: 10⁶ runs of 17 metrics fit in about
//! 200 MB. A row's metric names are shared: each distinct list of names (one per sweep, as a
//! rule) is kept once, and a row points to it. Parameter values are not stored: they are a pure
//! function of the sweep file and the run index ([`SweepSpec::values_of`]).

use std::collections::BTreeMap;
use std::io::Write;
use std::sync::Mutex;

use serde::ser::{SerializeSeq, SerializeStruct};
use serde::{Serialize, Serializer};

use crate::engine::recorder::TimeSeries;
use crate::runs::batch::{RunOutcome, RunStatus};
use crate::runs::statistics::Statistics;
use crate::runs::sweep_spec::{to_json, SweepSpec};

/// One run, compact, as a worker makes it (the table then stores it in columns).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Row {
    seed: Option<u64>,
    status: RunStatus,
    message: Box<str>,
    /// Index into [`SweepTable::layouts`]: the names of `values`.
    layout: u32,
    /// The run's metric cells in its layout's order; NaN where a cell has no value.
    values: Box<[f64]>,
}

/// A run's place in [`SweepTable`]'s columns (16 bytes).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Meta {
    offset: u64,
    layout: u32,
    status: RunStatus,
    has_seed: bool,
}

/// One run, read from the table.
#[derive(Debug, Clone, Copy)]
struct RowRef<'a> {
    seed: Option<u64>,
    status: RunStatus,
    message: &'a str,
    layout: usize,
    values: &'a [f64],
}

/// A run that did not finish, as the summaries list it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failed<'a> {
    /// Run index.
    pub index: usize,
    /// `diverged` or `refused`.
    pub status: RunStatus,
    /// Why (with the key path).
    pub message: &'a str,
}

/// Reduces outcomes to rows; shared by the workers of a sweep (the layouts behind a lock that
/// is taken once per run, for a lookup among a handful of lists; the few recorded runs' records
/// behind another).
#[derive(Debug, Default)]
pub(crate) struct Compactor {
    layouts: Mutex<Vec<Vec<String>>>,
    records: Mutex<Vec<(usize, RunStatus, TimeSeries)>>,
}

impl Compactor {
    /// The row of `o` (its record, for the recorded runs, is kept aside).
    pub(crate) fn keep(&self, o: RunOutcome) -> Row {
        let (layout, values) = match &o.metrics {
            Some(m) => {
                let cells = m.cells();
                let mut layouts = self.layouts.lock().unwrap_or_else(|e| e.into_inner());
                let same = |l: &Vec<String>| {
                    l.len() == cells.len() && l.iter().zip(&cells).all(|(a, (b, _))| a == b)
                };
                let index = match layouts.iter().position(same) {
                    Some(i) => i,
                    None => {
                        layouts.push(cells.iter().map(|(n, _)| n.clone()).collect());
                        layouts.len() - 1
                    }
                };
                let values = cells.iter().map(|(_, v)| v.unwrap_or(f64::NAN)).collect();
                (index as u32 + 1, values)
            }
            None => (0, Box::default()),
        };
        if let Some(r) = o.record {
            let mut records = self.records.lock().unwrap_or_else(|e| e.into_inner());
            records.push((o.index, o.status, r));
        }
        Row {
            seed: o.seed,
            status: o.status,
            message: o.message.into_boxed_str(),
            layout,
            values,
        }
    }

    /// An empty table of `runs` runs to [`SweepTable::push`] their rows into.
    pub(crate) fn table(&self, scenario: String, spec: SweepSpec, runs: usize) -> SweepTable {
        SweepTable {
            scenario,
            spec,
            seeds: Vec::with_capacity(runs),
            meta: Vec::with_capacity(runs),
            values: Vec::new(),
            messages: BTreeMap::new(),
            layouts: Vec::new(),
            records: Vec::new(),
        }
    }

    /// `table` completed with the layouts and records kept while its rows were made.
    pub(crate) fn finish(self, mut table: SweepTable) -> SweepTable {
        table.layouts = vec![Vec::new()]; // 0: no metrics
        let layouts = self.layouts.into_inner().unwrap_or_else(|e| e.into_inner());
        table.layouts.extend(layouts);
        let mut records = self.records.into_inner().unwrap_or_else(|e| e.into_inner());
        records.sort_by_key(|r| r.0);
        table.records = records;
        table
    }
}

/// A finished sweep, one compact row per run (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// The base scenario's name.
    pub scenario: String,
    /// The sweep file.
    pub spec: SweepSpec,
    /// Per run: its seed (`u64::MAX` with `has_seed` false when none).
    seeds: Vec<u64>,
    /// Per run: status, layout and where its values start.
    meta: Vec<Meta>,
    /// Every run's metric values, one after the other (each run's layout says how many).
    values: Vec<f64>,
    /// The messages of the runs that have one (the failed runs), by run.
    messages: BTreeMap<usize, Box<str>>,
    /// Metric names of each row kind; index 0 is the empty list of a run without metrics.
    layouts: Vec<Vec<String>>,
    /// The thinned records of the first runs (run index, status, record).
    records: Vec<(usize, RunStatus, TimeSeries)>,
}

/// A float in shortest round-trip form (`14`, `0.0001`, `1e-12`).
fn number(v: f64) -> String {
    format!("{v}")
}

/// RFC 4180: quoted when it holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn cell_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => number(*f),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

impl SweepTable {
    /// Appends the next run's row (rows come in run order). The values' buffer is sized once,
    /// from the first row, for every run of the table (a sweep's runs share their layout).
    pub(crate) fn push(&mut self, row: Row) {
        let run = self.meta.len();
        if self.values.capacity() == 0 && !row.values.is_empty() {
            let runs = self.meta.capacity().max(1);
            self.values.reserve_exact(runs * row.values.len());
        }
        self.meta.push(Meta {
            offset: self.values.len() as u64,
            layout: row.layout,
            status: row.status,
            has_seed: row.seed.is_some(),
        });
        self.seeds.push(row.seed.unwrap_or(u64::MAX));
        self.values.extend_from_slice(&row.values);
        if !row.message.is_empty() {
            self.messages.insert(run, row.message);
        }
    }

    fn row(&self, run: usize) -> RowRef<'_> {
        let m = self.meta[run];
        let layout = m.layout as usize;
        let start = m.offset as usize;
        RowRef {
            seed: m.has_seed.then_some(self.seeds[run]),
            status: m.status,
            message: self.messages.get(&run).map_or("", |m| m),
            layout,
            values: &self.values[start..start + self.layouts[layout].len()],
        }
    }

    fn rows(&self) -> impl Iterator<Item = RowRef<'_>> {
        (0..self.len()).map(|run| self.row(run))
    }

    /// Runs.
    pub fn len(&self) -> usize {
        self.meta.len()
    }

    /// Whether the sweep has no run (never, for a valid sweep file).
    pub fn is_empty(&self) -> bool {
        self.meta.is_empty()
    }

    /// Every metric column, in order of first appearance over the runs.
    pub fn metric_columns(&self) -> Vec<String> {
        let mut seen: Vec<String> = Vec::new();
        let mut layouts_seen = vec![false; self.layouts.len()];
        for m in &self.meta {
            if !std::mem::replace(&mut layouts_seen[m.layout as usize], true) {
                for name in &self.layouts[m.layout as usize] {
                    if !seen.contains(name) {
                        seen.push(name.clone());
                    }
                }
            }
        }
        seen
    }

    /// Per layout, where each of `columns` sits in it.
    fn positions(&self, columns: &[String]) -> Vec<Vec<Option<usize>>> {
        self.layouts
            .iter()
            .map(|l| {
                columns
                    .iter()
                    .map(|c| l.iter().position(|n| n == c))
                    .collect()
            })
            .collect()
    }

    /// The value of metric column `column` for each run (`None`: not ok, or no finite value).
    pub fn metric(&self, column: &str) -> Vec<Option<f64>> {
        let at: Vec<Option<usize>> = self
            .layouts
            .iter()
            .map(|l| l.iter().position(|n| n == column))
            .collect();
        self.rows()
            .map(|r| at[r.layout].map(|i| r.values[i]).filter(|v| v.is_finite()))
            .collect()
    }

    /// How many runs ended with each status.
    pub fn counts(&self) -> BTreeMap<&'static str, usize> {
        let mut c = BTreeMap::from([("ok", 0), ("diverged", 0), ("refused", 0)]);
        for m in &self.meta {
            *c.entry(m.status.as_str()).or_default() += 1;
        }
        c
    }

    /// The runs that did not finish, in run order.
    pub fn failures(&self) -> impl Iterator<Item = Failed<'_>> {
        self.rows()
            .enumerate()
            .filter(|(_, r)| r.status != RunStatus::Ok)
            .map(|(index, r)| Failed {
                index,
                status: r.status,
                message: r.message,
            })
    }

    /// The metric names of run `run` (empty for a run without metrics), in its own order.
    pub fn metric_names(&self, run: usize) -> &[String] {
        &self.layouts[self.meta[run].layout as usize]
    }

    /// The status of run `run`.
    pub fn status(&self, run: usize) -> RunStatus {
        self.meta[run].status
    }

    /// The thinned records of the first runs: (run index, status, record), in run order.
    pub fn records(&self) -> impl Iterator<Item = (usize, RunStatus, &TimeSeries)> {
        self.records.iter().map(|(i, s, r)| (*i, *s, r))
    }

    /// The value of every parameter of run `run`, in file order.
    pub fn values(&self, run: usize) -> Vec<toml::Value> {
        self.spec.values_of(run)
    }

    /// Writes `summary.csv`: `run`, a column per parameter (its key), `seed`, `status`,
    /// `message`, then every metric. Missing values (a failed run, a band never reached) are
    /// empty cells.
    pub fn write_summary_csv(&self, w: &mut dyn Write) -> std::io::Result<()> {
        let columns = self.metric_columns();
        let positions = self.positions(&columns);
        let mut s = String::from("run");
        for p in &self.spec.parameters {
            s.push(',');
            s.push_str(&csv_field(p.key.as_str()));
        }
        s.push_str(",seed,status,message");
        for c in &columns {
            s.push(',');
            s.push_str(&csv_field(c));
        }
        s.push('\n');
        w.write_all(s.as_bytes())?;
        for (run, r) in self.rows().enumerate() {
            s.clear();
            s.push_str(&run.to_string());
            for v in self.spec.values_of(run) {
                s.push(',');
                s.push_str(&csv_field(&cell_text(&v)));
            }
            s.push(',');
            if let Some(seed) = r.seed {
                s.push_str(&seed.to_string());
            }
            s.push(',');
            s.push_str(r.status.as_str());
            s.push(',');
            s.push_str(&csv_field(r.message));
            for at in &positions[r.layout] {
                s.push(',');
                if let Some(v) = at.map(|i| r.values[i]).filter(|v| v.is_finite()) {
                    s.push_str(&number(v));
                }
            }
            s.push('\n');
            w.write_all(s.as_bytes())?;
        }
        Ok(())
    }

    /// `summary.csv` as a string.
    pub fn summary_csv(&self) -> String {
        let mut out = Vec::new();
        // Writing to memory cannot fail.
        let _ = self.write_summary_csv(&mut out);
        String::from_utf8(out).unwrap_or_default()
    }

    /// Statistics of every metric over the completed runs.
    pub fn statistics(&self) -> BTreeMap<String, Statistics> {
        let mut out = BTreeMap::new();
        for c in self.metric_columns() {
            let values: Vec<f64> = self.metric(&c).into_iter().flatten().collect();
            if let Some(st) = Statistics::of(&values) {
                out.insert(c, st);
            }
        }
        out
    }

    /// [`Self::statistics`] as `summary.json` writes them (each one's fields sorted by name).
    fn statistics_json(&self) -> serde_json::Map<String, serde_json::Value> {
        self.statistics()
            .into_iter()
            .map(|(c, st)| {
                let v = serde_json::to_value(st).unwrap_or(serde_json::Value::Null);
                (c, v)
            })
            .collect()
    }

    /// Writes `summary.json`: the sweep, the status counts, statistics of every metric over
    /// the completed runs, and every run (streamed: the runs are never one document in
    /// memory).
    pub fn write_summary_json(&self, w: &mut dyn Write) -> std::io::Result<()> {
        let mut w = std::io::BufWriter::new(w);
        serde_json::to_writer_pretty(&mut w, &Document(self)).map_err(std::io::Error::other)?;
        w.write_all(b"\n")?;
        w.flush()
    }

    /// `summary.json` as a string.
    pub fn summary_json(&self) -> String {
        let mut out = Vec::new();
        let _ = self.write_summary_json(&mut out);
        String::from_utf8(out).unwrap_or_default()
    }

    /// Run `run` as `summary.json` lists it.
    fn run_json(&self, run: usize) -> serde_json::Value {
        use serde_json::{json, Map, Value};
        let r = self.row(run);
        let parameters: Map<String, Value> = self
            .spec
            .parameters
            .iter()
            .zip(self.spec.values_of(run))
            .map(|(q, v)| (q.key.to_string(), to_json(&v)))
            .collect();
        let metrics: Map<String, Value> = self.layouts[r.layout]
            .iter()
            .zip(r.values.iter())
            .map(|(k, v)| {
                let v = Some(*v).filter(|v| v.is_finite());
                (k.clone(), v.map_or(Value::Null, Value::from))
            })
            .collect();
        json!({
            "run": run,
            "parameters": parameters,
            "seed": r.seed,
            "status": r.status.as_str(),
            "message": r.message,
            "metrics": metrics,
        })
    }
}

/// `summary.json`'s top level, its keys in the order a JSON object of them sorts to.
struct Document<'a>(&'a SweepTable);

/// Every run of `summary.json`, serialized one at a time.
struct Runs<'a>(&'a SweepTable);

impl Serialize for Runs<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.0.len()))?;
        for run in 0..self.0.len() {
            seq.serialize_element(&self.0.run_json(run))?;
        }
        seq.end()
    }
}

impl Serialize for Document<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let t = self.0;
        let mut doc = s.serialize_struct("summary", 8)?;
        doc.serialize_field("draws_per_point", &t.spec.draws())?;
        doc.serialize_field("grid_points", &(t.spec.run_count() / t.spec.draws()))?;
        doc.serialize_field("run_count", &t.len())?;
        doc.serialize_field("runs", &Runs(t))?;
        doc.serialize_field("scenario", &t.scenario)?;
        doc.serialize_field("statistics", &t.statistics_json())?;
        doc.serialize_field("status_counts", &t.counts())?;
        doc.serialize_field("sweep", &t.spec.describe())?;
        doc.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
        assert_eq!(csv_field("plain"), "plain");
    }
}
