//! How a run stops early: a state left the admissible region, a recorded signal or a metric
//! became non-finite, or the caller asked it to stop.

use std::fmt;

use crate::language::error::number;

/// A run that stopped because a state left the admissible region or a signal of the loop
/// became non-finite.
#[derive(Debug, Clone, PartialEq)]
pub struct DivergenceError {
    /// Time of the first bad value \[s\].
    pub time: f64,
    /// Integration step index at that time.
    pub step: u64,
    /// Which state (e.g. `plant.omega`) or recorded signal (a `timeseries.csv` column such as
    /// `input.voltage` or `controller.theta.alpha`).
    pub state: String,
    /// Its value (non-finite, or a state beyond the bound).
    pub value: f64,
    /// The configured bound `simulation.divergence_bound`.
    pub bound: f64,
    /// What `state` names: a state, a recorded signal, or a metric.
    pub kind: DivergenceKind,
    /// The metrics of the samples before the divergence (closed loops).
    pub partial: Option<Box<crate::engine::simulation::Metrics>>,
    /// Where a plant written as expressions first computed a non-finite value
    /// (`plant.rhs[1] at column 23`), when it did.
    pub origin: Option<String>,
}

/// What left the admissible region.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DivergenceKind {
    /// A state: non-finite, or beyond `simulation.divergence_bound`.
    State,
    /// A recorded signal (a `timeseries.csv` column): non-finite.
    Signal,
    /// A metric (`output.q1.ise`): it overflowed although every sample was finite.
    Metric,
    /// Not a divergence: the caller asked the run to stop
    /// ([`RowSink::stop_requested`](crate::engine::recorder::RowSink::stop_requested), e.g. Ctrl-C in
    /// Python); `state` is empty and `value` NaN.
    Interrupted,
}

impl fmt::Display for DivergenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (what, why) = match self.kind {
            DivergenceKind::State if self.value.is_finite() => (
                "state",
                format!(
                    "exceeded simulation.divergence_bound = {}",
                    number(self.bound)
                ),
            ),
            DivergenceKind::State => (
                "state",
                match &self.origin {
                    Some(at) => format!("became non-finite (first non-finite value: {at})"),
                    None => "became non-finite".to_string(),
                },
            ),
            DivergenceKind::Signal => ("signal", "became non-finite".to_string()),
            DivergenceKind::Metric => (
                "metric",
                "overflowed (its samples are finite but too large to sum)".to_string(),
            ),
            DivergenceKind::Interrupted => {
                return write!(
                    f,
                    "run interrupted on request at t = {} s (step {})",
                    number(self.time),
                    self.step
                );
            }
        };
        write!(
            f,
            "simulation diverged at t = {} s (step {}): {what} `{}` = {} {why}",
            number(self.time),
            self.step,
            self.state,
            number(self.value)
        )
    }
}

impl std::error::Error for DivergenceError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_divergence_message_is_short_and_names_the_bound() {
        let e = DivergenceError {
            time: 1.5,
            step: 15,
            state: "plant.omega".into(),
            value: 1e110,
            bound: 1e6,
            kind: DivergenceKind::State,
            partial: None,
            origin: None,
        };
        let text = e.to_string();
        assert!(
            text.contains("= 1e110 exceeded simulation.divergence_bound = 1e6"),
            "{text}"
        );
        assert!(text.len() < 150, "{text}");
    }
}
