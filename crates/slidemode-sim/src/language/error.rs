//! Errors of a scenario the simulator refuses (with the key path), and the number format of every
//! message (a run that stops early is `crate::engine::divergence`).

use std::fmt;

use slidemode_core::ParamError;

/// A scenario the simulator refuses, before step 0.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// Key path in the scenario file, e.g. `controller.law.kp[1]` (empty for the whole file).
    pub path: String,
    /// Why, and what would be valid.
    pub message: String,
}

impl ScenarioError {
    /// An error at `path`.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        ScenarioError {
            path: path.into(),
            message: message.into(),
        }
    }

    /// A block's [`ParamError`] whose parameter sits in the scenario section `section`.
    pub fn from_param(section: &str, err: ParamError) -> Self {
        let path = if section.is_empty() {
            err.name().to_string()
        } else {
            format!("{section}.{}", err.name())
        };
        ScenarioError {
            path,
            message: err.describe().to_string(),
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "`{}`: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for ScenarioError {}

/// A number in shortest round-trip form, in scientific notation when very large or small
/// (`1e110`, not 111 digits).
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-5..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(number(1e110), "1e110");
        assert_eq!(number(-2.5e-7), "-2.5e-7");
        assert_eq!(number(0.0001), "0.0001");
        assert_eq!(number(1.61), "1.61");
        assert_eq!(number(f64::INFINITY), "inf");
    }
}
