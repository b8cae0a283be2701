//! The H1–H6 laws in the loop, from their `slidemode new` templates: each runs continuous and
//! sampled and regulates; misuse is refused with its key path; `slidemode check` evaluates
//! their conditions and bounds.

use slidemode_sim::check::check;
use slidemode_sim::template::template;
use slidemode_sim::{Job, JobOutput, ScenarioFile};

/// `law`'s template with `edits` applied (`(from, to)` text replacements).
fn text(law: &str, edits: &[(&str, &str)]) -> String {
    let mut t = template(law).unwrap();
    for (from, to) in edits {
        assert!(t.contains(from), "{law}: no `{from}` in\n{t}");
        t = t.replacen(from, to, 1);
    }
    t
}

fn steady_state(t: &str) -> f64 {
    let job = Job::from_toml(t).unwrap_or_else(|e| panic!("{e}\n{t}"));
    let JobOutput::ClosedLoop(r) = job.run(&mut |_, _| {}).unwrap() else {
        panic!("closed loop expected")
    };
    r.metrics.errors["x1"].steady_state_max_abs
}

const SAMPLED: (&str, &str) = ("# sample_time = 1e-3", "sample_time = 1e-3");

#[test]
fn every_new_law_regulates_continuous_and_sampled() {
    let implicit = (
        "# discretization = \"implicit_euler\"",
        "discretization = \"implicit_euler\"",
    );
    let explicit = (
        "# discretization = \"implicit_euler\"",
        "discretization = \"explicit_euler\"",
    );
    let gain = ("# gain = [4.0]", "gain = [4.0]");
    type Edits<'a> = Vec<(&'a str, &'a str)>;
    let cases: Vec<(&str, Edits, f64)> = vec![
        ("quasi_continuous", vec![], 1e-6),
        ("quasi_continuous", vec![SAMPLED], 1e-4),
        ("nested", vec![], 1e-6),
        ("nested", vec![SAMPLED], 1e-4),
        ("fixed_time", vec![gain], 1e-4),
        ("fixed_time", vec![gain, SAMPLED, implicit], 1e-3),
        ("fixed_time", vec![gain, SAMPLED, explicit], 1e-3),
        ("discrete_reaching", vec![], 1e-3),
        ("dynamic", vec![], 1e-3),
        ("dynamic", vec![SAMPLED, implicit], 1e-3),
        ("lqr", vec![], 0.05),
        ("lqr", vec![SAMPLED], 0.05),
    ];
    for (law, edits, bound) in cases {
        let e = steady_state(&text(law, &edits));
        assert!(
            e < bound,
            "{law} {edits:?}: steady-state |e| = {e:.3e} >= {bound:.1e}"
        );
    }
}

#[test]
fn lqr_is_the_linear_baseline_the_sliding_laws_beat() {
    // Same plant and disturbance: the LQR leaves the disturbance's trace, the HOSM law does not.
    let lqr = steady_state(&text("lqr", &[]));
    let qc = steady_state(&text("quasi_continuous", &[]));
    assert!(
        lqr > 1e-3 && qc < 1e-3 * lqr,
        "lqr {lqr:.3e}, quasi-continuous {qc:.3e}"
    );
}

#[test]
fn misuse_is_refused_with_the_key_path() {
    let cases = [
        (
            text("quasi_continuous", &[("# order = 2", "order = 3")]),
            "controller.law.order",
        ),
        (
            text("nested", &[("# betas = [1.0]", "betas = [1.0, 2.0]")]),
            "controller.law.betas",
        ),
        (
            text("nested", &[("alpha = [4.0]", "alpha = [-4.0]")]),
            "controller.law.alpha[0]",
        ),
        (
            text("fixed_time", &[("# mu = [1.0]", "mu = [1.0]")]),
            "controller.law.mu",
        ),
        (
            text("fixed_time", &[("p = [0.5]", "p = [1.5]")]),
            "controller.law.p[0]",
        ),
        (
            text(
                "fixed_time",
                &[(
                    "# variant = \"polyakov\"",
                    "variant = \"uniform_super_twisting\"",
                )],
            ),
            "controller.law.p",
        ),
        (
            text(
                "fixed_time",
                &[
                    ("p = [0.5]\n", ""),
                    ("q = [1.5]\n", ""),
                    (
                        "# variant = \"polyakov\"",
                        "variant = \"uniform_super_twisting\"\nmu = [1.0]",
                    ),
                    SAMPLED,
                    (
                        "# discretization = \"implicit_euler\"",
                        "discretization = \"implicit_euler\"",
                    ),
                ],
            ),
            "controller.law.discretization",
        ),
        (
            text("discrete_reaching", &[("q = [10.0]", "q = [2000.0]")]),
            "controller.law.q[0]",
        ),
        (
            text(
                "discrete_reaching",
                &[("sample_time = 1e-3   # the law is discrete by design\n", "")],
            ),
            "controller.law.kind",
        ),
        (
            text("lqr", &[("q_error = [100.0]", "q_error = [0.0]")]),
            "controller.law.q_error[0]",
        ),
        (text("dynamic", &[SAMPLED]), "controller.law.discretization"),
    ];
    for (t, path) in cases {
        let err = Job::from_toml(&t).map(|_| ()).expect_err(path);
        assert_eq!(err.path, path, "{err}");
    }
}

#[test]
fn check_evaluates_the_new_laws_conditions_and_bounds() {
    let rows = |t: &str| check(&ScenarioFile::from_toml(t).unwrap());
    // Fixed-time: Polyakov's bound and the least bound for k1 = k2 = 2, p = 1/2, q = 3/2.
    let r = rows(&text("fixed_time", &[("# gain = [4.0]", "gain = [4.0]")]));
    let bound = r.iter().find(|r| r.id == "fixed_time_bound").unwrap();
    assert!((bound.rhs.unwrap() - 2.0).abs() < 1e-12, "{bound:?}");
    let least = r.iter().find(|r| r.id == "fixed_time_least_bound").unwrap();
    assert!(
        (least.rhs.unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
        "{least:?}"
    );
    // HOSM: alpha K_m > C with the stated bound.
    let with_c = |law: &str| {
        format!(
            "{}\n[assumptions]\ndisturbance_bound = 1.5\n",
            text(law, &[])
        )
    };
    let r = rows(&with_c("nested"));
    assert!(r
        .iter()
        .any(|r| r.id == "hosm_alpha" && r.verdict == "holds"));
    assert!(
        r.iter()
            .any(|r| r.id == "nested_r2" && r.verdict == "holds"),
        "{r:?}"
    );
    // Discrete reaching: the band.
    let r = rows(&text("discrete_reaching", &[]));
    let band = r.iter().find(|r| r.id == "discrete_reaching_band").unwrap();
    assert!((band.rhs.unwrap() - 1e-3 / (1.0 - 1e-2)).abs() < 1e-15);
    // LQR: K of the CARE for Q = diag(100, 10), R = 1: (10, sqrt(30)).
    let r = rows(&text("lqr", &[]));
    let k = r.iter().find(|r| r.id == "lqr_k_rate").unwrap();
    assert!((k.rhs.unwrap() - 30.0_f64.sqrt()).abs() < 1e-12);
    // Uniform super-twisting: said to be unchecked.
    let r = rows(&text(
        "fixed_time",
        &[
            ("p = [0.5]\n", ""),
            ("q = [1.5]\n", ""),
            (
                "# variant = \"polyakov\"",
                "variant = \"uniform_super_twisting\"\nmu = [1.0]",
            ),
        ],
    ));
    assert!(r
        .iter()
        .any(|r| r.id == "uniform_sta_gains" && r.verdict == "not_checkable"));
}

/// The pendulum PD example with `derivative` as its derivative source.
fn pendulum_with(derivative: &str) -> String {
    let t = std::fs::read_to_string(format!(
        "{}/../../scenarios/pendulum_pd.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let old = "[derivative]\nkind = \"backward_difference\"\nsample_time = 1e-3\n";
    assert!(t.contains(old));
    t.replace(old, &format!("[derivative]\n{derivative}\n"))
        .replace("duration = 20.0", "duration = 6.0")
        .replace("final_window = 5.0", "final_window = 2.0")
}

fn run_pendulum(derivative: &str) -> slidemode_sim::SimulationResult {
    let t = pendulum_with(derivative);
    let job = Job::from_toml(&t).unwrap_or_else(|e| panic!("{e}\n{t}"));
    let JobOutput::ClosedLoop(r) = job.run(&mut |_, _| {}).unwrap() else {
        panic!("closed loop expected")
    };
    r
}

#[test]
fn high_gain_observer_feeds_the_loop_and_its_saturation_tames_the_peaking() {
    let measured = run_pendulum("kind = \"measured\"").metrics.errors["theta"].steady_state_max_abs;
    // b = 1/J: the model x2' = u/J (the law's u is a torque through input_gain = plant); the
    // unmodelled gravity and η make the estimate's error O(ε): the loop approaches the ideal
    // sensor's as ε shrinks, continuous and sampled (Tustin at 1 ms, even at h = 2ε).
    for sampled in ["", "sample_time = 1e-3"] {
        let e = |eps: f64| {
            let hgo = format!("kind = \"high_gain_observer\"\nepsilon = {eps}\ninput_gain = 0.9090909090909091\n{sampled}");
            run_pendulum(&hgo).metrics.errors["theta"].steady_state_max_abs
        };
        let (coarse, mid, fine) = (e(0.01), e(0.002), e(0.0005));
        assert!(
            coarse > mid && mid > fine,
            "{sampled:?}: {coarse} {mid} {fine}"
        );
        assert!(
            (fine - measured).abs() < 0.15 * measured,
            "{sampled:?}: {fine} vs measured {measured}"
        );
    }
    // Wrong start x̂(0) = (0, 0) against θ(0) = −1: the raw estimate peaks at ~1/ε; the
    // controller's copy stays within M = 5. (The default start, x̂1(0) = y(0), does not peak.)
    let r = run_pendulum(
        "kind = \"high_gain_observer\"\nepsilon = 0.005\nestimate_limit = 5.0\nstart = \"zero\"",
    );
    let raw = r.series.column("derivative.theta.raw_rate").unwrap();
    let rate = r.series.column("derivative.theta.rate").unwrap();
    let peak = raw.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(peak > 50.0, "peaking {peak}");
    assert!(rate.iter().all(|v| v.abs() <= 5.0));
    let first =
        run_pendulum("kind = \"high_gain_observer\"\nepsilon = 0.005\nestimate_limit = 5.0");
    let raw = first.series.column("derivative.theta.raw_rate").unwrap();
    let calm = raw.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(
        calm < 0.2 * peak,
        "first-sample start {calm} vs zero start {peak}"
    );
    // A bad parameter is named with its key path.
    let bad = Job::from_toml(&pendulum_with(
        "kind = \"high_gain_observer\"\nepsilon = 0.0",
    ))
    .map(|_| ())
    .unwrap_err();
    assert_eq!(bad.path, "derivative.epsilon");
}

#[test]
fn hierarchical_positions_the_crane_and_damps_its_swing() {
    let crane = std::fs::read_to_string(format!(
        "{}/../../scenarios/crane_hierarchical.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    for sampled in [false, true] {
        let t = if sampled {
            crane.replace("# sample_time = 1e-3", "sample_time = 1e-3")
        } else {
            crane.clone()
        };
        let job = Job::from_toml(&t).unwrap();
        let JobOutput::ClosedLoop(r) = job.run(&mut |_, _| {}).unwrap() else {
            panic!("closed loop expected")
        };
        let e = &r.metrics.errors;
        assert!(
            e["position"].steady_state_max_abs < 0.01 && e["swing"].steady_state_max_abs < 0.01,
            "{sampled}: {e:?}"
        );
        // S reaches 0 (its band under the held input), and the model never went singular.
        let s = r.series.column("controller.position.aggregate").unwrap();
        let late = &s[s.len() * 3 / 4..];
        assert!(
            late.iter().all(|v| v.abs() < 1e-2),
            "{sampled}: S = {:?}",
            late.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
        );
        assert!(r
            .series
            .column("controller.swing.singular")
            .unwrap()
            .iter()
            .all(|v| *v == 0.0));
    }
    // Misuse: one output measured, an input gain, a zero switching gain.
    let cases = [
        (
            crane
                .replace("output = \"both\"", "output = \"position\"")
                .replace(
                    "[[reference]]\nkind = \"constant\"    # no swing\nvalue = 0.0\n",
                    "",
                ),
            "controller.law.kind",
        ),
        (
            crane.replace(
                "[controller]\n",
                "[controller]\ninput_gain = { kind = \"plant\" }\n",
            ),
            "controller.input_gain",
        ),
        (
            crane.replace("eta = 0.5", "eta = 0.0"),
            "controller.law.eta",
        ),
    ];
    for (t, path) in cases {
        let err = Job::from_toml(&t).map(|_| ()).expect_err(path);
        assert_eq!(err.path, path, "{err}");
    }
}

#[test]
fn disturbance_observer_compensation_removes_what_the_pd_leaves() {
    // O1 on the pendulum (model theta'' = u/J, l = 50 1/s): subtracting d-hat from the PD's
    // acceleration command rejects gravity and eta, which the PD alone leaves (0.048 rad).
    let dob = "kind = \"disturbance_observer\"\nbandwidth = 50.0\ninput_gain = 0.9090909090909091";
    let with = |comp: bool, sampled: &str| {
        // The full 20 s: the PD's slow pole (-1.3 1/s) sets how fast the error decays once the
        // disturbance is cancelled.
        let t = pendulum_with(&format!("{dob}\n{sampled}"))
            .replace("duration = 6.0", "duration = 20.0")
            .replace("final_window = 2.0", "final_window = 5.0")
            .replace(
                "input_gain = { kind = \"plant\" }",
                &format!("input_gain = {{ kind = \"plant\" }}\ndisturbance_compensation = {comp}"),
            );
        let job = Job::from_toml(&t).unwrap_or_else(|e| panic!("{e}\n{t}"));
        let JobOutput::ClosedLoop(r) = job.run(&mut |_, _| {}).unwrap() else {
            panic!()
        };
        r
    };
    for sampled in ["", "sample_time = 1e-3"] {
        let plain = with(false, sampled).metrics.errors["theta"].steady_state_max_abs;
        let r = with(true, sampled);
        let composite = r.metrics.errors["theta"].steady_state_max_abs;
        assert!(
            composite < 0.02 * plain,
            "{sampled:?}: {composite} vs {plain}"
        );
        // d-hat is recorded with the run and starts at 0 (z(0) = -l theta'(0), no l theta'(0)
        // kick from the initial velocity of 3 rad/s).
        let d_hat = r.series.column("derivative.theta.disturbance").unwrap();
        assert!(d_hat.iter().all(|v| v.is_finite()));
        assert!(d_hat[0].abs() < 1e-12, "{}", d_hat[0]);
    }
    // The compensation needs the observer and the plant's input gain.
    let t = pendulum_with("kind = \"measured\"").replace(
        "input_gain = { kind = \"plant\" }",
        "input_gain = { kind = \"plant\" }\ndisturbance_compensation = true",
    );
    assert_eq!(
        Job::from_toml(&t).map(|_| ()).unwrap_err().path,
        "controller.disturbance_compensation"
    );
    let t = pendulum_with(dob).replace(
        "input_gain = { kind = \"plant\" }",
        "disturbance_compensation = true",
    );
    assert_eq!(
        Job::from_toml(&t).map(|_| ()).unwrap_err().path,
        "controller.disturbance_compensation"
    );
}

#[test]
fn hierarchical_variants_reach_their_surfaces_on_the_crane() {
    let crane = std::fs::read_to_string(format!(
        "{}/../../scenarios/crane_hierarchical.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let run = |variant: &str, c1: f64, c2: f64, alpha: f64| {
        let t = crane
            .replace(
                "kind = \"hierarchical\"",
                &format!("kind = \"hierarchical\"\nvariant = \"{variant}\""),
            )
            .replace("c1 = 1.0", &format!("c1 = {c1}"))
            .replace("c2 = 12.0", &format!("c2 = {c2}"))
            .replace("alpha = -3.0", &format!("alpha = {alpha}"));
        let job = Job::from_toml(&t).unwrap_or_else(|e| panic!("{e}"));
        let JobOutput::ClosedLoop(r) = job.run(&mut |_, _| {}).unwrap() else {
            panic!()
        };
        r
    };
    // Incremental (derived structure): with c1 < 0 it positions the trolley and damps the swing.
    let r = run("incremental", -4.0, 4.0, 3.0);
    let worst = r
        .metrics
        .errors
        .values()
        .map(|e| e.steady_state_max_abs)
        .fold(0.0, f64::max);
    assert!(worst < 2e-3, "incremental: {worst}");
    // Combining (derived structure): its surface is reached, but s = 0 leaves theta = -c1 x
    // free to drift: no tried gain regulated both outputs (a finding, not a tuning).
    let r = run("combining", 4.0, 0.5, -3.0);
    let s = r.series.column("controller.position.aggregate").unwrap();
    assert!(s[s.len() * 3 / 4..].iter().all(|v| v.abs() < 1e-2));
    assert!(r.metrics.errors["swing"].steady_state_max_abs > 1e-2);
}

#[test]
fn third_order_sliding_reads_the_levant_second_derivative() {
    let t = std::fs::read_to_string(format!(
        "{}/../../scenarios/triple_integrator_quasi_continuous.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    for law in ["quasi_continuous", "nested"] {
        let text = t.replace("kind = \"quasi_continuous\"", &format!("kind = \"{law}\""));
        let job = Job::from_toml(&text).unwrap();
        let JobOutput::ClosedLoop(r) = job.run(&mut |_, _| {}).unwrap() else {
            panic!()
        };
        let e = r.metrics.errors["x1"].steady_state_max_abs;
        assert!(e < 1e-3, "{law}: {e}");
    }
    // Without e'' (an ideal rate sensor gives e' only) order 3 is refused with the reason.
    let measured = t.replace(
        "kind = \"levant\"\norder = 2\nlipschitz = 50.0       # |e'''| = |u + d| <= alpha + 0.5",
        "kind = \"measured\"",
    );
    assert!(measured.contains("kind = \"measured\""));
    let err = Job::from_toml(&measured).map(|_| ()).unwrap_err();
    assert_eq!(err.path, "controller.law.order");
    assert!(err.message.contains("levant"), "{err}");
}
