//! The ranges the generated key docs state (`(> 0)`, `(>= 0)` phrases of the doc comments, shown
//! by `slidemode list KIND`) are enforced: for every registered plant, sensor noise, actuator
//! dynamics and signal, each number key documented `> 0` (or `> 0, …`) is refused at 0 and
//! each documented `>= 0` (or `>= 0, …`) at -1, starting from the kind's own valid template,
//! with an error whose key path names the key.

use slidemode_sim::catalog::KeyDoc;
use slidemode_sim::kinds::actuator_dynamics::DYNAMICS;
use slidemode_sim::kinds::noise::NOISES;
use slidemode_sim::kinds::plants::PLANTS;
use slidemode_sim::kinds::signals::SIGNALS;
use slidemode_sim::template::template;
use slidemode_sim::Job;

/// A value the documented range refuses, for the ranges this test checks.
fn violating(range: &str) -> Option<f64> {
    match range.split(',').next().map(str::trim) {
        Some("> 0") => Some(0.0),
        Some(">= 0") => Some(-1.0),
        _ => None,
    }
}

/// Where the kind's table sits in its template.
#[derive(Clone, Copy)]
enum At {
    /// `[plant]`.
    Plant,
    /// `[sensor.noise]`.
    Noise,
    /// `[actuator.dynamics]`.
    Dynamics,
    /// The first `[[reference]]`.
    Reference,
}

impl At {
    fn table<'a>(self, t: &'a mut toml::Table) -> &'a mut toml::Table {
        let sub = |t: &'a mut toml::Table, k: &str| -> &'a mut toml::Table {
            t.get_mut(k)
                .and_then(toml::Value::as_table_mut)
                .unwrap_or_else(|| panic!("no table `{k}`"))
        };
        match self {
            At::Plant => sub(t, "plant"),
            At::Noise => sub(sub(t, "sensor"), "noise"),
            At::Dynamics => sub(sub(t, "actuator"), "dynamics"),
            At::Reference => t
                .get_mut("reference")
                .and_then(toml::Value::as_array_mut)
                .and_then(|a| a.first_mut())
                .and_then(toml::Value::as_table_mut)
                .expect("a [[reference]] table"),
        }
    }
}

/// Checks every ranged number key of one kind; returns how many it checked and pushes each
/// key whose violating value was accepted or refused at another path onto `failures`.
fn check_kind(
    template_name: &str,
    kind: &str,
    at: At,
    keys: &[KeyDoc],
    failures: &mut Vec<String>,
) -> usize {
    let text = template(template_name).unwrap_or_else(|e| panic!("{template_name}: {e}"));
    let mut base: toml::Table =
        toml::from_str(&text).unwrap_or_else(|e| panic!("{template_name}: {e}"));
    // The FMU template names the user's FMU: here, the example the tests build.
    if let Some(plant) = base.get_mut("plant").and_then(toml::Value::as_table_mut) {
        if plant.get("kind").and_then(toml::Value::as_str) == Some("fmu") {
            let fmu = slidemode_fmu_import::example::built("pendulum").unwrap();
            plant.insert("path".into(), fmu.to_string_lossy().into_owned().into());
        }
    }
    // The template itself is valid, so a refusal below is the key's.
    if let Err(e) = Job::from_table(base.clone()) {
        panic!("{template_name}: the template does not validate: {e}");
    }
    assert_eq!(
        at.table(&mut base.clone())
            .get("kind")
            .and_then(|v| v.as_str()),
        Some(kind),
        "{template_name}: the table is not the kind's"
    );
    let mut checked = 0;
    for k in keys.iter().filter(|k| k.ty == "number") {
        let Some(bad) = violating(k.range) else {
            continue;
        };
        checked += 1;
        let mut table = base.clone();
        at.table(&mut table)
            .insert(k.name.to_string(), toml::Value::Float(bad));
        let what = format!(
            "{template_name}: {} = {bad} (documented {})",
            k.name, k.range
        );
        match Job::from_table(table) {
            Ok(_) => failures.push(format!("{what}: accepted")),
            Err(e) if !e.path.ends_with(&format!(".{}", k.name)) => {
                failures.push(format!("{what}: refused at another key: {e}"))
            }
            Err(_) => {}
        }
    }
    checked
}

#[test]
fn every_documented_positive_or_non_negative_key_is_refused_outside_its_range() {
    let mut failures = Vec::new();
    let mut counts = Vec::new();
    let mut plants = 0;
    for p in PLANTS.iter().filter(|p| p.name != "external") {
        plants += check_kind(p.name, p.name, At::Plant, p.keys, &mut failures);
    }
    counts.push(("plants", plants));
    for (family, entries, at, prefix) in [
        ("sensor noise", NOISES, At::Noise, "sensor.noise"),
        (
            "actuator dynamics",
            DYNAMICS,
            At::Dynamics,
            "actuator.dynamics",
        ),
        ("signals", SIGNALS, At::Reference, "reference"),
    ] {
        let mut n = 0;
        for e in entries {
            let name = format!("{prefix}.{}", e.kind);
            n += check_kind(&name, e.kind, at, e.keys, &mut failures);
        }
        counts.push((family, n));
    }
    assert!(
        failures.is_empty(),
        "documented ranges not enforced:\n{}",
        failures.join("\n")
    );
    // Not vacuous: every family documents some of these ranges, the plants dozens.
    for (family, n) in &counts {
        assert!(
            *n > 0,
            "no ranged key checked among the {family}: {counts:?}"
        );
    }
    let total: usize = counts.iter().map(|(_, n)| n).sum();
    assert!(plants > 50 && total > 60, "{counts:?}");
}
