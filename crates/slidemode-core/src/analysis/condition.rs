//! A checked inequality `lhs > rhs` (or `≥`), with its numbers.

/// One evaluated sufficient condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// Short identifier, e.g. `dfl2005_sign_gain`.
    pub id: &'static str,
    /// The inequality in words, with its source.
    pub inequality: &'static str,
    /// Left-hand side, evaluated.
    pub lhs: f64,
    /// Right-hand side, evaluated.
    pub rhs: f64,
    /// Whether `lhs > rhs` (strict) or `lhs ≥ rhs` (non-strict) holds.
    pub holds: bool,
    /// `lhs − rhs` (positive when it holds).
    pub margin: f64,
}

impl Condition {
    /// `lhs > rhs`.
    pub fn greater(id: &'static str, inequality: &'static str, lhs: f64, rhs: f64) -> Self {
        Condition {
            id,
            inequality,
            lhs,
            rhs,
            holds: lhs > rhs,
            margin: lhs - rhs,
        }
    }

    /// `lhs ≥ rhs`.
    pub fn at_least(id: &'static str, inequality: &'static str, lhs: f64, rhs: f64) -> Self {
        Condition {
            id,
            inequality,
            lhs,
            rhs,
            holds: lhs >= rhs,
            margin: lhs - rhs,
        }
    }
}
