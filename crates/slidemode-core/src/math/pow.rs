//! `powf` of `f64`: `x^y = e^(y·ln x)` with `ln x` as a double-double ([`ln_dd`], about
//! 2^-66 relative, table-driven), the product `y·ln x` as `t_hi + t_lo` with `y` and the high
//! part of `ln x` cut to 26 bits by their bits (so `t_hi` is their exact product and no
//! Veltkamp split can overflow; wherever the result is finite `y·ln x` is then within about
//! 2^-56 absolute, 1/8 ulp of the result), and `e^·` of the double-double ([`exp_dd`]),
//! rounded once. Four exponents take an exact IEEE operation instead, correctly rounded and
//! C99's special values included: `x^1 = x`, `x^2 = x·x`, `x^-1 = 1/x`, `x^½ = √x` (but
//! `(−0)^½ = +0`, `(−inf)^½ = +inf`). Negative `x` takes integer `y` only (the sign from `y`'s
//! parity). The special values are C99's (Annex F.9.4.4): `x^±0 = 1` (NaN too), `1^y = 1`,
//! `(−1)^±inf = 1`, `0^y` and `inf^y` by `y`'s sign and parity, `x^±inf` by `|x|` against 1.

use super::atan::sqrt;
use super::exp::{exp_dd, OVERFLOW, UNDERFLOW};
use super::log::ln_dd;

/// `(is an integer, is an odd integer)` for finite `y`.
fn integer_parity(y: f64) -> (bool, bool) {
    let a = y.abs();
    if a >= 9_007_199_254_740_992.0 {
        return (true, false); // ≥ 2^53: even
    }
    if a >= 4_503_599_627_370_496.0 {
        return (true, y.to_bits() & 1 == 1); // [2^52, 2^53): the last bit is the units
    }
    let r = (a + 4_503_599_627_370_496.0) - 4_503_599_627_370_496.0; // nearest integer
    (r == a, r == a && (r as u64) & 1 == 1)
}

/// `x^y`.
pub fn powf(x: f64, y: f64) -> f64 {
    let (ix, iy) = (x.to_bits(), y.to_bits());
    if iy << 12 == 0 {
        // y = ±2^e, ±0 or ±inf: the exponents of one correctly rounded operation first (x·x
        // and 1/x give C99's signed zeros and infinities as they are).
        if y == 1.0 {
            return x;
        }
        if y == 2.0 {
            return x * x;
        }
        if y == -1.0 {
            return 1.0 / x;
        }
        if y == 0.5 {
            return if x == 0.0 {
                0.0
            } else if x == f64::NEG_INFINITY {
                f64::INFINITY
            } else {
                sqrt(x)
            };
        }
    }
    let mut negative_result = false;
    // Unless x is positive and finite (subnormal too) and y finite: the special values.
    if ix.wrapping_sub(1) >= 0x7ff0_0000_0000_0000 - 1 || iy << 1 >= 0xffe0_0000_0000_0000 {
        if y == 0.0 || x == 1.0 {
            return 1.0; // NaN too
        }
        if x.is_nan() || y.is_nan() {
            return x + y;
        }
        let ax = x.abs();
        if y.is_infinite() {
            return if ax == 1.0 {
                1.0
            } else if (ax > 1.0) == (y > 0.0) {
                f64::INFINITY
            } else {
                0.0
            };
        }
        let (integer, odd) = integer_parity(y);
        negative_result = x.is_sign_negative() && odd;
        if ax == 0.0 || ax.is_infinite() {
            // 0^y = +inf for y < 0, +0 for y > 0 (signed for odd y); inf^y the reciprocal.
            let big = (ax == 0.0) == (y < 0.0);
            let v = if big { f64::INFINITY } else { 0.0 };
            return if negative_result { -v } else { v };
        }
        if !integer {
            return f64::NAN; // x < 0
        }
    }
    let signed = |v: f64| if negative_result { -v } else { v };
    let (lh, ll) = ln_dd(x.abs());
    // y·(lh + ll) = th + tl: y and lh cut to 26 bits by their bits (th exact), the rest
    // rounded, |tl| ≤ 2^-25·|th| about (x = 1 and y = 0 give 0 without overflow).
    let yhi = f64::from_bits(iy & (u64::MAX << 27));
    let lhi = f64::from_bits(lh.to_bits() & (u64::MAX << 27));
    let th = yhi * lhi;
    if th > OVERFLOW + 1.0 {
        return signed(f64::INFINITY);
    }
    if th < UNDERFLOW - 1.0 {
        return signed(0.0);
    }
    // Near the thresholds `exp_dd`'s scaling overflows or underflows as the true value does.
    let tl = (y - yhi) * lhi + y * ((lh - lhi) + ll);
    signed(exp_dd(th, tl))
}
