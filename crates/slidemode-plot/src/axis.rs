//! Axis ranges that plotters draws in bounded time.
//!
//! plotters' key-point search (the tick values of an axis) loops until a tick spacing gives
//! enough points. It never ends when the range's width is not finite (a column spanning
//! ±1e308 padded by 5 % overflows to infinity) or so small against the values that the spacing
//! sinks below their last bit, and its line rasterizer walks every pixel of a segment, however
//! far outside the panel. So every range passed to plotters goes through [`drawable`] and every
//! drawn point through [`clamp`]:
//! - the ends are finite and within ±[`LIMIT`] (so the width, at most 2·10³⁰⁷, is finite);
//!   data beyond are *clipped* and the panel says so;
//! - the width is at least [`MIN_RELATIVE_WIDTH`] of the larger end's magnitude and at least
//!   [`MIN_WIDTH`] (narrower ranges are widened about their centre, as a constant trace is);
//! - points are clamped to a band of a few panel heights around the axis range, which keeps the
//!   drawn segments' directions inside the panel to well under a pixel.
//!
//! Ranges that already satisfy these rules pass unchanged, so ordinary figures keep their bytes.

/// The largest magnitude an axis end may have.
pub(crate) const LIMIT: f64 = 1e307;
/// The narrowest axis, relative to the magnitude of its ends.
pub(crate) const MIN_RELATIVE_WIDTH: f64 = 1e-12;
/// The narrowest axis in absolute terms (subnormal spacings lose their precision).
pub(crate) const MIN_WIDTH: f64 = 1e-200;
/// Drawn points stay within this many axis widths outside the axis range.
const BAND: f64 = 4.0;

/// An axis range plotters can draw, and whether data were clipped to reach it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Drawable {
    pub lo: f64,
    pub hi: f64,
    /// Some data lie beyond ±[`LIMIT`] and are drawn at the panel's edge.
    pub clipped: bool,
}

/// `v` moved into the band around the drawable range `(lo, hi)` (non-finite values stay as
/// they are: the callers drop them).
pub(crate) fn clamp((lo, hi): (f64, f64), v: f64) -> f64 {
    let w = hi - lo;
    if v.is_finite() {
        v.clamp(lo - BAND * w, hi + BAND * w)
    } else {
        v
    }
}

/// The drawable range nearest to `[lo, hi]` (see the module doc).
pub(crate) fn drawable(lo: f64, hi: f64) -> Drawable {
    if !(lo.is_finite() && hi.is_finite()) {
        return Drawable {
            lo: 0.0,
            hi: 1.0,
            clipped: lo.is_infinite() || hi.is_infinite(),
        };
    }
    let (lo, hi) = (lo.min(hi), hi.max(lo));
    let clipped = lo < -LIMIT || hi > LIMIT;
    let (lo, hi) = (lo.clamp(-LIMIT, LIMIT), hi.clamp(-LIMIT, LIMIT));
    let magnitude = lo.abs().max(hi.abs());
    if hi - lo >= (MIN_RELATIVE_WIDTH * magnitude).max(MIN_WIDTH) {
        return Drawable { lo, hi, clipped };
    }
    let centre = 0.5 * lo + 0.5 * hi;
    let half = if centre.abs() < 1e-100 {
        1.0
    } else {
        0.1 * centre.abs()
    };
    Drawable {
        lo: (centre - half).max(-LIMIT),
        hi: (centre + half).min(LIMIT),
        clipped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_ranges_pass_unchanged() {
        for (lo, hi) in [(0.0, 1.0), (-3.5, 2.25), (1e-9, 2e-9), (1e20, 1.001e20)] {
            let d = drawable(lo, hi);
            assert_eq!((d.lo, d.hi, d.clipped), (lo, hi, false));
        }
    }

    #[test]
    fn every_range_becomes_finite_and_wide_enough() {
        let cases = [
            (-1.79e308, 1.79e308),
            (f64::MAX, f64::MAX),
            (f64::NEG_INFINITY, 1.0),
            (f64::NAN, 1.0),
            (1.0, 1.0 + 1e-15),
            (5e-324, 1e-323),
            (-0.0, 0.0),
            (1e300, 1e300),
            (3.0, -2.0),
        ];
        for (lo, hi) in cases {
            let d = drawable(lo, hi);
            let w = d.hi - d.lo;
            assert!(
                d.lo.is_finite() && d.hi.is_finite() && w.is_finite(),
                "{lo} {hi}: {d:?}"
            );
            assert!(w >= MIN_WIDTH && w >= MIN_RELATIVE_WIDTH * d.lo.abs().max(d.hi.abs()));
        }
        assert!(drawable(-1.79e308, 1.79e308).clipped);
        assert!(!drawable(1.0, 1.0).clipped);
    }

    #[test]
    fn points_are_clamped_to_a_band_around_the_range() {
        let d = drawable(0.0, 1.0);
        let r = (d.lo, d.hi);
        assert_eq!(clamp(r, 0.5), 0.5);
        assert_eq!(clamp(r, 1e308), 5.0);
        assert_eq!(clamp(r, -1e308), -4.0);
        assert!(clamp(r, f64::NAN).is_nan());
    }
}
