//! Double-double arithmetic: a value as an unevaluated sum `hi + lo` of two `f64` with
//! `|lo| ≤ ulp(hi)/2`, about 106 bits. Error-free transformations (Knuth's two-sum, Dekker's
//! product with Veltkamp's split) need no FMA, so they give the same bits on every target.

/// `a + b = s + e` exactly.
#[inline(always)]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a + b = s + e` exactly, for `|a| ≥ |b|` (or `a = 0`).
#[inline(always)]
pub(crate) fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// `a = hi + lo` with `hi` on 26 bits (Veltkamp); `|a| < 2^995`.
#[inline(always)]
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a; // 2^27 + 1
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a · b = p + e` exactly (Dekker), for products far from overflow and underflow.
#[inline(always)]
pub(crate) fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

/// `(ah + al) / (bh + bl)`: the quotient of the highs and one correction.
#[inline(always)]
pub(crate) fn div(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let q = a.0 / b.0;
    let (p, e) = two_prod(q, b.0);
    let r = (((a.0 - p) - e) + a.1) - q * b.1;
    fast_two_sum(q, r / b.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transformations_are_exact() {
        let (s, e) = two_sum(1.0, 1e-20);
        assert_eq!((s, e), (1.0, 1e-20));
        let x = 1.0 + f64::EPSILON;
        let (p, e) = two_prod(x, x);
        // (1 + ε)² = 1 + 2ε + ε²: the product rounds ε² away, the error term keeps it.
        assert_eq!(p, 1.0 + 2.0 * f64::EPSILON);
        assert_eq!(e, f64::EPSILON * f64::EPSILON);
        let q = div((1.0, 0.0), (3.0, 0.0));
        assert_eq!(q.0, 1.0 / 3.0);
        // 1/3 − hi is about 1.85e-17.
        assert!((q.1 - 1.850_371_707_708_594e-17).abs() < 1e-32);
    }
}
