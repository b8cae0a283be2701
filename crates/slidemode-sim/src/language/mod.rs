//! The scenario language: reading files (size and encoding checks), TOML syntax, tagged
//! tables and key paths, `--set` overrides, the per-key documentation type and the errors of a
//! refused scenario. It knows nothing of the loop or of any kind.

pub mod error;
pub mod input;
pub mod keys;
pub mod overrides;
pub(crate) mod parse;
pub mod printable;
pub(crate) mod values;
