//! `slidemode new KIND`: a commented scenario around one law that validates as written, and the
//! lookup `slidemode list KIND` shares ([`find`]).
//!
//! Every key the kind documents ([`KeyDoc`]) appears with its doc line; required
//! keys carry their example value, optional ones are commented out at theirs. The rest of the
//! scenario (plant, reference, disturbance) is the law's [`crate::kinds::laws::LawKind::TEMPLATE_SETUP`].

use std::fmt::Write;

use crate::kinds::laws::LAWS;
use crate::language::keys::{Entry, KeyDoc};
use crate::scenario::catalog::catalog;

pub use crate::kinds::laws::DOUBLE_INTEGRATOR_SETUP;

/// The commented controller period of [`DOUBLE_INTEGRATOR_SETUP`].
const SAMPLE_TIME_LINE: &str =
    "# sample_time = 1e-3   # sampled-data controller with ZOH (then set discretization where asked)";

/// The entries a name selects: a kind (`super_twisting`: every table that has one),
/// `TABLE.KIND` (`controller.law.super_twisting`, `controller.law.smc.surface.terminal`), or a
/// whole table (`controller.law`, `plant`).
pub fn find(name: &str) -> Vec<&'static Entry> {
    let all = catalog();
    let exact: Vec<_> = all
        .iter()
        .filter(|e| e.kind == name || tables(e).any(|t| format!("{t}.{}", e.kind) == name))
        .collect();
    if !exact.is_empty() {
        return exact;
    }
    all.iter()
        .filter(|e| tables(e).any(|t| t == name))
        .collect()
}

/// The tables an entry's kind stands in: `plant` for `plant.kind`; `reference`, `disturbance`
/// and `signal` for a signal kind (`reference/disturbance/signal kind`).
fn tables(e: &Entry) -> impl Iterator<Item = &'static str> {
    let key: &'static str = e.key;
    let table = key
        .strip_suffix(".kind")
        .or_else(|| key.strip_suffix(" kind"))
        .unwrap_or(key);
    table.split('/')
}

/// The error for a name several kinds answer to, naming each as `TABLE.KIND`.
fn several_kinds(name: &str, entries: &[&Entry]) -> String {
    let names: Vec<_> = entries
        .iter()
        .map(|e| format!("{}.{}", tables(e).next().unwrap_or(e.key), e.kind))
        .collect();
    format!(
        "`{name}` names several kinds; pick one: {}",
        names.join(", ")
    )
}

/// The catalog keys of the signal kinds.
const SIGNAL_KEYS: [&str; 2] = ["reference/disturbance/signal kind", "reference kind"];

fn comment(k: &KeyDoc) -> String {
    let default = k
        .default
        .map_or("required".to_string(), |d| format!("default {d}"));
    let range = if k.range.is_empty() {
        String::new()
    } else {
        format!("{}; ", k.range)
    };
    format!("# {}: {} [{}]; {range}{default}", k.name, k.doc, k.unit)
}

/// The inline table `{ kind = "..", required keys }` of a nested kind.
fn inline(kind: &str, keys: &[KeyDoc]) -> String {
    let mut s = format!("{{ kind = \"{kind}\"");
    for k in keys.iter().filter(|k| k.default.is_none()) {
        let _ = write!(s, ", {} = {}", k.name, k.example);
    }
    s.push_str(" }");
    s
}

/// The template for a law (`smc`, `controller.law.super_twisting`) or a kind nested in one
/// (`controller.law.smc.surface.terminal`); `Err` says why another name has none.
pub fn template(name: &str) -> Result<String, String> {
    let matches = find(name);
    // A plant kind: its shipped example scenario (a PD/PID loop where there is one).
    if let Some(plant) = matches.iter().find(|e| e.key == "plant.kind") {
        return plant_example(plant.kind);
    }
    // A stage kind (derivative source, noise, actuator dynamics, input gain) or a signal: the
    // loop with it.
    let stages: Vec<_> = matches
        .iter()
        .filter(|e| {
            STAGE_TABLES.iter().any(|(key, ..)| *key == e.key) || SIGNAL_KEYS.contains(&e.key)
        })
        .collect();
    if let ([stage], false) = (
        stages.as_slice(),
        matches.iter().any(|e| e.key.starts_with("controller.law.")),
    ) {
        return Ok(if SIGNAL_KEYS.contains(&stage.key) {
            signal_template(name, stage)
        } else {
            stage_template(name, stage)
        });
    }
    let mut chosen: Vec<_> = matches
        .iter()
        .filter(|e| e.key.starts_with("controller.law."))
        .collect();
    // A bare name prefers the law itself to a kind nested in one (`pid`, not the PID surface).
    if chosen.iter().any(|e| e.key == "controller.law.kind") {
        chosen.retain(|e| e.key == "controller.law.kind");
    }
    let entry = match (chosen.as_slice(), matches.as_slice()) {
        ([e], _) => **e,
        ([], []) => {
            return Err(format!(
                "unknown kind `{name}`; `slidemode list` names them all"
            ))
        }
        ([], found) if stages.len() > 1 => return Err(several_kinds(name, found)),
        ([], found) => {
            let keys: Vec<_> = found.iter().map(|e| e.key).collect();
            return Err(format!(
                "`{name}` ({}) has no template: `slidemode new` writes one for each controller law, plant, signal, derivative source, sensor noise, actuator dynamics and input gain (`slidemode list`)",
                keys.join(", ")
            ));
        }
        (several, _) => {
            let several: Vec<&Entry> = several.iter().map(|e| **e).collect();
            return Err(several_kinds(name, &several));
        }
    };
    // A nested kind: `controller.law.LAW.SUB.kind`.
    let (law_name, nested) = match entry.key {
        "controller.law.kind" => (entry.kind, None),
        key => {
            let rest = key
                .trim_start_matches("controller.law.")
                .trim_end_matches(".kind");
            let (law, sub) = rest.split_once('.').unwrap_or((rest, ""));
            (law, Some((sub, entry)))
        }
    };
    let law = LAWS
        .iter()
        .find(|l| l.name == law_name)
        .ok_or_else(|| format!("no law `{law_name}`"))?;
    let mut s = String::new();
    let _ = writeln!(s, "# slidemode new {name}: {}", law.summary);
    let _ = writeln!(
        s,
        "# A closed loop around the law that validates as written: edit the plant, reference and\n\
         # gains. Every key is documented by `slidemode list controller.law.{}`.",
        law.name
    );
    let _ = writeln!(
        s,
        "schema_version = 1\nname = \"{}\"\ndescription = \"{}\"\nseed = 0   # noise seed\n",
        law.name,
        law.summary.replace('"', "'")
    );
    if law.sampled {
        s.push_str(&law.setup.replace(
            SAMPLE_TIME_LINE,
            "sample_time = 1e-3   # the law is discrete by design",
        ));
    } else {
        s.push_str(law.setup);
    }
    let _ = writeln!(s, "\n[controller.law]\nkind = \"{}\"", law.name);
    for k in law.keys {
        s.push_str(&comment(k));
        s.push('\n');
        let sub = law.nested.iter().find(|n| n.key == k.name);
        let value = match (sub, nested) {
            (Some(n), Some((which, e))) if n.key == which => inline(e.kind, e.keys),
            _ => k.example.to_string(),
        };
        if let Some(n) = sub {
            let kinds: Vec<_> = n.kinds.iter().map(|(kind, ..)| *kind).collect();
            let _ = writeln!(
                s,
                "#   kinds: {} (`slidemode list controller.law.{}.{}`)",
                kinds.join(", "),
                law.name,
                n.key
            );
        }
        match k.default {
            None => {
                let _ = writeln!(s, "{} = {value}", k.name);
            }
            Some(_) => {
                let _ = writeln!(s, "# {} = {value}", k.name);
            }
        }
    }
    if let Some((sub, e)) = nested {
        let _ = writeln!(
            s,
            "# The keys of {sub} kind = \"{}\" ({}):",
            e.kind, e.summary
        );
        for k in e.keys {
            let _ = writeln!(s, "#   {}", &comment(k)[2..]);
        }
    }
    s.push_str(METRICS_AND_OUTPUT);
    Ok(s)
}

/// The stage tables a kind can be the template of, the table header it is written under, and
/// the lines the loop needs besides the kind's required keys.
const STAGE_TABLES: &[(&str, &str, &str)] = &[
    ("derivative.kind", "derivative", ""),
    (
        "sensor.noise.kind",
        "sensor.noise",
        "sample_time = 1e-3   # [s] redraw period (the template's sensor is continuous)",
    ),
    ("actuator.dynamics.kind", "actuator.dynamics", ""),
    ("controller.input_gain.kind", "controller.input_gain", ""),
];

/// The double integrator's loop under a PID law with the stage kind `e` in its table: required
/// keys at their examples, optional keys commented out at theirs.
fn stage_template(name: &str, e: &Entry) -> String {
    let (table, needed) = STAGE_TABLES
        .iter()
        .find(|(key, ..)| *key == e.key)
        .map_or(("", ""), |(_, t, n)| (*t, *n));
    let mut block = format!("[{table}]\nkind = \"{}\"\n", e.kind);
    for k in e.keys {
        block.push_str(&comment(k));
        block.push('\n');
        match k.default {
            None => {
                let _ = writeln!(block, "{} = {}", k.name, k.example);
            }
            Some(_) => {
                let _ = writeln!(block, "# {} = {}", k.name, k.example);
            }
        }
    }
    if !needed.is_empty() {
        let _ = writeln!(block, "{needed}");
    }
    if e.key == "derivative.kind" {
        let extra = crate::kinds::derivatives::DERIVATIVES
            .iter()
            .find(|d| d.name == e.kind)
            .map_or("", |d| d.template_keys);
        if !extra.is_empty() {
            let _ = writeln!(block, "{extra}");
        }
    }
    let mut s = String::new();
    let _ = writeln!(s, "# slidemode new {name}: {}", e.summary);
    let _ = writeln!(
        s,
        "# The double integrator under a PID law with this {table} that validates as written: edit the\n\
         # plant, the law and the keys. Every key is documented by `slidemode list {table}.{}`.",
        e.kind
    );
    let _ = writeln!(
        s,
        "schema_version = 1\nname = \"{}\"\ndescription = \"{}\"\nseed = 0   # noise seed\n",
        e.kind,
        e.summary.replace('"', "'")
    );
    let setup = if table == "derivative" {
        DOUBLE_INTEGRATOR_SETUP.replace(DERIVATIVE_BLOCK, &block)
    } else {
        format!("{DOUBLE_INTEGRATOR_SETUP}\n{block}")
    };
    s.push_str(&setup);
    s.push_str(PID_LAW);
    s.push_str(METRICS_AND_OUTPUT);
    s
}

/// The end of every template: the metrics and the record's decimation.
const METRICS_AND_OUTPUT: &str = "\n[metrics]\nband = 0.01            # settling band [output unit]\nfinal_window = 5.0     # [s] steady-state window at the end\n\n[output]\ndecimation = 20        # record every 20th step\n";

/// The law of the stage and signal templates.
const PID_LAW: &str = "\n[controller.law]\nkind = \"pid\"\nkp = [4.0]\nkd = [4.0]\n";

/// The `[[reference]]` of [`DOUBLE_INTEGRATOR_SETUP`], which a signal kind's template replaces.
const REFERENCE_BLOCK: &str =
    "[[reference]]\nkind = \"sine\"\namplitude = 1.0\nangular_frequency = 1.0\n";

/// The double integrator's loop under a PID law tracking the signal kind `e` as its reference:
/// required keys at their examples, optional keys commented out at theirs.
fn signal_template(name: &str, e: &Entry) -> String {
    let mut block = format!("[[reference]]\nkind = \"{}\"\n", e.kind);
    for k in e.keys {
        block.push_str(&comment(k));
        block.push('\n');
        let commented = if k.default.is_some() { "# " } else { "" };
        let _ = writeln!(block, "{commented}{} = {}", k.name, k.example);
    }
    let mut s = String::new();
    let _ = writeln!(s, "# slidemode new {name}: {}", e.summary);
    let _ = writeln!(
        s,
        "# The double integrator under a PID law tracking this signal that validates as written; the\n\
         # same table is a [[disturbance]] or a differentiation study's [signal] (a stateful kind\n\
         # only a reference). Every key is documented by `slidemode list reference.{}`.",
        e.kind
    );
    let _ = writeln!(
        s,
        "schema_version = 1\nname = \"{}\"\ndescription = \"{}\"\nseed = 0   # noise seed\n",
        e.kind,
        e.summary.replace('"', "'")
    );
    s.push_str(&DOUBLE_INTEGRATOR_SETUP.replace(REFERENCE_BLOCK, &block));
    s.push_str(PID_LAW);
    s.push_str(METRICS_AND_OUTPUT);
    s
}

/// The `[derivative]` table of [`DOUBLE_INTEGRATOR_SETUP`], which a derivative kind's template
/// replaces.
const DERIVATIVE_BLOCK: &str = "[derivative]\nkind = \"measured\"    # ideal velocity; or backward_difference, super_twisting, levant, ...\n";

mod shipped {
    include!(concat!(env!("OUT_DIR"), "/shipped.rs"));
}

/// The shipped scenario whose plant is `kind` (preferring `KIND_pd`, `KIND_pid`), under a header
/// saying where it comes from.
fn plant_example(kind: &str) -> Result<String, String> {
    let plant_of = |text: &str| -> Option<String> {
        let doc: toml::Table = text.parse().ok()?;
        Some(doc.get("plant")?.get("kind")?.as_str()?.to_string())
    };
    let candidates: Vec<&(&str, &str)> = shipped::SHIPPED
        .iter()
        .filter(|(_, text)| plant_of(text).as_deref() == Some(kind))
        .collect();
    let preferred = [format!("{kind}_pd"), format!("{kind}_pid")];
    let chosen = candidates
        .iter()
        .find(|(stem, _)| preferred.iter().any(|p| p == stem))
        .or_else(|| candidates.first())
        .ok_or_else(|| {
            format!(
                "plant `{kind}` has no shipped example to start from; its keys: `slidemode list plant.{kind}`"
            )
        })?;
    // The shipped FMU scenario names the example FMU by its place in the checkout; a new
    // scenario names the user's FMU beside it.
    if kind == "fmu" {
        let text = chosen
            .1
            .lines()
            .map(|l| {
                if l.starts_with("path = ") {
                    "path = \"pendulum.fmu\"   # your FMU, relative to this file (the example pendulum FMU: \
                     `cargo run -p slidemode-fmu-import --example build_fmus -- .` in a checkout)"
                        .to_string()
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        return Ok(format!(
            "# slidemode new fmu: the shipped example scenarios/{}.toml, a loop around an FMU plant\n\
             # that validates once `plant.path` names the FMU. Every plant key: `slidemode list\n\
             # plant.fmu`; a controller law around any plant: `slidemode new LAW`.\n{text}\n",
            chosen.0
        ));
    }
    Ok(format!(
        "# slidemode new {kind}: the shipped example scenarios/{}.toml, a loop around this plant that\n\
         # validates as written. Every plant key: `slidemode list plant.{kind}`; a controller law\n\
         # around any plant: `slidemode new LAW`.\n{}",
        chosen.0, chosen.1
    ))
}
