//! Signal tables named at run time (an equations plant's states, a Python plant's), held for
//! the program: the [`Plant`](slidemode_plants::Plant) trait hands out `'static` tables, so
//! that the built-in plants need no allocation; equal tables are shared, so repeated builds (a
//! sweep of ten thousand runs) do not grow memory.

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

use slidemode_plants::SignalInfo;

type Tables = HashMap<Vec<(String, String)>, &'static [SignalInfo]>;

/// The table of `names` with `units` (`-` where `units` is shorter).
pub fn intern(names: &[String], units: &[String]) -> &'static [SignalInfo] {
    static TABLES: OnceLock<Mutex<Tables>> = OnceLock::new();
    let key: Vec<(String, String)> = names
        .iter()
        .zip(
            units
                .iter()
                .map(String::as_str)
                .chain(std::iter::repeat("-")),
        )
        .map(|(n, u)| (n.clone(), u.to_string()))
        .collect();
    let mut tables = TABLES
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(t) = tables.get(&key) {
        return t;
    }
    let table: &'static [SignalInfo] = Box::leak(
        key.iter()
            .map(|(n, u)| SignalInfo {
                name: Box::leak(n.clone().into_boxed_str()),
                unit: Box::leak(u.clone().into_boxed_str()),
            })
            .collect::<Vec<_>>()
            .into_boxed_slice(),
    );
    tables.insert(key, table);
    table
}

/// One interned string (an expression's label in a divergence message).
pub fn intern_str(text: &str) -> &'static str {
    intern(&[text.to_string()], &[])[0].name
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_tables_are_one_table() {
        let a = intern(&["x".into(), "v".into()], &["m".into()]);
        let b = intern(&["x".into(), "v".into()], &["m".into()]);
        assert!(std::ptr::eq(a, b));
        assert_eq!(a[1].unit, "-");
    }
}
