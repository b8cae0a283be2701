//! Errors that say what would fix the input: the nearest valid name to a mistyped kind or key
//! ("did you mean"), the list form of a number written where a list is expected, and the key a
//! value came from (a noise redrawn with its sensor's samples names `sensor.sample_time`).

use slidemode_sim::Job;

/// A shipped scenario with `edit` applied to its text.
fn edited(file: &str, edit: impl Fn(&str) -> String) -> toml::Table {
    let path = format!("{}/../../scenarios/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("shipped scenario");
    let changed = edit(&text);
    assert_ne!(changed, text, "the edit must change {file}");
    changed.parse().expect("still TOML")
}

fn error_of(table: toml::Table) -> (String, String) {
    match Job::from_table(table) {
        Ok(_) => panic!("the edited scenario must be refused"),
        Err(e) => (e.path.clone(), e.message.clone()),
    }
}

#[test]
fn a_mistyped_kind_gets_the_nearest_kind() {
    let t = edited("double_integrator_super_twisting.toml", |s| {
        s.replacen(
            "kind = \"double_integrator\"",
            "kind = \"double_integratr\"",
            1,
        )
    });
    let (path, message) = error_of(t);
    assert_eq!(path, "plant.kind");
    assert!(
        message.ends_with("did you mean `double_integrator`?"),
        "{message}"
    );
}

#[test]
fn a_mistyped_key_gets_the_nearest_key() {
    let t = edited("pendulum_pd_homogeneous.toml", |s| {
        s.replacen("lipschitz =", "lipshitz =", 1)
    });
    let (path, message) = error_of(t);
    assert_eq!(path, "derivative.lipshitz");
    assert!(message.ends_with("did you mean `lipschitz`?"), "{message}");
    let t = edited("pendulum_pd_homogeneous.toml", |s| {
        s.replacen("duration =", "Duration =", 1)
    });
    let (_, message) = error_of(t);
    assert!(message.contains("did you mean `duration`?"), "{message}");
}

#[test]
fn a_name_far_from_every_valid_one_gets_no_guess() {
    let t = edited("double_integrator_super_twisting.toml", |s| {
        s.replacen("kind = \"double_integrator\"", "kind = \"zzzz\"", 1)
    });
    let (_, message) = error_of(t);
    assert!(message.contains("expected one of"), "{message}");
    assert!(!message.contains("did you mean"), "{message}");
}

#[test]
fn a_number_where_a_list_is_expected_gets_the_list_form() {
    let t = edited("double_integrator_super_twisting.toml", |s| {
        let line = s
            .lines()
            .find(|l| l.starts_with("k1 = ["))
            .expect("k1 list")
            .to_string();
        let value = line
            .trim_start_matches("k1 = [")
            .split([',', ']'])
            .next()
            .unwrap()
            .to_string();
        s.replacen(&line, &format!("k1 = {value}"), 1)
    });
    let (path, message) = error_of(t);
    assert_eq!(path, "controller.law.k1");
    assert!(message.contains("write `k1 = ["), "{message}");
    assert!(
        message.contains("(a list: one value per channel)"),
        "{message}"
    );
}

#[test]
fn a_noise_redrawn_with_its_sensor_names_the_sensors_sample_time() {
    // The noise takes the sensor's period, which is not a whole number of steps (dt = 1e-4).
    let t = edited("pendulum_pd_homogeneous.toml", |s| {
        s.replacen(
            "noise = { kind = \"uniform\", amplitude = 1e-3, sample_time = 1e-3 }",
            "sample_time = 1.5e-4\nnoise = { kind = \"uniform\", amplitude = 1e-3 }",
            1,
        )
    });
    let (path, message) = error_of(t);
    assert_eq!(path, "sensor.sample_time", "{message}");
    // With its own period the noise's key is named.
    let t = edited("pendulum_pd_homogeneous.toml", |s| {
        s.replacen(
            "amplitude = 1e-3, sample_time = 1e-3 }",
            "amplitude = 1e-3, sample_time = 1.5e-4 }",
            1,
        )
    });
    let (path, message) = error_of(t);
    assert_eq!(path, "sensor.noise.sample_time", "{message}");
}
