//! Differentiators (spec §A): estimate derivatives of a measured signal.
//!
//! | block | spec | discretization |
//! |---|---|---|
//! | [`BackwardDifference`] | A4 | discrete by definition, `d_k = (f_k − f_{k−1})/h` |
//!
//! The sliding-mode differentiators (A1 super-twisting, A2 arbitrary-order Levant) come next.

mod backward_difference;

pub use backward_difference::{
    BackwardDifference, BackwardDifferenceOutput, BackwardDifferenceState,
};
