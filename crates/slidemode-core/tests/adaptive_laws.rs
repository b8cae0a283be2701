//! The adaptive laws behave as their papers state (issue: C5 and C6 tests that assert numbers).

use slidemode_core::controllers::{
    AdaptiveSuperTwisting, AdaptiveSuperTwistingParams, AdaptiveTwisting, AdaptiveTwistingParams,
    SlidingSurface, SuperTwistingController, SuperTwistingControllerParams, TrackingInput,
};
use slidemode_core::discretization::Discretization;
use slidemode_core::DiscreteBlock;

/// σ' = δ(t) + u with δ = 3 sin t + 2 sin 3t (|δ| ≤ 5, |δ'| ≤ 9, unknown to the controller).
fn delta(t: f64) -> f64 {
    3.0 * t.sin() + 2.0 * (3.0 * t).sin()
}

#[test]
fn astw_gain_grows_until_the_band_then_decreases_and_stays_bounded() {
    let h = 1e-4;
    let params = AdaptiveSuperTwistingParams {
        mu: 0.05,
        ..AdaptiveSuperTwistingParams::shtessel2012(h, SlidingSurface::error())
    };
    let mut astw = AdaptiveSuperTwisting::new(params).unwrap();
    let mut sigma = 1.0_f64;
    let n = (20.0 / h) as usize;
    let (mut first_in_band, mut alpha_at_band, mut alpha_max) = (None, 0.0_f64, 0.0_f64);
    let (mut decreased, mut regrew, mut previous_in_band) = (false, 0, false);
    let (mut tv_adaptive, mut previous_u) = (0.0_f64, 0.0_f64);
    for k in 0..n {
        let t = k as f64 * h;
        let out = astw.step(TrackingInput {
            error: sigma,
            error_rate: 0.0,
        });
        if first_in_band.is_none() && out.in_band {
            first_in_band = Some(t);
            alpha_at_band = out.alpha;
        }
        if first_in_band.is_some() {
            decreased |= out.alpha_rate < 0.0;
            // Re-growth: the band is left and the gain grows at ω1 sqrt(γ1/2) again.
            if previous_in_band && !out.in_band && out.alpha_rate > params.eta {
                regrew += 1;
            }
        }
        previous_in_band = out.in_band;
        alpha_max = alpha_max.max(out.alpha);
        if t > 10.0 {
            tv_adaptive += (out.u - previous_u).abs();
        }
        previous_u = out.u;
        sigma += h * (delta(t) + out.u);
    }
    let reached = first_in_band.expect("the band |σ| ≤ μ is reached");
    println!("band reached at {reached:.3} s with α = {alpha_at_band:.2}; α max {alpha_max:.2}; re-growths {regrew}; TV {tv_adaptive:.1}");
    assert!(reached < 5.0);
    assert!(
        alpha_at_band > params.alpha_initial * 10.0,
        "α grew before the band"
    );
    assert!(decreased, "α decreases inside the band");
    assert!(regrew > 0, "α re-grows when the band is left");
    assert!(alpha_max < 100.0, "α bounded: {alpha_max}");

    // A constant large gain (α = 50, β = 2α as the ASTW's ε = 1) on the same loop: more
    // control variation for the same task.
    let mut sta = SuperTwistingController::new(SuperTwistingControllerParams {
        k1: 50.0,
        k2: 100.0,
        surface: SlidingSurface::error(),
        sample_time: h,
        discretization: Discretization::ExplicitEuler,
        initial_integral: 0.0,
    })
    .unwrap();
    let (mut sigma, mut tv_constant, mut previous_u) = (1.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..n {
        let t = k as f64 * h;
        let u = sta
            .step(TrackingInput {
                error: sigma,
                error_rate: 0.0,
            })
            .u;
        if t > 10.0 {
            tv_constant += (u - previous_u).abs();
        }
        previous_u = u;
        sigma += h * (delta(t) + u);
    }
    println!("total variation over [10, 20] s: adaptive {tv_adaptive:.1}, constant α = 50: {tv_constant:.1}");
    assert!(
        tv_adaptive < tv_constant,
        "adaptive {tv_adaptive} vs constant {tv_constant}"
    );
}

#[test]
fn adaptive_twisting_gain_settles_near_the_minimal_twisting_gain() {
    // s'' = c(t) + φ(t) w, c = 5 sin t + 2, φ = 1 + 0.3 cos 2t, seed 003's tuning, K(0) = K_mm.
    let tau = 1e-3;
    let p = AdaptiveTwistingParams::taleb2013(tau);
    let mut at = AdaptiveTwisting::new(p).unwrap();
    let sub = 10;
    let dt = tau / sub as f64;
    let (mut s, mut ds) = (0.5_f64, 0.0_f64);
    let n = (30.0 / tau) as usize;
    let mut first_sliding = None;
    let mut maxima = Vec::new(); // (t, K, bound q|c|/φ)
    let (mut k_prev, mut k_prev2) = (0.0_f64, 0.0_f64);
    let mut ratio_sum = (0.0_f64, 0usize);
    for i in 0..n {
        let t = i as f64 * tau;
        let out = at.step(TrackingInput {
            error: s,
            error_rate: ds,
        });
        let (c, phi) = (5.0 * t.sin() + 2.0, 1.0 + 0.3 * (2.0 * t).cos());
        if first_sliding.is_none() && out.detector > 0.0 {
            first_sliding = Some(t);
        }
        if i >= 2 && k_prev > k_prev2 && k_prev >= out.gain && t > 5.0 {
            maxima.push((t, k_prev, p.q * c.abs() / phi));
        }
        if t > 5.0 {
            ratio_sum = (
                ratio_sum.0 + out.gain / (c.abs() / ((1.0 - p.beta) * phi)).max(1e-9),
                ratio_sum.1 + 1,
            );
        }
        k_prev2 = k_prev;
        k_prev = out.gain;
        for j in 0..sub {
            let tt = t + j as f64 * dt;
            let (c, phi) = (5.0 * tt.sin() + 2.0, 1.0 + 0.3 * (2.0 * tt).cos());
            ds += dt * (c + phi * out.u);
            s += dt * ds;
        }
    }
    let t_sliding = first_sliding.expect("the detector reports sliding");
    let above: Vec<_> = maxima.iter().filter(|(_, k, b)| k > b).collect();
    let mean_ratio = ratio_sum.0 / ratio_sum.1 as f64;
    println!(
        "sliding detected at {t_sliding:.3} s; {} local maxima of K after 5 s, {} above q|c|/φ; mean K / (|c|/((1-β)φ)) = {mean_ratio:.2}",
        maxima.len(),
        above.len()
    );
    assert!(t_sliding < 5.0);
    assert!(!maxima.is_empty());
    // Theorem 1: local maxima below q|c|/φ. Near the zero crossings of c the bound collapses
    // to zero while K cannot go below K_mm; those samples are reported, not counted.
    let meaningful: Vec<_> = maxima
        .iter()
        .filter(|(_, _, b)| *b > 2.0 * p.k_mm * p.q)
        .collect();
    let violations = meaningful.iter().filter(|(_, k, b)| k > b).count();
    assert!(
        violations == 0,
        "{violations} of {} maxima above q|c|/φ",
        meaningful.len()
    );
    // K oscillates around the minimal twisting gain: the gradual law walks it down until sliding
    // is lost (near the minimal gain), the leap multiplies it by q, so on average it sits
    // between once and q times the minimal gain.
    assert!((1.0..p.q).contains(&mean_ratio), "mean ratio {mean_ratio}");
}
