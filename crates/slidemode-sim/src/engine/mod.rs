//! The engine: the closed loop and its compiled and lockstep forms, the integrator, the
//! sensor and actuator chains, the law and derivative stages, signals, the recorder and the
//! metrics. It knows nothing of scenario files: it reads only the language's error and message
//! types (a signal validates its parameters with key paths; see `tests/architecture.rs`).

pub(crate) mod actuator;
pub mod chattering;
pub(crate) mod closed_loop;
pub mod compiled;
pub(crate) mod controller;
pub(crate) mod derivative;
pub mod divergence;
pub mod field_values;
pub mod integrator;
pub mod lane_blocks;
pub mod lanes;
pub mod law_stage;
pub mod lockstep;
pub mod metrics;
pub(crate) mod pipeline;
pub(crate) mod pre_feedback;
pub mod recorder;
pub mod rng;
pub(crate) mod sensor;
pub(crate) mod short_copy;
pub mod signal;
pub mod simulation;
pub(crate) mod time_cache;
