//! Bad input is refused with its key path and a message that says what is valid; a run never
//! writes a non-finite value as a result (issue 15's findings, one test each).

use slidemode_sim::overrides::{apply, parse_assignment, KeyPath};
use slidemode_sim::scenario::ScenarioFile;
use slidemode_sim::{Job, ScenarioError};

fn scenario(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The scenario with `key=VALUE` applied. `--set` refuses a non-finite number itself; a scenario
/// file may still write `inf` or `nan`, so those are applied as the file would hold them, for
/// the scenario's own checks to judge.
fn with(name: &str, sets: &[&str]) -> toml::Table {
    let mut table: toml::Table = scenario(name).parse().unwrap();
    let overrides: Vec<_> = sets
        .iter()
        .map(|s| {
            parse_assignment(s).unwrap_or_else(|_| {
                let (k, v) = s.split_once('=').unwrap();
                let value: toml::Table = format!("v = {v}").parse().unwrap();
                (KeyPath::parse(k).unwrap(), value["v"].clone())
            })
        })
        .collect();
    apply(&mut table, &overrides).unwrap();
    table
}

fn refused(name: &str, sets: &[&str]) -> ScenarioError {
    match Job::from_table(with(name, sets)) {
        Ok(_) => panic!("{sets:?} was accepted"),
        Err(e) => e,
    }
}

#[test]
fn step_counts_are_bounded_and_never_saturate() {
    let e = refused("pendulum_pd", &["simulation.duration=1e30"]);
    assert_eq!(e.path, "simulation.duration");
    assert!(
        e.message.contains("1e34 steps") && e.message.contains("max_steps"),
        "{e}"
    );
    let e = refused("pendulum_pd", &["simulation.dt=1e-320"]);
    assert!(
        e.message.contains("too many steps") && e.message.len() < 200,
        "{e}"
    );
    // Raising the limit lets a long run through (validated, not run here).
    let job = Job::from_table(with(
        "pendulum_pd",
        &["simulation.duration=2e5", "simulation.max_steps=3000000000"],
    ))
    .unwrap();
    assert_eq!(job.steps(), 2_000_000_000);
    assert_eq!(job.record_size(), (100_000_001, 17));
    let e = refused("pendulum_pd", &["simulation.max_steps=0"]);
    assert_eq!(e.path, "simulation.max_steps");
}

#[test]
fn assumptions_are_validated_like_every_table() {
    let cases = [
        (
            "assumptions.disturbance_bound=-7.0",
            "assumptions.disturbance_bound",
            "≥ 0",
        ),
        (
            "assumptions.lipschitz=inf",
            "assumptions.lipschitz",
            "finite",
        ),
        (
            "assumptions.observer_p=1.5",
            "assumptions.observer_p",
            "(0, 1)",
        ),
        (
            "assumptions.observer_p=nan",
            "assumptions.observer_p",
            "NaN",
        ),
        (
            "assumptions.input_gain_min=2.0",
            "assumptions.input_gain_min",
            "min ≤ max",
        ),
        (
            "assumptions.input_gain_max=-1.0",
            "assumptions.input_gain_max",
            "> 0",
        ),
    ];
    for (set, path, words) in cases {
        let e = refused("dc_motor_pendulum_observer_pd", &[set]);
        assert_eq!(e.path, path, "{set}: {e}");
        assert!(e.message.contains(words), "{set}: {e}");
    }
}

#[test]
fn a_sample_time_longer_than_the_run_is_refused() {
    let e = refused(
        "dc_motor_pendulum_lab_smc",
        &["controller.sample_time=30.0"],
    );
    assert_eq!(e.path, "controller.sample_time");
    assert!(e.message.contains("longer than the run"), "{e}");
    let e = refused("dc_motor_pendulum_lab_smc", &["sensor.sample_time=30.0"]);
    assert_eq!(e.path, "sensor.sample_time");
}

#[test]
fn shape_mistakes_get_messages_that_say_what_is_expected() {
    let e = refused("pendulum_pd", &["plant.kind=3"]);
    assert_eq!(e.path, "plant.kind");
    assert!(
        e.message.contains("must be a string naming the kind"),
        "{e}"
    );
    let text = scenario("pendulum_pd");
    let e = ScenarioFile::from_toml(&text.replace("[simulation]", "[[simulation]]")).unwrap_err();
    assert_eq!(e.path, "simulation");
    assert!(e.message.contains("one [simulation] table"), "{e}");
    let e = ScenarioFile::from_toml(&text.replace("[[reference]]", "[reference]")).unwrap_err();
    assert_eq!(e.path, "reference");
    assert!(e.message.contains("write [[reference]]"), "{e}");
    let e = refused("pendulum_pd", &["derivative.sample_time=1.5e-4"]);
    assert!(e.message.contains("e.g. 0.0001 or 0.0002"), "{e}");
}

#[test]
fn a_non_finite_command_is_a_divergence_with_partial_metrics() {
    // The states stay finite; the applied voltage does not.
    let sim = match Job::from_table(with(
        "electropneumatic_astw",
        &["controller.law.error_gain=[1e308]"],
    ))
    .unwrap()
    {
        Job::ClosedLoop(s) => s,
        Job::Differentiation(_) => unreachable!(),
    };
    let e = sim.run_metrics(&mut |_, _| {}).unwrap_err();
    assert_eq!(e.kind, slidemode_sim::DivergenceKind::Signal, "{e}");
    assert!(!e.value.is_finite());
    assert!(e.to_string().contains("signal `"), "{e}");
    let partial = e.partial.expect("partial metrics");
    assert_eq!(partial.steps, e.step);
}

#[test]
fn a_metric_that_overflows_is_reported_not_written_as_null() {
    // Fuzz finding (seed 42): a reference of 1e308 keeps every sample finite, but the error's
    // integrals overflow.
    let sim = match Job::from_table(with(
        "pendulum_twisting",
        &[
            "reference[0].value=1e308",
            "simulation.duration=0.04",
            "metrics.final_window=0.01",
        ],
    ))
    .unwrap()
    {
        Job::ClosedLoop(s) => s,
        Job::Differentiation(_) => unreachable!(),
    };
    let e = sim.run_metrics(&mut |_, _| {}).unwrap_err();
    assert_eq!(e.kind, slidemode_sim::DivergenceKind::Metric, "{e}");
    assert!(e.state.starts_with("output.theta."), "{e}");
    assert!(e.to_string().contains("overflowed"), "{e}");
}

#[test]
fn a_non_finite_signal_ends_a_differentiation_study() {
    // Fuzz finding (seed 42, case 39154): a chirp starting at -1e308 rad/s has a finite value
    // but infinite derivatives; the study stops instead of recording them.
    let mut table = with(
        "differentiation_chirp_quantized",
        &[
            "simulation.duration=0.04",
            "signal.initial_angular_frequency=-1e308",
        ],
    );
    table["metrics"].as_table_mut().unwrap().remove("window");
    let e = Job::from_table(table)
        .unwrap()
        .run(&mut |_, _| {})
        .unwrap_err();
    assert_eq!(e.kind, slidemode_sim::DivergenceKind::Signal, "{e}");
    assert!(e.state.starts_with("signal.d"), "{e}");
}
