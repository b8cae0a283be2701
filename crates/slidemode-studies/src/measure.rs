//! Measurements on finished runs, for the claims.

use slidemode_sim::recorder::TimeSeries;
use slidemode_sim::JobOutput;

use crate::runner::Run;

/// The run named `name`.
pub fn run<'a>(runs: &'a [Run], name: &str) -> Option<&'a Run> {
    runs.iter().find(|r| r.name == name)
}

/// The recorded series of a run that finished.
pub fn series<'a>(runs: &'a [Run], name: &str) -> Option<&'a TimeSeries> {
    run(runs, name)?
        .outcome
        .as_ref()
        .ok()
        .map(JobOutput::series)
}

/// The run's full-resolution record (every integration step, the study's
/// `full_resolution` columns), or its decimated record when it has none: for extrema and
/// integrals behind claims.
pub fn full<'a>(runs: &'a [Run], name: &str) -> Option<&'a TimeSeries> {
    let r = run(runs, name)?;
    r.full
        .as_ref()
        .or_else(|| r.outcome.as_ref().ok().map(JobOutput::series))
}

/// `∫ v² dt` over `t ≥ from` as a left sum over the samples: exact for a zero-order-held
/// signal sampled at every integration step (each hold starts at a step), first order for a
/// continuous one. For the full-resolution record ([`full`]).
pub fn held_energy_after(ts: &TimeSeries, name: &str, from: f64) -> Option<f64> {
    let (t, v) = column(ts, name)?;
    let mut e = 0.0;
    for i in 1..t.len() {
        if t[i - 1] >= from {
            e += v[i - 1] * v[i - 1] * (t[i] - t[i - 1]);
        }
    }
    Some(e)
}

/// `(time, values)` of a column.
pub fn column(ts: &TimeSeries, name: &str) -> Option<(Vec<f64>, Vec<f64>)> {
    Some((ts.column("time")?, ts.column(name)?))
}

/// `max |v|` over `t ≥ from`.
pub fn max_abs_after(ts: &TimeSeries, name: &str, from: f64) -> Option<f64> {
    let (t, v) = column(ts, name)?;
    let m = t
        .iter()
        .zip(&v)
        .filter(|(t, _)| **t >= from)
        .fold(None, |m: Option<f64>, (_, v)| {
            Some(m.map_or(v.abs(), |m| m.max(v.abs())))
        });
    m
}

/// The first recorded time after which `|v| < band` holds to the end (`None`: never settles).
pub fn settling_time(ts: &TimeSeries, name: &str, band: f64) -> Option<f64> {
    let (t, v) = column(ts, name)?;
    match v.iter().rposition(|v| v.abs() >= band) {
        None => t.first().copied(),
        Some(i) if i + 1 < t.len() => Some(t[i + 1]),
        Some(_) => None,
    }
}

/// `max |a − b|` over `t ≥ from` of two columns of one run.
pub fn max_abs_difference_after(ts: &TimeSeries, a: &str, b: &str, from: f64) -> Option<f64> {
    let (t, x) = column(ts, a)?;
    let (_, y) = column(ts, b)?;
    Some(
        t.iter()
            .zip(x.iter().zip(&y))
            .filter(|(t, _)| **t >= from)
            .fold(0.0_f64, |m, (_, (x, y))| m.max((x - y).abs())),
    )
}

/// The first time `|a − b|` falls below `band` and stays there to the end.
pub fn convergence_time(ts: &TimeSeries, a: &str, b: &str, band: f64) -> Option<f64> {
    let (t, x) = column(ts, a)?;
    let (_, y) = column(ts, b)?;
    match x.iter().zip(&y).rposition(|(x, y)| (x - y).abs() >= band) {
        None => t.first().copied(),
        Some(i) if i + 1 < t.len() => Some(t[i + 1]),
        Some(_) => None,
    }
}

/// Mean of the recorded samples of a column over `t ≥ from` (`None`: no sample there).
pub fn mean_after(ts: &TimeSeries, name: &str, from: f64) -> Option<f64> {
    let (t, v) = column(ts, name)?;
    let w: Vec<f64> = t
        .iter()
        .zip(&v)
        .filter(|(t, _)| **t >= from)
        .map(|(_, v)| *v)
        .collect();
    (!w.is_empty()).then(|| w.iter().sum::<f64>() / w.len() as f64)
}

/// `∫ v² dt` over `t ≥ from` (trapezoidal on the recorded samples).
pub fn energy_after(ts: &TimeSeries, name: &str, from: f64) -> Option<f64> {
    let (t, v) = column(ts, name)?;
    let mut e = 0.0;
    for i in 1..t.len() {
        if t[i - 1] >= from {
            e += 0.5 * (v[i] * v[i] + v[i - 1] * v[i - 1]) * (t[i] - t[i - 1]);
        }
    }
    Some(e)
}

/// A number for `claims.json`: finite values as numbers, anything else as `null`.
pub fn num(v: Option<f64>) -> serde_json::Value {
    match v {
        Some(x) if x.is_finite() => serde_json::json!(x),
        _ => serde_json::Value::Null,
    }
}

/// The closed-loop metrics of a run that finished.
pub fn metrics<'a>(runs: &'a [Run], name: &str) -> Option<&'a slidemode_sim::Metrics> {
    match &run(runs, name)?.outcome {
        Ok(JobOutput::ClosedLoop(r)) => Some(&r.metrics),
        _ => None,
    }
}
