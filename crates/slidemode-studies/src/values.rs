//! Claim values as a reader wants them: numbers at 4 significant digits, composite values as
//! `key = value` lists in the claims table and as small tables of their own.

use serde_json::Value;

/// `x` at 4 significant digits: plain between 1e-3 and 1e4, scientific outside.
pub fn number(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let a = x.abs();
    if (1e-3..1e4).contains(&a) {
        // Digits after the point so that 4 are significant.
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.3e}");
        // 1.500e-5 → 1.5e-5
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// A scalar or short array as text; `None` for an object or a long array.
fn scalar(v: &Value) -> Option<String> {
    match v {
        Value::Number(n) => Some(n.as_f64().map_or(n.to_string(), number)),
        Value::Null => Some("–".into()),
        Value::Bool(b) => Some(b.to_string()),
        Value::String(s) => Some(s.clone()),
        Value::Array(a) if a.len() <= 6 && a.iter().all(|x| !x.is_object()) => Some(format!(
            "[{}]",
            a.iter()
                .map(|x| scalar(x).unwrap_or_else(|| "…".into()))
                .collect::<Vec<_>>()
                .join(", ")
        )),
        _ => None,
    }
}

/// Every leaf of a composite value as `(dotted key, text)`, in document order; arrays of
/// numbers up to 6 long stay one leaf.
pub fn flatten(v: &Value) -> Vec<(String, String)> {
    fn walk(prefix: &str, v: &Value, out: &mut Vec<(String, String)>) {
        if let Some(s) = scalar(v) {
            out.push((prefix.to_string(), s));
            return;
        }
        let join = |k: &str| {
            if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        match v {
            Value::Object(o) => o.iter().for_each(|(k, x)| walk(&join(k), x, out)),
            Value::Array(a) => a
                .iter()
                .enumerate()
                .for_each(|(i, x)| walk(&format!("{prefix}[{i}]"), x, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk("", v, &mut out);
    out
}

/// Whether a value is composite (an object, or an array that is not a short list of scalars).
pub fn is_composite(v: &Value) -> bool {
    scalar(v).is_none()
}

/// The value in one table cell: a scalar as itself, a composite value as `key = value` pairs
/// (the first `limit`, then how many more).
pub fn compact(v: &Value, limit: usize) -> String {
    if let Some(s) = scalar(v) {
        return s;
    }
    let leaves = flatten(v);
    let mut parts: Vec<String> = leaves
        .iter()
        .take(limit)
        .map(|(k, x)| format!("{k} = {x}"))
        .collect();
    if leaves.len() > limit {
        parts.push(format!("… ({} more)", leaves.len() - limit));
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn four_significant_digits() {
        assert_eq!(number(0.2687715633531116), "0.2688");
        assert_eq!(number(182.66229863330392), "182.7");
        assert_eq!(number(102549.8368124552), "1.025e5");
        assert_eq!(number(0.00014922985930976296), "1.492e-4");
        assert_eq!(number(2.0), "2");
        assert_eq!(number(-1.5e-5), "-1.5e-5");
        assert_eq!(number(1234.6), "1235");
    }

    #[test]
    fn composite_values() {
        let v = json!({ "pd": 0.220258, "twt": { "a": 1.0, "b": [1.0, 2.5] }, "none": null });
        assert!(is_composite(&v));
        assert_eq!(
            flatten(&v),
            vec![
                ("none".to_string(), "–".to_string()),
                ("pd".to_string(), "0.2203".to_string()),
                ("twt.a".to_string(), "1".to_string()),
                ("twt.b".to_string(), "[1, 2.5]".to_string()),
            ]
        );
        assert_eq!(compact(&v, 2), "none = –; pd = 0.2203; … (2 more)");
        assert_eq!(compact(&json!(4.56789), 2), "4.568");
    }
}
