//! The plant trait: `x' = rhs(t, x, u, w)`, `y = output(t, x, u)`.
//!
//! Besides STYLE.md's `rhs(t, x, u)`, plants take an explicit disturbance vector `w`: each paper
//! puts its disturbance at a specific place of the model (seed 000's η in the pendulum's
//! acceleration, seed 001's load torque Z, the arm's p(t)), and a plant documents where its `w`
//! enters instead of the simulator guessing. Dimensions are the lengths of the signal tables.

use slidemode_core::Real;

/// Name and unit of one state, input, output or disturbance channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SignalInfo {
    /// ASCII name, e.g. `theta`.
    pub name: &'static str,
    /// SI unit, ASCII, e.g. `rad/s`.
    pub unit: &'static str,
}

impl SignalInfo {
    /// Shorthand for the plants' tables.
    pub const fn new(name: &'static str, unit: &'static str) -> Self {
        SignalInfo { name, unit }
    }
}

/// A continuous-time plant.
pub trait Plant<T: Real> {
    /// State channels; `x.len() == states().len()`.
    fn states(&self) -> &'static [SignalInfo];
    /// Control input channels.
    fn inputs(&self) -> &'static [SignalInfo];
    /// Measured output channels.
    fn outputs(&self) -> &'static [SignalInfo];
    /// Disturbance channels `w` (possibly none).
    fn disturbances(&self) -> &'static [SignalInfo];

    /// `dx = f(t, x, u, w)`.
    fn rhs(&self, t: T, x: &[T], u: &[T], w: &[T], dx: &mut [T]);
    /// `y = h(t, x, u)`.
    fn output(&self, t: T, x: &[T], u: &[T], y: &mut [T]);
    /// The exact `dy/dt` along the state (an ideal velocity sensor, marked as an idealization
    /// wherever a scenario uses it).
    fn output_rate(&self, t: T, x: &[T], u: &[T], dy: &mut [T]);

    /// The nominal input matrix `B(y)` (row-major, inputs × outputs) that turns a desired output
    /// acceleration `a` into an input, `u = B(y) a`: `J` for the pendulum, `M(q)` for the arm.
    /// Controllers premultiplied by "J" or "M(q)" (seed 000) use it. Returns `false` when the
    /// plant has none.
    fn input_matrix(&self, y: &[T], b: &mut [T]) -> bool {
        let _ = (y, b);
        false
    }

    /// States the bench measures besides the outputs (e.g. chamber pressures), for laws that
    /// read them; default: none.
    fn measured_states(&self) -> &'static [SignalInfo] {
        &[]
    }
    /// Writes the [`Plant::measured_states`] at state `x` into `out`.
    fn measure_states(&self, x: &[T], out: &mut [T]) {
        let _ = (x, out);
    }

    /// Where the first non-finite value of a `rhs` call so far arose, as (expression, 1-based
    /// column), for plants written as expressions (the equations plant), so that a divergence
    /// names it; default: none.
    fn non_finite_origin(&self) -> Option<(&'static str, usize)> {
        None
    }

    /// Puts a state that left the physical domain back into it after an integration step and
    /// says whether it did (e.g. chamber pressures outside [exhaust, supply]); default: none.
    fn project(&self, x: &mut [T]) -> bool {
        let _ = x;
        false
    }

    /// Called once after each integration step of length `dt` that ends at `t`, with the new
    /// state: the default is [`Plant::project`]. A plant with a life of its own between steps uses it: an
    /// FMU handles its events here and a co-simulation FMU advances itself over the step.
    /// Returns whether the state was projected (counted in the metrics' `plant_projections`).
    fn step_completed(&self, t: T, dt: T, x: &mut [T]) -> bool {
        let _ = (t, dt);
        self.project(x)
    }

    /// Why the plant stopped computing, for a plant whose calls can fail (an FMU whose function
    /// returned an error): writes the cause into `out` and returns `true`. After a failure its
    /// outputs and derivatives are NaN, so the run diverges and this names the cause. Default:
    /// none (`false`).
    fn failure(&self, out: &mut dyn core::fmt::Write) -> bool {
        let _ = out;
        false
    }
}

/// The four signal-table methods of [`Plant`] from four `const` tables, in the order states,
/// inputs, outputs, disturbances.
macro_rules! signal_tables {
    ($states:ident, $inputs:ident, $outputs:ident, $disturbances:ident) => {
        fn states(&self) -> &'static [SignalInfo] {
            $states
        }
        fn inputs(&self) -> &'static [SignalInfo] {
            $inputs
        }
        fn outputs(&self) -> &'static [SignalInfo] {
            $outputs
        }
        fn disturbances(&self) -> &'static [SignalInfo] {
            $disturbances
        }
    };
}
pub(crate) use signal_tables;
