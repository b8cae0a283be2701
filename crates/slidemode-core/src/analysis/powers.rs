//! Integer powers and factorials for the chain of integrators' discretizations (the Kalman
//! filter's transition and noise, the exact form's Taylor terms, the Savitzky–Golay weights).
//!
//! By repeated multiplication, in a fixed order: small integers come out exact, and every target
//! gives the same bits (no platform `powi`).

/// `x^k` by `k` multiplications from 1.
pub fn powi(x: f64, k: usize) -> f64 {
    (0..k).fold(1.0, |a, _| a * x)
}

/// `k!` (exact up to `k = 22`).
pub fn factorial(k: usize) -> f64 {
    (1..=k).fold(1.0, |a, v| a * v as f64)
}

/// `x^k / k!`, the k-th Taylor term of `exp(x)` (the chain's transition `e^{A h}` has `h^k / k!`
/// on its k-th superdiagonal).
pub fn taylor_term(x: f64, k: usize) -> f64 {
    powi(x, k) / factorial(k)
}

/// `j! / (j − i)!` (0 when `i > j`): the coefficient of `d^i/du^i u^j = j!/(j−i)! u^(j−i)`.
pub fn falling_factorial(j: usize, i: usize) -> f64 {
    if i > j {
        return 0.0;
    }
    ((j - i + 1)..=j).fold(1.0, |a, v| a * v as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_integers_are_exact() {
        assert_eq!(powi(3.0, 4), 81.0);
        assert_eq!(powi(2.5, 0), 1.0);
        assert_eq!(factorial(0), 1.0);
        assert_eq!(factorial(7), 5040.0);
        assert_eq!(taylor_term(2.0, 3), 8.0 / 6.0);
        assert_eq!(falling_factorial(5, 2), 20.0);
        assert_eq!(falling_factorial(2, 3), 0.0);
        assert_eq!(falling_factorial(4, 0), 1.0);
    }
}
