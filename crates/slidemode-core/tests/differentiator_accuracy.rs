//! The accuracy the theory predicts for A1 and A2, measured (spec A1–A3):
//! exactness up to the discretization order, the ε^(1/2) noise law, explicit chattering of
//! order h·k2 against the implicit scheme's exact convergence, and A2's exactness on
//! polynomials of its degree.

use slidemode_core::differentiators::{
    LevantDifferentiator, LevantDifferentiatorParams, SuperTwistingDifferentiator,
    SuperTwistingDifferentiatorParams,
};
use slidemode_core::discretization::Discretization;
use slidemode_core::DiscreteBlock;

/// f = sin t + 0.5 sin 3t: |f''| ≤ 5.5.
fn f(t: f64) -> [f64; 2] {
    [
        t.sin() + 0.5 * (3.0 * t).sin(),
        t.cos() + 1.5 * (3.0 * t).cos(),
    ]
}

/// Max |z0 − f| and |z1 − f'| over t ∈ [3, 10] for the A1 differentiator sampled at h.
fn a1_errors(h: f64, discretization: Discretization, noise: impl Fn(usize) -> f64) -> (f64, f64) {
    let mut d =
        SuperTwistingDifferentiator::from_lipschitz(6.0, h, discretization, [0.0, 0.0]).unwrap();
    let n = (10.0 / h).round() as usize;
    let (mut e0, mut e1) = (0.0_f64, 0.0_f64);
    for k in 0..=n {
        let t = k as f64 * h;
        let out = d.step(f(t)[0] + noise(k));
        if t >= 3.0 {
            e0 = e0.max((out.z0 - f(t)[0]).abs());
            e1 = e1.max((out.z1 - f(t)[1]).abs());
        }
    }
    (e0, e1)
}

#[test]
fn a1_noise_free_accuracy_scales_with_the_step() {
    for disc in [Discretization::ExplicitEuler, Discretization::ImplicitEuler] {
        let (a0, a1) = a1_errors(2e-4, disc, |_| 0.0);
        let (b0, b1) = a1_errors(1e-4, disc, |_| 0.0);
        // |z1 − f'| = O(L h): halving h halves it; |z0 − f| = O(L h²) or better.
        let r1 = a1 / b1;
        let r0 = a0 / b0;
        println!("{disc:?}: z0 err {a0:.3e} -> {b0:.3e} (x{r0:.2}), z1 err {a1:.3e} -> {b1:.3e} (x{r1:.2})");
        assert!((1.6..2.6).contains(&r1), "{disc:?}: z1 error ratio {r1}");
        // Implicit Euler may hold z0 = f exactly (a0 = b0 = 0).
        assert!(
            b0 == 0.0 || r0 > 3.0,
            "{disc:?}: z0 error ratio {r0} (expected O(h^2))"
        );
        // The constant: |z1 − f'| ≤ 10 L h.
        assert!(b1 < 10.0 * 6.0 * 1e-4, "{disc:?}: {b1}");
    }
}

#[test]
fn a1_noise_law_is_square_root() {
    // Uniform noise of size ε, a deterministic LCG so the test is self-contained.
    let noise = |eps: f64| {
        move |k: usize| {
            let x = (k as u64)
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            eps * (((x >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0)
        }
    };
    let (_, small) = a1_errors(1e-4, Discretization::ExplicitEuler, noise(1e-4));
    let (_, large) = a1_errors(1e-4, Discretization::ExplicitEuler, noise(4e-4));
    let ratio = large / small;
    println!("eps 1e-4: {small:.4e}, 4e-4: {large:.4e}, ratio {ratio:.3}");
    // Quadrupling ε doubles the derivative error: accept [1.5, 2.7].
    assert!((1.5..2.7).contains(&ratio), "ratio {ratio}");
    // And the level is μ (L ε)^(1/2) with μ of order one.
    let mu = large / (6.0 * 4e-4_f64).sqrt();
    assert!((0.1..10.0).contains(&mu), "mu {mu}");
}

/// z1 over the last second on f = 2t with seed 000's gains.
fn ramp_z1(discretization: Discretization, h: f64) -> Vec<f64> {
    let mut d = SuperTwistingDifferentiator::new(SuperTwistingDifferentiatorParams {
        k1: 10.0,
        k2: 9.0,
        sample_time: h,
        discretization,
        initial_state: [0.0, 0.0],
    })
    .unwrap();
    let n = (5.0 / h).round() as usize;
    (0..=n)
        .map(|k| d.step(2.0 * k as f64 * h).z1)
        .skip(n - (1.0 / h) as usize)
        .collect()
}

#[test]
fn explicit_chatters_by_h_k2_and_implicit_is_exact_on_a_ramp() {
    let h = 1e-3;
    let z = ramp_z1(Discretization::ExplicitEuler, h);
    let (lo, hi) = z
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    let amplitude = hi - lo;
    println!(
        "explicit: z1 in [{lo}, {hi}], peak-to-peak {amplitude:.3e}, h k2 = {:.3e}",
        h * 9.0
    );
    assert!(
        amplitude >= 0.5 * h * 9.0 && amplitude <= 4.0 * h * 9.0,
        "peak-to-peak {amplitude}"
    );
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    assert!((mean - 2.0).abs() <= 2.0 * h * 9.0, "mean {mean}");
    // Implicit: exact up to the rounding of the samples themselves, which a derivative
    // amplifies by 1/h: |f| ≤ 10, so machine precision in z1 is about 10 ε / h ≈ 2e-12.
    let z = ramp_z1(Discretization::ImplicitEuler, h);
    let precision = 10.0 * f64::EPSILON / h;
    let worst = z.iter().fold(0.0_f64, |m, v| m.max((v - 2.0).abs()));
    println!("implicit: max |z1 - 2| = {worst:.3e} (machine precision {precision:.3e})");
    assert!(worst <= 4.0 * precision, "implicit z1 error {worst}");
    assert!(worst < amplitude * 1e-6, "implicit must not chatter");
}

#[test]
fn levant_is_exact_on_polynomials_of_its_degree() {
    let h = 1e-3_f64;
    for order in 1..=5usize {
        // f = Σ c_j t^j of degree n: f^(n+1) = 0 ≤ L for any L; take L = 1.
        let coeffs: Vec<f64> = (0..=order).map(|j| 0.5 / (j as f64 + 1.0)).collect();
        let deriv = |t: f64, i: usize| -> f64 {
            (i..=order)
                .map(|j| {
                    coeffs[j]
                        * (0..i).map(|m| (j - m) as f64).product::<f64>()
                        * t.powi((j - i) as i32)
                })
                .sum()
        };
        let mut d = LevantDifferentiator::new(LevantDifferentiatorParams {
            order,
            lipschitz: 1.0,
            lambdas: None,
            sample_time: h,
            discretization: Discretization::TaylorAugmented,
            initial_state: [0.0; 6],
        })
        .unwrap();
        let n = (30.0 / h).round() as usize;
        let mut worst = [0.0_f64; 6];
        let mut largest = 0.0_f64;
        for k in 0..=n {
            let t = k as f64 * h;
            let out = d.step(deriv(t, 0));
            largest = largest.max(deriv(t, 0).abs());
            if t >= 25.0 {
                for i in 0..=order {
                    worst[i] = worst[i].max((out.z[i] - deriv(t, i)).abs());
                }
            }
        }
        println!("order {order}: worst errors {:?}", &worst[..=order]);
        // Once converged the residues are the relay's, O(L h^(n+1−i)), and the rounding of the
        // samples themselves, noise of size ε_f = ε |f| amplified by Levant's noise law
        // O(ε_f^((n+1−i)/(n+1))).
        let eps_f = f64::EPSILON * largest;
        for i in 0..=order {
            let q = (order + 1 - i) as f64;
            let bound = 100.0 * (h.powf(q) + eps_f.powf(q / (order + 1) as f64));
            assert!(
                worst[i] <= bound,
                "order {order}, z{i}: {} > {bound}",
                worst[i]
            );
        }
    }
}
