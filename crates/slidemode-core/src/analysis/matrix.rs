//! A small dense matrix with fixed capacity (no allocation), for the analysis tools.
//!
//! Capacity `MAX_DIM × MAX_DIM` = 20 × 20: a Hamiltonian of a 10-state system.

use core::ops::{Index, IndexMut};

use num_traits::Float;

/// Largest dimension a [`Matrix`] holds.
pub const MAX_DIM: usize = 20;

/// A dense real matrix, row-major, at most [`MAX_DIM`] × [`MAX_DIM`].
#[derive(Clone, Copy, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: [f64; MAX_DIM * MAX_DIM],
}

impl core::fmt::Debug for Matrix {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "[")?;
        for i in 0..self.rows {
            write!(f, "[")?;
            for j in 0..self.cols {
                if j > 0 {
                    write!(f, ", ")?;
                }
                write!(f, "{}", self[(i, j)])?;
            }
            write!(f, "]")?;
        }
        write!(f, "]")
    }
}

impl Matrix {
    /// The `rows × cols` zero matrix; `None` beyond the capacity.
    pub fn zeros(rows: usize, cols: usize) -> Option<Self> {
        (rows <= MAX_DIM && cols <= MAX_DIM).then_some(Matrix {
            rows,
            cols,
            data: [0.0; MAX_DIM * MAX_DIM],
        })
    }

    /// The identity of size n (n ≤ MAX_DIM).
    pub fn identity(n: usize) -> Option<Self> {
        let mut m = Self::zeros(n, n)?;
        for i in 0..n {
            m[(i, i)] = 1.0;
        }
        Some(m)
    }

    /// From row-major values (`values.len() == rows · cols`).
    pub fn from_rows(rows: usize, cols: usize, values: &[f64]) -> Option<Self> {
        if values.len() != rows * cols {
            return None;
        }
        let mut m = Self::zeros(rows, cols)?;
        for i in 0..rows {
            for j in 0..cols {
                m[(i, j)] = values[i * cols + j];
            }
        }
        Some(m)
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The transpose.
    pub fn transpose(&self) -> Self {
        let mut t = Matrix {
            rows: self.cols,
            cols: self.rows,
            data: [0.0; MAX_DIM * MAX_DIM],
        };
        for i in 0..self.rows {
            for j in 0..self.cols {
                t[(j, i)] = self[(i, j)];
            }
        }
        t
    }

    /// `self · other` (inner dimensions must agree).
    pub fn mul(&self, other: &Matrix) -> Self {
        debug_assert_eq!(self.cols, other.rows);
        let mut p = Matrix {
            rows: self.rows,
            cols: other.cols,
            data: [0.0; MAX_DIM * MAX_DIM],
        };
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self[(i, k)];
                if a != 0.0 {
                    for j in 0..other.cols {
                        p[(i, j)] += a * other[(k, j)];
                    }
                }
            }
        }
        p
    }

    /// `self + s · other`.
    pub fn add_scaled(&self, s: f64, other: &Matrix) -> Self {
        let mut r = *self;
        for i in 0..self.rows {
            for j in 0..self.cols {
                r[(i, j)] += s * other[(i, j)];
            }
        }
        r
    }

    /// Largest absolute entry.
    pub fn max_abs(&self) -> f64 {
        let mut m = 0.0_f64;
        for i in 0..self.rows {
            for j in 0..self.cols {
                m = m.max(Float::abs(self[(i, j)]));
            }
        }
        m
    }

    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        (0..self.rows).all(|i| (0..self.cols).all(|j| self[(i, j)].is_finite()))
    }
}

impl Index<(usize, usize)> for Matrix {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        &self.data[i * MAX_DIM + j]
    }
}

impl IndexMut<(usize, usize)> for Matrix {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        &mut self.data[i * MAX_DIM + j]
    }
}

/// A complex number, for eigenvalues and eigenvectors.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

// Named methods read better in the elimination kernels' nested expressions; the operator traits
// below delegate to them for callers who prefer `+ − · /`.
#[allow(clippy::should_implement_trait)]
impl Complex {
    /// `re + i im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
    /// `self + o`.
    pub fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
    /// `self − o`.
    pub fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
    /// `self · o`.
    pub fn mul(self, o: Complex) -> Complex {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    /// `self / o`.
    pub fn div(self, o: Complex) -> Complex {
        // Smith's algorithm avoids overflow.
        if Float::abs(o.re) >= Float::abs(o.im) {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            Complex::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            Complex::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
    /// `|z|`, scaled by the larger part so that it neither overflows nor underflows (within
    /// 2 ulp; the own `sqrt`-based form rather than the platform's `hypot`, for the same bits
    /// everywhere).
    pub fn abs(self) -> f64 {
        let (a, b) = (Float::abs(self.re), Float::abs(self.im));
        let (big, small) = if a >= b { (a, b) } else { (b, a) };
        if big == 0.0 || !big.is_finite() {
            return big + small; // 0, inf or NaN
        }
        let r = small / big;
        big * Float::sqrt(1.0 + r * r)
    }
    /// Complex conjugate.
    pub fn conj(self) -> Complex {
        Complex::new(self.re, -self.im)
    }
}

impl core::ops::Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::add(self, o)
    }
}

impl core::ops::Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::sub(self, o)
    }
}

impl core::ops::Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::mul(self, o)
    }
}

impl core::ops::Div for Complex {
    type Output = Complex;
    fn div(self, o: Complex) -> Complex {
        Complex::div(self, o)
    }
}

/// A complex matrix with the same capacity, row-major.
#[derive(Clone, Copy)]
pub(crate) struct ComplexMatrix {
    pub n: usize,
    pub m: usize,
    pub data: [Complex; MAX_DIM * MAX_DIM],
}

impl ComplexMatrix {
    pub fn zeros(n: usize, m: usize) -> Self {
        ComplexMatrix {
            n,
            m,
            data: [Complex::default(); MAX_DIM * MAX_DIM],
        }
    }
    pub fn get(&self, i: usize, j: usize) -> Complex {
        self.data[i * MAX_DIM + j]
    }
    pub fn set(&mut self, i: usize, j: usize, v: Complex) {
        self.data[i * MAX_DIM + j] = v;
    }
}

/// Solves `A X = B` (A square n × n, B n × m) by Gaussian elimination with partial pivoting, in
/// place (`b` becomes X); `false` when A is singular to working precision.
pub(crate) fn complex_solve(a: &mut ComplexMatrix, b: &mut ComplexMatrix) -> bool {
    let n = a.n;
    let scale = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .fold(0.0_f64, |s, (i, j)| s.max(a.get(i, j).abs()));
    if scale == 0.0 {
        return false;
    }
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| {
            a.get(x, col)
                .abs()
                .partial_cmp(&a.get(y, col).abs())
                .unwrap_or(core::cmp::Ordering::Equal)
        });
        let Some(p) = pivot else { return false };
        if a.get(p, col).abs() <= 1e-14 * scale {
            return false;
        }
        if p != col {
            for j in 0..n {
                let t = a.get(col, j);
                a.set(col, j, a.get(p, j));
                a.set(p, j, t);
            }
            for j in 0..b.m {
                let t = b.get(col, j);
                b.set(col, j, b.get(p, j));
                b.set(p, j, t);
            }
        }
        let d = a.get(col, col);
        for r in col + 1..n {
            let f = a.get(r, col).div(d);
            if f.abs() == 0.0 {
                continue;
            }
            for j in col..n {
                a.set(r, j, a.get(r, j).sub(f.mul(a.get(col, j))));
            }
            for j in 0..b.m {
                b.set(r, j, b.get(r, j).sub(f.mul(b.get(col, j))));
            }
        }
    }
    for col in (0..n).rev() {
        for j in 0..b.m {
            let mut acc = b.get(col, j);
            for k in col + 1..n {
                acc = acc.sub(a.get(col, k).mul(b.get(k, j)));
            }
            b.set(col, j, acc.div(a.get(col, col)));
        }
    }
    true
}

/// Solves the real system `A x = b` (row-major `a` of n·n; `b` becomes x) in place by Gaussian
/// elimination with partial pivoting and back substitution; `false` when A is singular to
/// working precision (a pivot below `1e-14` of its largest entry). The project's one real
/// solver: the Lyapunov equation, the Savitzky–Golay fit, the exact discretization's gains and
/// the study metrics' least squares use it.
pub fn real_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    let scale = a[..n * n]
        .iter()
        .fold(0.0_f64, |s, v| s.max(Float::abs(*v)));
    if scale == 0.0 {
        return false;
    }
    for col in 0..n {
        let mut p = col;
        for r in col + 1..n {
            if Float::abs(a[r * n + col]) > Float::abs(a[p * n + col]) {
                p = r;
            }
        }
        if Float::abs(a[p * n + col]) <= 1e-14 * scale {
            return false;
        }
        if p != col {
            for j in 0..n {
                a.swap(col * n + j, p * n + j);
            }
            b.swap(col, p);
        }
        for r in col + 1..n {
            let f = a[r * n + col] / a[col * n + col];
            if f == 0.0 {
                continue;
            }
            for j in col..n {
                a[r * n + j] -= f * a[col * n + j];
            }
            b[r] -= f * b[col];
        }
    }
    for col in (0..n).rev() {
        let mut acc = b[col];
        for k in col + 1..n {
            acc -= a[col * n + k] * b[k];
        }
        b[col] = acc / a[col * n + col];
    }
    true
}
