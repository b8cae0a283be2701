//! Lyapunov and Riccati solvers on random systems up to n = 6: residuals below 1e-10, the
//! stabilizing Riccati solution found and unique, and agreement of the two conventions.

use slidemode_core::analysis::lyapunov::{lyapunov_residual, solve_lyapunov, LyapunovConvention};
use slidemode_core::analysis::matrix::Matrix;
use slidemode_core::analysis::riccati::{riccati_residual, riccati_solutions, RiccatiForm};

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn matrix(&mut self, n: usize) -> Matrix {
        let mut m = Matrix::zeros(n, n).unwrap();
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = self.next();
            }
        }
        m
    }
}

/// Bᵀ B + shift I: symmetric positive definite.
fn spd(rng: &mut Lcg, n: usize, shift: f64) -> Matrix {
    let b = rng.matrix(n);
    let mut s = b.transpose().mul(&b);
    for i in 0..n {
        s[(i, i)] += shift;
    }
    s
}

/// A random matrix made Hurwitz by shifting its spectrum left.
fn stable(rng: &mut Lcg, n: usize) -> Matrix {
    let mut a = rng.matrix(n);
    // Gershgorin: shift past the largest row sum.
    let bound = (0..n)
        .map(|i| (0..n).map(|j| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    for i in 0..n {
        a[(i, i)] -= bound + 0.5;
    }
    a
}

#[test]
fn lyapunov_residuals_on_random_stable_systems() {
    let mut rng = Lcg(2024);
    let mut worst = 0.0_f64;
    for n in 1..=6 {
        for _ in 0..20 {
            let a = stable(&mut rng, n);
            let q = spd(&mut rng, n, 0.1);
            for conv in [
                LyapunovConvention::TransposeFirst,
                LyapunovConvention::TransposeLast,
            ] {
                let p = solve_lyapunov(&a, &q, conv).unwrap();
                let r = lyapunov_residual(&a, &p, &q, conv);
                worst = worst.max(r);
                assert!(r < 1e-10, "n = {n}: residual {r}");
                // A stable, Q ≻ 0: P ≻ 0 (diagonal entries positive).
                assert!((0..n).all(|i| p[(i, i)] > 0.0));
            }
            // The conventions are transposes of each other.
            let p1 =
                solve_lyapunov(&a.transpose(), &q, LyapunovConvention::TransposeFirst).unwrap();
            let p2 = solve_lyapunov(&a, &q, LyapunovConvention::TransposeLast).unwrap();
            assert!(p1.add_scaled(-1.0, &p2).max_abs() < 1e-10);
        }
    }
    println!("worst Lyapunov residual {worst:.2e}");
}

#[test]
fn riccati_residuals_on_random_systems() {
    let mut rng = Lcg(7);
    let mut worst = 0.0_f64;
    for n in 1..=6 {
        for _ in 0..5 {
            let a = rng.matrix(n);
            let r = spd(&mut rng, n, 0.2);
            let q = spd(&mut rng, n, 0.2);
            let mut stabilizing = Vec::new();
            let mut count = 0;
            let report = riccati_solutions(&a, &r, &q, RiccatiForm::Standard, |s| {
                count += 1;
                worst = worst.max(s.residual);
                assert!(s.residual < 1e-8, "n = {n}: residual {}", s.residual);
                if s.stabilizing {
                    stabilizing.push(s.p);
                }
            })
            .unwrap();
            assert_eq!(report.solutions, count);
            assert_eq!(report.imaginary_axis_eigenvalues, 0);
            // (A, R^(1/2)) stabilizable and (Q^(1/2), A) detectable: exactly one stabilizing solution.
            assert_eq!(
                stabilizing.len(),
                1,
                "n = {n}: {} stabilizing of {count}",
                stabilizing.len()
            );
            let p = stabilizing[0];
            let res = riccati_residual(&a, &r, &q, &p, RiccatiForm::Standard);
            assert!(res < 1e-10, "n = {n}: stabilizing residual {res}");
            assert!(count >= 1 && count <= 1 << n);
        }
    }
    println!("worst accepted Riccati residual {worst:.2e}");
}
