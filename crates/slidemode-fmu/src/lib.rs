//! A slidemode law as an FMI 2.0 co-simulation FMU (`slidemode fmu SCENARIO --out law.fmu`):
//! the scenario's derivative source and controller law, one channel, sampled at the law's
//! period. This crate is both the FMU's binary (the `fmi2*` functions, [`fmi2`]) and what the
//! CLI needs to write the FMU ([`model::Description`], [`model_description`]), so the
//! modelDescription and the binary list the same variables by construction.
//!
//! Variables: inputs `y` (the measurement), `r` (the reference), `reference_rate`,
//! `reference_acceleration` (`y_rate` for the derivative source `measured`); outputs `u` (the
//! command after the scenario's input gain), `derivative.*` and `law.*` (every diagnostic, as
//! the simulator records it); parameters every number of the law's and the derivative
//! source's tables (`law.k1`, `law.surface.lambda`, `derivative.lipschitz`), fixed after
//! initialization.

// The FMI functions are a C boundary: raw pointers from the importer.
#![allow(unsafe_code)]

pub mod fmi2;
pub mod model;
pub mod model_description;
