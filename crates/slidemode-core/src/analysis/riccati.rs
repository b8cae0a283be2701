//! Continuous algebraic Riccati equations, every real symmetric solution (spec §D):
//!
//! * [`RiccatiForm::Standard`]: `Aᵀ P + P A − P R P + Q = 0`;
//! * [`RiccatiForm::Salgado2014`]: seed 000 (23), `P (A + αI) + (A + αI)ᵀ P + P R P + Q = 0`,
//!   which is the standard form with `A + αI` and `−R`.
//!
//! Method: the Hamiltonian `H = [[A, −R], [−Q, −Aᵀ]]` (2n × 2n). Every n-dimensional invariant
//! subspace spanned by eigenvectors `[X1; X2]` with X1 invertible gives a solution `P = X2 X1⁻¹`;
//! those closed under conjugation give real P, and the symmetric ones that satisfy the equation
//! are reported. With distinct eigenvalues this enumerates every solution; repeated eigenvalues
//! (non-generic) are flagged, since their invariant subspaces are not all spanned by the computed
//! eigenvectors. The stabilizing solution (A − R P Hurwitz) is the one built on the eigenvalues
//! with negative real part. When H has eigenvalues on the imaginary axis there is no stabilizing
//! solution, and in the scalar case no real one at all.
//!
//! ```
//! use slidemode_core::analysis::matrix::Matrix;
//! use slidemode_core::analysis::riccati::{riccati_solutions, RiccatiForm};
//! // Scalar: 2 a p − r p² + q = 0 with a = 1, r = 1, q = 3: p = 1 ± 2.
//! let m = |v: f64| Matrix::from_rows(1, 1, &[v]).unwrap();
//! let mut found = Vec::new();
//! let report = riccati_solutions(&m(1.0), &m(1.0), &m(3.0), RiccatiForm::Standard, |s| found.push((s.p[(0, 0)], s.stabilizing))).unwrap();
//! assert_eq!(report.solutions, 2);
//! found.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
//! assert!((found[0].0 + 1.0).abs() < 1e-12 && !found[0].1);
//! assert!((found[1].0 - 3.0).abs() < 1e-12 && found[1].1); // A − R P = 1 − 3 < 0
//! ```

use num_traits::Float;

use crate::analysis::eigen::{eigenvalues, eigenvector, EigenError};
use crate::analysis::lyapunov::{check_square, is_symmetric, AnalysisError};
use crate::analysis::matrix::{complex_solve, Complex, ComplexMatrix, Matrix, MAX_DIM};

/// Which Riccati equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RiccatiForm {
    /// `Aᵀ P + P A − P R P + Q = 0`.
    Standard,
    /// `P (A + αI) + (A + αI)ᵀ P + P R P + Q = 0` (seed 000 (23)).
    Salgado2014 {
        /// The decay rate α.
        alpha: f64,
    },
}

/// One real symmetric solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiccatiSolution {
    /// P.
    pub p: Matrix,
    /// Whether the closed loop of the standard form, `A − R P`, is Hurwitz.
    pub stabilizing: bool,
    /// Largest entry of the equation's left-hand side at P.
    pub residual: f64,
}

/// What the enumeration saw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiccatiReport {
    /// Real symmetric solutions found (each was passed to the callback).
    pub solutions: usize,
    /// Hamiltonian eigenvalues on the imaginary axis.
    pub imaginary_axis_eigenvalues: usize,
    /// Whether the Hamiltonian has repeated eigenvalues (the enumeration may then be incomplete).
    pub repeated_eigenvalues: bool,
}

/// The left-hand side of the equation in `form`, largest entry.
pub fn riccati_residual(a: &Matrix, r: &Matrix, q: &Matrix, p: &Matrix, form: RiccatiForm) -> f64 {
    let (a, r) = standard(a, r, form);
    a.transpose()
        .mul(p)
        .add_scaled(1.0, &p.mul(&a))
        .add_scaled(-1.0, &p.mul(&r).mul(p))
        .add_scaled(1.0, q)
        .max_abs()
}

fn standard(a: &Matrix, r: &Matrix, form: RiccatiForm) -> (Matrix, Matrix) {
    match form {
        RiccatiForm::Standard => (*a, *r),
        RiccatiForm::Salgado2014 { alpha } => {
            let n = a.rows();
            let mut a2 = *a;
            for i in 0..n {
                a2[(i, i)] += alpha;
            }
            let mut r2 = *r;
            for i in 0..n {
                for j in 0..n {
                    r2[(i, j)] = -r[(i, j)];
                }
            }
            (a2, r2)
        }
    }
}

/// Calls `found` with every real symmetric solution of the equation (R, Q symmetric, n ≤ 10).
pub fn riccati_solutions(
    a: &Matrix,
    r: &Matrix,
    q: &Matrix,
    form: RiccatiForm,
    mut found: impl FnMut(&RiccatiSolution),
) -> Result<RiccatiReport, AnalysisError> {
    let n = check_square(a, &[r, q])?;
    if !is_symmetric(r) || !is_symmetric(q) {
        return Err(AnalysisError::NotSymmetric);
    }
    if let RiccatiForm::Salgado2014 { alpha } = form {
        if !alpha.is_finite() {
            return Err(AnalysisError::NotFinite);
        }
    }
    let (sa, sr) = standard(a, r, form);
    let mut h = Matrix::zeros(2 * n, 2 * n).ok_or(AnalysisError::TooLarge)?;
    for i in 0..n {
        for j in 0..n {
            h[(i, j)] = sa[(i, j)];
            h[(i, j + n)] = -sr[(i, j)];
            h[(i + n, j)] = -q[(i, j)];
            h[(i + n, j + n)] = -sa[(j, i)];
        }
    }
    let mut ev = [Complex::default(); MAX_DIM];
    eigenvalues(&h, &mut ev).map_err(|e| match e {
        EigenError::NoConvergence => AnalysisError::NoConvergence,
        EigenError::InvalidMatrix => AnalysisError::NotFinite,
    })?;
    let m = 2 * n;
    let scale = 1.0 + h.max_abs();
    let imaginary_axis_eigenvalues = ev[..m]
        .iter()
        .filter(|l| Float::abs(l.re) <= 1e-9 * scale)
        .count();
    let mut repeated_eigenvalues = false;
    for i in 0..m {
        for j in 0..i {
            if ev[i].sub(ev[j]).abs() <= 1e-8 * scale {
                repeated_eigenvalues = true;
            }
        }
    }
    let mut vectors = [[Complex::default(); MAX_DIM]; MAX_DIM];
    let mut has_vector = [false; MAX_DIM];
    for k in 0..m {
        has_vector[k] = eigenvector(&h, ev[k], &mut vectors[k]).is_some();
    }
    // The conjugate partner of each eigenvalue (itself when real).
    let mut partner = [usize::MAX; MAX_DIM];
    for k in 0..m {
        if Float::abs(ev[k].im) <= 1e-12 * scale {
            partner[k] = k;
        } else {
            partner[k] = (0..m)
                .filter(|&j| j != k)
                .min_by(|&x, &y| {
                    let dx = ev[x].sub(ev[k].conj()).abs();
                    let dy = ev[y].sub(ev[k].conj()).abs();
                    dx.partial_cmp(&dy).unwrap_or(core::cmp::Ordering::Equal)
                })
                .unwrap_or(k);
        }
    }
    let mut solutions = 0;
    let tol = 1e-8 * (1.0 + sa.max_abs() + sr.max_abs() + q.max_abs());
    // Every subset of n of the 2n eigenvalues, as a bitmask.
    for mask in 0u32..(1u32 << m) {
        if mask.count_ones() as usize != n {
            continue;
        }
        let selected = |k: usize| mask & (1 << k) != 0;
        if (0..m).any(|k| selected(k) && (!has_vector[k] || !selected(partner[k]))) {
            continue;
        }
        // X1ᵀ Pᵀ = X2ᵀ with X1, X2 the top and bottom halves of the selected vectors.
        let mut x1t = ComplexMatrix::zeros(n, n);
        let mut x2t = ComplexMatrix::zeros(n, n);
        for (col, k) in (0..m).filter(|&k| selected(k)).enumerate() {
            for i in 0..n {
                x1t.set(col, i, vectors[k][i]);
                x2t.set(col, i, vectors[k][i + n]);
            }
        }
        if !complex_solve(&mut x1t, &mut x2t) {
            continue;
        }
        let mut p = Matrix::zeros(n, n).ok_or(AnalysisError::TooLarge)?;
        let mut imaginary = 0.0_f64;
        for i in 0..n {
            for j in 0..n {
                let v = x2t.get(j, i); // (Pᵀ)_ji = P_ij
                p[(i, j)] = v.re;
                imaginary = imaginary.max(Float::abs(v.im));
            }
        }
        let size = 1.0 + p.max_abs();
        if imaginary > 1e-8 * size || !p.is_finite() {
            continue;
        }
        let symmetric =
            (0..n).all(|i| (0..i).all(|j| Float::abs(p[(i, j)] - p[(j, i)]) <= 1e-8 * size));
        if !symmetric {
            continue;
        }
        // Symmetrize the rounding away.
        for i in 0..n {
            for j in 0..i {
                let v = 0.5 * (p[(i, j)] + p[(j, i)]);
                p[(i, j)] = v;
                p[(j, i)] = v;
            }
        }
        let residual = riccati_residual(a, r, q, &p, form);
        if residual > tol * size * size {
            continue;
        }
        let stabilizing = (0..m)
            .filter(|&k| selected(k))
            .all(|k| ev[k].re < -1e-9 * scale);
        found(&RiccatiSolution {
            p,
            stabilizing,
            residual,
        });
        solutions += 1;
    }
    Ok(RiccatiReport {
        solutions,
        imaginary_axis_eigenvalues,
        repeated_eigenvalues,
    })
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::vec::Vec;

    use super::*;

    fn m(rows: usize, v: &[f64]) -> Matrix {
        Matrix::from_rows(rows, v.len() / rows, v).unwrap()
    }

    #[test]
    fn no_real_solution_with_imaginary_axis_eigenvalues() {
        // 2 a p − r p² + q = 0 with a = 0, r = 1, q = −1: p² = −1. H = [[0, −1], [1, 0]]: ±i.
        let report = riccati_solutions(
            &m(1, &[0.0]),
            &m(1, &[1.0]),
            &m(1, &[-1.0]),
            RiccatiForm::Standard,
            |_| panic!("no real solution exists"),
        )
        .unwrap();
        assert_eq!(report.solutions, 0);
        assert_eq!(report.imaginary_axis_eigenvalues, 2);
    }

    #[test]
    fn diagonal_2x2_has_four_solutions() {
        // Decoupled scalars: a = (1, −2), r = (1, 1), q = (3, 5): p_i = a_i ± sqrt(a_i² + q_i).
        let a = m(2, &[1.0, 0.0, 0.0, -2.0]);
        let r = m(2, &[1.0, 0.0, 0.0, 1.0]);
        let q = m(2, &[3.0, 0.0, 0.0, 5.0]);
        let mut found = Vec::new();
        let report =
            riccati_solutions(&a, &r, &q, RiccatiForm::Standard, |s| found.push(*s)).unwrap();
        assert_eq!(report.solutions, 4);
        let stabilizing: Vec<_> = found.iter().filter(|s| s.stabilizing).collect();
        assert_eq!(stabilizing.len(), 1);
        let p = stabilizing[0].p;
        assert!(
            (p[(0, 0)] - 3.0).abs() < 1e-10
                && (p[(1, 1)] - 1.0).abs() < 1e-10
                && p[(0, 1)].abs() < 1e-10
        );
        assert!(found.iter().all(|s| s.residual < 1e-10));
    }

    #[test]
    fn salgado_form_is_the_standard_form_shifted() {
        // Scalar: 2 (a + α) p + r p² + q = 0 with a = −3, α = 1, r = 1, q = 1: p² − 4p + 1 = 0.
        let mut found = Vec::new();
        riccati_solutions(
            &m(1, &[-3.0]),
            &m(1, &[1.0]),
            &m(1, &[1.0]),
            RiccatiForm::Salgado2014 { alpha: 1.0 },
            |s| found.push(s.p[(0, 0)]),
        )
        .unwrap();
        found.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(found.len(), 2);
        assert!((found[0] - (2.0 - 3.0_f64.sqrt())).abs() < 1e-12);
        assert!((found[1] - (2.0 + 3.0_f64.sqrt())).abs() < 1e-12);
    }
}
