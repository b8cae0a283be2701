//! Polynomial evaluation by Estrin's scheme: `Σ c_k z^k` as pairs `c_2i + c_2i+1·z`, then pairs
//! of pairs with `z²`, `z⁴`, …: the same operations on every target, with a dependency chain of
//! `log2 K` steps instead of Horner's `K` (the kernels sit on the loop's critical path),
//! written out per length so that it compiles to straight-line code.

/// `Σ_k c[k]·z^k` by Estrin's scheme for any `K`: the reference the written-out forms are
/// tested against (LLVM does not unroll this loop, which made it twice as slow as Horner).
#[cfg(test)]
fn estrin<const K: usize>(c: &[f64; K], z: f64) -> f64 {
    let mut v = *c;
    let mut n = K;
    let mut power = z;
    while n > 1 {
        let half = n / 2;
        for i in 0..half {
            v[i] = v[2 * i] + v[2 * i + 1] * power;
        }
        if n % 2 == 1 {
            v[half] = v[n - 1];
            n = half + 1;
        } else {
            n = half;
        }
        power *= power;
    }
    v[0]
}

/// [`estrin`] written out for 7, 8 and 9 coefficients (the kernels of the trigonometric
/// functions, `tanh`, `ln`, `powf` and `atan`, on the loops' critical path): the same
/// operations in the same order, fully unrolled.
#[inline(always)]
pub(crate) fn estrin7(c: &[f64; 7], z: f64) -> f64 {
    let z2 = z * z;
    let q0 = (c[0] + c[1] * z) + (c[2] + c[3] * z) * z2;
    let q1 = (c[4] + c[5] * z) + c[6] * z2;
    q0 + q1 * (z2 * z2)
}

/// See [`estrin7`].
#[inline(always)]
pub(crate) fn estrin8(c: &[f64; 8], z: f64) -> f64 {
    let z2 = z * z;
    let q0 = (c[0] + c[1] * z) + (c[2] + c[3] * z) * z2;
    let q1 = (c[4] + c[5] * z) + (c[6] + c[7] * z) * z2;
    q0 + q1 * (z2 * z2)
}

/// See [`estrin7`].
#[inline(always)]
pub(crate) fn estrin9(c: &[f64; 9], z: f64) -> f64 {
    let z2 = z * z;
    let z4 = z2 * z2;
    let q0 = (c[0] + c[1] * z) + (c[2] + c[3] * z) * z2;
    let q1 = (c[4] + c[5] * z) + (c[6] + c[7] * z) * z2;
    (q0 + q1 * z4) + c[8] * (z4 * z4)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estrin_is_the_polynomial() {
        let c = [1.0, -2.0, 3.0, 0.5, -0.25, 4.0, 7.0];
        for z in [0.0, 0.5, -1.5, 2.0] {
            let horner = c.iter().rev().fold(0.0, |acc, k| acc * z + k);
            assert!(
                (estrin(&c, z) - horner).abs() <= 1e-12 * horner.abs().max(1.0),
                "{z}"
            );
        }
        assert_eq!(estrin(&[3.0], 9.0), 3.0);
        // The written-out forms are the loop's operations, bit for bit.
        let c9 = [1.0, -2.0, 3.0, 0.5, -0.25, 4.0, 7.0, 0.125, -3.5];
        for z in [0.1, -0.37, 0.77] {
            let (c7, c8): ([f64; 7], [f64; 8]) =
                (c9[..7].try_into().unwrap(), c9[..8].try_into().unwrap());
            assert_eq!(estrin7(&c7, z).to_bits(), estrin(&c7, z).to_bits());
            assert_eq!(estrin8(&c8, z).to_bits(), estrin(&c8, z).to_bits());
            assert_eq!(estrin9(&c9, z).to_bits(), estrin(&c9, z).to_bits());
        }
    }
}
