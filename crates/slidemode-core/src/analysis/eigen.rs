//! Eigenvalues and eigenvectors of a small real nonsymmetric matrix, without allocation:
//! Householder reduction to Hessenberg form, the Francis double-shift QR iteration for the
//! eigenvalues, and complex inverse iteration on the original matrix for each eigenvector.

use num_traits::Float;

use crate::analysis::matrix::{complex_solve, Complex, ComplexMatrix, Matrix, MAX_DIM};

/// Why an eigen-decomposition failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EigenError {
    /// Not square, or non-finite entries.
    InvalidMatrix,
    /// The QR iteration did not converge within 30 iterations per eigenvalue.
    NoConvergence,
}

/// Reduces `a` to upper Hessenberg form by Householder similarity transformations.
fn hessenberg(a: &mut Matrix) {
    let n = a.rows();
    for k in 0..n.saturating_sub(2) {
        let mut norm = 0.0;
        for i in k + 1..n {
            norm += a[(i, k)] * a[(i, k)];
        }
        let norm = Float::sqrt(norm);
        if norm == 0.0 {
            continue;
        }
        let alpha = if a[(k + 1, k)] > 0.0 { -norm } else { norm };
        let mut v = [0.0; MAX_DIM];
        for i in k + 1..n {
            v[i] = a[(i, k)];
        }
        v[k + 1] -= alpha;
        let vnorm2: f64 = (k + 1..n).map(|i| v[i] * v[i]).sum();
        if vnorm2 == 0.0 {
            continue;
        }
        // A ← (I − 2vvᵀ/vᵀv) A (I − 2vvᵀ/vᵀv)
        for j in 0..n {
            let dot: f64 = (k + 1..n).map(|i| v[i] * a[(i, j)]).sum();
            let f = 2.0 * dot / vnorm2;
            for i in k + 1..n {
                a[(i, j)] -= f * v[i];
            }
        }
        for i in 0..n {
            let dot: f64 = (k + 1..n).map(|j| a[(i, j)] * v[j]).sum();
            let f = 2.0 * dot / vnorm2;
            for j in k + 1..n {
                a[(i, j)] -= f * v[j];
            }
        }
    }
}

fn sign_of(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        Float::abs(a)
    } else {
        -Float::abs(a)
    }
}

/// All eigenvalues of the square matrix `a` (complex pairs adjacent, the conjugate with the
/// positive imaginary part second), into `out[..n]`.
pub fn eigenvalues(a: &Matrix, out: &mut [Complex]) -> Result<usize, EigenError> {
    let n = a.rows();
    if n != a.cols() || !a.is_finite() || out.len() < n {
        return Err(EigenError::InvalidMatrix);
    }
    let mut h = *a;
    hessenberg(&mut h);
    let mut anorm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            anorm += Float::abs(h[(i, j)]);
        }
    }
    let mut nn = n as isize - 1;
    let mut t = 0.0;
    while nn >= 0 {
        let mut its = 0;
        loop {
            let nu = nn as usize;
            // Find a negligible subdiagonal element.
            let mut l = nu;
            while l >= 1 {
                let mut s = Float::abs(h[(l - 1, l - 1)]) + Float::abs(h[(l, l)]);
                if s == 0.0 {
                    s = anorm;
                }
                if Float::abs(h[(l, l - 1)]) + s == s {
                    h[(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let x = h[(nu, nu)];
            if l == nu {
                out[nu] = Complex::new(x + t, 0.0);
                nn -= 1;
                break;
            }
            let y = h[(nu - 1, nu - 1)];
            let w = h[(nu, nu - 1)] * h[(nu - 1, nu)];
            if l == nu - 1 {
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = Float::sqrt(Float::abs(q));
                let x = x + t;
                if q >= 0.0 {
                    let z = p + sign_of(z, p);
                    out[nu - 1] = Complex::new(x + z, 0.0);
                    out[nu] = Complex::new(if z != 0.0 { x - w / z } else { x + z }, 0.0);
                } else {
                    out[nu - 1] = Complex::new(x + p, -z);
                    out[nu] = Complex::new(x + p, z);
                }
                nn -= 2;
                break;
            }
            if its == 30 {
                return Err(EigenError::NoConvergence);
            }
            let (mut x, mut y, mut w) = (x, y, w);
            if its == 10 || its == 20 {
                // Exceptional shift.
                t += x;
                for i in 0..=nu {
                    h[(i, i)] -= x;
                }
                let s = Float::abs(h[(nu, nu - 1)]) + Float::abs(h[(nu - 1, nu - 2)]);
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // Two consecutive small subdiagonal elements.
            let mut m = nu - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = h[(m, m)];
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - w) / h[(m + 1, m)] + h[(m, m + 1)];
                q = h[(m + 1, m + 1)] - z - rr - ss;
                r = h[(m + 2, m + 1)];
                let s = Float::abs(p) + Float::abs(q) + Float::abs(r);
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = Float::abs(h[(m, m - 1)]) * (Float::abs(q) + Float::abs(r));
                let v = Float::abs(p)
                    * (Float::abs(h[(m - 1, m - 1)])
                        + Float::abs(z)
                        + Float::abs(h[(m + 1, m + 1)]));
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=nu {
                h[(i, i - 2)] = 0.0;
                if i != m + 2 {
                    h[(i, i - 3)] = 0.0;
                }
            }
            // Double QR step on rows l..=nu and columns m..=nu.
            let mut k = m;
            while k < nu {
                if k != m {
                    p = h[(k, k - 1)];
                    q = h[(k + 1, k - 1)];
                    r = if k != nu - 1 { h[(k + 2, k - 1)] } else { 0.0 };
                    x = Float::abs(p) + Float::abs(q) + Float::abs(r);
                    if x != 0.0 {
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                }
                let s = sign_of(Float::sqrt(p * p + q * q + r * r), p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            h[(k, k - 1)] = -h[(k, k - 1)];
                        }
                    } else {
                        h[(k, k - 1)] = -s * x;
                    }
                    p += s;
                    x = p / s;
                    y = q / s;
                    let z = r / s;
                    q /= p;
                    r /= p;
                    for j in k..=nu {
                        let mut pp = h[(k, j)] + q * h[(k + 1, j)];
                        if k != nu - 1 {
                            pp += r * h[(k + 2, j)];
                            h[(k + 2, j)] -= pp * z;
                        }
                        h[(k + 1, j)] -= pp * y;
                        h[(k, j)] -= pp * x;
                    }
                    let mmin = if nu < k + 3 { nu } else { k + 3 };
                    for i in l..=mmin {
                        let mut pp = x * h[(i, k)] + y * h[(i, k + 1)];
                        if k != nu - 1 {
                            pp += z * h[(i, k + 2)];
                            h[(i, k + 2)] -= pp * r;
                        }
                        h[(i, k + 1)] -= pp * q;
                        h[(i, k)] -= pp;
                    }
                }
                k += 1;
            }
        }
    }
    Ok(n)
}

/// A unit eigenvector of `a` for the eigenvalue `lambda`, by inverse iteration with a tiny
/// shift; `None` when the iteration cannot factor the shifted matrix.
pub fn eigenvector(a: &Matrix, lambda: Complex, out: &mut [Complex]) -> Option<()> {
    let n = a.rows();
    let shift = Complex::new(lambda.re + 1e-10 * (1.0 + lambda.abs()), lambda.im);
    let mut x = ComplexMatrix::zeros(n, 1);
    for i in 0..n {
        // A start vector with no special structure.
        x.set(
            i,
            0,
            Complex::new(1.0 + 0.1 * i as f64, 0.05 * (i % 3) as f64),
        );
    }
    for _ in 0..3 {
        let mut m = ComplexMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let v = Complex::new(a[(i, j)], 0.0);
                m.set(i, j, if i == j { v.sub(shift) } else { v });
            }
        }
        if !complex_solve(&mut m, &mut x) {
            return None;
        }
        let norm = Float::sqrt(
            (0..n)
                .map(|i| x.get(i, 0).abs() * x.get(i, 0).abs())
                .sum::<f64>(),
        );
        if norm == 0.0 || !norm.is_finite() {
            return None;
        }
        for i in 0..n {
            let v = x.get(i, 0);
            x.set(i, 0, Complex::new(v.re / norm, v.im / norm));
        }
    }
    for i in 0..n {
        out[i] = x.get(i, 0);
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_known_matrices() {
        // Companion of (s + 1)(s + 2)(s² + 2s + 5): roots −1, −2, −1 ± 2i.
        // s⁴ + 5s³ + 13s² + 19s + 10.
        let a = Matrix::from_rows(
            4,
            4,
            &[
                0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -10.0, -19.0, -13.0,
                -5.0,
            ],
        )
        .unwrap();
        let mut ev = [Complex::default(); 4];
        eigenvalues(&a, &mut ev).unwrap();
        let mut found = [false; 4];
        let expected = [
            Complex::new(-1.0, 0.0),
            Complex::new(-2.0, 0.0),
            Complex::new(-1.0, 2.0),
            Complex::new(-1.0, -2.0),
        ];
        for e in &ev {
            for (k, x) in expected.iter().enumerate() {
                if e.sub(*x).abs() < 1e-9 {
                    found[k] = true;
                }
            }
        }
        assert!(found.iter().all(|f| *f), "{ev:?}");
        // Eigenvectors satisfy A v = λ v.
        for e in &ev {
            let mut v = [Complex::default(); 4];
            eigenvector(&a, *e, &mut v).unwrap();
            for i in 0..4 {
                let mut av = Complex::default();
                for j in 0..4 {
                    av = av.add(Complex::new(a[(i, j)], 0.0).mul(v[j]));
                }
                assert!(av.sub(e.mul(v[i])).abs() < 1e-8);
            }
        }
    }
}
