//! A `state_space` plant's channels take names and units (`states`, `state_units`, `inputs`,
//! `outputs`, `disturbances` and their units): the record's columns read `state.x [m]`, not
//! `state.x1 [-]`; the numbers do not change; bad names and counts are refused at their key.

use slidemode_sim::recorder::Column;
use slidemode_sim::Job;

fn shipped() -> toml::Table {
    let path = format!(
        "{}/../../scenarios/state_space_pid.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut t: toml::Table = std::fs::read_to_string(path).unwrap().parse().unwrap();
    // A second short horizon keeps the test quick.
    t["simulation"]["duration"] = toml::Value::Float(2.0);
    t["metrics"]["final_window"] = toml::Value::Float(0.5);
    t
}

fn named(edit: impl Fn(&mut toml::Table)) -> toml::Table {
    let mut t = shipped();
    let plant = t["plant"].as_table_mut().unwrap();
    let list = |v: &[&str]| {
        toml::Value::Array(
            v.iter()
                .map(|s| toml::Value::String(s.to_string()))
                .collect(),
        )
    };
    plant.insert("states".into(), list(&["x", "v"]));
    plant.insert("state_units".into(), list(&["m", "m/s"]));
    plant.insert("inputs".into(), list(&["F"]));
    plant.insert("input_units".into(), list(&["N"]));
    plant.insert("outputs".into(), list(&["position"]));
    plant.insert("output_units".into(), list(&["m"]));
    edit(plant);
    t
}

fn columns(t: toml::Table) -> Vec<Column> {
    match Job::from_table(t).expect("valid") {
        Job::ClosedLoop(sim) => sim.columns(),
        Job::Differentiation(_) => unreachable!(),
    }
}

fn has(columns: &[Column], name: &str, unit: &str) -> bool {
    columns.iter().any(|c| c.name == name && c.unit == unit)
}

#[test]
fn named_channels_name_the_record_and_keep_its_numbers() {
    let plain = columns(shipped());
    assert!(has(&plain, "state.x1", "-") && has(&plain, "output.y1", "-"));
    let c = columns(named(|_| {}));
    for (name, unit) in [
        ("state.x", "m"),
        ("state.v", "m/s"),
        ("input.F", "N"),
        ("output.position", "m"),
        ("error.position", "m"),
        ("disturbance.d1", "-"),
    ] {
        assert!(
            has(&c, name, unit),
            "{name} [{unit}] in {:?}",
            c.iter().map(|c| &c.name).collect::<Vec<_>>()
        );
    }
    let run = |t| match Job::from_table(t).unwrap().run(&mut |_, _| {}) {
        Ok(slidemode_sim::JobOutput::ClosedLoop(r)) => r,
        _ => panic!("the loop runs"),
    };
    let (a, b) = (run(shipped()), run(named(|_| {})));
    assert_eq!(a.metrics.errors["y1"], b.metrics.errors["position"]);
    assert_eq!(a.series.data, b.series.data);
    // Units alone keep the default names.
    let c = columns(named(|p| {
        p.remove("states");
    }));
    assert!(has(&c, "state.x1", "m") && has(&c, "state.x2", "m/s"));
}

#[test]
fn bad_channel_names_and_counts_are_refused_at_their_key() {
    let refused = |edit: &dyn Fn(&mut toml::Table)| -> (String, String) {
        match Job::from_table(named(edit)) {
            Ok(_) => panic!("must be refused"),
            Err(e) => (e.path.clone(), e.message.clone()),
        }
    };
    let s = |v: &str| toml::Value::String(v.into());
    let (path, message) = refused(&|p| {
        p.insert("states".into(), toml::Value::Array(vec![s("x")]));
    });
    assert_eq!(path, "plant.states");
    assert!(
        message.contains("has 1 entries; the matrices give 2 states"),
        "{message}"
    );
    let (path, _) = refused(&|p| {
        p.insert("states".into(), toml::Value::Array(vec![s("x"), s("2v")]));
    });
    assert_eq!(path, "plant.states[1]");
    let (path, message) = refused(&|p| {
        p.insert("states".into(), toml::Value::Array(vec![s("x"), s("x")]));
    });
    assert_eq!(path, "plant.states[1]");
    assert!(message.contains("unique"), "{message}");
    let (path, _) = refused(&|p| {
        p.insert(
            "state_units".into(),
            toml::Value::Array(vec![s("m"), s("m,s")]),
        );
    });
    assert_eq!(path, "plant.state_units[1]");
    let (path, _) = refused(&|p| {
        p.insert(
            "output_units".into(),
            toml::Value::Array(vec![s("m"), s("m")]),
        );
    });
    assert_eq!(path, "plant.output_units");
}
