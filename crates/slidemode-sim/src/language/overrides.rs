//! Key paths into a scenario and overrides of the values they name.
//!
//! A key path is written as in error messages: table keys joined by dots, array elements by
//! index in brackets, e.g. `plant.gravity_coefficient`, `controller.law.kp[0]`,
//! `reference[0].amplitude`. Paths name keys as the file writes them (`kind` tables are not
//! retagged), so any value a scenario file holds can be overridden, and only such values:
//! every table on the way must exist; the last key may be new (an optional key the file left
//! out), and the scenario parser then refuses it if the table does not know it.

use std::fmt;

/// One step of a [`KeyPath`].
#[derive(Debug, Clone, PartialEq, Eq)]
enum Step {
    Key(String),
    Index(usize),
}

/// A parsed key path such as `controller.law.kp[0]`. Two paths are equal when they name the
/// same value (`kp[0]` and `kp[00]` are one path), whatever their text.
#[derive(Debug, Clone)]
pub struct KeyPath {
    text: String,
    steps: Vec<Step>,
}

impl PartialEq for KeyPath {
    fn eq(&self, other: &Self) -> bool {
        self.steps == other.steps
    }
}
impl Eq for KeyPath {}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

fn bare_key_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '-'
}

impl KeyPath {
    /// Parses `a.b[0].c`; the error says which character is wrong and what is valid.
    pub fn parse(text: &str) -> Result<KeyPath, String> {
        let grammar = "a key path is keys joined by dots, with [index] after a key for an \
                       array element, e.g. `controller.law.kp[0]`";
        if text.is_empty() {
            return Err(format!("empty key path; {grammar}"));
        }
        let mut steps = Vec::new();
        for (n, segment) in text.split('.').enumerate() {
            let name_end = segment.find('[').unwrap_or(segment.len());
            let name = &segment[..name_end];
            if name.is_empty() || !name.chars().all(bare_key_char) {
                return Err(format!(
                    "`{text}`: segment {} (`{segment}`) is not a key of letters, digits, _ or -; {grammar}",
                    n + 1
                ));
            }
            steps.push(Step::Key(name.to_string()));
            let mut rest = &segment[name_end..];
            while !rest.is_empty() {
                let close = rest.find(']').filter(|_| rest.starts_with('['));
                let index = close.and_then(|c| rest[1..c].parse::<usize>().ok());
                match (close, index) {
                    (Some(c), Some(i)) => {
                        steps.push(Step::Index(i));
                        rest = &rest[c + 1..];
                    }
                    _ => {
                        return Err(format!(
                        "`{text}`: `{rest}` after `{name}` is not an index such as [0]; {grammar}"
                    ))
                    }
                }
            }
        }
        Ok(KeyPath {
            text: text.to_string(),
            steps,
        })
    }

    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// Whether `self` names `other` or a value inside it (its steps begin with `other`'s):
    /// `plant.mass` is within `plant`, `kp[0]` within `kp` and within `kp[00]`.
    pub fn is_within(&self, other: &KeyPath) -> bool {
        self.steps.starts_with(&other.steps)
    }

    /// Whether setting one of the two paths changes the value the other names.
    pub fn overlaps(&self, other: &KeyPath) -> bool {
        self.is_within(other) || other.is_within(self)
    }

    /// A [`get`](Self::get) or [`set`](Self::set) failure as a scenario error at this path (the
    /// message's own "`path`: " prefix dropped, since the error names the path).
    pub fn error(&self, message: String) -> crate::ScenarioError {
        let prefix = format!("`{}`: ", self.text);
        let message = message
            .strip_prefix(&prefix)
            .map_or(message.clone(), str::to_string);
        crate::ScenarioError::new(self.text.as_str(), message)
    }

    /// The prefix of the path up to and including step `n` (for messages).
    fn prefix(&self, n: usize) -> String {
        let mut out = String::new();
        for step in &self.steps[..=n] {
            match step {
                Step::Key(k) if out.is_empty() => out.push_str(k),
                Step::Key(k) => {
                    out.push('.');
                    out.push_str(k);
                }
                Step::Index(i) => out.push_str(&format!("[{i}]")),
            }
        }
        out
    }

    /// The value the path names, if the scenario holds it.
    pub fn get<'a>(&self, table: &'a toml::Table) -> Result<&'a toml::Value, String> {
        let mut here: Option<&toml::Value> = None;
        for (n, step) in self.steps.iter().enumerate() {
            let next = match (here, step) {
                (None, Step::Key(k)) => table.get(k).ok_or_else(|| self.missing(n, table))?,
                (Some(toml::Value::Table(t)), Step::Key(k)) => {
                    t.get(k).ok_or_else(|| self.missing(n, t))?
                }
                (Some(toml::Value::Array(a)), Step::Index(i)) => {
                    a.get(*i).ok_or_else(|| self.out_of_range(n, a.len()))?
                }
                (Some(toml::Value::Array(_)), Step::Key(_)) => return Err(self.not_table(n)),
                (Some(toml::Value::Table(_)), Step::Index(_)) | (None, Step::Index(_)) => {
                    return Err(self.not_array(n))
                }
                (Some(v), _) => return Err(self.not_container(n - 1, v)),
            };
            here = Some(next);
        }
        here.ok_or_else(|| format!("`{}`: empty key path", self.text))
    }

    /// Sets the value the path names: every table and array on the way must exist; the last key
    /// may be new.
    pub fn set(&self, table: &mut toml::Table, value: toml::Value) -> Result<(), String> {
        let last = self.steps.len() - 1;
        let mut parent = Parent::Table(table);
        for n in 0..last {
            parent = match (parent, &self.steps[n]) {
                (Parent::Table(t), Step::Key(k)) => {
                    let listing = self.missing(n, t);
                    match t.get_mut(k) {
                        Some(v) => self.descend(n, v)?,
                        None => return Err(listing),
                    }
                }
                (Parent::Array(a), Step::Index(i)) => {
                    let len = a.len();
                    match a.get_mut(*i) {
                        Some(v) => self.descend(n, v)?,
                        None => return Err(self.out_of_range(n, len)),
                    }
                }
                (Parent::Table(_), Step::Index(_)) => return Err(self.not_array(n)),
                (Parent::Array(_), Step::Key(_)) => return Err(self.not_table(n)),
            };
        }
        match (parent, &self.steps[last]) {
            (Parent::Table(t), Step::Key(k)) => {
                t.insert(k.clone(), value);
                Ok(())
            }
            (Parent::Array(a), Step::Index(i)) => {
                let len = a.len();
                match a.get_mut(*i) {
                    Some(slot) => {
                        *slot = value;
                        Ok(())
                    }
                    None => Err(self.out_of_range(last, len)),
                }
            }
            (Parent::Table(_), Step::Index(_)) => Err(self.not_array(last)),
            (Parent::Array(_), Step::Key(_)) => Err(self.not_table(last)),
        }
    }

    fn descend<'a>(&self, n: usize, v: &'a mut toml::Value) -> Result<Parent<'a>, String> {
        match v {
            toml::Value::Table(t) => Ok(Parent::Table(t)),
            toml::Value::Array(a) => Ok(Parent::Array(a)),
            other => Err(self.not_container(n, other)),
        }
    }

    fn not_container(&self, n: usize, value: &toml::Value) -> String {
        format!(
            "`{}`: `{}` is a value ({value}), not a table or an array",
            self.text,
            self.prefix(n)
        )
    }

    fn missing(&self, n: usize, table: &toml::Table) -> String {
        let keys: Vec<&str> = table.keys().map(String::as_str).collect();
        let within = if n == 0 {
            "the scenario".to_string()
        } else {
            format!("`{}`", self.prefix(n - 1))
        };
        format!(
            "`{}`: `{}` is not in the scenario; {within} has: {}",
            self.text,
            self.prefix(n),
            if keys.is_empty() {
                "no keys".to_string()
            } else {
                keys.join(", ")
            }
        )
    }

    fn out_of_range(&self, n: usize, len: usize) -> String {
        let array = if n == 0 {
            String::new()
        } else {
            self.prefix(n - 1)
        };
        format!(
            "`{}`: index out of range: `{array}` has {len} element{} (valid indices 0..{})",
            self.text,
            if len == 1 { "" } else { "s" },
            len.saturating_sub(1)
        )
    }

    fn not_array(&self, n: usize) -> String {
        format!(
            "`{}`: `{}` indexes a table; an index [i] selects an array element",
            self.text,
            self.prefix(n)
        )
    }

    fn not_table(&self, n: usize) -> String {
        format!(
            "`{}`: `{}` names a key in an array; select an element first, e.g. `{}[0]`",
            self.text,
            self.prefix(n),
            if n == 0 {
                String::new()
            } else {
                self.prefix(n - 1)
            }
        )
    }
}

enum Parent<'a> {
    Table(&'a mut toml::Table),
    Array(&'a mut Vec<toml::Value>),
}

/// Parses `key.path=VALUE` (the value in TOML syntax: `55.0`, `[1.0, 2.0]`, `"rk4"`,
/// `{ kind = "constant", value = 0.0 }`).
pub fn parse_assignment(text: &str) -> Result<(KeyPath, toml::Value), String> {
    let (key, value) = text
        .split_once('=')
        .ok_or_else(|| format!("`{text}`: expected key.path=VALUE, e.g. plant.mass=1.2"))?;
    let key = KeyPath::parse(key.trim())?;
    let value = parse_value(value.trim()).map_err(|e| format!("`{key}`: {e}"))?;
    Ok((key, value))
}

/// One TOML value from its text (`1.5`, `"rk4"`, `[1, 2]`, `{ a = 1 }`): exactly one value,
/// nothing after it (a newline followed by `seed = 99` is refused, not run as a second key),
/// and finite numbers only.
pub fn parse_value(text: &str) -> Result<toml::Value, String> {
    let shown = crate::language::printable::printable_line(text);
    let table: toml::Table = format!("v = {text}").parse().map_err(|_| {
        format!(
            "`{shown}` is not a TOML value; write numbers as 1.5, strings in quotes (\"rk4\"), \
             arrays as [1.0, 2.0], tables as {{ key = 1.0 }}"
        )
    })?;
    if table.len() != 1 || !table.contains_key("v") {
        return Err(format!(
            "`{shown}` is more than one TOML value (it goes on after the value, e.g. a \
             newline and another key); give one value, e.g. 1.5 or [1.0, 2.0]"
        ));
    }
    let value = table["v"].clone();
    finite_value("", &value).map_err(|(at, v)| {
        format!("`{shown}` holds the non-finite number {v}{at}; valid: finite numbers")
    })?;
    Ok(value)
}

/// Checks that every number in `value` (arrays and tables searched) is finite; the error is
/// the place inside the value (`[1]`, `.mass`; empty for the value itself) and the number.
pub fn finite_value(at: &str, value: &toml::Value) -> Result<(), (String, f64)> {
    match value {
        toml::Value::Float(v) if !v.is_finite() => Err((at.to_string(), *v)),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, v)| finite_value(&format!("{at}[{i}]"), v)),
        toml::Value::Table(t) => t
            .iter()
            .try_for_each(|(k, v)| finite_value(&format!("{at}.{k}"), v)),
        _ => Ok(()),
    }
}

/// Parses and applies `key.path=VALUE` assignments (`slidemode run --set`), in order; the
/// error carries the key path (empty when the assignment itself is malformed).
pub fn apply_assignments(
    table: &mut toml::Table,
    assignments: &[String],
) -> Result<(), crate::ScenarioError> {
    for a in assignments {
        // A malformed key has no path; a bad value is the key's error.
        let key = a
            .split_once('=')
            .and_then(|(k, _)| KeyPath::parse(k.trim()).ok());
        let (key, value) = parse_assignment(a).map_err(|m| match &key {
            Some(k) => k.error(m),
            None => crate::ScenarioError::new("", m),
        })?;
        key.set(table, value).map_err(|m| key.error(m))?;
    }
    Ok(())
}

/// Applies every `(path, value)` to `table`, in order.
pub fn apply(table: &mut toml::Table, overrides: &[(KeyPath, toml::Value)]) -> Result<(), String> {
    for (path, value) in overrides {
        path.set(table, value.clone())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> toml::Table {
        r#"
seed = 1
[plant]
kind = "pendulum"
mass = 1.0
initial_state = [0.5, 0.0]
[[reference]]
kind = "sine"
amplitude = 1.0
[controller.law]
kp = [16.0, 4.0]
"#
        .parse()
        .unwrap()
    }

    #[test]
    fn parses_keys_and_indices() {
        let p = KeyPath::parse("controller.law.kp[1]").unwrap();
        assert_eq!(p.as_str(), "controller.law.kp[1]");
        assert_eq!(p.steps.len(), 4);
        assert!(KeyPath::parse("a..b").unwrap_err().contains("segment 2"));
        assert!(KeyPath::parse("a[x]").unwrap_err().contains("[x]"));
        assert!(KeyPath::parse("a[0").unwrap_err().contains("index"));
        assert!(KeyPath::parse("").is_err());
        assert!(KeyPath::parse("a b").is_err());
    }

    #[test]
    fn gets_and_sets_existing_values() {
        let mut t = table();
        let p = KeyPath::parse("controller.law.kp[1]").unwrap();
        assert_eq!(p.get(&t).unwrap().as_float(), Some(4.0));
        p.set(&mut t, toml::Value::Float(5.0)).unwrap();
        assert_eq!(p.get(&t).unwrap().as_float(), Some(5.0));
        let r = KeyPath::parse("reference[0].amplitude").unwrap();
        r.set(&mut t, toml::Value::Float(2.0)).unwrap();
        assert_eq!(r.get(&t).unwrap().as_float(), Some(2.0));
        // A new last key is inserted; the scenario parser judges it.
        KeyPath::parse("plant.length")
            .unwrap()
            .set(&mut t, toml::Value::Float(1.0))
            .unwrap();
        assert!(t["plant"].as_table().unwrap().contains_key("length"));
    }

    #[test]
    fn errors_name_the_path_and_what_exists() {
        let mut t = table();
        let e = KeyPath::parse("plantz.mass").unwrap().get(&t).unwrap_err();
        assert!(
            e.contains("`plantz` is not in the scenario") && e.contains("plant"),
            "{e}"
        );
        let e = KeyPath::parse("controller.lawz.kp")
            .unwrap()
            .set(&mut t, toml::Value::Float(1.0))
            .unwrap_err();
        assert!(e.contains("`controller` has: law"), "{e}");
        let e = KeyPath::parse("controller.law.kp[2]")
            .unwrap()
            .set(&mut t, toml::Value::Float(1.0))
            .unwrap_err();
        assert!(e.contains("has 2 elements"), "{e}");
        let e = KeyPath::parse("reference.amplitude")
            .unwrap()
            .get(&t)
            .unwrap_err();
        assert!(e.contains("reference[0]"), "{e}");
        let e = KeyPath::parse("plant.mass.x").unwrap().get(&t).unwrap_err();
        assert!(e.contains("not a table"), "{e}");
        let e = KeyPath::parse("plant[0]").unwrap().get(&t).unwrap_err();
        assert!(e.contains("indexes a table"), "{e}");
    }

    #[test]
    fn paths_compare_by_what_they_name() {
        let p = |t: &str| KeyPath::parse(t).unwrap();
        assert_eq!(p("kp[0]"), p("kp[00]"));
        assert!(p("plant.mass").overlaps(&p("plant")));
        assert!(p("plant").overlaps(&p("plant.mass")));
        assert!(p("controller.law.kp[0]").overlaps(&p("controller.law.kp")));
        assert!(!p("plant.mass").overlaps(&p("plant.massive")));
        assert!(!p("kp[0]").overlaps(&p("kp[1]")));
    }

    #[test]
    fn a_set_value_is_one_finite_toml_value() {
        let e = parse_assignment("plant.mass=1.0\nseed = 99").unwrap_err();
        assert!(
            e.contains("more than one TOML value") && e.contains("\\n"),
            "{e}"
        );
        assert!(parse_assignment("plant.mass=1.0\n[simulation]\ndt = 1.0").is_err());
        for bad in ["nan", "inf", "-inf", "[1.0, nan]", "{ a = [inf] }"] {
            let e = parse_assignment(&format!("plant.mass={bad}")).unwrap_err();
            assert!(e.contains("non-finite"), "{bad}: {e}");
        }
        // A value may span lines (an array) and carry a comment.
        assert!(parse_assignment("controller.law.kp=[1.0,\n 2.0] # two").is_ok());
    }

    #[test]
    fn assignments_take_toml_values() {
        let (k, v) = parse_assignment("controller.law.kp=[55.0]").unwrap();
        assert_eq!(k.as_str(), "controller.law.kp");
        assert_eq!(v, toml::Value::Array(vec![toml::Value::Float(55.0)]));
        let (_, v) = parse_assignment("simulation.integrator = \"euler\"").unwrap();
        assert_eq!(v.as_str(), Some("euler"));
        assert!(parse_assignment("plant.mass")
            .unwrap_err()
            .contains("key.path=VALUE"));
        assert!(parse_assignment("plant.mass=euler")
            .unwrap_err()
            .contains("strings in quotes"));
    }
}
