//! Closed-loop behaviour of the simulator against analytic solutions and its own promises:
//! continuous loop accuracy, zero-order hold, mixed continuous/discrete loops, the reference
//! filter, sensor and actuator chains, divergence, determinism and validation errors.

mod common;

use slidemode_sim::recorder::TimeSeries;
use slidemode_sim::{load, SimulationResult};

/// A pendulum without gravity under a PD premultiplied by J, with the exact velocity:
/// closed loop `e'' + (kd + Vs/J) e' + kp e = 0`.
const BASE: &str = r#"
schema_version = 1
name = "test"
seed = 7
[simulation]
integrator = "rk4"
dt = 1e-3
duration = 3.0
[plant]
kind = "pendulum"
mass = 1.1
length = 1.0
gravity = 0.0
viscous_friction = 0.18
inertia = 1.1
initial_state = [0.3, -0.2]
[[reference]]
kind = "constant"
value = 0.0
[derivative]
kind = "measured"
[controller]
input_gain = { kind = "plant" }
[controller.law]
kind = "pid"
kp = [4.0]
kd = [1.0]
"#;

fn run(text: &str) -> SimulationResult {
    load(text)
        .unwrap_or_else(|e| panic!("{e}"))
        .run(&mut |_, _| {})
        .unwrap_or_else(|e| panic!("{e}"))
}

fn col(ts: &TimeSeries, name: &str) -> Vec<f64> {
    ts.column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn continuous_loop_matches_the_analytic_solution() {
    let result = run(BASE);
    let t = col(&result.series, "time");
    let theta = col(&result.series, "state.theta");
    // e'' + c e' + w2 e = 0, c = kd + Vs/J, w2 = kp.
    let (c, w2) = (1.0 + 0.18 / 1.1, 4.0_f64);
    let wd = (w2 - c * c / 4.0).sqrt();
    let (a, b) = (0.3, (-0.2 + c / 2.0 * 0.3) / wd);
    let mut worst = 0.0_f64;
    for (ti, x) in t.iter().zip(&theta) {
        let exact = (-c / 2.0 * ti).exp() * (a * (wd * ti).cos() + b * (wd * ti).sin());
        worst = worst.max((x - exact).abs());
    }
    // RK4 at dt = 1 ms on a loop with |λ| ≈ 2: global error ~ (λ dt)^4 ≈ 1e-11.
    assert!(worst < 1e-9, "max deviation {worst}");
    assert_eq!(t.len(), 3001);
    assert_eq!(t[1234], 1234.0 * 1e-3, "time is k·dt, not accumulated");
}

#[test]
fn euler_is_first_order() {
    let coarse = run(&BASE.replace("\"rk4\"", "\"euler\""));
    let fine = run(&BASE
        .replace("\"rk4\"", "\"euler\"")
        .replace("dt = 1e-3", "dt = 5e-4"));
    let exact = run(BASE);
    let at_end = |r: &SimulationResult| *col(&r.series, "state.theta").last().unwrap();
    let ratio = (at_end(&coarse) - at_end(&exact)).abs() / (at_end(&fine) - at_end(&exact)).abs();
    assert!((ratio - 2.0).abs() < 0.05, "error ratio {ratio}");
}

#[test]
fn sampled_controller_holds_its_output() {
    let text = BASE.replace("[controller]\n", "[controller]\nsample_time = 0.01\n");
    let result = run(&text);
    let u = col(&result.series, "command.torque");
    // Piecewise constant over each 10-step period, and it does change between periods.
    for period in 0..299 {
        let chunk = &u[period * 10..period * 10 + 10];
        assert!(
            chunk.iter().all(|v| *v == chunk[0]),
            "period {period} not held"
        );
    }
    assert_ne!(u[0], u[10]);
    // The ZOH loop stays close to the continuous one (|λ| Ts ≈ 0.02).
    let continuous = run(BASE);
    let diff = col(&result.series, "state.theta")
        .iter()
        .zip(col(&continuous.series, "state.theta"))
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(diff < 5e-3 && diff > 1e-6, "ZOH deviation {diff}");
}

#[test]
fn discrete_differentiator_inside_a_continuous_loop() {
    let text = BASE.replace(
        "[derivative]\nkind = \"measured\"",
        "[derivative]\nkind = \"backward_difference\"\nsample_time = 0.005",
    );
    let result = run(&text);
    let d = col(&result.series, "error_rate.theta");
    let u = col(&result.series, "command.torque");
    // d held over 5 steps; u (continuous in e) changes inside a period.
    assert!(d[5..10].iter().all(|v| *v == d[5]));
    assert!(u[6] != u[7]);
    // d_k = (e_k − e_{k−1})/h: check one sample against the recorded error.
    let e = col(&result.series, "error.theta");
    assert!((d[50] - (e[50] - e[45]) / 0.005).abs() < 1e-12);
}

#[test]
fn third_order_filter_step_response() {
    let text = BASE.replace(
        "[[reference]]\nkind = \"constant\"\nvalue = 0.0",
        "[[reference]]\nkind = \"third_order_filter\"\npole = 5.0\ninput = { kind = \"constant\", value = 1.0 }",
    );
    let result = run(&text);
    let t = col(&result.series, "time");
    let r = col(&result.series, "reference.theta");
    for (ti, ri) in t.iter().zip(&r) {
        let at = 5.0 * ti;
        let exact = 1.0 - (-at).exp() * (1.0 + at + at * at / 2.0);
        assert!((ri - exact).abs() < 1e-10, "t = {ti}: {ri} vs {exact}");
    }
}

#[test]
fn seeded_noise_is_bounded_held_and_reproducible() {
    let text = BASE.replace(
        "[derivative]",
        "[sensor]\nnoise = { kind = \"uniform\", amplitude = 1e-3, sample_time = 0.002 }\n[derivative]",
    );
    let a = run(&text);
    let b = run(&text);
    assert_eq!(
        a.series.to_csv(),
        b.series.to_csv(),
        "same seed, same bytes"
    );
    let noise: Vec<f64> = col(&a.series, "measured.theta")
        .iter()
        .zip(col(&a.series, "output.theta"))
        .map(|(m, y)| m - y)
        .collect();
    assert!(noise.iter().all(|n| n.abs() <= 1e-3));
    assert!(noise.iter().any(|n| n.abs() > 5e-4));
    assert_eq!(noise[2], noise[3], "held between noise samples");
    let other = run(&text.replace("seed = 7", "seed = 8"));
    assert_ne!(a.series.to_csv(), other.series.to_csv());
}

#[test]
fn quantized_delayed_sensor() {
    let text = BASE.replace(
        "[derivative]",
        "[sensor]\nquantization = 0.01\nsample_time = 0.002\ndelay_samples = 3\n[derivative]",
    );
    let r = run(&text);
    let m = col(&r.series, "measured.theta");
    let y = col(&r.series, "output.theta");
    assert!(m
        .iter()
        .all(|v| ((v / 0.01).round() * 0.01 - v).abs() < 1e-12));
    // At step 100 the held measurement is the sample of step 100 − 3·2 = 94.
    assert_eq!(m[100], (y[94] / 0.01).round() * 0.01);
}

#[test]
fn actuator_saturation_and_first_order_lag() {
    let text = BASE.replace(
        "[controller]",
        "[actuator]\nsaturation = 0.5\ndynamics = { kind = \"first_order\", time_constant = 0.05 }\n[controller]",
    );
    let r = run(&text);
    let u = col(&r.series, "input.torque");
    assert!(u.iter().all(|v| v.abs() <= 0.5 + 1e-12));
    assert_eq!(u[0], 0.0, "the actuator starts at rest");
    let cmd = col(&r.series, "command.torque");
    assert!(cmd[0].abs() > 0.5, "the command itself is not clipped");
}

#[test]
fn rate_limit_is_respected() {
    let text = BASE.replace(
        "[controller]",
        "[actuator]\nrate_limit = 20.0\n[controller]",
    );
    let r = run(&text);
    let u = col(&r.series, "input.torque");
    for w in u.windows(2) {
        assert!((w[1] - w[0]).abs() <= 20.0 * 1e-3 + 1e-12);
    }
}

#[test]
fn divergence_stops_with_time_and_state() {
    // Positive feedback: the input gain flips the sign.
    let text = BASE
        .replace(
            "input_gain = { kind = \"plant\" }",
            "input_gain = { kind = \"constant\", values = [-50.0] }",
        )
        .replace("duration = 3.0", "duration = 60.0");
    let err = match load(&text).unwrap().run(&mut |_, _| {}) {
        Ok(_) => panic!("must diverge"),
        Err(e) => e,
    };
    assert!(err.state.starts_with("plant."), "{err}");
    assert!(err.value.abs() > 1e6);
    assert!(err.time > 0.0 && err.time < 60.0);
    assert_eq!(err.time, err.step as f64 * 1e-3);
    assert!(err.to_string().contains("diverged at t ="));
}

#[test]
fn invalid_scenarios_name_the_key() {
    let cases = [
        (
            BASE.replace("mass = 1.1", "mass = -1.1"),
            "plant.mass",
            "positive",
        ),
        (
            BASE.replace("inertia = 1.1", "inertia = nan"),
            "plant.inertia",
            "finite",
        ),
        (
            BASE.replace("[controller]\n", "[controller]\nsample_time = 0.0015\n"),
            "controller.sample_time",
            "multiple",
        ),
        (
            BASE.replace("kp = [4.0]", "kp = [4.0, 1.0]"),
            "controller.law.kp",
            "1 entries",
        ),
        (
            BASE.replace("kd = [1.0]", "kd = [-1.0]"),
            "controller.law.kd[0]",
            ">= 0",
        ),
        (
            BASE.replace("initial_state = [0.3, -0.2]", "initial_state = [0.3]"),
            "plant.initial_state",
            "theta, omega",
        ),
        (
            BASE.replace("duration = 3.0", "duration = 3.00005"),
            "simulation.duration",
            "multiple",
        ),
        (
            BASE.replace("[derivative]", "[sensor]\ndelay_samples = 2\n[derivative]"),
            "sensor.delay_samples",
            "sample_time",
        ),
        (
            BASE.replace(
                "[controller]",
                "[metrics]\nwindow = [2.0, 9.0]\n[controller]",
            ),
            "metrics.window",
            "duration",
        ),
    ];
    for (text, path, words) in cases {
        common::assert_refused(load(&text), path, words);
    }
    let err = match load(&BASE.replace("kind = \"pid\"", "kind = \"pid\"\nkpp = 1")) {
        Ok(_) => panic!("unknown key accepted"),
        Err(e) => e,
    };
    assert!(err.to_string().contains("kpp"), "{err}");
}

#[test]
fn metrics_are_finite_and_consistent() {
    let r = run(BASE);
    let m = &r.metrics.errors["theta"];
    assert!(
        (m.ame - 0.3).abs() < 1e-12,
        "the initial error is the largest"
    );
    assert!((m.sd * m.sd - m.mse).abs() < 1e-15);
    let u = &r.metrics.inputs["torque"];
    assert!(u.energy > 0.0 && u.peak > 0.0);
    let json = serde_json::to_string(&r.metrics).unwrap();
    // (Key names such as `step_info` contain "inf": look for values only.)
    assert!(!json.contains("NaN") && !json.contains(":inf") && !json.contains(":-inf"));
}
