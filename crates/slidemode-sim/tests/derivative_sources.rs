//! Derivative sources inside the loop and in differentiation studies: the B1 observer converges
//! in closed loop on the DC motor–pendulum, sampled and continuous blocks behave as their
//! discretization says, and every misuse is refused with its key path.

mod common;

use slidemode_sim::{Job, JobOutput, ScenarioError};

fn scenario(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn run(text: &str) -> JobOutput {
    Job::from_toml(text)
        .unwrap_or_else(|e| panic!("{e}"))
        .run(&mut |_, _| {})
        .unwrap_or_else(|e| panic!("{e}"))
}

fn refused(text: &str) -> ScenarioError {
    match Job::from_toml(text) {
        Ok(_) => panic!("accepted"),
        Err(e) => e,
    }
}

#[test]
fn observer_converges_in_closed_loop_on_the_dc_motor_pendulum() {
    let out = run(
        &scenario("dc_motor_pendulum_observer_pd").replace("duration = 20.0", "duration = 6.0")
    );
    let ts = out.series();
    let t = ts.column("time").unwrap();
    let x2 = ts.column("state.omega").unwrap();
    let x2_hat = ts.column("derivative.theta.x2_hat").unwrap();
    let e1 = ts.column("derivative.theta.error").unwrap();
    // Started at the origin while x1(0) = −1.57: large initial error, then finite-time convergence.
    assert!(e1[0].abs() > 1.5);
    let band = 1e-2;
    let last_out = t
        .iter()
        .zip(x2.iter().zip(&x2_hat))
        .rfind(|(_, (a, b))| (*a - *b).abs() >= band);
    let settle = last_out.map_or(0.0, |(t, _)| *t);
    println!("observer velocity error below {band} rad/s for good from t = {settle} s");
    assert!(settle < 3.0, "observer converged only at {settle} s");
    let late = t
        .iter()
        .zip(x2.iter().zip(&x2_hat))
        .filter(|(t, _)| **t > 4.0)
        .fold(0.0_f64, |m, (_, (a, b))| m.max((a - b).abs()));
    assert!(late < band, "{late}");
}

#[test]
fn sampled_super_twisting_inside_the_loop_holds_between_samples() {
    let text = scenario("pendulum_pd").replace(
        "[derivative]\nkind = \"backward_difference\"\nsample_time = 1e-3",
        "[derivative]\nkind = \"super_twisting\"\nk1 = 10.0\nk2 = 9.0\nestimate = \"z0_rate\"\n\
         sample_time = 1e-3\ndiscretization = \"implicit_euler\"",
    );
    let out = run(&text
        .replace("duration = 20.0", "duration = 2.0")
        .replace("final_window = 5.0", "final_window = 0.5"));
    let d = out.series().column("error_rate.theta").unwrap();
    // Recorded every 20 steps = 2 ms; held over 1 ms samples, so consecutive rows differ.
    assert!(d.windows(2).any(|w| w[0] != w[1]));
    let z0_rate = out.series().column("derivative.theta.z0_rate").unwrap();
    assert_eq!(d, z0_rate, "the loop uses the chosen estimate z0'");
}

#[test]
fn continuous_levant_in_the_loop_tracks_the_error_rate() {
    let text = scenario("pendulum_pd").replace(
        "[derivative]\nkind = \"backward_difference\"\nsample_time = 1e-3",
        // Started at the true (e, ė, ë≈0) so the loop is not driven by a differentiator transient.
        "[derivative]\nkind = \"levant\"\norder = 2\nlipschitz = 5000.0\n\
         initial_state = [-2.5707963267948966, 3.0, 0.0]",
    );
    // A gentler PD (poles near −4): the error's third derivative stays within L = 5000. With
    // the paper's PD gains (kd = 85) it reaches ~2e4 and a differentiator with a smaller L loses
    // exactness and destabilizes the loop.
    let text = text
        .replace("kp = [110.0]", "kp = [16.0]")
        .replace("kd = [85.0]", "kd = [8.0]");
    let out = run(&text
        .replace("duration = 20.0", "duration = 5.0")
        .replace("final_window = 5.0", "final_window = 0.5"));
    let ts = out.series();
    let t = ts.column("time").unwrap();
    let d = ts.column("error_rate.theta").unwrap();
    let omega = ts.column("state.omega").unwrap();
    // Constant reference: ė = ω. After the transient the continuous A2 is exact up to RK4.
    let late = t
        .iter()
        .zip(d.iter().zip(&omega))
        .filter(|(t, _)| **t > 3.0)
        .fold(0.0_f64, |m, (_, (a, b))| m.max((a - b).abs()));
    assert!(late < 1e-3, "{late}");
}

#[test]
fn differentiation_study_is_deterministic_and_its_metrics_are_finite() {
    let text = scenario("differentiation_noisy_sines")
        .replace("duration = 10.0", "duration = 3.0")
        .replace("window = [2.0, 10.0]", "window = [2.0, 3.0]");
    let a = run(&text);
    let b = run(&text);
    assert_eq!(a.series().to_csv(), b.series().to_csv());
    let json = a.metrics_json();
    assert!(!json.contains("NaN") && !json.contains("inf"), "{json}");
    let JobOutput::Differentiation(r) = a else {
        panic!("not a study")
    };
    let labels: Vec<&str> = r
        .metrics
        .differentiators
        .iter()
        .map(|d| d.label.as_str())
        .collect();
    assert_eq!(labels[0], "backward_difference");
    // The backward difference amplifies the noise (2ε/h = 2 m/s) far beyond A1's ε^(1/2) law.
    let bd = r.metrics.differentiators[0].orders["d1"].max_abs_error;
    let a1 = r.metrics.differentiators[2].orders["d1"].max_abs_error;
    assert!(bd > 5.0 * a1, "bd {bd}, a1 {a1}");
}

#[test]
fn misuse_is_refused_with_the_key_path() {
    let study = scenario("differentiation_noisy_sines");
    let cases = [
        (study.replacen("label = \"backward_difference\"\n", "", 1), "differentiator[0].label", "missing"),
        (study.replacen("label = \"filtered_tau20ms\"", "label = \"backward_difference\"", 1), "differentiator[1].label", "twice"),
        (study.replacen("label = \"filtered_tau20ms\"", "label = \"has space\"", 1), "differentiator[1].label", "ASCII"),
        (
            study.replacen("lipschitz = 6.0\n\n", "lipschitz = 6.0\ndiscretization = \"implicit_euler\"\n\n", 1),
            "differentiator[2].discretization",
            "only with sample_time",
        ),
        (
            study.replacen("lipschitz = 6.0\nsample_time = 1e-3\ndiscretization = \"explicit_euler\"", "lipschitz = 6.0\nsample_time = 1e-3", 1),
            "differentiator[3].discretization",
            "needed with sample_time",
        ),
        (study.replacen("lipschitz = 6.0\n\n", "lipschitz = 6.0\nk1 = 1.0\n\n", 1), "differentiator[2]", "either both gains"),
        (study.replacen("order = 2", "order = 6", 1), "differentiator[5].order", "[1, 5]"),
        (study.replacen("order = 2", "order = 0", 1), "differentiator[5].order", "[1, 5]"),
        (study.replacen("lipschitz = 15.0", "lipschitz = -15.0", 1), "differentiator[5].lipschitz", "positive"),
        (
            study.replacen("discretization = \"taylor_augmented\"", "discretization = \"implicit_euler\"", 1),
            "differentiator[5].discretization",
            "explicit_euler, taylor_augmented",
        ),
        (study.replacen("time_constant = 0.02", "time_constant = nan", 1), "differentiator[1].time_constant", "finite"),
        (study.replacen("type = \"differentiation\"", "type = \"open_loop\"", 1), "type", "differentiation"),
        (
            study.replacen("kind = \"backward_difference\"", "kind = \"super_twisting_observer\"\na1 = 1.0\na2 = 2.0\ndamping = 0.0\ninput_gain = 1.0", 1)
                .replacen("sample_time = 1e-3\n\n[[differentiator]]\nlabel = \"filtered", "\n[[differentiator]]\nlabel = \"filtered", 1),
            "differentiator[0].kind",
            "need a plant",
        ),
    ];
    for (text, path, words) in cases {
        common::assert_refused(Job::from_toml(&text), path, words);
    }
    let loop_text = scenario("dc_motor_pendulum_observer_pd");
    let err = refused(&loop_text.replacen("\na2 = 41.6", "\na2 = 0.0", 1));
    assert_eq!(err.path, "derivative.a2", "{err}");
    let err = refused(&loop_text.replacen("\ndamping = 0.1", "\ndamping = -0.1", 1));
    assert_eq!(err.path, "derivative.damping", "{err}");
}

fn arm_pdsta() -> String {
    std::fs::read_to_string(format!(
        "{}/../../scenarios/studies/salgado2014/arm_pdsta_clean.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replace("duration = 20.0", "duration = 0.01")
    .replace("final_window = 5.0", "final_window = 0.005")
}

/// `(z0(0), e(0))` of every joint of the arm's run.
fn starts(text: &str) -> Vec<(f64, f64)> {
    let out = run(text);
    let ts = out.series();
    ["q1", "q2"]
        .iter()
        .map(|q| {
            let z0 = ts.column(&format!("derivative.{q}.z0")).unwrap()[0];
            let e = ts.column(&format!("error.{q}")).unwrap()[0];
            (z0, e)
        })
        .collect()
}

#[test]
fn differentiators_start_on_each_channels_first_sample() {
    let text = arm_pdsta();
    assert!(text.contains("kind = \"super_twisting\""));
    // Default: z0(0) = e_i(0) on each joint, which start from different errors.
    let s = starts(&text);
    assert!((s[0].1 - s[1].1).abs() > 0.1, "{s:?}");
    for (z0, e) in &s {
        assert_eq!(z0, e);
    }
    // `start = "zero"`: seed 000's z0(0) = 0.
    let zero = text.replace(
        "estimate = \"z0_rate\"",
        "estimate = \"z0_rate\"\nstart = \"zero\"",
    );
    for (z0, _) in starts(&zero) {
        assert_eq!(z0, 0.0);
    }
    // One start per channel.
    let given = text.replace(
        "estimate = \"z0_rate\"",
        "estimate = \"z0_rate\"\ninitial_state = [[0.25, 0.0], [-0.5, 1.0]]",
    );
    let s = starts(&given);
    assert_eq!((s[0].0, s[1].0), (0.25, -0.5));
    // One start for every channel.
    let every = text.replace(
        "estimate = \"z0_rate\"",
        "estimate = \"z0_rate\"\ninitial_state = [0.125, 0.0]",
    );
    for (z0, _) in starts(&every) {
        assert_eq!(z0, 0.125);
    }
}

#[test]
fn derivative_starts_are_validated_with_their_key_paths() {
    let text = arm_pdsta();
    let with = |extra: &str| {
        text.replace(
            "estimate = \"z0_rate\"",
            &format!("estimate = \"z0_rate\"\n{extra}"),
        )
    };
    let e = refused(&with("start = \"zero\"\ninitial_state = [0.0, 0.0]"));
    assert_eq!(e.path, "derivative.start", "{e}");
    let e = refused(&with("initial_state = [[0.0, 0.0]]"));
    assert_eq!(e.path, "derivative.initial_state", "{e}");
    assert!(e.message.contains("2 expected"), "{e}");
    let e = refused(&with("initial_state = [[0.0, 0.0], [1.0]]"));
    assert_eq!(e.path, "derivative.initial_state[1]", "{e}");
    let e = refused(&with("start = \"first\""));
    assert!(e.to_string().contains("first_sample"), "{e}");
}
