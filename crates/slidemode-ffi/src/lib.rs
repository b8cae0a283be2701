//! slidemode's C ABI (`include/slidemode.h`, `docs/c-api.md`): the sampled forms of every
//! controller law a scenario can name and of its differentiators, made from the same TOML a
//! scenario's `[controller.law]` and `[derivative]` tables hold, so a law tuned in a scenario or
//! a sweep goes to C unchanged; the common laws also from a plain struct, on the heap or in
//! memory the caller gives; the observers from a struct; the scenario's signals and slidemode's own elementary functions,
//! so a C test bench reproduces the simulator's numbers bit for bit (`examples/c/`).
//!
//! Every exported function catches panics (`SLIDEMODE_ERROR_INTERNAL`); errors are codes with a
//! message in a caller's `slidemode_error`. Handles are not thread-safe: one thread at a time
//! per handle; different handles are independent.

// A C boundary is raw pointers: every unsafe block states what the caller guarantees.
#![allow(unsafe_code)]
// The C names are the ABI's (`slidemode_law`, `slidemode_error`, ...).
#![allow(non_camel_case_types)]

pub mod differentiator;
pub mod error;
pub mod law;
pub mod math;
mod names;
pub mod observer;
pub mod signal;

pub use differentiator::*;
pub use error::*;
pub use law::*;
pub use math::*;
pub use observer::*;
pub use signal::*;
