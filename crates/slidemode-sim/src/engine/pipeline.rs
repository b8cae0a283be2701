//! What the run loop ([`crate::engine::simulation::run_loop`]) needs of a closed loop: the general
//! pipeline ([`crate::engine::closed_loop::ClosedLoop`]) and the compiled one ([`crate::engine::compiled`])
//! both provide it, so the stepping, recording, divergence checks and metrics are one code.

use crate::engine::integrator::OdeSystem;

/// A closed loop the run loop can step. `evaluate`, `sample` and `rhs` keep the pipeline's
/// signals at the last evaluated point; the accessors read them.
pub(crate) trait Pipeline: OdeSystem {
    /// At `t = 0`, before the first [`Self::sample`]: blocks that start from the first sample.
    fn start(&mut self, t: f64, x: &mut [f64]);
    /// Whether some part samples at step `k` (where the signals may jump).
    fn is_instant(&self, k: u64) -> bool;
    /// The signals at `(t, x)` with the held discrete values.
    fn evaluate(&mut self, t: f64, x: &[f64]);
    /// Updates every discrete part whose instant is step `k`, then evaluates.
    fn sample(&mut self, k: u64, t: f64, x: &[f64]);
    /// The tracking errors `e = y_m − r`, per output channel.
    fn errors(&self) -> &[f64];
    /// The inputs applied to the plant, per input channel.
    fn applied_inputs(&self) -> &[f64];
    /// The true plant outputs, per output channel.
    fn outputs(&self) -> &[f64];
    /// The reference value of output channel `i`.
    fn reference(&self, i: usize) -> f64;
    /// Whether every recorded signal besides the state is finite.
    fn signals_finite(&self) -> bool;
    /// The recorded row at `(t, x)`, in the simulation's column order.
    fn record_row(&self, t: f64, x: &[f64], out: &mut Vec<f64>);
    /// After an integration step of length `dt` that ends at `t`: the plant's step hook
    /// ([`slidemode_plants::Plant::step_completed`]) and the laws' states back into their
    /// domains; whether the plant's state had to be projected.
    fn project(&mut self, t: f64, dt: f64, x: &mut [f64]) -> bool;
    /// Where the plant's first non-finite value arose ([`slidemode_plants::Plant::non_finite_origin`]).
    fn plant_origin(&self) -> Option<(&'static str, usize)> {
        None
    }
    /// Why the plant stopped computing ([`slidemode_plants::Plant::failure`]).
    fn plant_failure(&self) -> Option<String> {
        None
    }
}
