//! Continuous Lyapunov equations, in both conventions named explicitly (spec §D):
//!
//! * [`LyapunovConvention::TransposeFirst`]: `Aᵀ P + P A = −Q` (stability of `x' = A x` with
//!   `V = xᵀ P x`; seed 000 (22) uses this form for its certificate P1);
//! * [`LyapunovConvention::TransposeLast`]: `A P + P Aᵀ = −Q` (controllability Gramian form).
//!
//! Solved for symmetric P by vectorizing its `n(n+1)/2` unknowns and Gaussian elimination with
//! partial pivoting, n ≤ 10. The equation is singular when two eigenvalues of A sum to zero.
//!
//! ```
//! use slidemode_core::analysis::lyapunov::{solve_lyapunov, LyapunovConvention};
//! use slidemode_core::analysis::matrix::Matrix;
//! let a = Matrix::from_rows(2, 2, &[-1.0, 0.0, 0.0, -2.0]).unwrap();
//! let q = Matrix::identity(2).unwrap();
//! let p = solve_lyapunov(&a, &q, LyapunovConvention::TransposeFirst).unwrap();
//! assert!((p[(0, 0)] - 0.5).abs() < 1e-14 && (p[(1, 1)] - 0.25).abs() < 1e-14);
//! ```

use num_traits::Float;

use crate::analysis::matrix::{real_solve, Matrix};

/// Largest state dimension of the analysis solvers.
pub const MAX_STATES: usize = 10;
const MAX_UNKNOWNS: usize = MAX_STATES * (MAX_STATES + 1) / 2;

/// Which Lyapunov equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LyapunovConvention {
    /// `Aᵀ P + P A = −Q`.
    TransposeFirst,
    /// `A P + P Aᵀ = −Q`.
    TransposeLast,
}

/// Why an analysis solver refused its input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnalysisError {
    /// A matrix is not square, or the dimensions disagree.
    DimensionMismatch,
    /// More than [`MAX_STATES`] states.
    TooLarge,
    /// A matrix has a NaN or infinite entry.
    NotFinite,
    /// Q (or R) is not symmetric.
    NotSymmetric,
    /// The equation has no unique solution (eigenvalues of A summing to zero).
    Singular,
    /// The eigenvalue iteration did not converge.
    NoConvergence,
}

impl core::fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            AnalysisError::DimensionMismatch => {
                "matrix dimensions disagree (A, Q, R must be n x n)"
            }
            AnalysisError::TooLarge => "more than 10 states",
            AnalysisError::NotFinite => "a matrix entry is not finite",
            AnalysisError::NotSymmetric => "Q and R must be symmetric",
            AnalysisError::Singular => "no unique solution: two eigenvalues of A sum to zero",
            AnalysisError::NoConvergence => "the eigenvalue iteration did not converge",
        })
    }
}

pub(crate) fn is_symmetric(m: &Matrix) -> bool {
    let scale = m.max_abs().max(1e-300);
    (0..m.rows()).all(|i| (0..i).all(|j| Float::abs(m[(i, j)] - m[(j, i)]) <= 1e-12 * scale))
}

pub(crate) fn check_square(a: &Matrix, others: &[&Matrix]) -> Result<usize, AnalysisError> {
    let n = a.rows();
    if a.cols() != n || others.iter().any(|m| m.rows() != n || m.cols() != n) {
        return Err(AnalysisError::DimensionMismatch);
    }
    if n > MAX_STATES {
        return Err(AnalysisError::TooLarge);
    }
    if !a.is_finite() || others.iter().any(|m| !m.is_finite()) {
        return Err(AnalysisError::NotFinite);
    }
    Ok(n)
}

fn unknown(i: usize, j: usize, n: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    // Row-wise upper triangle: rows 0..i hold n + (n−1) + … entries.
    i * n - i * (i.saturating_sub(1)) / 2 - if i > 0 { i } else { 0 } + j
}

/// Solves the Lyapunov equation of `convention` for symmetric P (Q symmetric, n ≤ 10).
pub fn solve_lyapunov(
    a: &Matrix,
    q: &Matrix,
    convention: LyapunovConvention,
) -> Result<Matrix, AnalysisError> {
    let n = check_square(a, &[q])?;
    if !is_symmetric(q) {
        return Err(AnalysisError::NotSymmetric);
    }
    // TransposeLast is TransposeFirst with Aᵀ in place of A.
    let a = match convention {
        LyapunovConvention::TransposeFirst => *a,
        LyapunovConvention::TransposeLast => a.transpose(),
    };
    let m = n * (n + 1) / 2;
    let mut coeff = [0.0; MAX_UNKNOWNS * MAX_UNKNOWNS];
    let mut rhs = [0.0; MAX_UNKNOWNS];
    let mut row = 0;
    for i in 0..n {
        for j in i..n {
            // (Aᵀ P + P A)_ij = Σ_k A_ki P_kj + Σ_k P_ik A_kj.
            for k in 0..n {
                coeff[row * m + unknown(k, j, n)] += a[(k, i)];
                coeff[row * m + unknown(i, k, n)] += a[(k, j)];
            }
            rhs[row] = -q[(i, j)];
            row += 1;
        }
    }
    if !real_solve(&mut coeff[..m * m], &mut rhs[..m], m) {
        return Err(AnalysisError::Singular);
    }
    let mut p = Matrix::zeros(n, n).ok_or(AnalysisError::TooLarge)?;
    for i in 0..n {
        for j in 0..n {
            p[(i, j)] = rhs[unknown(i, j, n)];
        }
    }
    Ok(p)
}

/// Largest entry of `Aᵀ P + P A + Q` (or `A P + P Aᵀ + Q`).
pub fn lyapunov_residual(
    a: &Matrix,
    p: &Matrix,
    q: &Matrix,
    convention: LyapunovConvention,
) -> f64 {
    let a = match convention {
        LyapunovConvention::TransposeFirst => *a,
        LyapunovConvention::TransposeLast => a.transpose(),
    };
    a.transpose()
        .mul(p)
        .add_scaled(1.0, &p.mul(&a))
        .add_scaled(1.0, q)
        .max_abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_indexing_is_a_bijection() {
        for n in 1..=MAX_STATES {
            let mut seen = [false; MAX_UNKNOWNS];
            for i in 0..n {
                for j in i..n {
                    let u = unknown(i, j, n);
                    assert!(u < n * (n + 1) / 2 && !seen[u]);
                    seen[u] = true;
                    assert_eq!(u, unknown(j, i, n));
                }
            }
        }
    }

    #[test]
    fn hand_derived_2x2() {
        // A = [[0, 1], [−2, −3]], Q = I: Aᵀ P + P A = −I gives P = [[5/4, 1/4], [1/4, 1/4]].
        let a = Matrix::from_rows(2, 2, &[0.0, 1.0, -2.0, -3.0]).unwrap();
        let q = Matrix::identity(2).unwrap();
        let p = solve_lyapunov(&a, &q, LyapunovConvention::TransposeFirst).unwrap();
        for (got, want) in [
            (p[(0, 0)], 1.25),
            (p[(0, 1)], 0.25),
            (p[(1, 0)], 0.25),
            (p[(1, 1)], 0.25),
        ] {
            assert!((got - want).abs() < 1e-14, "{p:?}");
        }
        // The other convention: A P + P Aᵀ = −I gives P = [[1/3, −1/4]... check by residual.
        let p2 = solve_lyapunov(&a, &q, LyapunovConvention::TransposeLast).unwrap();
        assert!(lyapunov_residual(&a, &p2, &q, LyapunovConvention::TransposeLast) < 1e-14);
        assert!(lyapunov_residual(&a, &p2, &q, LyapunovConvention::TransposeFirst) > 0.1);
    }

    #[test]
    fn refuses_bad_input() {
        let a = Matrix::from_rows(2, 2, &[1.0, 0.0, 0.0, -1.0]).unwrap(); // λ1 + λ2 = 0
        let q = Matrix::identity(2).unwrap();
        assert_eq!(
            solve_lyapunov(&a, &q, LyapunovConvention::TransposeFirst),
            Err(AnalysisError::Singular)
        );
        let q_bad = Matrix::from_rows(2, 2, &[1.0, 2.0, 0.0, 1.0]).unwrap();
        let a_ok = Matrix::from_rows(2, 2, &[-1.0, 0.0, 0.0, -2.0]).unwrap();
        assert_eq!(
            solve_lyapunov(&a_ok, &q_bad, LyapunovConvention::TransposeFirst),
            Err(AnalysisError::NotSymmetric)
        );
        let q3 = Matrix::identity(3).unwrap();
        assert_eq!(
            solve_lyapunov(&a_ok, &q3, LyapunovConvention::TransposeFirst),
            Err(AnalysisError::DimensionMismatch)
        );
    }
}
