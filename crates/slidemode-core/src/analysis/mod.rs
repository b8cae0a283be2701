//! Analysis tools usable without std: gain rules and condition checkers.
//!
//! Every checker returns [`Condition`]s: which inequality, in words, its two sides evaluated,
//! whether it holds, and the margin.

pub mod condition;
pub mod conditions;
pub mod eigen;
pub mod gains;
pub mod hurwitz;
pub mod lyapunov;
pub mod matrix;
pub mod powers;
pub mod riccati;

pub use condition::Condition;
pub use matrix::real_solve;
