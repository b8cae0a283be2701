//! Sweeps of a `kind = "external"` scenario whose plant a program supplies
//! ([`PlantSupplier`]): every run's plant is made from that run's resolved table, so a sweep over
//! `plant.parameters.NAME` changes the supplied plant, on any number of threads. Here the
//! supplier is Rust's own pendulum; Python supplies compiled functions the same way.

use std::sync::Arc;

use slidemode_plants::pendulum::{Pendulum, PendulumParams};
use slidemode_sim::batch::{BatchOptions, NoHook, PlantSupplier};
use slidemode_sim::scenario::ExternalPlantSpec;
use slidemode_sim::sweep::Sweep;
use slidemode_sim::ScenarioError;

const SWEEP: &str = "[[parameter]]\nkey = \"plant.parameters.mass\"\nvalues = [0.8, 1.1, 1.4]\n";
const BUILT_IN_SWEEP: &str = "[[parameter]]\nkey = \"plant.mass\"\nvalues = [0.8, 1.1, 1.4]\n";

fn pendulum_pd(plant: &str) -> toml::Table {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/pendulum_pd.toml"
    ))
    .unwrap();
    let mut t: toml::Table = text.parse().unwrap();
    t["simulation"]["duration"] = toml::Value::Float(0.5);
    t["metrics"]["final_window"] = toml::Value::Float(0.2);
    if !plant.is_empty() {
        t.insert("plant".into(), toml::Value::Table(plant.parse().unwrap()));
    }
    t
}

const EXTERNAL: &str = r#"
kind = "external"
states = ["theta", "omega"]
inputs = ["torque"]
outputs = [0]
disturbances = ["eta"]
input_matrix = [1.1]
initial_state = [-1.0, 3.0]
parameters = { mass = 1.1 }
"#;

fn supplier() -> PlantSupplier {
    PlantSupplier(Arc::new(|s| {
        let spec = s
            .plant
            .get::<ExternalPlantSpec>()
            .expect("an external table");
        let mass =
            spec.parameters.get("mass").copied().ok_or_else(|| {
                ScenarioError::new("plant.parameters", "the pendulum needs `mass`")
            })?;
        let p = Pendulum::new(PendulumParams {
            mass,
            length: 1.0,
            gravity: 9.81,
            viscous_friction: 0.18,
            inertia: 1.1,
        })
        .map_err(|e| ScenarioError::new("plant.parameters.mass", e.describe().to_string()))?;
        Ok(Box::new(p) as slidemode_sim::ExternalPlant)
    }))
}

fn metric(result: &slidemode_sim::sweep::SweepResult) -> Vec<f64> {
    result
        .metric("output.theta.rms")
        .into_iter()
        .map(Option::unwrap)
        .collect()
}

#[test]
fn a_supplied_plant_reads_each_runs_parameters_on_any_number_of_threads() {
    let sweep = Sweep::with_supplier(pendulum_pd(EXTERNAL), SWEEP, Some(supplier())).unwrap();
    let one = sweep
        .run(
            &BatchOptions {
                threads: 1,
                ..BatchOptions::default()
            },
            &NoHook,
        )
        .unwrap();
    let two = sweep
        .run(
            &BatchOptions {
                threads: 2,
                ..BatchOptions::default()
            },
            &NoHook,
        )
        .unwrap();
    assert_eq!(one.summary_csv(), two.summary_csv());
    let built_in = Sweep::from_table(pendulum_pd(""), BUILT_IN_SWEEP)
        .unwrap()
        .run(&BatchOptions::default(), &NoHook)
        .unwrap();
    // The same plant's code, the same bits.
    assert_eq!(metric(&one), metric(&built_in));
    let m = metric(&one);
    assert!(m[0] != m[1] && m[1] != m[2], "{m:?}");
}

#[test]
fn a_run_the_supplier_refuses_is_a_refused_row_and_without_a_supplier_the_base_is_refused() {
    let sweep = "[[parameter]]\nkey = \"plant.parameters.mass\"\nvalues = [1.0, -1.0]\n";
    let result = Sweep::with_supplier(pendulum_pd(EXTERNAL), sweep, Some(supplier()))
        .unwrap()
        .run(&BatchOptions::default(), &NoHook)
        .unwrap();
    let statuses: Vec<_> = result.outcomes.iter().map(|o| o.status.as_str()).collect();
    assert_eq!(statuses, ["ok", "refused"]);
    assert!(
        result.outcomes[1].message.contains("plant.parameters.mass"),
        "{}",
        result.outcomes[1].message
    );
    let (_, e) = Sweep::from_table(pendulum_pd(EXTERNAL), SWEEP).unwrap_err();
    assert_eq!(e.path, "plant.kind");
    // A parameter that is not finite is refused before the supplier sees it.
    let mut t = pendulum_pd(EXTERNAL);
    t["plant"]["parameters"]["mass"] = toml::Value::Float(f64::NAN);
    let (_, e) = Sweep::with_supplier(t, SWEEP, Some(supplier())).unwrap_err();
    assert_eq!(e.path, "plant.parameters.mass");
}
