//! Controllers (spec §C). Each is a law on a tracking error `e = y − r` and its rate.
//!
//! | block | spec | law |
//! |---|---|---|
//! | [`Pid`] | C1 | `u = −kp e − kd ė − ki ∫e`, clamping anti-windup |
//! | [`SlidingModeController`] | C2 | `u = −K sign(s)`, `s = ė + c e`, optional boundary layer |
//! | [`Twisting`] | C3 | `u = −r1 sign(e) − r2 sign(ė)`, `r1 > r2 > 0` |

mod pid;
mod sliding_mode;
mod twisting;

pub use pid::{Pid, PidOutput, PidParams, PidState};
pub use sliding_mode::{
    BoundaryLayer, SlidingModeController, SlidingModeOutput, SlidingModeParams,
};
pub use twisting::{Twisting, TwistingOutput, TwistingParams};

use crate::Real;

/// What an error-feedback controller reads: the tracking error and an estimate of its rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingInput<T: Real> {
    /// `e = y − r` [output unit].
    pub error: T,
    /// `ė` estimate [output unit/s], from a derivative source (measured, backward difference, ...).
    pub error_rate: T,
}
