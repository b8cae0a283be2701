//! `ParamError`: structured, allocation-free parameter errors.
//!
//! Every constructor validates its parameters and returns one of these; the message says which
//! parameter, why the value is refused and what would be valid. `name` is the parameter's field
//! name, which is also its key in a scenario file, so the simulator can prefix the key path.
//!
//! ```
//! use slidemode_core::error::{ensure_positive, ParamError};
//! let err = ensure_positive("kp", -2.0_f64).unwrap_err();
//! assert_eq!(err, ParamError::NonPositive { name: "kp", value: -2.0 });
//! assert_eq!(err.name(), "kp");
//! ```

use core::fmt;

use crate::Real;

/// Why a parameter value was refused. Values are widened to `f64` for the message; `name` is
/// always the parameter's field name, `value` the refused value.
#[allow(missing_docs)] // the fields are the same in every variant and documented above
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamError {
    /// NaN or infinite.
    NotFinite { name: &'static str, value: f64 },
    /// Must be `> 0`.
    NonPositive { name: &'static str, value: f64 },
    /// Must be `≥ 0`.
    Negative { name: &'static str, value: f64 },
    /// Must lie in `[min, max]`.
    OutOfRange {
        name: &'static str,
        min: f64,
        max: f64,
        value: f64,
    },
    /// Must be strictly greater than another parameter (e.g. twisting `r1 > r2`).
    NotGreaterThan {
        name: &'static str,
        value: f64,
        other: &'static str,
        other_value: f64,
    },
    /// A vector parameter of the wrong length.
    WrongLength {
        name: &'static str,
        expected: usize,
        found: usize,
    },
    /// A choice this block does not offer (e.g. a discretization it has no form for).
    Unsupported {
        name: &'static str,
        value: &'static str,
        valid: &'static str,
    },
}

impl ParamError {
    /// The parameter's field name (its scenario key).
    pub fn name(&self) -> &'static str {
        match *self {
            ParamError::NotFinite { name, .. }
            | ParamError::NonPositive { name, .. }
            | ParamError::Negative { name, .. }
            | ParamError::OutOfRange { name, .. }
            | ParamError::NotGreaterThan { name, .. }
            | ParamError::WrongLength { name, .. }
            | ParamError::Unsupported { name, .. } => name,
        }
    }

    /// The message without the parameter name, so a caller can prefix a full key path.
    pub fn describe(&self) -> Description<'_> {
        Description(self)
    }
}

/// Displays a [`ParamError`] without its name: "must be positive (> 0), got -1".
pub struct Description<'a>(&'a ParamError);

impl fmt::Display for Description<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self.0 {
            ParamError::NotFinite { value, .. } => {
                write!(f, "must be a finite number, got {value}; give a real value")
            }
            ParamError::NonPositive { value, .. } => {
                write!(
                    f,
                    "must be positive (> 0), got {value}; give a value greater than zero"
                )
            }
            ParamError::Negative { value, .. } => {
                write!(f, "must be non-negative (>= 0), got {value}")
            }
            ParamError::OutOfRange {
                min, max, value, ..
            } => {
                write!(f, "must lie in [{min}, {max}], got {value}")
            }
            ParamError::NotGreaterThan {
                value,
                other,
                other_value,
                ..
            } => write!(
                f,
                "must be greater than `{other}` = {other_value}, got {value}; \
                 raise it or lower `{other}`"
            ),
            ParamError::WrongLength {
                expected, found, ..
            } => {
                write!(
                    f,
                    "must have {expected} entries (one per channel), got {found}"
                )
            }
            ParamError::Unsupported { value, valid, .. } => {
                write!(f, "`{value}` is not offered here; valid: {valid}")
            }
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}` {}", self.name(), self.describe())
    }
}

impl core::error::Error for ParamError {}

/// Refuses NaN and infinities.
pub fn ensure_finite<T: Real>(name: &'static str, value: T) -> Result<T, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::NotFinite {
            name,
            value: value.as_f64(),
        })
    }
}

/// Requires a finite value `> 0`.
pub fn ensure_positive<T: Real>(name: &'static str, value: T) -> Result<T, ParamError> {
    ensure_finite(name, value)?;
    if value > T::zero() {
        Ok(value)
    } else {
        Err(ParamError::NonPositive {
            name,
            value: value.as_f64(),
        })
    }
}

/// Requires a finite value `≥ 0`.
pub fn ensure_non_negative<T: Real>(name: &'static str, value: T) -> Result<T, ParamError> {
    ensure_finite(name, value)?;
    if value >= T::zero() {
        Ok(value)
    } else {
        Err(ParamError::Negative {
            name,
            value: value.as_f64(),
        })
    }
}

/// Requires a finite value in `[min, max]`.
pub fn ensure_in_range<T: Real>(
    name: &'static str,
    value: T,
    min: f64,
    max: f64,
) -> Result<T, ParamError> {
    ensure_finite(name, value)?;
    let v = value.as_f64();
    if v >= min && v <= max {
        Ok(value)
    } else {
        Err(ParamError::OutOfRange {
            name,
            min,
            max,
            value: v,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helpers_refuse_with_the_expected_variant() {
        assert_eq!(ensure_finite("x", f64::NAN).unwrap_err().name(), "x");
        assert!(matches!(
            ensure_positive("k", 0.0_f64),
            Err(ParamError::NonPositive { .. })
        ));
        assert!(matches!(
            ensure_positive("k", f64::INFINITY),
            Err(ParamError::NotFinite { .. })
        ));
        assert!(matches!(
            ensure_non_negative("k", -1e-9_f64),
            Err(ParamError::Negative { .. })
        ));
        assert!(matches!(
            ensure_in_range("beta", 1.0_f64, 0.5, 0.999),
            Err(ParamError::OutOfRange { .. })
        ));
        assert_eq!(ensure_in_range("beta", 0.5_f32, 0.5, 0.999).unwrap(), 0.5);
    }
}
