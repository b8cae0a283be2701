//! The project's own elementary functions, so that a run's bits do not depend on the platform's
//! libm: the same scenario and seed give the same bytes on every target (x86-64 with or without
//! AVX, `no_std` firmware), and a lane of a lockstep batch the bits of the same run alone.
//!
//! | function | method | accuracy (measured, `docs/numerics.md`) |
//! |---|---|---|
//! | [`sin`], [`cos`], [`sin_cos`], [`tan`] | reduction by π/2 (Cody–Waite below 2^19, Payne–Hanek above), Taylor kernels in double-double (`trig.rs`) | ≤ 1 ulp |
//! | [`exp`] | `2^k · 2^(j/64) · e^r`, `|r| ≤ ln2/128`, a table and a degree-6 Taylor series in double-double (`exp.rs`) | ≤ 1 ulp |
//! | [`ln`] | `k·ln 2 + ln c + ln(1 + r)`, `c` from a 128-entry table, `r = z/c − 1` exact, Taylor to `r^9`; in double-double (about 2^-66) for `powf` (`log.rs`) | ≤ 1 ulp |
//! | [`tanh`] | Taylor below 0.17, `1 − 2/(e^(2|x|) + 1)` in double-double above (`tanh.rs`) | ≤ 1 ulp |
//! | [`atan`], [`atan2`], [`acos`] | `atan c + atan((t − c)/(1 + t·c))`, `c = i/128`, tables of `atan c` and `atan(1/c)` in double-double, Taylor (`atan.rs`) | ≤ 1 ulp |
//! | [`powf`] | `e^(y ln x)` with `ln x` and `y ln x` in double-double; `x`, `x·x`, `1/x`, `√x` for `y = 1, 2, −1, ½` (`pow.rs`) | ≤ 1 ulp |
//!
//! Only `+ − × /`, comparisons, IEEE `sqrt` and bit operations are used — no FMA (which would
//! round differently where a target lacks it) and no platform call — so every target computes
//! the same bits. `f32` evaluates in `f64` and rounds once (within 1 ulp of `f32`).
//!
//! Every block, plant, signal and metric calls these through [`Elementary`] (the free functions
//! here), never `f64::sin` or `libm`: `crates/slidemode-sim/tests/own_functions.rs` scans the
//! sources.

mod atan;
mod double_double;
mod exp;
mod log;
mod polynomial;
mod pow;
mod reduce_pio2;
mod tanh;
mod trig;

/// The elementary functions of a number type, computed by this module for `f64` and `f32` and
/// lane by lane for a type holding several runs.
pub trait Elementary: Copy {
    /// `sin x`.
    fn sin(self) -> Self;
    /// `cos x`.
    fn cos(self) -> Self;
    /// `(sin x, cos x)`, the same bits as each alone.
    fn sin_cos(self) -> (Self, Self);
    /// `tan x`.
    fn tan(self) -> Self;
    /// `atan x`.
    fn atan(self) -> Self;
    /// `atan2(self, x)`: the angle of `(x, self)`.
    fn atan2(self, x: Self) -> Self;
    /// `acos x`.
    fn acos(self) -> Self;
    /// `e^x`.
    fn exp(self) -> Self;
    /// `ln x`.
    fn ln(self) -> Self;
    /// `tanh x`.
    fn tanh(self) -> Self;
    /// `self^y`.
    fn powf(self, y: Self) -> Self;
}

impl Elementary for f64 {
    #[inline]
    fn sin(self) -> Self {
        trig::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        trig::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        trig::sin_cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        trig::tan(self)
    }
    #[inline]
    fn atan(self) -> Self {
        atan::atan(self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        atan::atan2(self, x)
    }
    #[inline]
    fn acos(self) -> Self {
        atan::acos(self)
    }
    #[inline]
    fn exp(self) -> Self {
        exp::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        log::ln(self)
    }
    #[inline]
    fn tanh(self) -> Self {
        tanh::tanh(self)
    }
    #[inline]
    fn powf(self, y: Self) -> Self {
        pow::powf(self, y)
    }
}

impl Elementary for f32 {
    #[inline]
    fn sin(self) -> Self {
        trig::sin(self as f64) as f32
    }
    #[inline]
    fn cos(self) -> Self {
        trig::cos(self as f64) as f32
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = trig::sin_cos(self as f64);
        (s as f32, c as f32)
    }
    #[inline]
    fn tan(self) -> Self {
        trig::tan(self as f64) as f32
    }
    #[inline]
    fn atan(self) -> Self {
        atan::atan(self as f64) as f32
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        atan::atan2(self as f64, x as f64) as f32
    }
    #[inline]
    fn acos(self) -> Self {
        atan::acos(self as f64) as f32
    }
    #[inline]
    fn exp(self) -> Self {
        exp::exp(self as f64) as f32
    }
    #[inline]
    fn ln(self) -> Self {
        log::ln(self as f64) as f32
    }
    #[inline]
    fn tanh(self) -> Self {
        tanh::tanh(self as f64) as f32
    }
    #[inline]
    fn powf(self, y: Self) -> Self {
        pow::powf(self as f64, y as f64) as f32
    }
}

/// `sin x`.
#[inline(always)]
pub fn sin<T: Elementary>(x: T) -> T {
    x.sin()
}
/// `cos x`.
#[inline(always)]
pub fn cos<T: Elementary>(x: T) -> T {
    x.cos()
}
/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos<T: Elementary>(x: T) -> (T, T) {
    x.sin_cos()
}
/// `tan x`.
#[inline(always)]
pub fn tan<T: Elementary>(x: T) -> T {
    x.tan()
}
/// `atan x`.
#[inline(always)]
pub fn atan<T: Elementary>(x: T) -> T {
    x.atan()
}
/// `atan2(y, x)`: the angle of `(x, y)` in `[−π, π]`.
#[inline(always)]
pub fn atan2<T: Elementary>(y: T, x: T) -> T {
    y.atan2(x)
}
/// `acos x`.
#[inline(always)]
pub fn acos<T: Elementary>(x: T) -> T {
    x.acos()
}
/// `e^x`.
#[inline(always)]
pub fn exp<T: Elementary>(x: T) -> T {
    x.exp()
}
/// `ln x`.
#[inline(always)]
pub fn ln<T: Elementary>(x: T) -> T {
    x.ln()
}
/// `tanh x`.
#[inline(always)]
pub fn tanh<T: Elementary>(x: T) -> T {
    x.tanh()
}
/// `x^y`.
#[inline(always)]
pub fn powf<T: Elementary>(x: T, y: T) -> T {
    x.powf(y)
}
