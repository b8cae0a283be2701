//! The documentation of a kind and of each key of its table: what `slidemode list KIND` prints
//! and `slidemode new KIND` writes. Every kind declares itself with them.

/// One key of a kind's table: what `slidemode list KIND` prints and `slidemode new KIND` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyDoc {
    /// The key, e.g. `k1`.
    pub name: &'static str,
    /// Its TOML type, e.g. `number`, `list` (one number per plant output), `string`.
    pub ty: &'static str,
    /// SI unit, ASCII (`-` for dimensionless; `depends` where it follows the plant's units).
    pub unit: &'static str,
    /// `None`: required; `Some(v)`: the default, as TOML or in words.
    pub default: Option<&'static str>,
    /// Admissible values, e.g. `> 0`, `(0, 1)`, `explicit_euler | implicit_euler`.
    pub range: &'static str,
    /// One line: the symbol and its role, with its source.
    pub doc: &'static str,
    /// A valid TOML value for a template (`slidemode new`).
    pub example: &'static str,
}

impl KeyDoc {
    /// A key the table must give.
    pub const fn required(
        name: &'static str,
        ty: &'static str,
        unit: &'static str,
        range: &'static str,
        doc: &'static str,
        example: &'static str,
    ) -> Self {
        KeyDoc {
            name,
            ty,
            unit,
            default: None,
            range,
            doc,
            example,
        }
    }
    /// A key with a default.
    pub const fn optional(
        name: &'static str,
        ty: &'static str,
        unit: &'static str,
        default: &'static str,
        range: &'static str,
        doc: &'static str,
        example: &'static str,
    ) -> Self {
        KeyDoc {
            name,
            ty,
            unit,
            default: Some(default),
            range,
            doc,
            example,
        }
    }
}

/// One nameable kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Entry {
    /// The scenario key that selects it, e.g. `plant.kind`.
    pub key: &'static str,
    /// The value, e.g. `pendulum`.
    pub kind: &'static str,
    /// What it is, with its source.
    pub summary: &'static str,
    /// Its keys.
    pub keys: &'static [KeyDoc],
    /// Whether `keys` is its documentation (false: not documented per key yet).
    pub documented: bool,
    /// More than keys can say (an equations plant's grammar), printed after them; often empty.
    pub guide: &'static str,
}
