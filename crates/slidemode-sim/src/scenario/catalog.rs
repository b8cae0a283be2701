//! Everything a scenario can name, with one line each (`slidemode list`).

pub use crate::language::keys::{Entry, KeyDoc};

const fn e(key: &'static str, kind: &'static str, summary: &'static str) -> Entry {
    Entry {
        key,
        kind,
        summary,
        keys: &[],
        documented: false,
        guide: "",
    }
}

/// Every nameable kind, grouped by key: [`CATALOG`] with the registered laws
/// ([`crate::kinds::laws::LAWS`]) and input gains after the plants, the registered derivative sources
/// ([`crate::kinds::derivatives::DERIVATIVES`]) before their discretizations, and the registered
/// signals, sensor noise and actuator dynamics ([`crate::kinds`]) before the integrators.
pub fn catalog() -> &'static [Entry] {
    static ALL: std::sync::OnceLock<Vec<Entry>> = std::sync::OnceLock::new();
    ALL.get_or_init(build_catalog)
}

fn build_catalog() -> Vec<Entry> {
    let mut laws = Vec::new();
    for l in crate::kinds::laws::LAWS {
        laws.push(Entry {
            key: "controller.law.kind",
            kind: l.name,
            summary: l.summary,
            keys: l.keys,
            documented: true,
            guide: "",
        });
    }
    for l in crate::kinds::laws::LAWS {
        for nested in l.nested {
            // `controller.law.smc.surface.kind`, built once per process.
            let key: &'static str = Box::leak(
                format!("controller.law.{}.{}.kind", l.name, nested.key).into_boxed_str(),
            );
            for (kind, summary, keys) in nested.kinds {
                laws.push(Entry {
                    key,
                    kind,
                    summary,
                    keys,
                    documented: true,
                    guide: "",
                });
            }
        }
    }
    // The plants after the scenario types, then the laws, then the rest.
    let split = CATALOG
        .iter()
        .rposition(|e| e.key == "type")
        .map_or(0, |i| i + 1);
    let mut all = CATALOG[..split].to_vec();
    all.extend(crate::kinds::plants::PLANTS.iter().map(|p| Entry {
        key: "plant.kind",
        kind: p.name,
        summary: p.summary,
        keys: p.keys,
        documented: true,
        guide: p.guide,
    }));
    all.extend(laws);
    all.extend_from_slice(&crate::kinds::input_gains::LISTED);
    all.extend_from_slice(&CATALOG[split..]);
    // The registered derivative sources, before their discretizations.
    let derivatives = crate::kinds::derivatives::DERIVATIVES
        .iter()
        .map(|d| Entry {
            key: "derivative.kind",
            kind: d.name,
            summary: d.summary,
            keys: d.keys,
            documented: true,
            guide: "",
        });
    let at = all
        .iter()
        .position(|e| e.key == "derivative.discretization")
        .unwrap_or(all.len());
    all.splice(at..at, derivatives);
    // The signals, then the measurement and actuation stages' kinds, before the integrators.
    let stages = all
        .iter()
        .position(|e| e.key == "simulation.integrator")
        .unwrap_or(all.len());
    all.splice(
        stages..stages,
        [
            crate::kinds::signals::SIGNALS,
            crate::kinds::noise::NOISES,
            crate::kinds::actuator_dynamics::DYNAMICS,
        ]
        .concat(),
    );
    // The fixed tables: keys generated from their definitions (`table_keys`).
    for (table, keys) in crate::scenario::table_keys::TABLE_KEYS {
        all.push(Entry {
            key: "table",
            kind: table,
            summary: match *table {
                "scenario" => "the file's top level: schema_version, name, seed and the tables",
                "simulation" => "[simulation]: integrator, step, duration, divergence bound",
                "sensor" => "[sensor]: noise, quantization, sampling and delay of the measurement",
                "actuator" => "[actuator]: saturation, rate limit and dynamics of the input",
                "controller" => {
                    "[controller]: sampling, input gain, the law, pre-feedback, compensation"
                }
                "metrics" => "[metrics]: window, band, final window, chattering cutoff",
                "output" => "[output]: decimation of the record",
                "assumptions" => {
                    "[assumptions]: the bounds `slidemode check` evaluates conditions against"
                }
                _ => "a scenario table",
            },
            keys,
            documented: true,
            guide: "",
        });
    }
    all
}

/// The kinds besides the laws and the derivative sources, grouped by key (see [`catalog`]).
#[rustfmt::skip]
pub const CATALOG: &[Entry] = &[
    e("type", "closed_loop", "a plant in closed loop (the default)"),
    e("type", "differentiation", "open-loop study: a test signal through a sensor, several [[differentiator]]s side by side"),
    e("derivative.discretization", "explicit_euler", "x+ = x + h f(x): chatters numerically at the sample rate"),
    e("derivative.discretization", "implicit_euler", "A1 closed-form implicit Euler (set-valued sign): chattering-free"),
    e("derivative.discretization", "taylor_augmented", "A2 explicit with Taylor terms (Livne & Levant 2014): keeps continuous accuracy"),
    e("simulation.integrator", "rk4", "classic fourth-order Runge-Kutta (the papers' convention)"),
    e("simulation.integrator", "euler", "explicit Euler"),
    e("assumptions", "disturbance_bound", "|w| <= d0 (B1) or |c| <= C (C3), for slidemode check"),
    e("assumptions", "uncertainty_bound", "r of C8 (|w| <= r), default disturbance_bound"),
    e("assumptions", "disturbance_rate_bound", "|delta'| <= C (C4), for slidemode check"),
    e("assumptions", "lipschitz", "|f''| <= L of the differentiated signal (A1), for slidemode check"),
    e("assumptions", "input_gain_min/max", "phi_m, phi_M of the sliding dynamics (C3), default 1"),
    e("assumptions", "observer_p", "p in (0, 1) of the B1 gain rule"),
];

/// The unit the catalog documents for the scenario value at `path` (`plant.mass`,
/// `controller.law.kp[0]`, `reference[0].amplitude`, `simulation.dt`), reading in `table` the
/// kind each tagged table holds; `None` where no documented key matches.
pub fn unit_of(table: &toml::Table, path: &str) -> Option<&'static str> {
    let raw: Vec<&str> = path.split('.').collect();
    let (name, parents) = raw.split_last()?;
    let name = name.split('[').next()?;
    // The table that holds the key, following indices into arrays of tables.
    let mut at = table;
    for segment in parents {
        let (key, index) = match segment.split_once('[') {
            Some((k, i)) => (k, i.trim_end_matches(']').parse::<usize>().ok()),
            None => (*segment, None),
        };
        let value = at.get(key)?;
        at = match (value, index) {
            (toml::Value::Table(t), None) => t,
            (toml::Value::Array(a), Some(i)) => a.get(i)?.as_table()?,
            (toml::Value::Array(a), None) => a.first()?.as_table()?,
            _ => return None,
        };
    }
    let names: Vec<&str> = parents
        .iter()
        .map(|s| s.split('[').next().unwrap_or(s))
        .collect();
    let holder = names.join(".");
    let keys = match at.get("kind").and_then(toml::Value::as_str) {
        Some(kind) => {
            let law = table
                .get("controller")
                .and_then(|c| c.get("law"))
                .and_then(|l| l.get("kind"))
                .and_then(toml::Value::as_str);
            // A law's nested choice is catalogued under its law: controller.law.smc.surface.
            let nested = match (names.as_slice(), law) {
                ([_, _, rest @ ..], Some(law)) if holder.starts_with("controller.law.") => {
                    Some(format!("controller.law.{law}.{}.kind", rest.join(".")))
                }
                _ => None,
            };
            let signal = matches!(
                names.first(),
                Some(&("reference" | "disturbance" | "signal"))
            );
            catalog()
                .iter()
                .find(|e| {
                    e.kind == kind
                        && (e.key == format!("{holder}.kind")
                            || nested.as_deref() == Some(e.key)
                            || (signal && e.key.starts_with("reference")))
                })?
                .keys
        }
        None => {
            let fixed = if holder.is_empty() {
                "scenario"
            } else {
                holder.as_str()
            };
            catalog()
                .iter()
                .find(|e| e.key == "table" && e.kind == fixed)?
                .keys
        }
    };
    keys.iter().find(|k| k.name == name).map(|k| k.unit)
}

#[cfg(test)]
mod unit_tests {
    use super::unit_of;

    #[test]
    fn units_come_from_the_kind_each_table_holds() {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/pendulum_pd.toml"
        ))
        .unwrap();
        let table: toml::Table = text.parse().unwrap();
        assert_eq!(unit_of(&table, "plant.mass"), Some("kg"));
        assert_eq!(unit_of(&table, "simulation.dt"), Some("s"));
        assert_eq!(unit_of(&table, "plant.no_such_key"), None);
        assert!(unit_of(&table, "controller.law.kp[0]").is_some());
        assert!(unit_of(&table, "reference[0].value").is_some());
    }
}
