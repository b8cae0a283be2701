//! Every controller can be named in a scenario and runs in the continuous and the sampled-data
//! loop; discrete-only laws and missing discretizations are refused with their key path.

mod common;

use slidemode_sim::{Job, JobOutput};

fn base() -> String {
    std::fs::read_to_string(format!(
        "{}/../../scenarios/pendulum_pd.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replace("duration = 20.0", "duration = 10.0")
    .replace("final_window = 5.0", "final_window = 2.0")
}

/// The pendulum scenario with `law` as `[controller.law]` and, if given, a controller period.
fn with_law(law: &str, sample_time: Option<f64>) -> String {
    let text = base();
    let start = text.find("[controller.law]").unwrap();
    let end = text.find("[metrics]").unwrap();
    let controller = match sample_time {
        Some(ts) => {
            format!("[controller]\nsample_time = {ts}\ninput_gain = {{ kind = \"plant\" }}\n\n")
        }
        None => "[controller]\ninput_gain = { kind = \"plant\" }\n\n".to_string(),
    };
    let head = &text[..text.find("[controller]").unwrap()];
    format!(
        "{head}{controller}[controller.law]\n{law}\n\n{}",
        &text[end..]
    )
    .replace(&text[start..start], "")
}

fn steady_state_error(text: &str) -> f64 {
    let out = Job::from_toml(text)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
        .run(&mut |_, _| {})
        .unwrap_or_else(|e| panic!("{e}"));
    let JobOutput::ClosedLoop(r) = out else {
        panic!("closed loop expected")
    };
    let json = serde_json::to_string(&r.metrics).unwrap();
    assert!(!json.contains("NaN"));
    r.metrics.errors["theta"].steady_state_max_abs
}

const LAWS: &[(&str, &str, bool)] = &[
    ("super_twisting", "kind = \"super_twisting\"\nk1 = [20.0]\nk2 = [60.0]\nerror_gain = [5.0]\nrate_gain = [1.0]", true),
    (
        "adaptive_super_twisting",
        "kind = \"adaptive_super_twisting\"\nepsilon = 1.0\ngamma1 = 2.0\nomega1 = 200.0\nalpha_min = 0.01\neta = 0.01\nmu = 0.7\nalpha_initial = 0.01\nerror_gain = [5.0]\nrate_gain = [1.0]",
        // Seed 002's band μ = 0.7 on σ = 5e + ė is wide for this plant: the promise is |σ| ≤ μ,
        // so |e| ≤ μ/5 = 0.14 rad in steady state, checked below.
        false,
    ),
    ("sliding_pd", "kind = \"sliding_pd\"\nkp = [60.0]\nkd = [49.0]\nk_sign = [20.0]\nerror_gain = [1.0]\nrate_gain = [0.0]", true),
    (
        "pd_uncertainty_estimator",
        "kind = \"pd_uncertainty_estimator\"\nkp = [16.0]\nkd = [8.4]\nf0 = [0.16]\ntanh_slope = [40.0]\nkm = [12000.0]\nk = [20.0]",
        true,
    ),
];

#[test]
fn every_law_runs_continuous_and_sampled_and_regulates() {
    for (name, law, robust) in LAWS {
        let continuous = steady_state_error(&with_law(law, None));
        let law_sampled = if matches!(*name, "super_twisting" | "pd_uncertainty_estimator") {
            format!("{law}\ndiscretization = \"implicit_euler\"")
        } else {
            law.to_string()
        };
        let sampled = steady_state_error(&with_law(&law_sampled, Some(1e-3)));
        println!(
            "{name}: steady-state max |e| continuous {continuous:.3e}, sampled 1 ms {sampled:.3e}"
        );
        if *name == "adaptive_super_twisting" {
            assert!(
                continuous <= 0.14 && sampled <= 0.14,
                "{name}: {continuous}, {sampled}"
            );
        }
        if *robust {
            // All of them reject the pendulum's gravity and η, which plain PD cannot (0.048 rad).
            assert!(
                continuous < 2e-2 && sampled < 2e-2,
                "{name}: {continuous}, {sampled}"
            );
        }
    }
    // Adaptive twisting: discrete by design, on σ = e with ė from the backward difference.
    let at = "kind = \"adaptive_twisting\"\nwindow = 10\nmu = 50.0\nlambda = 20.0\nlambda_m = 20.0\nq = 8.0\nk_m = 50.0\nk_mm = 1.0\nbeta = 0.6666666666666666\nk_initial = 1.0";
    let e = steady_state_error(&with_law(at, Some(1e-3)));
    println!("adaptive_twisting: steady-state max |e| {e:.3e}");
    assert!(e < 2e-2, "{e}");
}

#[test]
fn misuse_is_refused_with_the_key_path() {
    let at = "kind = \"adaptive_twisting\"\nwindow = 10\nmu = 50.0\nlambda = 20.0\nlambda_m = 20.0\nq = 8.0\nk_m = 50.0\nk_mm = 1.0\nbeta = 0.6666666666666666\nk_initial = 1.0";
    let cases = [
        (
            with_law(at, None),
            "controller.law.kind",
            "discrete by design",
        ),
        (
            with_law(
                &at.replace("beta = 0.6666666666666666", "beta = 1.0"),
                Some(1e-3),
            ),
            "controller.law.beta",
            "[0.5,",
        ),
        (
            with_law(&at.replace("q = 8.0", "q = 0.5"), Some(1e-3)),
            "controller.law.q",
            "greater",
        ),
        (
            with_law(LAWS[0].1, Some(1e-3)),
            "controller.law.discretization",
            "needed",
        ),
        (
            with_law(
                &format!("{}\ndiscretization = \"implicit_euler\"", LAWS[0].1),
                None,
            ),
            "controller.law.discretization",
            "only with",
        ),
        (
            with_law(&LAWS[0].1.replace("k2 = [60.0]", "k2 = [-1.0]"), None),
            "controller.law.k2[0]",
            "positive",
        ),
        (
            with_law(&LAWS[3].1.replace("kp = [16.0]", "kp = [100.0]"), None),
            "controller.law.kd[0]",
            "4 kp",
        ),
        (
            with_law(&LAWS[1].1.replace("mu = 0.7", "mu = nan"), None),
            "controller.law.mu",
            "finite",
        ),
    ];
    for (text, path, words) in cases {
        common::assert_refused(Job::from_toml(&text), path, words);
    }
}

#[test]
fn pneumatic_pre_feedback_is_validated() {
    let text = std::fs::read_to_string(format!(
        "{}/../../scenarios/electropneumatic_astw.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    // Through the load's ramp (3 s to 3.5 s): with the differenced velocity it keeps |e| within a
    // centimetre (4.8 mm measured); with the control model's acceleration, blind to the load, the
    // piston is pushed to its end stop (7 cm).
    let short = text
        .replace("duration = 6.0", "duration = 4.5")
        .replace("window = [1.0, 6.0]", "window = [1.0, 4.5]")
        .replace("final_window = 2.0", "final_window = 1.0");
    let ame = |t: &str| {
        let r = slidemode_sim::load(t).unwrap().run(&mut |_, _| {}).unwrap();
        r.metrics.errors["position"].ame
    };
    let differenced = ame(&short);
    assert!(differenced < 1e-2, "{differenced}");
    let model = ame(&short.replace(
        "acceleration = \"velocity_difference\"",
        "acceleration = \"control_model\"",
    ));
    assert!(model > 3.0 * differenced, "{model} vs {differenced}");
    let cases = [
        (text.replace("[controller.pre_feedback]", "[controller.pre_feedback]\nmass_factor = -1.0"), "controller.pre_feedback.mass_factor"),
        (text.replace("natural_frequency = 50.0", "natural_frequency = 0.0"), "controller.pre_feedback.sliding_variable.natural_frequency"),
        (text.replace("[controller]\nsample_time = 1e-3\n", "[controller]\n"), "controller.pre_feedback.acceleration"),
        (text.replace("sample_time = 1e-3\n\n[controller.pre_feedback]", "sample_time = 1e-3\ninput_gain = { kind = \"constant\", values = [1.0] }\n\n[controller.pre_feedback]"), "controller.pre_feedback"),
    ];
    for (t, path) in cases {
        common::assert_refused(slidemode_sim::load(&t), path, "");
    }
    // The pneumatic pre-feedback on a pendulum is refused.
    let pendulum = base().replace("[controller.law]", "[controller.pre_feedback]\nkind = \"pneumatic\"\nsliding_variable = { kind = \"taleb2013\", slope = 30.0 }\n\n[controller.law]");
    let err = match slidemode_sim::load(&pendulum.replace(
        "input_gain = { kind = \"plant\" }   # premultiply by J\n",
        "",
    )) {
        Ok(_) => panic!("accepted"),
        Err(e) => e,
    };
    assert!(err.message.contains("electropneumatic_actuator"), "{err}");
}
