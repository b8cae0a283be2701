//! Forward-mode automatic differentiation: [`Dual`], a [`Real`] that carries a value and its
//! derivative along one direction, `(a + a′ε)` with `ε² = 0`.
//!
//! Every block and plant is generic over [`Real`], so evaluating one over `Dual` with the
//! inputs seeded `x_j + 1·ε` gives `∂f/∂x_j` exactly (to the rounding of the chain rule, not
//! of a finite difference): `slidemode linearize` builds the Jacobians `A, B, E, C, D` of every
//! plant this way, one direction per column. Comparisons and branches read the value only, so a
//! piecewise model is differentiated on the piece the point is on; at a kink (`|x|` at 0,
//! `sign`) the derivative is the one-sided choice the code makes (`d|x| = sign(x) dx`, 0 at 0).
//!
//! The derivatives of the elementary functions are written with the project's own functions
//! ([`crate::math`]): `d sin = cos`, `d atan = 1/(1 + x²)`, `d xʸ = y xʸ⁻¹ dx + xʸ ln x dy`, …
//! (Griewank and Walther, *Evaluating Derivatives*, 2nd ed., SIAM 2008,
//! doi:10.1137/1.9780898717761, ch. 3).

use core::cmp::Ordering;
use core::fmt;
use core::num::FpCategory;
use core::ops::{Add, Div, Mul, Neg, Rem, Sub};

use num_traits::{Float, FloatConst, Num, NumCast, One, ToPrimitive, Zero};

use crate::math::{self, Elementary};
use crate::Real;

/// A value and its derivative along one direction.
#[derive(Clone, Copy, Default)]
pub struct Dual {
    /// The value.
    pub re: f64,
    /// Its derivative.
    pub du: f64,
}

impl Dual {
    /// A constant (derivative 0).
    pub const fn constant(re: f64) -> Self {
        Dual { re, du: 0.0 }
    }
    /// The variable of differentiation at `re` (derivative 1).
    pub const fn variable(re: f64) -> Self {
        Dual { re, du: 1.0 }
    }
    /// `f(re)` with the chain rule's `f′(re)`.
    #[inline]
    fn chain(self, value: f64, slope: f64) -> Self {
        Dual {
            re: value,
            du: if self.du == 0.0 { 0.0 } else { slope * self.du },
        }
    }
}

impl fmt::Debug for Dual {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?} + {:?}ε", self.re, self.du)
    }
}

impl fmt::Display for Dual {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} + {}ε", self.re, self.du)
    }
}

impl PartialEq for Dual {
    /// The values compare (a branch takes the piece the point is on).
    fn eq(&self, other: &Self) -> bool {
        self.re == other.re
    }
}

impl PartialOrd for Dual {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        self.re.partial_cmp(&other.re)
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            re: self.re + o.re,
            du: self.du + o.du,
        }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            re: self.re - o.re,
            du: self.du - o.du,
        }
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            re: self.re * o.re,
            du: self.du * o.re + self.re * o.du,
        }
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        let re = self.re / o.re;
        Dual {
            re,
            du: (self.du - re * o.du) / o.re,
        }
    }
}

impl Rem for Dual {
    type Output = Dual;
    fn rem(self, o: Dual) -> Dual {
        let q = Float::trunc(self.re / o.re);
        Dual {
            re: self.re % o.re,
            du: self.du - q * o.du,
        }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual {
            re: -self.re,
            du: -self.du,
        }
    }
}

impl Zero for Dual {
    fn zero() -> Self {
        Dual::constant(0.0)
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0
    }
}

impl One for Dual {
    fn one() -> Self {
        Dual::constant(1.0)
    }
}

impl Num for Dual {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        <f64 as Num>::from_str_radix(s, radix).map(Dual::constant)
    }
}

impl ToPrimitive for Dual {
    fn to_i64(&self) -> Option<i64> {
        self.re.to_i64()
    }
    fn to_u64(&self) -> Option<u64> {
        self.re.to_u64()
    }
    fn to_f64(&self) -> Option<f64> {
        Some(self.re)
    }
}

impl NumCast for Dual {
    fn from<T: ToPrimitive>(n: T) -> Option<Self> {
        n.to_f64().map(Dual::constant)
    }
}

/// `asin x = atan2(x, √((1 − x)(1 + x)))` of `f64` with the own functions.
fn asin_f64(x: f64) -> f64 {
    math::atan2(x, Float::sqrt((1.0 - x) * (1.0 + x)))
}

impl Elementary for Dual {
    fn sin(self) -> Self {
        let (s, c) = math::sin_cos(self.re);
        self.chain(s, c)
    }
    fn cos(self) -> Self {
        let (s, c) = math::sin_cos(self.re);
        self.chain(c, -s)
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = math::sin_cos(self.re);
        (self.chain(s, c), self.chain(c, -s))
    }
    fn tan(self) -> Self {
        let t = math::tan(self.re);
        self.chain(t, 1.0 + t * t)
    }
    fn atan(self) -> Self {
        self.chain(math::atan(self.re), 1.0 / (1.0 + self.re * self.re))
    }
    fn atan2(self, x: Self) -> Self {
        let r2 = self.re * self.re + x.re * x.re;
        Dual {
            re: math::atan2(self.re, x.re),
            du: (x.re * self.du - self.re * x.du) / r2,
        }
    }
    fn acos(self) -> Self {
        let slope = -1.0 / Float::sqrt((1.0 - self.re) * (1.0 + self.re));
        self.chain(math::acos(self.re), slope)
    }
    fn exp(self) -> Self {
        let e = math::exp(self.re);
        self.chain(e, e)
    }
    fn ln(self) -> Self {
        self.chain(math::ln(self.re), 1.0 / self.re)
    }
    fn tanh(self) -> Self {
        let t = math::tanh(self.re);
        self.chain(t, 1.0 - t * t)
    }
    fn powf(self, y: Self) -> Self {
        let v = math::powf(self.re, y.re);
        let by_base = if self.du == 0.0 {
            0.0
        } else {
            y.re * math::powf(self.re, y.re - 1.0) * self.du
        };
        let by_exponent = if y.du == 0.0 {
            0.0
        } else {
            v * math::ln(self.re) * y.du
        };
        Dual {
            re: v,
            du: by_base + by_exponent,
        }
    }
}

macro_rules! constants {
    ($trait:ident: $($name:ident),*) => {
        $(
            fn $name() -> Self {
                Dual::constant(<f64 as $trait>::$name())
            }
        )*
    };
}

macro_rules! tests {
    ($($name:ident),*) => {
        $(
            fn $name(self) -> bool {
                <f64 as Float>::$name(self.re)
            }
        )*
    };
}

/// Piecewise constant: the derivative is 0.
macro_rules! steps {
    ($($name:ident),*) => {
        $(
            fn $name(self) -> Self {
                Dual::constant(<f64 as Float>::$name(self.re))
            }
        )*
    };
}

impl Float for Dual {
    constants!(Float: nan, infinity, neg_infinity, neg_zero, min_value, min_positive_value, epsilon, max_value);
    tests!(
        is_nan,
        is_infinite,
        is_finite,
        is_normal,
        is_sign_positive,
        is_sign_negative
    );
    steps!(floor, ceil, round, trunc, signum);

    fn classify(self) -> FpCategory {
        self.re.classify()
    }
    fn fract(self) -> Self {
        Dual {
            re: Float::fract(self.re),
            du: self.du,
        }
    }
    fn abs(self) -> Self {
        self.chain(Float::abs(self.re), <f64 as Real>::sign(self.re))
    }
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    fn recip(self) -> Self {
        Dual::one() / self
    }
    fn powi(self, n: i32) -> Self {
        let v = math::powf(self.re, n as f64);
        let slope = if n == 0 {
            0.0
        } else {
            n as f64 * math::powf(self.re, (n - 1) as f64)
        };
        self.chain(v, slope)
    }
    fn powf(self, y: Self) -> Self {
        Elementary::powf(self, y)
    }
    fn sqrt(self) -> Self {
        let s = Float::sqrt(self.re);
        self.chain(s, 0.5 / s)
    }
    fn exp(self) -> Self {
        Elementary::exp(self)
    }
    fn exp2(self) -> Self {
        Elementary::exp(self * Dual::constant(core::f64::consts::LN_2))
    }
    fn ln(self) -> Self {
        Elementary::ln(self)
    }
    fn log(self, base: Self) -> Self {
        Elementary::ln(self) / Elementary::ln(base)
    }
    fn log2(self) -> Self {
        Elementary::ln(self) / Dual::constant(core::f64::consts::LN_2)
    }
    fn log10(self) -> Self {
        Elementary::ln(self) / Dual::constant(core::f64::consts::LN_10)
    }
    fn max(self, o: Self) -> Self {
        if self.re >= o.re || o.re.is_nan() {
            self
        } else {
            o
        }
    }
    fn min(self, o: Self) -> Self {
        if self.re <= o.re || o.re.is_nan() {
            self
        } else {
            o
        }
    }
    fn abs_sub(self, o: Self) -> Self {
        Float::max(self - o, Dual::zero())
    }
    fn cbrt(self) -> Self {
        let a = Float::abs(self.re);
        let c = math::powf(a, 1.0 / 3.0).copysign(self.re);
        self.chain(c, 1.0 / (3.0 * c * c))
    }
    fn hypot(self, o: Self) -> Self {
        Float::sqrt(self * self + o * o)
    }
    fn sin(self) -> Self {
        Elementary::sin(self)
    }
    fn cos(self) -> Self {
        Elementary::cos(self)
    }
    fn tan(self) -> Self {
        Elementary::tan(self)
    }
    fn asin(self) -> Self {
        let slope = 1.0 / Float::sqrt((1.0 - self.re) * (1.0 + self.re));
        self.chain(asin_f64(self.re), slope)
    }
    fn acos(self) -> Self {
        Elementary::acos(self)
    }
    fn atan(self) -> Self {
        Elementary::atan(self)
    }
    fn atan2(self, x: Self) -> Self {
        Elementary::atan2(self, x)
    }
    fn sin_cos(self) -> (Self, Self) {
        Elementary::sin_cos(self)
    }
    fn exp_m1(self) -> Self {
        Elementary::exp(self) - Dual::one()
    }
    fn ln_1p(self) -> Self {
        Elementary::ln(Dual::one() + self)
    }
    fn sinh(self) -> Self {
        let e = Elementary::exp(self);
        (e - Dual::one() / e) * Dual::constant(0.5)
    }
    fn cosh(self) -> Self {
        let e = Elementary::exp(self);
        (e + Dual::one() / e) * Dual::constant(0.5)
    }
    fn tanh(self) -> Self {
        Elementary::tanh(self)
    }
    fn asinh(self) -> Self {
        let s = Float::sqrt(self * self + Dual::one());
        Elementary::ln(Float::abs(self) + s).copysign(self)
    }
    fn acosh(self) -> Self {
        Elementary::ln(self + Float::sqrt(self * self - Dual::one()))
    }
    fn atanh(self) -> Self {
        Elementary::ln((Dual::one() + self) / (Dual::one() - self)) * Dual::constant(0.5)
    }
    fn integer_decode(self) -> (u64, i16, i8) {
        self.re.integer_decode()
    }
}

impl FloatConst for Dual {
    constants!(FloatConst: E, FRAC_1_PI, FRAC_1_SQRT_2, FRAC_2_PI, FRAC_2_SQRT_PI, FRAC_PI_2,
        FRAC_PI_3, FRAC_PI_4, FRAC_PI_6, FRAC_PI_8, LN_10, LN_2, LOG10_E, LOG2_E, PI, SQRT_2,
        TAU, LOG10_2, LOG2_10);
}

impl Real for Dual {
    fn lit(value: f64) -> Self {
        Dual::constant(value)
    }
    fn as_f64(self) -> f64 {
        self.re
    }
    /// Piecewise constant: derivative 0 (the default would return `x` itself at 0).
    fn sign(self) -> Self {
        Dual::constant(<f64 as Real>::sign(self.re))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::functions::sig;

    /// `f′(x)` by a dual number and by a central difference.
    fn check(f: impl Fn(Dual) -> Dual, x: f64) {
        let ad = f(Dual::variable(x)).du;
        let h = 1e-6 * x.abs().max(1.0);
        let fd = (f(Dual::constant(x + h)).re - f(Dual::constant(x - h)).re) / (2.0 * h);
        assert!(
            (ad - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
            "{ad} vs {fd} at {x}"
        );
    }

    #[test]
    fn derivatives_match_central_differences() {
        for x in [-1.7, -0.4, 0.3, 0.9, 2.5] {
            check(|v| math::sin(v) * math::cos(v * v), x);
            check(|v| math::tanh(v) / (Dual::lit(2.0) + math::exp(v)), x);
            check(|v| math::atan2(v, Dual::lit(0.7)) + math::atan(v), x);
            check(|v| sig(v, Dual::lit(0.5)), x);
            check(|v| Float::powi(v, 3) - Float::sqrt(v * v + Dual::one()), x);
            check(
                |v| Float::asin(v / Dual::lit(3.0)) + Float::sinh(v) + Float::cbrt(v),
                x,
            );
            check(|v| math::powf(Dual::lit(2.0), v) + math::ln(v * v), x);
        }
        // Branches take the piece the point is on; piecewise constants have slope 0.
        assert_eq!(Float::abs(Dual::variable(-2.0)).du, -1.0);
        assert_eq!(Real::sign(Dual::variable(0.0)).du, 0.0);
        assert_eq!(Float::max(Dual::variable(1.0), Dual::constant(0.0)).du, 1.0);
    }
}
