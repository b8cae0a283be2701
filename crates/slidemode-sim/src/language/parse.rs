//! Reading scenario text: TOML syntax, the tagged tables (`kind = "..."`) and the key path of
//! every error (`controller.law.kp[1]`), for any type the scenario language deserializes into.

use std::collections::BTreeMap;

use crate::language::error::ScenarioError;

/// Parses TOML text into a table (syntax only).
pub(crate) fn parse_table(text: &str) -> Result<toml::Table, ScenarioError> {
    text.parse().map_err(|e: toml::de::Error| {
        ScenarioError::new(
            "",
            format!("TOML syntax error: {}", e.to_string().trim_end()),
        )
    })
}

/// Deserializes a table with key paths in every error (see [`retag`]).
pub(crate) fn deserialize_table<T: serde::de::DeserializeOwned>(
    table: toml::Table,
) -> Result<T, ScenarioError> {
    shape_errors(&table)?;
    let mut tables = BTreeMap::new();
    let value = retag(toml::Value::Table(table), String::new(), &mut tables);
    serde_path_to_error::deserialize(value).map_err(|err| {
        let mut path = key_path(err.path());
        let raw = err.into_inner().to_string();
        // toml appends "in `key`" lines; the path already says where.
        let mut message = raw.split("\nin `").next().unwrap_or_default().trim_end().to_string();
        let enum_error =
            message.starts_with("unknown variant") || message.contains("wanted exactly 1 element");
        match tables.get(&path) {
            Some(true) if enum_error => path.push_str(".kind"),
            Some(false) if enum_error => {
                let valid = message.split_once("expected").map_or("", |(_, v)| v).trim().to_string();
                message = if valid.is_empty() {
                    "missing `kind`: this table is a tagged choice; `slidemode list` shows the kinds".into()
                } else {
                    format!("missing `kind`: this table is a tagged choice; valid kinds: {valid}")
                };
            }
            _ => {}
        }
        let message = hinted(&path, message);
        ScenarioError::new(path, message)
    })
}

/// serde's message with what would fix it: the closest valid name to an unknown one ("did you
/// mean"), and the list form of a number written where a list is expected.
pub(crate) fn hinted(path: &str, message: String) -> String {
    if let Some(suggestion) = closest_valid(&message) {
        return format!("{message}; did you mean `{suggestion}`?");
    }
    let scalar = ["invalid type: floating point `", "invalid type: integer `"]
        .iter()
        .find_map(|prefix| message.strip_prefix(prefix));
    if let Some(rest) = scalar.filter(|r| r.ends_with("expected a sequence")) {
        let value = rest.split('`').next().unwrap_or_default();
        let key = path.rsplit('.').next().unwrap_or(path);
        let key = key.split('[').next().unwrap_or(key);
        let each = if key == "initial_state" {
            "one value per state"
        } else {
            "one value per channel"
        };
        return format!("{message}; write `{key} = [{value}]` (a list: {each})");
    }
    message
}

/// In "unknown field `x`, expected one of `a`, `b`" (or "unknown variant"), the valid name
/// nearest `x` when it is near enough to be a typo: within a third of its length in edits, or
/// `x` a case or separator variant of it.
fn closest_valid(message: &str) -> Option<String> {
    let rest = message
        .strip_prefix("unknown field `")
        .or_else(|| message.strip_prefix("unknown variant `"))?;
    let (given, valid) = rest.split_once('`')?;
    let normalized = |s: &str| s.to_lowercase().replace(['-', ' '], "_");
    valid
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|candidate| {
            let distance = if normalized(candidate) == normalized(given) {
                0
            } else {
                strsim::damerau_levenshtein(given, candidate)
            };
            (distance, candidate)
        })
        .filter(|(d, c)| *d <= (given.len().max(c.len()) / 3).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c.to_string())
}

/// The top-level tables a scenario holds once (`[simulation]`) and the arrays of tables it
/// holds as lists (`[[reference]]`).
const SINGLE_TABLES: [&str; 10] = [
    "simulation",
    "plant",
    "sensor",
    "derivative",
    "controller",
    "actuator",
    "metrics",
    "output",
    "assumptions",
    "signal",
];
const TABLE_LISTS: [&str; 3] = ["reference", "disturbance", "differentiator"];

/// Errors serde would word poorly: a table written as an array of tables or the other way
/// round, and a `kind` that is not a string.
fn shape_errors(table: &toml::Table) -> Result<(), ScenarioError> {
    for (key, value) in table {
        match value {
            toml::Value::Array(a)
                if SINGLE_TABLES.contains(&key.as_str()) && a.iter().all(|v| v.is_table()) =>
            {
                return Err(ScenarioError::new(
                    key.as_str(),
                    format!("is an array of tables ([[{key}]]); a scenario has one [{key}] table"),
                ))
            }
            toml::Value::Table(_) if TABLE_LISTS.contains(&key.as_str()) => {
                return Err(ScenarioError::new(
                    key.as_str(),
                    format!("is a single table ([{key}]); write [[{key}]], one per channel"),
                ))
            }
            _ => {}
        }
    }
    fn kinds(value: &toml::Value, path: &str) -> Result<(), ScenarioError> {
        match value {
            toml::Value::Table(t) => {
                if let Some(k) = t.get("kind").filter(|k| !k.is_str()) {
                    let at = if path.is_empty() {
                        "kind".to_string()
                    } else {
                        format!("{path}.kind")
                    };
                    return Err(ScenarioError::new(
                        at,
                        format!("must be a string naming the kind (e.g. kind = \"pid\"), got {k}; `slidemode list` shows the kinds"),
                    ));
                }
                for (k, v) in t {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    kinds(v, &p)?;
                }
                Ok(())
            }
            toml::Value::Array(items) => {
                for (i, v) in items.iter().enumerate() {
                    kinds(v, &format!("{path}[{i}]"))?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
    kinds(&toml::Value::Table(table.clone()), "")
}

/// Rewrites every table `{ kind = "k", rest... }` as `{ k = { rest... } }`.
///
/// Scenario files write tagged choices internally tagged (`kind = "pid"`), which reads well;
/// serde's internally tagged enums buffer their content and lose the key path of any error
/// inside. Externally tagged enums keep it, so the text is retagged before deserializing and
/// the variant segment is dropped from error paths ([`key_path`]).
fn retag(value: toml::Value, path: String, tables: &mut BTreeMap<String, bool>) -> toml::Value {
    match value {
        toml::Value::Table(table) => {
            let join = |k: &str| {
                if path.is_empty() {
                    k.to_string()
                } else {
                    format!("{path}.{k}")
                }
            };
            let mut table: toml::Table = table
                .into_iter()
                .map(|(k, v)| (k.clone(), retag(v, join(&k), tables)))
                .collect();
            match table.remove("kind") {
                Some(toml::Value::String(kind)) => {
                    tables.insert(path, true);
                    let mut outer = toml::Table::new();
                    outer.insert(kind, toml::Value::Table(table));
                    toml::Value::Table(outer)
                }
                Some(other) => {
                    tables.insert(path, true);
                    table.insert("kind".to_string(), other);
                    toml::Value::Table(table)
                }
                None => {
                    tables.insert(path, false);
                    toml::Value::Table(table)
                }
            }
        }
        toml::Value::Array(items) => toml::Value::Array(
            items
                .into_iter()
                .enumerate()
                .map(|(i, v)| retag(v, format!("{path}[{i}]"), tables))
                .collect(),
        ),
        other => other,
    }
}

/// `controller.law.kp[1]`: map keys joined by dots, indices in brackets, variants left out.
pub(crate) fn key_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path.iter() {
        match segment {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Enum { .. } | Segment::Unknown => {}
        }
    }
    out
}
