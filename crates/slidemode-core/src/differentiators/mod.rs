//! Differentiators (spec §A): estimate derivatives of a measured signal.
//!
//! | block | spec | continuous | discretizations |
//! |---|---|---|---|
//! | [`SuperTwistingDifferentiator`] | A1 | yes | explicit Euler, implicit Euler (closed form) |
//! | [`LevantDifferentiator`] | A2, orders 1–5 | yes | explicit Euler, Taylor-augmented |
//! | [`BackwardDifference`] | A4 | — | `d_k = (f_k − f_{k−1})/h` |
//! | [`FilteredDerivative`] | A4 | yes | Tustin |

mod backward_difference;
mod filtered_derivative;
mod levant;
mod super_twisting;

pub use backward_difference::{
    BackwardDifference, BackwardDifferenceOutput, BackwardDifferenceState,
};
pub use filtered_derivative::{
    FilteredDerivative, FilteredDerivativeOutput, FilteredDerivativeState,
};
pub use levant::{
    published_lambdas, LevantDifferentiator, LevantDifferentiatorOutput,
    LevantDifferentiatorParams, LevantDifferentiatorState, MAX_ORDER,
};
pub use super_twisting::{
    SuperTwistingDifferentiator, SuperTwistingDifferentiatorOutput,
    SuperTwistingDifferentiatorParams, SuperTwistingDifferentiatorState, LEVANT_LAMBDA0,
    LEVANT_LAMBDA1,
};
