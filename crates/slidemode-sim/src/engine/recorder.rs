//! The recorded time series: named columns with units, python-control vocabulary, and CSV.
//!
//! Column names are `group.channel\[unit\]`: `time\[s\]`, `state.*` (plant states), `input.*` (the
//! input applied to the plant, after the actuator), `output.*` (true plant outputs),
//! `reference.*`, `measured.*` (after the sensor), `error.*`, `error_rate.*`, `command.*` (the
//! controller's `u_c`, before the actuator), `controller.<channel>.<field>`, `disturbance.*`.

use std::fmt::Write;

/// One column.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    /// `group.channel`, e.g. `state.theta`.
    pub name: String,
    /// SI unit, e.g. `rad/s`; `-` for pure numbers.
    pub unit: String,
}

/// A table of recorded samples, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    /// The columns, `time` first.
    pub columns: Vec<Column>,
    /// `rows × columns.len()` values.
    pub data: Vec<f64>,
}

/// Where a run's recorded rows go, one at a time, as they are computed.
pub trait RowSink {
    /// One row, in the order of the simulation's columns (time first).
    fn row(&mut self, row: &[f64]);
    /// Whether the sink also wants the row of every integration step ([`Self::step_row`]).
    fn every_step(&self) -> bool {
        false
    }
    /// The row of every step (after that step's discrete updates), when [`Self::every_step`].
    fn step_row(&mut self, row: &[f64]) {
        let _ = row;
    }
    /// Whether the run should stop now (e.g. Ctrl-C in a Python session), polled every
    /// [`STOP_POLL_STEPS`] steps; a run that sees `true` ends with a
    /// [`DivergenceKind::Interrupted`](crate::DivergenceKind::Interrupted) error. Polling
    /// changes no number of a run. Default: never.
    fn stop_requested(&self) -> bool {
        false
    }
}

/// Steps between two polls of [`RowSink::stop_requested`] (a few hundred microseconds of a
/// typical loop: a stop takes effect at once, the poll costs nothing measurable).
pub const STOP_POLL_STEPS: u64 = 4096;

/// The decimated record, and a full-resolution copy of some columns: every integration step,
/// for measurements that must not miss what happens between recorded rows (an extremum, an
/// integral of a held signal).
#[derive(Debug, Clone)]
pub struct FullResolution {
    /// The decimated record.
    pub record: TimeSeries,
    /// `time` and the selected columns at every step.
    pub full: TimeSeries,
    indices: Vec<usize>,
}

impl FullResolution {
    /// Keeps `time` and every column of `wanted` that `columns` has, at every step.
    pub fn new(columns: Vec<Column>, wanted: &[&str]) -> Self {
        let mut indices = vec![0];
        for (j, c) in columns.iter().enumerate().skip(1) {
            if wanted.contains(&c.name.as_str()) {
                indices.push(j);
            }
        }
        let full = TimeSeries::new(indices.iter().map(|j| columns[*j].clone()).collect());
        FullResolution {
            record: TimeSeries::new(columns),
            full,
            indices,
        }
    }
}

impl RowSink for FullResolution {
    fn row(&mut self, row: &[f64]) {
        self.record.row(row);
    }
    fn every_step(&self) -> bool {
        true
    }
    fn step_row(&mut self, row: &[f64]) {
        self.full.data.extend(self.indices.iter().map(|j| row[*j]));
    }
}

/// Drops every row (metrics-only runs).
#[derive(Debug, Clone, Copy, Default)]
pub struct NullSink;

impl RowSink for NullSink {
    fn row(&mut self, _row: &[f64]) {}
}

impl RowSink for TimeSeries {
    fn row(&mut self, row: &[f64]) {
        self.data.extend_from_slice(row);
    }
}

/// Writes the header line `name[unit],...` and a newline.
pub fn write_csv_header(out: &mut String, columns: &[Column]) {
    for (j, c) in columns.iter().enumerate() {
        if j > 0 {
            out.push(',');
        }
        let _ = write!(out, "{}[{}]", c.name, c.unit);
    }
    out.push('\n');
}

/// Writes one row's numbers (shortest round-trip form) and a newline.
pub fn write_csv_row(out: &mut String, row: &[f64]) {
    for (j, v) in row.iter().enumerate() {
        if j > 0 {
            out.push(',');
        }
        write_number(out, *v);
    }
    out.push('\n');
}

/// A bounded copy of a streamed record for figures: every row while fewer than `capacity`
/// have been kept; then every other kept row is dropped and the stride doubles, so memory stays
/// below `capacity` rows whatever the duration (figures of very long runs are drawn from every
/// 2^m-th recorded row).
#[derive(Debug, Clone)]
pub struct ThinnedSeries {
    series: TimeSeries,
    capacity: usize,
    stride: u64,
    seen: u64,
}

impl ThinnedSeries {
    /// Keeps at most `capacity` (≥ 2) rows of `columns`.
    pub fn new(columns: Vec<Column>, capacity: usize) -> Self {
        ThinnedSeries {
            series: TimeSeries::new(columns),
            capacity: capacity.max(2),
            stride: 1,
            seen: 0,
        }
    }

    /// The kept rows.
    pub fn into_series(self) -> TimeSeries {
        self.series
    }
}

impl RowSink for ThinnedSeries {
    fn row(&mut self, row: &[f64]) {
        let keep = self.seen % self.stride == 0;
        self.seen += 1;
        if !keep {
            return;
        }
        if self.series.rows() == self.capacity {
            let w = self.series.columns.len();
            let rows = self.series.rows();
            for i in 0..rows.div_ceil(2) {
                self.series
                    .data
                    .copy_within(2 * i * w..(2 * i + 1) * w, i * w);
            }
            self.series.data.truncate(rows.div_ceil(2) * w);
            self.stride *= 2;
            if (self.seen - 1) % self.stride != 0 {
                return;
            }
        }
        self.series.data.extend_from_slice(row);
    }
}

impl TimeSeries {
    /// An empty table of `columns`.
    pub fn new(columns: Vec<Column>) -> Self {
        TimeSeries {
            columns,
            data: Vec::new(),
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        if self.columns.is_empty() {
            0
        } else {
            self.data.len() / self.columns.len()
        }
    }

    /// Index of the column named `name` (without unit).
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// A copy of one column's values.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.index(name)?;
        let w = self.columns.len();
        Some((0..self.rows()).map(|i| self.data[i * w + j]).collect())
    }

    /// CSV with a header `name\[unit\]`; numbers in the shortest form that reads back exactly.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(self.data.len() * 12);
        write_csv_header(&mut out, &self.columns);
        for row in self.data.chunks(self.columns.len().max(1)) {
            write_csv_row(&mut out, row);
        }
        out
    }
}

/// Writes `v` exactly (round-trip) and compactly: plain notation in [1e-4, 1e7), else exponent.
pub(crate) fn write_number(out: &mut String, v: f64) {
    let a = v.abs();
    if v == 0.0 {
        out.push('0');
    } else if (1e-4..1e7).contains(&a) {
        let _ = write!(out, "{v}");
    } else {
        let _ = write!(out, "{v:e}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for &v in &[
            0.0,
            -0.0,
            1.0,
            -2.5e-9,
            std::f64::consts::PI,
            1e300,
            12345678.9,
            1e-4,
        ] {
            let mut s = String::new();
            write_number(&mut s, v);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
        }
    }

    #[test]
    fn csv_layout() {
        let mut ts = TimeSeries::new(vec![
            Column {
                name: "time".into(),
                unit: "s".into(),
            },
            Column {
                name: "state.x".into(),
                unit: "m".into(),
            },
        ]);
        ts.data.extend([0.0, 1.5, 0.1, -2.0]);
        assert_eq!(ts.to_csv(), "time[s],state.x[m]\n0,1.5\n0.1,-2\n");
        assert_eq!(ts.column("state.x").unwrap(), vec![1.5, -2.0]);
    }
}
