#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analysis;
pub mod block;
pub mod controllers;
pub mod diagnostics;
pub mod differentiators;
pub mod discretization;
pub mod dual;
pub mod error;
pub mod functions;
pub mod math;
pub mod observers;
pub mod real;

pub use block::{ContinuousBlock, DiscreteBlock};
pub use error::ParamError;
pub use real::Real;
