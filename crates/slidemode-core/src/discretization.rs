//! Named discretizations (spec A3). A block's discrete form is chosen by this parameter, never
//! hidden; a block refuses a scheme it has no form for with [`ParamError::Unsupported`].
//!
//! [`ParamError::Unsupported`]: crate::ParamError::Unsupported

/// How a block with continuous-time dynamics is advanced by one sample period `h`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Discretization {
    /// `x⁺ = x + h f(x, u)`: the naive scheme; relays chatter numerically at the sample rate.
    ExplicitEuler,
    /// `x⁺ = x + h f(x⁺, u)` with the set-valued sign: chattering-free (Acary & Brogliato).
    ImplicitEuler,
    /// Explicit Euler plus the Taylor terms of the chain of integrators (Livne & Levant 2014),
    /// keeping the continuous-time accuracy of the arbitrary-order differentiator.
    TaylorAugmented,
}

impl Discretization {
    /// The scenario spelling: `explicit_euler`, `implicit_euler`, `taylor_augmented`.
    pub fn name(self) -> &'static str {
        match self {
            Discretization::ExplicitEuler => "explicit_euler",
            Discretization::ImplicitEuler => "implicit_euler",
            Discretization::TaylorAugmented => "taylor_augmented",
        }
    }
}
