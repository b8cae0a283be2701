//! The value checks every part of a scenario shares: finite, positive, non-negative, a
//! per-channel list of the right length, a period in whole steps; each error names its key path
//! and what would be valid.

use crate::language::error::ScenarioError;

pub(crate) fn finite(path: &str, v: f64) -> Result<f64, ScenarioError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ScenarioError::new(
            path,
            format!("must be a finite number, got {v}"),
        ))
    }
}

pub(crate) fn positive(path: &str, v: f64) -> Result<f64, ScenarioError> {
    finite(path, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(ScenarioError::new(
            path,
            format!("must be positive (> 0), got {v}"),
        ))
    }
}

/// `period` as a whole number of steps of `dt`.
pub(crate) fn steps_of(path: &str, period: f64, dt: f64) -> Result<u64, ScenarioError> {
    positive(path, period)?;
    let n = (period / dt).round();
    if n < 1.0 || (n * dt - period).abs() > 1e-9 * period {
        let lower = (period / dt).floor().max(1.0);
        return Err(ScenarioError::new(
            path,
            format!(
                "{} s is not an integer multiple of simulation.dt = {} s; \
                 valid: k·dt, e.g. {} or {}",
                crate::language::error::number(period),
                crate::language::error::number(dt),
                crate::language::error::number(lower * dt),
                crate::language::error::number((lower + 1.0) * dt)
            ),
        ));
    }
    Ok(n as u64)
}

pub(crate) fn per_channel<'a>(
    path: &str,
    values: &'a [f64],
    n: usize,
) -> Result<&'a [f64], ScenarioError> {
    if values.len() != n {
        return Err(ScenarioError::new(
            path,
            format!(
                "must have {n} entries (one per plant output), got {}",
                values.len()
            ),
        ));
    }
    Ok(values)
}

pub(crate) fn nonneg(path: &str, v: f64) -> Result<f64, ScenarioError> {
    finite(path, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(ScenarioError::new(
            path,
            format!("must be non-negative (>= 0), got {v}"),
        ))
    }
}
