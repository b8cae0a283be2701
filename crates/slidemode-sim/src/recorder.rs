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

impl TimeSeries {
    pub(crate) fn new(columns: Vec<Column>) -> Self {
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
        let header: Vec<String> = self
            .columns
            .iter()
            .map(|c| format!("{}[{}]", c.name, c.unit))
            .collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for row in self.data.chunks(self.columns.len().max(1)) {
            for (j, v) in row.iter().enumerate() {
                if j > 0 {
                    out.push(',');
                }
                write_number(&mut out, *v);
            }
            out.push('\n');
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
