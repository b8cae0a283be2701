//! C10, the projection of an adaptive law onto a box, seed 004 (11)–(12), (31).
//!
//! `Proj(θ, τ) = 0` when θ sits at `θ_max` with `τ > 0` or at `θ_min` with `τ < 0`, else `τ`.
//! With an explicit Euler step the estimate is also clipped to `[θ_min, θ_max]`, so it never
//! leaves the box ([`projected_step`]).
//!
//! ```
//! use slidemode_core::controllers::projection::{project, projected_step};
//! assert_eq!(project(2.0_f64, 5.0, 0.0, 2.0), 0.0);
//! assert_eq!(project(2.0_f64, -5.0, 0.0, 2.0), -5.0);
//! assert_eq!(projected_step(1.9_f64, 5.0, 0.1, 0.0, 2.0), 2.0);
//! ```

use crate::Real;

/// `Proj(θ, τ)` for the box `[min, max]`.
pub fn project<T: Real>(theta: T, rate: T, min: T, max: T) -> T {
    if (theta >= max && rate > T::zero()) || (theta <= min && rate < T::zero()) {
        T::zero()
    } else {
        rate
    }
}

/// `θ⁺ = clip(θ + h Proj(θ, τ), min, max)`.
pub fn projected_step<T: Real>(theta: T, rate: T, h: T, min: T, max: T) -> T {
    (theta + h * project(theta, rate, min, max))
        .max(min)
        .min(max)
}

/// The componentwise [`projected_step`] of a parameter vector.
pub fn projected_step_vector<T: Real, const N: usize>(
    theta: &mut [T; N],
    rate: &[T; N],
    h: T,
    min: &[T; N],
    max: &[T; N],
) {
    for i in 0..N {
        theta[i] = projected_step(theta[i], rate[i], h, min[i], max[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stays_in_the_box_under_any_rates() {
        let (min, max) = ([0.1_f64, -1.0, 5.0], [2.0, 1.0, 50.0]);
        let mut theta = [1.0, 0.0, 20.0];
        let mut seed = 12345u64;
        for _ in 0..10_000 {
            let mut rate = [0.0; 3];
            for r in &mut rate {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
                *r = ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e4;
            }
            projected_step_vector(&mut theta, &rate, 1e-3, &min, &max);
            for i in 0..3 {
                assert!(theta[i] >= min[i] && theta[i] <= max[i]);
            }
        }
        // Inside the box the law is untouched.
        assert_eq!(project(1.0, 3.0, 0.0, 2.0), 3.0);
    }
}
