//! "Nice" tick positions (1, 2, 5 × 10^k) and their labels.

/// Tick values covering `(lo, hi)`, about `target` of them.
pub(crate) fn ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let values = (first..=last).map(|k| k as f64 * step).collect();
    (values, step)
}

/// A label for tick `v` on a grid of `step`.
pub(crate) fn label(v: f64, step: f64) -> String {
    if v == 0.0 || v.abs() < step * 1e-6 {
        return "0".to_string();
    }
    let big = v.abs().max(step);
    if !(1e-3..1e5).contains(&big) {
        let digits = ((v.abs().log10() - step.log10()).floor().max(0.0) as usize).min(6);
        return format!("{v:.digits$e}");
    }
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_and_labels() {
        let (t, s) = ticks(-0.13, 1.07, 5);
        assert_eq!(s, 0.5);
        assert_eq!(t, vec![0.0, 0.5, 1.0]);
        assert_eq!(label(0.5, 0.5), "0.5");
        assert_eq!(label(-2e-4, 1e-4), "-2e-4");
        assert_eq!(label(20.0, 5.0), "20");
        let (t, _) = ticks(0.0, 20.0, 5);
        assert_eq!(t, vec![0.0, 5.0, 10.0, 15.0, 20.0]);
    }
}
