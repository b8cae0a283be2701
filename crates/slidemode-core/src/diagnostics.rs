//! Named internals of a block's output, so a simulator can record them without knowing the block.
//!
//! A block's output type lists its fields once, with the physical quantity each one is measured in
//! ([`Quantity`]); the simulator turns the quantity into a unit from the plant it is wired to.
//!
//! ```
//! use slidemode_core::controllers::PidOutput;
//! use slidemode_core::diagnostics::Diagnostics;
//! let out = PidOutput { u: 1.0, proportional: 2.0, integral: 3.0, derivative: 4.0, saturated: false };
//! let mut values = [0.0; 5];
//! out.write(&mut values);
//! assert_eq!(values, [1.0, 2.0, 3.0, 4.0, 0.0]);
//! assert_eq!(PidOutput::<f64>::FIELDS[0].name, "u");
//! ```

/// What a recorded value measures; its unit follows from the loop it sits in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Same unit as the plant input channel (a control term).
    Input,
    /// Same unit as the measured output (an error, a position estimate).
    Output,
    /// Output unit per second (a velocity, a derivative estimate).
    OutputRate,
    /// Output unit per second^k, k ≥ 2 (higher derivative estimates).
    OutputDerivative(u8),
    /// Output unit times second (an integral of the error).
    OutputIntegral,
    /// A pure number (flags, switching functions).
    Dimensionless,
    /// A unit the block states itself (a force inside a hydraulic law), ASCII.
    Unit(&'static str),
}

/// One recorded field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field {
    /// Column name, ASCII, e.g. `sliding_variable`.
    pub name: &'static str,
    /// What it measures.
    pub quantity: Quantity,
}

impl Field {
    /// Shorthand for the tables in output types.
    pub const fn new(name: &'static str, quantity: Quantity) -> Self {
        Field { name, quantity }
    }
}

/// A block output whose fields can be recorded by name.
pub trait Diagnostics {
    /// The recorded fields, in the order `write` fills them.
    const FIELDS: &'static [Field];
    /// Writes the field values as `f64` (`out.len() == FIELDS.len()`; flags as 0 or 1).
    fn write(&self, out: &mut [f64]);
}
