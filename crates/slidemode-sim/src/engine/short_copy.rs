//! Copies of the loop's short signal vectors (one or two channels, read at every integrator
//! stage): a slice copy of unknown length is a call to `memcpy`, which costs more than the
//! copy itself at these lengths.

/// `dst.copy_from_slice(src)`, with the one- and two-element cases inline.
#[inline(always)]
pub(crate) fn copy(dst: &mut [f64], src: &[f64]) {
    match (dst, src) {
        ([d], [s]) => *d = *s,
        ([d0, d1], [s0, s1]) => {
            *d0 = *s0;
            *d1 = *s1;
        }
        (dst, src) => dst.copy_from_slice(src),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn copies_every_length() {
        for n in 0..6 {
            let src: Vec<f64> = (0..n).map(|i| i as f64 + 0.5).collect();
            let mut dst = vec![0.0; n];
            super::copy(&mut dst, &src);
            assert_eq!(dst, src);
        }
    }

    #[test]
    #[should_panic]
    fn refuses_different_lengths_like_copy_from_slice() {
        super::copy(&mut [0.0; 2], &[1.0]);
    }
}
