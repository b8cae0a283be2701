//! Batches and sweeps: determinism across threads, run counts and order, seeds, every sweep
//! file error, and failed variants recorded as rows.

use slidemode_sim::batch::{Batch, BatchOptions, NoHook, RunStatus, Variant};
use slidemode_sim::overrides::KeyPath;
use slidemode_sim::sweep::{Sweep, SweepResult, SweepSpec};

/// The pendulum PD loop of seed 000, cut to 0.3 s, with a noisy sensor so that seeds matter.
fn scenario() -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/pendulum_pd.toml"
    ))
    .unwrap();
    text.replace("duration = 20.0", "duration = 0.3")
        .replace("final_window = 5.0", "final_window = 0.1")
        .replace(
            "[derivative]",
            "[sensor]\nnoise = { kind = \"uniform\", amplitude = 1e-3, sample_time = 1e-3 }\n\n[derivative]",
        )
}

fn run(sweep: &str, threads: usize) -> SweepResult {
    let s = Sweep::from_toml(&scenario(), sweep).unwrap_or_else(|(_, e)| panic!("{e}"));
    let options = BatchOptions {
        threads,
        record_runs: 3,
        record_rows: 50,
        ..BatchOptions::default()
    };
    s.run(&options, &NoHook).unwrap()
}

const GRID_AND_DRAWS: &str = r#"
runs = 4
seed = 11
[[parameter]]
key = "controller.law.kp[0]"
values = [60.0, 110.0, 160.0]
[[parameter]]
key = "plant.mass"
relative = 0.2
[[parameter]]
key = "controller.law.kd[0]"
values = [40.0, 85.0]
"#;

#[test]
fn results_do_not_depend_on_threads_or_repetition() {
    let one = run(GRID_AND_DRAWS, 1);
    let two = run(GRID_AND_DRAWS, 2);
    let again = run(GRID_AND_DRAWS, 2);
    assert_eq!(one, two);
    assert_eq!(two, again);
    assert_eq!(one.summary_csv(), two.summary_csv());
    assert_eq!(one.summary_json(), again.summary_json());
    assert!(one.outcomes.iter().all(|o| o.status == RunStatus::Ok));
}

#[test]
fn grid_axes_multiply_with_draws_in_run_order() {
    let r = run(GRID_AND_DRAWS, 2);
    assert_eq!(r.outcomes.len(), 3 * 2 * 4);
    // Run i = g * runs + j, the first axis slowest.
    for (i, p) in r.points.iter().enumerate() {
        assert_eq!(p.run, i);
        assert_eq!(p.draw, i % 4);
        let g = i / 4;
        assert_eq!(p.grid, vec![g / 2, g % 2]);
        assert_eq!(p.values[0].as_float(), Some([60.0, 110.0, 160.0][g / 2]));
        assert_eq!(p.values[2].as_float(), Some([40.0, 85.0][g % 2]));
        let m = p.values[1].as_float().unwrap();
        assert!((1.1 * 0.8..=1.1 * 1.2).contains(&m), "{m}");
    }
    // Common draws: every grid point sees the same masses and noise seeds.
    for p in &r.points {
        let first = &r.points[p.draw];
        assert_eq!(p.values[1], first.values[1]);
        assert_eq!(r.outcomes[p.run].seed, r.outcomes[first.run].seed);
    }
    // Distinct draws differ, and their metrics with them.
    assert_ne!(r.points[0].values[1], r.points[1].values[1]);
    assert_ne!(r.outcomes[0].metrics, r.outcomes[1].metrics);
    // The CSV: a header and one row per run, parameters named by their keys.
    let csv = r.summary_csv();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with(
        "run,controller.law.kp[0],plant.mass,controller.law.kd[0],seed,status,message,output.theta.ame,"
    ));
    assert!(header.contains(",input.torque.energy,"), "{header}");
    assert_eq!(lines.count(), 24);
    // The first three runs keep a bounded record, the others none.
    assert!(r.outcomes[..3]
        .iter()
        .all(|o| o.record.as_ref().unwrap().rows() <= 50));
    assert!(r.outcomes[3..].iter().all(|o| o.record.is_none()));
}

#[test]
fn independent_draws_and_pure_grids() {
    let independent = run(
        &GRID_AND_DRAWS.replace("seed = 11", "seed = 11\ncommon_draws = false"),
        2,
    );
    assert_ne!(
        independent.points[0].values[1],
        independent.points[4].values[1]
    );
    // A pure grid keeps the scenario's seed: each point is `slidemode run` with its values.
    let grid = run(
        "[[parameter]]\nkey = \"controller.law.kp[0]\"\nvalues = [110.0, 160.0]\n",
        2,
    );
    assert_eq!(grid.outcomes.len(), 2);
    assert!(grid.outcomes.iter().all(|o| o.seed == Some(1)));
    let single = slidemode_sim::load(&scenario())
        .unwrap()
        .run_metrics(&mut |_, _| {})
        .unwrap();
    assert_eq!(grid.outcomes[0].metrics.as_ref(), Some(&single));
    // Seeds only: a Monte-Carlo over sensor noise.
    let seeds = run("runs = 5\nseed = 2\n", 2);
    let distinct: std::collections::BTreeSet<_> = seeds.outcomes.iter().map(|o| o.seed).collect();
    assert_eq!(distinct.len(), 5);
    assert!(seeds
        .outcomes
        .iter()
        .all(|o| o.seed.unwrap() <= i64::MAX as u64));
}

#[test]
fn failed_variants_are_rows_not_aborts() {
    let r = run(
        r#"
[[parameter]]
key = "simulation.divergence_bound"
values = [1e6, 2.0]
[[parameter]]
key = "plant.mass"
values = [1.1, -1.0]
"#,
        2,
    );
    let status: Vec<RunStatus> = r.outcomes.iter().map(|o| o.status).collect();
    assert_eq!(
        status,
        [
            RunStatus::Ok,
            RunStatus::Refused,
            RunStatus::Diverged,
            RunStatus::Refused
        ]
    );
    assert!(
        r.outcomes[1].message.contains("`plant.mass`"),
        "{}",
        r.outcomes[1].message
    );
    assert!(
        r.outcomes[2].message.contains("diverged"),
        "{}",
        r.outcomes[2].message
    );
    let csv = r.summary_csv();
    let row = csv.lines().nth(3).unwrap();
    assert!(row.starts_with("2,2,1.1,1,diverged,"), "{row}");
    // No metric of a failed run is written, as a number or as NaN.
    assert!(row.ends_with(",,,"), "{row}");
    // The header names columns such as `…step_info…`: look at the cells only.
    assert!(csv
        .lines()
        .skip(1)
        .all(|l| !l.contains("NaN") && !l.contains("inf")));
    assert_eq!(r.counts()["diverged"], 1);
    assert_eq!(r.counts()["refused"], 2);
}

#[test]
fn batches_take_any_overrides() {
    let batch = Batch::from_toml(&scenario()).unwrap();
    let v = |kp: f64| Variant {
        seed: Some(3),
        overrides: vec![(
            KeyPath::parse("controller.law.kp[0]").unwrap(),
            toml::Value::Float(kp),
        )],
    };
    let bad = Variant {
        seed: None,
        overrides: vec![(
            KeyPath::parse("controller.lawz").unwrap(),
            toml::Value::Float(1.0),
        )],
    };
    let out = batch
        .run(
            &[v(110.0), bad, v(110.0)],
            &BatchOptions::default(),
            &NoHook,
        )
        .unwrap();
    assert_eq!(out[0].metrics, out[2].metrics);
    assert_eq!(out[0].seed, Some(3));
    assert_eq!(out[1].status, RunStatus::Refused);
    assert!(
        out[1].message.contains("unknown field `lawz`"),
        "{}",
        out[1].message
    );
}

/// `(sweep file, key path of the error, words the message must hold)`.
const BAD_SWEEPS: &[(&str, &str, &str)] = &[
    ("runs = [", "", "TOML syntax error"),
    ("runz = 3", "runz", "unknown field"),
    ("runs = 0", "runs", "at least 1"),
    ("runs = -2", "runs", "u64"),
    ("seed = 1.5", "seed", "expected u64"),
    ("[[parameter]]\nvalues = [1.0]", "parameter[0]", "missing field `key`"),
    ("[[parameter]]\nkey = \"plant.mass\"", "parameter[0]", "got none"),
    (
        "runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nrelative = 0.1\nvalues = [1.0]",
        "parameter[0]",
        "got relative and values",
    ),
    ("[[parameter]]\nkey = \"plant..mass\"\nvalues = [1.0]", "parameter[0].key", "segment 2"),
    ("[[parameter]]\nkey = \"plantz.mass\"\nvalues = [1.0]", "parameter[0].key", "`plantz` is not in the scenario"),
    ("[[parameter]]\nkey = \"plant.masss\"\nvalues = [1.0]", "parameter[0].key", "unknown field `masss`"),
    ("[[parameter]]\nkey = \"controller.law.kp[3]\"\nvalues = [1.0]", "parameter[0].key", "has 1 element"),
    ("[[parameter]]\nkey = \"plant.mass\"\nvalues = []", "parameter[0].values", "at least one value"),
    ("[[parameter]]\nkey = \"plant.mass\"\nvalues = [1.0, \"heavy\"]", "parameter[0].values[1]", "invalid type: string"),
    ("[[parameter]]\nkey = \"plant.mass\"\nrelative = 0.2", "parameter[0]", "no `runs`"),
    ("runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nrelative = -0.2", "parameter[0].relative", "> 0"),
    ("runs = 2\n[[parameter]]\nkey = \"seed\"\nrelative = 0.2", "parameter[0].relative", "integer"),
    ("runs = 2\n[[parameter]]\nkey = \"controller.law.kp\"\nrelative = 0.2", "parameter[0].relative", "select an array element"),
    ("runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nuniform = [2.0, 1.0]", "parameter[0].uniform", "lo < hi"),
    ("runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nuniform = [1.0]", "parameter[0].uniform", "[lo, hi]"),
    ("runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nnormal = { mean = 1.0, sd = 0.0 }", "parameter[0].normal.sd", "> 0"),
    ("runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nnormal = { mean = nan, sd = 1.0 }", "parameter[0].normal.mean", "finite"),
    ("runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nnormal = { mean = 1.0 }", "parameter[0].normal", "missing field `sd`"),
    (
        "[[parameter]]\nkey = \"plant.mass\"\nvalues = [1.0]\n[[parameter]]\nkey = \"plant.mass\"\nvalues = [2.0]",
        "parameter[1].key",
        "swept twice",
    ),
    ("[[parameter]]\nkey = \"plant.mass\"\nvalues = [1.0]\nstep = 2", "parameter[0].step", "unknown field"),
    ("runs = 1000001", "runs", "at most 1000000"),
    ("[set]\n\"plant.mass\" = -1.0", "set", "refused: `plant.mass`"),
    ("[set]\n\"plantz.mass\" = 1.0", "set.plantz.mass", "not in the scenario"),
    ("[set]\nsimulation.duration = 0.05", "set", "`metrics.final_window`"),
    ("[set]\n\"plant.mass\" = 1.0\nruns = 3", "set.runs", "move it above [set]"),
    ("runs = 3\n[set]\nseed = 4", "set.seed", "same noise seed"),
    // Keys that overlap (one inside the other, or the same after normalising indices).
    (
        "[[parameter]]\nkey = \"controller.law.kp[0]\"\nvalues = [10.0, 20.0]\n[[parameter]]\nkey = \"controller.law.kp\"\nvalues = [[300.0]]",
        "parameter[1].key",
        "overlaps parameter[0]",
    ),
    (
        "[[parameter]]\nkey = \"plant.mass\"\nvalues = [1.0]\n[[parameter]]\nkey = \"plant\"\nvalues = [{ kind = \"pendulum\" }]",
        "parameter[1].key",
        "`plant.mass` lies inside `plant`",
    ),
    (
        "[[parameter]]\nkey = \"controller.law.kp[0]\"\nvalues = [1.0]\n[[parameter]]\nkey = \"controller.law.kp[00]\"\nvalues = [2.0]",
        "parameter[1].key",
        "swept twice",
    ),
    (
        "[set]\n\"controller.law.kp[0]\" = 5.0\n[[parameter]]\nkey = \"controller.law.kp\"\nvalues = [[300.0]]",
        "parameter[0].key",
        "contains `set.controller.law.kp[0]`",
    ),
    // Non-finite values and ranges whose width or draws overflow.
    ("runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nuniform = [-1e308, 1e308]", "parameter[0].uniform", "overflows"),
    ("[[parameter]]\nkey = \"plant.mass\"\nvalues = [1.0, nan]", "parameter[0].values[1]", "not a finite number"),
    ("[[parameter]]\nkey = \"plant.mass\"\nvalues = [inf]", "parameter[0].values[0]", "not a finite number"),
    ("[[parameter]]\nkey = \"plant.initial_state\"\nvalues = [[nan, 0.0]]", "parameter[0].values[0][0]", "not a finite number"),
    ("[[parameter]]\nkey = \"simulation.dt\"\nvalues = [nan]", "parameter[0].values[0]", "not a finite number"),
    ("[set]\n\"plant.mass\" = nan", "set.plant.mass", "not a finite number"),
    ("runs = 2\n[[parameter]]\nkey = \"plant.mass\"\nnormal = { mean = 1e308, sd = 1e308 }", "parameter[0].normal", "leaves the finite numbers"),
    ("runs = 2\n[set]\n\"controller.law.kp\" = [1e308]\n[[parameter]]\nkey = \"controller.law.kp[0]\"\nrelative = 0.9", "parameter[0].relative", "leaves the finite numbers"),
];

#[test]
fn every_sweep_file_error_names_its_key() {
    let base: toml::Table = scenario().parse().unwrap();
    for (text, path, words) in BAD_SWEEPS {
        let e = SweepSpec::from_toml(text, &base).expect_err(text);
        assert_eq!(e.path, *path, "{text}: {e}");
        assert!(e.message.contains(words), "{text}: {e}");
    }
}

#[test]
fn set_overrides_every_run_in_either_spelling() {
    let quoted = run(
        "[set]\n\"controller.law.kp[0]\" = 150.0\n\"simulation.duration\" = 0.2\n",
        1,
    );
    let nested = run(
        "[set]\nsimulation.duration = 0.2\n\"controller.law.kp[0]\" = 150.0\n",
        1,
    );
    assert_eq!(quoted.outcomes, nested.outcomes);
    let m = quoted.outcomes[0].metrics.as_ref().unwrap();
    assert_eq!(m.steps, 2000);
    let plain = run("", 1);
    assert_ne!(plain.outcomes[0].metrics.as_ref().unwrap().steps, 2000);
}

#[test]
fn a_differentiation_study_is_not_a_batch() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/differentiation_noisy_sines.toml"
    ))
    .unwrap();
    let e = Batch::from_toml(&text).unwrap_err();
    assert!(e.message.contains("closed-loop"), "{e}");
}

#[test]
fn chunks_through_json_assemble_to_the_whole_sweep() {
    let s = Sweep::from_toml(&scenario(), GRID_AND_DRAWS).unwrap_or_else(|(_, e)| panic!("{e}"));
    let options = BatchOptions::default();
    let whole = s.run(&options, &NoHook).unwrap();
    // Three uneven chunks, moved as JSON (as a cluster does), gathered out of order.
    let mut outcomes = Vec::new();
    for range in [17..24, 0..5, 5..17] {
        let chunk = s.run_range(range, &options, &NoHook).unwrap();
        let text = slidemode_sim::sweep::outcomes_to_json(&chunk);
        outcomes.extend(slidemode_sim::sweep::outcomes_from_json(&text).unwrap());
    }
    let assembled = s.assemble(outcomes).unwrap();
    assert_eq!(assembled.summary_csv(), whole.summary_csv());
    assert_eq!(assembled.summary_json(), whole.summary_json());
    assert!(s.run_range(20..30, &options, &NoHook).is_err());
    let partial = s.run_range(0..3, &options, &NoHook).unwrap();
    assert!(s.assemble(partial).unwrap_err().contains("24 runs"));
}

/// The streamed table (rows kept as runs end, variants made in blocks) writes the bytes of the
/// whole result, for grids with draws and for failed variants, and reads the same metrics.
#[test]
fn the_streamed_table_writes_the_files_of_the_whole_result() {
    let failing = "[[parameter]]\nkey = \"simulation.divergence_bound\"\nvalues = [1e6, 2.0]\n\
                   [[parameter]]\nkey = \"plant.mass\"\nvalues = [1.1, -1.0]\n";
    let options = BatchOptions {
        threads: 2,
        record_runs: 3,
        record_rows: 50,
        ..BatchOptions::default()
    };
    // More runs than one block of the table (TABLE_BLOCK), so that blocks join.
    let blocks = format!(
        "runs = {}\nseed = 5\n[set]\n\"simulation.duration\" = 0.002\n\"metrics.final_window\" = 0.001\n\
         [[parameter]]\nkey = \"plant.mass\"\nrelative = 0.2\n",
        slidemode_sim::sweep::TABLE_BLOCK + 13
    );
    for text in [GRID_AND_DRAWS, failing, blocks.as_str()] {
        let s = Sweep::from_toml(&scenario(), text).unwrap_or_else(|(_, e)| panic!("{e}"));
        let whole = s.run(&options, &NoHook).unwrap();
        let table = s.run_table(&options, &NoHook).unwrap();
        assert_eq!(table.len(), whole.outcomes.len());
        assert_eq!(table.summary_csv(), whole.summary_csv());
        assert_eq!(table.summary_json(), whole.summary_json());
        assert_eq!(table.counts(), whole.counts());
        for c in whole.metric_columns() {
            assert_eq!(table.metric(&c), whole.metric(&c), "{c}");
        }
        let recorded: Vec<usize> = table.records().map(|(i, _, _)| i).collect();
        let expected: Vec<usize> = (whole.outcomes.iter())
            .filter(|o| o.record.is_some())
            .map(|o| o.index)
            .collect();
        assert_eq!(recorded, expected);
        for (run, p) in whole.points.iter().enumerate() {
            assert_eq!(table.values(run), p.values);
            assert_eq!(table.spec.grid_of(run), p.grid);
        }
    }
}
