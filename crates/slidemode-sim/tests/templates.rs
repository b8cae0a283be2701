//! `slidemode new`: the template of every law, and of every kind nested in one, validates as
//! written and runs; `slidemode list KIND` finds kinds by name, by `TABLE.KIND` and by table.

use slidemode_sim::catalog::catalog;
use slidemode_sim::laws::LAWS;
use slidemode_sim::template::{find, template};
use slidemode_sim::{Job, JobOutput};

fn runs(name: &str) {
    let text = template(name).unwrap_or_else(|e| panic!("{name}: {e}"));
    // Short: the point is that it builds and runs, not the whole 10 s.
    let short = text
        .replace("duration = 10.0", "duration = 0.5")
        .replace("duration = 20.0", "duration = 0.5")
        .replace("final_window = 5.0", "final_window = 0.2");
    let job = Job::from_toml(&short).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
    let out = job
        .run(&mut |_, _| {})
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let JobOutput::ClosedLoop(r) = out else {
        panic!("{name}: closed loop expected")
    };
    for (signal, m) in &r.metrics.errors {
        assert!(m.rms.is_finite(), "{name}: {signal}");
    }
}

#[test]
fn every_law_template_validates_and_runs() {
    for law in LAWS {
        runs(law.name);
        runs(&format!("controller.law.{}", law.name));
        for nested in law.nested {
            for (kind, ..) in nested.kinds {
                runs(&format!(
                    "controller.law.{}.{}.{kind}",
                    law.name, nested.key
                ));
            }
        }
    }
}

#[test]
fn every_documented_key_appears_in_its_template() {
    for law in LAWS {
        let text = template(law.name).unwrap();
        for k in law.keys {
            assert!(
                text.contains(&format!("\n{} = ", k.name))
                    || text.contains(&format!("\n# {} = ", k.name)),
                "{}.{}",
                law.name,
                k.name
            );
        }
    }
}

#[test]
fn names_select_kinds_and_ambiguity_is_explained() {
    // `super_twisting` is a law, a reaching law and a derivative source.
    let keys: Vec<_> = find("super_twisting").iter().map(|e| e.key).collect();
    assert!(
        keys.contains(&"controller.law.kind") && keys.contains(&"derivative.kind"),
        "{keys:?}"
    );
    assert_eq!(find("controller.law.super_twisting").len(), 1);
    assert_eq!(find("controller.law.smc.surface.terminal").len(), 1);
    assert_eq!(find("controller.law").len(), LAWS.len());
    assert!(find("no_such_kind").is_empty());
    // The law is the only controller-law match, so `new super_twisting` picks it.
    assert!(template("super_twisting")
        .unwrap()
        .contains("kind = \"super_twisting\""));
    // A plant gives its shipped example, a signal the loop tracking it; an integrator has no
    // template, and a name two families share must be qualified.
    assert!(template("pendulum")
        .unwrap()
        .contains("kind = \"pendulum\""));
    assert!(template("square")
        .unwrap()
        .contains("[[reference]]\nkind = \"square\""));
    let err = template("rk4").unwrap_err();
    assert!(err.contains("has no template"), "{err}");
    let err = template("constant").unwrap_err();
    assert!(
        err.contains("controller.input_gain.constant") && err.contains("reference.constant"),
        "{err}"
    );
    assert_eq!(find("disturbance.sine").len(), 1);
    // The stateful filter is a reference kind only.
    assert!(find("disturbance.third_order_filter").is_empty());
    assert_eq!(find("reference.third_order_filter").len(), 1);
    assert!(template("nonsense").unwrap_err().contains("unknown kind"));
    // Every law and nested kind is in the catalog with its keys.
    for law in LAWS {
        let e = catalog()
            .iter()
            .find(|e| e.key == "controller.law.kind" && e.kind == law.name)
            .unwrap();
        assert!(!e.keys.is_empty(), "{}", law.name);
    }
}

#[test]
fn documented_derivative_keys_exist_and_the_required_ones_are_required() {
    use slidemode_sim::kinds::derivatives::DERIVATIVES;
    use slidemode_sim::Scenario;
    let base = std::fs::read_to_string(format!(
        "{}/../../scenarios/pendulum_pd.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let old = "[derivative]\nkind = \"backward_difference\"\nsample_time = 1e-3\n";
    assert!(base.contains(old));
    let with = |kind: &str, keys: &[(&str, &str)]| {
        let mut table = format!("[derivative]\nkind = \"{kind}\"\n");
        for (k, v) in keys {
            table.push_str(&format!("{k} = {v}\n"));
        }
        Scenario::from_toml(&base.replace(old, &table))
    };
    for d in DERIVATIVES {
        let (kind, keys) = (d.name, d.keys);
        let required: Vec<(&str, &str)> = keys
            .iter()
            .filter(|k| k.default.is_none())
            .map(|k| (k.name, k.example))
            .collect();
        with(kind, &required).unwrap_or_else(|e| panic!("{kind}, required keys only: {e}"));
        for k in keys.iter().filter(|k| k.default.is_some()) {
            let mut all = required.clone();
            all.push((k.name, k.example));
            with(kind, &all).unwrap_or_else(|e| panic!("{kind}.{}: {e}", k.name));
        }
        for k in keys.iter().filter(|k| k.default.is_none()) {
            let fewer: Vec<_> = required
                .iter()
                .copied()
                .filter(|(n, _)| *n != k.name)
                .collect();
            assert!(
                with(kind, &fewer).is_err(),
                "{kind}.{} is documented as required",
                k.name
            );
        }
        // Every derivative kind of the catalog is documented.
        assert!(catalog()
            .iter()
            .any(|e| e.key == "derivative.kind" && e.kind == kind && e.documented));
    }
    assert!(catalog()
        .iter()
        .filter(|e| e.key == "derivative.kind")
        .all(|e| e.documented));
}

#[test]
fn every_plant_but_the_external_one_has_a_template_that_validates() {
    let plants: Vec<&str> = catalog()
        .iter()
        .filter(|e| e.key == "plant.kind")
        .map(|e| e.kind)
        .collect();
    assert!(plants.len() >= 13);
    for kind in plants {
        match template(kind) {
            Ok(text) => {
                assert!(text.starts_with(&format!("# slidemode new {kind}:")));
                // The FMU template names the user's FMU beside it: validate it beside the
                // example FMU the tests build.
                let text = if kind == "fmu" {
                    let fmu = slidemode_fmu_import::example::built("pendulum").unwrap();
                    assert!(text.contains("path = \"pendulum.fmu\""), "{text}");
                    text.replace(
                        "path = \"pendulum.fmu\"",
                        &format!("path = {:?}", fmu.display().to_string()),
                    )
                } else {
                    text
                };
                Job::from_toml(&text).unwrap_or_else(|e| panic!("{kind}: {e}"));
            }
            Err(e) => {
                // The external plant's equations come from a program (Python's CallablePlant).
                assert_eq!(kind, "external", "{kind}: {e}");
                assert!(e.contains("slidemode list plant.external"), "{e}");
            }
        }
    }
}

#[test]
fn every_stage_kind_has_a_template_that_validates_runs_and_names_every_key() {
    // Derivative sources, sensor noise, actuator dynamics and input gains: the loop with the kind.
    let stages = [
        "derivative.kind",
        "sensor.noise.kind",
        "actuator.dynamics.kind",
        "controller.input_gain.kind",
    ];
    let mut seen = 0;
    for e in catalog().iter().filter(|e| stages.contains(&e.key)) {
        let table = e.key.trim_end_matches(".kind");
        let name = format!("{table}.{}", e.kind);
        runs(&name);
        let text = template(&name).unwrap();
        assert!(
            text.contains(&format!("[{table}]\nkind = \"{}\"", e.kind)),
            "{name}:\n{text}"
        );
        for k in e.keys {
            assert!(
                text.contains(&format!("\n{} = ", k.name))
                    || text.contains(&format!("\n# {} = ", k.name)),
                "{name}: key {} missing from its template",
                k.name
            );
        }
        seen += 1;
    }
    use slidemode_sim::kinds::{actuator_dynamics, derivatives, input_gains, noise};
    let registered = derivatives::DERIVATIVES.len()
        + noise::NOISES.len()
        + actuator_dynamics::DYNAMICS.len()
        + input_gains::INPUT_GAINS.len();
    assert_eq!(seen, registered, "every registered stage kind");
}

#[test]
fn every_signal_kind_has_a_template_that_validates_runs_and_names_every_key() {
    use slidemode_sim::kinds::signals::SIGNALS;
    for e in SIGNALS {
        let name = format!("reference.{}", e.kind);
        runs(&name);
        let text = template(&name).unwrap();
        assert!(
            text.contains(&format!("[[reference]]\nkind = \"{}\"", e.kind)),
            "{name}:\n{text}"
        );
        for k in e.keys {
            assert!(
                text.contains(&format!("\n{} = {}", k.name, k.example))
                    || text.contains(&format!("\n# {} = {}", k.name, k.example)),
                "{name}: key {} missing from its template",
                k.name
            );
            assert!(!k.example.is_empty(), "{name}.{}: no example", k.name);
        }
        // Uncommenting every optional key at its example still validates.
        let mut all = text.clone();
        for k in e.keys.iter().filter(|k| k.default.is_some()) {
            let line = format!("\n{} = {}", k.name, k.example);
            all = all.replace(&format!("\n# {}", &line[1..]), &line);
        }
        slidemode_sim::Job::from_toml(&all)
            .unwrap_or_else(|err| panic!("{name}, every key: {err}"));
    }
}
